// Fits past the solver's LAPACK threshold (kLapackMinUnknowns = 400 unknowns): 448
// nodes (8 x 8 x 7), so every path of the dense solver that serves real snapshots is
// checked against the long-double full-pivoting reference (dense_reference.h) and Rippa's
// closed forms against brute-force refits. ctest runs these tests twice: with LAPACK
// (dpotrf) and with FIELDCAL_NO_LAPACK=1 (Eigen's LLT), and CI once more in a build
// without LAPACK.
#include <gtest/gtest.h>

#include "brute_force.h"
#include "dense_reference.h"
#include "fieldcal/model/fit.h"
#include "synthetic.h"

using namespace fieldcal;
using fieldcal::testing::latticeSnapshot;

namespace {

struct LargeCase {
  const char* what;
  Kernel kernel;
  Target target;
  PolyTail poly;
  double r2Factor;   // R^2 = factor * h^2
  double smoothing;  // lambda, in units of |phi(h)|
};

// One case per solver path that a fit takes: projected Cholesky with a tail (HMQ, r, r^3
// with smoothing) and with no tail at all (RMQ is positive definite), and the bordered
// Cholesky of an order-1 kernel without a tail (HMQ). The symmetric indefinite fallback
// is checked directly in test_saddle_solver.cpp.
const LargeCase kCases[] = {
    {"hmq displacement linear", Kernel::hmq(), Target::Displacement, PolyTail::Linear, 1.0, 0.0},
    {"hmq position none (bordered)", Kernel::hmq(), Target::Position, PolyTail::None, 1.0, 0.0},
    {"rmq displacement none", Kernel::rmq(), Target::Displacement, PolyTail::None, 1.0, 0.0},
    {"r3 displacement linear smoothed", Kernel::polyharmonic(3), Target::Displacement, PolyTail::Linear, 0.0, 0.3},
    {"r displacement constant", Kernel::polyharmonic(1), Target::Displacement, PolyTail::Constant, 0.0, 0.0},
};

FitOptions optionsOf(const LargeCase& c, double h) {
  FitOptions o;
  o.kernel = c.kernel;
  o.target = c.target;
  o.poly = c.poly;
  o.r2 = c.kernel.usesR2() ? c.r2Factor * h * h : 0.0;
  o.smoothing = c.smoothing * std::abs(c.kernel(h * h, 0.0));
  return o;
}

double relErr(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

}  // namespace

TEST(FitLarge, MatchesDenseLongDoubleReferenceAt448Nodes) {
  Snapshot s = latticeSnapshot(8, 8, 7, 0.05);
  ASSERT_EQ(s.nodes.size(), 448u);
  FitProblem problem(s.measuredPoints(), s.truePoints());
  const double h = problem.meanNearestNeighbour();
  const auto queries = fieldcal::testing::queryPoints(60);
  for (const LargeCase& c : kCases) {
    SCOPED_TRACE(c.what);
    const FitOptions o = optionsOf(c, h);
    const FitResult r = problem.fit(o);
    EXPECT_GT(r.diagnostics.rcond, 0.0);
    // Interpolation (no smoothing): exact at the nodes, 1e-9 relative to the coordinates.
    if (o.smoothing == 0) {
      for (std::size_t i = 0; i < s.nodes.size(); i += 7)
        EXPECT_LT(relErr(r.model.evaluate(s.nodes[i].measPos), s.nodes[i].truePos), 1e-9);
    }
    const auto ref = fieldcal::testing::referenceFit(
        s.measuredPoints(), s.truePoints(), c.kernel.exponent, o.r2,
        c.kernel.family == KernelFamily::Polyharmonic, polyTermCount(c.poly),
        c.target == Target::Displacement, c.kernel.definitenessSign() * o.smoothing);
    // Measured worst over the cases: 1.3e-14 relative (r^3 smoothed, rcond 3e-7), with
    // LAPACK and with Eigen alone; 1e-11 leaves room for other BLAS builds and CPUs.
    double worst = 0;
    for (const auto& q : queries) worst = std::max(worst, relErr(r.model.evaluate(q), ref(q)));
    EXPECT_LT(worst, 1e-11);
  }
}

TEST(FitLarge, ClosedFormLeaveOneOutMatchesBruteForceAt448Nodes) {
  Snapshot s = latticeSnapshot(8, 8, 7, 0.05);
  const auto P = s.measuredPoints(), Q = s.truePoints();
  FitProblem problem(P, Q);
  const double h = problem.meanNearestNeighbour();
  for (const LargeCase& c : kCases) {
    SCOPED_TRACE(c.what);
    const FitOptions o = optionsOf(c, h);
    const LeaveOneOut loo = problem.leaveOneOut(o);
    // Leave-one-out at nodes spread over the lattice (interior, faces, a corner).
    for (std::size_t k : {std::size_t(0), std::size_t(100), std::size_t(230), std::size_t(447)}) {
      const Eigen::Vector3d brute = fieldcal::testing::bruteForceLooError(P, Q, k, o);
      // The closed form and a refit differ by rounding: measured worst 2.7e-11 cm on
      // errors of 0.1-5 cm; 1e-9 cm absolute plus 1e-9 relative.
      EXPECT_LT((loo.errors[k] - brute).norm(), 1e-9 + 1e-9 * brute.norm()) << "node " << k;
    }
  }
}

TEST(FitLarge, SmoothingLadderGivesEachLambdasLeaveOneOut) {
  // One eigendecomposition for every lambda (SmoothingLadder) against one factorisation
  // per lambda, at 144 nodes (Eigen) and 448 (LAPACK's dsyevd where available).
  for (int nz : {4, 7}) {
    Snapshot s = nz == 4 ? latticeSnapshot(6, 6, 4, 0.05) : latticeSnapshot(8, 8, 7, 0.05);
    FitProblem problem(s.measuredPoints(), s.truePoints());
    const double h = problem.meanNearestNeighbour();
    for (Kernel k : {Kernel::polyharmonic(1), Kernel::polyharmonic(3)}) {
      SCOPED_TRACE(k.name() + " at " + std::to_string(s.nodes.size()) + " nodes");
      FitOptions o;
      o.kernel = k;
      o.target = Target::Displacement;
      o.poly = PolyTail::Linear;
      const double phiH = std::abs(k(h * h, 0.0));
      const std::vector<double> lambdas = {0.0, 1e-3 * phiH, 0.1 * phiH, 3 * phiH, 100 * phiH};
      const auto ladder = problem.leaveOneOutOverSmoothing(o, lambdas);
      ASSERT_EQ(ladder.size(), lambdas.size());
      for (std::size_t i = 0; i < lambdas.size(); ++i) {
        FitOptions oi = o;
        oi.smoothing = lambdas[i];
        const LeaveOneOut direct = problem.leaveOneOut(oi);
        ASSERT_TRUE(ladder[i].has_value()) << "lambda " << lambdas[i];
        // Two algorithms on systems with rcond ~1e-7: 1e-8 relative on the figures,
        // 1e-7 cm on each node's error (errors of 0.01-1 cm).
        EXPECT_NEAR(ladder[i]->rms, direct.rms, 1e-8 * direct.rms) << "lambda " << lambdas[i];
        EXPECT_NEAR(ladder[i]->effectiveDof, direct.effectiveDof, 1e-6 * direct.effectiveDof);
        for (std::size_t n = 0; n < direct.errors.size(); n += 11)
          EXPECT_LT((ladder[i]->errors[n] - direct.errors[n]).norm(), 1e-7) << "node " << n;
      }
    }
  }
}
