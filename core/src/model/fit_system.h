// Internal: assembling and factorising the collocation system shared by fitting and
// leave-one-out cross-validation.
//
//   [ A + lambda I   P ] [ c ]   [ y ]      A_ij = phi(|P_i - P_j|),
//   [ P^T            0 ] [ d ] = [ 0 ]      P = [1 x y z] (the polynomial tail's columns;
//                                          [1 u v] in the plane of planar nodes)
//
// The side conditions P^T c = 0 make the augmented system well posed for conditionally
// positive definite kernels and reproduce polynomials of the tail's degree exactly.
#pragma once

#include <Eigen/Dense>

#include <vector>

#include "fieldcal/model/fit.h"
#include "model/saddle_solver.h"

namespace fieldcal::detail {

// Validates options against the problem (`tailTerms`: FitProblem::tailTermCount;
// `coplanar`: FitProblem::measuredCoplanar); throws FitError with a clear message.
void validateFitOptions(const FitOptions& options, std::size_t nodes, int tailTerms, bool coplanar);

// The system is equilibrated symmetrically, M' = D M D with D = 1 on the kernel block and
// D = s_j on the polynomial block, so that kernel values (r^3 reaches 1e7 cm^3) and
// polynomial entries (1 and x) have comparable magnitude. Solutions of M' z = D y map back
// as x = D z; the kernel block of the inverse (Rippa's diagonal) is unchanged.
struct ScaledSystem {
  Eigen::MatrixXd matrix;  // M'
  Eigen::VectorXd scale;   // diagonal of D
};

// Fills `sys` (reusing its matrix's storage when the size matches). The linear tail's
// columns are the coordinates along `tailAxes` (3 axes, or the 2 in-plane axes).
void assembleSystem(const std::vector<Eigen::Vector3d>& measured, const FitOptions& options,
                    const Eigen::Matrix3Xd& tailAxes, ScaledSystem& sys);

// assembleSystem into `matrix` alone (the scale is the same): the solver's refill.
void refillSystem(const std::vector<Eigen::Vector3d>& measured, const FitOptions& options,
                  const Eigen::Matrix3Xd& tailAxes, Eigen::MatrixXd& matrix);

// The set-up every solve shares: the system of `options` assembled on `measured` (into
// `storage`'s memory when its size matches: the fit's per-thread workspace) and factorised
// in place, the refill at hand for the indefinite fallback. `scale`, when given, receives
// the equilibration D. Throws FitError when the system is not square (never, as built).
SaddleSolver factoriseSystem(const std::vector<Eigen::Vector3d>& measured, const FitOptions& options,
                             const Eigen::Matrix3Xd& tailAxes, Eigen::VectorXd* scale,
                             Eigen::MatrixXd storage = Eigen::MatrixXd());

// The kernel's order of conditional positive definiteness: s * A is positive definite on
// the vectors orthogonal to the polynomials of degree < order (0: positive definite). It
// picks the solver's path (saddle_solver.h).
int conditionalOrder(const Kernel& kernel);

// Right-hand sides (N + m) x 3: the targets, then zeros for the side conditions.
Eigen::MatrixXd assembleTargets(const std::vector<Eigen::Vector3d>& measured,
                                const std::vector<Eigen::Vector3d>& truth, Target target,
                                int polyTerms);

// Minimum acceptable reciprocal condition number before a fit is refused.
constexpr double kMinRcond = 1e-17;
// A fit whose largest residual at its own nodes is above this fraction of its targets'
// scale (their largest coordinate, at least 1) was not solved accurately and is refused.
constexpr double kMaxRelativeNodeResidual = 1e-6;

}  // namespace fieldcal::detail
