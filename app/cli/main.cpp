// fieldcal-cli: dispatches to the subcommands in cmd_*.cpp, which parse their options with
// CLI11 (command_line.h).
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.h"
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
}  // namespace

int main(int argc, char** argv) {
  fieldcal::keepFreedMemoryForReuse();  // fits reuse their big matrices (memory_policy.h)
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  std::string sub = argv[1];
  if (sub == "-h" || sub == "--help" || sub == "help") {
    usage(stdout);
    return 0;
  }
  if (sub == "--version" || sub == "version") {
    // The string the calibration files record as their tool_version, and the app shows.
    std::printf("%s\n", fieldcal::toolVersionString().c_str());
    return 0;
  }
  for (const auto& c : kCommands)
    if (sub == c.name) return c.run(argc, argv);
  std::fprintf(stderr, "fieldcal-cli: unknown subcommand '%s'\n\n", sub.c_str());
  usage(stderr);
  return 2;
}
