// The dense solver itself (core/src/model/saddle_solver.h) at 452 unknowns, past the
// LAPACK threshold, on every path — including the symmetric indefinite fallback, which a
// fit reaches only when a projected block is numerically not positive definite, so it is
// forced here by claiming a kernel order that the tail does not cover. Ground truth: the
// same system, both triangles, solved and inverted by full-pivoting LU in long double.
// ctest runs this with LAPACK and with FIELDCAL_NO_LAPACK=1 (Eigen's LLT and LU).
#include <gtest/gtest.h>

#include "fieldcal/model/fit.h"
#include "model/fit_system.h"
#include "model/saddle_solver.h"
#include "synthetic.h"

using namespace fieldcal;
using fieldcal::detail::SaddleSolver;
using fieldcal::detail::SolverPath;

namespace {

using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

struct System {
  Eigen::MatrixXd lower;  // as assembled: the lower triangle is what the solver reads
  Eigen::MatrixXd full;   // both triangles
  long n = 0;
};

System assemble(const std::vector<Eigen::Vector3d>& pts, const FitOptions& o) {
  System s;
  s.n = long(pts.size());
  detail::ScaledSystem sys;
  detail::assembleSystem(pts, o, Eigen::Matrix3d::Identity(), sys);
  s.lower = sys.matrix;
  s.full = sys.matrix;
  s.full.triangularView<Eigen::StrictlyUpper>() = s.full.transpose();
  return s;
}

double relDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

struct PathCase {
  const char* what;
  Kernel kernel;
  PolyTail poly;
  int order;  // passed to the solver; > the tail's degree + 1 forces the indefinite path
  SolverPath expected;
};

}  // namespace

TEST(SaddleSolver, EveryPathSolvesAndInvertsLikeLongDoubleLuAt452Unknowns) {
  const Snapshot snap = fieldcal::testing::latticeSnapshot(8, 8, 7, 0.05);
  const auto pts = snap.measuredPoints();
  const double h = FitProblem(pts, snap.truePoints()).meanNearestNeighbour();
  const PathCase cases[] = {
      {"projected (hmq, linear tail)", Kernel::hmq(), PolyTail::Linear, 1, SolverPath::ProjectedCholesky},
      {"bordered (hmq, no tail)", Kernel::hmq(), PolyTail::None, 1, SolverPath::BorderedCholesky},
      {"indefinite, forced (hmq, linear tail)", Kernel::hmq(), PolyTail::Linear, 5, SolverPath::SymmetricIndefinite},
      {"indefinite, forced (hmq, no tail)", Kernel::hmq(), PolyTail::None, 5, SolverPath::SymmetricIndefinite},
  };
  for (const PathCase& c : cases) {
    SCOPED_TRACE(c.what);
    FitOptions o;
    o.kernel = c.kernel;
    o.poly = c.poly;
    o.r2 = h * h;
    const System s = assemble(pts, o);
    ASSERT_GE(s.full.rows(), 448);
    const Eigen::MatrixXd rhs = Eigen::MatrixXd::Random(s.full.rows(), 3);
    const MatL A = s.full.cast<long double>();
    const Eigen::FullPivLU<MatL> ref(A);
    const Eigen::MatrixXd x = ref.solve(rhs.cast<long double>()).cast<double>();
    const Eigen::MatrixXd inv = ref.inverse().cast<double>();

    SaddleSolver solver(s.lower, s.n, c.kernel.definitenessSign(), c.order,
                        [&](Eigen::MatrixXd& M) { M = s.lower; });
    EXPECT_EQ(int(solver.path()), int(c.expected));
    EXPECT_GT(solver.rcond(), 0.0);
    // rcond estimates 1 / (|M|_1 |M^-1|_1): within a factor 3 of the exact value (the
    // Hager-Higham estimate is a lower bound of |M^-1|_1, usually exact).
    const double exact = 1.0 / (s.full.cwiseAbs().colwise().sum().maxCoeff() *
                                inv.cwiseAbs().colwise().sum().maxCoeff());
    EXPECT_GT(solver.rcond(), exact * 0.999);
    EXPECT_LT(solver.rcond(), exact * 3.0);
    // Measured: <= 3e-12 relative on every path, with LAPACK and with Eigen alone
    // (rcond ~3e-6); bound 1e-9.
    EXPECT_LT(relDiff(solver.solve(rhs), x), 1e-9);
    const Eigen::MatrixXd kernelInverse = solver.takeKernelInverse();
    EXPECT_LT(relDiff(kernelInverse.topLeftCorner(s.n, s.n), inv.topLeftCorner(s.n, s.n)), 1e-9);
    if (s.full.rows() > s.n) {
      EXPECT_TRUE(std::isnan(kernelInverse(s.n, 0)));  // the tail's rows are not computed
    }
  }
}

TEST(SaddleSolver, ASingularSystemIsReportedNotSolved) {
  // Two coincident nodes make two identical kernel rows.
  const Snapshot snap = fieldcal::testing::latticeSnapshot(8, 8, 7);
  std::vector<Eigen::Vector3d> pts = snap.measuredPoints();
  pts[5] = pts[4];
  for (int order : {1, 5}) {
    FitOptions o;
    o.kernel = Kernel::hmq();
    o.poly = PolyTail::Linear;
    o.r2 = 900;
    const System s = assemble(pts, o);
    SaddleSolver solver(s.lower, s.n, o.kernel.definitenessSign(), order,
                        [&](Eigen::MatrixXd& M) { M = s.lower; });
    EXPECT_LT(solver.rcond(), 1e-14) << "order " << order;
  }
}
