// The calibration file (docs/FORMATS.md): JSON that carries everything needed to
// reproduce the mapping, verified on load by re-evaluating it at the nodes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/fit.h"
#include "fieldcal/model_spec.h"
#include "fieldcal/units.h"

namespace fieldcal {

inline constexpr const char* kCalibrationFormat = "fieldcal-calibration";
inline constexpr int kCalibrationVersion = 1;
// Limits enforced before anything is allocated from a file's claims.
inline constexpr std::size_t kMaxCalibrationBytes = std::size_t(256) << 20;
// Loading verifies every node against every centre (O(N^2)): 20 000 nodes take about a
// second or two; a dense fit of that size already needs 6.4 GB (docs/PERFORMANCE.md).
inline constexpr std::size_t kMaxCalibrationNodes = 20000;
inline constexpr int kMaxJsonDepth = 16;

struct Provenance {
  std::string sourceFile;    // file name only (no directories)
  std::string sourceSha256;  // of the snapshot file's bytes
  std::string created;       // ISO 8601 UTC
  std::string toolVersion;
};

// What a calibration records of how its model was chosen (see recommended_fit.h).
struct SelectionInfo {
  std::string method = "fixed";  // fixed | franke | loocv | tracks | auto
  std::string objective;         // name of the minimised objective, "" if none
  double objectiveValue = 0.0;   // NaN if none
  double loocvRms = 0.0;         // leave-one-out RMS error of the final fit (NaN if unknown)
  // Model selection (auto): every candidate with its tuned parameter and its scores;
  // `criterion` names what was scored by, `rule` how the scores became a choice,
  // `threshold` the largest score it accepted, `folds` and `foldSeed` the K-fold split.
  struct Candidate {
    std::string model;                  // "kernel/target/poly", or "none", "rigid", "affine"
    std::string form = "interpolant";   // modelFormName
    double r2 = 0.0;
    double smoothing = 0.0;
    double heldOutMean = 0.0;  // K-fold held-out error lengths (inf: could not be fitted)
    double heldOutSe = 0.0;
    double heldOutP95 = 0.0;
    double heldOutMax = 0.0;
    double pairedSe = 0.0;     // of the difference to the chosen candidate, per node
    double loocvMean = 0.0;    // NaN for the simple forms
    double loocvRms = 0.0;
    double effectiveDof = 0.0;
    double trackDeviation = 0.0;  // NaN unless chosen by tracks
  };
  std::string criterion;   // "" when no model selection ran
  std::string rule;        // "minimum" or "one_standard_error"
  double threshold = 0.0;  // NaN if unknown
  int folds = 0;
  std::uint64_t foldSeed = 0;
  long chosen = -1;        // index of the chosen candidate (-1: no selection)
  // Do no harm: a simpler model was chosen because no interpolant beat it; `note` says so
  // in one line (also printed by the CLI and shown by the desktop app).
  bool fellBack = false;
  std::string note;
  std::vector<Candidate> candidates;
};

struct Calibration {
  ModelSpec spec;  // every part of the model with its origin (model_spec.h)
  Model model;
  Unit unit = Unit::Centimetre;
  FitDiagnostics diagnostics;
  SelectionInfo selection;
  std::vector<Eigen::Vector3d> nodeValues;  // f(P_i) at fit time (= Q_i when lambda = 0)
  std::vector<Eigen::Quaterniond> nodeRotations;  // G(P_i) at fit time, with an orientation model
  Eigen::Vector3d boundsMin = Eigen::Vector3d::Zero();  // of the measured points
  Eigen::Vector3d boundsMax = Eigen::Vector3d::Zero();
  double meanNodeSpacing = 0.0;  // h
  Provenance provenance;
};

// Builds a calibration from a fit: computes node values and bounds from the model.
// (recommended_fit.h builds one from a RecommendedFit, with its spec.)
Calibration makeCalibration(const FitResult& fit, Unit unit, SelectionInfo selection,
                            Provenance provenance);

// The tool version recorded in provenance: "fieldcal X.Y.Z" for the CLI and the app.
std::string toolVersionString();
// Provenance of a fit of the snapshot file `path` with bytes hashing to `sha256`: the file
// name only, and the time now, or SOURCE_DATE_EPOCH when that is set (reproducible
// builds' convention: identical inputs then give byte-identical calibration files).
Provenance makeProvenance(const std::string& path, const std::string& sha256);

std::string calibrationToJson(const Calibration& calibration);
// Atomic: writes a temporary file next to `path` and renames it into place.
void writeCalibrationFile(const Calibration& calibration, const std::string& path);

// Validates format, version, sizes, finiteness, and that the mapping reproduces the
// stored node values. Throws InputError with a clear message.
Calibration parseCalibration(std::string_view json, const std::string& source);
Calibration readCalibrationFile(const std::string& path);

// Tolerance used when verifying node values: relative to the size of the snapshot.
double nodeVerificationTolerance(const Calibration& calibration);

}  // namespace fieldcal
