// The symmetric saddle-point solver of the fit (saddle_solver.h).
#include "model/saddle_solver.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/memory_policy.h"
#include "model/lapack_api.h"

namespace fieldcal::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int lapackInt(Eigen::Index n) {
  if (n > Eigen::Index(std::numeric_limits<int>::max() / 8))
    throw FitError("system too large for the dense solver");
  return int(n);
}

// S <- B^T S B for B = I - V T V^T and symmetric S (lower triangle only, read and
// written): with Y = S V and K = Y T - 1/2 V T^T (V^T Y) T, B^T S B = S - (K V^T + V K^T),
// one symmetric rank-2m update (BLAS dsyr2k, a pass over half of S) instead of 2m
// Householder passes over all of it.
void congruence(Eigen::Ref<Eigen::MatrixXd> S, const Eigen::MatrixXd& V, const Eigen::MatrixXd& T,
                bool lapack) {
  const Eigen::Index n = S.rows(), m = V.cols();
  if (m == 0) return;
  Eigen::MatrixXd Y(n, m);
  const int nn = int(n), mm = int(m), lds = int(S.outerStride());
  const double one = 1.0, zero = 0.0, minusOne = -1.0;
  if (lapack) dsymm_("L", "L", &nn, &mm, &one, S.data(), &lds, V.data(), &nn, &zero, Y.data(), &nn, 1, 1);
  else Y.noalias() = S.selfadjointView<Eigen::Lower>() * V;
  const Eigen::MatrixXd VtY = V.transpose() * Y;
  const Eigen::MatrixXd K = Y * T - 0.5 * V * (T.transpose() * VtY * T);
  if (lapack) {
    dsyr2k_("L", "N", &nn, &mm, &minusOne, K.data(), &nn, V.data(), &nn, &one, S.data(), &lds, 1, 1);
    return;
  }
  Eigen::MatrixXd U(n, 2 * m), W(n, 2 * m);
  U << V, K;
  W << K, V;
  S.triangularView<Eigen::Lower>() -= U * W.transpose();
}

// Copies the lower triangle of the square block `S` onto its upper triangle, in tiles (a
// plain transposed copy of a 130 MB matrix misses the cache on every element).
void symmetrizeFromLower(Eigen::Ref<Eigen::MatrixXd> S) {
  const Eigen::Index n = S.rows(), b = 64;
  for (Eigen::Index j = 0; j < n; j += b) {
    const Eigen::Index bj = std::min(b, n - j);
    auto diag = S.block(j, j, bj, bj);
    diag.triangularView<Eigen::StrictlyUpper>() = diag.transpose();
    for (Eigen::Index i = j + bj; i < n; i += b) {
      const Eigen::Index bi = std::min(b, n - i);
      S.block(j, i, bj, bi) = S.block(i, j, bi, bj).transpose();
    }
  }
}

// The 1-norm (largest column sum) of a symmetric matrix from its lower triangle.
double symmetricNorm1(const Eigen::MatrixXd& M) {
  const Eigen::Index N = M.rows();
  Eigen::VectorXd sums = Eigen::VectorXd::Zero(N);
  for (Eigen::Index j = 0; j < N; ++j) {
    const auto below = M.col(j).tail(N - j - 1).cwiseAbs();
    sums(j) += std::abs(M(j, j)) + below.sum();
    sums.tail(N - j - 1) += below;
  }
  return N ? sums.maxCoeff() : 0.0;
}

// Hager-Higham estimate of |M^-1|_1 for symmetric M (LAPACK's dlacn2 without the
// reverse communication), from a handful of solves.
double inverseNorm1Estimate(Eigen::Index n, const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& solve) {
  if (n == 0) return 0.0;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 1.0 / double(n));
  double est = 0;
  Eigen::Index last = -1;
  for (int iter = 0; iter < 5; ++iter) {
    const Eigen::VectorXd y = solve(x);
    if (!y.allFinite()) return std::numeric_limits<double>::infinity();
    const double norm = y.lpNorm<1>();
    if (iter > 0 && norm <= est) break;
    est = norm;
    const Eigen::VectorXd xi = y.unaryExpr([](double v) { return v >= 0 ? 1.0 : -1.0; });
    const Eigen::VectorXd z = solve(xi);  // M^-T xi = M^-1 xi
    if (!z.allFinite()) return std::numeric_limits<double>::infinity();
    Eigen::Index j = 0;
    z.cwiseAbs().maxCoeff(&j);
    if (iter > 0 && (j == last || z.cwiseAbs().maxCoeff() <= z.dot(x))) break;
    last = j;
    x.setZero();
    x(j) = 1.0;
  }
  // Higham's extra vector guards against the iteration's worst cases.
  Eigen::VectorXd alt(n);
  for (Eigen::Index i = 0; i < n; ++i)
    alt(i) = (i % 2 ? -1.0 : 1.0) * (1.0 + double(i) / double(std::max<Eigen::Index>(1, n - 1)));
  const Eigen::VectorXd y = solve(alt);
  if (!y.allFinite()) return std::numeric_limits<double>::infinity();
  return std::max(est, 2.0 * y.lpNorm<1>() / (3.0 * double(n)));
}

