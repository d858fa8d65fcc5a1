// Reading a calibration file: each section is read by its own function, after the JSON
// guard (calibration_json_guard.cpp) and before the checks of the mapping
// (calibration_checks.cpp); docs/FORMATS.md "Calibration file".
#include "fieldcal/io/calibration.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/model/local_fit.h"
#include "fieldcal/model/model_names.h"
#include "io/calibration_reader.h"
#include "io/local_calibration.h"
#include "model/model_spec_json.h"

namespace fieldcal {

using nlohmann::json;

using detail::Reader;

namespace {

int readFormat(const Reader& rd, const json& j) {
  if (!j.is_object()) rd.fail("not a fieldcal calibration (expected a JSON object)");
  auto fmt = j.find("format");
  if (fmt == j.end() || !fmt->is_string() || fmt->get<std::string>() != kCalibrationFormat)
    rd.fail(std::string("not a fieldcal calibration (\"format\" must be \"") + kCalibrationFormat + "\")");
  const json& ver = rd.member(j, "version");
  if (!ver.is_number_integer()) rd.fail("'version' must be an integer");
  if (ver.get<long long>() != kCalibrationVersion && ver.get<long long>() != kLocalCalibrationVersion)
    rd.fail("unsupported calibration version " + ver.dump() + " (this build reads versions " +
            std::to_string(kCalibrationVersion) + " and " + std::to_string(kLocalCalibrationVersion) +
            "; upgrade fieldcal)");
  return int(ver.get<long long>());
}

// Units, kernel, R^2, target, tail and smoothing.
void readModelParts(const Reader& rd, const json& j, Calibration& c) {
  Model& m = c.model;
  auto unit = parseUnit(rd.string(rd.member(j, "units"), "units"));
  if (!unit) rd.fail("unknown units in 'units'");
  c.unit = *unit;
  std::string kname = rd.string(rd.member(j, "kernel"), "kernel");
  double mu = rd.number(rd.member(j, "mu"), "mu");
  std::optional<Kernel> kernel = kname == "r" || kname == "r3" ? Kernel::parse(kname)
                                                               : Kernel::parse(kname, mu);
  if (!kernel) rd.fail("unknown kernel '" + kname + "' (or mu " + formatDouble(mu) + " does not fit it)");
  m.kernel = *kernel;
  m.r2 = rd.number(rd.member(j, "r2"), "r2");
  if (m.kernel.usesR2() && !(m.r2 > 0)) rd.fail("'r2' must be positive");
  auto target = parseTarget(rd.string(rd.member(j, "target"), "target"));
  if (!target) rd.fail("'target' must be \"position\" or \"displacement\"");
  m.target = *target;
  const json& poly = rd.member(j, "polynomial");
  if (!poly.is_object()) rd.fail("'polynomial' must be an object");
  auto degree = parsePoly(rd.string(rd.member(poly, "degree", "polynomial."), "polynomial.degree"));
  if (!degree) rd.fail("'polynomial.degree' must be " + namesList(kPolyTailNames, ", ", " or "));
  m.poly = *degree;
  const json& pc = rd.member(poly, "coefficients", "polynomial.");
  if (!pc.is_array() || pc.size() != 4) rd.fail("'polynomial.coefficients' must be 4 arrays of 3 numbers");
  for (size_t r = 0; r < 4; ++r)
    m.polyCoefficients.row(long(r)) = rd.vector3(pc[r], "polynomial.coefficients").transpose();
  for (long r = polyTermCount(m.poly); r < 4; ++r)
    if (!m.polyCoefficients.row(r).isZero(0))
      rd.fail("'polynomial.coefficients' has non-zero terms beyond the declared degree");
  m.smoothing = rd.number(rd.member(j, "smoothing"), "smoothing");
  if (m.smoothing < 0) rd.fail("'smoothing' must be >= 0");
}

// The node count, centres, coefficients, node values, bounds and spacing; returns the count.
std::size_t readNodes(const Reader& rd, const json& j, Calibration& c) {
  Model& m = c.model;
  const json& count = rd.member(j, "node_count");
  if (!count.is_number_unsigned()) rd.fail("'node_count' must be a non-negative integer");
  std::size_t n = count.get<std::size_t>();
  if (n < 2) rd.fail("'node_count' must be at least 2");
  if (n > kMaxCalibrationNodes)
    rd.fail("'node_count' " + std::to_string(n) + " exceeds the limit of " +
            std::to_string(kMaxCalibrationNodes) + " nodes");
  m.centers = rd.vectorList(rd.member(j, "centers"), "centers", n);
  m.coefficients = rd.vectorList(rd.member(j, "coefficients"), "coefficients", n);
  c.nodeValues = rd.vectorList(rd.member(j, "node_values"), "node_values", n);
  const json& bounds = rd.member(j, "bounds");
  if (!bounds.is_object()) rd.fail("'bounds' must be an object");
  c.boundsMin = rd.vector3(rd.member(bounds, "min", "bounds."), "bounds.min");
  c.boundsMax = rd.vector3(rd.member(bounds, "max", "bounds."), "bounds.max");
  c.meanNodeSpacing = rd.number(rd.member(j, "mean_node_spacing"), "mean_node_spacing");
  return n;
}

double optNumber(const Reader& rd, const json& obj, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  return rd.number(*it, key);
}
std::string optString(const Reader& rd, const json& obj, const char* key) {
  auto it = obj.find(key);
  return it == obj.end() ? std::string() : rd.string(*it, key);
}

SelectionInfo::Candidate readCandidate(const Reader& rd, const json& e) {
  if (!e.is_object()) rd.fail("'selection.candidates' entries must be objects");
  SelectionInfo::Candidate k;
  k.model = optString(rd, e, "model");
  k.form = e.contains("form") ? optString(rd, e, "form") : std::string("interpolant");
  if (!parseModelForm(k.form)) rd.fail("'selection.candidates' has an unknown form '" + k.form + "'");
  k.r2 = optNumber(rd, e, "r2");
  k.smoothing = e.contains("smoothing") ? optNumber(rd, e, "smoothing") : 0.0;
  k.heldOutMean = optNumber(rd, e, "held_out_mean");
  k.heldOutSe = optNumber(rd, e, "held_out_se");
  k.heldOutP95 = optNumber(rd, e, "held_out_p95");
  k.heldOutMax = optNumber(rd, e, "held_out_max");
  k.pairedSe = optNumber(rd, e, "paired_se");
  k.loocvMean = optNumber(rd, e, "loocv_mean");
  k.loocvRms = optNumber(rd, e, "loocv_rms");
  k.effectiveDof = optNumber(rd, e, "effective_dof");
  k.trackDeviation = optNumber(rd, e, "track_deviation");
  return k;
}

// The record of how the model was chosen (optional: older files have less of it).
void readSelection(const Reader& rd, const json& j, SelectionInfo& sel) {
  auto s = j.find("selection");
  if (s == j.end() || !s->is_object()) return;
  sel.method = optString(rd, *s, "method");
  sel.objective = optString(rd, *s, "objective");
  sel.objectiveValue = optNumber(rd, *s, "objective_value");
  sel.loocvRms = optNumber(rd, *s, "loocv_rms");
  sel.criterion = optString(rd, *s, "criterion");
  sel.rule = optString(rd, *s, "rule");
  sel.threshold = optNumber(rd, *s, "threshold");
  sel.note = optString(rd, *s, "note");
  if (auto f = s->find("folds"); f != s->end()) {
    if (!f->is_number_integer() || f->get<long long>() < 0 || f->get<long long>() > 1000000)
      rd.fail("'selection.folds' must be a small non-negative integer");
    sel.folds = int(f->get<long long>());
  }
  if (auto f = s->find("fold_seed"); f != s->end()) {
    if (!f->is_number_unsigned()) rd.fail("'selection.fold_seed' must be a non-negative integer");
    sel.foldSeed = f->get<std::uint64_t>();
  }
  if (auto f = s->find("fell_back"); f != s->end()) {
    if (!f->is_boolean()) rd.fail("'selection.fell_back' must be true or false");
    sel.fellBack = f->get<bool>();
  }
  if (auto cand = s->find("candidates"); cand != s->end() && cand->is_array()) {
    if (cand->size() > 64) rd.fail("'selection.candidates' has too many entries");
    for (const auto& e : *cand) sel.candidates.push_back(readCandidate(rd, e));
  }
  if (auto f = s->find("chosen"); f != s->end()) {
    if (!f->is_number_integer() || f->get<long long>() < -1 ||
        f->get<long long>() >= static_cast<long long>(sel.candidates.size()))
      rd.fail("'selection.chosen' must index 'selection.candidates' (or be -1)");
    sel.chosen = long(f->get<long long>());
  }
}

void readDiagnosticsAndProvenance(const Reader& rd, const json& j, Calibration& c) {
  if (auto d = j.find("diagnostics"); d != j.end() && d->is_object()) {
    c.diagnostics.maxNodeResidual = optNumber(rd, *d, "max_node_residual");
    c.diagnostics.rmsNodeResidual = optNumber(rd, *d, "rms_node_residual");
    c.diagnostics.rcond = optNumber(rd, *d, "rcond");
  }
  if (auto p = j.find("provenance"); p != j.end() && p->is_object()) {
    c.provenance.sourceFile = optString(rd, *p, "source_file");
    c.provenance.sourceSha256 = optString(rd, *p, "source_sha256");
    c.provenance.created = optString(rd, *p, "created");
    c.provenance.toolVersion = optString(rd, *p, "tool_version");
  }
}

Eigen::Quaterniond readUnitQuaternion(const Reader& rd, const json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 4) rd.fail("'" + what + "' must be an array of 4 numbers");
  double q[4];
  for (size_t k = 0; k < 4; ++k) q[k] = rd.number(v[k], what);
  Eigen::Quaterniond out(q[0], q[1], q[2], q[3]);
  if (std::abs(out.norm() - 1.0) > 1e-6) rd.fail("'" + what + "' is not a unit quaternion");
  return out;
}

// The orientation model, when the snapshot had orientations (null otherwise).
void readOrientation(const Reader& rd, const json& j, std::size_t n, Calibration& c) {
  auto o = j.find("orientation");
  if (o == j.end() || o->is_null()) return;
  if (!o->is_object()) rd.fail("'orientation' must be an object or null");
  OrientationModel om;
  om.reference = readUnitQuaternion(rd, rd.member(*o, "reference", "orientation."), "orientation.reference");
  om.coefficients = rd.vectorList(rd.member(*o, "coefficients", "orientation."), "orientation.coefficients", n);
  const json& rp = rd.member(*o, "polynomial_coefficients", "orientation.");
  if (!rp.is_array() || rp.size() != 4) rd.fail("'orientation.polynomial_coefficients' must be 4 arrays of 3 numbers");
  for (size_t r = 0; r < 4; ++r)
    om.polyCoefficients.row(long(r)) = rd.vector3(rp[r], "orientation.polynomial_coefficients").transpose();
  const json& nv = rd.member(*o, "node_values", "orientation.");
  if (!nv.is_array() || nv.size() != n) rd.fail("'orientation.node_values' must have node_count entries");
  for (size_t i = 0; i < n; ++i) c.nodeRotations.push_back(readUnitQuaternion(rd, nv[i], "orientation.node_values"));
  c.model.orientation = std::move(om);
}

void readModelForm(const Reader& rd, const json& j, Model& m) {
  // The form: a simple model (none, rigid, affine) holds its transform in the tail of the
  // displacement alone; anything else in it was not written by fieldcal.
  if (auto f = j.find("model_form"); f != j.end()) {
    auto form = parseModelForm(rd.string(*f, "model_form"));
    if (!form) rd.fail("'model_form' must be " + namesList(kModelFormNames, ", ", " or "));
    m.form = *form;
  }
  if (m.form != ModelForm::Interpolant) {
    const std::string name = modelFormName(m.form);
    for (const auto& a : m.coefficients)
      if (!a.isZero(0)) rd.fail("a '" + name + "' model must have zero kernel coefficients");
    if (m.orientation) rd.fail("a '" + name + "' model carries no orientation model");
    if (m.target != Target::Displacement) rd.fail("a '" + name + "' model must have target displacement");
    if (m.form == ModelForm::None && !m.polyCoefficients.isZero(0))
      rd.fail("a 'none' model must have a zero polynomial");
    if (m.form == ModelForm::Rigid) {
      const Eigen::Matrix3d R = m.polyCoefficients.bottomRows<3>().transpose() + Eigen::Matrix3d::Identity();
      if (!((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-9) ||
          !(R.determinant() > 0))
        rd.fail("a 'rigid' model's linear part is not a rotation");
    }
  }
}

Eigen::Matrix<double, 4, 3> readTail(const Reader& rd, const json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 4) rd.fail("'" + what + "' must be 4 arrays of 3 numbers");
  Eigen::Matrix<double, 4, 3> out;
  for (size_t r = 0; r < 4; ++r) out.row(long(r)) = rd.vector3(v[r], what).transpose();
  return out;
}

// The local model's grid: origin, cell, overlap and dims (bounded: at most kMaxLocalBoxes).
LocalModel readLocalGrid(const Reader& rd, const json& o) {
  LocalModel l;
  l.origin = rd.vector3(rd.member(o, "origin", "local."), "local.origin");
  l.cell = rd.vector3(rd.member(o, "cell", "local."), "local.cell");
  if (!(l.cell.minCoeff() > 0)) rd.fail("'local.cell' must be positive");
  l.overlap = rd.number(rd.member(o, "overlap", "local."), "local.overlap");
  if (!(l.overlap > 0 && l.overlap < 0.5)) rd.fail("'local.overlap' must be between 0 and 0.5");
  const json& dims = rd.member(o, "dims", "local.");
  if (!dims.is_array() || dims.size() != 3) rd.fail("'local.dims' must be 3 integers");
  std::size_t boxCount = 1;
  for (size_t a = 0; a < 3; ++a) {
    if (!dims[a].is_number_integer() || dims[a].get<long long>() < 1 || dims[a].get<long long>() > 1000)
      rd.fail("'local.dims' must be integers from 1 to 1000");
    l.dims[a] = int(dims[a].get<long long>());
    boxCount *= std::size_t(l.dims[a]);
  }
  if (boxCount > kMaxLocalBoxes) rd.fail("'local.dims' give more than " + std::to_string(kMaxLocalBoxes) + " boxes");
  l.boxes.resize(boxCount);
  return l;
}

// Box (i, j, k) of the grid: its bounds (the grid cell widened by the overlap), its
// ascending node indices (`memberships` counts them over all boxes, bounded by
// kMaxLocalMembershipsPerNode per node), coefficients, tails and node values.
void readLocalBox(const Reader& rd, const json& e, const std::string& where, const Model& m, LocalModel& l, int i,
                  int j, int k, std::size_t n, std::size_t& memberships) {
  if (!e.is_object()) rd.fail("'" + where + "' must be an object");
  LocalBox& box = l.boxes[localBoxIndex(l, i, j, k)];
  box.lower = rd.vector3(rd.member(e, "lower", where + "."), where + ".lower");
  box.upper = rd.vector3(rd.member(e, "upper", where + "."), where + ".upper");
  const Eigen::Vector3d ijk(i, j, k);
  const Eigen::Vector3d lower = l.origin + ((ijk.array() - l.overlap) * l.cell.array()).matrix();
  const Eigen::Vector3d upper = l.origin + ((ijk.array() + 1.0 + l.overlap) * l.cell.array()).matrix();
  const double slack = 1e-9 * l.cell.maxCoeff();
  if (!((box.lower - lower).cwiseAbs().maxCoeff() <= slack) || !((box.upper - upper).cwiseAbs().maxCoeff() <= slack))
    rd.fail("'" + where + "' bounds are not its grid cell widened by the overlap");
  const json& nodes = rd.member(e, "nodes", where + ".");
  if (!nodes.is_array() || nodes.size() < 2 || nodes.size() > n)
    rd.fail("'" + where + ".nodes' must list 2 to node_count node indices");
  memberships += nodes.size();
  if (memberships > kMaxLocalMembershipsPerNode * n) rd.fail("'local.boxes' list too many nodes in all");
  for (const auto& v : nodes) {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() >= n)
      rd.fail("'" + where + ".nodes' has an entry that is not a node index");
    const auto idx = std::uint32_t(v.get<std::uint64_t>());
    if (!box.nodes.empty() && idx <= box.nodes.back()) rd.fail("'" + where + ".nodes' must be ascending");
    box.nodes.push_back(idx);
  }
  const std::size_t nb = box.nodes.size();
  box.coefficients = rd.vectorList(rd.member(e, "coefficients", where + "."), where + ".coefficients", nb);
  box.polyCoefficients = readTail(rd, rd.member(e, "polynomial_coefficients", where + "."), where + ".polynomial_coefficients");
  box.nodeValues = rd.vectorList(rd.member(e, "node_values", where + "."), where + ".node_values", nb);
  for (long r = polyTermCount(m.poly); r < 4; ++r)
    if (!box.polyCoefficients.row(r).isZero(0))
      rd.fail("'" + where + ".polynomial_coefficients' has non-zero terms beyond the declared degree");
  if (m.orientation) {
    box.rotationCoefficients = rd.vectorList(rd.member(e, "orientation_coefficients", where + "."),
                                             where + ".orientation_coefficients", nb);
    box.rotationPolyCoefficients = readTail(rd, rd.member(e, "orientation_polynomial_coefficients", where + "."),
                                            where + ".orientation_polynomial_coefficients");
    box.rotationNodeValues = rd.vectorList(rd.member(e, "orientation_node_values", where + "."),
                                           where + ".orientation_node_values", nb);
  }
}

