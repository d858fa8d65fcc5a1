// libFuzzer harness: fieldcal_open (the C API a tracker loop calls) on a file holding the
// input. It must return NULL with a message, or a corrector that corrects a reading.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "fieldcal/fieldcal.h"

namespace {
std::string tempPath() {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/fieldcal-fuzz-open-" +
         std::to_string(::getpid()) + ".json";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = tempPath();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  if (std::fclose(f) != 0) std::abort();
  char err[512];
  fieldcal_corrector* c = fieldcal_open(path.c_str(), err, sizeof err);
  ::unlink(path.c_str());  // leave nothing behind
  if (!c) {
    if (err[0] == '\0') std::abort();  // refused without saying why
  } else {
    double in[3] = {0, 0, 0}, out[3];
    if (fieldcal_correct(c, in, out) != 0) std::abort();
    (void)fieldcal_center_count(c);
    (void)fieldcal_units(c);
    fieldcal_close(c);
  }
  return 0;
}
