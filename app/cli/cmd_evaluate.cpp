// fieldcal-cli evaluate: the paper's straight-line accuracy (§4.1), before and after.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/quality/evaluate.h"
#include "fieldcal/io/tracks.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli evaluate CAL.json TRACKS.csv [--json]\n"
    "\n"
    "For each straight line of the tracks file, the largest and RMS deviation of the readings\n"
    "from the true line (distance in the two coordinates that are constant along it), before\n"
    "and after correction, and overall. Lengths are in the calibration's units.\n"
    "\n"
    "options:\n"
    "  --json   print one JSON object instead of the table\n";

nlohmann::json statsJson(const DeviationStats& s) {
  return {{"max", s.max}, {"rms", s.rms}, {"mean", s.mean}};
}
}  // namespace

int cmdEvaluate(int argc, char** argv) {
  return guarded("fieldcal-cli evaluate", kUsage, [&]() -> int {
    std::vector<std::string> files;
    bool json = false;
    CommandLine cl(kUsage);
    cl.positionals(files);
    cl.flag("--json", json);
    if (!cl.parse(argc, argv, kFirstOption)) return 0;
    if (files.size() != 2) throw UsageError("expected CAL.json TRACKS.csv");
    Calibration cal = readCalibrationFile(files[0]);
    TrackSet tracks = readTracksFile(files[1]);
    convertUnits(tracks, cal.unit);
    Corrector corrector(cal.model);
    TrackEvaluation ev = evaluateTracks(&corrector, tracks);
    const char* u = unitName(cal.unit);
    if (json) {
      nlohmann::json lines = nlohmann::json::array();
      for (const auto& l : ev.lines) {
        nlohmann::json line = {{"track", l.name},
                               {"axis", std::string(1, "xyz"[l.axis])},
                               {"samples", l.samples},
                               {"before", statsJson(l.before)},
                               {"after", statsJson(l.after)}};
        if (l.angleBefore)
          line["angle_deg"] = {{"before", statsJson(*l.angleBefore)}, {"after", statsJson(*l.angleAfter)}};
        lines.push_back(line);
      }
      nlohmann::json j = {{"units", u},
                          {"samples", ev.samples},
                          {"lines", lines},
                          {"overall", {{"before", statsJson(ev.before)}, {"after", statsJson(ev.after)}}},
                          {"improvement", ev.after.max > 0 ? ev.before.max / ev.after.max : 0.0},
                          {"orientation_calibrated", corrector.hasOrientation()}};
      if (ev.angleBefore)
        j["overall"]["angle_deg"] = {{"before", statsJson(*ev.angleBefore)}, {"after", statsJson(*ev.angleAfter)}};
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    std::printf("%-16s %4s %6s %12s %12s %12s %12s\n", "track", "axis", "n", "max before",
                "rms before", "max after", "rms after");
    for (const auto& l : ev.lines)
      std::printf("%-16s %4c %6zu %12.4g %12.4g %12.4g %12.4g\n", l.name.c_str(), "xyz"[l.axis],
                  l.samples, l.before.max, l.before.rms, l.after.max, l.after.rms);
    std::printf("%-16s %4s %6zu %12.4g %12.4g %12.4g %12.4g\n", "overall", "", ev.samples,
                ev.before.max, ev.before.rms, ev.after.max, ev.after.rms);
    std::printf("(%s) largest deviation %.4g -> %.4g %s: %.1fx better\n", u, ev.before.max,
                ev.after.max, u, ev.after.max > 0 ? ev.before.max / ev.after.max : 0.0);
    if (ev.angleBefore) {
      std::printf("orientation error (degrees)%s:\n",
                  corrector.hasOrientation() ? "" : " -- this calibration has no orientation model");
      for (const auto& l : ev.lines)
        if (l.angleBefore)
          std::printf("  %-16s max %7.3f -> %7.3f   rms %7.3f -> %7.3f\n", l.name.c_str(),
                      l.angleBefore->max, l.angleAfter->max, l.angleBefore->rms, l.angleAfter->rms);
      std::printf("  %-16s max %7.3f -> %7.3f   rms %7.3f -> %7.3f\n", "overall", ev.angleBefore->max,
                  ev.angleAfter->max, ev.angleBefore->rms, ev.angleAfter->rms);
    }
    return 0;
  });
}

}  // namespace fieldcal::cli
