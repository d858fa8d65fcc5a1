// Fitting against independent ground truth: node reproduction, a dense reference solve,
// polynomial reproduction, and Rippa's leave-one-out against brute force.
#include <gtest/gtest.h>

#include "brute_force.h"
#include "dense_reference.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/model/fit.h"
#include "synthetic.h"

using namespace fieldcal;
using fieldcal::testing::latticeSnapshot;

namespace {

struct Combo {
  Kernel kernel;
  Target target;
  PolyTail poly;
};

std::vector<Combo> allCombos() {
  std::vector<Combo> out;
  for (Kernel k : {Kernel::hmq(), Kernel::rmq(), Kernel{KernelFamily::Multiquadric, 0.25},
                   Kernel::polyharmonic(1), Kernel::polyharmonic(3)})
    for (Target t : {Target::Position, Target::Displacement})
      for (PolyTail p : {PolyTail::None, PolyTail::Constant, PolyTail::Linear}) {
        if (int(p) < k.minimumPolyDegree()) continue;
        out.push_back({k, t, p});
      }
  return out;
}

double relErr(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

}  // namespace

TEST(Fit, ReproducesNodesAndMatchesDenseReferenceForEveryCombination) {
  Snapshot s = latticeSnapshot();
  FitProblem problem(s.measuredPoints(), s.truePoints());
  const double h = problem.meanNearestNeighbour();
  auto queries = fieldcal::testing::queryPoints(200);
  for (const Combo& c : allCombos()) {
    SCOPED_TRACE(c.kernel.name() + " mu=" + std::to_string(c.kernel.exponent) + " " +
                 targetName(c.target) + " " + polyName(c.poly));
    FitOptions o;
    o.kernel = c.kernel;
    o.target = c.target;
    o.poly = c.poly;
    o.r2 = h * h;  // a moderate R^2, well conditioned, so two solvers can agree to 1e-9
    FitResult r = problem.fit(o);
    // Interpolation: exact at the nodes (tolerance: 1e-9 relative to the coordinates).
    for (std::size_t i = 0; i < s.nodes.size(); ++i)
      EXPECT_LT(relErr(r.model.evaluate(s.nodes[i].measPos), s.nodes[i].truePos), 1e-9);
    auto ref = fieldcal::testing::referenceFit(
        s.measuredPoints(), s.truePoints(), c.kernel.exponent, o.r2,
        c.kernel.family == KernelFamily::Polyharmonic, polyTermCount(c.poly),
        c.target == Target::Displacement);
    for (const auto& q : queries) EXPECT_LT(relErr(r.model.evaluate(q), ref(q)), 1e-9);
  }
}

TEST(Fit, LinearTailReproducesAffineFieldsExactly) {
  Snapshot s = latticeSnapshot();
  Eigen::Matrix3d M;
  M << 1.05, 0.02, -0.01, 0.03, 0.97, 0.04, -0.02, 0.01, 1.1;
  Eigen::Vector3d t(3, -7, 12);
  std::vector<Eigen::Vector3d> truth;
  for (const auto& n : s.nodes) truth.push_back(M * n.measPos + t);
  FitProblem problem(s.measuredPoints(), truth);
  for (Kernel k : {Kernel::hmq(), Kernel::rmq(), Kernel::polyharmonic(3)})
    for (Target tg : {Target::Position, Target::Displacement}) {
      FitOptions o;
      o.kernel = k;
      o.target = tg;
      o.poly = PolyTail::Linear;
      o.r2 = 500;
      FitResult r = problem.fit(o);
      // The tail absorbs the affine map; the radial coefficients vanish up to rounding.
      for (const auto& q : fieldcal::testing::queryPoints(100, 3))
        EXPECT_LT((r.model.evaluate(q) - (M * q + t)).norm(), 1e-8 * (M * q + t).norm()) << k.name();
    }
}

TEST(Fit, ConstantTailReproducesConstantShift) {
  Snapshot s = latticeSnapshot(4, 4, 3);
  std::vector<Eigen::Vector3d> truth;
  for (const auto& n : s.nodes) truth.push_back(n.measPos + Eigen::Vector3d(5, -2, 1));
  FitProblem problem(s.measuredPoints(), truth);
  FitOptions o;
  o.poly = PolyTail::Constant;
  o.target = Target::Displacement;
  o.r2 = 400;
  FitResult r = problem.fit(o);
  for (const auto& q : fieldcal::testing::queryPoints(50, 4))
    EXPECT_LT((r.model.evaluate(q) - (q + Eigen::Vector3d(5, -2, 1))).norm(), 1e-9);
}

namespace {
// The options the cross-validation tests use for a combination (R^2 = 900 cm^2; with a
// linear tail also smoothing, so the formulas are checked with lambda > 0 too).
FitOptions crossValidationOptions(const Combo& c) {
  FitOptions o;
  o.kernel = c.kernel;
  o.target = c.target;
  o.poly = c.poly;
  o.r2 = 900;
  o.smoothing = c.poly == PolyTail::Linear ? 0.5 : 0.0;
  return o;
}
}  // namespace

TEST(Fit, RippaLeaveOneOutEqualsBruteForce) {
  Snapshot s = latticeSnapshot(4, 4, 3, 0.5, 11);
  auto P = s.measuredPoints();
  auto Q = s.truePoints();
  FitProblem problem(P, Q);
  for (const Combo& c : allCombos()) {
    SCOPED_TRACE(c.kernel.name() + " " + targetName(c.target) + " " + polyName(c.poly));
    const FitOptions o = crossValidationOptions(c);
    LeaveOneOut loo = problem.leaveOneOut(o);
    for (std::size_t k = 0; k < P.size(); ++k) {
      Eigen::Vector3d brute = fieldcal::testing::bruteForceLooError(P, Q, k, o);
      EXPECT_LT((loo.errors[k] - brute).norm(), 1e-7 * std::max(1.0, brute.norm()));
    }
  }
}

TEST(Fit, SmoothingTradesNodeExactnessForStability) {
  Snapshot s = latticeSnapshot(5, 5, 3, 1.0, 5);
  FitProblem problem(s.measuredPoints(), s.truePoints());
  FitOptions o;
  o.r2 = 900;
  o.smoothing = 5.0;
  FitResult r = problem.fit(o);
  double maxDev = 0;
  for (const auto& n : s.nodes) maxDev = std::max(maxDev, (r.model.evaluate(n.measPos) - n.truePos).norm());
  EXPECT_GT(maxDev, 1e-3);  // no longer interpolates
  // HMQ is conditionally negative definite: smoothing lambda enters as A - lambda I.
  auto ref = fieldcal::testing::referenceFit(s.measuredPoints(), s.truePoints(), 0.5, 900, false, 4, true, -5.0);
  for (const auto& q : fieldcal::testing::queryPoints(50, 9))
    EXPECT_LT((r.model.evaluate(q) - ref(q)).norm(), 1e-9 * ref(q).norm());
}

TEST(Fit, SmoothingHasTheKernelsDefinitenessSignSoEveryLambdaIsWellPosed) {
  // (A + s lambda I) with s = the kernel's definiteness sign is a Tikhonov problem for
  // every lambda: it never becomes singular, and the node residual grows monotonically
  // with lambda towards the least-squares polynomial. With the wrong sign (+lambda for
  // the conditionally negative definite HMQ and r) lambda sweeps the matrix through
  // singularity, where the fit fails or its residual jumps.
  EXPECT_EQ(Kernel::hmq().definitenessSign(), -1);
  EXPECT_EQ(Kernel::polyharmonic(1).definitenessSign(), -1);
  EXPECT_EQ(Kernel::rmq().definitenessSign(), 1);
  EXPECT_EQ(Kernel::polyharmonic(3).definitenessSign(), 1);
  Snapshot s = latticeSnapshot(5, 5, 3, 1.0, 8);
  FitProblem problem(s.measuredPoints(), s.truePoints());
  for (Kernel k : {Kernel::hmq(), Kernel::polyharmonic(1), Kernel::polyharmonic(3)}) {
    SCOPED_TRACE(k.name());
    FitOptions o;
    o.kernel = k;
    o.r2 = 900;
    const double h = problem.meanNearestNeighbour();
    const double phiH = std::abs(k(h * h, o.r2));
    double previous = -1;
    for (int step = 0; step <= 24; ++step) {
      o.smoothing = phiH * std::pow(10.0, -3.0 + 0.25 * step);
      FitResult r = problem.fit(o);
      double sumSq = 0;
      for (const auto& n : s.nodes) sumSq += (r.model.evaluate(n.measPos) - n.truePos).squaredNorm();
      const double rms = std::sqrt(sumSq / double(s.nodes.size()));
      EXPECT_GE(rms, previous * (1 - 1e-9)) << "lambda " << o.smoothing;
      previous = rms;
    }
  }
}

TEST(Fit, IllPosedSystemsAreClearErrors) {
  Snapshot s = latticeSnapshot(3, 3, 2);
  auto P = s.measuredPoints();
  auto Q = s.truePoints();
  // Duplicate node.
  auto P2 = P;
  P2[3] = P2[1];
  EXPECT_THROW(FitProblem(P2, Q), FitError);
  // Too few nodes for a linear tail.
  std::vector<Eigen::Vector3d> few(P.begin(), P.begin() + 4), fewQ(Q.begin(), Q.begin() + 4);
  FitOptions lin;
  lin.poly = PolyTail::Linear;
  EXPECT_THROW(FitProblem(few, fewQ).fit(lin), FitError);
  // Coplanar points with a linear tail.
  std::vector<Eigen::Vector3d> flat, flatQ;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      flat.push_back({i * 10.0, j * 10.0, 5.0});
      flatQ.push_back({i * 10.0, j * 10.0, 6.0});
    }
  try {
    FitProblem(flat, flatQ).fit(lin);
    ADD_FAILURE() << "coplanar linear fit accepted";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos);
  }
  // Bad options.
  FitOptions bad;
  bad.r2 = -1;
  EXPECT_THROW(FitProblem(P, Q).fit(bad), FitError);
  bad = FitOptions{};
  bad.smoothing = -0.1;
  EXPECT_THROW(FitProblem(P, Q).fit(bad), FitError);
  // r^3 without a linear tail is not well posed.
  FitOptions r3;
  r3.kernel = Kernel::polyharmonic(3);
  r3.poly = PolyTail::Constant;
  EXPECT_THROW(FitProblem(P, Q).fit(r3), FitError);
  // Mismatched sizes and non-finite values.
  EXPECT_THROW(FitProblem(P, std::vector<Eigen::Vector3d>(Q.begin(), Q.end() - 1)), FitError);
  auto Pn = P;
  Pn[0].x() = std::nan("");
  EXPECT_THROW(FitProblem(Pn, Q), FitError);
}

