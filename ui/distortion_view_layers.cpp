// The 3D view's layers, one table row each (DistortionView::layerTable): for every layer
// how its props are made, filled from the document and shown. The scene builders
// (scene_builders.h) turn the core's data into the props' vtkPolyData.
#include "distortion_view.h"

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCubeAxesActor.h>
#include <vtkCubeSource.h>
#include <vtkDataArray.h>
#include <vtkGlyph3D.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "document.h"
#include "layer_keys.h"
#include "scene_builders.h"

namespace fieldcal::ui {

// The snapshot being shown, with the extent of both its lattices: the dashes, the
// transmitter and the pick marker scale with the site.
struct DistortionView::Site {
  const Snapshot& snap;
  QString unit;
  double bounds[6];  // of the measured and the true nodes
  double diag;       // the bounds' diagonal
};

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

// An actor drawing `source`'s glyphs coloured by their scalars through `lut`.
vtkSmartPointer<vtkActor> makeGlyphActor(vtkGlyph3D* glyphs, vtkLookupTable* lut) {
  auto actor = vtkSmartPointer<vtkActor>::New();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(glyphs->GetOutputPort());
  mapper->SetLookupTable(lut);
  mapper->SetScalarModeToUsePointData();
  mapper->ScalarVisibilityOn();
  actor->SetMapper(mapper);
  actor->PickableOff();
  return actor;
}

// Arrows scaled and oriented by the input's vectors, coloured by its scalars.
vtkSmartPointer<vtkGlyph3D> makeArrowGlyphs(double shaftRadius, double tipRadius, double tipLength) {
  auto arrow = vtkSmartPointer<vtkArrowSource>::New();
  arrow->SetTipResolution(12);
  arrow->SetShaftResolution(8);
  arrow->SetShaftRadius(shaftRadius);
  arrow->SetTipRadius(tipRadius);
  arrow->SetTipLength(tipLength);
  auto glyphs = vtkSmartPointer<vtkGlyph3D>::New();
  glyphs->SetSourceConnection(arrow->GetOutputPort());
  glyphs->SetVectorModeToUseVector();
  glyphs->SetScaleModeToScaleByVector();
  glyphs->SetColorModeToColorByScalar();
  glyphs->OrientOn();
  glyphs->SetScaleFactor(1.0);
  return glyphs;
}

void setInput(vtkActor* actor, vtkPolyData* data) {
  vtkPolyDataMapper::SafeDownCast(actor->GetMapper())->SetInputData(data);
}

// Colours `actor` by its input's scalars through `lut`.
void colourByScalars(vtkActor* actor, vtkLookupTable* lut, bool cellData) {
  auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
  mapper->SetLookupTable(lut);
  if (cellData) mapper->SetScalarModeToUseCellData();
  else mapper->SetScalarModeToUsePointData();
  mapper->ScalarVisibilityOn();
}

vtkSmartPointer<vtkLookupTable> makeLut(double hue0 = 0.667, double hue1 = 0.0, double sat0 = 0.85,
                                        double sat1 = 0.85, double val0 = 0.9, double val1 = 0.9) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetHueRange(hue0, hue1);  // by default blue (small) -> red (large)
  lut->SetSaturationRange(sat0, sat1);
  lut->SetValueRange(val0, val1);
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

vtkSmartPointer<vtkBillboardTextActor3D> makeLabel(double r, double g, double b) {
  auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
  label->GetTextProperty()->SetColor(r, g, b);
  label->GetTextProperty()->SetFontSize(14);
  label->GetTextProperty()->SetJustificationToCentered();
  label->PickableOff();
  return label;
}

// The scalars' range from 0, [0, 1] when they are all 0.
void scalarRangeFromZero(vtkPolyData* data, double range[2]) {
  data->GetPointData()->GetScalars()->GetRange(range);
  range[0] = 0.0;
  if (!(range[1] > 0.0)) range[1] = 1.0;
}

QByteArray utf8(const QString& s) { return s.toUtf8(); }

qint64 steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::vector<DistortionView::SceneLayer> DistortionView::layerTable() {
  using V = DistortionView;
  auto row = [](int layer, void (V::*c)(SceneLayer&), void (V::*f)(const Site*), void (V::*s)(bool)) {
    SceneLayer l;
    l.layer = layer;
    l.create = c;
    l.fill = f;
    l.show = s;
    l.visible = layer == kPickMarker || kLayerDefaultVisible[layer];
    return l;
  };
  // In drawing order: VTK draws the props in the order they were added, which decides
  // how the translucent ones (the true lattice, the pick marker, the trust slice) blend
  // where they overlap.
  return {
      row(Axes, &V::createAxes, &V::fillAxes, &V::showAxes),
      row(TrueLattice, &V::createTrueLattice, &V::fillTrueLattice, &V::showTrueLattice),
      row(MeasuredLattice, &V::createMeasuredLattice, &V::fillMeasuredLattice, &V::showMeasuredLattice),
      row(ErrorVectors, &V::createErrorVectors, &V::fillErrorVectors, &V::showErrorVectors),
      row(Tracks, &V::createTracks, &V::fillTracks, &V::showTracks),
      row(Comparison, &V::createComparison, &V::fillComparison, &V::showComparison),
      row(Transmitter, &V::createTransmitter, &V::fillTransmitter, &V::showTransmitter),
      row(kPickMarker, &V::createPickMarker, &V::fillPickMarker, &V::showPickMarker),
      row(OrientationErrors, &V::createOrientationErrors, &V::fillOrientationErrors, &V::showOrientationErrors),
      row(TrustMap, &V::createTrustMap, &V::fillTrustMap, &V::showTrustMap),
  };
}

// --- filling from the document

void DistortionView::rebuildScene() {
  const Snapshot* snap = document_ ? document_->snapshot() : nullptr;
  std::optional<Site> site;
  if (snap && !snap->nodes.empty()) {
    site.emplace(Site{*snap, document_->unitName(), {}, 0.0});
    double* b = site->bounds;
    for (int i = 0; i < 3; ++i) {
      b[2 * i] = snap->nodes.front().measPos[i];
      b[2 * i + 1] = b[2 * i];
    }
    for (const SnapshotNode& n : snap->nodes) {
      for (int i = 0; i < 3; ++i) {
        b[2 * i] = std::min({b[2 * i], n.measPos[i], n.truePos[i]});
        b[2 * i + 1] = std::max({b[2 * i + 1], n.measPos[i], n.truePos[i]});
      }
    }
    // A planar snapshot (a board, a desk) is thin across its plane: give the axes a box
    // a tenth of the site's size deep, or their labels pile up on one spot.
    const double extent = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
    for (int i = 0; i < 3; ++i) {
      const double pad = 0.05 * extent - (b[2 * i + 1] - b[2 * i]) / 2;
      if (pad > 0) {
        b[2 * i] -= pad;
        b[2 * i + 1] += pad;
      }
    }
    site->diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                           (b[5] - b[4]) * (b[5] - b[4]));
    dash_ = std::max(site->diag * 0.012, 1e-9);  // dashes scale with the site
  }
  for (SceneLayer& l : layers_) (this->*l.fill)(site ? &*site : nullptr);
  applyVisibility();
  requestRender();
}