// The global parts of a local model hold nothing: the boxes do.
void checkLocalGlobalPartsEmpty(const Reader& rd, const Model& m) {
  if (m.form != ModelForm::Interpolant) rd.fail("a local model must have model_form interpolant");
  for (const auto& a : m.coefficients)
    if (!a.isZero(0)) rd.fail("a local model must have zero global kernel coefficients");
  if (!m.polyCoefficients.isZero(0)) rd.fail("a local model must have a zero global polynomial");
  if (m.orientation) {
    for (const auto& a : m.orientation->coefficients)
      if (!a.isZero(0)) rd.fail("a local model must have zero global orientation coefficients");
    if (!m.orientation->polyCoefficients.isZero(0)) rd.fail("a local model must have a zero global orientation polynomial");
  }
}

// Every node inside a box's support must be one of its centres (so the blend interpolates).
void checkNodesAreTheirBoxesCentres(const Reader& rd, const Model& m, const LocalModel& l, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = m.centers[i];
    int cellOf[3];
    for (int a = 0; a < 3; ++a)  // clamped before the cast: a centre far off the grid is no UB
      cellOf[a] = int(std::clamp(std::floor((p[a] - l.origin[a]) / l.cell[a]), -2.0, double(l.dims[size_t(a)]) + 1));
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ci = cellOf[0] + di, cj = cellOf[1] + dj, ck = cellOf[2] + dk;
          if (ci < 0 || cj < 0 || ck < 0 || ci >= l.dims[0] || cj >= l.dims[1] || ck >= l.dims[2]) continue;
          const std::size_t b = localBoxIndex(l, ci, cj, ck);
          const LocalBox& box = l.boxes[b];
          if (!((p.array() >= box.lower.array()).all() && (p.array() <= box.upper.array()).all())) continue;
          if (!std::binary_search(box.nodes.begin(), box.nodes.end(), std::uint32_t(i)))
            rd.fail("node " + std::to_string(i + 1) + " lies in box " + std::to_string(b) +
                    " but is not one of its centres: the blend would not reproduce it");
        }
  }
}

