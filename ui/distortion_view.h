// The 3D view of a site's distortion (the paper's figures 1, 2, 4, 5): the measured
// lattice warped in tracker space, the true lattice faint, error vectors as arrows
// coloured by length with a colour bar, the transmitter, axes with units and a grid,
// the straight-line tracks (raw dashed, corrected dash-dotted, true solid) and, in
// compare mode, the second snapshot's lattice with per-node differences coloured.
#pragma once

#include <QImage>
#include <QPoint>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkSmartPointer.h>

#include <array>

class vtkActor;
class vtkActor2D;
class vtkBillboardTextActor3D;
class vtkCubeAxesActor;
class vtkGenericOpenGLRenderWindow;
class vtkGlyph3D;
class vtkLookupTable;
class vtkPointPicker;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkScalarBarActor;

namespace fieldcal::ui {

class Document;

class DistortionView : public QVTKOpenGLNativeWidget {
  Q_OBJECT

 public:
  enum Layer { MeasuredLattice, TrueLattice, ErrorVectors, Tracks, Comparison, Axes, Transmitter, LayerCount };

  explicit DistortionView(QWidget* parent = nullptr);
  ~DistortionView() override;

  void setDocument(Document* document);
  Document* document() const { return document_; }

  void setLayerVisible(Layer layer, bool visible);
  bool layerVisible(Layer layer) const { return visible_[static_cast<std::size_t>(layer)]; }

  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* vtkWindow() const;
  // The view's pixels, rendered now (for screenshots and rendering tests).
  QImage renderImage();
  // Node under widget position `pos`, or -1.
  int pickNode(const QPoint& pos);
  int pickedNode() const { return picked_; }
  void setPickedNode(int index);

 public slots:
  void resetCamera();
  void rebuildScene();   // snapshot or comparison changed
  void updateTracks();   // tracks loaded or a new fit arrived

 signals:
  void nodePicked(int index);

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  void applyVisibility();
  void requestRender();

  Document* document_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkActor> measured_, true_, arrows_, rawTracks_, correctedTracks_, trueTracks_;
  vtkSmartPointer<vtkActor> otherLattice_, links_, diffNodes_, transmitter_, highlight_, untrusted_;
  // Legend entries (top left): measured, true, comparison lattice; raw, corrected, true line.
  std::array<vtkSmartPointer<vtkActor2D>, 6> legend_;
  vtkSmartPointer<vtkBillboardTextActor3D> transmitterLabel_, pickLabel_;
  vtkSmartPointer<vtkGlyph3D> glyphs_;
  vtkSmartPointer<vtkLookupTable> errorLut_, diffLut_;
  vtkSmartPointer<vtkScalarBarActor> errorBar_, diffBar_;
  vtkSmartPointer<vtkCubeAxesActor> axes_;
  vtkSmartPointer<vtkPointPicker> picker_;
  std::array<bool, LayerCount> visible_{};
  double dash_ = 1.0;
  int picked_ = -1;
  QPoint pressPos_;
};

}  // namespace fieldcal::ui
