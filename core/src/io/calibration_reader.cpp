// Reading a calibration file: the JSON is checked for shape before it is parsed, each
// section is read by its own function, and the mapping must then reproduce the node
// values recorded at fit time (docs/FORMATS.md "Calibration file").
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
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/model/local_fit.h"
#include "io/local_calibration.h"
#include "model/model_spec_json.h"

namespace fieldcal {

using nlohmann::json;

namespace {

// Shape of a JSON text, found without recursion and before parsing, so a hostile file
// cannot exhaust the stack or memory: the deepest nesting of arrays/objects, the number of
// values (an upper bound: separators and openings), and the longest string or number.
struct JsonShape {
  int depth = 0;
  std::size_t values = 0;
  std::size_t longestToken = 0;
};
JsonShape jsonShape(std::string_view text) {
  JsonShape shape;
  int depth = 0;
  std::size_t token = 0;
  bool inString = false, escape = false;
  for (char c : text) {
    if (inString) {
      ++token;
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') inString = false;
      if (!inString) shape.longestToken = std::max(shape.longestToken, token);
      continue;
    }
    if (c == '"') {
      inString = true;
      token = 0;
      continue;
    }
    if (c == '[' || c == '{') {
      shape.depth = std::max(shape.depth, ++depth);
      ++shape.values;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',') {
      ++shape.values;
    }
    // Anything else outside a string is part of a number or literal (or whitespace, or
    // junk the parser will refuse): count its run length.
    bool bare = !(c == '[' || c == '{' || c == ']' || c == '}' || c == ',' || c == ':' ||
                  c == ' ' || c == '\n' || c == '\r' || c == '\t');
    token = bare ? token + 1 : 0;
    if (bare) shape.longestToken = std::max(shape.longestToken, token);
  }
  if (inString) shape.longestToken = std::max(shape.longestToken, token);
  return shape;
}
// A calibration holds up to five lists of node_count small arrays (centres, coefficients,
// node values, and with orientation its coefficients and node quaternions: 21 values a
// node) plus a few dozen scalars; this bound leaves room and keeps the parsed tree small.
// A local model adds, per box membership of a node, an index and up to four triples (17
// values); memberships are bounded by kMaxLocalMemberships (local_fit.h: the fit refuses
// a layout with more).
constexpr std::size_t kMaxLocalMemberships = kMaxLocalMembershipsPerNode * kMaxCalibrationNodes;
constexpr std::size_t kMaxJsonValues = 32 * kMaxCalibrationNodes + 18 * kMaxLocalMemberships + 65536;
constexpr std::size_t kMaxJsonToken = 64 * 1024;

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}
  [[noreturn]] void fail(const std::string& what) const { throw InputError(source_, 0, 0, what); }

