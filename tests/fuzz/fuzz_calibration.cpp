// libFuzzer harness: the calibration loader must refuse bad input with InputError only;
// what it accepts must be usable (a Corrector built from it evaluates finitely at a node).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    fieldcal::Calibration c = fieldcal::parseCalibration(text, "fuzz.json");
    fieldcal::Corrector corrector(c.model);
    Eigen::Vector3d out = corrector.correct(c.model.centers.front());
    if (!out.allFinite()) std::abort();  // accepted, yet not finite at its own node
  } catch (const fieldcal::InputError&) {
  }
  return 0;
}
