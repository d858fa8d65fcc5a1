// VR Juggler / Gadgeteer calibration table (the file of gadget::PositionCalibrationFilter,
// element type position_calibration_filter, property calibration_file):
//
//   <CalibrationTable>
//     <Offset X="1.0" Y="2.0" Z="0.5">1.02 1.97 0.55</Offset>   true point = attributes,
//     ...                                                        reading = the text
//     <Alpha X=".." Y=".." Z=".."/>   (later versions: the filter's own coefficients; ignored)
//   </CalibrationTable>
//
// Read with libexpat, which gives the line and column of every problem. A document type
// declaration is refused (and with it every entity declaration: no internal or external
// entities, so no "billion laughs" expansion and no file or network access).
#include <expat.h>

#include <optional>

#include "fieldcal/base/errors.h"
#include "fieldcal/import/import.h"
#include "fieldcal/import/text_util.h"

namespace fieldcal::import {

namespace {

struct Reader {
  XML_Parser parser = nullptr;
  std::string source;
  Snapshot snapshot;
  std::optional<InputError> error;
  int depth = 0;            // element depth (root = 1 inside it)
  bool inOffset = false;
  int skipDepth = 0;        // > 0 inside an Alpha element (its subtree is ignored)
  std::string text;         // character data of the current Offset
  SnapshotNode node;        // the Offset being read
  long offsetColumn = 0;
  std::size_t alphaCount = 0;
  std::size_t ignoredAttributes = 0;
  bool sawRoot = false;

  long line() const { return long(XML_GetCurrentLineNumber(parser)); }
  long column() const { return long(XML_GetCurrentColumnNumber(parser)) + 1; }

  void fail(long l, long c, std::string what) {
    if (!error) error.emplace(source, l, c, std::move(what));
    XML_StopParser(parser, XML_FALSE);
  }
};

void onStart(void* data, const XML_Char* name, const XML_Char** atts) {
  auto& r = *static_cast<Reader*>(data);
  if (r.error) return;
  const std::string tag(name);
  ++r.depth;
  if (r.skipDepth > 0) {
    ++r.skipDepth;
    return;
  }
  if (r.depth == 1) {
    if (tag != "CalibrationTable")
      return r.fail(r.line(), r.column(),
                    "root element is <" + tag + ">, not <CalibrationTable> (a VR Juggler calibration table)");
    r.sawRoot = true;
    return;
  }
  if (r.inOffset)
    return r.fail(r.line(), r.column(),
                  "<Offset> holds the reading as three numbers, not an element <" + tag + ">");
  if (r.depth == 2 && tag == "Alpha") {
    ++r.alphaCount;
    r.skipDepth = 1;
    return;
  }
  if (r.depth != 2 || tag != "Offset")
    return r.fail(r.line(), r.column(),
                  "unexpected element <" + tag + "> (a CalibrationTable holds Offset and Alpha elements)");
  r.inOffset = true;
  r.text.clear();
  r.node = SnapshotNode();
  r.node.line = r.line();
  r.offsetColumn = r.column();
  bool have[3] = {false, false, false};
  for (int a = 0; atts[a] != nullptr; a += 2) {
    const std::string key(atts[a]);
    const int axis = key == "X" ? 0 : key == "Y" ? 1 : key == "Z" ? 2 : -1;
    if (axis < 0) {
      ++r.ignoredAttributes;
      continue;
    }
    const std::string_view value = trimBlanks(atts[a + 1]);
    double v = 0;
    try {
      v = numberAt(value, r.source, r.node.line, r.offsetColumn, "Offset attribute " + key);
    } catch (const InputError& e) {
      return r.fail(e.line(), e.column(), e.reason());
    }
    r.node.truePos[axis] = v;
    have[axis] = true;
  }
  for (int axis = 0; axis < 3; ++axis)
    if (!have[axis])
      return r.fail(r.node.line, r.offsetColumn,
                    std::string("<Offset> has no ") + "XYZ"[axis] +
                        " attribute (the true point is X, Y, Z)");
}

void onEnd(void* data, const XML_Char*) {
  auto& r = *static_cast<Reader*>(data);
  if (r.error) return;
  --r.depth;
  if (r.skipDepth > 0) {
    --r.skipDepth;
    return;
  }
  if (!r.inOffset) return;
  r.inOffset = false;
  // The text may span lines; numbers are separated by any white space.
  std::vector<std::string_view> numbers;
  {
    std::size_t i = 0;
    const std::string& t = r.text;
    while (i < t.size()) {
      while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) ++i;
      if (i >= t.size()) break;
      const std::size_t s = i;
      while (i < t.size() && !(t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) ++i;
      numbers.push_back(std::string_view(t).substr(s, i - s));
    }
  }
  if (numbers.size() != 3)
    return r.fail(r.node.line, r.offsetColumn,
                  "<Offset> text must be the reading as three numbers 'x y z', got " +
                      std::to_string(numbers.size()));
  for (int axis = 0; axis < 3; ++axis) {
    try {
      r.node.measPos[axis] = numberAt(numbers[std::size_t(axis)], r.source, r.node.line,
                                      r.offsetColumn, std::string("Offset reading ") + "xyz"[axis]);
    } catch (const InputError& e) {
      return r.fail(e.line(), e.column(), e.reason());
    }
  }
  r.snapshot.nodes.push_back(r.node);
}

void onText(void* data, const XML_Char* s, int len) {
  auto& r = *static_cast<Reader*>(data);
  if (r.error || r.skipDepth > 0) return;
  const std::string_view chunk(s, std::size_t(len));
  if (r.inOffset) {
    if (r.text.size() + chunk.size() > 4096)
      return r.fail(r.node.line, r.offsetColumn, "<Offset> text is longer than 4096 bytes");
    r.text.append(chunk);
    return;
  }
  if (!isBlank(chunk))
    r.fail(r.line(), r.column(), "text outside an <Offset> element: '" +
                                     std::string(trimBlanks(chunk).substr(0, 40)) + "'");
}

void onDoctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) {
  auto& r = *static_cast<Reader*>(data);
  r.fail(r.line(), r.column(),
         "document type declarations (<!DOCTYPE>) are refused: a calibration table needs none, "
         "and their entities could expand without bound or read other files");
}

void onEntityDecl(void* data, const XML_Char*, int, const XML_Char*, int, const XML_Char*,
                  const XML_Char*, const XML_Char*, const XML_Char*) {
  auto& r = *static_cast<Reader*>(data);
  r.fail(r.line(), r.column(), "entity declarations are refused");
}

struct ParserHandle {
  XML_Parser p;
  ~ParserHandle() { XML_ParserFree(p); }
};

}  // namespace

