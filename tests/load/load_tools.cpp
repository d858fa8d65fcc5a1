// Helpers for the load test (tests/load/load.sh):
//   fieldcal_load_tools gen N        writes "x,y,z" and N readings to stdout
//   fieldcal_load_tools check N      reads corrected CSV on stdin: exactly N+1 lines, each
//                                    data line three finite numbers; prints the count
//   fieldcal_load_tools capi CAL N   corrects N readings through the C API (one at a time
//                                    and in batches of 4096), checks they are finite and
//                                    that peak RSS did not grow after the first million
#include <sys/resource.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fieldcal/fieldcal.h"

namespace {

long peakRssKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// The i-th reading: a deterministic walk through a 2 m cube (cm), 4 decimals.
void reading(unsigned long long i, double p[3]) {
  p[0] = double(i % 200) + 0.25;
  p[1] = double((i / 200) % 200) + 0.5;
  p[2] = double((i / 40000) % 200) + 0.75;
}

int gen(unsigned long long n) {
  static char buf[1 << 16];
  std::setvbuf(stdout, buf, _IOFBF, sizeof buf);
  std::fputs("x,y,z\n", stdout);
  double p[3];
  for (unsigned long long i = 0; i < n; ++i) {
    reading(i, p);
    if (std::printf("%.2f,%.2f,%.2f\n", p[0], p[1], p[2]) < 0) return 1;
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}

int check(unsigned long long n) {
  static char buf[1 << 16];
  std::setvbuf(stdin, buf, _IOFBF, sizeof buf);
  char line[4096];
  unsigned long long lines = 0, bad = 0;
  while (std::fgets(line, sizeof line, stdin)) {
    ++lines;
    if (lines == 1) {
      if (std::strcmp(line, "x,y,z\n") != 0) ++bad;
      continue;
    }
    char* s = line;
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      double v = std::strtod(s, &end);
      if (end == s || !std::isfinite(v) || (k < 2 ? *end != ',' : *end != '\n')) {
        ++bad;
        break;
      }
      s = end + 1;
    }
  }
  std::printf("check: %llu lines (%llu data), %llu bad\n", lines, lines ? lines - 1 : 0, bad);
  return lines == n + 1 && bad == 0 ? 0 : 1;
}

int capi(const char* cal, unsigned long long n) {
  char err[512];
  fieldcal_corrector* c = fieldcal_open(cal, err, sizeof err);
  if (!c) {
    std::fprintf(stderr, "capi: %s\n", err);
    return 1;
  }
  constexpr std::size_t kBatch = 4096;
  std::vector<double> in(3 * kBatch), out(3 * kBatch);
  unsigned long long done = 0, bad = 0;
  long rssAfterWarmup = 0;
  double sum = 0;
  // Half one at a time, half in batches.
  for (; done < n / 2; ++done) {
    double p[3], q[3];
    reading(done, p);
    if (fieldcal_correct(c, p, q) != 0 || !std::isfinite(q[0] + q[1] + q[2])) ++bad;
    sum += q[0];
    if (done == 1000000) rssAfterWarmup = peakRssKiB();
  }
  while (done < n) {
    std::size_t m = std::size_t(std::min<unsigned long long>(kBatch, n - done));
    for (std::size_t i = 0; i < m; ++i) reading(done + i, &in[3 * i]);
    if (fieldcal_correct_batch(c, in.data(), out.data(), m) != 0) bad += m;
    for (std::size_t i = 0; i < 3 * m; ++i)
      if (!std::isfinite(out[i])) ++bad;
    sum += out[0];
    done += m;
  }
  fieldcal_close(c);
  long rssEnd = peakRssKiB();
  if (rssAfterWarmup == 0) rssAfterWarmup = rssEnd;
  std::printf("capi: %llu readings, %llu bad, peak RSS %ld KiB after 1M, %ld KiB at the end "
              "(checksum %.3f)\n", done, bad, rssAfterWarmup, rssEnd, sum);
  // Constant memory: the batch buffers (192 KiB) and the corrector's threads aside, nothing
  // may grow with the number of readings.
  return bad == 0 && rssEnd - rssAfterWarmup < 8 * 1024 ? 0 : 1;
}

unsigned long long count(const char* s) {
  errno = 0;
  char* end = nullptr;
  unsigned long long n = std::strtoull(s, &end, 10);
  if (errno || end == s || *end) {
    std::fprintf(stderr, "bad count '%s'\n", s);
    std::exit(2);
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "gen" && argc == 3) return gen(count(argv[2]));
  if (mode == "check" && argc == 3) return check(count(argv[2]));
  if (mode == "capi" && argc == 4) return capi(argv[2], count(argv[3]));
  std::fprintf(stderr, "usage: %s gen N | check N | capi CAL N\n", argv[0]);
  return 2;
}
