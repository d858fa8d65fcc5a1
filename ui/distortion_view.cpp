#include "distortion_view.h"

#include <QMouseEvent>

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCubeAxesActor.h>
#include <vtkCubeSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGlyph3D.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkLookupTable.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPointPicker.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

#include "document.h"
#include "layer_keys.h"
#include "scene_builders.h"

namespace fieldcal::ui {

namespace {

vtkSmartPointer<vtkActor> makeActor(double r, double g, double b, double width = 1.0) {
  auto actor = vtkSmartPointer<vtkActor>::New();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->ScalarVisibilityOff();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  actor->GetProperty()->SetLineWidth(static_cast<float>(width));
  actor->PickableOff();
  return actor;
}

void setInput(vtkActor* actor, vtkPolyData* data) {
  vtkPolyDataMapper::SafeDownCast(actor->GetMapper())->SetInputData(data);
}

vtkSmartPointer<vtkLookupTable> makeLut() {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetHueRange(0.667, 0.0);  // blue (small) -> red (large)
  lut->SetSaturationRange(0.85, 0.85);
  lut->SetValueRange(0.9, 0.9);
  lut->SetNumberOfTableValues(256);
  lut->Build();
  return lut;
}

vtkSmartPointer<vtkScalarBarActor> makeBar(vtkLookupTable* lut, double x) {
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(lut);
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%.3g");
  bar->SetPosition(x, 0.06);
  bar->SetWidth(0.075);
  bar->SetHeight(0.55);
  bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* tp : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
    tp->SetColor(0.1, 0.1, 0.1);
    tp->ShadowOff();
    tp->ItalicOff();
    tp->SetFontSize(13);
  }
  bar->GetTitleTextProperty()->BoldOn();
  return bar;
}

}  // namespace