Result importVrJuggler(std::string_view text, const std::string& source, const Options& options) {
  if (text.size() > std::size_t(INT32_MAX))
    throw InputError(source, 0, 0, "file is too large for the XML reader");
  Reader r;
  r.source = source;
  ParserHandle h{XML_ParserCreate(nullptr)};
  if (h.p == nullptr) throw std::bad_alloc();
  r.parser = h.p;
  XML_SetUserData(h.p, &r);
  XML_SetElementHandler(h.p, onStart, onEnd);
  XML_SetCharacterDataHandler(h.p, onText);
  XML_SetStartDoctypeDeclHandler(h.p, onDoctype);
  XML_SetEntityDeclHandler(h.p, onEntityDecl);
  XML_SetParamEntityParsing(h.p, XML_PARAM_ENTITY_PARSING_NEVER);
  const auto status = XML_Parse(h.p, text.data(), int(text.size()), XML_TRUE);
  if (r.error) throw *r.error;
  if (status != XML_STATUS_OK)
    throw InputError(source, long(XML_GetCurrentLineNumber(h.p)),
                     long(XML_GetCurrentColumnNumber(h.p)) + 1,
                     std::string("XML: ") + XML_ErrorString(XML_GetErrorCode(h.p)));
  if (!r.sawRoot) throw InputError(source, 0, 0, "no <CalibrationTable> element");
  if (r.snapshot.nodes.empty())
    throw InputError(source, 0, 0, "the <CalibrationTable> has no <Offset> elements");

  Result out;
  out.format = Format::VrJuggler;
  out.snapshot = std::move(r.snapshot);
  out.snapshot.source = source;
  if (options.units) {
    out.snapshot.unit = *options.units;
  } else {
    out.snapshot.unit = Unit::Metre;
    out.notes.push_back(
        "units: m (Gadgeteer's internal unit; a calibration table does not state its unit: "
        "--units declares another)");
  }
  if (r.alphaCount > 0)
    out.notes.push_back("ignored " + std::to_string(r.alphaCount) +
                        " <Alpha> elements (the runtime's own fit coefficients, not measurements)");
  if (r.ignoredAttributes > 0)
    out.notes.push_back("ignored " + std::to_string(r.ignoredAttributes) +
                        " Offset attributes other than X, Y, Z (as Gadgeteer does)");
  out.snapshot.metadata.emplace_back("imported_from", "vrjuggler " + baseName(source));
  checkImportedSnapshot(out.snapshot);
  return out;
}

}  // namespace fieldcal::import
