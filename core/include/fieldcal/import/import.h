// Peers' measured correction tables in: VR Juggler/Gadgeteer CalibrationTable XML, a
// COVISE/OpenCOVER calib.asc and a pair of 3D Slicer markups .fcsv files, read into a
// Snapshot (docs/FORMATS.md "Importing peers' tables"). Tools only: not in libfieldcal.so.
//
// Every reader is strict: a problem is an InputError "file:line:column: reason", and the
// result is checked like a snapshot file (no duplicate lattice index, measured or true
// point) before anything is written.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/base/enum_names.h"
#include "fieldcal/base/units.h"
#include "fieldcal/io/snapshot.h"

namespace fieldcal::import {

enum class Format { VrJuggler, Covise, Fcsv };
// The formats' names, in the order the messages list them.
inline constexpr NameTable<Format> kFormatNames[] = {
    {Format::VrJuggler, "vrjuggler"}, {Format::Covise, "covise"}, {Format::Fcsv, "fcsv"}};

// "vrjuggler", "covise", "fcsv".
const char* formatName(Format format);
// The inverse of formatName (exact, lower case); nullopt for anything else.
std::optional<Format> parseFormat(std::string_view text);

struct Options {
  // Declares the length unit when the format does not (VR Juggler: metres by default,
  // COVISE: millimetres, fcsv: millimetres). A file that states its unit (a fieldcal
  // "% units:" comment in a calib.asc) and a different --units is an error.
  std::optional<Unit> units;
};

struct Result {
  Snapshot snapshot;               // source, unit, nodes (with lines), metadata
  Format format = Format::Covise;
  std::vector<std::string> notes;  // one line each: defaults taken, parts ignored
};

// Files larger than this are refused before they are read.
constexpr std::size_t kMaxImportBytes = std::size_t(256) << 20;

// Which format `text` is, from its content: an XML document (first markup '<') is
// vrjuggler, a first statement DIM/MIN/MAX (after '%' comments) is covise, a
// "# Markups fiducial file version = " line is fcsv. nullopt when none matches.
std::optional<Format> detectFormat(std::string_view text);
// What detectFormat looked for, for the "unknown format" message.
std::string detectionHint();

// Reads a whole input file: a regular file (not a directory, FIFO or device) of at most
// kMaxImportBytes, with no NUL byte. Throws InputError naming the file.
std::string readImportFile(const std::string& path);

// The parsers, on text already read. `source` names the file in messages and metadata.
Result importVrJuggler(std::string_view text, const std::string& source, const Options& options);
Result importCovise(std::string_view text, const std::string& source, const Options& options);
Result importFcsv(std::string_view trueText, const std::string& trueSource,
                  std::string_view readingsText, const std::string& readingsSource,
                  const Options& options);

// Reads the files and imports them: one file for vrjuggler and covise, two (true points,
// readings) for fcsv. `format` nullopt detects it from the (first) file's content.
// Throws InputError for bad input and std::invalid_argument for a wrong number of files.
Result importFiles(std::optional<Format> format, const std::vector<std::string>& paths,
                   const Options& options);

}  // namespace fieldcal::import
