// The calibration loader's JSON guard: shape limits, duplicate keys, and a parse that
// leaves out the values of unknown keys, before any section is read.
#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fieldcal/base/errors.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/model/local_fit.h"
#include "io/calibration_reader.h"

namespace fieldcal::detail {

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

bool knownKey(const std::string& k) {
  for (const char* n : kKnownCalibrationKeys)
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

}  // namespace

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

}  // namespace fieldcal::detail
