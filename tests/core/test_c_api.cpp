// The C API: open/correct/close, error reporting, and that no exception escapes.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "fieldcal/model/fit.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/fieldcal.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {
std::string tempPath(const char* name) { return ::testing::TempDir() + name; }
}  // namespace

TEST(CApi, CorrectsExactlyAsTheCorrector) {
  auto s = fieldcal::testing::latticeSnapshot();
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
  Calibration cal = makeCalibration(r, Unit::Centimetre, {}, {});
  std::string path = tempPath("capi_cal.json");
  writeCalibrationFile(cal, path);
  char err[256] = "untouched";
  fieldcal_corrector* c = fieldcal_open(path.c_str(), err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  EXPECT_STREQ(err, "");
  EXPECT_EQ(fieldcal_center_count(c), s.nodes.size());
  EXPECT_STREQ(fieldcal_units(c), "cm");
  Corrector ref(cal.model);
  for (const auto& q : fieldcal::testing::queryPoints(100)) {
    double in[3] = {q.x(), q.y(), q.z()}, out[3];
    ASSERT_EQ(fieldcal_correct(c, in, out), 0);
    Eigen::Vector3d e = ref.correct(q);
    EXPECT_EQ(out[0], e.x());
    EXPECT_EQ(out[1], e.y());
    EXPECT_EQ(out[2], e.z());
  }
  double bad[3] = {1, std::nan(""), 3}, out[3];
  EXPECT_NE(fieldcal_correct(c, bad, out), 0);
  EXPECT_NE(fieldcal_correct(nullptr, bad, out), 0);
  EXPECT_NE(fieldcal_correct(c, nullptr, out), 0);
  double batch[6] = {10, 20, 30, 40, 50, 60}, bout[6];
  EXPECT_EQ(fieldcal_correct_batch(c, batch, bout, 2), 0);
  fieldcal_close(c);
  fieldcal_close(nullptr);
}

TEST(CApi, FailuresReturnNullAndAMessage) {
  char err[128];
  EXPECT_EQ(fieldcal_open("/nonexistent.json", err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("/nonexistent.json"), std::string::npos);
  EXPECT_EQ(fieldcal_open(nullptr, err, sizeof err), nullptr);
  std::string path = tempPath("capi_garbage.json");
  { std::ofstream(path) << "{\"format\": \"fieldcal-calibration\", \"version\": 1}"; }
  EXPECT_EQ(fieldcal_open(path.c_str(), err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("missing key"), std::string::npos) << err;
  // A tiny buffer is truncated, still NUL-terminated; a NULL buffer is allowed.
  char tiny[8];
  EXPECT_EQ(fieldcal_open(path.c_str(), tiny, sizeof tiny), nullptr);
  EXPECT_EQ(std::strlen(tiny), 7u);
  EXPECT_EQ(fieldcal_open(path.c_str(), nullptr, 0), nullptr);
  EXPECT_STRNE(fieldcal_version(), "");
}
