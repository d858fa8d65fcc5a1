#include "command_line.h"

#include <cstdio>

#include "fieldcal/base/io_util.h"

namespace fieldcal::cli {

namespace {
bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// CLI11's wording for the two mistakes the hand-written parser named differently.
std::string usageMessage(const CLI::ParseError& e) {
  std::string what = e.what();
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    // "--mu: 1 required TEXT missing"
    auto colon = what.find(':');
    if (colon != std::string::npos && endsWith(what, " missing"))
      return "option " + what.substr(0, colon) + " needs a value";
    // "json was given a disallowed flag override"
    const std::string override = " was given a disallowed flag override";
    if (endsWith(what, override)) return "option --" + what.substr(0, what.size() - override.size()) + " takes no value";
  }
  return what;
}
}  // namespace

CommandLine::CommandLine(const char* usage) : usage_(usage) {
  app_.set_help_flag();  // each command prints its own usage text
  app_.allow_extras();   // unknown options are reported below, in our words
  app_.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app_.add_flag("-h,--help", help_)->disable_flag_override();
}

void CommandLine::option(const std::string& names, OptionText& value) { app_.add_option(names, value); }

void CommandLine::flag(const std::string& names, bool& value) {
  app_.add_flag(names, value)->disable_flag_override();
}

void CommandLine::positionals(std::vector<std::string>& values) {
  app_.add_option("positionals", values);
}

void CommandLine::refuseAttachedValues(int argc, char** argv, int first) const {
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") return;
    if (a.size() < 2 || a[0] != '-') continue;
    const bool longName = a[1] == '-';
    if (longName ? a.find('=') == std::string::npos : a.size() == 2) {
      // An option whose value is the next word: skip the value (it may start with '-').
      const CLI::Option* o = app_.get_option_no_throw(a);
      if (o && o->get_type_size() != 0) ++i;
    } else if (!longName && app_.get_option_no_throw(a.substr(0, 2))) {
      throw UsageError("unknown option '" + a + "'");
    }
  }
}

bool CommandLine::parse(int argc, char** argv, int first) {
  refuseAttachedValues(argc, argv, first);
  // CLI11 takes argv[0] as the program's name: hand it the subcommand's.
  try {
    app_.parse(argc - first + 1, argv + first - 1);
  } catch (const CLI::ParseError& e) {
    throw UsageError(usageMessage(e));
  }
  bool afterSeparator = false;
  for (const std::string& a : app_.remaining()) {
    if (a == "--" && !afterSeparator) {
      afterSeparator = true;
      continue;
    }
    if (!a.empty() && a[0] == '-' && a != "-") throw UsageError("unknown option '" + a + "'");
    throw UsageError("unexpected argument '" + a + "'");
  }
  if (help_) {
    std::fputs(usage_, stdout);
    return false;
  }
  return true;
}

std::optional<double> numberOption(const std::string& name, const OptionText& value) {
  if (!value) return std::nullopt;
  double d = 0;
  if (!parseDouble(*value, d)) throw UsageError("--" + name + " needs a finite number, got '" + *value + "'");
  return d;
}

std::optional<long> integerOption(const std::string& name, const OptionText& value) {
  if (!value) return std::nullopt;
  long d = 0;
  if (!parseInt(*value, d)) throw UsageError("--" + name + " needs an integer, got '" + *value + "'");
  return d;
}

std::optional<Unit> unitOption(const std::string& name, const OptionText& value) {
  if (!value) return std::nullopt;
  const std::optional<Unit> u = parseUnit(*value);
  if (!u) throw UsageError("--" + name + " must be mm, cm, m, in or ft (got '" + *value + "')");
  return u;
}

}  // namespace fieldcal::cli
