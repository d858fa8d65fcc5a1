#include "distortion_view.h"

#include <QMouseEvent>
#include <QScreen>
#include <QWindow>

#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCubeAxesActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGlyph3D.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLookupTable.h>
#include <vtkPointPicker.h>
#include <vtkPolyData.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

#include "document.h"

namespace fieldcal::ui {

// The layers (layerTable, distortion_view_layers.cpp) make their props; the renderer
// draws every layer's props in the table's order, then the colour bars, then the legend.
DistortionView::DistortionView(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
  setUpRenderer();
  layers_ = layerTable();
  for (SceneLayer& l : layers_) (this->*l.create)(l);
  for (const SceneLayer& l : layers_)
    for (vtkProp* prop : l.props) renderer_->AddViewProp(prop);
  for (const SceneLayer& l : layers_)
    if (l.bar) renderer_->AddViewProp(l.bar);
  createLegend();
  for (auto& t : legend_) renderer_->AddViewProp(t);
  createPicker();
  applyTextScale();
  still_.setSingleShot(true);
  still_.setInterval(kStillDelayMs);
  connect(&still_, &QTimer::timeout, this, &DistortionView::requestRender);
  rebuildScene();
}

// On a HiDPI screen (or under QT_SCALE_FACTOR) QVTKOpenGLNativeWidget raises the render
// window's DPI, which scales the legend, the colour bars and the labels with Qt's text;
// the cube axes' labels are 3D text sized in pixels by ScreenSize, which DPI does not
// reach, so they are scaled here.
void DistortionView::applyTextScale() {
  textScale_ = std::max(1.0, devicePixelRatioF());
  axes_->SetScreenSize(12.0 * textScale_);
  axes_->SetLabelOffset(12.0 * textScale_);
  axes_->SetTitleOffset(18.0 * textScale_);
}

void DistortionView::showEvent(QShowEvent* event) {
  QVTKOpenGLNativeWidget::showEvent(event);
  const auto rescale = [this] {
    if (std::max(1.0, devicePixelRatioF()) == textScale_) return;
    applyTextScale();
    requestRender();
  };
  rescale();
  if (!followsScreen_ && window()->windowHandle()) {
    connect(window()->windowHandle(), &QWindow::screenChanged, this, rescale);
    followsScreen_ = true;
  }
}

bool DistortionView::sceneFrame(double focal[3], double bounds[6]) const {
  if (!document_ || !document_->snapshot()) return false;
  axes_->GetBounds(bounds);
  for (int i = 0; i < 3; ++i) focal[i] = (bounds[2 * i] + bounds[2 * i + 1]) / 2;
  return true;
}

void DistortionView::viewFrom(ViewDirection direction) {
  double c[3], b[6];
  if (!sceneFrame(c, b)) return;
  // Where the camera sits, seen from the focal point, and which way is up.
  double d[3] = {0, 0, 0}, up[3] = {0, 0, 1};
  switch (direction) {
    case ViewDirection::PlusX: d[0] = 1; break;
    case ViewDirection::MinusX: d[0] = -1; break;
    case ViewDirection::PlusY: d[1] = 1; break;
    case ViewDirection::MinusY: d[1] = -1; break;
    case ViewDirection::PlusZ: d[2] = 1; up[2] = 0; up[1] = 1; break;
    case ViewDirection::MinusZ: d[2] = -1; up[2] = 0; up[1] = 1; break;
    case ViewDirection::Isometric: d[0] = 1; d[1] = -1; d[2] = 1; break;
  }
  vtkCamera* cam = renderer_->GetActiveCamera();
  cam->SetFocalPoint(c);
  cam->SetPosition(c[0] + d[0], c[1] + d[1], c[2] + d[2]);
  cam->SetViewUp(up);
  renderer_->ResetCamera(b);
  requestRender();
}

void DistortionView::setParallelProjection(bool on) {
  renderer_->GetActiveCamera()->SetParallelProjection(on ? 1 : 0);
  double c[3], b[6];
  if (sceneFrame(c, b)) renderer_->ResetCamera(b);
  requestRender();
}

bool DistortionView::parallelProjection() const {
  return renderer_->GetActiveCamera()->GetParallelProjection() != 0;
}

vtkCubeAxesActor* DistortionView::axesActor() const { return axes_; }

vtkScalarBarActor* DistortionView::errorBar() const { return errorBar_; }

void DistortionView::setErrorColourMax(std::optional<double> max) {
  errorMax_ = max && std::isfinite(*max) && *max > 0 ? max : std::nullopt;
  rebuildScene();
}

vtkActor2D* DistortionView::legendEntry(int row) const { return legend_.at(static_cast<std::size_t>(row)); }

void DistortionView::setUpRenderer() {
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  setRenderWindow(window_);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->SetBackground(1.0, 1.0, 1.0);
  renderer_->SetBackground2(0.86, 0.89, 0.93);
  renderer_->GradientBackgroundOn();
  window_->AddRenderer(renderer_);
  // Trackball camera: left-drag rotates, right-drag/wheel zooms, middle or Shift+left pans.
  if (window_->GetInteractor())
    window_->GetInteractor()->SetInteractorStyle(vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New());
}

// Legend (top left): what each colour and line style is.
void DistortionView::createLegend() {
  // One entry per layer that draws lines or glyphs (the colour bars name the colour maps);
  // the hull has its own colour, apart from the black true line.
  const char* legend[10] = {"-----  measured lattice (tracker space)", "-----  true lattice",
                            "-->  error vectors (coloured by error)", "-----  comparison snapshot B",
                            "- - -  raw tracker readings", "-  .  -  corrected readings", "-----  true line",
                            "-->  orientation errors (coloured by angle)",
                            "-----  hull of the nodes (trust map)", "-----  fold (trust map)"};
  const double colors[10][3] = {{0.10, 0.22, 0.55}, {0.15, 0.55, 0.55}, {0.30, 0.30, 0.30},
                                {0.80, 0.10, 0.60}, {0.90, 0.45, 0.05}, {0.05, 0.60, 0.20},
                                {0.05, 0.05, 0.05}, {0.30, 0.30, 0.30}, {0.55, 0.30, 0.05},
                                {0.80, 0.0, 0.80}};
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    auto text = vtkSmartPointer<vtkTextActor>::New();
    text->SetInput(legend[i]);
    text->GetTextProperty()->SetColor(colors[i][0], colors[i][1], colors[i][2]);
    text->GetTextProperty()->SetFontSize(13);
    text->GetTextProperty()->BoldOn();
    text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text->SetPosition(0.015, 0.95 - 0.045 * static_cast<double>(i));
    text->PickableOff();
    legend_[i] = text;
  }
}