  const json& member(const json& obj, const char* key, const std::string& where = "") const {
    auto it = obj.find(key);
    if (it == obj.end()) fail("missing key '" + where + key + "'");
    return *it;
  }
  double number(const json& v, const std::string& what) const {
    if (!v.is_number()) fail("'" + what + "' must be a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail("'" + what + "' is not finite");
    return d;
  }
  std::string string(const json& v, const std::string& what) const {
    if (!v.is_string()) fail("'" + what + "' must be a string");
    return v.get<std::string>();
  }
  Eigen::Vector3d vector3(const json& v, const std::string& what) const {
    if (!v.is_array() || v.size() != 3) fail("'" + what + "' must be an array of 3 numbers");
    Eigen::Vector3d out;
    for (size_t k = 0; k < 3; ++k) {
      if (!v[k].is_number()) fail("'" + what + "' has a value that is not a number");
      out[long(k)] = v[k].get<double>();
      if (!std::isfinite(out[long(k)])) fail("'" + what + "' has a non-finite value");
    }
    return out;
  }
  std::vector<Eigen::Vector3d> vectorList(const json& v, const std::string& what,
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

// Line and column (1-based) of byte `off` of `text`.
std::pair<long, long> lineColumn(std::string_view text, std::size_t off) {
  long line = 1, col = 1;
  for (std::size_t i = 0; i < off && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// The key whose raw text (between the quotes) is `raw`, with escapes decoded (so "\u0075nits"
// is "units"); a malformed escape is left as written (the parser refuses it later).
std::string decodedKey(std::string_view raw) {
  if (raw.find('\\') == std::string_view::npos) return std::string(raw);
  try {
    return json::parse("\"" + std::string(raw) + "\"").get<std::string>();
  } catch (const json::exception&) {
    return std::string(raw);
  }
}

// Refuses a key that occurs twice in one object, anywhere in the document (nlohmann keeps the
// last, so `"units": "cm", "units": "in"` would silently read inches). One pass without
// recursion, after the shape checks: each open object keeps a hash and the offset of its keys
// (16 bytes a key, at most kMaxJsonValues keys), sorted and compared when it closes.
void refuseDuplicateKeys(std::string_view text, const std::string& source) {
  struct Key {
    std::uint64_t hash;
    std::uint32_t offset;  // of the key's opening quote (files are below 4 GiB)
    std::uint32_t length;  // raw length between the quotes
  };
  struct Frame {
    bool object;
    bool expectKey;
    std::vector<Key> keys;
  };
  std::vector<Frame> stack;
  auto raw = [&](const Key& k) { return text.substr(k.offset + 1, k.length); };
  auto hashOf = [](const std::string& s) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
    return h;
  };
  auto closeObject = [&](Frame& f) {
    std::sort(f.keys.begin(), f.keys.end(), [](const Key& a, const Key& b) {
      return a.hash != b.hash ? a.hash < b.hash : a.offset < b.offset;
    });
    const Key* worst = nullptr;  // the duplicate met first in the file
    const Key* first = nullptr;
    for (std::size_t i = 0; i < f.keys.size(); ++i)
      for (std::size_t k = i + 1; k < f.keys.size() && f.keys[k].hash == f.keys[i].hash; ++k)
        if (decodedKey(raw(f.keys[k])) == decodedKey(raw(f.keys[i])) && (!worst || f.keys[k].offset < worst->offset)) {
          worst = &f.keys[k];
          first = &f.keys[i];
        }
    if (!worst) return;
    auto [line, col] = lineColumn(text, worst->offset);
    auto [fline, fcol] = lineColumn(text, first->offset);
    throw InputError(source, line, col,
                     "duplicate key '" + decodedKey(raw(*worst)) + "' (first at line " + std::to_string(fline) +
                         ", column " + std::to_string(fcol) + "): a JSON object must not repeat a key");
  };
  bool inString = false, escape = false, isKey = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') {
        inString = false;
        if (isKey) {
          Key k{0, std::uint32_t(start), std::uint32_t(i - start - 1)};
          k.hash = hashOf(decodedKey(raw(k)));
          stack.back().keys.push_back(k);
          stack.back().expectKey = false;
        }
      }
      continue;
    }
    switch (c) {
      case '"':
        inString = true;
        start = i;
        isKey = !stack.empty() && stack.back().object && stack.back().expectKey;
        break;
      case '{': stack.push_back({true, true, {}}); break;
      case '[': stack.push_back({false, false, {}}); break;
      case '}':
      case ']':
        if (stack.empty()) return;  // unbalanced: the parser reports it
        if (stack.back().object) closeObject(stack.back());
        stack.pop_back();
        break;
      case ',':
        if (!stack.empty() && stack.back().object) stack.back().expectKey = true;
        break;
      default: break;
    }
  }
  for (auto& f : stack)
    if (f.object) closeObject(f);  // truncated: still report a duplicate before the parser's error
}

// Every key any part of the loader reads (this file, readLocal, modelSpecFromJson). The
// document is built without the values of other keys, which nothing reads: a file padded
// with unknown keys costs its size and no more (docs/FORMATS.md: unknown keys are ignored).
bool knownKey(const std::string& k) {
  static const char* const names[] = {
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
  for (const char* n : names)
    if (k == n) return true;
  return false;
}

// Builds the document from nlohmann's SAX events, leaving out the value of every unknown key.
class PrunedDom {
 public:
  json root;
  std::size_t errorByte = 0;
  std::string error;
  int errorId = 0;

  bool null() { return scalar(json(nullptr)); }
  bool boolean(bool v) { return scalar(json(v)); }
  bool number_integer(json::number_integer_t v) { return scalar(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return scalar(json(v)); }
  bool number_float(json::number_float_t v, const std::string&) { return scalar(json(v)); }
  bool string(std::string& v) { return scalar(json(std::move(v))); }
  bool binary(json::binary_t&) { return scalar(json(nullptr)); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    if (skip_ > 0) return true;
    if (knownKey(k)) key_ = std::move(k);
    else skipNext_ = true;
    return true;
  }
  bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& e) {
    errorByte = byte;
    error = e.what();
    errorId = e.id;
    return false;
  }

 private:
  json* place(json&& v) {
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    json& slot = top[key_];
    slot = std::move(v);
    return &slot;
  }
  bool scalar(json&& v) {
    if (skip_ > 0) return true;
    if (skipNext_) {
      skipNext_ = false;
      return true;
    }
    place(std::move(v));
    return true;
  }
  bool open(json&& v) {
    if (skip_ > 0 || skipNext_) {
      skipNext_ = false;
      ++skip_;
      return true;
    }
    stack_.push_back(place(std::move(v)));
    return true;
  }
  bool close() {
    if (skip_ > 0) --skip_;
    else stack_.pop_back();
    return true;
  }
  std::vector<json*> stack_;
  std::string key_;
  int skip_ = 0;
  bool skipNext_ = false;
};

// The JSON document of `text`, refused before parsing when its shape exceeds the limits or
// an object repeats a key, with nlohmann's byte offsets turned into line and column.
json parseDocument(std::string_view text, const std::string& source) {
  Reader rd(source);
  if (text.size() > kMaxCalibrationBytes) rd.fail("file is larger than the calibration size limit");
  if (text.find('\0') != std::string_view::npos) rd.fail("binary data: not a calibration file");
  JsonShape shape = jsonShape(text);
  if (shape.depth > kMaxJsonDepth)
    rd.fail("JSON nesting deeper than " + std::to_string(kMaxJsonDepth) + ": not a calibration file");
  if (shape.values > kMaxJsonValues)
    rd.fail("more than " + std::to_string(kMaxJsonValues) + " JSON values (the limit for " +
            std::to_string(kMaxCalibrationNodes) + " nodes): not a calibration file");
  if (shape.longestToken > kMaxJsonToken)
    rd.fail("a JSON string or number longer than " + std::to_string(kMaxJsonToken) +
            " bytes: not a calibration file");
  refuseDuplicateKeys(text, source);
  PrunedDom dom;
  if (json::sax_parse(text.begin(), text.end(), &dom)) return std::move(dom.root);
  std::string msg = dom.error;
  if (dom.errorId >= 100 && dom.errorId < 200) {  // parse_error: a position in the text
    // nlohmann reports the byte count read; the offending byte is the last of them.
    auto [line, col] = lineColumn(text, dom.errorByte == 0 ? 0 : dom.errorByte - 1);
    auto colon = msg.rfind(": ");
    throw InputError(source, line, col,
                     "invalid JSON" + (colon == std::string::npos ? std::string() : msg.substr(colon)));
  }
  // A number beyond double range (1e999) is reported as out_of_range, not parse_error.
  auto close = msg.find("] ");
  throw InputError(source, 0, 0,
                   "invalid JSON: " + (close == std::string::npos ? msg : msg.substr(close + 2)) +
                       " (numbers must be finite doubles)");
}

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
  if (!degree) rd.fail("'polynomial.degree' must be none, constant or linear");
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
    if (!form) rd.fail("'model_form' must be interpolant, none, rigid or affine");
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

std::string vecText(const Eigen::Vector3d& v) {
  return "[" + formatDouble(v.x()) + ", " + formatDouble(v.y()) + ", " + formatDouble(v.z()) + "]";
}

// The quartile q (0..1) of `v` (linear interpolation; v is reordered).
double quantile(std::vector<double>& v, double q) {
  const double pos = q * double(v.size() - 1);
  const std::size_t lo = std::size_t(std::floor(pos));
  std::nth_element(v.begin(), v.begin() + long(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + long(lo) + 1, v.end());
  return a + (pos - double(lo)) * (b - a);
}

// Before the node check: the figures its tolerance is made of, and what the mapping can
// reach, come from quantities the file cannot inflate (issue 16), or the file is refused:
//  - the scale is the centres' own box and the node values' spread (never the stated
//    `bounds`, which must be the centres' box up to rounding; the stated
//    `mean_node_spacing` is checked likewise, after the mapping: checkNodeSpacing);
//  - a centre may not lie far beyond the rest: the box is at most 1000 times the diagonal
//    of the centres' interquartile box, so one moved centre cannot widen the scale;
//  - a node value may not move its node by more than 1000 times the box (no tracker's
//    distortion is larger than the site);
//  - R^2 is at most 1e6 times the box's squared diagonal: the fit's R^2 search ends at
//    100 h^2 (h, the node spacing, is below the diagonal), and a fixed R^2 beyond that makes
//    the multiquadric matrix numerically constant (rcond below the fit's 1e-17 refusal);
//  - the sum of |c_i| phi over the box, the largest any correction inside it can add, is
//    finite and at most 1e17 N times the scale: the fit refuses rcond below 1e-17, so
//    |c| <= 1e17 |node values| / |matrix| and each |c_i| phi(d) <= 1e17 times the scale.
// nodeVerificationTolerance then caps the rounding allowed at 1e-6 of that scale.
void checkScales(const Reader& rd, const Calibration& c, std::size_t n) {
  const Model& m = c.model;
  Eigen::Vector3d lo = m.centers.front(), hi = lo;
  for (const auto& p : m.centers) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double diagonal = (hi - lo).norm();
  if (!std::isfinite(diagonal)) rd.fail("'centers' span more than a double can hold: the file is corrupt");
  const double extent = std::max(1.0, diagonal);
  Eigen::Vector3d iqr;
  std::vector<double> axis(n);
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < n; ++i) axis[i] = m.centers[i][a];
    iqr[a] = quantile(axis, 0.75) - quantile(axis, 0.25);
  }
  if (diagonal > 1000.0 * std::max(iqr.norm(), 1e-3))
    rd.fail("'centers' span " + formatDouble(diagonal) + " " + unitName(c.unit) + " but their middle half only " +
            formatDouble(iqr.norm()) + ": a centre lies far from all others (the file was altered)");
  const double slack = 1e-9 * extent;
  if (!((c.boundsMin - lo).cwiseAbs().maxCoeff() <= slack) || !((c.boundsMax - hi).cwiseAbs().maxCoeff() <= slack))
    rd.fail("'bounds' (min " + vecText(c.boundsMin) + ", max " + vecText(c.boundsMax) +
            ") are not the box of the centres (min " + vecText(lo) + ", max " + vecText(hi) +
            "): the file was altered");
  Eigen::Vector3d vlo = c.nodeValues.front(), vhi = vlo;
  for (std::size_t i = 0; i < n; ++i) {
    const double moved = (c.nodeValues[i] - m.centers[i]).norm();
    if (!(moved <= 1000.0 * extent))
      rd.fail("'node_values[" + std::to_string(i) + "]' moves its node by " + formatDouble(moved) + " " +
              unitName(c.unit) + ", more than 1000 times the centres' extent (" + formatDouble(extent) +
              "): not a correction of this site");
    vlo = vlo.cwiseMin(c.nodeValues[i]), vhi = vhi.cwiseMax(c.nodeValues[i]);
  }
  const double scale = std::max(extent, (vhi - vlo).norm());
  if (m.kernel.usesR2() && !(m.r2 <= 1e6 * extent * extent))
    rd.fail("'r2' " + formatDouble(m.r2) + " " + unitName(c.unit) + "^2 is beyond what a fit produces (at most 1e6 " +
            "times the centres' squared diagonal, " + formatDouble(1e6 * extent * extent) + "): the file was altered");
  const double cap = 1e17 * double(n) * scale;
  auto reach = [&](const std::vector<Eigen::Vector3d>& coefficients, const std::string& field) {
    const double phi = std::max(std::abs(m.kernel(0.0, m.r2)), std::abs(m.kernel(diagonal * diagonal, m.r2)));
    double sum = 0;
    for (const auto& a : coefficients) sum += a.cwiseAbs().maxCoeff() * phi;
    if (!(sum <= cap))
      rd.fail("'" + field + "' are beyond what a fit can produce (the sum of |coefficient| times the kernel over " +
              "the box is " + formatDouble(sum) + ", more than 1e17 node_count times the node values' scale " +
              formatDouble(scale) + "): the file was altered");
  };
  reach(m.coefficients, "coefficients");
  if (m.local)
    for (std::size_t b = 0; b < m.local->boxes.size(); ++b)
      reach(m.local->boxes[b].coefficients, "local.boxes[" + std::to_string(b) + "].coefficients");
}

// The recorded node spacing h is the centres' own, as the bounds are: recomputed, it must
// agree up to rounding. Checked after the mapping, so that an altered centre is reported
// as a mapping that does not reproduce its nodes.
void checkNodeSpacing(const Reader& rd, const Calibration& c) {
  const double h = meanNearestNeighbourDistance(c.model.centers);
  if (!(std::abs(c.meanNodeSpacing - h) <= 1e-9 * std::max(h, 1e-300)))
    rd.fail("'mean_node_spacing' " + formatDouble(c.meanNodeSpacing) + " is not the centres' mean nearest-neighbour " +
            "distance (" + formatDouble(h) + "): the file was altered");
}

void verifyNodeValues(const Reader& rd, const Calibration& c, std::size_t n) {
  const Model& m = c.model;
  // The mapping must reproduce the values recorded at fit time: this catches altered
  // coefficients, centres, R^2, kernel or tail, and a loader that would evaluate
  // differently from the fitter (a table read back with another convention would otherwise
  // correct silently wrong).
  Corrector corrector(m);
  double tol = nodeVerificationTolerance(c);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d got = corrector.correct(m.centers[i]);
    double err = (got - c.nodeValues[i]).norm();
    if (!(err <= tol))
      rd.fail("the mapping does not reproduce its node values (node " + std::to_string(i + 1) +
              " is off by " + formatDouble(err) + " " + unitName(c.unit) +
              "): coefficients, centres or R^2 were altered, or the file is corrupt");
  }
  if (m.orientation) {
    // Rotation vectors are O(1) rad; rounding of the direct sum stays far below 1e-8 rad.
    const double angleTol = 1e-8;
    for (std::size_t i = 0; i < n; ++i) {
      double err = angleBetween(m.evaluateRotation(m.centers[i]), c.nodeRotations[i]);
      if (!(err <= angleTol))
        rd.fail("the orientation mapping does not reproduce its node values (node " + std::to_string(i + 1) +
                " is off by " + formatDouble(err) + " rad): the file was altered or is corrupt");
    }
  }
}

