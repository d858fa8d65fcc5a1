// Internal: whole CSV tables for the snapshot and tracks readers, read with the one CSV
// dialect of fieldcal/io/csv_reader.h (which `fieldcal-cli correct` streams with).
#pragma once

#include <string>
#include <string_view>
#include <array>
#include <vector>

#include "fieldcal/base/units.h"
#include "fieldcal/io/csv_reader.h"

namespace fieldcal::detail {

struct CsvField {
  std::string text;
  long column = 0;  // 1-based character column of the field's start
};

struct CsvRow {
  long line = 0;
  std::vector<CsvField> fields;
};

using ::fieldcal::CsvComment;

struct CsvTable {
  long headerLine = 0;
  std::vector<std::string> header;  // trimmed, lower-case
  std::vector<CsvRow> rows;
  std::vector<CsvComment> comments;
};

// Parses a whole table with CsvReader; throws InputError for binary data, unterminated
// quotes, rows with the wrong number of fields, an empty file or a table without data rows.
// With `keep`, only the columns it names (lower-case) keep their text; every other field is
// checked and counted like the rest but stored empty, so a file padded with unknown
// columns costs its own size, not twice it.
CsvTable parseCsvTable(std::string_view text, const std::string& source,
                       const std::vector<std::string>* keep = nullptr);

// Splits one line (without its line end) into fields. Returns false for an unterminated
// quote, setting errorColumn.
bool splitCsvLine(std::string_view line, std::vector<CsvField>& out, long& errorColumn);

// Index of a header column, or -1.
int findColumn(const std::vector<std::string>& header, std::string_view name);

// Parses a finite number from a field; throws InputError naming the field otherwise.
double fieldNumber(const CsvField& f, long line, const std::string& source,
                   const std::string& columnName);

}  // namespace fieldcal::detail

#include <Eigen/Geometry>
#include <optional>

namespace fieldcal::detail {

// Column indices of a quaternion group ("meas_q" -> meas_qw, meas_qx, meas_qy, meas_qz):
// all four present, none present (nullopt), or an InputError at the header line.
std::optional<std::array<int, 4>> quaternionColumns(const CsvTable& t, const std::string& prefix,
                                                    const std::string& source);
// Reads a unit quaternion; its norm must be within 1e-3 of 1 (it is then normalised).
Eigen::Quaterniond readQuaternion(const CsvRow& row, const std::array<int, 4>& cols,
                                  const CsvTable& t, const std::string& source);
// Reads three numeric columns.
Eigen::Vector3d readVector(const CsvRow& row, const std::array<int, 3>& cols, const CsvTable& t,
                           const std::string& source);
// Reads three numeric columns of a position in `unit`: a coordinate beyond any tracker's
// range (|c| over 10^6 m, reading_checks.h) is refused at its field. Such a value is no
// measurement, and would set the scale of every later tolerance (next to a node at 1e200,
// nodes 36 cm apart "coincide").
Eigen::Vector3d readPosition(const CsvRow& row, const std::array<int, 3>& cols, const CsvTable& t,
                             const std::string& source, Unit unit);
// The same bound for one coordinate already read from field `f` of column `columnName`.
void checkCoordinate(double value, const CsvField& f, long line, const std::string& source,
                     const std::string& columnName, Unit unit);
// Required column index, or an InputError naming the missing column at the header line.
int requireColumn(const CsvTable& t, const std::string& name, const std::string& source);
// Units from a "# units: X" comment (default cm); InputError for an unknown unit.
Unit unitsFromComments(const CsvTable& t, const std::string& source);
// Appends a CSV field, quoting it if needed.
void appendCsvField(std::string& out, std::string_view field);

}  // namespace fieldcal::detail
