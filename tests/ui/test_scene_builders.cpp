// Scene builders: the geometry the 3D view shows, checked without a window.
#include <QtTest>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "fieldcal/compare.h"
#include "fieldcal/snapshot.h"
#include "fieldcal/tracks.h"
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
};

QTEST_APPLESS_MAIN(TestSceneBuilders)
#include "test_scene_builders.moc"
