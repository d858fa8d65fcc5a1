// fieldcal-cli simulate: a physically modelled tracking site (docs/SIMULATOR.md) written
// as a snapshot, straight-line tracks and a README.
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/sim/site.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli simulate --profile ac|dc --seed S -o DIR [options]\n"
    "\n"
    "Simulates measuring a (2.4 m)^3 cave with an electromagnetic tracker: a dipole\n"
    "transmitter, metal objects as induced dipoles, the tracker's own pose solution, a lattice\n"
    "snapshot (averaged readings at nodes placed with limited accuracy) and straight-line\n"
    "tracks. Writes DIR/snapshot.csv, DIR/tracks.csv and DIR/README.md (lengths in cm).\n"
    "The same options and seed always give the same files.\n"
    "\n"
    "options:\n"
    "  --profile ac|dc       ac: Polhemus-like (eddy currents + ferromagnetism);\n"
    "                        dc: Ascension-like (pulsed DC, ferromagnetism only)\n"
    "  --seed S              noise and placement seed, integer >= 0 (default 1)\n"
    "  -o, --output DIR      output directory (created if missing)\n"
    "  --lattice NXxNYxNZ    lattice nodes along x, y, z (default 6x6x4)\n"
    "  --samples N           readings averaged per node (default 50)\n"
    "  --placement-sd CM     sd of the sensor placement error per axis (default 0.5)\n"
    "  --noise F             per-sample coil-coupling noise, fraction of a coil's field\n"
    "                        at 1 m (default 0.00005)\n"
    "  --tracks N            straight lines per axis (default 3)\n"
    "  --track-points N      single readings per line (default 30)\n"
    "  --no-metal            the same transmitter in an empty room (no distortion)\n"
    "  --room R              metal arrangement seed, integer >= 0: R > 0 moves every object\n"
    "                        by up to 25 cm along its wall and 0-20 cm away, and scales its\n"
    "                        strength by 0.5-2x; 0 is the documented cave (default)\n";

std::array<int, 3> parseLattice(const std::string& text) {
  std::array<int, 3> n{{0, 0, 0}};
  std::size_t pos = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t end = axis < 2 ? text.find('x', pos) : text.size();
    if (end == std::string::npos) throw UsageError("--lattice must look like 6x6x4");
    long v = 0;
    if (!parseInt(std::string_view(text).substr(pos, end - pos), v) || v < 1 || v > 100)
      throw UsageError("--lattice sizes must be integers between 1 and 100");
    n[static_cast<std::size_t>(axis)] = static_cast<int>(v);
    pos = end + 1;
  }
  return n;
}

// The canonical command (every option spelt out, output as DIR) recorded in the README.
std::string canonicalCommand(const sim::SiteOptions& o) {
  std::ostringstream c;
  c << "fieldcal-cli simulate --profile " << sim::profileName(o.profile) << " --seed " << o.seed
    << " --lattice " << o.lattice[0] << "x" << o.lattice[1] << "x" << o.lattice[2] << " --samples "
    << o.samples << " --placement-sd " << formatDouble(o.placementSd) << " --noise "
    << formatDouble(o.noise) << " --tracks " << o.tracksPerAxis << " --track-points "
    << o.trackPoints << (o.metal ? "" : " --no-metal");
  if (o.arrangement > 0) c << " --room " << o.arrangement;
  c << " -o DIR";
  return c.str();
}
}  // namespace

