// Hostile calibration files through the C API (fieldcal_open), as a tracker loop would
// load them: each must be refused with a clear message, in bounded time and memory. The
// measured time and peak-memory growth of every case are printed (docs/RELIABILITY.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "fieldcal/io/calibration.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/fieldcal.h"
#include "synthetic.h"

using json = nlohmann::json;
using namespace fieldcal;

namespace {

std::string validJson() {
  static const std::string text = [] {
    auto s = fieldcal::testing::latticeSnapshot(4, 4, 3);
    FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
    return calibrationToJson(makeCalibration(r, Unit::Centimetre, {}, {}));
  }();
  return text;
}
json validDoc() { return json::parse(validJson()); }
std::string edit(const std::function<void(json&)>& f) {
  json j = validDoc();
  f(j);
  return j.dump();
}
// Replaces the first occurrence of `from` (which must exist) in the valid file's text.
std::string replaceFirst(std::string text, const std::string& from, const std::string& to) {
  auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test bug: '" + from + "' not found");
  return text.replace(at, from.size(), to);
}
// The valid file, compact, with a number token swapped for `token` (a bare NaN, 1e999...).
std::string withToken(const std::string& token) {
  return replaceFirst(validDoc().dump(), "\"r2\":", "\"r2\":" + token + ",\"was_r2\":");
}

long statusKiB(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::string(key).size()));
  return -1;
}
// Resets the peak RSS (VmHWM) to the current RSS (Linux: clear_refs 5); false where that
// is not possible, and then peak memory is not asserted.
bool resetPeak() {
  { std::ofstream("/proc/self/clear_refs") << "5"; }
  long hwm = statusKiB("VmHWM:"), rss = statusKiB("VmRSS:");
  return hwm >= 0 && rss >= 0 && hwm - rss < 1024;
}

struct Case {
  std::string name;
  std::function<std::string()> make;  // returns the path to open
  std::string expect;                 // substring of the message
};

