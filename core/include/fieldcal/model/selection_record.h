/// \file
/// What a model records of how it was chosen: the method, the objective, and for a
/// cross-validated selection every candidate with its scores. Written into the calibration
/// file (io/calibration.h) and filled in by the selection (select/recommended_fit.h); it
/// lives here so that neither has to include the other.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fieldcal {

/// What a calibration records of how its model was chosen.
struct SelectionInfo {
  std::string method = "fixed";  ///< fixed | franke | loocv | tracks | auto
  std::string objective;         ///< name of the minimised objective, "" if none
  double objectiveValue = 0.0;   ///< NaN if none
  double loocvRms = 0.0;         ///< leave-one-out RMS error of the final fit (NaN if unknown)
  /// Model selection (auto): every candidate with its tuned parameter and its scores;
  /// `criterion` names what was scored by, `rule` how the scores became a choice,
  /// `threshold` the largest score it accepted, `folds` and `foldSeed` the K-fold split.
  struct Candidate {
    std::string model;                  ///< "kernel/target/poly", or "none", "rigid", "affine"
    std::string form = "interpolant";   ///< modelFormName
    double r2 = 0.0;         ///< the candidate's tuned R^2 (0 without one)
    double smoothing = 0.0;  ///< its tuned lambda
    double heldOutMean = 0.0;  ///< K-fold held-out error lengths (inf: could not be fitted)
    double heldOutSe = 0.0;   ///< standard error of that mean
    double heldOutP95 = 0.0;  ///< 95th percentile of the held-out errors
    double heldOutMax = 0.0;  ///< largest held-out error
    double pairedSe = 0.0;     ///< of the difference to the chosen candidate, per node
    double loocvMean = 0.0;    ///< NaN for the simple forms
    double loocvRms = 0.0;      ///< leave-one-out RMS error (NaN for the simple forms)
    double effectiveDof = 0.0;  ///< trace of the influence matrix
    double trackDeviation = 0.0;  ///< NaN unless chosen by tracks
  };
  std::string criterion;   ///< "" when no model selection ran
  std::string rule;        ///< "minimum" or "one_standard_error"
  double threshold = 0.0;  ///< NaN if unknown
  int folds = 0;               ///< K of the K-fold split (0: none)
  std::uint64_t foldSeed = 0;  ///< seed of the split
  long chosen = -1;        ///< index of the chosen candidate (-1: no selection)
  /// Do no harm: a simpler model was chosen because no interpolant beat it; `note` says so
  /// in one line (also printed by the CLI and shown by the desktop app).
  bool fellBack = false;
  std::string note;                   ///< one line, "" unless fellBack
  std::vector<Candidate> candidates;  ///< every candidate scored, in order
};

}  // namespace fieldcal