void DistortionView::updateTracks() {
  fillTracks(nullptr);
  applyVisibility();
  requestRender();
}

// A new fit changes only the corrected tracks and their untrusted readings: their data
// are refilled in place (the raw and true lines, the lattices and the error vectors stay
// as they are), and one render is asked for.
void DistortionView::updateFit() {
  const qint64 received = steadyNs();
  fillFitTracks();
  applyVisibility();
  const auto state = document_ ? document_->fitState() : nullptr;
  fitTiming_ = {state ? state->generation : 0, received, steadyNs()};
  requestInteractiveRender();
}

void DistortionView::updateTrustMap() {
  fillTrustMap(nullptr);
  applyVisibility();
  requestRender();
}

// --- axes with units and a grid

void DistortionView::createAxes(SceneLayer& l) {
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
  for (vtkProperty* p : {axes_->GetXAxesGridlinesProperty(), axes_->GetYAxesGridlinesProperty(), axes_->GetZAxesGridlinesProperty()})
    p->SetColor(0.7, 0.72, 0.76);
  axes_->PickableOff();
  l.props = {axes_};
}

void DistortionView::fillAxes(const Site* site) {
  if (!site) return;
  axes_->SetBounds(site->bounds);
  axes_->SetXTitle(utf8(QStringLiteral("x (%1)").arg(site->unit)).constData());
  axes_->SetYTitle(utf8(QStringLiteral("y (%1)").arg(site->unit)).constData());
  axes_->SetZTitle(utf8(QStringLiteral("z (%1)").arg(site->unit)).constData());
}

