// How every subcommand reads its command line. CLI11 parses it (long options with values
// as --opt VALUE or --opt=VALUE, -o VALUE, flags, positionals, "--" before positionals
// that start with '-'); this layer keeps what users saw before CLI11: the command's own
// usage text for -h/--help, "unknown option '--x'" for an option the command does not
// have (and for -oVALUE: a short option's value is the next word), the last of a repeated
// option wins, and values are read as text and converted by
// the helpers below, so a bad value is named with the option ("--mu needs a finite
// number, got 'x'").
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "fieldcal/base/units.h"

namespace fieldcal::cli {

// Thrown for a usage mistake; guarded() (cli_common.h) prints it with the subcommand's
// usage text and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An option's value as given, or nullopt when the option is absent.
using OptionText = std::optional<std::string>;

class CommandLine {
 public:
  // `usage` is printed on stdout for -h/--help.
  explicit CommandLine(const char* usage);

  // --names VALUE (names as CLI11 spells them: "-o,--output", "--mu").
  void option(const std::string& names, OptionText& value);
  // A flag without a value.
  void flag(const std::string& names, bool& value);
  // Every positional argument, in order.
  void positionals(std::vector<std::string>& values);

  // Parses argv[first..argc). Throws UsageError for an unknown option, a missing value
  // or an unexpected argument. Returns false when -h/--help was given (the usage text has
  // been printed): the command then exits 0.
  bool parse(int argc, char** argv, int first);

  // Whether an option was given (by any of its names).
  bool given(const std::string& name) const { return app_.count(name) > 0; }

 private:
  // CLI11 would also take a short option's value from the same word (-ofile, and -o=file
  // as "=file"); the commands never did: such a word is an unknown option, as before.
  void refuseAttachedValues(int argc, char** argv, int first) const;

  CLI::App app_;
  const char* usage_;
  bool help_ = false;
};

// The value as a finite number, or UsageError "--name needs a finite number, got 'v'".
std::optional<double> numberOption(const std::string& name, const OptionText& value);
// The value as an integer, or UsageError "--name needs an integer, got 'v'".
std::optional<long> integerOption(const std::string& name, const OptionText& value);
// The value as a length unit (core's parseUnit: mm, cm, m, in, ft), or UsageError
// "--name must be mm, cm, m, in or ft (got 'v')" (the --units of bake, import and serve).
std::optional<Unit> unitOption(const std::string& name, const OptionText& value);

}  // namespace fieldcal::cli
