#include "io/csv_table.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal::detail {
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

}  // namespace

bool splitCsvLine(std::string_view line, std::vector<CsvField>& out, long& errorColumn) {
  out.clear();
  size_t i = 0;
  for (;;) {
    size_t start = i;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    CsvField f;
    if (i < line.size() && line[i] == '"') {
      f.column = long(i) + 1;
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f.text += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        f.text += line[i++];
      }
      if (!closed) {
        errorColumn = f.column;
        return false;
      }
      while (i < line.size() && line[i] != ',') ++i;  // blanks after the quote
    } else {
      size_t e = line.find(',', i);
      if (e == std::string_view::npos) e = line.size();
      long lead = 0;
      std::string_view t = trim(line.substr(start, e - start), &lead);
      f.text = std::string(t);
      f.column = long(start) + lead + 1;
      i = e;
    }
    out.push_back(std::move(f));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return true;
}

int findColumn(const std::vector<std::string>& header, std::string_view name) {
  auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : int(it - header.begin());
}

double fieldNumber(const CsvField& f, long line, const std::string& source,
                   const std::string& columnName) {
  double v = 0;
  if (parseDouble(f.text, v)) return v;
  std::string what;
  if (f.text.empty()) {
    what = "empty value in column '" + columnName + "'";
  } else {
    // Distinguish the common failures so the user knows what to fix.
    double raw = 0;
    const char* b = f.text.data();
    const char* e = b + f.text.size();
    if (*b == '+') ++b;
    auto res = std::from_chars(b, e, raw);
    std::string shown = f.text.size() > 40 ? f.text.substr(0, 40) + "..." : f.text;
    if (res.ec == std::errc::result_out_of_range)
      what = "number out of range in column '" + columnName + "': '" + shown + "'";
    else if (res.ec == std::errc() && res.ptr == e && !std::isfinite(raw))
      what = "non-finite value in column '" + columnName + "': '" + shown + "'";
    else
      what = "expected a number in column '" + columnName + "', got '" + shown + "'";
  }
  throw InputError(source, line, f.column, what);
}

CsvTable parseCsvTable(std::string_view text, const std::string& source) {
  CsvTable table;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);
  if (text.find('\0') != std::string_view::npos) {
    size_t pos = text.find('\0');
    long line = 1 + long(std::count(text.begin(), text.begin() + long(pos), '\n'));
    throw InputError(source, line, 0, "binary data (NUL byte): not a CSV text file");
  }
  long lineNo = 0;
  size_t pos = 0;
  std::vector<CsvField> fields;
  bool sawAnything = false;
  long lastContentLine = 0;
  while (pos <= text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++lineNo;
    bool last = nl >= text.size();
    pos = nl + 1;
    long lead = 0;
    std::string_view t = trim(line, &lead);
    if (t.empty()) {
      if (last) break;
      continue;
    }
    sawAnything = true;
    lastContentLine = lineNo;
    if (t[0] == '#') {
      CsvComment c;
      c.line = lineNo;
      std::string_view body = t.substr(1);
      auto colon = body.find(':');
      if (colon != std::string_view::npos) {
        std::string_view key = trim(body.substr(0, colon));
        bool simpleKey = !key.empty() && std::all_of(key.begin(), key.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == ' ';
        });
        if (simpleKey) {
          c.key = lower(key);
          long vlead = 0;
          std::string_view rest = body.substr(colon + 1);
          c.value = std::string(trim(rest, &vlead));
          c.valueColumn = lead + 1 + long(colon) + 1 + vlead + 1;
        }
      }
      if (c.key.empty()) c.value = std::string(trim(body));
      table.comments.push_back(std::move(c));
      if (last) break;
      continue;
    }
    long errCol = 0;
    if (!splitCsvLine(line, fields, errCol))
      throw InputError(source, lineNo, errCol, "unterminated quoted field");
    if (table.header.empty()) {
      table.headerLine = lineNo;
      for (auto& f : fields) {
        if (f.text.empty()) throw InputError(source, lineNo, f.column, "empty column name in header");
        std::string name = lower(f.text);
        if (findColumn(table.header, name) >= 0)
          throw InputError(source, lineNo, f.column, "duplicate column '" + name + "' in header");
        table.header.push_back(std::move(name));
      }
    } else {
      if (fields.size() != table.header.size()) {
        long col = fields.size() > table.header.size() ? fields[table.header.size()].column
                                                       : long(line.size()) + 1;
        throw InputError(source, lineNo, col,
                         "expected " + std::to_string(table.header.size()) + " fields, got " +
                             std::to_string(fields.size()));
      }
      table.rows.push_back(CsvRow{lineNo, fields});
    }
    if (last) break;
  }
  if (!sawAnything) throw InputError(source, 0, 0, "file is empty (expected a header row)");
  if (table.header.empty())
    throw InputError(source, lastContentLine, 0, "no header row (only comments)");
  if (table.rows.empty()) throw InputError(source, table.headerLine, 0, "header but no data rows");
  return table;
}

}  // namespace fieldcal::detail

namespace fieldcal::detail {

std::optional<std::array<int, 4>> quaternionColumns(const CsvTable& t, const std::string& prefix,
                                                    const std::string& source) {
  static const char* parts[4] = {"w", "x", "y", "z"};
  std::array<int, 4> cols{};
  int found = 0;
  for (int k = 0; k < 4; ++k) {
    cols[size_t(k)] = findColumn(t.header, prefix + parts[k]);
    if (cols[size_t(k)] >= 0) ++found;
  }
  if (found == 0) return std::nullopt;
  if (found != 4) {
    for (int k = 0; k < 4; ++k)
      if (cols[size_t(k)] < 0)
        throw InputError(source, t.headerLine, 0,
                         "missing column '" + prefix + parts[k] + "' (orientation needs " + prefix +
                             "w," + prefix + "x," + prefix + "y," + prefix + "z)");
  }
  return cols;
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

int requireColumn(const CsvTable& t, const std::string& name, const std::string& source) {
  int c = findColumn(t.header, name);
  if (c < 0) throw InputError(source, t.headerLine, 0, "missing required column '" + name + "'");
  return c;
}

Unit unitsFromComments(const CsvTable& t, const std::string& source) {
  Unit unit = Unit::Centimetre;
  for (const auto& c : t.comments) {
    if (c.key != "units" && c.key != "unit") continue;
    auto u = parseUnit(c.value);
    if (!u)
      throw InputError(source, c.line, c.valueColumn,
                       "unknown units '" + c.value + "' (expected mm, cm, m, in or ft)");
    unit = *u;
  }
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
