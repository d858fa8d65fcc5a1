// Internal: LU factorisation with partial pivoting of a dense square matrix through
// LAPACK (dgetrf/dgetrs/dgecon/dgetri), loaded with dlopen on first use (see
// dense_lu.cpp for why it is not linked). On Debian this is OpenBLAS, which picks its
// kernels for the running CPU at load time (AVX2, AVX-512) and uses all cores: the fit's
// equivalent of the corrector's function multi-versioning. The factorisation is done in
// place, so a fit needs one N x N matrix besides the cached distances.
//
// Below kLapackMinSize unknowns Eigen's LU is used instead: for small systems OpenBLAS's
// thread start-up costs more than the whole factorisation (144 nodes: ~1 ms with Eigen,
// tens of ms with a threaded LAPACK on a busy machine), and the interactive R^2 slider
// refits at that size many times a second.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include <optional>
#include <vector>

namespace fieldcal::detail {

inline constexpr Eigen::Index kLapackMinSize = 400;

class DenseLU {
 public:
  // Factorises `matrix` (taken over); computes the 1-norm reciprocal condition estimate.
  explicit DenseLU(Eigen::MatrixXd matrix);
  // The Eigen path keeps a reference into lu_: not copyable or movable.
  DenseLU(const DenseLU&) = delete;
  DenseLU& operator=(const DenseLU&) = delete;
  double rcond() const { return rcond_; }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;
  // The inverse, computed in place from the factors (the factors are then gone).
  Eigen::MatrixXd takeInverse();
  // Gives the storage back (for reuse); the factorisation is then gone.
  Eigen::MatrixXd release() {
    small_.reset();
    return std::move(lu_);
  }

 private:
  Eigen::MatrixXd lu_;  // the factors (both paths factorise in place)
  std::optional<Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd>>> small_;  // the Eigen path
  std::vector<int> pivots_;
  int info_ = 0;
  double rcond_ = 0.0;
};

}  // namespace fieldcal::detail
