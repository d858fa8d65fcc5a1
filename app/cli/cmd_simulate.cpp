// Placeholder replaced by the simulator work (issue 3).
#include <cstdio>
#include "commands.h"
namespace fieldcal::cli {
int cmdSimulate(int, char**) {
  std::fprintf(stderr, "fieldcal-cli simulate: not built yet\n");
  return 1;
}
}  // namespace fieldcal::cli