// The "local" section (a partition-of-unity model, version 2 files): the grid, and each
// box's bounds, nodes, coefficients, tails and node values. Checks the layout the
// evaluation relies on: the boxes are the grid's cells widened by the overlap, and every
// node inside a box's support is one of its centres (so the blend interpolates).
void readLocal(const Reader& rd, const json& j, int version, std::size_t n, Calibration& c) {
  Model& m = c.model;
  auto it = j.find("local");
  const bool present = it != j.end() && !it->is_null();
  if (version == kCalibrationVersion) {
    if (present) rd.fail("a 'local' section needs calibration version " + std::to_string(kLocalCalibrationVersion));
    return;
  }
  if (!present)
    rd.fail("unsupported calibration version " + std::to_string(kLocalCalibrationVersion) +
            " without a 'local' section (version " + std::to_string(kLocalCalibrationVersion) +
            " holds a local model)");
  const json& o = *it;
  if (!o.is_object()) rd.fail("'local' must be an object");
  if (rd.string(rd.member(o, "method", "local."), "local.method") != "partition-of-unity")
    rd.fail("'local.method' must be \"partition-of-unity\"");
  LocalModel l = readLocalGrid(rd, o);
  const json& boxes = rd.member(o, "boxes", "local.");
  if (!boxes.is_array() || boxes.size() != l.boxes.size())
    rd.fail("'local.boxes' must have dims[0] * dims[1] * dims[2] entries");
  std::size_t memberships = 0;
  for (int k = 0; k < l.dims[2]; ++k)
    for (int jj = 0; jj < l.dims[1]; ++jj)
      for (int i = 0; i < l.dims[0]; ++i) {
        const std::size_t b = localBoxIndex(l, i, jj, k);
        readLocalBox(rd, boxes[b], "local.boxes[" + std::to_string(b) + "]", m, l, i, jj, k, n, memberships);
      }
  checkLocalGlobalPartsEmpty(rd, m);
  checkNodesAreTheirBoxesCentres(rd, m, l, n);
  m.local = std::move(l);
}

