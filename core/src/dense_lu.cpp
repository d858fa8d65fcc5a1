#include "dense_lu.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fieldcal/errors.h"

extern "C" {
// LAPACK (LP64 interface, as in Debian's reference LAPACK and OpenBLAS).
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t transLen);
void dgecon_(const char* norm, const int* n, const double* a, const int* lda, const double* anorm,
             double* rcond, double* work, int* iwork, int* info, std::size_t normLen);
void dgetri_(const int* n, double* a, const int* lda, const int* ipiv, double* work,
             const int* lwork, int* info);
}

namespace fieldcal::detail {

namespace {
int checkedSize(Eigen::Index n) {
  if (n > Eigen::Index(std::numeric_limits<int>::max() / 8))
    throw FitError("system too large for the dense solver");
  return int(n);
}
// LAPACK dgecon on LU factors: the 1-norm reciprocal condition estimate; 0 for a zero
// pivot or a non-finite result.
double estimateRcond(const Eigen::MatrixXd& lu, double anorm) {
  const int n = int(lu.rows());
  if (n == 0 || !(anorm > 0) || !std::isfinite(anorm)) return 0.0;
  for (int i = 0; i < n; ++i)
    if (lu(i, i) == 0.0 || !std::isfinite(lu(i, i))) return 0.0;
  std::vector<double> work(4 * std::size_t(n));
  std::vector<int> iwork(static_cast<std::size_t>(n));
  int info = 0;
  double rcond = 0.0;
  dgecon_("1", &n, lu.data(), &n, &anorm, &rcond, work.data(), iwork.data(), &info, 1);
  return (info == 0 && std::isfinite(rcond)) ? rcond : 0.0;
}
}  // namespace

DenseLU::DenseLU(Eigen::MatrixXd matrix) : lu_(std::move(matrix)) {
  if (lu_.cols() != lu_.rows()) throw FitError("DenseLU: matrix is not square");
  if (lu_.rows() < kLapackMinSize) {
    const int n = int(lu_.rows());
    double anorm = n ? lu_.cwiseAbs().colwise().sum().maxCoeff() : 0.0;
    small_.emplace(lu_);  // factorises lu_ in place
    // Eigen's own rcond() costs four times the factorisation here; LAPACK's estimator
    // works on the same L\U layout (the row permutation does not change the norms).
    rcond_ = estimateRcond(small_->matrixLU(), anorm);
    info_ = rcond_ > 0 ? 0 : 1;
    return;
  }
  const int n = checkedSize(lu_.rows());
  double anorm = n ? lu_.cwiseAbs().colwise().sum().maxCoeff() : 0.0;  // 1-norm
  pivots_.resize(std::size_t(n));
  dgetrf_(&n, &n, lu_.data(), &n, pivots_.data(), &info_);
  if (info_ < 0) throw FitError("LAPACK dgetrf rejected its arguments");
  rcond_ = info_ > 0 ? 0.0 : estimateRcond(lu_, anorm);
}

Eigen::MatrixXd DenseLU::solve(const Eigen::MatrixXd& rhs) const {
  if (small_) return small_->solve(rhs);
  const int n = int(lu_.rows());
  const int nrhs = checkedSize(rhs.cols());
  Eigen::MatrixXd x = rhs;
  if (info_ != 0) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return x;
  }
  int info = 0;
  dgetrs_("N", &n, &nrhs, lu_.data(), &n, pivots_.data(), x.data(), &n, &info, 1);
  if (info != 0) x.setConstant(std::numeric_limits<double>::quiet_NaN());
  return x;
}

Eigen::MatrixXd DenseLU::takeInverse() {
  if (small_) {
    Eigen::MatrixXd inv = small_->inverse();
    small_.reset();
    return inv;
  }
  const int n = int(lu_.rows());
  if (info_ != 0) {
    lu_.setConstant(std::numeric_limits<double>::quiet_NaN());
    return std::move(lu_);
  }
  int lwork = -1, info = 0;
  double query = 0;
  dgetri_(&n, lu_.data(), &n, pivots_.data(), &query, &lwork, &info);
  lwork = std::max(n, int(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgetri_(&n, lu_.data(), &n, pivots_.data(), work.data(), &lwork, &info);
  if (info != 0) lu_.setConstant(std::numeric_limits<double>::quiet_NaN());
  return std::move(lu_);
}

}  // namespace fieldcal::detail
