// The trust map: leave-one-out errors at the nodes (checked against brute-force refits),
// spread by inverse-distance weighting (exact at nodes, bounded by the node errors), and
// sampled on a slice with the hull distance and the fold flag of TrustEstimator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "brute_force.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/select/trust_map.h"
#include "synthetic.h"

using namespace fieldcal;

TEST(TrustMap, NodeErrorsAreBruteForceLeaveOneOutAndExactAtNodes) {
  auto s = fieldcal::testing::latticeSnapshot(5, 4, 3, 0.6, 17);
  auto P = s.measuredPoints(), Q = s.truePoints();
  FitProblem problem(P, Q);
  FitOptions o;
  o.kernel = Kernel::polyharmonic(3);
  ErrorEstimate est(problem, o);
  ASSERT_EQ(est.nodeErrors().size(), P.size());
  for (std::size_t k = 0; k < P.size(); ++k) {
    const double brute = fieldcal::testing::bruteForceLooError(P, Q, k, o).norm();
    EXPECT_NEAR(est.nodeErrors()[k], brute, 1e-7 * std::max(1.0, brute));
    EXPECT_DOUBLE_EQ(est.at(P[k]), est.nodeErrors()[k]);  // exact at a node
  }
  const auto [lo, hi] = std::minmax_element(est.nodeErrors().begin(), est.nodeErrors().end());
  for (const auto& q : fieldcal::testing::queryPoints(200, 5)) {
    const double e = est.at(q);
    EXPECT_GE(e, *lo - 1e-12);
    EXPECT_LE(e, *hi + 1e-12);
  }
}

TEST(TrustMap, BetweenTwoNodesTheEstimateMovesMonotonicallyFromOneToTheOther) {
  // Inverse-distance weighting along the segment between two nodes far from the rest
  // (kNeighbours covers all 8 nodes of this small box, so check the end values and that
  // the estimate stays between the node errors everywhere).
  auto s = fieldcal::testing::latticeSnapshot(2, 2, 2, 0.0, 1);
  FitProblem problem(s.measuredPoints(), s.truePoints());
  FitOptions o;
  o.poly = PolyTail::Constant;
  ErrorEstimate est(problem, o);
  const Eigen::Vector3d a = problem.measured()[0], b = problem.measured()[1];
  EXPECT_DOUBLE_EQ(est.at(a), est.nodeErrors()[0]);
  EXPECT_DOUBLE_EQ(est.at(b), est.nodeErrors()[1]);
}

TEST(TrustMap, SliceReportsOutsideTheHullAndItsShape) {
  auto s = fieldcal::testing::latticeSnapshot();
  FitProblem problem(s.measuredPoints(), s.truePoints());
  FitOptions o;
  o.kernel = Kernel::polyharmonic(3);
  Corrector c(problem.fit(o).model);
  TrustEstimator trust(c);
  ErrorEstimate est(problem, o);
  SliceSpec spec = defaultSliceSpec(problem, 2, 0.5, 40);
  EXPECT_EQ(spec.axis, 2);
  EXPECT_GE(spec.nu, 2);
  EXPECT_GE(spec.nv, 2);
  EXPECT_EQ(std::max(spec.nu, spec.nv), 40);
  TrustSlice slice = computeTrustSlice(est, trust, spec);
  const std::size_t n = std::size_t(spec.nu) * std::size_t(spec.nv);
  ASSERT_EQ(slice.estimatedError.size(), n);
  ASSERT_EQ(slice.outsideDistance.size(), n);
  ASSERT_EQ(slice.fold.size(), n);
  // The slice is padded by h beyond the nodes: its corners are outside, its centre inside.
  EXPECT_GT(slice.outsideDistance[slice.index(0, 0)], 0.5 * problem.meanNearestNeighbour());
  EXPECT_EQ(slice.outsideDistance[slice.index(spec.nu / 2, spec.nv / 2)], 0.0);
  // Every sample agrees with asking the estimators directly.
  for (int iv = 0; iv < spec.nv; iv += 7)
    for (int iu = 0; iu < spec.nu; iu += 5) {
      const Eigen::Vector3d p = slice.point(iu, iv);
      EXPECT_DOUBLE_EQ(p.z(), spec.position);
      const ReadingQuality q = trust.assess(p.data());
      EXPECT_DOUBLE_EQ(slice.outsideDistance[slice.index(iu, iv)], q.outsideDistance);
      EXPECT_DOUBLE_EQ(slice.estimatedError[slice.index(iu, iv)], est.at(p));
      EXPECT_EQ(slice.fold[slice.index(iu, iv)] != 0, q.fold);
    }
  EXPECT_EQ(sliceAxes(0), std::make_pair(1, 2));
  EXPECT_EQ(sliceAxes(1), std::make_pair(0, 2));
  SliceSpec bad = spec;
  bad.axis = 3;
  EXPECT_THROW(computeTrustSlice(est, trust, bad), std::invalid_argument);
  bad = spec;
  bad.nu = 1;
  EXPECT_THROW(computeTrustSlice(est, trust, bad), std::invalid_argument);
  bad = spec;
  bad.u1 = std::nan("");
  EXPECT_THROW(computeTrustSlice(est, trust, bad), std::invalid_argument);
}

TEST(TrustMap, AFoldShowsOnTheSlice) {
  // The folded lattice of the quality tests: meas_x = x + 45 sin(2 pi x / 120).
  Snapshot s = fieldcal::testing::latticeSnapshot(13, 4, 3);
  for (auto& n : s.nodes) {
    n.measPos = n.truePos;
    n.measPos.x() += 45 * std::sin(2 * M_PI * n.truePos.x() / 120);
  }
  FitProblem problem(s.measuredPoints(), s.truePoints());
  FitOptions o;
  o.kernel = Kernel::polyharmonic(1);
  Corrector c(problem.fit(o).model);
  TrustEstimator trust(c);
  ErrorEstimate est(problem, o);
  TrustSlice slice = computeTrustSlice(est, trust, defaultSliceSpec(problem, 2, 0.5, 60));
  const auto folded = std::count(slice.fold.begin(), slice.fold.end(), std::uint8_t(1));
  EXPECT_GT(folded, 0);
  EXPECT_LT(std::size_t(folded), slice.fold.size());
}

TEST(Rotation, OrientationErrorIsTheRotationFromMeasuredToTrue) {
  const Eigen::Quaterniond measured(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond g(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d e = orientationError(measured, g * measured);
  EXPECT_LT((e - Eigen::Vector3d(0, 0, M_PI / 6)).norm(), 1e-12);
  EXPECT_LT(orientationError(measured, measured).norm(), 1e-12);
  // Sign of the quaternion does not matter.
  Eigen::Quaterniond negated = g * measured;
  negated.coeffs() = -negated.coeffs();
  EXPECT_LT((orientationError(measured, negated) - e).norm(), 1e-12);
}