int cmdSimulate(int argc, char** argv) {
  return guarded("fieldcal-cli simulate", kUsage, [&]() -> int {
    std::vector<std::string> extra;
    OptionText profile, seedText, out, lattice, samplesText, placementSd, noise, tracksText, pointsText, roomText;
    bool noMetal = false;
    CommandLine cl(kUsage);
    cl.positionals(extra);
    cl.option("--profile", profile);
    cl.option("--seed", seedText);
    cl.option("-o,--output", out);
    cl.option("--lattice", lattice);
    cl.option("--samples", samplesText);
    cl.option("--placement-sd", placementSd);
    cl.option("--noise", noise);
    cl.option("--tracks", tracksText);
    cl.option("--track-points", pointsText);
    cl.flag("--no-metal", noMetal);
    cl.option("--room", roomText);
    if (!cl.parse(argc, argv, kFirstOption)) return 0;
    if (!extra.empty()) throw UsageError("unexpected argument '" + extra[0] + "'");
    sim::SiteOptions o;
    if (!profile) throw UsageError("--profile ac|dc is required");
    if (!sim::parseProfile(*profile, o.profile)) throw UsageError("--profile must be ac or dc");
    if (!out || out->empty()) throw UsageError("-o DIR is required");
    const long seed = integerOption("seed", seedText).value_or(1);
    if (seed < 0) throw UsageError("--seed must be >= 0");
    o.seed = static_cast<std::uint64_t>(seed);
    if (lattice) o.lattice = parseLattice(*lattice);
    const long samples = integerOption("samples", samplesText).value_or(o.samples);
    if (samples < 1 || samples > 100000) throw UsageError("--samples must be between 1 and 100000");
    o.samples = static_cast<int>(samples);
    o.placementSd = numberOption("placement-sd", placementSd).value_or(o.placementSd);
    if (o.placementSd < 0.0 || o.placementSd > 50.0)
      throw UsageError("--placement-sd must be between 0 and 50 cm");
    o.noise = numberOption("noise", noise).value_or(o.noise);
    if (o.noise < 0.0 || o.noise > 0.1) throw UsageError("--noise must be between 0 and 0.1");
    const long tracks = integerOption("tracks", tracksText).value_or(o.tracksPerAxis);
    if (tracks < 0 || tracks > 100) throw UsageError("--tracks must be between 0 and 100");
    o.tracksPerAxis = static_cast<int>(tracks);
    const long points = integerOption("track-points", pointsText).value_or(o.trackPoints);
    if (points < 2 || points > 100000)
      throw UsageError("--track-points must be between 2 and 100000");
    o.trackPoints = static_cast<int>(points);
    o.metal = !noMetal;
    const long room = integerOption("room", roomText).value_or(0);
    if (room < 0) throw UsageError("--room must be >= 0");
    o.arrangement = static_cast<std::uint64_t>(room);

    const sim::Site site = sim::simulateSite(o);
    const std::filesystem::path dir(*out);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw Error("cannot create output directory '" + dir.string() + "'" +
                  (ec ? ": " + ec.message() : ""));
    // The three files are one set: every temporary is written and flushed before the first
    // rename, so a file that cannot be written (a full disk, tracks.csv being a directory)
    // leaves all the old ones in place. The window left is the three renames themselves: a
    // crash between two of them leaves part of the set new.
    AtomicFile snapshotFile((dir / "snapshot.csv").string());
    AtomicFile tracksFile((dir / "tracks.csv").string());
    AtomicFile readmeFile((dir / "README.md").string());
    snapshotFile.write(formatSnapshot(sim::toSnapshot(site)));
    tracksFile.write(formatTracks(sim::toTrackSet(site)));
    readmeFile.write(sim::siteReadme(site, canonicalCommand(o)));
    snapshotFile.finish();
    tracksFile.finish();
    readmeFile.finish();
    snapshotFile.commit();
    tracksFile.commit();
    readmeFile.commit();

    const sim::ErrorStats st = sim::latticeErrorStats(site);
    std::size_t trackSamples = 0;
    for (const auto& t : site.tracks) trackSamples += t.samples.size();
    std::printf(
        "wrote %s/{snapshot.csv,tracks.csv,README.md}: %zu nodes, %zu tracks (%zu samples)\n",
        dir.string().c_str(), site.nodes.size(), site.tracks.size(), trackSamples);
    std::printf("lattice error (cm): max %.2f  mean %.2f  median %.2f\n", st.max, st.mean,
                st.median);
    return 0;
  });
}

}  // namespace fieldcal::cli
