// The CSV dialect (fieldcal/io/csv_reader.h) and the whole tables built with it (csv_table.h).
#include "io/csv_table.h"

#include "fieldcal/runtime/reading_checks.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/unit_names.h"

namespace fieldcal {
namespace {

std::string_view trim(std::string_view s, long* lead = nullptr) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  if (lead) *lead = long(b);
  return s.substr(b, e - b);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

int findIn(const std::vector<std::string>& header, std::string_view name) {
  auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : int(it - header.begin());
}

int requireColumnIn(const std::vector<std::string>& header, long headerLine, const std::string& name,
                    const std::string& source) {
  int c = findIn(header, name);
  if (c < 0) throw InputError(source, headerLine, 0, "missing required column '" + name + "'");
  return c;
}

std::optional<std::array<int, 4>> quaternionColumnsIn(const std::vector<std::string>& header,
                                                      long headerLine, const std::string& prefix,
                                                      const std::string& source) {
  static const char* parts[4] = {"w", "x", "y", "z"};
  std::array<int, 4> cols{};
  int found = 0;
  for (int k = 0; k < 4; ++k) {
    cols[size_t(k)] = findIn(header, prefix + parts[k]);
    if (cols[size_t(k)] >= 0) ++found;
  }
  if (found == 0) return std::nullopt;
  if (found != 4) {
    for (int k = 0; k < 4; ++k)
      if (cols[size_t(k)] < 0)
        throw InputError(source, headerLine, 0,
                         "missing column '" + prefix + parts[k] + "' (orientation needs " + prefix +
                             "w," + prefix + "x," + prefix + "y," + prefix + "z)");
  }
  return cols;
}

}  // namespace

bool splitCsvSpans(std::string_view line, std::vector<CsvSpan>& out, long& errorColumn) {
  out.clear();
  size_t i = 0;
  for (;;) {
    const size_t start = i;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    CsvSpan f;
    f.begin = start;
    if (i < line.size() && line[i] == '"') {
      f.column = long(i) + 1;
      f.textBegin = ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f.escaped = true;
            i += 2;
            continue;
          }
          f.textEnd = i++;
          closed = true;
          break;
        }
        ++i;
      }
      if (!closed) {
        errorColumn = f.column;
        return false;
      }
      while (i < line.size() && line[i] != ',') ++i;  // what follows the quote is ignored
    } else {
      size_t e = line.find(',', i);
      if (e == std::string_view::npos) e = line.size();
      long lead = 0;
      std::string_view t = trim(line.substr(start, e - start), &lead);
      f.textBegin = start + size_t(lead);
      f.textEnd = f.textBegin + t.size();
      f.column = long(f.textBegin) + 1;
      i = e;
    }
    f.end = i;
    out.push_back(f);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return true;
}

std::string_view csvFieldValue(std::string_view line, const CsvSpan& span, std::string& scratch) {
  std::string_view v = line.substr(span.textBegin, span.textEnd - span.textBegin);
  if (!span.escaped) return v;
  scratch.clear();
  for (size_t i = 0; i < v.size(); ++i) {
    scratch += v[i];
    if (v[i] == '"') ++i;  // '""' is one quote
  }
  return scratch;
}

std::vector<std::string> csvHeaderNames(std::string_view line) {
  if (line.size() >= 3 && std::memcmp(line.data(), "\xEF\xBB\xBF", 3) == 0) line.remove_prefix(3);
  std::vector<CsvSpan> spans;
  long errorColumn = 0;
  if (!splitCsvSpans(line, spans, errorColumn)) return {};
  std::vector<std::string> names;
  std::string scratch;
  for (const CsvSpan& span : spans) names.push_back(lower(csvFieldValue(line, span, scratch)));
  return names;
}

