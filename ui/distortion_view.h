// The 3D view of a site's distortion (the paper's figures 1, 2, 4, 5): the measured
// lattice warped in tracker space, the true lattice faint, error vectors as arrows
// coloured by length with a colour bar, the transmitter, axes with units and a grid,
// the straight-line tracks (raw dashed, corrected dash-dotted, true solid) and, in
// compare mode, the second snapshot's lattice with per-node differences coloured; beyond
// the paper, the orientation error at the nodes as arrows along the rotation axis and the
// trust map (a slice coloured by the estimated correction error, with the hull boundary
// and folds marked).
#pragma once

#include <QImage>
#include <QPoint>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkSmartPointer.h>

#include <array>
#include <optional>
#include <vector>

class vtkActor;
class vtkActor2D;
class vtkBillboardTextActor3D;
class vtkCubeAxesActor;
class vtkGenericOpenGLRenderWindow;
class vtkGlyph3D;
class vtkLookupTable;
class vtkPointPicker;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkProp;
class vtkRenderer;
class vtkScalarBarActor;

namespace fieldcal::ui {

class Document;

class DistortionView : public QVTKOpenGLNativeWidget {
  Q_OBJECT

 public:
  enum Layer {
    MeasuredLattice,
    TrueLattice,
    ErrorVectors,
    Tracks,
    Comparison,
    Axes,
    Transmitter,
    OrientationErrors,  // off by default; needs orientations in the snapshot
    TrustMap,           // off by default; showing it enables the document's trust map
    LayerCount
  };

  explicit DistortionView(QWidget* parent = nullptr);
  ~DistortionView() override;

  void setDocument(Document* document);
  Document* document() const { return document_; }

  void setLayerVisible(Layer layer, bool visible);
  bool layerVisible(Layer layer) const;

  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* vtkWindow() const;
  // The view's pixels, rendered now (for screenshots and rendering tests).
  QImage renderImage();
  // Node under widget position `pos`, or -1.
  int pickNode(const QPoint& pos);
  int pickedNode() const { return picked_; }
  void setPickedNode(int index);

  // For tests: the actors of the new layers and their inputs.
  vtkActor* orientationActor() const;
  vtkGlyph3D* orientationGlyphs() const;
  vtkActor* trustSurfaceActor() const;
  vtkActor* trustHullActor() const;
  vtkActor* trustFoldActor() const;
  vtkActor* trustFoldSamplesActor() const;
  vtkScalarBarActor* orientationBar() const;
  vtkScalarBarActor* trustBar() const;
  vtkCubeAxesActor* axesActor() const;
  vtkScalarBarActor* errorBar() const;

  // The error colour map's upper end (View > Error Colour Range), to compare sites on one
  // scale; nullopt: the largest error of the snapshot, as by default.
  void setErrorColourMax(std::optional<double> max);
  std::optional<double> errorColourMax() const { return errorMax_; }
  // The legend's entries (for tests: their text sizes follow the screen's scale).
  vtkActor2D* legendEntry(int row) const;

  // Camera presets, as ParaView's: looking along -X from the +X side, and so on, z up
  // (y up for the views along z); Isometric looks along (-1, 1, -1).
  enum class ViewDirection { PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ, Isometric };
  void viewFrom(ViewDirection direction);
  void setParallelProjection(bool on);
  bool parallelProjection() const;
  // The factor the axes' labels are scaled by: the widget's device pixel ratio, so they
  // keep their size on HiDPI screens and under QT_SCALE_FACTOR, as Qt's text and VTK's 2D
  // text (through the render window's DPI) do.
  double textScale() const { return textScale_; }

  // When the last fit's result reached the view and when its VTK data were in place
  // (steady clock, ns), for the slider benchmark (tests/bench/bench_slider.cpp), which
  // times the render itself through the render window's Start/EndEvent.
  struct FitTiming {
    quint64 generation = 0;   // the fit (Document::fitState()->generation)
    qint64 received = 0;      // fitFinished reached the view
    qint64 sceneUpdated = 0;  // the props' data were updated, the render not yet done
  };
  const FitTiming& fitTiming() const { return fitTiming_; }
  // A fit's render (the slider moving) is drawn without multisampling, which is most of
  // a frame's cost in a software renderer; this long after the last one the view
  // renders once more at full quality (ParaView's interactive and still renders).
  static constexpr int kStillDelayMs = 200;
  bool stillRenderPending() const { return still_.isActive(); }

 public slots:
  void resetCamera();
  void rebuildScene();   // snapshot or comparison changed
  void updateTracks();   // tracks loaded
  void updateFit();      // a new fit arrived: its data in place, one render
  void updateTrustMap(); // the document's trust map changed

 signals:
  void nodePicked(int index);