// Only the measured lattice's nodes can be picked.
void DistortionView::createPicker() {
  picker_ = vtkSmartPointer<vtkPointPicker>::New();
  picker_->SetTolerance(0.015);
  picker_->PickFromListOn();
  picker_->AddPickList(measured_);
}

DistortionView::~DistortionView() = default;

vtkRenderer* DistortionView::renderer() const { return renderer_; }
vtkActor* DistortionView::orientationActor() const { return orientation_; }
vtkGlyph3D* DistortionView::orientationGlyphs() const { return orientGlyphs_; }
vtkActor* DistortionView::trustSurfaceActor() const { return trustSurface_; }
vtkActor* DistortionView::trustHullActor() const { return trustHull_; }
vtkActor* DistortionView::trustFoldActor() const { return trustFold_; }
vtkActor* DistortionView::trustFoldSamplesActor() const { return trustFoldSamples_; }
vtkScalarBarActor* DistortionView::orientationBar() const { return orientBar_; }
vtkScalarBarActor* DistortionView::trustBar() const { return trustBar_; }
vtkGenericOpenGLRenderWindow* DistortionView::vtkWindow() const { return window_; }

void DistortionView::setDocument(Document* document) {
  if (document_) disconnect(document_, nullptr, this, nullptr);
  document_ = document;
  if (document_) {
    connect(document_, &Document::snapshotChanged, this, [this] {
      picked_ = -1;
      rebuildScene();
      resetCamera();
    });
    connect(document_, &Document::comparisonChanged, this, &DistortionView::rebuildScene);
    connect(document_, &Document::tracksChanged, this, &DistortionView::updateTracks);
    connect(document_, &Document::fitFinished, this, &DistortionView::updateFit);
    connect(document_, &Document::trustMapChanged, this, &DistortionView::updateTrustMap);
    // The document computes the trust map only while someone shows it.
    document_->setTrustMapEnabled(layerVisible(TrustMap));
  }
  rebuildScene();
  resetCamera();
}

DistortionView::SceneLayer& DistortionView::sceneLayer(int layer) {
  return *std::find_if(layers_.begin(), layers_.end(), [layer](const SceneLayer& l) { return l.layer == layer; });
}

const DistortionView::SceneLayer& DistortionView::sceneLayer(int layer) const {
  return *std::find_if(layers_.begin(), layers_.end(), [layer](const SceneLayer& l) { return l.layer == layer; });
}

bool DistortionView::layerVisible(Layer layer) const { return sceneLayer(layer).visible; }

void DistortionView::setLayerVisible(Layer layer, bool visible) {
  sceneLayer(layer).visible = visible;
  if (layer == TrustMap && document_) document_->setTrustMapEnabled(visible);
  applyVisibility();
  requestRender();
}

