// A small, strict command-line parser for the subcommands: long options with values
// (--opt VALUE or --opt=VALUE), flags, and positionals. Unknown options are errors.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace fieldcal::cli {

// Thrown for a usage mistake; main() prints it with the subcommand's usage hint, exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;      // without dashes, e.g. "r2"
  bool takesValue;       // false: a flag
  std::string shortName; // e.g. "o" for -o; may be empty
};

class Args {
 public:
  // Parses argv[first..argc). "-" alone is a positional (stdin/stdout).
  Args(int argc, char** argv, int first, const std::vector<OptionSpec>& specs);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  bool flag(const std::string& name) const { return has(name); }
  std::optional<std::string> value(const std::string& name) const;
  std::string valueOr(const std::string& name, const std::string& fallback) const;
  // Parses a finite number, or throws UsageError naming the option.
  std::optional<double> number(const std::string& name) const;
  std::optional<long> integer(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool wantsHelp() const { return help_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
  bool help_ = false;
};

}  // namespace fieldcal::cli