std::string csvNumberProblem(std::string_view value, const std::string& columnName) {
  double v = 0;
  if (parseDouble(value, v)) return {};
  if (value.empty()) return "empty value in column '" + columnName + "'";
  // Distinguish the common failures so the user knows what to fix.
  double raw = 0;
  const char* b = value.data();
  const char* e = b + value.size();
  if (*b == '+') ++b;
  auto res = std::from_chars(b, e, raw);
  std::string shown = value.size() > 40 ? std::string(value.substr(0, 40)) + "..." : std::string(value);
  if (res.ec == std::errc::result_out_of_range)
    return "number out of range in column '" + columnName + "': '" + shown + "'";
  if (res.ec == std::errc() && res.ptr == e && !std::isfinite(raw))
    return "non-finite value in column '" + columnName + "': '" + shown + "'";
  return "expected a number in column '" + columnName + "', got '" + shown + "'";
}

std::optional<Unit> csvUnitsComment(const CsvComment& c, const std::string& source) {
  if (c.key != "units" && c.key != "unit") return std::nullopt;
  auto u = parseUnit(c.value);
  if (!u)
    throw InputError(source, c.line, c.valueColumn,
                     "unknown units '" + c.value + "' (expected " + namesList(kUnitNames, ", ", " or ") + ")");
  return u;
}

std::string csvLineTooLongText(std::size_t bytes, std::size_t limit) {
  return "line of " + std::to_string(bytes) + " bytes is longer than the limit of " + std::to_string(limit) +
         " bytes";
}

CsvReader::CsvReader(std::string source) : source_(std::move(source)) {}

CsvReader::Kind CsvReader::next(std::string_view line) {
  ++line_;
  if (line_ == 1 && line.size() >= 3 && std::memcmp(line.data(), "\xEF\xBB\xBF", 3) == 0)
    line.remove_prefix(3);
  cr_ = !line.empty() && line.back() == '\r';
  if (cr_) line.remove_suffix(1);
  text_ = line;
  long lead = 0;
  std::string_view t = trim(line, &lead);
  if (t.empty()) return Kind::Blank;
  lastContentLine_ = line_;
  if (t[0] == '#') {
    comment_ = CsvComment{};
    comment_.line = line_;
    std::string_view body = t.substr(1);
    auto colon = body.find(':');
    if (colon != std::string_view::npos) {
      std::string_view key = trim(body.substr(0, colon));
      bool simpleKey = !key.empty() && std::all_of(key.begin(), key.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == ' ';
      });
      if (simpleKey) {
        comment_.key = lower(key);
        long vlead = 0;
        comment_.value = std::string(trim(body.substr(colon + 1), &vlead));
        comment_.valueColumn = lead + 1 + long(colon) + 1 + vlead + 1;
      }
    }
    if (comment_.key.empty()) comment_.value = std::string(trim(body));
    return Kind::Comment;
  }
  if (!hasHeader()) {
    readHeader();
    return Kind::Header;
  }
  return Kind::Row;
}

void CsvReader::readHeader() {
  long errCol = 0;
  if (!splitCsvSpans(text_, spans_, errCol))
    throw InputError(source_, line_, errCol, "unterminated quoted field");
  // Names are compared lower-cased (column names are case-insensitive), through a hash
  // map: linear in the number of columns (a header of 10^5 names is read at once).
  std::unordered_map<std::string, std::size_t> seen;
  seen.reserve(spans_.size());
  header_.reserve(spans_.size());
  for (std::size_t i = 0; i < spans_.size(); ++i) {
    const CsvSpan& sp = spans_[i];
    std::string_view raw = csvFieldValue(text_, sp, scratch_);
    std::string name = lower(raw);
    if (name.empty()) throw InputError(source_, line_, sp.column, "empty column name in header");
    auto [it, added] = seen.emplace(name, i);
    if (!added) {
      const CsvSpan& first = spans_[it->second];
      std::string firstRaw(csvFieldValue(text_, first, scratch_));
      std::string thisRaw(csvFieldValue(text_, sp, scratch_));
      throw InputError(source_, line_, sp.column,
                       "duplicate column '" + name + "' in header: column " + std::to_string(i + 1) + " '" +
                           thisRaw + "' (at byte " + std::to_string(sp.column) + ") repeats column " +
                           std::to_string(it->second + 1) + " '" + firstRaw + "' (at byte " +
                           std::to_string(first.column) + "); names are case-insensitive");
    }
    header_.push_back(std::move(name));
  }
  headerLine_ = line_;
}

