// Exception types of the correction core. Every error a user can cause carries enough
// context to be fixed without reading code: the file, the line and column, and what was wrong.
#pragma once

#include <stdexcept>
#include <string>

#include "fieldcal/fieldcal_export.h"

namespace fieldcal {

// Base class of every error the core throws on purpose.
class FIELDCAL_EXPORT Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input data: a file (or stream) that cannot be used. what() is formatted like a
// compiler diagnostic, "file:line:column: reason", with line/column omitted when 0.
class FIELDCAL_EXPORT InputError : public Error {
 public:
  InputError(std::string file, long line, long column, std::string reason);
  const std::string& file() const noexcept { return file_; }
  long line() const noexcept { return line_; }
  long column() const noexcept { return column_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  long line_;
  long column_;
  std::string reason_;
};

// A fit that cannot produce a trustworthy mapping (singular system, duplicate nodes,
// too few nodes for the polynomial tail, invalid options).
class FIELDCAL_EXPORT FitError : public Error {
 public:
  using Error::Error;
};

}  // namespace fieldcal