// Householder QR of the n x p matrix P in compact WY form, Q = I - V T V^T (V unit lower
// trapezoidal, T upper triangular: LAPACK's dlarft, forward and columnwise), and R.
// False when P's columns are numerically dependent.
bool compactWY(const Eigen::MatrixXd& P, Eigen::MatrixXd& V, Eigen::MatrixXd& T, Eigen::MatrixXd& R) {
  const Eigen::Index n = P.rows(), p = P.cols();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(P);
  const Eigen::MatrixXd& F = qr.matrixQR();
  R = F.topRows(p).triangularView<Eigen::Upper>();
  const double rmax = R.diagonal().cwiseAbs().maxCoeff();
  if (!(R.diagonal().cwiseAbs().minCoeff() > 1e-13 * rmax)) return false;
  V = Eigen::MatrixXd::Zero(n, p);
  T = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index j = 0; j < p; ++j) {
    V(j, j) = 1.0;
    V.col(j).tail(n - j - 1) = F.col(j).tail(n - j - 1);
    const double tau = qr.hCoeffs()(j);
    T(j, j) = tau;
    if (j > 0) {
      const Eigen::VectorXd w = V.leftCols(j).transpose() * V.col(j);
      const Eigen::VectorXd tw = T.topLeftCorner(j, j).triangularView<Eigen::Upper>() * w;
      T.col(j).head(j) = -tau * tw;
    }
  }
  return true;
}

}  // namespace

// Whether OpenBLAS can be trusted with memory here. Under an address-space limit
// (`ulimit -v`, RLIMIT_AS) OpenBLAS's blas_memory_alloc retries a failed malloc of its
// 128 MiB per-thread buffer for ever: a fit spun at 100 % CPU for more than 10 minutes
// (docs/RELIABILITY.md, "fit"). A failed allocation on the Eigen path is a std::bad_alloc that the front
// ends report. So with any finite limit the fit uses Eigen (slower past 400 unknowns, the
// same results to rounding); without one, LAPACK as before.
// FIELDCAL_NO_LAPACK is read at every solver (a getenv beside an O(N^3) factorisation), so
// a host or a test may switch paths within one process.
bool lapackAvailable() {
  return kBuiltWithLapack && std::getenv("FIELDCAL_NO_LAPACK") == nullptr && addressSpaceLimit() == 0;
}

SaddleSolver::SaddleSolver(Eigen::MatrixXd matrix, Eigen::Index n, int sign, int kernelOrder,
                           const std::function<void(Eigen::MatrixXd&)>& refill)
    : storage_(std::move(matrix)), n_(n), m_(storage_.rows() - n), sign_(sign < 0 ? -1 : 1) {
  if (storage_.rows() != storage_.cols() || n_ < 0 || m_ < 0)
    throw FitError("SaddleSolver: the system is not square");
  lapack_ = lapackAvailable() && size() >= kLapackMinUnknowns;
  const Eigen::Index N = size();
  const double anorm = symmetricNorm1(storage_);
  if (!(anorm > 0) || !std::isfinite(anorm)) {
    singular_ = true;
    return;
  }
  const int tailDegree = m_ == 0 ? -1 : m_ == 1 ? 0 : 1;
  bool factored = false;
  if (kernelOrder <= tailDegree + 1) {
    path_ = SolverPath::ProjectedCholesky;
    factored = factorProjected(storage_.bottomLeftCorner(m_, n_).transpose());
  } else if (kernelOrder == 1 && m_ == 0) {
    path_ = SolverPath::BorderedCholesky;
    factored = factorProjected(Eigen::MatrixXd::Ones(n_, 1)) && finishBordered();
  }
  if (!factored) factorIndefinite(refill);
  if (singular_) return;
  const double inverseNorm =
      inverseNorm1Estimate(N, [this](const Eigen::VectorXd& b) -> Eigen::VectorXd { return solve(b); });
  rcond_ = inverseNorm > 0 && std::isfinite(inverseNorm) ? 1.0 / (anorm * inverseNorm) : 0.0;
  if (!std::isfinite(rcond_)) rcond_ = 0.0;
}