std::string dir() { return ::testing::TempDir(); }
std::string writeFile(const std::string& name, const std::string& bytes) {
  std::string path = dir() + "hostile_" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace

TEST(HostileCalibration, ValidFileOpens) {
  char err[512];
  fieldcal_corrector* c = fieldcal_open(writeFile("valid.json", validJson()).c_str(), err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  fieldcal_close(c);
}

TEST(HostileCalibration, EachIsRefusedClearlyInBoundedTimeAndMemory) {
  const std::size_t n = validDoc()["node_count"].get<std::size_t>();
  std::vector<Case> cases = {
      {"node_count larger than the data", [&] { return writeFile("count_more.json", edit([&](json& j) { j["node_count"] = n + 1; })); },
       "entries but node_count is"},
      {"node_count smaller than the data", [&] { return writeFile("count_less.json", edit([&](json& j) { j["node_count"] = n - 1; })); },
       "entries but node_count is"},
      {"huge node_count (1e12)", [] { return writeFile("count_huge.json", edit([](json& j) { j["node_count"] = 1000000000000ull; })); },
       "exceeds the limit of 20000 nodes"},
      {"node_count at the limit, 8 entries", [] { return writeFile("count_limit.json", edit([](json& j) { j["node_count"] = kMaxCalibrationNodes; })); },
       "entries but node_count is 20000"},
      {"negative node_count", [] { return writeFile("count_neg.json", edit([](json& j) { j["node_count"] = -5; })); },
       "non-negative integer"},
      {"null (NaN) coefficient", [] { return writeFile("null_coef.json", edit([](json& j) { j["coefficients"][3][1] = nullptr; })); },
       "not a number"},
      {"null (NaN) centre", [] { return writeFile("null_centre.json", edit([](json& j) { j["centers"][0][0] = nullptr; })); },
       "not a number"},
      {"null (NaN) node value", [] { return writeFile("null_value.json", edit([](json& j) { j["node_values"][5][2] = nullptr; })); },
       "not a number"},
      {"null (NaN) R^2", [] { return writeFile("null_r2.json", edit([](json& j) { j["r2"] = nullptr; })); },
       "'r2' must be a number"},
      {"null (NaN) mu", [] { return writeFile("null_mu.json", edit([](json& j) { j["mu"] = nullptr; })); },
       "'mu' must be a number"},
      {"null (NaN) polynomial term", [] { return writeFile("null_poly.json", edit([](json& j) { j["polynomial"]["coefficients"][1][0] = nullptr; })); },
       "not a number"},
      {"null (NaN) bound", [] { return writeFile("null_bound.json", edit([](json& j) { j["bounds"]["max"][2] = nullptr; })); },
       "not a number"},
      {"null (NaN) smoothing", [] { return writeFile("null_smooth.json", edit([](json& j) { j["smoothing"] = nullptr; })); },
       "'smoothing' must be a number"},
      {"null (NaN) mean_node_spacing", [] { return writeFile("null_h.json", edit([](json& j) { j["mean_node_spacing"] = nullptr; })); },
       "must be a number"},
      {"bare NaN token", [] { return writeFile("bare_nan.json", withToken("NaN")); }, "invalid JSON"},
      {"bare nan token in a coefficient", [] { return writeFile("bare_nan2.json", replaceFirst(validDoc().dump(), "\"coefficients\":[[", "\"coefficients\":[[nan,")); },
       "invalid JSON"},
      {"bare Infinity token", [] { return writeFile("bare_inf.json", withToken("Infinity")); }, "invalid JSON"},
      {"bare -inf token", [] { return writeFile("bare_minf.json", withToken("-inf")); }, "invalid JSON"},
      {"1e999 (overflows to inf)", [] { return writeFile("e999.json", withToken("1e999")); }, "numbers must be finite"},
      {"-1e999 in a centre", [] { return writeFile("e999c.json", replaceFirst(validDoc().dump(), "\"centers\":[[", "\"centers\":[[-1e999,")); },
       "numbers must be finite"},
      {"altered coefficient (1e-6 relative)", [] { return writeFile("alt_coef.json", edit([](json& j) {
         j["coefficients"][7][0] = j["coefficients"][7][0].get<double>() * (1 + 1e-6); })); },
       "does not reproduce its node values"},
      {"altered R^2 (+0.01 %)", [] { return writeFile("alt_r2.json", edit([](json& j) { j["r2"] = j["r2"].get<double>() * 1.0001; })); },
       "does not reproduce its node values"},
      {"altered centre", [] { return writeFile("alt_centre.json", edit([](json& j) {
         j["centers"][2][1] = j["centers"][2][1].get<double>() + 0.01; })); },
       "does not reproduce its node values"},
      {"altered node value", [] { return writeFile("alt_value.json", edit([](json& j) {
         j["node_values"][0][0] = j["node_values"][0][0].get<double>() + 0.01; })); },
       "does not reproduce its node values"},
      {"kernel swapped (hmq -> rmq)", [] { return writeFile("alt_kernel.json", edit([](json& j) { j["kernel"] = "rmq"; j["mu"] = -0.5; })); },
       ""},
      {"negative R^2", [] { return writeFile("neg_r2.json", edit([](json& j) { j["r2"] = -1.0; })); }, "'r2' must be positive"},
      {"future version", [] { return writeFile("future.json", edit([](json& j) { j["version"] = 2; })); },
       "unsupported calibration version 2"},
      {"version as a string", [] { return writeFile("version_str.json", edit([](json& j) { j["version"] = "1"; })); },
       "'version' must be an integer"},
      {"foreign JSON (other format)", [] { return writeFile("foreign.json", R"({"format":"other-tool","version":1})"); },
       "not a fieldcal calibration"},
      {"foreign JSON (array)", [] { return writeFile("array.json", "[1,2,3]"); }, "expected a JSON object"},
      {"foreign file (CSV)", [] { return writeFile("foreign.csv", "x,y,z\n1,2,3\n"); }, "invalid JSON"},
      {"foreign file (binary, NUL bytes)", [] { return writeFile("foreign.bin", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16)); },
       "binary data"},
      {"missing key", [] { return writeFile("missing.json", edit([](json& j) { j.erase("centers"); })); }, "missing key 'centers'"},
      {"deep nesting (100000 levels)", [] { return writeFile("deep.json", std::string(100000, '[') + std::string(100000, ']')); },
       "nesting deeper than 16"},
      {"deep nesting inside a valid file", [] { return writeFile("deep2.json", replaceFirst(validDoc().dump(), "\"units\":", "\"x\":" + std::string(17, '[') + std::string(17, ']') + ",\"units\":")); },
       "nesting deeper than 16"},
      {"8 M values (16 MiB of zeros)", [] {
         std::string s = "{\"format\":\"fieldcal-calibration\",\"x\":[";
         for (int i = 0; i < 8000000; ++i) s += "0,";
         s += "0]}";
         return writeFile("many_values.json", s); },
       "JSON values"},
      {"100 MiB of one number", [] {
         std::string path = dir() + "hostile_long_number.json";
         std::ofstream f(path, std::ios::binary);
         f << "{\"format\":\"fieldcal-calibration\",\"r2\":1";
         std::string chunk(1 << 20, '1');
         for (int i = 0; i < 100; ++i) f << chunk;
         f << "}";
         return path; },
       "longer than 65536 bytes"},
      {"300 MiB file (sparse)", [] {
         std::string path = writeFile("huge.json", "{");
         if (::truncate(path.c_str(), off_t(300) << 20) != 0) throw std::runtime_error("truncate failed");
         return path; },
       "larger than the limit of 268435456 bytes"},
      {"a directory", [] { std::string p = dir() + "hostile_dir.json"; ::mkdir(p.c_str(), 0700); return p; },
       "is a directory"},
      {"an empty file", [] { return writeFile("empty.json", ""); }, "invalid JSON"},
      {"a missing file", [] { return dir() + "hostile_does_not_exist.json"; }, "cannot open"},
  };

  std::printf("%-44s %9s %10s  %s\n", "case", "ms", "peak+KiB", "message");
  for (const auto& c : cases) {
    std::string path = c.make();
    long rssBefore = statusKiB("VmRSS:");
    bool peakKnown = resetPeak();
    char err[512] = "untouched";
    auto t0 = std::chrono::steady_clock::now();
    fieldcal_corrector* h = fieldcal_open(path.c_str(), err, sizeof err);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    long peakGrowth = statusKiB("VmHWM:") - rssBefore;
    std::printf("%-44s %9.2f %10ld  %s\n", c.name.c_str(), ms, peakGrowth, err);
    EXPECT_EQ(h, nullptr) << c.name;
    if (h) fieldcal_close(h);
    EXPECT_NE(std::string(err), "untouched") << c.name;
    EXPECT_FALSE(std::string(err).empty()) << c.name;
    EXPECT_NE(std::string(err).find(c.expect), std::string::npos) << c.name << ": " << err;
    // The message names the file (except for fieldcal_open's own argument checks).
    EXPECT_NE(std::string(err).find("hostile_"), std::string::npos) << c.name << ": " << err;
    // Generous bounds (sanitizer builds included): refused within seconds, and never
    // holding more than the file's own bytes (at most the 256 MiB cap) plus 64 MiB.
    struct stat st {};
    long fileKiB = ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
                           std::size_t(st.st_size) <= kMaxCalibrationBytes
                       ? long(st.st_size / 1024)
                       : 0;
    EXPECT_LT(ms, 20000.0) << c.name;
    if (peakKnown) {
      EXPECT_LT(peakGrowth, fileKiB + 64L * 1024) << c.name;
    }
    ::unlink(path.c_str());
    ::rmdir(path.c_str());
  }
}

TEST(HostileCalibration, NullArgumentsAreRefused) {
  char err[64];
  EXPECT_EQ(fieldcal_open(nullptr, err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("NULL"), std::string::npos);
  EXPECT_EQ(fieldcal_open(nullptr, nullptr, 0), nullptr);  // no buffer: still no crash
  double in[3] = {0, 0, 0}, out[3];
  EXPECT_NE(fieldcal_correct(nullptr, in, out), 0);
  EXPECT_NE(fieldcal_correct_batch(nullptr, in, out, 1), 0);
  fieldcal_close(nullptr);
}
