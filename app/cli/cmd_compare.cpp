// fieldcal-cli compare: repeatability of two snapshots (paper §4.4).
#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/quality/compare.h"
#include "fieldcal/io/snapshot.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli compare A.csv B.csv [--json] [--bins N]\n"
    "\n"
    "Distances between corresponding nodes of two snapshots of one site (matched by i,j,k\n"
    "when both have them, else by true position): mean, median, 95th percentile, max, and a\n"
    "histogram. B is converted to A's units.\n"
    "\n"
    "options:\n"
    "  --json     print one JSON object\n"
    "  --bins N   histogram bins (default 20)\n";
}  // namespace

int cmdCompare(int argc, char** argv) {
  return guarded("fieldcal-cli compare", kUsage, [&]() -> int {
    std::vector<std::string> files;
    OptionText binsText;
    bool json = false;
    CommandLine cl(kUsage);
    cl.positionals(files);
    cl.flag("--json", json);
    cl.option("--bins", binsText);
    if (!cl.parse(argc, argv, kFirstOption)) return 0;
    if (files.size() != 2) throw UsageError("expected A.csv B.csv");
    long bins = integerOption("bins", binsText).value_or(20);
    if (bins < 1 || bins > 1000) throw UsageError("--bins must be between 1 and 1000");
    Snapshot a = readSnapshotFile(files[0]);
    Snapshot b = readSnapshotFile(files[1]);
    SnapshotComparison cmp = compareSnapshots(a, b);
    std::vector<double> d;
    for (const auto& p : cmp.pairs) d.push_back(p.distance);
    Histogram h = makeHistogram(d, int(bins));
    const char* u = unitName(cmp.unit);
    const auto& s = cmp.stats;
    if (json) {
      nlohmann::json j = {{"units", u},
                          {"matched_by", cmp.matchedBy},
                          {"pairs", cmp.pairs.size()},
                          {"unmatched_a", cmp.unmatchedA},
                          {"unmatched_b", cmp.unmatchedB},
                          {"mean", s.mean},
                          {"median", s.median},
                          {"p95", s.p95},
                          {"max", s.max},
                          {"rms", s.rms},
                          {"histogram", {{"edges", h.edges}, {"counts", h.counts}}}};
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    std::printf("compared %zu node pairs (matched by %s; %zu of A and %zu of B unmatched)\n",
                cmp.pairs.size(), cmp.matchedBy.c_str(), cmp.unmatchedA, cmp.unmatchedB);
    std::printf("distance (%s): mean %.4g  median %.4g  p95 %.4g  max %.4g  rms %.4g\n", u, s.mean,
                s.median, s.p95, s.max, s.rms);
    std::size_t peak = *std::max_element(h.counts.begin(), h.counts.end());
    for (std::size_t k = 0; k < h.counts.size(); ++k) {
      int bar = peak ? int(50.0 * double(h.counts[k]) / double(peak) + 0.5) : 0;
      std::printf("  [%8.4g, %8.4g) %5zu %s\n", h.edges[k], h.edges[k + 1], h.counts[k],
                  std::string(std::size_t(bar), '#').c_str());
    }
    return 0;
  });
}

}  // namespace fieldcal::cli