bool SaddleSolver::factorProjected(const Eigen::MatrixXd& P) {
  const Eigen::Index n = n_, p = P.cols(), k = n - p;
  p_ = p;
  if (k <= 0) return false;
  if (p > 0) {
    if (!compactWY(P, V_, T_, R_)) {  // P^T c = 0 is degenerate: so is M
      singular_ = true;
      return true;
    }
    touched_ = true;
    congruence(storage_.topLeftCorner(n, n), V_, T_, lapack_);  // W = Q^T A Q
  }
  touched_ = true;
  auto G = storage_.block(p, p, k, k);
  if (sign_ < 0) G.triangularView<Eigen::Lower>() = -G;
  if (lapack_) {
    const int kk = lapackInt(k), lda = lapackInt(size());
    int info = 0;
    dpotrf_("L", &kk, G.data(), &lda, &info, 1);
    if (info != 0) return false;
  } else {
    llt_.emplace(G);  // in place
    if (llt_->info() != Eigen::Success) {
      llt_.reset();
      return false;
    }
  }
  return true;
}

// A x = b with W = Q^T A Q = [w11 w21^T; w21 W22] (Q: the reflector of the constants)
// by the Schur complement of W22: z = W22^-1 w21, schur = w11 - w21^T z.
bool SaddleSolver::finishBordered() {
  const Eigen::Index k = n_ - 1;
  const Eigen::MatrixXd w21 = storage_.block(1, 0, k, 1);
  z_ = applyProjectedInverse(w21).col(0);
  schur_ = storage_(0, 0) - w21.col(0).dot(z_);
  if (!std::isfinite(schur_) || !z_.allFinite() || schur_ == 0.0) singular_ = true;
  return true;
}

Eigen::MatrixXd SaddleSolver::applyProjectedInverse(Eigen::MatrixXd x) const {
  const Eigen::Index k = n_ - p_;
  if (lapack_) {
    const int kk = int(k), nrhs = lapackInt(x.cols()), lda = int(size()), ldb = int(k);
    int info = 0;
    dpotrs_("L", &kk, &nrhs, storage_.data() + p_ * size() + p_, &lda, x.data(), &ldb, &info, 1);
    if (info != 0) x.setConstant(kNaN);
  } else {
    x = llt_->solve(x);
  }
  if (sign_ < 0) x = -x;
  return x;
}

void SaddleSolver::factorIndefinite(const std::function<void(Eigen::MatrixXd&)>& refill) {
  path_ = SolverPath::SymmetricIndefinite;
  llt_.reset();
  V_.resize(0, 0);
  T_.resize(0, 0);
  R_.resize(0, 0);
  if (touched_ && refill) refill(storage_);
  const int N = lapackInt(size());
  if (lapack_) {
    pivots_.resize(std::size_t(N));
    int info = 0, lwork = -1;
    double query = 0;
    dsytrf_("L", &N, storage_.data(), &N, pivots_.data(), &query, &lwork, &info, 1);
    lwork = std::max(1, int(query));
    std::vector<double> work(static_cast<std::size_t>(lwork));
    dsytrf_("L", &N, storage_.data(), &N, pivots_.data(), work.data(), &lwork, &info, 1);
    if (info < 0) throw FitError("LAPACK dsytrf rejected its arguments");
    singular_ = info > 0;
    return;
  }
  symmetrizeFromLower(storage_);  // LU reads both triangles
  lu_.emplace(storage_);  // in place
  const auto& lu = lu_->matrixLU();
  for (Eigen::Index i = 0; i < lu.rows(); ++i)
    if (lu(i, i) == 0.0 || !std::isfinite(lu(i, i))) singular_ = true;
}

Eigen::MatrixXd SaddleSolver::solve(const Eigen::MatrixXd& rhs) const {
  if (singular_ || rhs.rows() != size()) return Eigen::MatrixXd::Constant(size(), rhs.cols(), kNaN);
  switch (path_) {
    case SolverPath::ProjectedCholesky: return solveProjected(rhs);
    case SolverPath::BorderedCholesky: return solveBordered(rhs);
    case SolverPath::SymmetricIndefinite: break;
  }
  return solveIndefinite(rhs);
}

