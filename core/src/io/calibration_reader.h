// What the calibration loader's three files share (calibration_json_guard.cpp,
// calibration_reader.cpp, calibration_checks.cpp): the reader of JSON values with the
// file's messages, the known keys, the guarded parse and the checks of the loaded mapping.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fieldcal/base/errors.h"
#include "fieldcal/io/calibration.h"

namespace fieldcal::detail {

// Reads JSON values for the loader; every refusal is an InputError naming the file.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}
  [[noreturn]] void fail(const std::string& what) const { throw InputError(source_, 0, 0, what); }

  const nlohmann::json& member(const nlohmann::json& obj, const char* key, const std::string& where = "") const {
    auto it = obj.find(key);
    if (it == obj.end()) fail("missing key '" + where + key + "'");
    return *it;
  }
  double number(const nlohmann::json& v, const std::string& what) const {
    if (!v.is_number()) fail("'" + what + "' must be a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail("'" + what + "' is not finite");
    return d;
  }
  std::string string(const nlohmann::json& v, const std::string& what) const {
    if (!v.is_string()) fail("'" + what + "' must be a string");
    return v.get<std::string>();
  }
  Eigen::Vector3d vector3(const nlohmann::json& v, const std::string& what) const {
    if (!v.is_array() || v.size() != 3) fail("'" + what + "' must be an array of 3 numbers");
    Eigen::Vector3d out;
    for (size_t k = 0; k < 3; ++k) {
      if (!v[k].is_number()) fail("'" + what + "' has a value that is not a number");
      out[long(k)] = v[k].get<double>();
      if (!std::isfinite(out[long(k)])) fail("'" + what + "' has a non-finite value");
    }
    return out;
  }
  std::vector<Eigen::Vector3d> vectorList(const nlohmann::json& v, const std::string& what,
                                          std::size_t expected) const {
    if (!v.is_array()) fail("'" + what + "' must be an array");
    if (v.size() != expected)
      fail("'" + what + "' has " + std::to_string(v.size()) + " entries but node_count is " +
           std::to_string(expected));
    std::vector<Eigen::Vector3d> out;
    out.reserve(expected);
    for (size_t i = 0; i < v.size(); ++i)
      out.push_back(vector3(v[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  const std::string& source_;
};

// Every key any part of the loader reads (calibration_reader.cpp, modelSpecFromJson). The
// document is built without the values of other keys, which nothing reads: a file padded
// with unknown keys costs its size and no more (docs/FORMATS.md: unknown keys are ignored).
// tests/core/test_calibration_keys.cpp checks that every key the writer writes is here or
// in kUnreadCalibrationKeys.
inline constexpr const char* kKnownCalibrationKeys[] = {
    "format", "version", "units", "model_form", "model_spec", "kernel", "mu", "r2", "target",
    "polynomial", "degree", "coefficients", "smoothing", "node_count", "centers", "node_values", "bounds",
    "min", "max", "mean_node_spacing", "selection", "method", "objective", "objective_value", "loocv_rms",
    "criterion", "rule", "threshold", "note", "folds", "fold_seed", "fell_back", "candidates", "chosen",
    "model", "form", "held_out_mean", "held_out_se", "held_out_p95", "held_out_max", "paired_se",
    "loocv_mean", "effective_dof", "track_deviation", "diagnostics", "max_node_residual",
    "rms_node_residual", "rcond", "provenance", "source_file", "source_sha256", "created", "tool_version",
    "orientation", "reference", "polynomial_coefficients", "local", "origin", "cell", "overlap", "dims",
    "boxes", "lower", "upper", "nodes", "orientation_coefficients", "orientation_polynomial_coefficients",
    "orientation_node_values", "value", "tail", "in_plane", "plane_normal"};
// Keys the writer (calibration.cpp) writes for a human reader and the loader never reads:
// they are left out of the document like unknown keys.
inline constexpr const char* kUnreadCalibrationKeys[] = {"kernel_family", "chart", "weight", "box_count"};

// The JSON document of `text`, refused before parsing when its shape exceeds the limits or
// an object repeats a key, with nlohmann's byte offsets turned into line and column; the
// values of unknown keys are left out (calibration_json_guard.cpp).
nlohmann::json parseDocument(std::string_view text, const std::string& source);

// The checks of the loaded mapping (calibration_checks.cpp), each refusing with rd.fail.
// Before the node check: the scales the tolerance is made of cannot be inflated by the file.
void checkScales(const Reader& rd, const Calibration& c, std::size_t n);
// The mapping reproduces the node values (and orientations) recorded at fit time.
void verifyNodeValues(const Reader& rd, const Calibration& c, std::size_t n);
// Each box of a local model reproduces its node values.
void verifyLocalBoxes(const Reader& rd, const Calibration& c);
// The recorded mean node spacing is the centres' own.
void checkNodeSpacing(const Reader& rd, const Calibration& c);

}  // namespace fieldcal::detail
