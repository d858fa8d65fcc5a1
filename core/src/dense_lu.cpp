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
}  // namespace

DenseLU::DenseLU(Eigen::MatrixXd matrix) {
  if (matrix.cols() != matrix.rows()) throw FitError("DenseLU: matrix is not square");
  if (matrix.rows() < kLapackMinSize) {
    small_.emplace(matrix);
    rcond_ = small_->rcond();
    // Eigen does not report a zero pivot; an exactly singular U shows as rcond 0 or NaN.
    if (!std::isfinite(rcond_)) rcond_ = 0.0;
    info_ = rcond_ > 0 ? 0 : 1;
    return;
  }
  lu_ = std::move(matrix);
  const int n = checkedSize(lu_.rows());
  double anorm = n ? lu_.cwiseAbs().colwise().sum().maxCoeff() : 0.0;  // 1-norm
  pivots_.resize(std::size_t(n));
  dgetrf_(&n, &n, lu_.data(), &n, pivots_.data(), &info_);
  if (info_ < 0) throw FitError("LAPACK dgetrf rejected its arguments");
  if (info_ > 0 || !(anorm > 0) || !std::isfinite(anorm)) {
    rcond_ = 0.0;
    return;
  }
  std::vector<double> work(4 * std::size_t(n));
  std::vector<int> iwork(static_cast<std::size_t>(n));
  int info = 0;
  dgecon_("1", &n, lu_.data(), &n, &anorm, &rcond_, work.data(), iwork.data(), &info, 1);
  if (info != 0 || !std::isfinite(rcond_)) rcond_ = 0.0;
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
  if (small_) return small_->inverse();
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
