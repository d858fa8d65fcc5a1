// Which peer format a file is, from its content alone (the extension is not trusted), and
// how an input file is read: regular files only, size-capped, text only.
#include <algorithm>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/import/import.h"
#include "fieldcal/import/text_util.h"

namespace fieldcal::import {

const char* formatName(Format format) { return nameOf(kFormatNames, format, "?"); }
std::optional<Format> parseFormat(std::string_view text) { return parseName(kFormatNames, text); }

std::optional<Format> detectFormat(std::string_view text) {
  for (const TextLine& line : splitLines(text)) {
    const std::string_view t = trimBlanks(line.text);
    if (t.empty()) continue;
    if (t.front() == '<') return Format::VrJuggler;  // XML: the parser checks the root
    if (t.rfind("# Markups fiducial file version", 0) == 0) return Format::Fcsv;
    if (t.front() == '%') continue;  // a calib.asc comment
    if (t.front() == '#') {
      // Slicer writes the version line first; a '#' comment before it is still fcsv only
      // when the version line follows, so keep looking.
      continue;
    }
    const auto tokens = splitBlanks(t);
    const std::string first = lowerCase(tokens.front().text);
    if (first == "dim" || first == "min" || first == "max") return Format::Covise;
    return std::nullopt;  // the first statement is none of them
  }
  return std::nullopt;
}

std::string detectionHint() {
  return "not a table this build imports: looked for an XML document (root <CalibrationTable>: "
         "vrjuggler), a first statement DIM, MIN or MAX after '%' comments (COVISE calib.asc: "
         "covise) and a '# Markups fiducial file version = ' line (3D Slicer markups: fcsv); "
         "name the format with --format if the file is one of these";
}

std::string readImportFile(const std::string& path) {
  // The same reader as snapshots and calibrations: regular files only (a FIFO or device is
  // refused before any byte is read), size-capped before and while reading.
  std::string out = readFileBytes(path, kMaxImportBytes);
  if (out.empty()) throw InputError(path, 0, 0, "file is empty");
  const auto nul = out.find('\0');
  if (nul != std::string::npos) {
    const long line = 1 + long(std::count(out.begin(), out.begin() + long(nul), '\n'));
    throw InputError(path, line, 0, "binary data (NUL byte): not a text table");
  }
  return out;
}

}  // namespace fieldcal::import
