// The recommended automatic fit (`--r2 auto` with no model options): choose kernel,
// target and polynomial tail together, each candidate's R^2 tuned by leave-one-out
// cross-validation, and keep the candidate with the smallest leave-one-out RMS error
// (Rippa's closed form for every candidate). See docs/ACCURACY.md for the measurements.
#pragma once

#include <string>
#include <vector>

#include "fieldcal/fit.h"
#include "fieldcal/tracks.h"

namespace fieldcal {

struct ModelCandidate {
  std::string name;      // e.g. "hmq/displacement/linear"
  FitOptions options;    // with the tuned R^2
  double loocvRms = 0;   // +inf when the candidate could not be fitted
  double trackDeviation = 0;  // selectModelByTracks only: max deviation on the choosing tracks
  std::string error;     // why not, when loocvRms is +inf
};

struct ModelSelection {
  FitOptions best;
  double loocvRms = 0;
  double trackDeviation = 0;  // selectModelByTracks only
  std::vector<ModelCandidate> candidates;  // in evaluation order
};

// The candidate set: HMQ and RMQ (R^2 by LOOCV) and the polyharmonic r and r^3, fitted to
// the displacement with a linear tail, plus the paper's setting (HMQ on the true points,
// no tail, R^2 by LOOCV). `smoothing` applies to all of them.
std::vector<FitOptions> defaultModelCandidates(double smoothing = 0.0);

// Evaluates every candidate and returns the best. Throws FitError when none can be fitted.
ModelSelection selectModel(const FitProblem& problem,
                           const std::vector<FitOptions>& candidates = defaultModelCandidates());

// The paper's own proposal (§4.2): rank the candidates (each with its LOOCV-tuned R^2) by
// the largest straight-line deviation on `tracks` instead. The tracks used to choose
// must not be the ones reported: see splitTracks.
ModelSelection selectModelByTracks(const FitProblem& problem, const TrackSet& tracks,
                                   const std::vector<FitOptions>& candidates = defaultModelCandidates());

// Splits tracks into those used to choose (even positions in file order: 1st, 3rd, ...)
// and those held out for reporting (2nd, 4th, ...).
std::pair<TrackSet, TrackSet> splitTracks(const TrackSet& tracks);

// "kernel/target/poly", as recorded in calibration files.
std::string modelName(const FitOptions& options);

}  // namespace fieldcal
