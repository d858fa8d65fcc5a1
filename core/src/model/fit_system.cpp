// Assembling and factorising the collocation system (fit_system.h): what every solve of
// the fit and of its leave-one-out shares.
#include "model/fit_system.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "model/saddle_solver.h"

namespace fieldcal {

namespace detail {

void validateFitOptions(const FitOptions& o, std::size_t nodes, int tailTerms, bool coplanar) {
  if (o.kernel.usesR2() && !(std::isfinite(o.r2) && o.r2 > 0))
    throw FitError("R^2 must be a positive finite number (got " + formatDouble(o.r2) + ")");
  if (!(std::isfinite(o.smoothing) && o.smoothing >= 0))
    throw FitError("smoothing must be >= 0 (got " + formatDouble(o.smoothing) + ")");
  if (!std::isfinite(o.kernel.exponent))
    throw FitError("kernel exponent must be finite");
  int degree = int(o.poly);
  if (degree < o.kernel.minimumPolyDegree())
    throw FitError("kernel " + o.kernel.name() + " needs at least a " +
                   (o.kernel.minimumPolyDegree() == 0 ? "constant" : "linear") +
                   " polynomial tail");
  std::size_t terms = std::size_t(tailTerms);
  if (nodes < terms + 1)
    throw FitError("too few nodes (" + std::to_string(nodes) + ") for a " + polyName(o.poly) +
                   " polynomial tail: need at least " + std::to_string(terms + 1));
  if (o.poly == PolyTail::Linear && !o.tailInPlane && coplanar)
    throw FitError("the measured points are coplanar: a linear tail across their plane is not "
                   "determined",
                   FitRemedy::TailInPlane);
}

namespace {
// Large matrices on transparent huge pages where the kernel offers them only on request
// (THP "madvise", Debian's default): 2 MB pages cut the first-touch page faults of a
// 130 MB system 512-fold (measured at N = 4096: faults were 15 % of a fit's time).
void adviseHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 4 * kHuge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
#else
  (void)data;
  (void)bytes;
#endif
}

// phi(|P_i - P_j|) for i >= j into M's lower triangle; returns the largest |phi|. The
// common kernels get their own loop (the same expressions as Kernel::operator(), without
// its per-call dispatch), so the sqrt vectorises.
template <class Phi>
double fillLower(const std::vector<Eigen::Vector3d>& pts, Eigen::MatrixXd& M, Phi phi) {
  const long n = long(pts.size());
  double maxAbs = 0;
  for (long j = 0; j < n; ++j) {
    const Eigen::Vector3d pj = pts[size_t(j)];
    double* col = M.col(j).data();
#pragma omp simd reduction(max : maxAbs)
    for (long i = j; i < n; ++i) {
      const double v = phi((pts[size_t(i)] - pj).squaredNorm());
      col[i] = v;
      maxAbs = std::max(maxAbs, std::abs(v));
    }
  }
  return maxAbs;
}

double fillKernelLower(const Kernel& k, double r2, const std::vector<Eigen::Vector3d>& pts,
                       Eigen::MatrixXd& M) {
  if (k.family == KernelFamily::Polyharmonic && k.exponent == 1.0)
    return fillLower(pts, M, [](double d2) { return std::sqrt(d2); });
  if (k.family == KernelFamily::Polyharmonic && k.exponent == 3.0)
    return fillLower(pts, M, [](double d2) { return d2 * std::sqrt(d2); });
  if (k.family == KernelFamily::Multiquadric && k.exponent == 0.5)
    return fillLower(pts, M, [r2](double d2) { return std::sqrt(d2 + r2); });
  if (k.family == KernelFamily::Multiquadric && k.exponent == -0.5)
    return fillLower(pts, M, [r2](double d2) { return 1.0 / std::sqrt(d2 + r2); });
  return fillLower(pts, M, [&k, r2](double d2) { return k(d2, r2); });
}
}  // namespace

void assembleSystem(const std::vector<Eigen::Vector3d>& measured, const FitOptions& o,
                    const Eigen::Matrix3Xd& tailAxes, ScaledSystem& sys) {
  const long n = long(measured.size());
  const long axes = o.poly == PolyTail::Linear ? tailAxes.cols() : 0;
  const long m = o.poly == PolyTail::None ? 0 : 1 + axes;
  Eigen::MatrixXd& M = sys.matrix;
  // The lower triangle is all the solver reads. No setZero: on a fresh 130 MB matrix
  // (N = 4096) zeroing costs as much as the assembly, in page faults.
  if (M.rows() != n + m || M.cols() != n + m) {
    M.resize(n + m, n + m);
    adviseHugePages(M.data(), std::size_t(M.size()) * sizeof(double));
  }
  M.bottomRightCorner(m, m).setZero();
  // The kernel block column by column (contiguous), from the points: at N = 4096
  // computing |P_i - P_j|^2 again is cheaper than reading a cached 130 MB matrix.
  double maxKernel = fillKernelLower(o.kernel, o.r2, measured, M);
  if (o.smoothing > 0)
    M.topLeftCorner(n, n).diagonal().array() += o.kernel.definitenessSign() * o.smoothing;
  sys.scale = Eigen::VectorXd::Ones(n + m);
  if (m == 0) return;
  if (!(maxKernel > 0)) maxKernel = 1;
  sys.scale(n) = maxKernel;  // the constant column's entries are 1
  for (long k = 0; k < axes; ++k) {
    double maxAbs = 0;
    for (const auto& p : measured) maxAbs = std::max(maxAbs, std::abs(tailAxes.col(k).dot(p)));
    sys.scale(n + 1 + k) = maxAbs > 0 ? maxKernel / maxAbs : 1.0;
  }
  for (long i = 0; i < n; ++i) {  // P^T below the kernel block (P itself is not needed)
    M(n, i) = sys.scale(n);
    for (long k = 0; k < axes; ++k)
      M(n + 1 + k, i) = tailAxes.col(k).dot(measured[size_t(i)]) * sys.scale(n + 1 + k);
  }
}

void refillSystem(const std::vector<Eigen::Vector3d>& measured, const FitOptions& o,
                  const Eigen::Matrix3Xd& tailAxes, Eigen::MatrixXd& matrix) {
  ScaledSystem sys;
  sys.matrix = std::move(matrix);
  assembleSystem(measured, o, tailAxes, sys);
  matrix = std::move(sys.matrix);
}

int conditionalOrder(const Kernel& k) {
  // ceil(mu) for the multiquadric with mu > 0, 0 (positive definite) for mu < 0,
  // (k + 1) / 2 for r^k (Micchelli 1986).
  if (k.family == KernelFamily::Polyharmonic) return (int(k.exponent) + 1) / 2;
  return k.exponent > 0 ? int(std::ceil(k.exponent)) : 0;
}

Eigen::MatrixXd assembleTargets(const std::vector<Eigen::Vector3d>& measured,
                                const std::vector<Eigen::Vector3d>& truth, Target target,
                                int polyTerms) {
  const long n = long(measured.size());
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n + polyTerms, 3);
  for (long i = 0; i < n; ++i) {
    Eigen::Vector3d y = truth[size_t(i)];
    if (target == Target::Displacement) y -= measured[size_t(i)];
    Y.row(i) = y.transpose();
  }
  return Y;
}

SaddleSolver factoriseSystem(const std::vector<Eigen::Vector3d>& measured, const FitOptions& o,
                             const Eigen::Matrix3Xd& tailAxes, Eigen::VectorXd* scale, Eigen::MatrixXd storage) {
  ScaledSystem sys;
  sys.matrix = std::move(storage);
  assembleSystem(measured, o, tailAxes, sys);
  if (scale) *scale = std::move(sys.scale);
  // The refill is called only while the solver is built, so it may refer to the arguments.
  const auto refill = [&](Eigen::MatrixXd& M) { refillSystem(measured, o, tailAxes, M); };
  // The solver factorises the assembled matrix in place: no second N x N copy.
  return SaddleSolver(std::move(sys.matrix), long(measured.size()), o.kernel.definitenessSign(), conditionalOrder(o.kernel),
                      refill);
}

}  // namespace detail

}  // namespace fieldcal
