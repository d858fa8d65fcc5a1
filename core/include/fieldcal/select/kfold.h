// K-fold cross-validation over the nodes (held-out tests: each node is predicted by a fit
// that never saw it), for interpolants with a tuned parameter and for the simple models.
//
// For an interpolant family with a grid of parameter values (R^2 for the multiquadrics,
// the smoothing lambda for the polyharmonic kernels), the score is that of the whole
// procedure the fit runs, not of one parameter value: in every training fold the value is
// chosen by leave-one-out on the training nodes alone, and the held-out nodes are then
// predicted with it. All of this comes from one inverse of the full system per grid value
// (Rippa 1999 and its block form): with M^-1 = [[P, Q], [Q^T, R]] split into training
// rows T and held-out rows S and c = M^-1 y,
//   held-out errors     e_S = -R^-1 c_S                       (the fit on T, at S)
//   training fit        c'  = c_T - Q R^-1 c_S,  (M_TT)^-1 = P - Q R^-1 Q^T
//   its leave-one-out   e'_k = c'_k / [(M_TT)^-1]_kk           (k in T)
// so a grid of G values costs G factorisations, as a leave-one-out scan of R^2 does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fieldcal/model/fit.h"
#include "fieldcal/select/progress.h"

namespace fieldcal {

using Folds = std::vector<std::vector<std::size_t>>;

inline constexpr int kDefaultFoldCount = 10;
inline constexpr std::uint64_t kDefaultFoldSeed = 1997;  // the paper's year

// Assigns nodes 0..n-1 to min(k, n) folds: a Fisher-Yates shuffle driven by SplitMix64
// from `seed` (the same folds on every platform and standard library), then position
// modulo k. Throws FitError when k < 2 or n < 2.
Folds makeFolds(std::size_t n, int k, std::uint64_t seed);

// Statistics of per-node error lengths.
struct ErrorSummary {
  double mean = 0.0;
  double se = 0.0;   // standard error of the mean
  double rms = 0.0;
  double p95 = 0.0;  // linear interpolation between order statistics
  double max = 0.0;
  std::size_t count = 0;
};
ErrorSummary summarizeErrors(const std::vector<double>& lengths);

// Held-out error length of every node (NaN where it could not be predicted).
struct HeldOut {
  std::vector<double> errors;
  ErrorSummary summary;  // over the finite entries; mean = +inf when any is missing
};

// One interpolant family over a parameter grid.
struct TunedKFold {
  // Leave-one-out mean error over all nodes per grid value (+inf where unusable); the fit
  // on all nodes uses the smallest (`chosen`).
  std::vector<double> loocvMean;
  std::vector<double> loocvRms;
  std::vector<double> effectiveDof;  // trace of the influence matrix per grid value
  std::size_t chosen = 0;
  // The nested K-fold errors (value chosen inside each training fold).
  HeldOut heldOut;
  std::vector<std::size_t> chosenPerFold;
  std::string error;  // why nothing could be fitted ("" when chosen is valid)
};

// Grid values whose system is singular, ill-conditioned (rcond < kSelectionMinRcond) or
// whose training systems cannot be solved are skipped. With `work`, every grid value is
// one step ("<label> g/G") and a cancel stops between grid values (FitCancelled); the
// grid values are scored on `threads` threads, with the serial loop's result.
TunedKFold tunedKFold(const FitProblem& problem, const std::vector<FitOptions>& grid, const Folds& folds,
                      Work* work = nullptr, const std::string& label = "", int threads = 1);

// The same for a simple model (ModelForm None, Rigid or Affine), refitted per fold.
HeldOut simpleKFold(const FitProblem& problem, ModelForm form, const Folds& folds);

}  // namespace fieldcal
