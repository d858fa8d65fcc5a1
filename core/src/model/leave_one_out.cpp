// Rippa's closed forms over one factorisation (fit.h): the system inverse, leave-one-out,
// and leave-one-out at every smoothing lambda from one eigendecomposition.
#include "fieldcal/model/fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "fieldcal/base/errors.h"
#include "model/fit_system.h"
#include "model/saddle_solver.h"

namespace fieldcal {

namespace {

using InvertedSystem = SystemInverse;

FitOptions withSmoothing(FitOptions o, double lambda) {
  o.smoothing = lambda;
  return o;
}

// Rippa (1999): the error of the interpolant built without node k, at node k, is
// c_k / (M^-1)_kk for the full (augmented) system M c = y.
// From the coefficients X (kernel rows first) and the diagonal of M^-1's kernel block.
LeaveOneOut leaveOneOutFrom(const Eigen::MatrixXd& X, const Eigen::VectorXd& minvDiagonal, double rcond,
                            const FitOptions& o, const std::vector<bool>& interior) {
  const long n = long(interior.size());
  LeaveOneOut out;
  out.rcond = rcond;
  out.errors.resize(size_t(n));
  double sumSq = 0, sum = 0, interiorSq = 0;
  for (long k = 0; k < n; ++k) {
    Eigen::Vector3d e = -X.block<1, 3>(k, 0).transpose() / minvDiagonal(k);  // predicted minus held-out
    out.errors[size_t(k)] = e;
    double len = e.norm();
    sumSq += len * len;
    if (interior[size_t(k)]) {
      interiorSq += len * len;
      ++out.interiorCount;
    }
    sum += len;
    out.max = std::max(out.max, len);
  }
  out.rms = std::sqrt(sumSq / double(n));
  out.mean = sum / double(n);
  if (out.interiorCount > 0) out.interiorRms = std::sqrt(interiorSq / double(out.interiorCount));
  out.effectiveDof = double(n) - o.kernel.definitenessSign() * o.smoothing * minvDiagonal.head(n).sum();
  if (!std::isfinite(out.rms)) throw FitError("leave-one-out errors are not finite");
  return out;
}

}  // namespace

SystemInverse FitProblem::invert(const FitOptions& o) const {
  const int m = tailTermCount(o);
  detail::validateFitOptions(o, size(), m, measuredCoplanar_);
  detail::SaddleSolver solver = detail::factoriseSystem(measured_, o, tailAxes(o.tailInPlane), nullptr);
  Eigen::MatrixXd Y = detail::assembleTargets(measured_, truth_, o.target, m);
  if (!(solver.rcond() >= detail::kMinRcond))
    throw FitError("the interpolation system is singular or too ill-conditioned");
  SystemInverse inv;
  inv.coefficients = solver.solve(Y);
  inv.rcond = solver.rcond();
  inv.inverse = solver.takeKernelInverse();
  return inv;
}

LeaveOneOut leaveOneOutFrom(const InvertedSystem& inv, const FitOptions& o, const std::vector<bool>& interior) {
  const long n = long(interior.size());
  return leaveOneOutFrom(inv.coefficients, inv.inverse.diagonal().head(n), inv.rcond, o, interior);
}

LeaveOneOut FitProblem::leaveOneOut(const FitOptions& o) const {
  return leaveOneOutFrom(invert(o), o, interior_);
}

std::vector<std::optional<LeaveOneOut>> FitProblem::leaveOneOutOverSmoothing(
    const FitOptions& base, const std::vector<double>& lambdas) const {
  std::vector<std::optional<LeaveOneOut>> out(lambdas.size());
  if (lambdas.empty()) return out;
  const int m = tailTermCount(base);
  FitOptions o0 = base;
  o0.smoothing = 0.0;
  detail::validateFitOptions(o0, size(), m, measuredCoplanar_);
  const int tailDegree = m == 0 ? -1 : m == 1 ? 0 : 1;
  // The conditioning of M(lambda) only improves with lambda (it adds to every eigenvalue
  // of the projected block): one factorisation at the smallest lambda vouches for all.
  const double smallest = *std::min_element(lambdas.begin(), lambdas.end());
  auto oneByOne = [&] {
    for (std::size_t i = 0; i < lambdas.size(); ++i) {
      try {
        out[i] = leaveOneOut(withSmoothing(base, lambdas[i]));
      } catch (const FitError&) {
      }
    }
    return out;
  };
  if (detail::conditionalOrder(base.kernel) > tailDegree + 1 || !(smallest >= 0)) return oneByOne();
  double rcond = 0;
  try {
    rcond = detail::factoriseSystem(measured_, withSmoothing(base, smallest), tailAxes(base.tailInPlane), nullptr)
                .rcond();
  } catch (const FitError&) {
    return oneByOne();
  }
  if (!(rcond >= detail::kMinRcond)) return oneByOne();
  detail::ScaledSystem sys;
  detail::assembleSystem(measured_, o0, tailAxes(base.tailInPlane), sys);
  const Eigen::MatrixXd Y = detail::assembleTargets(measured_, truth_, base.target, m);
  std::optional<detail::SmoothingLadder> ladder;
  try {
    ladder.emplace(std::move(sys.matrix), long(size()), base.kernel.definitenessSign(), Y);
  } catch (const FitError&) {
    return oneByOne();
  }
  Eigen::MatrixXd X;
  Eigen::VectorXd diagonal;
  for (std::size_t i = 0; i < lambdas.size(); ++i) {
    ladder->at(lambdas[i], X, diagonal);
    try {
      out[i] = leaveOneOutFrom(X, diagonal, rcond, withSmoothing(base, lambdas[i]), interior_);
    } catch (const FitError&) {
    }
  }
  return out;
}

}  // namespace fieldcal
