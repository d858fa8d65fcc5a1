// The calibration file (docs/FORMATS.md): JSON that carries everything needed to
// reproduce the mapping, verified on load by re-evaluating it at the nodes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/fit.h"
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

struct SelectionInfo {
  std::string method = "fixed";  // fixed | franke | loocv | tracks | auto
  std::string objective;         // name of the minimised objective, "" if none
  double objectiveValue = 0.0;   // NaN if none
  double loocvRms = 0.0;         // leave-one-out RMS error of the final fit (NaN if unknown)
  // Model selection (auto): each candidate "kernel/target/poly" with its smoothing, tuned
  // R^2, leave-one-out RMS over all and over the interior nodes (inf when it could not be
  // fitted), effective degrees of freedom and, with tracks, its track deviation;
  // `criterion` names what was scored by, `rule` how the scores became a choice and
  // `threshold` the largest score it accepted (see model_select.h).
  struct Candidate {
    std::string model;
    double r2 = 0.0;
    double smoothing = 0.0;
    double loocvRms = 0.0;
    double loocvInteriorRms = 0.0;     // NaN if unknown (older files)
    double trackDeviation = 0.0;       // NaN unless chosen by tracks
    double effectiveDof = 0.0;         // NaN if unknown (older files)
    double planeOutRms = 0.0;          // NaN unless scored by lattice planes
  };
  std::string criterion;  // "" when no model selection ran
  std::string rule;       // "minimum" or "one_standard_error"; "" in older files
  double threshold = 0.0;  // NaN if unknown
  std::vector<Candidate> candidates;
};

struct Calibration {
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
Calibration makeCalibration(const FitResult& fit, Unit unit, SelectionInfo selection,
                            Provenance provenance);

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