void DistortionView::showAxes(bool toggled) {
  axes_->SetVisibility(document_ && document_->snapshot() && toggled);
}

// --- the true lattice, faint teal (apart from the grey grid)

void DistortionView::createTrueLattice(SceneLayer& l) {
  true_ = makeActor(0.15, 0.55, 0.55, 1.5);
  true_->GetProperty()->SetOpacity(0.4);
  true_->GetProperty()->SetPointSize(3.0f);
  l.props = {true_};
}

void DistortionView::fillTrueLattice(const Site* site) {
  if (site) setInput(true_, makeLattice(site->snap, LatticeSide::True));
}

void DistortionView::showTrueLattice(bool toggled) {
  true_->SetVisibility(document_ && document_->snapshot() && toggled);
}

// --- the measured lattice, warped in tracker space; its nodes can be picked

void DistortionView::createMeasuredLattice(SceneLayer& l) {
  measured_ = makeActor(0.10, 0.22, 0.55, 2.0);
  measured_->GetProperty()->SetPointSize(7.0f);
  measured_->GetProperty()->RenderPointsAsSpheresOn();
  measured_->PickableOn();
  l.props = {measured_};
}

void DistortionView::fillMeasuredLattice(const Site* site) {
  if (site) setInput(measured_, makeLattice(site->snap, LatticeSide::Measured));
}

void DistortionView::showMeasuredLattice(bool toggled) {
  measured_->SetVisibility(document_ && document_->snapshot() && toggled);
}

// --- error vectors: arrows exactly as long as the error, coloured by length

void DistortionView::createErrorVectors(SceneLayer& l) {
  errorLut_ = makeLut();
  glyphs_ = makeArrowGlyphs(0.035, 0.1, 0.28);  // an arrow is exactly as long as the error
  arrows_ = makeGlyphActor(glyphs_, errorLut_);
  errorBar_ = makeBar(errorLut_, 0.89);
  l.props = {arrows_};
  l.bar = errorBar_;
}

void DistortionView::fillErrorVectors(const Site* site) {
  if (!site) return;
  auto vectors = makeErrorVectors(site->snap);
  glyphs_->SetInputData(vectors);
  double range[2];
  scalarRangeFromZero(vectors, range);
  if (errorMax_) range[1] = *errorMax_;
  errorLut_->SetTableRange(range);
  arrows_->GetMapper()->SetScalarRange(range);
  errorBar_->SetTitle(utf8(QStringLiteral("error (%1)").arg(site->unit)).constData());
}

void DistortionView::showErrorVectors(bool toggled) {
  const bool on = document_ && document_->snapshot() && toggled;
  arrows_->SetVisibility(on);
  errorBar_->SetVisibility(on);
}

// --- tracks: raw readings dashed, corrected dash-dotted, the true lines solid, and the
// corrected readings that cannot be trusted (outside the hull or in a fold) marked red

