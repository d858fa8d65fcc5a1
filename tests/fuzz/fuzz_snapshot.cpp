// libFuzzer harness: the snapshot CSV reader must refuse bad input with InputError only.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fieldcal/base/errors.h"
#include "fieldcal/io/snapshot.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    fieldcal::Snapshot s = fieldcal::parseSnapshot(text, "fuzz.csv");
    // Round trip what was accepted: formatting must not crash either.
    (void)fieldcal::formatSnapshot(s);
  } catch (const fieldcal::InputError&) {
  }
  return 0;
}
