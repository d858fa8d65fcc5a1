// The streaming engine behind `fieldcal-cli correct`: reads CSV lines from a file
// descriptor, corrects the x,y,z columns (and qw,qx,qy,qz when the calibration has an
// orientation model) and writes every other byte through unchanged.
// Output is flushed whenever the input has no more data ready, so a reading written to a
// pipe comes out at once, while large files are corrected in batches on all cores.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/base/units.h"

namespace fieldcal::cli {

enum class OnBadLine { Stop, Skip };

struct CorrectOptions {
  std::string inputName = "<stdin>";  // for messages
  Unit calibrationUnit = Unit::Centimetre;
  OnBadLine onBadLine = OnBadLine::Stop;
  unsigned threads = 0;                          // 0: all cores
  std::size_t maxLineBytes = std::size_t(1) << 20;  // longer lines are refused
  // When set, each row gets the columns outside,jacobian_det,fold (docs/FORMATS.md).
  const TrustEstimator* quality = nullptr;
};

struct CorrectStats {
  std::size_t rows = 0;     // data rows corrected
  std::size_t skipped = 0;  // bad rows skipped (OnBadLine::Skip)
};

// Sink for output bytes; returns false when the output is gone (closed pipe).
using OutputSink = std::function<bool(std::string_view)>;

// Throws InputError for a bad header or (with Stop) a bad row. Returns normally when the
// sink reports a closed output (stats.rows counts what was written).
CorrectStats correctStream(int inputFd, const Corrector& corrector, const CorrectOptions& options,
                           const OutputSink& sink, bool* outputClosed);

}  // namespace fieldcal::cli
