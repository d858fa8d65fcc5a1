// fieldcal-cli bake: the calibration sampled on a regular grid and written as a table a
// runtime that cannot link fieldcal loads (docs/FORMATS.md "Baked tables"): OpenCOVER's
// calib.asc, VR Juggler 1.0's calibration.table, or an ITK/Slicer displacement field
// (.mha). Reports how far the table, interpolated as its runtime does, is from the
// calibration inside the nodes' hull.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/bake/field.h"
#include "fieldcal/bake/interpolation_error.h"
#include "fieldcal/bake/table.h"
#include "fieldcal/bake/writers.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/runtime/reading_checks.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli bake CAL.json --format covise|vrjuggler|mha --step S -o OUT [options]\n"
    "\n"
    "Samples the calibration on a regular grid over its trusted region (the bounds of the\n"
    "nodes; for covise, whose grid is in true space, of the corrected nodes) and writes it\n"
    "for a runtime that cannot link fieldcal (docs/FORMATS.md \"Baked tables\"):\n"
    "  covise     OpenCOVER's calib.asc (COVER.Input.InterpolationFile): a grid of true points,\n"
    "             each row the reading corrected to it and the rotation G there (mm)\n"
    "  vrjuggler  VR Juggler 1.0's calibration.table (Flock of Birds): corrected positions on\n"
    "             a grid of readings one unit apart, at most 15 x 10 x 15 points (ft)\n"
    "  mha        a MetaImage displacement field f(p) - p for ITK and 3D Slicer (mm, LPS)\n"
    "Grid points outside the nodes' hull get the calibration's extrapolated correction.\n"
    "Prints the table's interpolation error against the calibration (the runtime's own\n"
    "interpolation, at points between the grid's inside the nodes' hull) on stderr.\n"
    "\n"
    "options:\n"
    "  --format F        covise, vrjuggler or mha (required)\n"
    "  --step S          grid spacing, positive, in the calibration's units or in --units\n"
    "                    (required; vrjuggler: 1 in the table's units)\n"
    "  -o, --output OUT  the table (replaced atomically)\n"
    "  --units U         the table's units (mm, cm, m, in, ft); default mm (covise, mha)\n"
    "                    or ft (vrjuggler); --step and --margin are then in U\n"
    "  --margin M        grow the box by M on every side (default 0)\n"
    "  --space LPS|RAS   mha only: LPS (default) takes the tracker's x, y, z as Slicer's RAS\n"
    "                    and writes them as ITK's LPS (x and y negated); RAS writes them as\n"
    "                    they are\n"
    "  --report F.json   also write the grid and the error as JSON (replaced atomically)\n"
    "  --threads T       threads (default 0 = all cores)\n";

struct BakeArgs {
  std::string calPath, output, reportPath;
  bake::Format format = bake::Format::Mha;
  double step = 0, margin = 0;
  std::optional<Unit> units;
  bool lps = true;
  unsigned threads = 0;
};

bool parseBakeArgs(int argc, char** argv, BakeArgs& a) {
  std::vector<std::string> files;
  OptionText format, step, output, units, margin, space, report, threads;
  CommandLine cl(kUsage);
  cl.positionals(files);
  cl.option("--format", format);
  cl.option("--step", step);
  cl.option("-o,--output", output);
  cl.option("--units", units);
  cl.option("--margin", margin);
  cl.option("--space", space);
  cl.option("--report", report);
  cl.option("--threads", threads);
  if (!cl.parse(argc, argv, kFirstOption)) return false;
  if (files.size() != 1) throw UsageError("expected one calibration file CAL.json");
  a.calPath = files[0];
  if (!format) throw UsageError("missing --format " + namesList(bake::kFormatNames, "|"));
  auto f = bake::parseFormat(*format);
  if (!f) throw UsageError("--format must be " + namesList(bake::kFormatNames, ", ", " or ") + " (got '" + *format + "')");
  a.format = *f;
  if (!step) throw UsageError("missing --step S (the grid spacing)");
  a.step = *numberOption("step", step);
  if (!(a.step > 0)) throw UsageError("--step must be positive (got '" + *step + "')");
  if (!output || output->empty()) throw UsageError("missing -o OUT");
  a.output = *output;
  a.units = unitOption("units", units);
  a.margin = numberOption("margin", margin).value_or(0.0);
  if (!(a.margin >= 0)) throw UsageError("--margin must be 0 or more");
  if (space) {
    if (a.format != bake::Format::Mha) throw UsageError("--space is for --format mha only");
    if (*space == "LPS" || *space == "lps")
      a.lps = true;
    else if (*space == "RAS" || *space == "ras")
      a.lps = false;
    else
      throw UsageError("--space must be LPS or RAS (got '" + *space + "')");
  }
  if (report) {
    if (report->empty()) throw UsageError("--report needs a file name");
    a.reportPath = *report;
  }
  if (auto t = integerOption("threads", threads)) {
    if (*t < 0 || *t > 1024) throw UsageError("--threads must be between 0 and 1024");
    a.threads = unsigned(*t);
  }
  return true;
}

