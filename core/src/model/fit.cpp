#include "fieldcal/model/fit.h"
#include "fieldcal/base/convex_hull.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/rotation.h"
#include "model/saddle_solver.h"
#include "model/fit_system.h"

namespace fieldcal {

const char* targetName(Target t) { return t == Target::Position ? "position" : "displacement"; }

std::optional<Target> parseTarget(std::string_view s) {
  if (s == "position") return Target::Position;
  if (s == "displacement") return Target::Displacement;
  return std::nullopt;
}

const char* polyName(PolyTail p) {
  switch (p) {
    case PolyTail::None: return "none";
    case PolyTail::Constant: return "constant";
    case PolyTail::Linear: return "linear";
  }
  return "none";
}

std::optional<PolyTail> parsePoly(std::string_view s) {
  if (s == "none") return PolyTail::None;
  if (s == "constant") return PolyTail::Constant;
  if (s == "linear") return PolyTail::Linear;
  return std::nullopt;
}

const char* modelFormName(ModelForm f) {
  switch (f) {
    case ModelForm::Interpolant: return "interpolant";
    case ModelForm::None: return "none";
    case ModelForm::Rigid: return "rigid";
    case ModelForm::Affine: return "affine";
  }
  return "interpolant";
}

std::optional<ModelForm> parseModelForm(std::string_view s) {
  for (ModelForm f : {ModelForm::Interpolant, ModelForm::None, ModelForm::Rigid, ModelForm::Affine})
    if (s == modelFormName(f)) return f;
  return std::nullopt;
}

int polyTermCount(PolyTail p) { return p == PolyTail::None ? 0 : p == PolyTail::Constant ? 1 : 4; }

std::optional<std::pair<std::size_t, std::size_t>> findCoincidentPoints(
    const std::vector<Eigen::Vector3d>& points, double tolerance) {
  // Sweep in x order: only points within `tolerance` in x can coincide.
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return points[a].x() < points[b].x(); });
  for (std::size_t a = 0; a < order.size(); ++a)
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      if (points[order[b]].x() - points[order[a]].x() > tolerance) break;
      if ((points[order[a]] - points[order[b]]).norm() <= tolerance)
        return std::make_pair(std::min(order[a], order[b]), std::max(order[a], order[b]));
    }
  return std::nullopt;
}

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

}  // namespace detail

namespace {
// Each point's distance to its nearest other point: a sweep in x order that stops once
// the x gap alone exceeds the best distance (near O(N log N) on a lattice, not O(N^2)).
std::vector<double> nearestNeighbourDistances(const std::vector<Eigen::Vector3d>& pts) {
  const std::size_t n = pts.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts[a].x() < pts[b].x(); });
  std::vector<double> best2(n, std::numeric_limits<double>::infinity());
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double dx = pts[order[b]].x() - pts[order[a]].x();
      if (dx * dx > best2[order[a]]) break;  // the rest of a's candidates are farther in x
      const double d2 = (pts[order[a]] - pts[order[b]]).squaredNorm();
      best2[order[a]] = std::min(best2[order[a]], d2);
      best2[order[b]] = std::min(best2[order[b]], d2);
    }
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = std::sqrt(best2[i]);
  return out;
}

// Small systems reuse one matrix per thread: the interactive R^2 slider refits many times
// a second, and a fresh ~200 KB buffer per fit costs more in page faults than the LU.
constexpr long kWorkspaceReuseLimit = kLapackMinUnknowns;  // fieldcal/model/lapack_threshold.h
Eigen::MatrixXd& threadWorkspace() {
  thread_local Eigen::MatrixXd workspace;
  return workspace;
}
}  // namespace