// With Q^T b1 = [beta1; beta2] and c = Q [a; u]: the side conditions give R^T a = b2,
// the projected equations G u = beta2 - W21 a, the tail rows R d = beta1 - W11 a - W12 u.
Eigen::MatrixXd SaddleSolver::solveProjected(const Eigen::MatrixXd& rhs) const {
  const Eigen::Index n = n_, m = m_, k = n - m, cols = rhs.cols();
  Eigen::MatrixXd beta = rhs.topRows(n);
  if (m > 0) beta.noalias() -= V_ * (T_.transpose() * (V_.transpose() * beta));
  Eigen::MatrixXd a(m, cols);
  if (m > 0) a = R_.transpose().triangularView<Eigen::Lower>().solve(rhs.bottomRows(m));
  Eigen::MatrixXd u = beta.bottomRows(k);
  const auto W21 = storage_.block(m, 0, k, m);  // W12 = W21^T: only the lower triangle is kept
  if (m > 0) u.noalias() -= W21 * a;
  u = applyProjectedInverse(std::move(u));
  Eigen::MatrixXd out(size(), cols);
  if (m > 0) {
    Eigen::MatrixXd t = beta.topRows(m);
    t.noalias() -= storage_.topLeftCorner(m, m).selfadjointView<Eigen::Lower>() * a;
    t.noalias() -= W21.transpose() * u;
    out.bottomRows(m) = R_.triangularView<Eigen::Upper>().solve(t);
    out.topRows(m) = a;
  }
  out.middleRows(m, k) = u;
  auto c = out.topRows(n);
  if (m > 0) c.noalias() -= V_ * (T_ * (V_.transpose() * c));
  return out;
}

Eigen::MatrixXd SaddleSolver::solveBordered(const Eigen::MatrixXd& rhs) const {
  const Eigen::Index n = n_, k = n - 1;
  Eigen::MatrixXd beta = rhs;
  beta.noalias() -= V_ * (T_.transpose() * (V_.transpose() * beta));  // Q^T b
  const Eigen::RowVectorXd alpha = (beta.row(0) - z_.transpose() * beta.bottomRows(k)) / schur_;
  Eigen::MatrixXd r = beta.bottomRows(k);
  r.noalias() -= storage_.block(1, 0, k, 1) * alpha;
  Eigen::MatrixXd out(n, rhs.cols());
  out.row(0) = alpha;
  out.bottomRows(k) = applyProjectedInverse(std::move(r));
  out.noalias() -= V_ * (T_ * (V_.transpose() * out));  // c = Q [alpha; u]
  return out;
}

Eigen::MatrixXd SaddleSolver::solveIndefinite(const Eigen::MatrixXd& rhs) const {
  if (!lapack_) return lu_->solve(rhs);
  Eigen::MatrixXd x = rhs;
  const int N = int(size()), nrhs = lapackInt(rhs.cols());
  int info = 0;
  dsytrs_("L", &N, &nrhs, storage_.data(), &N, pivots_.data(), x.data(), &N, &info, 1);
  if (info != 0) x.setConstant(kNaN);
  return x;
}

Eigen::MatrixXd SaddleSolver::takeKernelInverse() {
  const Eigen::Index n = n_, m = m_, N = size();
  if (singular_) {
    storage_.setConstant(kNaN);
    return release();
  }
  if (path_ != SolverPath::SymmetricIndefinite) {
    const Eigen::Index p = p_, k = n - p;
    auto G = storage_.block(p, p, k, k);
    if (lapack_) {
      const int kk = int(k), lda = int(N);
      int info = 0;
      dpotri_("L", &kk, G.data(), &lda, &info, 1);
      if (info != 0) G.setConstant(kNaN);
    } else {
      Eigen::MatrixXd inv = llt_->solve(Eigen::MatrixXd::Identity(k, k));
      llt_.reset();
      G = inv;
    }
    if (sign_ < 0) G.triangularView<Eigen::Lower>() = -G;
    storage_.topRows(p).setZero();
    storage_.leftCols(p).setZero();
    if (path_ == SolverPath::BorderedCholesky) {  // W^-1 by blocks, from the Schur complement
      G.selfadjointView<Eigen::Lower>().rankUpdate(z_, 1.0 / schur_);
      storage_(0, 0) = 1.0 / schur_;
      storage_.block(1, 0, k, 1) = -z_ / schur_;
    }
    // Q W^-1 Q^T (the projected path: W^-1 restricted to c is [0 0; 0 G^-1]), then both
    // triangles for the callers' arbitrary blocks.
    congruence(storage_.topLeftCorner(n, n), V_, T_.transpose(), lapack_);
    symmetrizeFromLower(storage_.topLeftCorner(n, n));
  } else if (lapack_) {
    const int NN = int(N);
    int info = 0;
    std::vector<double> work(static_cast<std::size_t>(N));
    dsytri_("L", &NN, storage_.data(), &NN, pivots_.data(), work.data(), &info, 1);
    if (info != 0) storage_.setConstant(kNaN);
    symmetrizeFromLower(storage_);
  } else {
    Eigen::MatrixXd inv = lu_->inverse();
    lu_.reset();
    storage_ = std::move(inv);
  }
  storage_.bottomRows(m).setConstant(kNaN);
  storage_.rightCols(m).setConstant(kNaN);
  return release();
}