DistortionView::DistortionView(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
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

  measured_ = makeActor(0.10, 0.22, 0.55, 2.0);
  measured_->GetProperty()->SetPointSize(7.0f);
  measured_->GetProperty()->RenderPointsAsSpheresOn();
  measured_->PickableOn();
  true_ = makeActor(0.15, 0.55, 0.55, 1.5);  // faint teal: apart from the grey grid
  true_->GetProperty()->SetOpacity(0.4);
  true_->GetProperty()->SetPointSize(3.0f);

  errorLut_ = makeLut();
  glyphs_ = vtkSmartPointer<vtkGlyph3D>::New();
  auto arrow = vtkSmartPointer<vtkArrowSource>::New();
  arrow->SetTipResolution(12);
  arrow->SetShaftResolution(8);
  arrow->SetShaftRadius(0.035);
  arrow->SetTipRadius(0.1);
  arrow->SetTipLength(0.28);
  glyphs_->SetSourceConnection(arrow->GetOutputPort());
  glyphs_->SetVectorModeToUseVector();
  glyphs_->SetScaleModeToScaleByVector();
  glyphs_->SetColorModeToColorByScalar();
  glyphs_->OrientOn();
  glyphs_->SetScaleFactor(1.0);  // an arrow is exactly as long as the error
  arrows_ = vtkSmartPointer<vtkActor>::New();
  auto arrowMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  arrowMapper->SetInputConnection(glyphs_->GetOutputPort());
  arrowMapper->SetLookupTable(errorLut_);
  arrowMapper->SetScalarModeToUsePointData();
  arrowMapper->ScalarVisibilityOn();
  arrows_->SetMapper(arrowMapper);
  arrows_->PickableOff();
  errorBar_ = makeBar(errorLut_, 0.89);

  // Orientation error: chunky arrows along the rotation axis, pale to dark violet by angle.
  orientLut_ = makeLut();
  orientLut_->SetHueRange(0.76, 0.76);
  orientLut_->SetSaturationRange(0.3, 1.0);
  orientLut_->SetValueRange(0.95, 0.45);
  orientLut_->Build();
  orientGlyphs_ = vtkSmartPointer<vtkGlyph3D>::New();
  auto axisArrow = vtkSmartPointer<vtkArrowSource>::New();
  axisArrow->SetTipResolution(12);
  axisArrow->SetShaftResolution(8);
  axisArrow->SetShaftRadius(0.07);
  axisArrow->SetTipRadius(0.17);
  axisArrow->SetTipLength(0.35);
  orientGlyphs_->SetSourceConnection(axisArrow->GetOutputPort());
  orientGlyphs_->SetVectorModeToUseVector();
  orientGlyphs_->SetScaleModeToScaleByVector();
  orientGlyphs_->SetColorModeToColorByScalar();
  orientGlyphs_->OrientOn();
  orientGlyphs_->SetScaleFactor(1.0);  // the builder scales the vectors
  orientation_ = vtkSmartPointer<vtkActor>::New();
  auto orientMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  orientMapper->SetInputConnection(orientGlyphs_->GetOutputPort());
  orientMapper->SetLookupTable(orientLut_);
  orientMapper->SetScalarModeToUsePointData();
  orientMapper->ScalarVisibilityOn();
  orientation_->SetMapper(orientMapper);
  orientation_->PickableOff();
  orientBar_ = makeBar(orientLut_, 0.80);
  orientBar_->SetTitle("orientation\nerror (deg)");

  // Trust map: the slice green (small estimated error) to red (large), a little
  // translucent; the hull boundary black, folds magenta.
  trustLut_ = makeLut();
  trustLut_->SetHueRange(0.33, 0.0);
  trustLut_->SetSaturationRange(0.75, 0.85);
  trustLut_->SetValueRange(0.85, 0.95);
  trustLut_->Build();
  trustSurface_ = makeActor(1, 1, 1);
  auto trustMapper = vtkPolyDataMapper::SafeDownCast(trustSurface_->GetMapper());
  trustMapper->SetLookupTable(trustLut_);
  trustMapper->SetScalarModeToUsePointData();
  trustMapper->InterpolateScalarsBeforeMappingOn();
  trustMapper->ScalarVisibilityOn();
  trustSurface_->GetProperty()->SetOpacity(0.85);
  trustSurface_->GetProperty()->SetAmbient(0.35);
  trustSurface_->GetProperty()->SetDiffuse(0.65);
  trustHull_ = makeActor(0.05, 0.05, 0.05, 3.0);
  trustFold_ = makeActor(0.80, 0.0, 0.80, 3.0);
  trustFoldSamples_ = makeActor(0.80, 0.0, 0.80);
  trustFoldSamples_->GetProperty()->SetPointSize(5.0f);
  trustBar_ = makeBar(trustLut_, 0.68);

  rawTracks_ = makeActor(0.90, 0.45, 0.05, 2.5);
  correctedTracks_ = makeActor(0.05, 0.60, 0.20, 2.5);
  trueTracks_ = makeActor(0.05, 0.05, 0.05, 2.0);
  // Corrected readings that cannot be trusted (outside the hull or in a fold).
  untrusted_ = makeActor(0.85, 0.0, 0.0);
  untrusted_->GetProperty()->SetPointSize(8.0f);
  untrusted_->GetProperty()->RenderPointsAsSpheresOn();

  otherLattice_ = makeActor(0.80, 0.10, 0.60, 1.5);
  otherLattice_->GetProperty()->SetPointSize(5.0f);
  otherLattice_->GetProperty()->RenderPointsAsSpheresOn();
  diffLut_ = makeLut();
  // Heat scale (pale yellow -> dark red) for the differences, apart from A's blue and B's magenta.
  diffLut_->SetHueRange(0.16, 0.0);
  diffLut_->SetSaturationRange(0.45, 1.0);
  diffLut_->SetValueRange(1.0, 0.6);
  diffLut_->Build();
  links_ = makeActor(0, 0, 0, 4.0);
  auto linkMapper = vtkPolyDataMapper::SafeDownCast(links_->GetMapper());
  linkMapper->SetLookupTable(diffLut_);
  linkMapper->SetScalarModeToUseCellData();
  linkMapper->ScalarVisibilityOn();
  diffBar_ = makeBar(diffLut_, 0.015);
  diffNodes_ = makeActor(0, 0, 0);
  diffNodes_->GetProperty()->SetPointSize(11.0f);
  diffNodes_->GetProperty()->RenderPointsAsSpheresOn();
  auto diffMapper = vtkPolyDataMapper::SafeDownCast(diffNodes_->GetMapper());
  diffMapper->SetLookupTable(diffLut_);
  diffMapper->SetScalarModeToUsePointData();
  diffMapper->ScalarVisibilityOn();

  // Legend (top left): what each colour and line style is.
  const char* legend[8] = {"-----  measured lattice (tracker space)", "-----  true lattice",
                           "-----  comparison snapshot B", "- - -  raw tracker readings",
                           "-  .  -  corrected readings", "-----  true line",
                           "-----  hull of the nodes (trust map)", "-----  fold (trust map)"};
  const double colors[8][3] = {{0.10, 0.22, 0.55}, {0.15, 0.55, 0.55}, {0.80, 0.10, 0.60},
                               {0.90, 0.45, 0.05}, {0.05, 0.60, 0.20}, {0.05, 0.05, 0.05},
                               {0.05, 0.05, 0.05}, {0.80, 0.0, 0.80}};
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

  transmitter_ = makeActor(0.85, 0.1, 0.1);
  transmitterLabel_ = vtkSmartPointer<vtkBillboardTextActor3D>::New();
  transmitterLabel_->SetInput("transmitter");
  transmitterLabel_->GetTextProperty()->SetColor(0.7, 0.05, 0.05);
  transmitterLabel_->GetTextProperty()->SetFontSize(14);
  transmitterLabel_->GetTextProperty()->SetJustificationToCentered();
  transmitterLabel_->PickableOff();
  highlight_ = makeActor(1.0, 0.85, 0.0);
  highlight_->GetProperty()->SetOpacity(0.75);
  pickLabel_ = vtkSmartPointer<vtkBillboardTextActor3D>::New();
  pickLabel_->GetTextProperty()->SetColor(0.0, 0.0, 0.0);
  pickLabel_->GetTextProperty()->SetBackgroundColor(1.0, 0.9, 0.3);
  pickLabel_->GetTextProperty()->SetBackgroundOpacity(0.85);
  pickLabel_->GetTextProperty()->SetFontSize(14);
  pickLabel_->GetTextProperty()->BoldOn();
  pickLabel_->GetTextProperty()->SetJustificationToCentered();
  pickLabel_->PickableOff();

  axes_ = vtkSmartPointer<vtkCubeAxesActor>::New();
  axes_->SetCamera(renderer_->GetActiveCamera());
  axes_->SetFlyModeToOuterEdges();
  axes_->SetGridLineLocation(vtkCubeAxesActor::VTK_GRID_LINES_FURTHEST);
  axes_->DrawXGridlinesOn();
  axes_->DrawYGridlinesOn();
  axes_->DrawZGridlinesOn();
  axes_->SetScreenSize(12.0);
  axes_->SetLabelOffset(12.0);
  axes_->SetTitleOffset(18.0);
  for (int i = 0; i < 3; ++i) {
    axes_->GetTitleTextProperty(i)->SetColor(0.15, 0.15, 0.15);
    axes_->GetLabelTextProperty(i)->SetColor(0.25, 0.25, 0.25);
  }
  for (vtkProperty* p : {axes_->GetXAxesLinesProperty(), axes_->GetYAxesLinesProperty(), axes_->GetZAxesLinesProperty()})
    p->SetColor(0.3, 0.3, 0.3);
  for (vtkProperty* p : {axes_->GetXAxesGridlinesProperty(), axes_->GetYAxesGridlinesProperty(), axes_->GetZAxesGridlinesProperty()}) {
    p->SetColor(0.7, 0.72, 0.76);
  }
  axes_->PickableOff();

  for (vtkProp* prop : {static_cast<vtkProp*>(axes_), static_cast<vtkProp*>(true_),
                        static_cast<vtkProp*>(measured_), static_cast<vtkProp*>(arrows_),
                        static_cast<vtkProp*>(trueTracks_), static_cast<vtkProp*>(rawTracks_),
                        static_cast<vtkProp*>(correctedTracks_), static_cast<vtkProp*>(untrusted_), static_cast<vtkProp*>(otherLattice_),
                        static_cast<vtkProp*>(links_), static_cast<vtkProp*>(diffNodes_),
                        static_cast<vtkProp*>(transmitter_),
                        static_cast<vtkProp*>(transmitterLabel_), static_cast<vtkProp*>(highlight_), static_cast<vtkProp*>(pickLabel_),
                        static_cast<vtkProp*>(errorBar_), static_cast<vtkProp*>(diffBar_),
                        static_cast<vtkProp*>(orientation_), static_cast<vtkProp*>(trustSurface_),
                        static_cast<vtkProp*>(trustHull_), static_cast<vtkProp*>(trustFold_),
                        static_cast<vtkProp*>(trustFoldSamples_), static_cast<vtkProp*>(orientBar_),
                        static_cast<vtkProp*>(trustBar_)}) {
    renderer_->AddViewProp(prop);
  }
  for (auto& t : legend_) renderer_->AddViewProp(t);

  picker_ = vtkSmartPointer<vtkPointPicker>::New();
  picker_->SetTolerance(0.015);
  picker_->PickFromListOn();
  picker_->AddPickList(measured_);

  for (std::size_t i = 0; i < visible_.size(); ++i) visible_[i] = kLayerDefaultVisible[i];
  rebuildScene();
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
    connect(document_, &Document::fitFinished, this, &DistortionView::updateTracks);
    connect(document_, &Document::trustMapChanged, this, &DistortionView::updateTrustMap);
    // The document computes the trust map only while someone shows it.
    document_->setTrustMapEnabled(layerVisible(TrustMap));
  }
  rebuildScene();
  resetCamera();
}

