// Trust flags: distance outside the snapshot's convex hull, and folds where the measured
// lattice overlaps itself (the correction is not one-to-one there).
#include <gtest/gtest.h>

#include <cmath>

#include "fieldcal/model/fit.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/fieldcal.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/base/convex_hull.h"
#include "fieldcal/quality/reading_quality.h"
#include "synthetic.h"

using namespace fieldcal;

TEST(Quality, ConvexHullOfABoxAndDistancesOutside) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) pts.emplace_back(10.0 * i, 10.0 * j, 10.0 * k);
  std::vector<Eigen::Vector3d> n;
  std::vector<double> d;
  convexHullPlanes(pts, n, d);
  ASSERT_GE(n.size(), 12u);  // a cube: 6 faces, triangulated
  auto outside = [&](const Eigen::Vector3d& p) {
    double o = -1e300;
    for (std::size_t f = 0; f < n.size(); ++f) o = std::max(o, n[f].dot(p) - d[f]);
    return o;
  };
  EXPECT_NEAR(outside({20, 20, 20}), -20.0, 1e-9);  // centre: 20 inside every face
  EXPECT_NEAR(outside({42.5, 20, 20}), 2.5, 1e-9);  // the box is [0, 40]^3
  EXPECT_NEAR(outside({20, -7, 20}), 7.0, 1e-9);
  // Coplanar input is a flat slab: off the plane is outside by the distance from it, in
  // the plane by the distance beyond the polygon's edges (here the hull of the points is
  // the trapezoid (0,0) (1,0) (2,1) (0,1)).
  std::vector<Eigen::Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0.5, 0.5, 0}};
  convexHullPlanes(flat, n, d);
  ASSERT_EQ(n.size(), 2u + 4u);
  EXPECT_NEAR(outside({0.5, 0.5, 3}), 3.0, 1e-9);
  EXPECT_NEAR(outside({0.5, 0.5, -2}), 2.0, 1e-9);
  EXPECT_NEAR(outside({0.5, 0.5, 0}), 0.0, 1e-9);  // on the plane: on the slab's faces
  EXPECT_NEAR(outside({-1, 0.5, 0}), 1.0, 1e-9);
  EXPECT_NEAR(outside({0.5, 3, 0}), 2.0, 1e-9);
  // Collinear input has no hull.
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  convexHullPlanes(line, n, d);
  EXPECT_TRUE(n.empty());
}

TEST(Quality, InsideAnUnfoldedLatticeIsTrustedOutsideIsReported) {
  auto s = fieldcal::testing::latticeSnapshot();
  Corrector c(FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{}).model);
  TrustEstimator t(c);
  EXPECT_GT(t.hullFaceCount(), 0u);
  for (const auto& node : s.nodes) {
    ReadingQuality q = t.assess(node.measPos.data());
    EXPECT_LT(q.outsideDistance, 1e-6);
    EXPECT_FALSE(q.fold) << "det " << q.jacobianDet;
  }
  // Far beyond the lattice's largest x: outside by about the excess.
  double maxX = -1e300;
  for (const auto& node : s.nodes) maxX = std::max(maxX, node.measPos.x());
  Eigen::Vector3d far(maxX + 50, 120, 120);
  EXPECT_GT(t.assess(far.data()).outsideDistance, 40.0);
}

TEST(Quality, AFoldedMeasuredLatticeIsFlagged) {
  // The tracker's x folds back: meas_x = x + 45 sin(2 pi x / 120) decreases where
  // cos(2 pi x / 120) < -0.42, so readings there map back to several true positions.
  Snapshot s = fieldcal::testing::latticeSnapshot(13, 4, 3);
  for (auto& n : s.nodes) {
    n.measPos = n.truePos;
    n.measPos.x() += 45 * std::sin(2 * M_PI * n.truePos.x() / 120);
  }
  FitProblem p(s.measuredPoints(), s.truePoints());
  FitOptions o;
  o.kernel = Kernel::polyharmonic(1);  // follows the data closely
  Corrector c(p.fit(o).model);
  TrustEstimator t(c);
  int folded = 0, total = 0;
  for (int k = 0; k <= 240; ++k) {
    Eigen::Vector3d tp(double(k), 80, 120);  // along a lattice line (j = 1, k = 1)
    Eigen::Vector3d mp = tp;
    mp.x() += 45 * std::sin(2 * M_PI * tp.x() / 120);
    bool inFold = std::cos(2 * M_PI * tp.x() / 120) < -0.6;
    if (!inFold) continue;
    ++total;
    if (t.assess(mp.data()).fold) ++folded;
  }
  ASSERT_GT(total, 10);
  EXPECT_GT(folded, total / 2) << folded << " of " << total << " fold readings flagged";

  // The same through the C API.
  Calibration cal = makeCalibration(p.fit(o), Unit::Centimetre, {}, {});
  std::string path = ::testing::TempDir() + "fold_cal.json";
  writeCalibrationFile(cal, path);
  fieldcal_corrector* h = fieldcal_open(path.c_str(), nullptr, 0);
  ASSERT_NE(h, nullptr);
  double in[3] = {60 + 45 * std::sin(M_PI), 80, 120};  // x = 60: cos = -1, in the fold
  double outside = -1, det = 0;
  int fold = -1;
  ASSERT_EQ(fieldcal_quality(h, in, &outside, &det, &fold), 0);
  EXPECT_EQ(fold, 1) << det;
  EXPECT_NEAR(outside, 0.0, 1e-9);
  EXPECT_EQ(fieldcal_quality(h, in, nullptr, nullptr, nullptr), 0);
  EXPECT_NE(fieldcal_quality(nullptr, in, &outside, &det, &fold), 0);
  fieldcal_close(h);
}

TEST(Quality, TrustedMeansInsideTheHullAndNotInAFold) {
  ReadingQuality q;
  EXPECT_TRUE(q.trusted());
  q.outsideDistance = 1e-9;
  EXPECT_FALSE(q.trusted());
  q.outsideDistance = 0.0;
  q.fold = true;
  EXPECT_FALSE(q.trusted());
  q.outsideDistance = 2.0;
  EXPECT_FALSE(q.trusted());
}