Eigen::Matrix<double, 4, 3> readTail(const Reader& rd, const json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 4) rd.fail("'" + what + "' must be 4 arrays of 3 numbers");
  Eigen::Matrix<double, 4, 3> out;
  for (size_t r = 0; r < 4; ++r) out.row(long(r)) = rd.vector3(v[r], what).transpose();
  return out;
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
  const json& boxes = rd.member(o, "boxes", "local.");
  if (!boxes.is_array() || boxes.size() != boxCount)
    rd.fail("'local.boxes' must have dims[0] * dims[1] * dims[2] entries");
  std::size_t memberships = 0;
  l.boxes.resize(boxCount);
  for (int k = 0; k < l.dims[2]; ++k)
    for (int jj = 0; jj < l.dims[1]; ++jj)
      for (int i = 0; i < l.dims[0]; ++i) {
        const std::size_t b = localBoxIndex(l, i, jj, k);
        const std::string where = "local.boxes[" + std::to_string(b) + "]";
        const json& e = boxes[b];
        if (!e.is_object()) rd.fail("'" + where + "' must be an object");
        LocalBox& box = l.boxes[b];
        box.lower = rd.vector3(rd.member(e, "lower", where + "."), where + ".lower");
        box.upper = rd.vector3(rd.member(e, "upper", where + "."), where + ".upper");
        const Eigen::Vector3d ijk(i, jj, k);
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
  if (m.form != ModelForm::Interpolant) rd.fail("a local model must have model_form interpolant");
  for (const auto& a : m.coefficients)
    if (!a.isZero(0)) rd.fail("a local model must have zero global kernel coefficients");
  if (!m.polyCoefficients.isZero(0)) rd.fail("a local model must have a zero global polynomial");
  if (m.orientation) {
    for (const auto& a : m.orientation->coefficients)
      if (!a.isZero(0)) rd.fail("a local model must have zero global orientation coefficients");
    if (!m.orientation->polyCoefficients.isZero(0)) rd.fail("a local model must have a zero global orientation polynomial");
  }
  // Every node inside a box's support must be one of its centres.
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
  m.local = std::move(l);
}