void DistortionView::setLayerVisible(Layer layer, bool visible) {
  visible_[static_cast<std::size_t>(layer)] = visible;
  if (layer == TrustMap && document_) document_->setTrustMapEnabled(visible);
  applyVisibility();
  requestRender();
}

void DistortionView::applyVisibility() {
  const Snapshot* snap = document_ ? document_->snapshot() : nullptr;
  const bool hasSnap = snap != nullptr;
  const bool hasTracks = document_ && document_->tracks();
  const bool hasCmp = document_ && document_->comparison();
  measured_->SetVisibility(hasSnap && layerVisible(MeasuredLattice));
  true_->SetVisibility(hasSnap && layerVisible(TrueLattice));
  arrows_->SetVisibility(hasSnap && layerVisible(ErrorVectors));
  errorBar_->SetVisibility(hasSnap && layerVisible(ErrorVectors));
  const bool tracks = hasTracks && layerVisible(Tracks);
  rawTracks_->SetVisibility(tracks);
  trueTracks_->SetVisibility(tracks);
  const bool hasOrientation = hasSnap && snap->hasOrientation();
  orientation_->SetVisibility(hasOrientation && layerVisible(OrientationErrors));
  orientBar_->SetVisibility(hasOrientation && layerVisible(OrientationErrors));
  const auto trust = document_ ? document_->trustMap() : nullptr;
  const bool trustShown = hasSnap && layerVisible(TrustMap) && trust && trust->ok();
  trustSurface_->SetVisibility(trustShown);
  trustBar_->SetVisibility(trustShown);
  const bool hullShown = trustShown && trustHull_->GetMapper()->GetInput() &&
                         trustHull_->GetMapper()->GetInput()->GetNumberOfCells() > 0;
  const bool foldShown = trustShown && trust->foldFraction > 0.0;
  trustHull_->SetVisibility(hullShown);
  trustFold_->SetVisibility(foldShown);
  trustFoldSamples_->SetVisibility(foldShown);
  placeColourBars();
  const bool shown[8] = {measured_->GetVisibility() != 0, true_->GetVisibility() != 0,
                         hasCmp && layerVisible(Comparison), tracks, tracks, tracks, hullShown, foldShown};
  int row = 0;
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    legend_[i]->SetVisibility(shown[i]);
    if (shown[i]) legend_[i]->SetPosition(0.015, 0.95 - 0.042 * row++);
  }
  const auto state = document_ ? document_->fitState() : nullptr;
  correctedTracks_->SetVisibility(tracks && state && state->ok());
  untrusted_->SetVisibility(tracks && state && state->ok() && state->tracksOutside + state->tracksInFold > 0);
  otherLattice_->SetVisibility(hasCmp && layerVisible(Comparison));
  links_->SetVisibility(hasCmp && layerVisible(Comparison));
  diffNodes_->SetVisibility(hasCmp && layerVisible(Comparison));
  diffBar_->SetVisibility(hasCmp && layerVisible(Comparison));
  axes_->SetVisibility(hasSnap && layerVisible(Axes));
  const bool tx = hasSnap && snap->transmitter.has_value() && layerVisible(Transmitter);
  transmitter_->SetVisibility(tx);
  transmitterLabel_->SetVisibility(tx);
  highlight_->SetVisibility(hasSnap && picked_ >= 0);
  pickLabel_->SetVisibility(hasSnap && picked_ >= 0);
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

