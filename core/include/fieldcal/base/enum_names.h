// One table of names per enum, from which its printing, its parsing and the lists of names
// in messages and help text all come, so they cannot disagree (not installed).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace fieldcal {

// One row of an enum's table. The first row of a value gives its name; later rows of the
// same value are aliases, accepted by parseName and left out of namesList.
template <class E>
struct NameTable {
  E value;
  const char* name;
};

// The name of `value`: its first row, or `fallback` when no row has it (a value cast from
// an integer), by default the table's first name.
template <class E, std::size_t N>
constexpr const char* nameOf(const NameTable<E> (&table)[N], E value, const char* fallback = nullptr) {
  for (const NameTable<E>& row : table)
    if (row.value == value) return row.name;
  return fallback ? fallback : table[0].name;
}

// The value whose name or alias is exactly `text` (case-sensitive: callers that accept
// other spellings normalise first); nullopt for anything else.
template <class E, std::size_t N>
constexpr std::optional<E> parseName(const NameTable<E> (&table)[N], std::string_view text) {
  for (const NameTable<E>& row : table)
    if (text == row.name) return row.value;
  return std::nullopt;
}

// The names without aliases, in table order, joined by `separator`, the last two by
// `last` when given: namesList(t, "|") gives "a|b|c", namesList(t, ", ", " or ") gives
// "a, b or c".
template <class E, std::size_t N>
std::string namesList(const NameTable<E> (&table)[N], std::string_view separator, std::string_view last = {}) {
  auto alias = [&](std::size_t i) {
    for (std::size_t j = 0; j < i; ++j)
      if (table[j].value == table[i].value) return true;
    return false;
  };
  std::size_t count = 0;
  for (std::size_t i = 0; i < N; ++i) count += alias(i) ? 0 : 1;
  std::string out;
  std::size_t written = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (alias(i)) continue;
    if (written > 0) out += written + 1 == count && !last.empty() ? last : separator;
    out += table[i].name;
    ++written;
  }
  return out;
}

}  // namespace fieldcal