void DistortionView::createTracks(SceneLayer& l) {
  rawTracks_ = makeActor(0.90, 0.45, 0.05, 2.5);
  correctedTracks_ = makeActor(0.05, 0.60, 0.20, 2.5);
  trueTracks_ = makeActor(0.05, 0.05, 0.05, 2.0);
  untrusted_ = makeActor(0.85, 0.0, 0.0);
  untrusted_->GetProperty()->SetPointSize(8.0f);
  untrusted_->GetProperty()->RenderPointsAsSpheresOn();
  // What a fit changes has one vtkPolyData each for the view's life, refilled in place.
  correctedData_ = makePolylines({}, DashStyle::DashDot, dash_);
  untrustedData_ = makePointSet({});
  setInput(correctedTracks_, correctedData_);
  setInput(untrusted_, untrustedData_);
  l.props = {trueTracks_, rawTracks_, correctedTracks_, untrusted_};
}

// The tracks are refreshed on their own (updateTracks: tracks opened; updateFit: a new
// fit), with the dash length of the last snapshot.
void DistortionView::fillTracks(const Site*) {
  const TrackSet* tracks = document_ ? document_->tracks() : nullptr;
  if (!tracks) return;
  setInput(rawTracks_, makeRawTracks(*tracks, DashStyle::Dashed, dash_));
  setInput(trueTracks_, makeTrueTrackLines(*tracks));
  fillFitTracks();
}

// The corrected readings, and those of them that cannot be trusted; left as they were
// (and hidden by showTracks) while there is no successful fit.
void DistortionView::fillFitTracks() {
  const auto state = document_ && document_->tracks() ? document_->fitState() : nullptr;
  if (!state || !state->ok()) return;
  fillPolylines(correctedData_, state->correctedTracks, DashStyle::DashDot, dash_);
  std::vector<Eigen::Vector3d> flagged;
  for (std::size_t t = 0; t < state->trackQuality.size() && t < state->correctedTracks.size(); ++t)
    for (std::size_t i = 0; i < state->trackQuality[t].size() && i < state->correctedTracks[t].size(); ++i)
      if (!state->trackQuality[t][i].trusted())
        flagged.push_back(state->correctedTracks[t][i]);
  fillPointSet(untrustedData_, flagged);
}

void DistortionView::showTracks(bool toggled) {
  const bool tracks = document_ && document_->tracks() && toggled;
  rawTracks_->SetVisibility(tracks);
  trueTracks_->SetVisibility(tracks);
  const auto state = document_ ? document_->fitState() : nullptr;
  const bool fitted = tracks && state && state->ok();
  correctedTracks_->SetVisibility(fitted);
  untrusted_->SetVisibility(fitted && state->tracksOutside + state->tracksInFold > 0);
}

// --- comparison: snapshot B's lattice, and per node the difference A-B on a heat scale
// (pale yellow -> dark red), apart from A's blue and B's magenta

void DistortionView::createComparison(SceneLayer& l) {
  otherLattice_ = makeActor(0.80, 0.10, 0.60, 1.5);
  otherLattice_->GetProperty()->SetPointSize(5.0f);
  otherLattice_->GetProperty()->RenderPointsAsSpheresOn();
  diffLut_ = makeLut(0.16, 0.0, 0.45, 1.0, 1.0, 0.6);
  links_ = makeActor(0, 0, 0, 4.0);
  colourByScalars(links_, diffLut_, true);
  diffBar_ = makeBar(diffLut_, 0.015);
  diffNodes_ = makeActor(0, 0, 0);
  diffNodes_->GetProperty()->SetPointSize(11.0f);
  diffNodes_->GetProperty()->RenderPointsAsSpheresOn();
  colourByScalars(diffNodes_, diffLut_, false);
  l.props = {otherLattice_, links_, diffNodes_};
  l.bar = diffBar_;
}

