// Replays inputs through a fuzz harness without libFuzzer (any compiler): each argument is
// a file or a directory of files. Used by ctest for the seed corpora and for every input
// that once crashed (regressions/<target>/). A crash, an abort or an exception other
// than InputError fails the test.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
int runFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", p.string().c_str());
    return 1;
  }
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  int failures = 0, count = 0;
  for (int a = 1; a < argc; ++a) {
    std::filesystem::path root(argv[a]);
    if (std::filesystem::is_directory(root)) {
      for (const auto& e : std::filesystem::directory_iterator(root)) {
        if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
        failures += runFile(e.path());
        ++count;
      }
    } else {
      failures += runFile(root);
      ++count;
    }
  }
  std::printf("replayed %d inputs\n", count);
  return failures == 0 ? 0 : 1;
}
