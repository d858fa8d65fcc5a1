// Shared plumbing of the subcommands: error handling with the documented exit codes, and
// printing to stdout.
#pragma once

#include <cstdio>
#include <exception>
#include <string>

#include "command_line.h"
#include "fieldcal/base/errors.h"

namespace fieldcal::cli {

// Runs `body`, mapping exceptions to messages and exit codes: UsageError -> 2 (with the
// usage text), any other error -> 1. `name` prefixes messages ("fieldcal-cli fit").
// The command line's words for what would fix a fit (core says what is wrong, neutrally).
inline const char* remedyHint(FitRemedy remedy) {
  switch (remedy) {
    case FitRemedy::TailInPlane: return " (fit the linear tail in the plane: --poly plane)";
    case FitRemedy::TracksFile: return " (--tracks)";
    case FitRemedy::None: break;
  }
  return "";
}

template <class Body>
int guarded(const char* name, const char* usageText, Body&& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n\n%s", name, e.what(), usageText);
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory\n", name);
    return 1;
  } catch (const FitError& e) {
    std::fprintf(stderr, "%s: error: %s%s\n", name, e.what(), remedyHint(e.remedy()));
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace fieldcal::cli