FitProblem::FitProblem(std::vector<Eigen::Vector3d> measured, std::vector<Eigen::Vector3d> truth)
    : measured_(std::move(measured)), truth_(std::move(truth)) {
  if (measured_.size() != truth_.size())
    throw FitError("measured and true point counts differ (" + std::to_string(measured_.size()) +
                   " vs " + std::to_string(truth_.size()) + ")");
  if (measured_.size() < 2) throw FitError("a fit needs at least two nodes");
  for (std::size_t i = 0; i < measured_.size(); ++i)
    if (!measured_[i].allFinite() || !truth_[i].allFinite())
      throw FitError("node " + std::to_string(i + 1) + " has a non-finite coordinate");
  const long n = long(measured_.size());
  // No N x N matrix here: a snapshot past the dense limit costs O(N) memory until a
  // dense fit assembles its system.
  double maxD2 = 0;
  for (long j = 0; j < n; ++j)
    for (long i = j + 1; i < n; ++i)
      maxD2 = std::max(maxD2, (measured_[size_t(i)] - measured_[size_t(j)]).squaredNorm());
  diameter_ = std::sqrt(maxD2);
  double tol = 1e-9 * std::max(1.0, diameter_);
  const std::vector<double> nearest = nearestNeighbourDistances(measured_);
  double sumNN = 0;
  for (long i = 0; i < n; ++i) {
    if (nearest[size_t(i)] <= tol)
      throw FitError("two nodes have the same measured position (node " + std::to_string(i + 1) +
                     "): the interpolation system would be singular");
    sumNN += nearest[size_t(i)];
  }
  meanNN_ = sumNN / double(n);
  // Interior nodes, for the leave-one-out figure that ignores extrapolation at the hull.
  // Judged in true space: the measured lattice is warped, and a node on a face bent
  // inwards lies deep inside the measured hull although leaving it out still extrapolates.
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  convexHullPlanes(truth_, normals, offsets);
  double trueSpacing = 0;  // mean nearest-neighbour distance of the true points
  for (double d : nearestNeighbourDistances(truth_)) trueSpacing += d / double(truth_.size());
  interior_.assign(measured_.size(), false);
  if (!normals.empty()) {
    for (std::size_t i = 0; i < measured_.size(); ++i) {
      double depth = std::numeric_limits<double>::infinity();
      for (std::size_t f = 0; f < normals.size(); ++f)
        depth = std::min(depth, offsets[f] - normals[f].dot(truth_[i]));
      interior_[i] = depth >= 0.25 * trueSpacing;
    }
  }
  // Planar nodes (a board, a desk): the tail's normal term would be fitted to the noise of
  // the readings across the plane, or be singular when they are exactly coplanar.
  auto spread = [](const std::vector<Eigen::Vector3d>& pts) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= double(pts.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov / double(pts.size()));
  };
  const auto measuredSpread = spread(measured_);
  const auto trueSpread = spread(truth_);
  const double trueThickness = std::sqrt(std::max(0.0, trueSpread.eigenvalues()(0)));
  const Eigen::Vector3d mev = measuredSpread.eigenvalues();
  measuredCoplanar_ = !(mev(0) > 1e-18 * mev(2));
  planar_ = trueThickness < 0.1 * trueSpacing || measuredCoplanar_;
  planeNormal_ = measuredSpread.eigenvectors().col(0).normalized();
  planeAxes_ = measuredSpread.eigenvectors().rightCols<2>();
}

int FitProblem::tailTermCount(const FitOptions& o) const {
  return o.poly == PolyTail::None ? 0 : o.poly == PolyTail::Constant ? 1 : 1 + int(tailAxes(o.tailInPlane).cols());
}

void FitProblem::setOrientations(const std::vector<Eigen::Quaterniond>& measured,
                                 const std::vector<Eigen::Quaterniond>& truth) {
  if (measured.size() != size() || truth.size() != size())
    throw FitError("orientations must be given for every node");
  std::vector<Eigen::Quaterniond> errors;
  errors.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) {
    if (!measured[i].coeffs().allFinite() || !truth[i].coeffs().allFinite())
      throw FitError("node " + std::to_string(i + 1) + " has a non-finite orientation");
    errors.push_back(truth[i].normalized() * measured[i].normalized().conjugate());  // G_i
  }
  rotationReference_ = meanRotation(errors);
  measuredOrientations_ = measured;
  trueOrientations_ = truth;
  rotationTargets_.clear();
  for (const auto& g : errors) rotationTargets_.push_back(rotationLog(rotationReference_.conjugate() * g));
}

void FitProblem::setLatticeIndices(const std::vector<std::array<int, 3>>& ijk) {
  if (ijk.size() != size()) throw FitError("lattice indices must be given for every node");
  planes_.clear();
  for (int axis = 0; axis < 3; ++axis) {
    int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
    for (const auto& v : ijk) lo = std::min(lo, v[size_t(axis)]), hi = std::max(hi, v[size_t(axis)]);
    for (int plane = lo + 1; plane < hi; ++plane) {  // the outer planes would extrapolate
      std::vector<std::size_t> group;
      for (std::size_t i = 0; i < ijk.size(); ++i)
        if (ijk[i][size_t(axis)] == plane) group.push_back(i);
      if (!group.empty() && group.size() < size()) planes_.push_back(std::move(group));
    }
  }
}

FitProblem::~FitProblem() = default;
FitProblem::FitProblem(FitProblem&&) noexcept = default;
FitProblem& FitProblem::operator=(FitProblem&&) noexcept = default;

