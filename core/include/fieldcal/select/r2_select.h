// Choosing the shape parameter R^2 (docs/METHOD.md "Choosing R²"): Franke's rule, leave-one-out
// cross-validation (Rippa), the paper's straight-line objective, or the recommended
// automatic choice.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/model/fit.h"
#include "fieldcal/model/model_spec.h"
#include "fieldcal/io/tracks.h"
#include "fieldcal/select/progress.h"

namespace fieldcal {

// Automatic choices refuse fits whose rcond is below this (a margin above the fit's own
// refusal threshold, so the chosen options refit reliably on any machine).
inline constexpr double kSelectionMinRcond = 1e-15;

// Franke's rule R = 1.25 D / sqrt(N): returns R^2.
double frankeR2(const FitProblem& problem);

// One objective evaluated on a log-spaced set of R^2 values (for plots).
struct R2Curve {
  std::vector<double> r2;
  std::vector<double> objective;  // +inf where the fit failed
};

struct R2Selection {
  double r2 = 0.0;
  R2Method method = R2Method::Fixed;
  std::string objectiveName;  // "loocv_rms", "track_max_deviation", or "" (no objective)
  double objective = 0.0;     // objective at the chosen r2 (NaN when none)
  R2Curve curve;              // the coarse scan that bracketed the minimum
};

// The R^2 range searched by the automatic methods: [(0.05 h)^2, (10 h)^2], h the mean
// nearest-neighbour distance; it follows the node spacing, so it is unit-independent.
std::pair<double, double> r2SearchRange(const FitProblem& problem);

// Objectives, each +inf when the fit fails.
double loocvObjective(const FitProblem& problem, const FitOptions& options);
double tracksObjective(const FitProblem& problem, const FitOptions& options,
                       const TrackSet& tracks);

// Selects R^2 with `method` for the other options in `base`. Tracks is required for
// R2Method::Tracks. Fixed returns base.r2. Throws FitError if no R^2 gives a usable fit.
// With `work`: r2SelectionUnits steps (one per objective evaluation, the rest at the end)
// and FitCancelled between evaluations when cancelled.
R2Selection selectR2(const FitProblem& problem, const FitOptions& base, R2Method method,
                     const TrackSet* tracks = nullptr, Work* work = nullptr);
// The units of work selectR2 counts: the 25-value scan, and at most 32 evaluations of
// the golden-section refinement, for Loocv and Tracks on a multiquadric; else 0 or 1.
std::size_t r2SelectionUnits(const FitOptions& base, R2Method method);

// Scan of an objective over the search range (n log-spaced values).
R2Curve scanLoocv(const FitProblem& problem, const FitOptions& base, int n = 25);
R2Curve scanTracks(const FitProblem& problem, const FitOptions& base, const TrackSet& tracks,
                   int n = 25);

}  // namespace fieldcal