int CsvReader::findColumn(std::string_view name) const { return findIn(header_, name); }

int CsvReader::requireColumn(const std::string& name) const {
  return requireColumnIn(header_, headerLine_, name, source_);
}

std::optional<std::array<int, 4>> CsvReader::quaternionColumns(const std::string& prefix) const {
  return quaternionColumnsIn(header_, headerLine_, prefix, source_);
}

bool CsvReader::splitRow(std::string_view text, long line, std::vector<CsvSpan>& spans,
                         CsvProblem& problem) const {
  long errCol = 0;
  if (!splitCsvSpans(text, spans, errCol)) {
    problem = {line, errCol, "unterminated quoted field"};
    return false;
  }
  if (spans.size() != header_.size()) {
    long col = spans.size() > header_.size() ? spans[header_.size()].column : long(text.size()) + 1;
    problem = {line, col,
               "expected " + std::to_string(header_.size()) + " fields, got " + std::to_string(spans.size())};
    return false;
  }
  return true;
}

void CsvReader::readRow(std::string_view text, long line, std::vector<CsvSpan>& spans) const {
  CsvProblem p;
  if (!splitRow(text, line, spans, p)) throw InputError(source_, p.line, p.column, p.what);
}

void CsvReader::checkText(std::string_view data, long firstLine) const {
  size_t pos = data.find('\0');
  if (pos == std::string_view::npos) return;
  long line = firstLine + long(std::count(data.begin(), data.begin() + long(pos), '\n'));
  size_t lineStart = pos == 0 ? std::string_view::npos : data.rfind('\n', pos - 1);
  long column = long(lineStart == std::string_view::npos ? pos : pos - lineStart - 1) + 1;
  throw InputError(source_, line, column, kCsvNulByteText);
}

void CsvReader::finish() const {
  if (lastContentLine_ == 0) throw InputError(source_, 0, 0, "file is empty (expected a header row)");
  if (!hasHeader()) throw InputError(source_, lastContentLine_, 0, "no header row (only comments)");
}

}  // namespace fieldcal

namespace fieldcal::detail {

bool splitCsvLine(std::string_view line, std::vector<CsvField>& out, long& errorColumn) {
  std::vector<CsvSpan> spans;
  out.clear();
  if (!splitCsvSpans(line, spans, errorColumn)) return false;
  std::string scratch;
  for (const CsvSpan& sp : spans) out.push_back({std::string(csvFieldValue(line, sp, scratch)), sp.column});
  return true;
}

int findColumn(const std::vector<std::string>& header, std::string_view name) {
  return findIn(header, name);
}

double fieldNumber(const CsvField& f, long line, const std::string& source,
                   const std::string& columnName) {
  double v = 0;
  if (parseDouble(f.text, v)) return v;
  throw InputError(source, line, f.column, csvNumberProblem(f.text, columnName));
}

CsvTable parseCsvTable(std::string_view text, const std::string& source, const std::vector<std::string>* keep) {
  CsvTable table;
  std::vector<bool> kept;  // per header column
  CsvReader reader(source);
  // The whole text first: a binary file is called binary, not its first odd line.
  reader.checkText(text, 1);
  std::vector<CsvSpan> spans;
  std::string scratch;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (line.size() > kCsvMaxLineBytes)
      throw InputError(source, reader.lineNumber() + 1, 0, csvLineTooLongText(line.size()));
    switch (reader.next(line)) {
      case CsvReader::Kind::Blank:
        break;
      case CsvReader::Kind::Comment:
        table.comments.push_back(reader.comment());
        break;
      case CsvReader::Kind::Header:
        table.headerLine = reader.headerLine();
        table.header = reader.header();
        for (const std::string& name : table.header)
          kept.push_back(!keep || std::find(keep->begin(), keep->end(), name) != keep->end());
        break;
      case CsvReader::Kind::Row: {
        reader.readRow(reader.text(), reader.lineNumber(), spans);
        CsvRow row{reader.lineNumber(), {}};
        row.fields.reserve(spans.size());
        for (std::size_t k = 0; k < spans.size(); ++k) {
          const CsvSpan& sp = spans[k];
          if (k < kept.size() && !kept[k])
            row.fields.push_back({std::string(), sp.column});
          else
            row.fields.push_back({std::string(csvFieldValue(reader.text(), sp, scratch)), sp.column});
        }
        table.rows.push_back(std::move(row));
        break;
      }
    }
  }
  reader.finish();
  if (table.rows.empty()) throw InputError(source, table.headerLine, 0, "header but no data rows");
  return table;
}

}  // namespace fieldcal::detail

