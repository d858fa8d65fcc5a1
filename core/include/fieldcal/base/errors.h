/// \file
/// Exception types of the correction core. Every error a user can cause carries enough
/// context to be fixed without reading code: the file, the line and column, and what was wrong.
#pragma once

#include <stdexcept>
#include <string>

#include "fieldcal/fieldcal_export.h"

namespace fieldcal {

/// Base class of every error the core throws on purpose.
class FIELDCAL_EXPORT Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input data: a file (or stream) that cannot be used. what() is formatted like a
/// compiler diagnostic, "file:line:column: reason", with line/column omitted when 0.
class FIELDCAL_EXPORT InputError : public Error {
 public:
  /// \param file   the file (or "-" for a stream) the problem is in
  /// \param line   1-based line, or 0 when the problem is not at one place
  /// \param column 1-based column, or 0
  /// \param reason what was wrong, in words a user can act on
  InputError(std::string file, long line, long column, std::string reason);
  /// The file the problem is in.
  const std::string& file() const noexcept { return file_; }
  /// 1-based line, 0 if none.
  long line() const noexcept { return line_; }
  /// 1-based column, 0 if none.
  long column() const noexcept { return column_; }
  /// What was wrong, without the location.
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  long line_;
  long column_;
  std::string reason_;
};

/// A fit that cannot produce a trustworthy mapping (singular system, duplicate nodes,
/// too few nodes for the polynomial tail, invalid options).
class FIELDCAL_EXPORT FitError : public Error {
 public:
  using Error::Error;
};

}  // namespace fieldcal