 protected:
  // The device pixel ratio is known once the view is on a screen; the text follows it
  // then, and when the window moves to another screen.
  void showEvent(QShowEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  // One layer of the scene, as 3D Slicer's displayable managers keep one per kind of
  // node: which layer it is (kLayerKeys[layer] names it in the settings and on the
  // command line), the props it draws and its colour bar, how they are made (once, by
  // the constructor), filled from the document and shown, and the user's toggle.
  struct Site;  // the snapshot being shown and its extent (distortion_view_layers.cpp)
  struct SceneLayer {
    int layer;  // a Layer, or kPickMarker
    void (DistortionView::*create)(SceneLayer&);  // makes the props and the bar
    void (DistortionView::*fill)(const Site*);    // from the document; site null without nodes
    void (DistortionView::*show)(bool toggled);   // sets the props' visibility
    std::vector<vtkProp*> props;                  // drawn in this order
    vtkScalarBarActor* bar = nullptr;             // drawn over the scene, or none
    bool visible = true;                          // the user's toggle (kLayerDefaultVisible)
  };
  // The picked node's marker is drawn like a layer but has no key and no toggle.
  static constexpr int kPickMarker = LayerCount;
  static std::vector<SceneLayer> layerTable();
  SceneLayer& sceneLayer(int layer);
  const SceneLayer& sceneLayer(int layer) const;

  void setUpRenderer();
  void applyVisibility();
  void showLegend();
  // Asks for one render in the next turn of the event loop: however many changes come
  // before it (fits faster than frames), the view renders once, and never inside the
  // slot that made the change.
  void requestRender();
  // As requestRender, for a fit's data: drawn at interactive quality, then still.
  void requestInteractiveRender();
  void renderNow();
  void placeColourBars();
  void createLegend();
  void applyTextScale();
  // Focal point and bounds of the scene (the axes' box); false without a snapshot.
  bool sceneFrame(double focal[3], double bounds[6]) const;
  void createPicker();

  // Per layer (distortion_view_layers.cpp), in drawing order.
  void createAxes(SceneLayer& l);
  void fillAxes(const Site* site);
  void showAxes(bool toggled);
  void createTrueLattice(SceneLayer& l);
  void fillTrueLattice(const Site* site);
  void showTrueLattice(bool toggled);
  void createMeasuredLattice(SceneLayer& l);
  void fillMeasuredLattice(const Site* site);
  void showMeasuredLattice(bool toggled);
  void createErrorVectors(SceneLayer& l);
  void fillErrorVectors(const Site* site);
  void showErrorVectors(bool toggled);
  void createTracks(SceneLayer& l);
  void fillTracks(const Site* site);
  void fillFitTracks();
  void showTracks(bool toggled);
  void createComparison(SceneLayer& l);
  void fillComparison(const Site* site);
  void showComparison(bool toggled);
  void createTransmitter(SceneLayer& l);
  void fillTransmitter(const Site* site);
  void showTransmitter(bool toggled);
  void createPickMarker(SceneLayer& l);
  void fillPickMarker(const Site* site);
  void showPickMarker(bool toggled);
  void createOrientationErrors(SceneLayer& l);
  void fillOrientationErrors(const Site* site);
  void showOrientationErrors(bool toggled);
  void createTrustMap(SceneLayer& l);
  void fillTrustMap(const Site* site);
  void showTrustMap(bool toggled);

  Document* document_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::vector<SceneLayer> layers_;  // layerTable(): every Layer once and the pick marker
  vtkSmartPointer<vtkActor> measured_, true_, arrows_, rawTracks_, correctedTracks_, trueTracks_;
  vtkSmartPointer<vtkActor> otherLattice_, links_, diffNodes_, transmitter_, highlight_, untrusted_;
  vtkSmartPointer<vtkActor> orientation_, trustSurface_, trustHull_, trustFold_, trustFoldSamples_;
  // The inputs of correctedTracks_ and untrusted_, refilled by every fit (fillFitTracks).
  vtkSmartPointer<vtkPolyData> correctedData_, untrustedData_;
  bool renderPending_ = false;  // requestRender's call is queued
  bool interactivePending_ = false;  // and it may be drawn at interactive quality
  QTimer still_;  // the full-quality render after the last interactive one
  // Legend entries (top left): measured and true lattice, error vectors, comparison
  // lattice; raw, corrected, true line; orientation glyphs; hull boundary and fold outline
  // of the trust map.
  std::array<vtkSmartPointer<vtkActor2D>, 10> legend_;
  double textScale_ = 1.0;
  std::optional<double> errorMax_;
  bool followsScreen_ = false;  // connected to the window's screenChanged
  vtkSmartPointer<vtkBillboardTextActor3D> transmitterLabel_, pickLabel_;
  vtkSmartPointer<vtkGlyph3D> glyphs_, orientGlyphs_;
  vtkSmartPointer<vtkLookupTable> errorLut_, diffLut_, orientLut_, trustLut_;
  vtkSmartPointer<vtkScalarBarActor> errorBar_, diffBar_, orientBar_, trustBar_;
  vtkSmartPointer<vtkCubeAxesActor> axes_;
  vtkSmartPointer<vtkPointPicker> picker_;
  double dash_ = 1.0;
  int picked_ = -1;
  QPoint pressPos_;
  FitTiming fitTiming_;
};

}  // namespace fieldcal::ui
