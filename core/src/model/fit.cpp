// Fitting the interpolant to its nodes (fit.h FitProblem::fit): one factorisation of the
// equilibrated system, the position (and orientation) right-hand sides, the checks of the
// solution, and the Model it makes.
#include "fieldcal/model/fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/model/lapack_threshold.h"
#include "model/fit_system.h"
#include "model/saddle_solver.h"

namespace fieldcal {

namespace {
// Small systems reuse one matrix per thread: the interactive R^2 slider refits many times
// a second, and a fresh ~200 KB buffer per fit costs more in page faults than the LU.
constexpr long kWorkspaceReuseLimit = kLapackMinUnknowns;  // fieldcal/model/lapack_threshold.h
Eigen::MatrixXd& threadWorkspace() {
  thread_local Eigen::MatrixXd workspace;
  return workspace;
}
}  // namespace

FitResult FitProblem::fit(const FitOptions& o) const {
  const int m = tailTermCount(o);
  detail::validateFitOptions(o, size(), m, measuredCoplanar_);
  const Eigen::Matrix3Xd& axes = tailAxes(o.tailInPlane);
  const long n = long(size());
  const bool reuse = n + m < kWorkspaceReuseLimit;
  Eigen::VectorXd equilibration;  // D: the solution is D z
  detail::SaddleSolver solver =
      detail::factoriseSystem(measured_, o, axes, &equilibration, reuse ? std::move(threadWorkspace()) : Eigen::MatrixXd());
  // The targets' polynomial rows are zero, so D y = y.
  Eigen::MatrixXd Y = detail::assembleTargets(measured_, truth_, o.target, m);
  const bool rot = hasOrientations();
  if (rot) {  // three more right-hand sides: the orientation error's rotation vectors
    Y.conservativeResize(Eigen::NoChange, 6);
    Y.rightCols<3>().setZero();
    for (long i = 0; i < n; ++i) Y.block<1, 3>(i, 3) = rotationTargets_[size_t(i)].transpose();
  }
  Eigen::MatrixXd Z = solver.solve(Y);  // one factorisation, all right-hand sides
  Eigen::MatrixXd X = equilibration.asDiagonal() * Z;
  const double rcond = solver.rcond();
  if (reuse) threadWorkspace() = solver.release();
  FitResult r;
  r.diagnostics.rcond = rcond;
  if (!X.allFinite() || !(r.diagnostics.rcond >= detail::kMinRcond))
    throw FitError("the interpolation system is singular or too ill-conditioned (rcond " +
                   formatDouble(r.diagnostics.rcond) + "); try a smaller R^2, smoothing, or " +
                   "a different kernel/polynomial");
  // Residual of the node equations, recomputed from the points (O(N^2), no matrix):
  // E = K X - Y, accumulated a column of K at a time (contiguous) over its lower triangle.
  Eigen::MatrixXd E = -Y.topLeftCorner(n, 3);
  for (long j = 0; j < n; ++j) {
    const Eigen::Vector3d pj = measured_[size_t(j)];
    const Eigen::RowVector3d xj = X.block<1, 3>(j, 0);
    Eigen::RowVector3d fromLower = Eigen::RowVector3d::Zero();
    E.row(j) += o.kernel(0.0, o.r2) * xj;
    for (long i = j + 1; i < n; ++i) {
      const double k = o.kernel((measured_[size_t(i)] - pj).squaredNorm(), o.r2);
      E.row(i) += k * xj;                          // K(i, j) X_j
      fromLower += k * X.block<1, 3>(i, 0);        // K(j, i) X_i
    }
    E.row(j) += fromLower;
  }
  double maxRes = 0, sumSq = 0;
  for (long i = 0; i < n; ++i) {
    Eigen::RowVector3d e = E.row(i);
    e += o.kernel.definitenessSign() * o.smoothing * X.block<1, 3>(i, 0);
    if (m >= 1) e += X.block<1, 3>(n, 0);
    for (long k = 0; k + 1 < m; ++k) e += axes.col(k).dot(measured_[size_t(i)]) * X.block<1, 3>(n + 1 + k, 0);
    double len = e.norm();
    maxRes = std::max(maxRes, len);
    sumSq += len * len;
  }
  r.diagnostics.maxNodeResidual = maxRes;
  r.diagnostics.rmsNodeResidual = std::sqrt(sumSq / double(n));
  double scale = std::max(1.0, Y.leftCols<3>().cwiseAbs().maxCoeff());
  if (!(maxRes <= detail::kMaxRelativeNodeResidual * scale))
    throw FitError("the interpolation system could not be solved accurately (node residual " +
                   formatDouble(maxRes) + "); try a smaller R^2 or smoothing");

  Model& model = r.model;
  model.kernel = o.kernel;
  model.r2 = o.kernel.usesR2() ? o.r2 : 0.0;
  model.target = o.target;
  model.poly = o.poly;
  model.smoothing = o.smoothing;
  model.centers = measured_;
  model.coefficients.resize(size_t(n));
  for (long i = 0; i < n; ++i) model.coefficients[size_t(i)] = X.block<1, 3>(i, 0).transpose();
  // The tail in x, y, z: sum over axes a of (a . p) d_a, so row k of the linear terms is
  // sum_a a_k d_a (the in-plane tail has no term along the normal).
  if (m >= 1) model.polyCoefficients.row(0) = X.block<1, 3>(n, 0);
  if (m > 1) model.polyCoefficients.bottomRows<3>() = axes * X.block(n + 1, 0, m - 1, 3);
  if (rot) {
    OrientationModel om;
    om.reference = rotationReference_;
    om.coefficients.resize(size_t(n));
    for (long i = 0; i < n; ++i) om.coefficients[size_t(i)] = X.block<1, 3>(i, 3).transpose();
    if (m >= 1) om.polyCoefficients.row(0) = X.block<1, 3>(n, 3);
    if (m > 1) om.polyCoefficients.bottomRows<3>() = axes * X.block(n + 1, 3, m - 1, 3);
    model.orientation = std::move(om);
  }
  return r;
}

}  // namespace fieldcal