// Each box's interpolant must reproduce its node values, as a global model's must.
void verifyLocalBoxes(const Reader& rd, const Calibration& c) {
  const Model& m = c.model;
  const double extent = detail::centresExtent(m);
  for (std::size_t b = 0; b < m.local->boxes.size(); ++b) {
    const LocalBox& box = m.local->boxes[b];
    const double tol = detail::localBoxTolerance(m, b, extent);
    for (std::size_t k = 0; k < box.nodes.size(); ++k) {
      const Eigen::Vector3d& p = m.centers[box.nodes[k]];
      const double err = (evaluateLocalBox(m, b, p) - box.nodeValues[k]).norm();
      if (!(err <= tol))
        rd.fail("box " + std::to_string(b) + " of the local model does not reproduce its node values (node " +
                std::to_string(box.nodes[k] + 1) + " is off by " + formatDouble(err) + " " + unitName(c.unit) +
                "): the file was altered or is corrupt");
      if (m.orientation) {
        const double e = (evaluateLocalBoxRotation(m, b, p) - box.rotationNodeValues[k]).norm();
        if (!(e <= 1e-8))
          rd.fail("box " + std::to_string(b) + " of the local model does not reproduce its orientation node values (node " +
                  std::to_string(box.nodes[k] + 1) + " is off by " + formatDouble(e) + " rad): the file was altered or is corrupt");
      }
    }
  }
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
  const json j = parseDocument(text, source);
  const int version = readFormat(rd, j);
  Calibration c;
  readModelParts(rd, j, c);
  const std::size_t n = readNodes(rd, j, c);
  readSelection(rd, j, c.selection);
  readDiagnosticsAndProvenance(rd, j, c);
  readOrientation(rd, j, n, c);
  readModelForm(rd, j, c.model);
  readLocal(rd, j, version, n, c);
  checkScales(rd, c, n);
  if (c.model.local) verifyLocalBoxes(rd, c);
  verifyNodeValues(rd, c, n);
  checkNodeSpacing(rd, c);
  readSpec(rd, j, source, c);
  return c;
}

Calibration readCalibrationFile(const std::string& path) {
  return parseCalibration(readFileBytes(path, kMaxCalibrationBytes), path);
}

}  // namespace fieldcal
