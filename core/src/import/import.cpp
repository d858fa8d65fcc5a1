// importFiles: reads the input files, detects or checks the format, and runs its reader.
#include <stdexcept>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/import/import.h"
#include "fieldcal/import/text_util.h"

namespace fieldcal::import {

Result importFiles(std::optional<Format> format, const std::vector<std::string>& paths,
                   const Options& options) {
  if (paths.empty()) throw std::invalid_argument("no input file");
  const std::string first = readImportFile(paths[0]);
  if (!format) {
    format = detectFormat(first);
    if (!format) throw InputError(paths[0], 0, 0, detectionHint());
  }
  const std::size_t want = *format == Format::Fcsv ? 2 : 1;
  if (paths.size() != want) {
    if (*format == Format::Fcsv)
      throw std::invalid_argument("fcsv needs two files: TRUE.fcsv (true points) READINGS.fcsv (readings)");
    throw std::invalid_argument(std::string(formatName(*format)) + " takes one file, got " +
                                std::to_string(paths.size()) + " (two files are for fcsv only)");
  }
  Result r;
  switch (*format) {
    case Format::VrJuggler: r = importVrJuggler(first, paths[0], options); break;
    case Format::Covise: r = importCovise(first, paths[0], options); break;
    case Format::Fcsv: {
      const std::string second = readImportFile(paths[1]);
      r = importFcsv(first, paths[0], second, paths[1], options);
      r.snapshot.metadata.emplace_back("import_readings_sha256", sha256Hex(second));
      break;
    }
  }
  r.snapshot.metadata.emplace_back("import_sha256", sha256Hex(first));
  r.snapshot.sha256.clear();  // the snapshot is not read from a file
  return r;
}

}  // namespace fieldcal::import
