// Small helpers shared by the importers: lines with their numbers, whitespace tokens,
// strict numbers with file:line:column messages, and the checks every imported snapshot
// passes before it is written.
#pragma once

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/io/snapshot.h"

namespace fieldcal::import {

struct TextLine {
  long number = 0;        // 1-based
  std::string_view text;  // without '\n' and a '\r' before it (and without a leading BOM)
};
// Splits text into lines. A UTF-8 byte-order mark at the start is dropped.
std::vector<TextLine> splitLines(std::string_view text);

struct Token {
  std::string_view text;
  long column = 0;  // 1-based
};
// Blank- or tab-separated tokens of a line.
std::vector<Token> splitBlanks(std::string_view line);

std::string_view trimBlanks(std::string_view s);
bool isBlank(std::string_view s);
std::string lowerCase(std::string_view s);
// The file name without directories (metadata never records local paths).
std::string baseName(const std::string& path);

// A finite double, or InputError(source, line, column, "<what>: expected a number, got
// 'x'" / "<what>: non-finite number 'inf'").
double numberAt(std::string_view text, const std::string& source, long line, long column,
                const std::string& what);

// The checks of docs/FORMATS.md on an imported snapshot, naming the source lines: at least
// one node, no two nodes with the same lattice index, the same measured point or the same
// true point (within 1e-9 of the extent).
void checkImportedSnapshot(const Snapshot& snapshot);

}  // namespace fieldcal::import
