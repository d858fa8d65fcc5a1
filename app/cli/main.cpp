// fieldcal-cli: dispatches to the subcommands in cmd_*.cpp, which parse their options with
// CLI11 (command_line.h).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <unistd.h>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/memory_policy.h"
#include "fieldcal/io/calibration.h"

namespace {
struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Command kCommands[] = {
    {"fit", fieldcal::cli::cmdFit, "fit a snapshot and write a calibration file"},
    {"correct", fieldcal::cli::cmdCorrect, "correct readings (x,y,z columns) with a calibration"},
    {"evaluate", fieldcal::cli::cmdEvaluate, "the paper's straight-line accuracy, before and after"},
    {"compare", fieldcal::cli::cmdCompare, "repeatability statistics of two snapshots"},
    {"trustmap", fieldcal::cli::cmdTrustmap, "estimated error, hull and folds on a slice: where to trust it"},
    {"simulate", fieldcal::cli::cmdSimulate, "write a physically simulated site (snapshot + tracks)"},
    {"import", fieldcal::cli::cmdImport, "convert a peer's measured table (VR Juggler, COVISE, Slicer) to a snapshot"},
    {"bake", fieldcal::cli::cmdBake, "write the correction as a table for a runtime (COVISE, VR Juggler, .mha)"},
    {"serve", fieldcal::cli::cmdServe, "live correction proxy over OpenIGTLink (tracker server -> viewers)"},
};

void usage(FILE* out) {
  std::fprintf(out,
               "fieldcal-cli (%s): distortion correction for electromagnetic trackers\n\n"
               "usage: fieldcal-cli SUBCOMMAND [OPTIONS]   (fieldcal-cli SUBCOMMAND --help)\n\n",
               fieldcal::toolVersionString().c_str());
  for (const auto& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
}

// Every byte the command wrote to stdout must have arrived: flush and close it, and turn a
// failure (a full disk, a closed stdout) into exit status 1 with the reason. EPIPE is
// quiet (cli_common.h); it is only seen where SIGPIPE is ignored.
int finishStdout(const std::string& sub, int code) {
  int e = fieldcal::closeStandardOutput();
  if (!e) e = fieldcal::cli::stdoutErrno();  // a failed direct write(2) (writeStdout)
  if (!e || e == EPIPE) return code;
  std::fprintf(stderr, "fieldcal-cli%s%s: write error on standard output: %s\n", sub.empty() ? "" : " ",
               sub.c_str(), std::strerror(e));
  return code == 0 ? 1 : code;
}
}  // namespace

int main(int argc, char** argv) {
  fieldcal::keepFreedMemoryForReuse();  // fits reuse their big matrices (memory_policy.h)
  fieldcal::occupyClosedStandardDescriptors();
  // SIGINT, SIGTERM, SIGHUP remove any output's temporary file before the process dies
  // (io_util.h); fit installs its own handlers for the length of the fit.
  fieldcal::removeTemporariesOnSignal();
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  std::string sub = argv[1];
  if (sub == "-h" || sub == "--help" || sub == "help") {
    usage(stdout);
    return finishStdout("", 0);
  }
  if (sub == "--version" || sub == "version") {
    // The string the calibration files record as their tool_version, and the app shows.
    std::printf("%s\n", fieldcal::toolVersionString().c_str());
    return finishStdout("", 0);
  }
  for (const auto& c : kCommands)
    if (sub == c.name) return finishStdout(sub, c.run(argc, argv));
  std::fprintf(stderr, "fieldcal-cli: unknown subcommand '%s'\n\n", sub.c_str());
  usage(stderr);
  return 2;
}