namespace fieldcal::detail {

std::optional<std::array<int, 4>> quaternionColumns(const CsvTable& t, const std::string& prefix,
                                                    const std::string& source) {
  return quaternionColumnsIn(t.header, t.headerLine, prefix, source);
}

Eigen::Quaterniond readQuaternion(const CsvRow& row, const std::array<int, 4>& cols,
                                  const CsvTable& t, const std::string& source) {
  double v[4];
  for (size_t k = 0; k < 4; ++k)
    v[k] = fieldNumber(row.fields[size_t(cols[k])], row.line, source, t.header[size_t(cols[k])]);
  Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
  double n = q.norm();
  if (!(std::abs(n - 1.0) <= 1e-3))
    throw InputError(source, row.line, row.fields[size_t(cols[0])].column,
                     "quaternion is not a unit quaternion (norm " + formatDouble(n) + ")");
  q.normalize();
  return q;
}

Eigen::Vector3d readVector(const CsvRow& row, const std::array<int, 3>& cols, const CsvTable& t,
                           const std::string& source) {
  Eigen::Vector3d v;
  for (size_t k = 0; k < 3; ++k)
    v[long(k)] = fieldNumber(row.fields[size_t(cols[k])], row.line, source, t.header[size_t(cols[k])]);
  return v;
}

void checkCoordinate(double value, const CsvField& f, long line, const std::string& source,
                     const std::string& columnName, Unit unit) {
  const double bound = maxReadingCoordinate(unit);
  if (!(std::abs(value) <= bound))
    throw InputError(source, line, f.column,
                     "'" + columnName + "' " + f.text + " is beyond any tracker's range (|coordinate| over 1e6 m, " +
                         formatDouble(bound) + " " + unitName(unit) + ")");
}

Eigen::Vector3d readPosition(const CsvRow& row, const std::array<int, 3>& cols, const CsvTable& t,
                             const std::string& source, Unit unit) {
  const Eigen::Vector3d v = readVector(row, cols, t, source);
  for (size_t k = 0; k < 3; ++k)
    checkCoordinate(v[long(k)], row.fields[size_t(cols[k])], row.line, source, t.header[size_t(cols[k])], unit);
  return v;
}

int requireColumn(const CsvTable& t, const std::string& name, const std::string& source) {
  return requireColumnIn(t.header, t.headerLine, name, source);
}

Unit unitsFromComments(const CsvTable& t, const std::string& source) {
  Unit unit = Unit::Centimetre;
  for (const auto& c : t.comments)
    if (auto u = csvUnitsComment(c, source)) unit = *u;
  return unit;
}

void appendCsvField(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\n\r") == std::string_view::npos &&
      (field.empty() || (field.front() != ' ' && field.back() != ' '))) {
    out.append(field);
    return;
  }
  out += '"';
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace fieldcal::detail
