/// \file
/// The calibration file (docs/FORMATS.md): JSON that carries everything needed to
/// reproduce the mapping, verified on load by re-evaluating it at the nodes.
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

/// The "format" string every calibration file starts with.
inline constexpr const char* kCalibrationFormat = "fieldcal-calibration";
/// The file format version this build writes and reads for a global model.
inline constexpr int kCalibrationVersion = 1;
/// The version of a file whose model is local (a partition of unity over boxes, its
/// "local" section: docs/FORMATS.md); this build reads both.
inline constexpr int kLocalCalibrationVersion = 2;
/// Limits enforced before anything is allocated from a file's claims.
inline constexpr std::size_t kMaxCalibrationBytes = std::size_t(256) << 20;
/// Loading verifies every node against every centre (O(N^2)): 20 000 nodes take about a
/// second or two; a dense fit of that size already needs 6.4 GB (docs/PERFORMANCE.md).
inline constexpr std::size_t kMaxCalibrationNodes = 20000;
/// Deepest JSON nesting accepted (checked before parsing, so a hostile file cannot
/// exhaust the stack).
inline constexpr int kMaxJsonDepth = 16;

/// Where a calibration came from.
struct Provenance {
  std::string sourceFile;    ///< file name only (no directories)
  std::string sourceSha256;  ///< of the snapshot file's bytes
  std::string created;       ///< ISO 8601 UTC
  std::string toolVersion;   ///< toolVersionString() of the tool that wrote it
};

/// A calibration file in memory: the model, its specification and record of choice, and
/// what the loader verifies it against.
struct Calibration {
  ModelSpec spec;  ///< every part of the model with its origin (model_spec.h)
  Model model;                   ///< the mapping, evaluated by Corrector
  Unit unit = Unit::Centimetre;  ///< of readings it applies to (the snapshot's)
  FitDiagnostics diagnostics;    ///< of the fit that made it
  SelectionInfo selection;       ///< how the model was chosen
  std::vector<Eigen::Vector3d> nodeValues;  ///< f(P_i) at fit time (= Q_i when lambda = 0)
  std::vector<Eigen::Quaterniond> nodeRotations;  ///< G(P_i) at fit time, with an orientation model
  Eigen::Vector3d boundsMin = Eigen::Vector3d::Zero();  ///< of the measured points
  Eigen::Vector3d boundsMax = Eigen::Vector3d::Zero();  ///< of the measured points
  double meanNodeSpacing = 0.0;  ///< h
  Provenance provenance;         ///< source file, time, tool
};

/// Builds a calibration from a fit: computes node values and bounds from the model.
/// (recommended_fit.h builds one from a RecommendedFit, with its spec.)
FIELDCAL_EXPORT Calibration makeCalibration(const FitResult& fit, Unit unit,
                                            SelectionInfo selection, Provenance provenance);

/// The tool version recorded in provenance: "fieldcal X.Y.Z" for the CLI and the app.
FIELDCAL_EXPORT std::string toolVersionString();
/// Provenance of a fit of the snapshot file `path` with bytes hashing to `sha256`: the file
/// name only, and the time now, or SOURCE_DATE_EPOCH when that is set (reproducible
/// builds' convention: identical inputs then give byte-identical calibration files).
FIELDCAL_EXPORT Provenance makeProvenance(const std::string& path, const std::string& sha256);

/// The calibration file's text (docs/FORMATS.md "Calibration file").
FIELDCAL_EXPORT std::string calibrationToJson(const Calibration& calibration);
/// Atomic: writes a temporary file next to `path` and renames it into place.
FIELDCAL_EXPORT void writeCalibrationFile(const Calibration& calibration, const std::string& path);

/// Validates format, version, sizes, finiteness, and that the mapping reproduces the
/// stored node values. Throws InputError with a clear message.
FIELDCAL_EXPORT Calibration parseCalibration(std::string_view json, const std::string& source);
/// Reads and verifies the calibration file at `path`, as parseCalibration.
///
/// \code
/// fieldcal::Calibration cal = fieldcal::readCalibrationFile("cal.json");
/// fieldcal::Corrector corrector(cal.model);
/// double in[3] = {10.0, 20.0, 30.0}, out[3];
/// corrector.correct(in, out);
/// \endcode
FIELDCAL_EXPORT Calibration readCalibrationFile(const std::string& path);

/// Tolerance used when verifying node values: relative to the centres' box and the node
/// values' spread (never to the stated bounds), at most 1e-6 of that scale.
FIELDCAL_EXPORT double nodeVerificationTolerance(const Calibration& calibration);

}  // namespace fieldcal