// Each layer shows its props when it is toggled on and has something to show.
void DistortionView::applyVisibility() {
  for (const SceneLayer& l : layers_) (this->*l.show)(l.visible);
  placeColourBars();
  showLegend();
}

// The legend lists what is shown, top down without gaps.
void DistortionView::showLegend() {
  vtkActor* const follows[10] = {measured_,  true_,       arrows_,       otherLattice_, rawTracks_,
                                 rawTracks_, rawTracks_, orientation_, trustHull_,    trustFold_};
  int row = 0;
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const bool shown = follows[i]->GetVisibility() != 0;
    legend_[i]->SetVisibility(shown);
    if (shown) legend_[i]->SetPosition(0.015, 0.95 - 0.042 * row++);
  }
}

void DistortionView::placeColourBars() {
  // Bars from the right edge inwards: the error arrows' (where it always was), then the
  // orientation glyphs' and the trust map's, each in the next free place.
  double x = 0.89;
  for (vtkScalarBarActor* bar : {errorBar_.GetPointer(), orientBar_.GetPointer(), trustBar_.GetPointer()}) {
    if (!bar->GetVisibility()) continue;
    bar->SetPosition(x, 0.06);
    x -= 0.105;
  }
}

void DistortionView::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  const Snapshot* snap = document_ ? document_->snapshot() : nullptr;
  if (snap) {
    double b[6];
    axes_->GetBounds(b);
    const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
    // Oblique view from the front right, z up, like the paper's figures.
    cam->SetFocalPoint(c);
    cam->SetPosition(c[0] + 1.3, c[1] - 2.2, c[2] + 1.1);
    cam->SetViewUp(0, 0, 1);
    renderer_->ResetCamera(b);
    cam->Zoom(0.95);
  }
  requestRender();
}

// A queued call, not a zero timer: it runs before the window's repaint (a low-priority
// posted event) that the other widgets' changes of the same fit ask for, so one
// composition of the window shows them all and the new render.
void DistortionView::requestRender() {
  interactivePending_ = false;  // another change of the same turn wants full quality
  if (renderPending_) return;
  renderPending_ = true;
  QMetaObject::invokeMethod(this, &DistortionView::renderNow, Qt::QueuedConnection);
}

// A render already queued for another change stays at full quality.
void DistortionView::requestInteractiveRender() {
  const bool queued = renderPending_, interactive = interactivePending_;
  requestRender();
  interactivePending_ = !queued || interactive;
}

// The render window's frame asks the widget for a paint, which shows this render without
// rendering again (QVTKOpenGLNativeWidget's paintGL); update() covers a window that
// cannot render yet (not shown), whose first paint renders. An interactive render turns
// multisampling off for itself only: every other render (a screenshot, a first paint, a
// camera move) keeps the window's setting.
void DistortionView::renderNow() {
  if (!renderPending_) return;  // renderImage() rendered meanwhile
  renderPending_ = false;
  const bool interactive = interactivePending_;
  interactivePending_ = false;
  if (interactive) still_.start();
  else still_.stop();  // this render is the still one
  if (window_) {
    const int samples = window_->GetMultiSamples();
    if (interactive) window_->SetMultiSamples(0);
    window_->Render();
    window_->SetMultiSamples(samples);
  }
  update();
}

QImage DistortionView::renderImage() {
  renderPending_ = false;  // this render shows everything asked for so far
  interactivePending_ = false;
  still_.stop();  // and at full quality
  window_->Render();
  return grabFramebuffer().convertToFormat(QImage::Format_RGB32);
}

int DistortionView::pickNode(const QPoint& pos) {
  if (!document_ || !document_->snapshot()) return -1;
  const double dpr = devicePixelRatioF();
  const double x = pos.x() * dpr;
  const double y = (height() - pos.y() - 1) * dpr;
  if (picker_->Pick(x, y, 0.0, renderer_) == 0) return -1;
  const vtkIdType id = picker_->GetPointId();
  if (id < 0 || static_cast<std::size_t>(id) >= document_->snapshot()->nodes.size()) return -1;
  return static_cast<int>(id);
}

void DistortionView::setPickedNode(int index) {
  picked_ = index;
  rebuildScene();
}

void DistortionView::mousePressEvent(QMouseEvent* event) {
  pressPos_ = event->pos();
  QVTKOpenGLNativeWidget::mousePressEvent(event);
}

void DistortionView::mouseReleaseEvent(QMouseEvent* event) {
  QVTKOpenGLNativeWidget::mouseReleaseEvent(event);
  // A click (not a drag) picks the node under the cursor.
  if (event->button() == Qt::LeftButton && (event->pos() - pressPos_).manhattanLength() <= 3) {
    const int node = pickNode(event->pos());
    if (node >= 0) {
      setPickedNode(node);
      emit nodePicked(node);
    }
  }
}

}  // namespace fieldcal::ui
