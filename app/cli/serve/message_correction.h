// Correcting one OpenIGTLink message: TRANSFORM, POSITION and TDATA (header version 1;
// version 2 of OpenIGTLink 3: the content part of the body, extended header and metadata
// kept) get their positions and orientations corrected in place, every other byte kept (device
// name, timestamp, element names and types, the reserved byte); the CRC is recomputed.
// A pose message that cannot be corrected (bad CRC, unknown header version, wrong body
// size, a value that is not finite or beyond any tracker's range, a correction that is
// not finite in float32) is refused with a reason: it is never forwarded uncorrected.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fieldcal/base/units.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/runtime/corrector.h"
#include "wire.h"

namespace fieldcal::serve {

// One loaded calibration with what correcting needs. Immutable once built; shared by
// shared_ptr so a message is corrected wholly by one calibration.
struct ActiveCalibration {
  ActiveCalibration(const Calibration& cal, std::string file);
  Unit unit;
  Corrector corrector;
  TrustEstimator trust;  // refers to `corrector` (declared before it)
  std::string file;
};

// Whether serve corrects messages of this type.
bool isPoseType(const std::string& type);

// The trust of one corrected reading (device = the header's device name, or the TDATA
// element's name).
struct ReadingFlag {
  std::string device;
  bool untrusted = false;  // !ReadingQuality::trusted(): outside the hull or in a fold
  double outside = 0.0;    // wire units
  bool fold = false;
};

struct CorrectionResult {
  bool ok = false;
  std::string reason;              // why it was refused, when !ok
  std::vector<ReadingFlag> flags;  // one per corrected reading
};

class MessageCorrector {
 public:
  // `wireUnit`: the unit of positions on the wire (OpenIGTLink's convention: mm).
  // `flagSuffix`: when not empty, appended to the device (or element) name of every
  // reading outside the trusted region.
  MessageCorrector(Unit wireUnit, std::string flagSuffix);
  // Corrects `message` (header + body) of a pose type in place; `header` is its header,
  // decoded (Message::header).
  CorrectionResult correct(std::string& message, const Header& header, const ActiveCalibration& cal) const;

 private:
  // Each corrects one reading in place and returns "", or leaves it and returns why not.
  std::string correctMatrix(unsigned char* m, const ActiveCalibration& cal, ReadingFlag& flag) const;
  std::string correctPosition(unsigned char* body, std::size_t size, const ActiveCalibration& cal,
                              ReadingFlag& flag) const;
  std::string flaggedName(const std::string& name) const;
  Unit wireUnit_;
  std::string suffix_;
};

}  // namespace fieldcal::serve
