#include "args.h"

#include "fieldcal/base/io_util.h"

namespace fieldcal::cli {

Args::Args(int argc, char** argv, int first, const std::vector<OptionSpec>& specs) {
  auto find = [&](const std::string& name, bool isShort) -> const OptionSpec* {
    for (const auto& s : specs)
      if ((isShort ? s.shortName : s.name) == name) return &s;
    return nullptr;
  };
  bool onlyPositionals = false;
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (onlyPositionals || a == "-" || a.empty() || a[0] != '-') {
      positionals_.push_back(a);
      continue;
    }
    if (a == "--") {
      onlyPositionals = true;
      continue;
    }
    if (a == "-h" || a == "--help") {
      help_ = true;
      continue;
    }
    bool isShort = a.size() >= 2 && a[1] != '-';
    std::string name = isShort ? a.substr(1) : a.substr(2);
    std::optional<std::string> inlineValue;
    if (!isShort) {
      auto eq = name.find('=');
      if (eq != std::string::npos) {
        inlineValue = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
    }
    const OptionSpec* spec = find(name, isShort);
    if (!spec) throw UsageError("unknown option '" + a + "'");
    if (!spec->takesValue) {
      if (inlineValue) throw UsageError("option --" + spec->name + " takes no value");
      values_[spec->name] = "";
      continue;
    }
    if (inlineValue) {
      values_[spec->name] = *inlineValue;
    } else {
      if (i + 1 >= argc) throw UsageError("option " + a + " needs a value");
      values_[spec->name] = argv[++i];
    }
  }
}

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::valueOr(const std::string& name, const std::string& fallback) const {
  auto v = value(name);
  return v ? *v : fallback;
}

std::optional<double> Args::number(const std::string& name) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  double d = 0;
  if (!parseDouble(*v, d)) throw UsageError("--" + name + " needs a finite number, got '" + *v + "'");
  return d;
}

std::optional<long> Args::integer(const std::string& name) const {
  auto v = value(name);
  if (!v) return std::nullopt;
  long d = 0;
  if (!parseInt(*v, d)) throw UsageError("--" + name + " needs an integer, got '" + *v + "'");
  return d;
}

}  // namespace fieldcal::cli
