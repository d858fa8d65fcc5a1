// Shared plumbing of the subcommands: error handling with the documented exit codes, and
// printing to stdout.
#pragma once

#include <cerrno>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <unistd.h>

#include "command_line.h"
#include "fieldcal/base/errors.h"

namespace fieldcal::cli {

// The command line's words for what would fix a fit (core says what is wrong, neutrally).
inline const char* remedyHint(FitRemedy remedy) {
  switch (remedy) {
    case FitRemedy::TailInPlane: return " (fit the linear tail in the plane: --poly plane)";
    case FitRemedy::TracksFile: return " (--tracks)";
    case FitRemedy::None: break;
  }
  return "";
}

// Standard output, written through its descriptor (streaming commands) or through stdio
// (printf): every write is checked. main.cpp's finishStdout() flushes and closes stdout
// after the command returns and turns any error into exit status 1 with "write error on
// standard output: <reason>" -- except EPIPE (the reader has gone, as with `| head -1`),
// which is quiet. Commands that leave SIGPIPE at its default die of it then (status 141,
// as Unix filters do); `correct` ignores SIGPIPE, stops reading and exits 0.

// The errno of the first failed writeStdout(), 0 while none has failed.
inline int& stdoutErrno() {
  static int e = 0;
  return e;
}

// Writes all of `data` to descriptor 1; false (errno kept in stdoutErrno()) on failure.
inline bool writeStdout(std::string_view data) {
  if (stdoutErrno()) return false;
  while (!data.empty()) {
    ssize_t put = ::write(STDOUT_FILENO, data.data(), data.size());
    if (put < 0) {
      if (errno == EINTR) continue;
      stdoutErrno() = errno ? errno : EIO;
      return false;
    }
    data.remove_prefix(std::size_t(put));
  }
  return true;
}

// Runs `body`, mapping exceptions to messages and exit codes: UsageError -> 2 (with the
// usage text), any other error -> 1. `name` prefixes messages ("fieldcal-cli fit").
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