FitResult FitProblem::fit(const FitOptions& o) const {
  const int m = tailTermCount(o);
  detail::validateFitOptions(o, size(), m, measuredCoplanar_);
  const Eigen::Matrix3Xd& axes = tailAxes(o.tailInPlane);
  const long n = long(size());
  const bool reuse = n + m < kWorkspaceReuseLimit;
  detail::ScaledSystem sys;
  if (reuse) sys.matrix = std::move(threadWorkspace());
  detail::assembleSystem(measured_, o, axes, sys);
  const auto refill = [&](Eigen::MatrixXd& M) { detail::refillSystem(measured_, o, axes, M); };
  // The targets' polynomial rows are zero, so D y = y.
  Eigen::MatrixXd Y = detail::assembleTargets(measured_, truth_, o.target, m);
  const bool rot = hasOrientations();
  if (rot) {  // three more right-hand sides: the orientation error's rotation vectors
    Y.conservativeResize(Eigen::NoChange, 6);
    Y.rightCols<3>().setZero();
    for (long i = 0; i < n; ++i) Y.block<1, 3>(i, 3) = rotationTargets_[size_t(i)].transpose();
  }
  // In place: one N x N matrix besides dist2.
  detail::SaddleSolver solver(std::move(sys.matrix), n, o.kernel.definitenessSign(),
                              detail::conditionalOrder(o.kernel), refill);
  Eigen::MatrixXd Z = solver.solve(Y);  // one factorisation, all right-hand sides
  Eigen::MatrixXd X = sys.scale.asDiagonal() * Z;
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
  if (!(maxRes <= 1e-6 * scale))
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

// The block form: e_S = -[(M^-1)_SS]^-1 c_S.
GroupsOut leaveGroupsOutFrom(const InvertedSystem& inv, const std::vector<std::vector<std::size_t>>& groups,
                             const std::vector<bool>& interior) {
  const std::size_t n = interior.size();
  GroupsOut out;
  double interiorSq = 0;
  for (const auto& g : groups) {
    if (g.empty() || g.size() >= n) throw FitError("a left-out group must be non-empty and not all nodes");
    const long k = long(g.size());
    Eigen::MatrixXd B(k, k), C(k, 3);
    for (long a = 0; a < k; ++a) {
      if (g[size_t(a)] >= n) throw FitError("a left-out group names a node that does not exist");
      C.row(a) = inv.coefficients.row(long(g[size_t(a)]));
      for (long b = 0; b < k; ++b) B(a, b) = inv.inverse(long(g[size_t(a)]), long(g[size_t(b)]));
    }
    Eigen::FullPivLU<Eigen::MatrixXd> blu(B);
    if (!blu.isInvertible() || !(blu.rcond() >= detail::kMinRcond))
      throw FitError("leaving out a group of " + std::to_string(k) + " nodes leaves a singular system");
    const Eigen::MatrixXd E = -blu.solve(C);
    for (long a = 0; a < k; ++a) {
      const std::size_t node = g[size_t(a)];
      out.errors.push_back(E.row(a).transpose());
      out.nodes.push_back(node);
      if (interior[node]) {
        interiorSq += E.row(a).squaredNorm();
        ++out.interiorCount;
      }
    }
  }
  if (out.interiorCount > 0) out.interiorRms = std::sqrt(interiorSq / double(out.interiorCount));
  if (!std::isfinite(out.interiorRms)) throw FitError("leave-a-group-out errors are not finite");
  return out;
}

}  // namespace

SystemInverse FitProblem::invert(const FitOptions& o) const {
  const int m = tailTermCount(o);
  detail::validateFitOptions(o, size(), m, measuredCoplanar_);
  const Eigen::Matrix3Xd& axes = tailAxes(o.tailInPlane);
  detail::ScaledSystem sys;
  detail::assembleSystem(measured_, o, axes, sys);
  const auto refill = [&](Eigen::MatrixXd& M) { detail::refillSystem(measured_, o, axes, M); };
  Eigen::MatrixXd Y = detail::assembleTargets(measured_, truth_, o.target, m);
  // In place: no second N x N matrix.
  detail::SaddleSolver solver(std::move(sys.matrix), long(size()), o.kernel.definitenessSign(),
                              detail::conditionalOrder(o.kernel), refill);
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
    detail::ScaledSystem sys;
    detail::assembleSystem(measured_, withSmoothing(base, smallest), tailAxes(base.tailInPlane), sys);
    const auto refill = [&](Eigen::MatrixXd& M) {
      detail::refillSystem(measured_, withSmoothing(base, smallest), tailAxes(base.tailInPlane), M);
    };
    rcond = detail::SaddleSolver(std::move(sys.matrix), long(size()), base.kernel.definitenessSign(),
                                 detail::conditionalOrder(base.kernel), refill).rcond();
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

GroupsOut FitProblem::leaveGroupsOut(const FitOptions& o,
                                     const std::vector<std::vector<std::size_t>>& groups) const {
  return leaveGroupsOutFrom(invert(o), groups, interior_);
}

CrossValidation FitProblem::crossValidate(const FitOptions& o,
                                          const std::vector<std::vector<std::size_t>>& groups) const {
  const SystemInverse inv = invert(o);
  CrossValidation cv;
  cv.leaveOneOut = leaveOneOutFrom(inv, o, interior_);
  if (!groups.empty()) cv.groups = leaveGroupsOutFrom(inv, groups, interior_);
  return cv;
}

}  // namespace fieldcal
