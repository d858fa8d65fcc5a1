// Scene builders: the geometry the 3D view shows, checked without a window.
#include <QtTest>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <vtkArrowSource.h>
#include <vtkGlyph3D.h>

#include "fieldcal/quality/compare.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/select/trust_map.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"
#include "scene_builders.h"
#include "test_support.h"

using namespace fieldcal;
using namespace fieldcal::ui;

namespace {

double drawnLength(vtkPolyData* pd) {
  double total = 0.0;
  auto* lines = pd->GetLines();
  lines->InitTraversal();
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  while (lines->GetNextCell(n, ids)) {
    for (vtkIdType i = 0; i + 1 < n; ++i) {
      double a[3], b[3];
      pd->GetPoint(ids[i], a);
      pd->GetPoint(ids[i + 1], b);
      total += std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
    }
  }
  return total;
}

// The corrected readings of `tracks` under the snapshot's fit at `r2` (core Corrector),
// shaped as FitState::correctedTracks.
std::vector<std::vector<Eigen::Vector3d>> correctedTracks(const Snapshot& s, const TrackSet& tracks, double r2) {
  const FitProblem problem(s.measuredPoints(), s.truePoints());
  FitOptions o;
  o.r2 = r2;
  const Corrector corrector(problem.fit(o).model);
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const Track& t : tracks.tracks) {
    out.emplace_back();
    for (const TrackSample& sample : t.samples) out.back().push_back(corrector.correct(sample.meas));
  }
  return out;
}

// Points and cells of `a` and `b` are the same, exactly (the same arithmetic made them).
void compareExactly(vtkPolyData* a, vtkPolyData* b) {
  QCOMPARE(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i) {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    QVERIFY2(p[0] == q[0] && p[1] == q[1] && p[2] == q[2], qPrintable(QStringLiteral("point %1").arg(i)));
  }
  for (auto cells : {&vtkPolyData::GetVerts, &vtkPolyData::GetLines, &vtkPolyData::GetPolys}) {
    vtkCellArray* ca = (a->*cells)();
    vtkCellArray* cb = (b->*cells)();
    QCOMPARE(ca->GetNumberOfCells(), cb->GetNumberOfCells());
    QCOMPARE(ca->GetNumberOfConnectivityIds(), cb->GetNumberOfConnectivityIds());
    for (vtkIdType c = 0; c < ca->GetNumberOfConnectivityIds(); ++c)
      QCOMPARE(ca->GetConnectivityArray()->GetComponent(c, 0), cb->GetConnectivityArray()->GetComponent(c, 0));
  }
}

}  // namespace

class TestSceneBuilders : public QObject {
  Q_OBJECT

 private slots:
  void latticeJoinsIjkNeighbours() {
    const Snapshot s = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    auto pd = makeLattice(s, LatticeSide::Measured);
    QCOMPARE(pd->GetNumberOfPoints(), vtkIdType(48));
    QCOMPARE(pd->GetNumberOfVerts(), vtkIdType(48));
    // 4x4x3 lattice: 3*4*3 edges along i, 4*3*3 along j, 4*4*2 along k.
    QCOMPARE(pd->GetNumberOfLines(), vtkIdType(36 + 36 + 32));
    double p[3];
    pd->GetPoint(5, p);
    QCOMPARE(p[0], s.nodes[5].measPos.x());
    auto truth = makeLattice(s, LatticeSide::True);
    truth->GetPoint(5, p);
    QCOMPARE(p[2], s.nodes[5].truePos.z());
  }

  void latticeWithoutIndicesHasNodesOnly() {
    const Snapshot s = parseSnapshot(
        "true_x,true_y,true_z,meas_x,meas_y,meas_z\n0,0,0,0.5,0,0\n10,0,0,10,1,0\n0,10,0,0,10,2\n",
        "inline.csv");
    auto pd = makeLattice(s, LatticeSide::Measured);
    QCOMPARE(pd->GetNumberOfPoints(), vtkIdType(3));
    QCOMPARE(pd->GetNumberOfLines(), vtkIdType(0));
    QCOMPARE(pd->GetNumberOfVerts(), vtkIdType(3));
  }

