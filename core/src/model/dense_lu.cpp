#include "model/dense_lu.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "fieldcal/base/errors.h"

#include <dlfcn.h>

#include <mutex>

namespace fieldcal::detail {

namespace {

// LAPACK is loaded on first use, not linked: a host that only loads calibrations and
// corrects readings must not get OpenBLAS's thread pool (it spins on the host's cores).
// Without a LAPACK on the machine, fits fall back to Eigen's LU (slower for large N).
struct Lapack {
  using Getrf = void (*)(const int*, const int*, double*, const int*, int*, int*);
  using Getrs = void (*)(const char*, const int*, const int*, const double*, const int*,
                         const int*, double*, const int*, int*, std::size_t);
  using Gecon = void (*)(const char*, const int*, const double*, const int*, const double*,
                         double*, double*, int*, int*, std::size_t);
  using Getri = void (*)(const int*, double*, const int*, const int*, double*, const int*, int*);
  Getrf dgetrf = nullptr;
  Getrs dgetrs = nullptr;
  Gecon dgecon = nullptr;
  Getri dgetri = nullptr;
  bool ok() const { return dgetrf && dgetrs && dgecon && dgetri; }
};

const Lapack& lapack() {
  static Lapack lib;
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("FIELDCAL_NO_LAPACK")) return;  // for testing the fallback
    for (const char* name : {"liblapack.so.3", "libopenblas.so.0", "liblapack.so"}) {
      void* h = ::dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (!h) continue;
      Lapack l;
      l.dgetrf = reinterpret_cast<Lapack::Getrf>(::dlsym(h, "dgetrf_"));
      l.dgetrs = reinterpret_cast<Lapack::Getrs>(::dlsym(h, "dgetrs_"));
      l.dgecon = reinterpret_cast<Lapack::Gecon>(::dlsym(h, "dgecon_"));
      l.dgetri = reinterpret_cast<Lapack::Getri>(::dlsym(h, "dgetri_"));
      if (l.ok()) {
        lib = l;
        return;  // the handle stays open for the life of the process
      }
      ::dlclose(h);
    }
  });
  return lib;
}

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
  lapack().dgecon("1", &n, lu.data(), &n, &anorm, &rcond, work.data(), iwork.data(), &info, 1);
  return (info == 0 && std::isfinite(rcond)) ? rcond : 0.0;
}
}  // namespace

DenseLU::DenseLU(Eigen::MatrixXd matrix) : lu_(std::move(matrix)) {
  if (lu_.cols() != lu_.rows()) throw FitError("DenseLU: matrix is not square");
  if (lu_.rows() < kLapackMinSize || !lapack().ok()) {
    const int n = int(lu_.rows());
    double anorm = n ? lu_.cwiseAbs().colwise().sum().maxCoeff() : 0.0;
    small_.emplace(lu_);  // factorises lu_ in place
    // Eigen's own rcond() costs four times the factorisation here; LAPACK's estimator
    // works on the same L\U layout (the row permutation does not change the norms).
    rcond_ = lapack().ok() ? estimateRcond(small_->matrixLU(), anorm) : small_->rcond();
    if (!std::isfinite(rcond_)) rcond_ = 0.0;
    info_ = rcond_ > 0 ? 0 : 1;
    return;
  }
  const int n = checkedSize(lu_.rows());
  double anorm = n ? lu_.cwiseAbs().colwise().sum().maxCoeff() : 0.0;  // 1-norm
  pivots_.resize(std::size_t(n));
  lapack().dgetrf(&n, &n, lu_.data(), &n, pivots_.data(), &info_);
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
  lapack().dgetrs("N", &n, &nrhs, lu_.data(), &n, pivots_.data(), x.data(), &n, &info, 1);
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
  lapack().dgetri(&n, lu_.data(), &n, pivots_.data(), &query, &lwork, &info);
  lwork = std::max(n, int(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  lapack().dgetri(&n, lu_.data(), &n, pivots_.data(), work.data(), &lwork, &info);
  if (info != 0) lu_.setConstant(std::numeric_limits<double>::quiet_NaN());
  return std::move(lu_);
}

}  // namespace fieldcal::detail