void readSpec(const Reader& rd, const json& j, const std::string& source, Calibration& c) {
  const Model& m = c.model;
  // The specification, checked after the mapping so that an altered model is reported as
  // such; then it must describe that model.
  if (auto sp = j.find("model_spec"); sp != j.end() && !sp->is_null()) {
    c.spec = detail::modelSpecFromJson(*sp, source);
    const ModelSpec& s = c.spec;
    const bool same = s.form.value == m.form && s.kernel.value == m.kernel && s.target.value == m.target &&
                      s.tail.value == m.poly && (!m.kernel.usesR2() || s.r2.value == m.r2) &&
                      (m.form != ModelForm::Interpolant || s.smoothing.value == m.smoothing);
    if (!same) rd.fail("'model_spec' does not describe the model stored in the file");
  } else {
    // Files written before the specification was recorded: the model's parts, with no
    // record of who set them.
    auto method = parseR2Method(c.selection.method);
    c.spec = specOfModel(m, method ? *method : R2Method::Fixed);
  }
}

}  // namespace

Calibration parseCalibration(std::string_view text, const std::string& source) {
  Reader rd(source);
  const json j = detail::parseDocument(text, source);
  const int version = readFormat(rd, j);
  Calibration c;
  readModelParts(rd, j, c);
  const std::size_t n = readNodes(rd, j, c);
  readSelection(rd, j, c.selection);
  readDiagnosticsAndProvenance(rd, j, c);
  readOrientation(rd, j, n, c);
  readModelForm(rd, j, c.model);
  readLocal(rd, j, version, n, c);
  detail::checkScales(rd, c, n);
  if (c.model.local) detail::verifyLocalBoxes(rd, c);
  detail::verifyNodeValues(rd, c, n);
  detail::checkNodeSpacing(rd, c);
  readSpec(rd, j, source, c);
  return c;
}

Calibration readCalibrationFile(const std::string& path) {
  return parseCalibration(readFileBytes(path, kMaxCalibrationBytes), path);
}

}  // namespace fieldcal
