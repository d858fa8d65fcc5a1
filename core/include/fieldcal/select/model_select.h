// Choosing the model by held-out error (the recommended fit, `--r2 auto`): a few
// candidate families, each scored by K-fold cross-validation of the whole procedure that
// fits it (its parameter tuned inside every training fold), and the simpler models (no
// correction, rigid, affine) scored the same way, so that the interpolant is kept only
// where it predicts held-out nodes better than they do. See docs/METHOD.md for why this
// rule should hold on sites it was not tuned on, and docs/ACCURACY.md for measurements.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fieldcal/model/fit.h"
#include "fieldcal/select/kfold.h"
#include "fieldcal/model/model_spec.h"
#include "fieldcal/io/tracks.h"

namespace fieldcal {

// One candidate: a simple form, or an interpolant with the values of its tuned parameter.
struct CandidateFamily {
  ModelForm form = ModelForm::Interpolant;
  FitOptions base;               // interpolant: kernel, target, tail, and the fixed parameter
  std::vector<FitOptions> grid;  // interpolant: the values tried (one when nothing is tuned)
  std::string tuned;             // "r2", "smoothing" or "" (nothing tuned)
};
std::string familyName(const CandidateFamily& family);  // modelName or the form's name

// The R^2 values tried for a multiquadric: R/h from 0.05 to 10 (h the node spacing), 15
// log-spaced values (factor 1.46 in R), so the grid follows the spacing and the units.
std::vector<double> r2Grid(const FitProblem& problem);
// The smoothing values tried for a polyharmonic kernel: lambda = s phi(h), s = 0, 0.1,
// 0.3, 1, 3, 10, 30 (0 is the interpolant; phi(h) makes lambda follow spacing and units).
std::vector<double> smoothingGrid(const FitProblem& problem, const Kernel& kernel);

// The candidate families under the user's fixed parts of `spec` (the parts with origin
// User). With nothing fixed:
//   none, rigid, affine                     (the simpler models: do no harm)
//   hmq on the true points, no tail         (the paper), R^2 tuned
//   hmq on the displacement, linear tail    R^2 tuned
//   r   on the displacement, linear tail    smoothing tuned (the SciPy default's cousin)
//   r3  on the displacement, linear tail    smoothing tuned
// A fixed kernel, target or tail keeps the interpolant families that agree with it (and
// drops the simple models: the user asked for an interpolant); if none agrees, one family
// is made from the fixed parts and the defaults (hmq, displacement, linear). A fixed R^2
// or smoothing replaces that parameter's grid by the one value. A fixed form keeps only
// that form.
std::vector<CandidateFamily> candidateFamilies(const FitProblem& problem, const ModelSpec& spec);

struct ModelCandidate {
  std::string name;
  ModelForm form = ModelForm::Interpolant;
  FitOptions options;        // interpolant: with the parameter tuned on all nodes
  std::string tuned;         // which parameter was tuned ("" none)
  ErrorSummary heldOut;      // K-fold held-out error lengths (mean +inf: unusable)
  std::vector<double> heldOutErrors;  // per node
  double pairedSe = 0.0;     // SE of the per-node difference to the best candidate's errors
  double loocvMean = 0.0;    // leave-one-out over all nodes at `options` (NaN: simple)
  double loocvRms = 0.0;
  // Effective degrees of freedom: tr H for interpolants (N without smoothing); 0 for no
  // correction, 6 for rigid, 12 for affine (9 in a plane).
  double effectiveDof = 0.0;
  double trackDeviation = 0.0;  // selectModelByTracks only (NaN otherwise)
  double score = 0.0;           // what the rule ranked by
  std::string error;            // why it could not be fitted (score +inf)
};

struct ModelSelection {
  std::size_t chosen = 0;  // index in candidates
  std::string criterion;   // "kfold_mean_error" or "track_max_deviation"
  std::string rule;        // selectionRuleName
  int folds = 0;
  std::uint64_t foldSeed = 0;
  double score = 0.0;      // the chosen candidate's
  double bestScore = 0.0;  // the smallest
  // The largest score the rule accepts: bestScore (minimum), or bestScore plus the
  // standard error of the best candidate's mean (one standard error).
  double threshold = 0.0;
  std::vector<ModelCandidate> candidates;  // in the order of the families
  // Do no harm: a simple model was chosen although interpolants were candidates.
  bool fellBack = false;
  std::size_t bestInterpolant = npos;  // the interpolant with the smallest score (npos: none)
  static constexpr std::size_t npos = std::size_t(-1);

  const ModelCandidate& chosenCandidate() const { return candidates[chosen]; }
};

// The units of work (progress.h) selectModel counts for `families`: one per simple
// family, one per grid value of an interpolant family.
std::size_t selectionUnits(const std::vector<CandidateFamily>& families);

// Scores every family by K-fold cross-validation over `folds` and returns the one `rule`
// chooses. Throws FitError when no candidate can be fitted. With `work`, reports
// selectionUnits(families) steps and throws FitCancelled when cancelled. Independent
// families (or, for a single tuned family, its grid values) are scored on `threads`
// threads; the result is bit for bit that of one thread.
ModelSelection selectModel(const FitProblem& problem, const std::vector<CandidateFamily>& families,
                           SelectionRule rule, const Folds& folds, Work* work = nullptr, int threads = 1);

// The paper's own proposal (§4.2): the candidates (each interpolant's parameter tuned by
// leave-one-out on all nodes) ranked by the largest straight-line deviation on `tracks`
// instead; the smallest wins. The tracks used to choose must not be the ones reported:
// see splitTracks. The K-fold figures are computed too, for the record.
// With `work`: selectionUnits(families) + families.size() steps (one per track evaluation).
ModelSelection selectModelByTracks(const FitProblem& problem, const TrackSet& tracks,
                                   const std::vector<CandidateFamily>& families, const Folds& folds,
                                   Work* work = nullptr, int threads = 1);

// Splits tracks into those used to choose (even positions in file order: 1st, 3rd, ...)
// and those held out for reporting (2nd, 4th, ...).
std::pair<TrackSet, TrackSet> splitTracks(const TrackSet& tracks);

}  // namespace fieldcal
