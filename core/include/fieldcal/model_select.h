// The recommended automatic fit (`--r2 auto` with no model options): choose kernel,
// target, polynomial tail and smoothing together, each candidate's R^2 tuned by
// leave-one-out cross-validation, scored by the error at the interior nodes of fits that
// leave out one interior lattice plane at a time (block Rippa; when the snapshot has
// lattice indices) or else by the leave-one-out RMS over the interior nodes (all nodes
// when fewer than kMinInteriorNodes are interior), and keep the simplest candidate whose
// score is within one standard error of the smallest (the one-standard-error rule). See
// docs/ACCURACY.md for the measurements that chose this criterion and rule.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/calibration.h"
#include "fieldcal/fit.h"
#include "fieldcal/tracks.h"

namespace fieldcal {

struct ModelCandidate {
  std::string name;      // e.g. "hmq/displacement/linear"
  FitOptions options;    // with the tuned R^2
  double loocvRms = 0;   // +inf when the candidate could not be fitted
  double loocvInteriorRms = 0;  // over FitProblem::interior nodes (+inf when not fitted)
  double score = 0;      // what selectModel ranks by (see ModelSelection::criterion)
  double trackDeviation = 0;  // selectModelByTracks only: max deviation on the choosing tracks
  double effectiveDof = 0;    // trace of the influence matrix (LeaveOneOut::effectiveDof)
  // Leave-a-lattice-plane-out RMS over the interior nodes (NaN when not computed: the
  // problem has no lattice indices, or too few interior nodes lie on interior planes).
  double planeOutRms = 0;
  std::string error;     // why not, when loocvRms is +inf
};

// How the scored candidates become one choice.
enum class SelectionRule {
  // The smallest score.
  Minimum,
  // Breiman's one-standard-error rule: of the candidates whose leave-one-out mean squared
  // error is within one standard error (of the best candidate's mean over its nodes) of
  // the smallest, the one with the fewest effective degrees of freedom (ties: the
  // smaller score). The scores of the near-best candidates differ by less than their
  // own sampling noise; the smoother of them generalises better between the nodes.
  OneStandardError,
};
const char* selectionRuleName(SelectionRule rule);  // "minimum", "one_standard_error"
// Accepts those names and the short forms "min" and "1se".
std::optional<SelectionRule> parseSelectionRule(std::string_view text);

struct ModelSelection {
  FitOptions best;
  std::size_t chosen = 0;  // index of `best` in candidates
  // "plane_out_interior_rms", "loocv_interior_rms", "loocv_rms" or "track_max_deviation"
  std::string criterion;
  std::string rule;       // selectionRuleName of the rule that chose
  double score = 0;       // the chosen candidate's value of the criterion
  double bestScore = 0;   // the smallest value of the criterion
  // The largest score the rule accepted: bestScore for Minimum, sqrt(bestScore^2 + SE)
  // for OneStandardError (SE of the best candidate's mean squared error).
  double threshold = 0;
  double loocvRms = 0;
  double trackDeviation = 0;  // selectModelByTracks only
  std::vector<ModelCandidate> candidates;  // in evaluation order
};

// Fewer interior nodes than this and selectModel ranks by the LOOCV over all nodes (and
// fewer interior nodes on the interior lattice planes: by the LOOCV, not by planes).
inline constexpr std::size_t kMinInteriorNodes = 8;

// The base candidate set: HMQ and RMQ (R^2 by LOOCV) and the polyharmonic r and r^3,
// fitted to the displacement with a linear tail, plus the paper's setting (HMQ on the
// true points, no tail, R^2 by LOOCV). `smoothing` applies to all of them.
std::vector<FitOptions> defaultModelCandidates(double smoothing = 0.0);

// The default set for a problem (what `fieldcal-cli fit` and the GUI try): with
// `smoothing` > 0 the base set with that smoothing; with 0, the base set plus smoothed
// polyharmonic variants, lambda = s * phi(h) for r^3 (s = 1, 2, 3, 5, 10) and r (s = 1), so the
// smoothing follows the node spacing h and the units like R^2 does.
std::vector<FitOptions> defaultModelCandidates(const FitProblem& problem, double smoothing);

// Evaluates every candidate and returns the one `rule` chooses. Throws FitError when none
// can be fitted.
ModelSelection selectModel(const FitProblem& problem,
                           const std::vector<FitOptions>& candidates = defaultModelCandidates(),
                           SelectionRule rule = SelectionRule::OneStandardError);

// The paper's own proposal (§4.2): rank the candidates (each with its LOOCV-tuned R^2) by
// the largest straight-line deviation on `tracks` instead, and keeps the smallest (rule
// Minimum). The tracks used to choose must not be the ones reported: see splitTracks.
ModelSelection selectModelByTracks(const FitProblem& problem, const TrackSet& tracks,
                                   const std::vector<FitOptions>& candidates = defaultModelCandidates());

// Splits tracks into those used to choose (even positions in file order: 1st, 3rd, ...)
// and those held out for reporting (2nd, 4th, ...).
std::pair<TrackSet, TrackSet> splitTracks(const TrackSet& tracks);

// What a calibration file records of a model selection (method "auto"): criterion, rule,
// threshold, the chosen score and every candidate's figures; loocvRms is the chosen
// candidate's. Candidates' track deviations are NaN unless `byTracks`.
SelectionInfo selectionRecord(const ModelSelection& selection, bool byTracks);

// "kernel/target/poly", as recorded in calibration files.
std::string modelName(const FitOptions& options);

}  // namespace fieldcal
