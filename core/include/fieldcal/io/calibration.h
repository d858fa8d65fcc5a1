// The calibration file (docs/FORMATS.md): JSON that carries everything needed to
// reproduce the mapping, verified on load by re-evaluating it at the nodes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/fieldcal_export.h"
#include "fieldcal/model/model.h"
#include "fieldcal/model/model_spec.h"
#include "fieldcal/model/selection_record.h"
#include "fieldcal/base/units.h"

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
FIELDCAL_EXPORT Calibration makeCalibration(const FitResult& fit, Unit unit, SelectionInfo selection,
                            Provenance provenance);

// The tool version recorded in provenance: "fieldcal X.Y.Z" for the CLI and the app.
FIELDCAL_EXPORT std::string toolVersionString();
// Provenance of a fit of the snapshot file `path` with bytes hashing to `sha256`: the file
// name only, and the time now, or SOURCE_DATE_EPOCH when that is set (reproducible
// builds' convention: identical inputs then give byte-identical calibration files).
FIELDCAL_EXPORT Provenance makeProvenance(const std::string& path, const std::string& sha256);

FIELDCAL_EXPORT std::string calibrationToJson(const Calibration& calibration);
// Atomic: writes a temporary file next to `path` and renames it into place.
FIELDCAL_EXPORT void writeCalibrationFile(const Calibration& calibration, const std::string& path);

// Validates format, version, sizes, finiteness, and that the mapping reproduces the
// stored node values. Throws InputError with a clear message.
FIELDCAL_EXPORT Calibration parseCalibration(std::string_view json, const std::string& source);
FIELDCAL_EXPORT Calibration readCalibrationFile(const std::string& path);

// Tolerance used when verifying node values: relative to the size of the snapshot.
FIELDCAL_EXPORT double nodeVerificationTolerance(const Calibration& calibration);

}  // namespace fieldcal
