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

/// What a user can do about a FitError. The core's message says what is wrong in neutral
/// words; each front end adds the remedy in its own (a command-line option, a control in
/// the desktop app), so that neither shows the other's.
enum class FitRemedy {
  None,         ///< nothing specific
  TailInPlane,  ///< fit the linear tail in the nodes' plane (fit --poly plane)
  TracksFile,   ///< give a tracks file (fit --tracks)
};

/// A fit that cannot produce a trustworthy mapping (singular system, duplicate nodes,
/// too few nodes for the polynomial tail, invalid options).
class FIELDCAL_EXPORT FitError : public Error {
 public:
  /// \param what   what is wrong
  /// \param remedy what would fix it, for the front end to name (FitRemedy)
  explicit FitError(const std::string& what, FitRemedy remedy = FitRemedy::None) : Error(what), remedy_(remedy) {}
  /// What would fix it.
  FitRemedy remedy() const noexcept { return remedy_; }

 private:
  FitRemedy remedy_;
};

/// A long computation (the automatic model choice) stopped because its caller asked it
/// to (a cancel flag, e.g. Ctrl-C or the desktop app's Cancel): nothing was produced. Not
/// a FitError, so that code which skips a candidate that cannot be fitted does not
/// swallow it.
class FIELDCAL_EXPORT FitCancelled : public Error {
 public:
  /// The message is "cancelled".
  FitCancelled() : Error("cancelled") {}
};

}  // namespace fieldcal
