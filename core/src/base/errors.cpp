#include "fieldcal/base/errors.h"

namespace fieldcal {
namespace {
std::string formatInputError(const std::string& file, long line, long column,
                             const std::string& reason) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s + ": " + reason;
}
}  // namespace

InputError::InputError(std::string file, long line, long column, std::string reason)
    : Error(formatInputError(file, line, column, reason)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      reason_(std::move(reason)) {}

}  // namespace fieldcal