Eigen::MatrixXd SaddleSolver::release() {
  llt_.reset();
  lu_.reset();
  singular_ = true;  // the factors are gone
  return std::move(storage_);
}

SmoothingLadder::SmoothingLadder(Eigen::MatrixXd matrix, Eigen::Index n, int sign,
                                 const Eigen::MatrixXd& targets)
    : sign_(sign < 0 ? -1 : 1) {
  const Eigen::Index m = matrix.rows() - n, k = n - m;
  if (k <= 0) throw FitError("too few nodes for the smoothing ladder");
  Eigen::MatrixXd V, T, R;
  if (m > 0 && !compactWY(matrix.bottomLeftCorner(m, n).transpose(), V, T, R))
    throw FitError("the tail's columns are dependent");
  const bool lapack = lapackAvailable() && matrix.rows() >= kLapackMinUnknowns;
  if (m > 0) congruence(matrix.topLeftCorner(n, n), V, T, lapack);
  auto G = matrix.block(m, m, k, k);
  if (sign_ < 0) G.triangularView<Eigen::Lower>() = -G;
  Eigen::MatrixXd U;
  if (lapack) {
    const int kk = lapackInt(k), lda = lapackInt(matrix.rows());
    mu_.resize(k);
    int info = 0, lwork = -1, liwork = -1, iquery = 0;
    double query = 0;
    dsyevd_("V", "L", &kk, G.data(), &lda, mu_.data(), &query, &lwork, &iquery, &liwork, &info, 1, 1);
    lwork = std::max(1, int(query));
    liwork = std::max(1, iquery);
    std::vector<double> work(static_cast<std::size_t>(lwork));
    std::vector<int> iwork(static_cast<std::size_t>(liwork));
    dsyevd_("V", "L", &kk, G.data(), &lda, mu_.data(), work.data(), &lwork, iwork.data(), &liwork, &info, 1, 1);
    if (info != 0) throw FitError("the eigendecomposition of the projected system failed");
    U = G;
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(G.selfadjointView<Eigen::Lower>()));
    if (eig.info() != Eigen::Success) throw FitError("the eigendecomposition of the projected system failed");
    mu_ = eig.eigenvalues();
    U = eig.eigenvectors();
  }
  // s W[m:, m:] is positive definite for a projectable kernel; rounding may leave the
  // smallest eigenvalues slightly negative, which a small lambda would divide by.
  if (!(mu_.minCoeff() > -1e-12 * std::abs(mu_.maxCoeff()))) throw FitError("the projected system is not positive semidefinite");
  Eigen::MatrixXd beta = targets.topRows(n);
  if (m > 0) beta.noalias() -= V * (T.transpose() * (V.transpose() * beta));
  gamma_ = U.transpose() * beta.bottomRows(k);
  zu_ = Eigen::MatrixXd::Zero(n, k);
  zu_.bottomRows(k) = U;
  if (m > 0) zu_.noalias() -= V * (T * (V.transpose() * zu_));
  zu2_ = zu_.cwiseAbs2();
}

void SmoothingLadder::at(double lambda, Eigen::MatrixXd& coefficients, Eigen::VectorXd& inverseDiagonal) const {
  const Eigen::VectorXd w = (mu_.array() + lambda).inverse().matrix();
  coefficients.noalias() = double(sign_) * (zu_ * (w.asDiagonal() * gamma_));
  inverseDiagonal.noalias() = double(sign_) * (zu2_ * w);
}

}  // namespace fieldcal::detail