  void errorVectorsPointFromMeasuredToTrue() {
    const Snapshot s = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    auto pd = makeErrorVectors(s);
    QCOMPARE(pd->GetNumberOfPoints(), vtkIdType(48));
    vtkDataArray* v = pd->GetPointData()->GetVectors();
    vtkDataArray* m = pd->GetPointData()->GetScalars();
    QVERIFY(v && m);
    QCOMPARE(QString::fromLatin1(v->GetName()), QStringLiteral("error"));
    for (vtkIdType i = 0; i < 48; ++i) {
      const SnapshotNode& n = s.nodes[static_cast<std::size_t>(i)];
      const Eigen::Vector3d e = n.truePos - n.measPos;
      for (int a = 0; a < 3; ++a) QCOMPARE(v->GetComponent(i, a), e[a]);
      QCOMPARE(m->GetTuple1(i), e.norm());
    }
    const std::vector<double> mags = errorMagnitudes(s);
    QCOMPARE(mags.size(), std::size_t(48));
    QCOMPARE(mags[7], m->GetTuple1(7));
  }

  void dashesFollowThePattern() {
    const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {4, 0, 0}, {10, 0, 0}};
    // Solid: one polyline, full length.
    auto solid = makeDashedPolyline(line, DashStyle::Solid, 1.0);
    QCOMPARE(solid->GetNumberOfLines(), vtkIdType(1));
    QVERIFY(std::abs(drawnLength(solid) - 10.0) < 1e-12);
    // Dashed: on 1, off 0.6 -> six periods (9.6) and 0.4 drawn of the seventh dash.
    auto dashed = makeDashedPolyline(line, DashStyle::Dashed, 1.0);
    QVERIFY2(std::abs(drawnLength(dashed) - 6.4) < 1e-9, qPrintable(QString::number(drawnLength(dashed))));
    QVERIFY(dashed->GetNumberOfLines() >= 7);
    // Dash-dot: on 1, off 0.35, on 0.15, off 0.35 (period 1.85) -> 5 periods (9.25) + 0.75.
    auto dashDot = makeDashedPolyline(line, DashStyle::DashDot, 1.0);
    QVERIFY2(std::abs(drawnLength(dashDot) - (5 * 1.15 + 0.75)) < 1e-9, qPrintable(QString::number(drawnLength(dashDot))));
  }

  void trueTrackLinesSpanTheAxis() {
    const TrackSet t = readTracksFile(test::dataFile("tracks.csv").toStdString());
    const auto lines = trueTrackPoints(t);
    QCOMPARE(lines.size(), t.tracks.size());
    // Track x1: y = 60, z = 20 fixed, x from 5 to 125.
    QCOMPARE(lines[0][0], Eigen::Vector3d(5, 60, 20));
    QCOMPARE(lines[0][1], Eigen::Vector3d(125, 60, 20));
    auto raw = makeRawTracks(t, DashStyle::Solid, 1.0);
    QCOMPARE(raw->GetNumberOfLines(), vtkIdType(t.tracks.size()));
  }

  void comparisonLinksCarryTheDistance() {
    const Snapshot a = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    const Snapshot b = readSnapshotFile(test::dataFile("repeat.csv").toStdString());
    const SnapshotComparison c = compareSnapshots(a, b);
    auto pd = makeComparisonLinks(a, b, c);
    QCOMPARE(pd->GetNumberOfLines(), vtkIdType(c.pairs.size()));
    vtkDataArray* d = pd->GetCellData()->GetScalars();
    QVERIFY(d);
    QCOMPARE(d->GetTuple1(3), c.pairs[3].distance);
  }

  void exportPolyDataHasNamedArrays() {
    const Snapshot s = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    std::vector<Eigen::Vector3d> corrected = s.truePoints();
    auto pd = makeDistortionPolyData(s, &corrected);
    QVERIFY(pd->GetPointData()->GetArray("true_position"));
    QVERIFY(pd->GetPointData()->GetArray("error"));
    QVERIFY(pd->GetPointData()->GetArray("error_magnitude"));
    QVERIFY(pd->GetPointData()->GetArray("corrected_position"));
    QCOMPARE(pd->GetNumberOfLines(), vtkIdType(104));
  }

  // --- orientation error glyphs
  static Snapshot withOrientations() {
    Snapshot s = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
      const double k = static_cast<double>(i);
      s.nodes[i].trueQuat = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 + 0.01 * k, Eigen::Vector3d(1, 2, 3).normalized()));
      // Error about a varying axis, 0 .. ~14 degrees.
      const Eigen::Vector3d axis = Eigen::Vector3d(std::cos(k), std::sin(k), 0.5).normalized();
      s.nodes[i].measQuat = Eigen::Quaterniond(Eigen::AngleAxisd(0.005 * k, axis)).inverse() * *s.nodes[i].trueQuat;
    }
    return s;
  }

  void orientationGlyphsAreCoreOrientationErrors() {
    const Snapshot s = withOrientations();
    QVERIFY(s.hasOrientation());
    const double maxLength = 25.0;
    auto pd = makeOrientationErrors(s, maxLength);
    QCOMPARE(pd->GetNumberOfPoints(), vtkIdType(s.nodes.size()));
    vtkDataArray* deg = pd->GetPointData()->GetScalars();
    vtkDataArray* glyph = pd->GetPointData()->GetVectors();
    QVERIFY(deg && glyph);
    QCOMPARE(QString::fromLatin1(deg->GetName()), QStringLiteral("angle_deg"));
    double largest = 0.0, longest = 0.0;
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
      const Eigen::Vector3d r = orientationError(*s.nodes[i].measQuat, *s.nodes[i].trueQuat);
      const vtkIdType id = static_cast<vtkIdType>(i);
      QVERIFY(std::abs(deg->GetTuple1(id) - r.norm() * 180.0 / 3.14159265358979323846) < 1e-12);
      double p[3], g[3];
      pd->GetPoint(id, p);
      QCOMPARE(p[0], s.nodes[i].measPos.x());
      glyph->GetTuple(id, g);
      const Eigen::Vector3d gv(g[0], g[1], g[2]);
      // Along the rotation axis, in proportion to the angle.
      if (r.norm() > 1e-9) QVERIFY(gv.normalized().dot(r.normalized()) > 1.0 - 1e-12);
      largest = std::max(largest, r.norm());
      longest = std::max(longest, gv.norm());
    }
    QVERIFY(largest > 0.0);
    QVERIFY(std::abs(longest - maxLength) < 1e-9);
    // One arrow per node through the view's glyph filter.
    auto arrow = vtkSmartPointer<vtkArrowSource>::New();
    arrow->Update();
    auto glyphs = vtkSmartPointer<vtkGlyph3D>::New();
    glyphs->SetSourceConnection(arrow->GetOutputPort());
    glyphs->SetInputData(pd);
    glyphs->SetVectorModeToUseVector();
    glyphs->SetScaleModeToScaleByVector();
    glyphs->Update();
    QCOMPARE(glyphs->GetOutput()->GetNumberOfCells(),
             vtkIdType(s.nodes.size()) * arrow->GetOutput()->GetNumberOfCells());
    // Without orientations: nothing to draw.
    const Snapshot plain = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    QCOMPARE(makeOrientationErrors(plain, maxLength)->GetNumberOfPoints(), vtkIdType(0));
  }

  // --- what a fit changes, refilled in place (DistortionView::updateFit)
  void polylinesRefilledInPlaceAreBuiltAfresh() {
    const Snapshot s = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    const TrackSet t = readTracksFile(test::dataFile("tracks.csv").toStdString());
    const auto before = correctedTracks(s, t, 400.0), after = correctedTracks(s, t, 6400.0);
    auto pd = makePolylines(before, DashStyle::DashDot, 2.0);
    vtkPoints* points = pd->GetPoints();
    vtkCellArray* lines = pd->GetLines();
    const vtkMTimeType stamp = pd->GetMTime();
    fillPolylines(pd, after, DashStyle::DashDot, 2.0);
    // In place: the same objects a mapper holds, marked modified for it.
    QCOMPARE(pd->GetPoints(), points);
    QCOMPARE(pd->GetLines(), lines);
    QVERIFY(pd->GetMTime() > stamp);
    compareExactly(pd, makePolylines(after, DashStyle::DashDot, 2.0));
    // Fewer points than before (one short track) leave nothing of the old ones behind.
    fillPolylines(pd, {{after[0][0], after[0][1]}}, DashStyle::Solid, 2.0);
    QCOMPARE(pd->GetNumberOfPoints(), vtkIdType(2));
    QCOMPARE(pd->GetNumberOfLines(), vtkIdType(1));
  }

  void solidPolylinesRefilledInPlaceAreTheCorrectedReadings() {
    // Ground truth: the core corrector's output for every reading, to 1e-12 of the
    // site's size (the builder only copies the points; tolerance for the last bit).
    const Snapshot s = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    const TrackSet t = readTracksFile(test::dataFile("tracks.csv").toStdString());
    auto pd = makePolylines(correctedTracks(s, t, 400.0), DashStyle::Solid, 0.0);
    const auto truth = correctedTracks(s, t, 6400.0);
    fillPolylines(pd, truth, DashStyle::Solid, 0.0);
    vtkIdType id = 0;
    double worst = 0.0;
    for (const auto& line : truth)
      for (const Eigen::Vector3d& p : line) {
        double q[3];
        pd->GetPoint(id++, q);
        worst = std::max(worst, (Eigen::Vector3d(q[0], q[1], q[2]) - p).norm());
      }
    QCOMPARE(pd->GetNumberOfPoints(), id);
    QVERIFY2(worst <= 1e-12 * 200.0, qPrintable(QString::number(worst)));
  }

  void pointSetsRefilledInPlaceAreBuiltAfresh() {
    const std::vector<Eigen::Vector3d> five = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
    const std::vector<Eigen::Vector3d> two = {{7, 8, 9}, {-1, -2, -3}};
    auto pd = makePointSet(five);
    vtkPoints* points = pd->GetPoints();
    vtkCellArray* verts = pd->GetVerts();
    fillPointSet(pd, two);
    QCOMPARE(pd->GetPoints(), points);
    QCOMPARE(pd->GetVerts(), verts);
    compareExactly(pd, makePointSet(two));
    fillPointSet(pd, {});
    QCOMPARE(pd->GetNumberOfPoints(), vtkIdType(0));
    QCOMPARE(pd->GetNumberOfVerts(), vtkIdType(0));
    fillPointSet(pd, five);
    compareExactly(pd, makePointSet(five));
  }

  void fillingAnEmptyPolyDataLeavesOthersEmpty() {
    // A vtkPolyData without cells shares one empty array among all of them: filling a
    // fresh one must give it its own.
    auto lines = vtkSmartPointer<vtkPolyData>::New();
    auto points = vtkSmartPointer<vtkPolyData>::New();
    fillPolylines(lines, {{{0, 0, 0}, {1, 0, 0}}}, DashStyle::Solid, 1.0);
    fillPointSet(points, {{0, 0, 0}});
    QCOMPARE(lines->GetNumberOfLines(), vtkIdType(1));
    QCOMPARE(points->GetNumberOfVerts(), vtkIdType(1));
    auto untouched = vtkSmartPointer<vtkPolyData>::New();
    QCOMPARE(untouched->GetNumberOfCells(), vtkIdType(0));
    QCOMPARE(untouched->GetLines()->GetNumberOfCells(), vtkIdType(0));
    QCOMPARE(untouched->GetVerts()->GetNumberOfCells(), vtkIdType(0));
  }

  // --- trust map slice
  void trustSliceCarriesTheCoreValuesAndTheHullBoundary() {
    const Snapshot s = readSnapshotFile(test::dataFile("snapshot.csv").toStdString());
    const FitProblem problem(s.measuredPoints(), s.truePoints());
    FitOptions o;
    o.r2 = 1600.0;
    const FitResult fit = problem.fit(o);
    const Corrector corrector(fit.model);
    const TrustEstimator trust(corrector);
    const ErrorEstimate errors(problem, o);
    const SliceSpec spec = defaultSliceSpec(problem, 2, 0.5, 40);
    const TrustSlice slice = computeTrustSlice(errors, trust, spec);
    auto pd = makeTrustSlicePolyData(slice);
    QCOMPARE(pd->GetNumberOfPoints(), vtkIdType(spec.nu) * spec.nv);
    QCOMPARE(pd->GetNumberOfPolys(), vtkIdType(spec.nu - 1) * (spec.nv - 1));
    vtkDataArray* err = pd->GetPointData()->GetScalars();
    QCOMPARE(QString::fromLatin1(err->GetName()), QStringLiteral("estimated_error"));
    for (std::size_t i = 0; i < slice.estimatedError.size(); ++i)
      QCOMPARE(err->GetTuple1(static_cast<vtkIdType>(i)), slice.estimatedError[i]);
    double p[3];
    pd->GetPoint(static_cast<vtkIdType>(slice.index(7, 11)), p);
    QCOMPARE(Eigen::Vector3d(p[0], p[1], p[2]), slice.point(7, 11));
    QCOMPARE(pd->GetPointData()->GetArray("outside_distance")->GetTuple1(5), slice.outsideDistance[5]);

    // The slice is padded by one node spacing: its border is outside the hull, so the
    // boundary is a closed line strictly inside the slice.
    const double h = problem.meanNearestNeighbour();
    auto hull = makeSliceContour(pd, "outside_distance", kHullContourFraction * h);
    QVERIFY(hull->GetNumberOfCells() > 10);
    double b[6];
    hull->GetBounds(b);
    QVERIFY(b[0] > spec.u0 + 0.5 * h && b[1] < spec.u1 - 0.5 * h);
    QVERIFY(b[2] > spec.v0 + 0.5 * h && b[3] < spec.v1 - 0.5 * h);
    // A slice wholly inside the nodes' hull has no boundary to draw.
    SliceSpec inner = spec;
    inner.u0 = spec.u0 + 0.4 * (spec.u1 - spec.u0);
    inner.u1 = spec.u0 + 0.6 * (spec.u1 - spec.u0);
    inner.v0 = spec.v0 + 0.4 * (spec.v1 - spec.v0);
    inner.v1 = spec.v0 + 0.6 * (spec.v1 - spec.v0);
    inner.nu = inner.nv = 8;
    auto innerPd = makeTrustSlicePolyData(computeTrustSlice(errors, trust, inner));
    QCOMPARE(makeSliceContour(innerPd, "outside_distance", kHullContourFraction * h)->GetNumberOfCells(), vtkIdType(0));
    // No folds in this smooth site: nothing to outline.
    QCOMPARE(makeSliceContour(pd, "fold", 0.5)->GetNumberOfCells(), vtkIdType(0));
    QCOMPARE(makeFoldSamples(slice)->GetNumberOfPoints(), vtkIdType(0));
  }

  void foldsAreOutlined() {
    // A slice with a block of fold samples (as TrustEstimator flags them): outlined, and
    // each fold sample drawn.
    TrustSlice slice;
    slice.spec.nu = 10;
    slice.spec.nv = 8;
    slice.spec.u0 = 0;
    slice.spec.u1 = 9;
    slice.spec.v0 = 0;
    slice.spec.v1 = 7;
    const std::size_t n = 80;
    slice.estimatedError.assign(n, 1.0);
    slice.outsideDistance.assign(n, 0.0);
    slice.jacobianDet.assign(n, 1.0);
    slice.fold.assign(n, 0);
    int folds = 0;
    for (int iv = 3; iv <= 5; ++iv)
      for (int iu = 2; iu <= 4; ++iu) {
        slice.fold[slice.index(iu, iv)] = 1;
        slice.jacobianDet[slice.index(iu, iv)] = -0.5;
        ++folds;
      }
    auto pd = makeTrustSlicePolyData(slice);
    auto outline = makeSliceContour(pd, "fold", 0.5);
    QVERIFY(outline->GetNumberOfCells() >= 4);
    double b[6];
    outline->GetBounds(b);
    QVERIFY(b[0] > 1.0 && b[1] < 5.0 && b[2] > 2.0 && b[3] < 6.0);
    QCOMPARE(makeFoldSamples(slice)->GetNumberOfPoints(), vtkIdType(folds));
    // Inconsistent sizes give an empty slice, not a crash.
    slice.fold.pop_back();
    QCOMPARE(makeTrustSlicePolyData(slice)->GetNumberOfPoints(), vtkIdType(0));
    QCOMPARE(makeSliceContour(nullptr, "fold", 0.5)->GetNumberOfCells(), vtkIdType(0));
  }
};

QTEST_APPLESS_MAIN(TestSceneBuilders)
#include "test_scene_builders.moc"
