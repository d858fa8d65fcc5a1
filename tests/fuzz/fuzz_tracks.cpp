// libFuzzer harness: the tracks CSV reader must refuse bad input with InputError only.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fieldcal/base/errors.h"
#include "fieldcal/io/tracks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    fieldcal::TrackSet t = fieldcal::parseTracks(text, "fuzz.csv");
    (void)fieldcal::formatTracks(t);
  } catch (const fieldcal::InputError&) {
  }
  return 0;
}
