#include "fieldcal/import/text_util.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/runtime/reading_checks.h"

namespace fieldcal::import {

std::vector<TextLine> splitLines(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::vector<TextLine> out;
  long number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.push_back({++number, line});
    pos = end + 1;
  }
  return out;
}

std::vector<Token> splitBlanks(std::string_view line) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    out.push_back({line.substr(start, i - start), long(start) + 1});
  }
  return out;
}

std::string_view trimBlanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\n'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
}

bool isBlank(std::string_view s) { return trimBlanks(s).empty(); }

std::string lowerCase(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string baseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

double numberAt(std::string_view text, const std::string& source, long line, long column,
                const std::string& what) {
  double v = 0;
  if (parseDouble(text, v)) return v;
  const std::string low = lowerCase(text);
  if (low.find("nan") != std::string::npos || low.find("inf") != std::string::npos)
    throw InputError(source, line, column, what + ": non-finite number '" + std::string(text) + "'");
  throw InputError(source, line, column,
                   what + ": expected a finite number, got '" + std::string(text) + "'");
}

namespace {
void checkCoincident(const Snapshot& s, bool measured) {
  if (auto dup = findCoincidentNodes(s, measured))
    throw InputError(s.source, dup->later->line, 0,
                     std::string("duplicate ") + (measured ? "reading" : "true point") + ": equals that of line " +
                         std::to_string(dup->earlier->line) +
                         (measured ? " (the interpolation system would be singular)"
                                   : " (a table lists each true point once)"));
}
}  // namespace

void checkImportedSnapshot(const Snapshot& s) {
  if (s.nodes.empty()) throw InputError(s.source, 0, 0, "no nodes in the table");
  if (s.hasLattice()) {
    std::map<std::array<int, 3>, long> seen;
    for (const auto& n : s.nodes) {
      auto [it, fresh] = seen.emplace(*n.ijk, n.line);
      if (!fresh)
        throw InputError(s.source, n.line, 0,
                         "duplicate lattice index (" + std::to_string((*n.ijk)[0]) + "," +
                             std::to_string((*n.ijk)[1]) + "," + std::to_string((*n.ijk)[2]) +
                             ") also on line " + std::to_string(it->second));
    }
  }
  // As the snapshot reader: a coordinate beyond any tracker's range is no measurement.
  const double bound = maxReadingCoordinate(s.unit);
  for (const auto& n : s.nodes)
    for (const auto* p : {&n.measPos, &n.truePos})
      for (int k = 0; k < 3; ++k)
        if (!(std::abs((*p)[k]) <= bound))
          throw InputError(s.source, n.line, 0,
                           std::string(p == &n.measPos ? "reading" : "true point") + " coordinate " +
                               formatDouble((*p)[k]) + " is beyond any tracker's range (|coordinate| over 1e6 m, " +
                               formatDouble(bound) + " " + unitName(s.unit) + ")");
  checkCoincident(s, true);
  checkCoincident(s, false);
}

}  // namespace fieldcal::import
