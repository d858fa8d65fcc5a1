// fieldcal-cli import: a peer's measured correction table (VR Juggler CalibrationTable XML,
// COVISE calib.asc, a pair of 3D Slicer .fcsv files) written as a fieldcal snapshot CSV
// (docs/FORMATS.md "Importing peers' tables").
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/import/import.h"
#include "fieldcal/io/snapshot.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli import FILE -o SNAPSHOT.csv [--format vrjuggler|covise] [--units U]\n"
    "       fieldcal-cli import TRUE.fcsv READINGS.fcsv -o SNAPSHOT.csv [--units U]\n"
    "\n"
    "Converts a measured correction table of another VR runtime into a fieldcal snapshot\n"
    "(true points and the tracker's readings there), ready for `fieldcal-cli fit`:\n"
    "  vrjuggler  VR Juggler/Gadgeteer <CalibrationTable> XML: <Offset X= Y= Z=> is the true\n"
    "             point, its text the reading (units: m unless --units)\n"
    "  covise     COVISE/OpenCOVER calib.asc: DIM/MIN/MAX lattice (the true points), rows\n"
    "             'i j k px py pz m0..m8' (the readings and the 3x3 orientation; units: mm\n"
    "             unless --units or a '% units:' comment)\n"
    "  fcsv       3D Slicer markups: TWO files, the true points first and the readings\n"
    "             second, matched by label (units: mm)\n"
    "The format is detected from the content; --format names it. Lattice indices and\n"
    "orientations are kept where the format has them. Nothing is written on any error.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE     snapshot CSV to write (replaced atomically)\n"
    "  --format F            vrjuggler, covise or fcsv (default: detected)\n"
    "  --units U             mm, cm, m, in or ft: the table's length unit when the format\n"
    "                        does not state it\n";
}  // namespace

int cmdImport(int argc, char** argv) {
  return guarded("fieldcal-cli import", kUsage, [&]() -> int {
    std::vector<std::string> inputs;
    OptionText out, formatText, unitsText;
    CommandLine cl(kUsage);
    cl.positionals(inputs);
    cl.option("-o,--output", out);
    cl.option("--format", formatText);
    cl.option("--units", unitsText);
    if (!cl.parse(argc, argv, kFirstOption)) return 0;
    if (inputs.empty()) throw UsageError("an input file is required");
    if (inputs.size() > 2) throw UsageError("unexpected argument '" + inputs[2] + "'");
    if (!out || out->empty()) throw UsageError("-o SNAPSHOT.csv is required");
    std::optional<import::Format> format;
    if (formatText) {
      format = import::parseFormat(*formatText);
      if (!format)
        throw UsageError("--format must be " + namesList(import::kFormatNames, ", ", " or ") + " (got '" + *formatText +
                         "')");
      if (*format == import::Format::Fcsv && inputs.size() != 2)
        throw UsageError("fcsv needs two files: TRUE.fcsv READINGS.fcsv");
      if (*format != import::Format::Fcsv && inputs.size() != 1)
        throw UsageError("two input files are for fcsv only (TRUE.fcsv READINGS.fcsv)");
    }
    import::Options options;
    options.units = unitOption("units", unitsText);
    for (const std::string& in : inputs)
      if (in == *out) throw UsageError("-o must not be an input file ('" + in + "')");

    import::Result r;
    try {
      r = import::importFiles(format, inputs, options);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());  // the number of files does not fit the detected format
    }
    const Snapshot& s = r.snapshot;
    // The file must read back as a snapshot (the same checks `fit` makes) before it replaces
    // anything: parse the text that will be written.
    const std::string text = formatSnapshot(s);
    (void)parseSnapshot(text, *out);
    writeSnapshotFile(s, *out);

    for (const std::string& note : r.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
    if (s.nodes.size() < 5)
      std::fprintf(stderr, "note: only %zu nodes: written, but a fit needs more (at least 5 for the default linear tail)\n",
                   s.nodes.size());
    std::printf("imported %zu nodes from %s (%s) -> %s: units %s, lattice %s, orientations %s\n",
                s.nodes.size(), inputs.size() == 2 ? (inputs[0] + " + " + inputs[1]).c_str() : inputs[0].c_str(),
                import::formatName(r.format), out->c_str(), unitName(s.unit), s.hasLattice() ? "yes" : "no",
                s.hasOrientation() ? "yes" : "no");
    return 0;
  });
}

}  // namespace fieldcal::cli