void DistortionView::fillComparison(const Site* site) {
  const Snapshot* other = document_ ? document_->comparisonSnapshot() : nullptr;
  const SnapshotComparison* cmp = document_ ? document_->comparison() : nullptr;
  if (!site || !other || !cmp) return;
  const Snapshot& snap = site->snap;
  setInput(otherLattice_, makeLattice(*other, LatticeSide::Measured, unitFactor(other->unit, snap.unit)));
  setInput(links_, makeComparisonLinks(snap, *other, *cmp));
  setInput(diffNodes_, makeComparisonNodes(snap, *other, *cmp));
  double dr[2] = {0.0, std::max(cmp->stats.max, 1e-12)};
  diffLut_->SetTableRange(dr);
  links_->GetMapper()->SetScalarRange(dr);
  diffNodes_->GetMapper()->SetScalarRange(dr);
  diffBar_->SetTitle(utf8(QStringLiteral("|A-B| (%1)").arg(site->unit)).constData());
}

void DistortionView::showComparison(bool toggled) {
  const bool on = document_ && document_->comparison() && toggled;
  otherLattice_->SetVisibility(on);
  links_->SetVisibility(on);
  diffNodes_->SetVisibility(on);
  diffBar_->SetVisibility(on);
}

// --- the transmitter: a red cube, labelled

void DistortionView::createTransmitter(SceneLayer& l) {
  transmitter_ = makeActor(0.85, 0.1, 0.1);
  transmitterLabel_ = makeLabel(0.7, 0.05, 0.05);
  transmitterLabel_->SetInput("transmitter");
  l.props = {transmitter_, transmitterLabel_};
}

void DistortionView::fillTransmitter(const Site* site) {
  if (!site || !site->snap.transmitter) return;
  auto cube = vtkSmartPointer<vtkCubeSource>::New();
  const Eigen::Vector3d t = *site->snap.transmitter;
  cube->SetCenter(t.x(), t.y(), t.z());
  const double s = site->diag * 0.025;
  cube->SetXLength(s);
  cube->SetYLength(s);
  cube->SetZLength(s);
  cube->Update();
  setInput(transmitter_, cube->GetOutput());
  transmitterLabel_->SetPosition(t.x(), t.y(), t.z() + s * 1.5);
}

void DistortionView::showTransmitter(bool toggled) {
  const Snapshot* snap = document_ ? document_->snapshot() : nullptr;
  const bool on = snap && snap->transmitter.has_value() && toggled;
  transmitter_->SetVisibility(on);
  transmitterLabel_->SetVisibility(on);
}

// --- the picked node: a translucent yellow sphere and its number

void DistortionView::createPickMarker(SceneLayer& l) {
  highlight_ = makeActor(1.0, 0.85, 0.0);
  highlight_->GetProperty()->SetOpacity(0.75);
  pickLabel_ = makeLabel(0.0, 0.0, 0.0);
  pickLabel_->GetTextProperty()->SetBackgroundColor(1.0, 0.9, 0.3);
  pickLabel_->GetTextProperty()->SetBackgroundOpacity(0.85);
  pickLabel_->GetTextProperty()->BoldOn();
  l.props = {highlight_, pickLabel_};
}

void DistortionView::fillPickMarker(const Site* site) {
  if (!site || picked_ < 0 || static_cast<std::size_t>(picked_) >= site->snap.nodes.size()) return;
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  const Eigen::Vector3d& p = site->snap.nodes[static_cast<std::size_t>(picked_)].measPos;
  sphere->SetCenter(p.x(), p.y(), p.z());
  sphere->SetRadius(site->diag * 0.02);
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(16);
  sphere->Update();
  setInput(highlight_, sphere->GetOutput());
  pickLabel_->SetInput(utf8(QStringLiteral("node %1").arg(picked_)).constData());
  pickLabel_->SetPosition(p.x(), p.y(), p.z() + site->diag * 0.035);
}