TEST(Fit, ReportsDiagnostics) {
  Snapshot s = latticeSnapshot();
  FitProblem problem(s.measuredPoints(), s.truePoints());
  EXPECT_NEAR(problem.meanNearestNeighbour(), 48.0, 2.0);  // lattice spacing ~48 cm
  FitOptions o;
  FitResult r = problem.fit(o);
  EXPECT_GT(r.diagnostics.rcond, 0.0);
  EXPECT_LT(r.diagnostics.rcond, 1.0);
  EXPECT_LT(r.diagnostics.maxNodeResidual, 1e-8);
}

TEST(Kernel, ParsesNamesAndRejectsInvalidExponents) {
  EXPECT_EQ(Kernel::parse("hmq")->exponent, 0.5);
  EXPECT_EQ(Kernel::parse("rmq")->exponent, -0.5);
  EXPECT_EQ(Kernel::parse("mq", 0.25)->exponent, 0.25);
  EXPECT_FALSE(Kernel::parse("mq"));
  EXPECT_FALSE(Kernel::parse("mq", 1.0));  // polynomial: singular
  EXPECT_FALSE(Kernel::parse("hmq", 0.3));
  EXPECT_FALSE(Kernel::parse("gauss"));
  EXPECT_EQ(Kernel::parse("r3")->family, KernelFamily::Polyharmonic);
  // HMQ is exponent +1/2 (the paper's first formula printed the reciprocal).
  EXPECT_DOUBLE_EQ(Kernel::hmq()(9.0, 16.0), 5.0);
  EXPECT_DOUBLE_EQ(Kernel::rmq()(9.0, 16.0), 0.2);
}