Unit defaultUnits(bake::Format f) { return f == bake::Format::VrJuggler ? Unit::Foot : Unit::Millimetre; }

nlohmann::json triple(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
}  // namespace

int cmdBake(int argc, char** argv) {
  return guarded("fieldcal-cli bake", kUsage, [&]() -> int {
    BakeArgs a;
    if (!parseBakeArgs(argc, argv, a)) return 0;
    const Calibration cal = readCalibrationFile(a.calPath);
    const Unit out = a.units.value_or(defaultUnits(a.format));
    bake::Frame frame;
    frame.scale = unitFactor(cal.unit, out);
    if (a.format == bake::Format::Mha && a.lps) frame.sign = Eigen::Vector3d(-1, -1, 1);
    // --step and --margin are in --units when given, else in the calibration's units.
    const double toOut = a.units ? 1.0 : frame.scale;
    const double step = a.step * toOut, margin = a.margin * toOut;
    // A box grown beyond any tracker's range (reading_checks.h) is no table a runtime can use,
    // and the grid-size advice would divide infinity.
    if (!(margin <= maxReadingCoordinate(out)))
    {
      const Unit given = a.units ? out : cal.unit;  // the unit --margin was given in
      throw UsageError("--margin " + formatDouble(a.margin) + " " + unitName(given) +
                       " is beyond any tracker's range (at most 1e6 m, " +
                       formatDouble(maxReadingCoordinate(given)) + " " + unitName(given) + ")");
    }

    Corrector corrector(cal.model);
    bake::CorrectorField calField(corrector);
    bake::FrameField field(calField, frame);
    const bake::Box box = bake::trustedBox(cal, a.format, frame);
    bake::Grid grid;
    try {
      grid = bake::formatGrid(a.format, box, step, margin);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (lengths in " + unitName(out) + ")");
    }
    const bake::Table table = bake::bakeTable(a.format, grid, field, a.threads);
    const bake::Box readingBox = bake::trustedBox(cal, bake::Format::Mha, frame);
    const bake::InterpolationError err = bake::estimateError(table, field, readingBox, a.threads);

    const char* u = unitName(out);
    std::string content;
    switch (a.format) {
      case bake::Format::Covise:
        content = bake::coviseCalibAsc(table, "fieldcal bake of " + a.calPath + " (" + toolVersionString() +
                                                  "): grid of true points in " + u +
                                                  "; rows: i j k, the reading corrected to the point, G row-major\nunits: " + u);
        break;
      case bake::Format::VrJuggler: content = bake::vrJugglerTable(table); break;
      case bake::Format::Mha: content = bake::metaImage(table); break;
    }
    std::string reportText;
    if (!a.reportPath.empty()) {
      nlohmann::json j = {
          {"format", bake::formatName(a.format)},
          {"calibration", a.calPath},
          {"output", a.output},
          {"units", u},
          {"grid",
           {{"space", a.format == bake::Format::Covise ? "true" : "reading"},
            {"origin", triple(grid.origin)},
            {"step", grid.step},
            {"dims", {grid.dims[0], grid.dims[1], grid.dims[2]}},
            {"max", triple(grid.upper())}}},
          {"points", grid.count()},
          {"outside_hull", table.outsideHull},
          {"margin", margin},
          {"orientation", a.format == bake::Format::Covise && corrector.hasOrientation()},
          {"error",
           {{"interpolation", err.method},
            {"samples", err.samples},
            {"max", err.max},
            {"rms", err.rms},
            {"max_at", triple(err.maxAt)}}}};
      if (a.format == bake::Format::Mha) j["space"] = a.lps ? "LPS" : "RAS";
      reportText = j.dump(2) + "\n";
    }
    // Both files are complete before either is put in place.
    AtomicFile tableFile(a.output);
    tableFile.write(content);
    std::optional<AtomicFile> reportFile;
    if (!a.reportPath.empty()) {
      reportFile.emplace(a.reportPath);
      reportFile->write(reportText);
    }
    tableFile.commit();
    if (reportFile) reportFile->commit();

    std::fprintf(stderr, "bake %s (%s): %d x %d x %d = %zu points, step %.6g %s from (%.6g, %.6g, %.6g)%s; %zu outside the nodes' hull\n",
                 a.output.c_str(), bake::formatName(a.format), grid.dims[0], grid.dims[1], grid.dims[2], grid.count(),
                 grid.step, u, grid.origin[0], grid.origin[1], grid.origin[2],
                 a.format == bake::Format::Covise ? " (true space)" : "", table.outsideHull);
    std::fprintf(stderr, "  interpolation error (%s) at %zu points inside the hull: max %.4g %s at (%.6g, %.6g, %.6g), rms %.4g %s\n",
                 err.method, err.samples, err.max, u, err.maxAt[0], err.maxAt[1], err.maxAt[2], err.rms, u);
    return 0;
  });
}

}  // namespace fieldcal::cli