void DistortionView::showPickMarker(bool) {
  const bool on = document_ && document_->snapshot() && picked_ >= 0;
  highlight_->SetVisibility(on);
  pickLabel_->SetVisibility(on);
}

// --- orientation error: chunky arrows along the rotation axis, pale to dark violet by angle

void DistortionView::createOrientationErrors(SceneLayer& l) {
  orientLut_ = makeLut(0.76, 0.76, 0.3, 1.0, 0.95, 0.45);
  orientGlyphs_ = makeArrowGlyphs(0.07, 0.17, 0.35);  // the builder scales the vectors
  orientation_ = makeGlyphActor(orientGlyphs_, orientLut_);
  orientBar_ = makeBar(orientLut_, 0.80);
  orientBar_->SetTitle("orientation\nerror (deg)");
  l.props = {orientation_};
  l.bar = orientBar_;
}

void DistortionView::fillOrientationErrors(const Site* site) {
  if (!site || !site->snap.hasOrientation()) return;
  auto orient = makeOrientationErrors(site->snap, 0.6 * document_->nodeSpacing());
  orientGlyphs_->SetInputData(orient);
  double deg[2];
  scalarRangeFromZero(orient, deg);
  orientLut_->SetTableRange(deg);
  orientation_->GetMapper()->SetScalarRange(deg);
}

void DistortionView::showOrientationErrors(bool toggled) {
  const Snapshot* snap = document_ ? document_->snapshot() : nullptr;
  const bool on = snap && snap->hasOrientation() && toggled;
  orientation_->SetVisibility(on);
  orientBar_->SetVisibility(on);
}

// --- trust map: the slice green (small estimated error) to red (large), a little
// translucent; the hull boundary black, folds magenta

void DistortionView::createTrustMap(SceneLayer& l) {
  trustLut_ = makeLut(0.33, 0.0, 0.75, 0.85, 0.85, 0.95);
  trustSurface_ = makeActor(1, 1, 1);
  colourByScalars(trustSurface_, trustLut_, false);
  vtkPolyDataMapper::SafeDownCast(trustSurface_->GetMapper())->InterpolateScalarsBeforeMappingOn();
  trustSurface_->GetProperty()->SetOpacity(0.85);
  trustSurface_->GetProperty()->SetAmbient(0.35);
  trustSurface_->GetProperty()->SetDiffuse(0.65);
  trustHull_ = makeActor(0.55, 0.30, 0.05, 3.0);  // not black: the true line is
  trustFold_ = makeActor(0.80, 0.0, 0.80, 3.0);
  trustFoldSamples_ = makeActor(0.80, 0.0, 0.80);
  trustFoldSamples_->GetProperty()->SetPointSize(5.0f);
  trustBar_ = makeBar(trustLut_, 0.68);
  l.props = {trustSurface_, trustHull_, trustFold_, trustFoldSamples_};
  l.bar = trustBar_;
}

// The trust map is refreshed on its own too (updateTrustMap: the document's map changed).
void DistortionView::fillTrustMap(const Site*) {
  const auto trust = document_ ? document_->trustMap() : nullptr;
  if (!trust || !trust->ok()) return;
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
  trustBar_->SetTitle(utf8(QStringLiteral("estimated\nerror (%1)").arg(document_->unitName())).constData());
}

void DistortionView::showTrustMap(bool toggled) {
  const auto trust = document_ ? document_->trustMap() : nullptr;
  const bool shown = document_ && document_->snapshot() && toggled && trust && trust->ok();
  trustSurface_->SetVisibility(shown);
  trustBar_->SetVisibility(shown);
  trustHull_->SetVisibility(shown && trustHull_->GetMapper()->GetInput() &&
                            trustHull_->GetMapper()->GetInput()->GetNumberOfCells() > 0);
  const bool fold = shown && trust->foldFraction > 0.0;
  trustFold_->SetVisibility(fold);
  trustFoldSamples_->SetVisibility(fold);
}

}  // namespace fieldcal::ui
