// Internal: the dense solver of a fit's collocation system (fit_system.h)
//
//   M = [ A   P ]    A: n x n kernel block (symmetric, smoothing on its diagonal)
//       [ P^T 0 ]    P: n x m polynomial tail (equilibrated columns)
//
// solved as what it is: symmetric, and for a conditionally positive definite kernel whose
// order the tail covers, s * A is positive definite on the null space of P^T (s the
// kernel's definiteness sign). With P = Q [R; 0] (Householder, m <= 4 reflectors) and
// W = Q^T A Q, the projected block G = W[m:, m:] = Z^T A Z is factorised by Cholesky:
// n^3/3 flops, half of LU's, and the fastest dense factorisation BLAS has. Leave-one-out
// needs the kernel block of M^-1, which is Z G^-1 Z^T = Q [0 0; 0 G^-1] Q^T: a Cholesky
// inverse (dpotri) and one congruence, n^3 flops in all where LU and its inverse took 2 n^3.
//
// A kernel of order 1 without a tail (Hardy's multiquadric as the paper fits it, r) has an
// indefinite A with one positive eigenvalue; with Q the reflector of the constants, s A
// is positive definite on the other n - 1 directions: Cholesky there and a scalar Schur
// complement ("bordered").
//
// Other systems (a higher order than the tail covers, or a projected block that is not
// numerically positive definite) are factorised as symmetric indefinite, LDL^T with
// Bunch-Kaufman pivoting (dsytrf), or Eigen's partial-pivoting LU without LAPACK.
//
// The condition number reported is that of M itself (1-norm, Hager-Higham estimate, the
// algorithm of LAPACK's dgecon/dsycon): the same quantity for every path, so thresholds
// on it mean the same whichever factorisation served.
//
// Below kLapackMinUnknowns (fieldcal/model/lapack_threshold.h, which says why), or without
// LAPACK, Eigen factorises.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include <functional>
#include <optional>
#include <vector>

#include "fieldcal/model/lapack_threshold.h"

namespace fieldcal::detail {

// Built with LAPACK (FIELDCAL_USE_LAPACK) and not switched off with FIELDCAL_NO_LAPACK=1
// in the environment (for testing the Eigen path in the same build).
bool lapackAvailable();

enum class SolverPath {
  ProjectedCholesky,   // Cholesky of Z^T (s A) Z
  BorderedCholesky,    // order 1, no tail: Cholesky off the constants, a scalar Schur complement
  SymmetricIndefinite  // LDL^T (LAPACK) or partial-pivoting LU (Eigen)
};

class SaddleSolver {
 public:
  // Factorises `matrix` ((n + m)^2; only its lower triangle is read; taken over and
  // factorised in place) with `n` kernel rows. `sign`: the kernel's definiteness sign; `projectable`:
  // the tail covers the kernel's order, so Cholesky of the projected block is tried.
  // `refill` assembles the system again into its argument: the projection overwrites the
  // kernel block, so the indefinite fallback needs it afresh.
  SaddleSolver(Eigen::MatrixXd matrix, Eigen::Index n, int sign, int kernelOrder,
               const std::function<void(Eigen::MatrixXd&)>& refill);
  SaddleSolver(const SaddleSolver&) = delete;  // the Eigen factorisations refer into storage_
  SaddleSolver& operator=(const SaddleSolver&) = delete;

  // 1-norm reciprocal condition estimate of M (0 when singular).
  double rcond() const { return rcond_; }
  SolverPath path() const { return path_; }
  // M^-1 rhs, rhs (n + m) x k; NaN when the system is singular.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;
  // The kernel block of M^-1 in the top-left n x n of an (n + m)^2 matrix (the storage,
  // reused: no second matrix), its tail rows and columns NaN. The factors are then gone.
  Eigen::MatrixXd takeKernelInverse();
  // Gives the storage back (for reuse); the factorisation is then gone.
  Eigen::MatrixXd release();

 private:
  bool factorProjected(const Eigen::MatrixXd& P);    // Cholesky of s W[p:, p:], p = P.cols()
  bool finishBordered();
  void factorIndefinite(const std::function<void(Eigen::MatrixXd&)>& refill);
  Eigen::MatrixXd applyProjectedInverse(Eigen::MatrixXd x) const;  // W[p:, p:]^-1 x
  Eigen::MatrixXd solveProjected(const Eigen::MatrixXd& rhs) const;
  Eigen::MatrixXd solveBordered(const Eigen::MatrixXd& rhs) const;
  Eigen::MatrixXd solveIndefinite(const Eigen::MatrixXd& rhs) const;
  Eigen::Index size() const { return n_ + m_; }

  Eigen::MatrixXd storage_;
  Eigen::Index n_ = 0, m_ = 0;
  Eigen::Index p_ = 0;  // directions taken off by Householder reflectors (m_, or 1 bordered)
  int sign_ = 1;
  bool lapack_ = false;
  bool singular_ = false;
  bool touched_ = false;  // the projection has overwritten the kernel block
  SolverPath path_ = SolverPath::ProjectedCholesky;
  double rcond_ = 0.0;
  // Projected path: Q = I - V T V^T (compact WY form of the tail's QR), R, and G's factor
  // (in storage_, LAPACK; or Eigen's in-place LLT).
  Eigen::MatrixXd V_, T_, R_;
  Eigen::VectorXd z_;   // bordered: W22^-1 w21
  double schur_ = 0.0;  // bordered: w11 - w21^T z
  std::optional<Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower>> llt_;
  // Indefinite path: LAPACK's pivots, or Eigen's in-place LU.
  std::vector<int> pivots_;
  std::optional<Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd>>> lu_;
};

// The smoothing ladder of one kernel (a projectable system, tail covering its order): one
// eigendecomposition of the projected block, s W[m:, m:] = U diag(mu) U^T, serves every
// lambda, since smoothing adds s lambda to A's diagonal and so lambda to every mu. For
// targets y (tail rows zero) the coefficients are c(lambda) = s (Q[0; U]) diag(1 /
// (mu + lambda)) gamma, gamma = U^T (Q^T y)[m:], and the diagonal of M^-1's kernel block
// is s sum_k (Q[0; U])_ik^2 / (mu_k + lambda): O(N^2) per lambda after the O(N^3) start.
class SmoothingLadder {
 public:
  // `matrix`: the assembled system without smoothing (lower triangle read, taken over);
  // `targets`: (n + m) x r. Throws FitError when the projected block is not positive
  // semidefinite enough to be decomposed (then solve each lambda on its own).
  SmoothingLadder(Eigen::MatrixXd matrix, Eigen::Index n, int sign, const Eigen::MatrixXd& targets);
  // Coefficients c (n x r) and the kernel block's diagonal of M(lambda)^-1 (n).
  void at(double lambda, Eigen::MatrixXd& coefficients, Eigen::VectorXd& inverseDiagonal) const;

 private:
  Eigen::MatrixXd zu_;     // Q [0; U], n x k
  Eigen::VectorXd mu_;     // eigenvalues of s W[m:, m:]
  Eigen::MatrixXd gamma_;  // U^T (Q^T y)[m:], k x r
  Eigen::MatrixXd zu2_;    // zu_ squared elementwise
  int sign_ = 1;
};

}  // namespace fieldcal::detail