void DistortionView::updateTrustMap() {
  const auto trust = document_ ? document_->trustMap() : nullptr;
  if (trust && trust->ok()) {
    auto slice = makeTrustSlicePolyData(*trust->slice);
    setInput(trustSurface_, slice);
    // Colours span this slice's own values: the nodes' largest leave-one-out error is
    // usually a corner's, far above anything inside, and would leave the slice one colour.
    const auto& est = trust->slice->estimatedError;
    const double top = est.empty() ? 0.0 : *std::max_element(est.begin(), est.end());
    double range[2] = {0.0, std::max(top, 1e-12)};
    trustLut_->SetTableRange(range);
    trustSurface_->GetMapper()->SetScalarRange(range);
    const double h = document_->nodeSpacing();
    setInput(trustHull_, makeSliceContour(slice, "outside_distance", kHullContourFraction * h));
    setInput(trustFold_, makeSliceContour(slice, "fold", 0.5));
    setInput(trustFoldSamples_, makeFoldSamples(*trust->slice));
    trustBar_->SetTitle(QStringLiteral("estimated\nerror (%1)").arg(document_->unitName()).toUtf8().constData());
  }
  applyVisibility();
  requestRender();
}

void DistortionView::rebuildScene() {
  const Snapshot* snap = document_ ? document_->snapshot() : nullptr;
  if (snap && !snap->nodes.empty()) {
    const QString unit = document_->unitName();
    setInput(measured_, makeLattice(*snap, LatticeSide::Measured));
    setInput(true_, makeLattice(*snap, LatticeSide::True));
    auto vectors = makeErrorVectors(*snap);
    glyphs_->SetInputData(vectors);
    double range[2];
    vectors->GetPointData()->GetScalars()->GetRange(range);
    range[0] = 0.0;
    if (!(range[1] > 0.0)) range[1] = 1.0;
    errorLut_->SetTableRange(range);
    arrows_->GetMapper()->SetScalarRange(range);
    errorBar_->SetTitle(QStringLiteral("error (%1)").arg(unit).toUtf8().constData());

    if (snap->hasOrientation()) {
      auto orient = makeOrientationErrors(*snap, 0.6 * document_->nodeSpacing());
      orientGlyphs_->SetInputData(orient);
      double deg[2];
      orient->GetPointData()->GetScalars()->GetRange(deg);
      deg[0] = 0.0;
      if (!(deg[1] > 0.0)) deg[1] = 1.0;
      orientLut_->SetTableRange(deg);
      orientation_->GetMapper()->SetScalarRange(deg);
    }

    // Bounds of both lattices; dashes and markers scale with the site.
    double b[6];
    measured_->GetMapper()->GetInput()->GetBounds(b);
    double tb[6];
    true_->GetMapper()->GetInput()->GetBounds(tb);
    for (int i = 0; i < 3; ++i) {
      b[2 * i] = std::min(b[2 * i], tb[2 * i]);
      b[2 * i + 1] = std::max(b[2 * i + 1], tb[2 * i + 1]);
    }
    const double diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                                  (b[5] - b[4]) * (b[5] - b[4]));
    dash_ = std::max(diag * 0.012, 1e-9);
    axes_->SetBounds(b);
    axes_->SetXTitle(QStringLiteral("x (%1)").arg(unit).toUtf8().constData());
    axes_->SetYTitle(QStringLiteral("y (%1)").arg(unit).toUtf8().constData());
    axes_->SetZTitle(QStringLiteral("z (%1)").arg(unit).toUtf8().constData());

    if (snap->transmitter) {
      auto cube = vtkSmartPointer<vtkCubeSource>::New();
      const Eigen::Vector3d t = *snap->transmitter;
      cube->SetCenter(t.x(), t.y(), t.z());
      const double s = diag * 0.025;
      cube->SetXLength(s);
      cube->SetYLength(s);
      cube->SetZLength(s);
      cube->Update();
      setInput(transmitter_, cube->GetOutput());
      transmitterLabel_->SetPosition(t.x(), t.y(), t.z() + s * 1.5);
    }

    const Snapshot* other = document_->comparisonSnapshot();
    const SnapshotComparison* cmp = document_->comparison();
    if (other && cmp) {
      setInput(otherLattice_, makeLattice(*other, LatticeSide::Measured, unitFactor(other->unit, snap->unit)));
      auto links = makeComparisonLinks(*snap, *other, *cmp);
      setInput(links_, links);
      setInput(diffNodes_, makeComparisonNodes(*snap, *other, *cmp));
      double dr[2] = {0.0, std::max(cmp->stats.max, 1e-12)};
      diffLut_->SetTableRange(dr);
      links_->GetMapper()->SetScalarRange(dr);
      diffNodes_->GetMapper()->SetScalarRange(dr);
      diffBar_->SetTitle(QStringLiteral("|A-B| (%1)").arg(unit).toUtf8().constData());
    }
    if (picked_ >= 0 && static_cast<std::size_t>(picked_) < snap->nodes.size()) {
      auto sphere = vtkSmartPointer<vtkSphereSource>::New();
      const Eigen::Vector3d& p = snap->nodes[static_cast<std::size_t>(picked_)].measPos;
      sphere->SetCenter(p.x(), p.y(), p.z());
      sphere->SetRadius(diag * 0.02);
      sphere->SetThetaResolution(24);
      sphere->SetPhiResolution(16);
      sphere->Update();
      setInput(highlight_, sphere->GetOutput());
      pickLabel_->SetInput(QStringLiteral("node %1").arg(picked_).toUtf8().constData());
      pickLabel_->SetPosition(p.x(), p.y(), p.z() + diag * 0.035);
    }
  }
  updateTrustMap();
  updateTracks();
}

void DistortionView::updateTracks() {
  const TrackSet* tracks = document_ ? document_->tracks() : nullptr;
  if (tracks) {
    setInput(rawTracks_, makeRawTracks(*tracks, DashStyle::Dashed, dash_));
    setInput(trueTracks_, makeTrueTrackLines(*tracks));
    const auto state = document_->fitState();
    if (state && state->ok()) {
      setInput(correctedTracks_, makePolylines(state->correctedTracks, DashStyle::DashDot, dash_));
      std::vector<Eigen::Vector3d> flagged;
      for (std::size_t t = 0; t < state->trackQuality.size() && t < state->correctedTracks.size(); ++t)
        for (std::size_t i = 0; i < state->trackQuality[t].size() && i < state->correctedTracks[t].size(); ++i)
          if (state->trackQuality[t][i].outsideDistance > 0.0 || state->trackQuality[t][i].fold)
            flagged.push_back(state->correctedTracks[t][i]);
      setInput(untrusted_, makePointSet(flagged));
    }
  }
  applyVisibility();
  requestRender();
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

void DistortionView::requestRender() {
  if (window_) window_->Render();
  update();
}

QImage DistortionView::renderImage() {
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
