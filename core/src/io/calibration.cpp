// Building and writing calibration files; calibration_reader.cpp reads and verifies them.
#include "fieldcal/io/calibration.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <ctime>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/version.h"
#include "fieldcal/model/local_fit.h"
#include "io/local_calibration.h"
#include "model/model_spec_json.h"

namespace fieldcal {

using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json vecList(const std::vector<Eigen::Vector3d>& vs) {
  json a = json::array();
  for (const auto& v : vs) a.push_back(vec(v));
  return a;
}

// A non-finite number cannot be represented in JSON: store null (the loader refuses it).
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json candidatesJson(const SelectionInfo& s) {
  json a = json::array();
  for (const auto& c : s.candidates)
    a.push_back({{"model", c.model},
                 {"form", c.form},
                 {"r2", num(c.r2)},
                 {"smoothing", num(c.smoothing)},
                 {"held_out_mean", num(c.heldOutMean)},
                 {"held_out_se", num(c.heldOutSe)},
                 {"held_out_p95", num(c.heldOutP95)},
                 {"held_out_max", num(c.heldOutMax)},
                 {"paired_se", num(c.pairedSe)},
                 {"loocv_mean", num(c.loocvMean)},
                 {"loocv_rms", num(c.loocvRms)},
                 {"effective_dof", num(c.effectiveDof)},
                 {"track_deviation", num(c.trackDeviation)}});
  return a;
}

std::string fileNameOnly(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

Calibration makeCalibration(const FitResult& fit, Unit unit, SelectionInfo selection,
                            Provenance provenance) {
  Calibration c;
  c.model = fit.model;
  c.spec = specOfModel(fit.model, parseR2Method(selection.method).value_or(R2Method::Fixed));
  c.unit = unit;
  c.diagnostics = fit.diagnostics;
  c.selection = std::move(selection);
  provenance.sourceFile = fileNameOnly(provenance.sourceFile);
  c.provenance = std::move(provenance);
  Corrector corrector(c.model);
  c.nodeValues.reserve(c.model.centers.size());
  c.boundsMin = c.boundsMax = c.model.centers.front();
  for (const auto& p : c.model.centers) {
    c.nodeValues.push_back(corrector.correct(p));
    c.boundsMin = c.boundsMin.cwiseMin(p);
    c.boundsMax = c.boundsMax.cwiseMax(p);
  }
  double sumNN = 0;
  if (c.model.local) {
    // O(N) on a hash grid: a local model has too many nodes for the pairwise loop.
    c.meanNodeSpacing = meanNearestNeighbourDistance(c.model.centers);
    if (c.model.orientation)
      for (const auto& p : c.model.centers) c.nodeRotations.push_back(c.model.evaluateRotation(p));
    return c;
  }
  for (std::size_t i = 0; i < c.model.centers.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < c.model.centers.size(); ++j)
      if (i != j) best = std::min(best, (c.model.centers[i] - c.model.centers[j]).norm());
    sumNN += best;
  }
  c.meanNodeSpacing = sumNN / double(c.model.centers.size());
  if (c.model.orientation)
    for (const auto& p : c.model.centers) c.nodeRotations.push_back(c.model.evaluateRotation(p));
  return c;
}

std::string toolVersionString() { return std::string("fieldcal ") + kVersion; }

Provenance makeProvenance(const std::string& path, const std::string& sha256) {
  Provenance p;
  p.sourceFile = fileNameOnly(path);
  p.sourceSha256 = sha256;
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch && *epoch) {
    char* end = nullptr;
    const long long v = std::strtoll(epoch, &end, 10);
    if (end && *end == '\0' && v >= 0) t = std::time_t(v);
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  p.created = buf;
  p.toolVersion = toolVersionString();
  return p;
}

std::string calibrationToJson(const Calibration& c) {
  const Model& m = c.model;
  json poly = json::array();
  for (int r = 0; r < 4; ++r)
    poly.push_back(json::array({m.polyCoefficients(r, 0), m.polyCoefficients(r, 1), m.polyCoefficients(r, 2)}));
  json j = {
      {"format", kCalibrationFormat},
      {"version", m.local ? kLocalCalibrationVersion : kCalibrationVersion},
      {"units", unitName(c.unit)},
      {"model_form", modelFormName(m.form)},
      {"model_spec", detail::modelSpecJson(c.spec)},
      {"kernel", m.kernel.name()},
      {"kernel_family", m.kernel.family == KernelFamily::Multiquadric ? "multiquadric" : "polyharmonic"},
      {"mu", m.kernel.exponent},
      {"r2", m.r2},
      {"target", targetName(m.target)},
      {"polynomial", {{"degree", polyName(m.poly)}, {"coefficients", poly}}},
      {"smoothing", m.smoothing},
      {"node_count", m.centers.size()},
      {"centers", vecList(m.centers)},
      {"coefficients", vecList(m.coefficients)},
      {"node_values", vecList(c.nodeValues)},
      {"bounds", {{"min", vec(c.boundsMin)}, {"max", vec(c.boundsMax)}}},
      {"mean_node_spacing", c.meanNodeSpacing},
      {"selection",
       {{"method", c.selection.method},
        {"objective", c.selection.objective},
        {"objective_value", num(c.selection.objectiveValue)},
        {"loocv_rms", num(c.selection.loocvRms)},
        {"criterion", c.selection.criterion},
        {"rule", c.selection.rule},
        {"threshold", num(c.selection.threshold)},
        {"folds", c.selection.folds},
        {"fold_seed", c.selection.foldSeed},
        {"chosen", c.selection.chosen},
        {"fell_back", c.selection.fellBack},
        {"note", c.selection.note},
        {"candidates", candidatesJson(c.selection)}}},
      {"diagnostics",
       {{"max_node_residual", num(c.diagnostics.maxNodeResidual)},
        {"rms_node_residual", num(c.diagnostics.rmsNodeResidual)},
        {"rcond", num(c.diagnostics.rcond)}}},
      {"provenance",
       {{"source_file", c.provenance.sourceFile},
        {"source_sha256", c.provenance.sourceSha256},
        {"created", c.provenance.created},
        {"tool_version", c.provenance.toolVersion}}},
  };
  if (m.orientation) {
    json rpoly = json::array(), qs = json::array();
    for (int r = 0; r < 4; ++r)
      rpoly.push_back(json::array({m.orientation->polyCoefficients(r, 0), m.orientation->polyCoefficients(r, 1),
                                   m.orientation->polyCoefficients(r, 2)}));
    for (const auto& q : c.nodeRotations) qs.push_back(json::array({q.w(), q.x(), q.y(), q.z()}));
    const auto& ref = m.orientation->reference;
    j["orientation"] = {{"chart", "rotation-vector-about-reference"},
                        {"reference", json::array({ref.w(), ref.x(), ref.y(), ref.z()})},
                        {"coefficients", vecList(m.orientation->coefficients)},
                        {"polynomial_coefficients", rpoly},
                        {"node_values", qs}};
  } else {
    j["orientation"] = nullptr;
  }
  if (m.local) j["local"] = detail::localModelJson(m);
  return j.dump(1) + "\n";
}

void writeCalibrationFile(const Calibration& c, const std::string& path) {
  writeFileAtomically(path, calibrationToJson(c));
}

namespace detail {

double centresExtent(const Model& m) {
  if (m.centers.empty()) return 1.0;
  Eigen::Vector3d lo = m.centers.front(), hi = lo;
  for (const auto& p : m.centers) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return std::max(1.0, (hi - lo).norm());
}

double localBoxTolerance(const Model& m, std::size_t b, double extent) {
  const LocalBox& box = m.local->boxes[b];
  double termSum = 0;
  for (std::uint32_t k : box.nodes) {
    double s = 0;
    for (std::size_t i = 0; i < box.nodes.size(); ++i)
      s += box.coefficients[i].cwiseAbs().maxCoeff() *
           std::abs(m.kernel((m.centers[k] - m.centers[box.nodes[i]]).squaredNorm(), m.r2));
    termSum = std::max(termSum, s);
  }
  return std::min(1e-9 * extent + 1e-11 * termSum, 1e-6 * extent);
}

json localModelJson(const Model& m) {
  const LocalModel& l = *m.local;
  auto rows = [](const Eigen::Matrix<double, 4, 3>& p) {
    json a = json::array();
    for (int r = 0; r < 4; ++r) a.push_back(json::array({p(r, 0), p(r, 1), p(r, 2)}));
    return a;
  };
  json boxes = json::array();
  for (const LocalBox& b : l.boxes) {
    json e = {{"lower", vec(b.lower)},
              {"upper", vec(b.upper)},
              {"nodes", b.nodes},
              {"coefficients", vecList(b.coefficients)},
              {"polynomial_coefficients", rows(b.polyCoefficients)},
              {"node_values", vecList(b.nodeValues)}};
    if (m.orientation) {
      e["orientation_coefficients"] = vecList(b.rotationCoefficients);
      e["orientation_polynomial_coefficients"] = rows(b.rotationPolyCoefficients);
      e["orientation_node_values"] = vecList(b.rotationNodeValues);
    }
    boxes.push_back(std::move(e));
  }
  return {{"method", "partition-of-unity"},
          {"weight", "shepard-normalised product of (1 - s^2)^3 per axis"},
          {"origin", vec(l.origin)},
          {"cell", vec(l.cell)},
          {"dims", json::array({l.dims[0], l.dims[1], l.dims[2]})},
          {"overlap", l.overlap},
          {"box_count", l.boxes.size()},
          {"boxes", std::move(boxes)}};
}

}  // namespace detail

double nodeVerificationTolerance(const Calibration& c) {
  const Model& m = c.model;
  // The scale: the centres' own box (never the stated bounds) and the node values' spread,
  // both bounded by the loader before it verifies (calibration_reader.cpp, checkScales).
  const double extent = detail::centresExtent(m);
  double scale = extent;
  if (!c.nodeValues.empty()) {
    Eigen::Vector3d lo = c.nodeValues.front(), hi = lo;
    for (const auto& v : c.nodeValues) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    if (std::isfinite((hi - lo).norm())) scale = std::max(scale, (hi - lo).norm());
  }
  if (m.local) {
    // Each node value is a blend (weights summing to 1) of its boxes' values: the worst
    // box's tolerance covers it.
    double tol = 1e-9 * extent;
    for (std::size_t b = 0; b < m.local->boxes.size(); ++b)
      tol = std::max(tol, detail::localBoxTolerance(m, b, extent));
    return tol;
  }
  // Evaluation order differs between instruction sets (the corrector is multi-versioned),
  // so allow rounding of the direct sum: relative 1e-11 of the largest term magnitude
  // sum, plus 1e-9 of the scale; and never more than 1e-6 of the scale, whatever the
  // coefficients say (they come from the file: a larger allowance would let altered
  // coefficients pass).
  double termSum = 0;
  for (std::size_t k = 0; k < m.centers.size(); ++k) {
    double s = 0;
    for (std::size_t i = 0; i < m.centers.size(); ++i)
      s += m.coefficients[i].cwiseAbs().maxCoeff() *
           std::abs(m.kernel((m.centers[k] - m.centers[i]).squaredNorm(), m.r2));
    termSum = std::max(termSum, s);
  }
  const double tol = 1e-9 * scale + 1e-11 * termSum;
  return std::isfinite(tol) ? std::min(tol, 1e-6 * scale) : 1e-6 * scale;
}

}  // namespace fieldcal
