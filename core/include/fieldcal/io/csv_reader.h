// In-tree (not installed): the one CSV dialect of fieldcal, read one line at a time.
// The snapshot and tracks readers (through parseCsvTable) and `fieldcal-cli correct`
// (which streams and keeps constant memory) both read with it, so they accept and refuse
// the same inputs with the same "file:line:column: reason" messages (docs/FORMATS.md).
//
// The dialect: lines end in '\n' (a '\r' before it is dropped), a UTF-8 BOM may open the
// first line; blank lines are skipped; a line whose first non-blank character is '#' is a
// comment ("# key: value" gives a key); the first other line is the header (names are
// trimmed and lower-cased, none empty, none twice: a repeated name, in any case, is
// refused naming both columns); every later line is a row with as many fields as the
// header; no line is longer than kCsvMaxLineBytes. Fields are separated by commas and trimmed of blanks and
// tabs. A field whose first non-blank character is '"' is quoted: it runs to the next
// lone '"' ('""' inside is one quote), and what follows the closing quote up to the comma
// is ignored. A '"' anywhere else is an ordinary character (so `12" ruler` is one field).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/base/units.h"

namespace fieldcal {

// The longest line accepted, without its '\n' (docs/FORMATS.md: lines over 1 MiB are
// refused), from a file (parseCsvTable) as from a stream (`fieldcal-cli correct`).
constexpr std::size_t kCsvMaxLineBytes = std::size_t(1) << 20;
// "line of N bytes is longer than the limit of 1048576 bytes".
std::string csvLineTooLongText(std::size_t bytes, std::size_t limit = kCsvMaxLineBytes);
// What a line holding a NUL byte is called.
constexpr const char* kCsvNulByteText = "binary data (NUL byte): not a CSV text file";

// One field of a line, as byte offsets into the line (no copy).
struct CsvSpan {
  std::size_t begin = 0, end = 0;          // the raw bytes between the separators
  std::size_t textBegin = 0, textEnd = 0;  // the value: trimmed, inside the quotes
  bool escaped = false;                    // the value holds '""' pairs (see csvFieldValue)
  long column = 0;                         // 1-based column of the value (of its quote)
};

// Splits one line (without its line end) into fields. Returns false for an unterminated
// quoted field, with errorColumn at its opening quote. Allocates nothing once `out` has
// grown; safe to call from several threads.
bool splitCsvSpans(std::string_view line, std::vector<CsvSpan>& out, long& errorColumn);

// A field's value. It points into `line`, or into `scratch` when '""' had to be unescaped.
std::string_view csvFieldValue(std::string_view line, const CsvSpan& span, std::string& scratch);

// The names of a header line as the reader takes them (the fields' values, trimmed,
// lower-case; a leading UTF-8 BOM dropped); empty for an unterminated quoted field. For
// tools that look at a file's header to tell its kind before they read it (the app's
// file_peek).
std::vector<std::string> csvHeaderNames(std::string_view line);

// Why a field is not a finite number ("empty value in column 'x'", "non-finite value in
// column 'x': 'inf'", ...), or an empty string when parseDouble accepts it.
std::string csvNumberProblem(std::string_view value, const std::string& columnName);

// A mistake found in a line, for callers that collect them instead of throwing (rows
// checked on worker threads); InputError(source, line, column, what) reports it.
struct CsvProblem {
  long line = 0;
  long column = 0;
  std::string what;
};

struct CsvComment {
  long line = 0;
  std::string key;    // lower-case, for "# key: value" comments; empty otherwise
  std::string value;  // trimmed
  long valueColumn = 0;
};

// The unit a "# units: X" (or "# unit: X") comment declares; nullopt for any other
// comment; InputError at the value for a unit that is not mm, cm, m, in or ft.
std::optional<Unit> csvUnitsComment(const CsvComment& comment, const std::string& source);

// Reads a table line by line and keeps only the header and the current line, so memory
// does not grow with the input. Errors are InputError naming `source`.
class CsvReader {
 public:
  enum class Kind { Blank, Comment, Header, Row };

  explicit CsvReader(std::string source);

  // Takes the next line, without its '\n'. Comments and the header are parsed and checked
  // here (throws for an unterminated quote, an empty or repeated column name). A row is
  // only recognised: split it with splitRow, which may run on another thread.
  Kind next(std::string_view line);

  // The line just taken: its number (1-based), its text without the BOM and the '\r',
  // and whether a '\r' was dropped.
  long lineNumber() const { return line_; }
  std::string_view text() const { return text_; }
  bool hadCarriageReturn() const { return cr_; }
  // The comment just taken (when next() returned Comment).
  const CsvComment& comment() const { return comment_; }

  bool hasHeader() const { return headerLine_ > 0; }
  long headerLine() const { return headerLine_; }
  const std::vector<std::string>& header() const { return header_; }
  // Index of a header column, or -1.
  int findColumn(std::string_view name) const;
  // Index of a header column, or an InputError at the header line naming it.
  int requireColumn(const std::string& name) const;
  // The columns PREFIXw, PREFIXx, PREFIXy, PREFIXz: all four, none (nullopt), or an
  // InputError at the header line naming the one missing.
  std::optional<std::array<int, 4>> quaternionColumns(const std::string& prefix) const;

  // Splits a row's text and checks that it has one field per header column. Returns
  // false with `problem` set otherwise. Const, so rows may be split on several threads.
  bool splitRow(std::string_view text, long line, std::vector<CsvSpan>& spans,
                CsvProblem& problem) const;
  // The same, throwing InputError.
  void readRow(std::string_view text, long line, std::vector<CsvSpan>& spans) const;

  // Throws InputError when `data`, whose first byte opens line `firstLine`, holds a NUL
  // byte (binary data, not CSV text), at the line and column of the first one.
  void checkText(std::string_view data, long firstLine) const;

  // At the end of the input: throws InputError when there was no line or no header.
  void finish() const;

  const std::string& source() const { return source_; }

 private:
  void readHeader();

  std::string source_;
  long line_ = 0;
  std::string_view text_;
  bool cr_ = false;
  CsvComment comment_;
  long headerLine_ = 0;
  long lastContentLine_ = 0;
  std::vector<std::string> header_;
  std::vector<CsvSpan> spans_;
  std::string scratch_;
};

}  // namespace fieldcal
