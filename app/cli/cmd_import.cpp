// placeholder (being written)
#include "commands.h"
#include <cstdio>
namespace fieldcal::cli { int cmdImport(int, char**) { std::fprintf(stderr, "not built yet\n"); return 1; } }
