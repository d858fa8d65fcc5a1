// The C API: open/correct/close, error reporting, the status codes, and that no exception
// escapes; and the reading checks it shares with `fieldcal-cli correct`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>

#include "fieldcal/model/fit.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/runtime/reading_checks.h"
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
    ASSERT_EQ(fieldcal_correct(c, in, out), FIELDCAL_OK);
    Eigen::Vector3d e = ref.correct(q);
    EXPECT_EQ(out[0], e.x());
    EXPECT_EQ(out[1], e.y());
    EXPECT_EQ(out[2], e.z());
  }
  double bad[3] = {1, std::nan(""), 3}, out[3];
  EXPECT_EQ(fieldcal_correct(c, bad, out), FIELDCAL_ERROR_INVALID_READING);
  EXPECT_EQ(fieldcal_correct(nullptr, bad, out), FIELDCAL_ERROR_NULL_ARGUMENT);
  EXPECT_EQ(fieldcal_correct(c, nullptr, out), FIELDCAL_ERROR_NULL_ARGUMENT);
  double batch[6] = {10, 20, 30, 40, 50, 60}, bout[6];
  EXPECT_EQ(fieldcal_correct_batch(c, batch, bout, 2), FIELDCAL_OK);
  fieldcal_close(c);
  fieldcal_close(nullptr);
}

// The status codes are ABI: their values never change. Each is returned where the header
// says, and a refused reading leaves the outputs alone.
TEST(CApi, StatusCodesAreNamedAndStable) {
  static_assert(FIELDCAL_OK == 0 && FIELDCAL_ERROR_NULL_ARGUMENT == 1 &&
                    FIELDCAL_ERROR_INVALID_READING == 2 && FIELDCAL_ERROR_INTERNAL == 3,
                "fieldcal_status values are part of the ABI");
  auto s = fieldcal::testing::latticeSnapshot();
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
  std::string path = tempPath("capi_status.json");
  writeCalibrationFile(makeCalibration(r, Unit::Centimetre, {}, {}), path);
  fieldcal_corrector* c = fieldcal_open(path.c_str(), nullptr, 0);
  ASSERT_NE(c, nullptr);
  const double inf = std::numeric_limits<double>::infinity();
  double p[3] = {10, 20, 30}, q[4] = {1, 0, 0, 0}, po[3] = {-1, -1, -1}, qo[4] = {-1, -1, -1, -1};
  double zero[4] = {0, 0, 0, 0}, nanq[4] = {1, std::nan(""), 0, 0}, infp[3] = {1, inf, 3};
  EXPECT_EQ(fieldcal_correct_pose(c, p, q, po, qo), FIELDCAL_OK);
  EXPECT_EQ(fieldcal_correct_pose(c, p, q, nullptr, qo), FIELDCAL_ERROR_NULL_ARGUMENT);
  double untouched[3] = {-7, -7, -7}, uq[4] = {-7, -7, -7, -7};
  EXPECT_EQ(fieldcal_correct_pose(c, p, zero, untouched, uq), FIELDCAL_ERROR_INVALID_READING);
  EXPECT_EQ(fieldcal_correct_pose(c, p, nanq, untouched, uq), FIELDCAL_ERROR_INVALID_READING);
  EXPECT_EQ(fieldcal_correct_pose(c, infp, q, untouched, uq), FIELDCAL_ERROR_INVALID_READING);
  EXPECT_EQ(untouched[0], -7);
  EXPECT_EQ(uq[0], -7);
  double outside = 0, det = 0;
  int fold = 0;
  EXPECT_EQ(fieldcal_quality(c, p, &outside, &det, &fold), FIELDCAL_OK);
  EXPECT_EQ(fieldcal_quality(c, infp, &outside, &det, &fold), FIELDCAL_ERROR_INVALID_READING);
  EXPECT_EQ(fieldcal_quality(nullptr, p, &outside, &det, &fold), FIELDCAL_ERROR_NULL_ARGUMENT);
  // A batch is refused whole when any reading is bad.
  double batch[6] = {10, 20, 30, 40, std::nan(""), 60}, bout[6] = {-7, -7, -7, -7, -7, -7};
  EXPECT_EQ(fieldcal_correct_batch(c, batch, bout, 2), FIELDCAL_ERROR_INVALID_READING);
  EXPECT_EQ(bout[0], -7);
  EXPECT_EQ(fieldcal_correct_batch(c, nullptr, nullptr, 0), FIELDCAL_OK);
  EXPECT_EQ(fieldcal_correct_batch(c, nullptr, bout, 1), FIELDCAL_ERROR_NULL_ARGUMENT);
  fieldcal_close(c);
}

// The C API and `fieldcal-cli correct` refuse readings by one set of checks.
TEST(ReadingChecks, OneSetOfChecksWithOneWording) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const double good[3] = {1, 2, 3}, badY[3] = {1, inf, 3};
  EXPECT_TRUE(checkPosition(good));
  ReadingCheck c = checkPosition(badY);
  EXPECT_EQ(c.problem, ReadingProblem::NonFinitePosition);
  EXPECT_EQ(c.component, 1);
  EXPECT_STREQ(readingProblemText(c.problem), "position is not finite");
  const double unit[4] = {1, 0, 0, 0}, longer[4] = {0, 3, 0, 4}, tiny[4] = {1e-7, 0, 0, 0};
  const double nanZ[4] = {1, 0, 0, nan};
  EXPECT_TRUE(checkPose(good, unit));
  EXPECT_TRUE(checkPose(good, longer));  // any non-zero length: the corrector normalises
  EXPECT_EQ(checkPose(badY, unit).problem, ReadingProblem::NonFinitePosition);
  c = checkPose(good, nanZ);
  EXPECT_EQ(c.problem, ReadingProblem::NonFiniteOrientation);
  EXPECT_EQ(c.component, 3);
  c = checkPose(good, tiny);
  EXPECT_EQ(c.problem, ReadingProblem::ZeroOrientation);
  EXPECT_STREQ(readingProblemText(c.problem), "orientation quaternion is zero");
  EXPECT_STREQ(readingProblemText(ReadingProblem::None), "");
  // Beyond any tracker's range: 10^6 m, in the calibration's units.
  const double far[3] = {0, -2e6, 0}, farMm[3] = {0, -9e8, 0};
  c = checkPosition(far, Unit::Metre);
  EXPECT_EQ(c.problem, ReadingProblem::PositionOutOfRange);
  EXPECT_EQ(c.component, 1);
  EXPECT_TRUE(checkPosition(far, Unit::Millimetre));
  EXPECT_TRUE(checkPosition(farMm, Unit::Millimetre));
  EXPECT_EQ(checkPosition(farMm, Unit::Centimetre).problem, ReadingProblem::PositionOutOfRange);
  EXPECT_DOUBLE_EQ(maxReadingCoordinate(Unit::Centimetre), 1e8);
  const double huge[3] = {1e200, 0, 0};
  EXPECT_EQ(checkPosition(huge).problem, ReadingProblem::PositionOutOfRange);  // the lenient bound
  // A quaternion so long its squared norm overflows is not taken for a zero one.
  const double hugeQ[4] = {1e200, 0, 0, 0}, longQ[4] = {0, 0, 9e5, 0};
  EXPECT_EQ(checkPose(good, hugeQ, Unit::Centimetre).problem, ReadingProblem::OrientationOutOfRange);
  EXPECT_TRUE(checkPose(good, longQ, Unit::Centimetre));
  EXPECT_STREQ(readingProblemText(ReadingProblem::OrientationOutOfRange),
               "orientation quaternion is too long (length over 1e6)");
  // The correction's own output.
  const double outs[7] = {1, 2, 3, 1, 0, 0, nan};
  EXPECT_TRUE(checkCorrected(outs, 6));
  c = checkCorrected(outs, 7);
  EXPECT_EQ(c.problem, ReadingProblem::NonFiniteCorrection);
  EXPECT_EQ(c.component, 6);
}

// Finite in, finite out, or a clear error (issue 16, item 6): extreme readings were
// corrected to NaN, and a quaternion (1e200,0,0,0) to (0,0,0,0), with FIELDCAL_OK.
TEST(CApi, ExtremeReadingsAreRefusedNeverNaNWithSuccess) {
  auto s = fieldcal::testing::latticeSnapshot();
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
  std::string path = tempPath("capi_extreme.json");
  writeCalibrationFile(makeCalibration(r, Unit::Centimetre, {}, {}), path);
  fieldcal_corrector* c = fieldcal_open(path.c_str(), nullptr, 0);
  ASSERT_NE(c, nullptr);
  for (double v : {1e200, -1.3e154, 1e300, 2e8, -1.5e8}) {
    SCOPED_TRACE(v);
    double in[3] = {v, 0, 0}, out[3] = {-7, -7, -7};
    EXPECT_EQ(fieldcal_correct(c, in, out), FIELDCAL_ERROR_INVALID_READING);
    EXPECT_EQ(out[0], -7);
    double q[4] = {1, 0, 0, 0}, qo[4] = {-7, -7, -7, -7};
    EXPECT_EQ(fieldcal_correct_pose(c, in, q, out, qo), FIELDCAL_ERROR_INVALID_READING);
    EXPECT_EQ(qo[0], -7);
    double outside = -7, det = -7;
    int fold = -7;
    EXPECT_EQ(fieldcal_quality(c, in, &outside, &det, &fold), FIELDCAL_ERROR_INVALID_READING);
    EXPECT_EQ(det, -7);
    double batch[6] = {1, 2, 3, 0, v, 0}, bout[6] = {-7, -7, -7, -7, -7, -7};
    EXPECT_EQ(fieldcal_correct_batch(c, batch, bout, 2), FIELDCAL_ERROR_INVALID_READING);
    EXPECT_EQ(bout[0], -7);
  }
  // Within range (just under 10^6 m in cm), every result is finite.
  double in[3] = {9e7, -9e7, 1}, out[3];
  ASSERT_EQ(fieldcal_correct(c, in, out), FIELDCAL_OK);
  for (double v : out) EXPECT_TRUE(std::isfinite(v)) << v;
  double outside = 0, det = 0;
  int fold = 0;
  ASSERT_EQ(fieldcal_quality(c, in, &outside, &det, &fold), FIELDCAL_OK);
  EXPECT_TRUE(std::isfinite(outside) && std::isfinite(det)) << outside << " " << det;
  // A quaternion of length 1e200 is refused, not turned into (0,0,0,0).
  double p[3] = {10, 20, 30}, hugeQ[4] = {1e200, 0, 0, 0}, po[3] = {-7, -7, -7}, qo[4] = {-7, -7, -7, -7};
  EXPECT_EQ(fieldcal_correct_pose(c, p, hugeQ, po, qo), FIELDCAL_ERROR_INVALID_READING);
  EXPECT_EQ(qo[0], -7);
  double longQ[4] = {5e5, 0, 0, 0};
  ASSERT_EQ(fieldcal_correct_pose(c, p, longQ, po, qo), FIELDCAL_OK);
  EXPECT_NEAR(qo[0] * qo[0] + qo[1] * qo[1] + qo[2] * qo[2] + qo[3] * qo[3], 1.0, 1e-12);
  fieldcal_close(c);
}

// fieldcal_close(NULL), a second close of the same handle and a pointer never opened do
// nothing (issue 16, item 12d: a second close crashed). The pointer is looked up in the
// set of open handles, never read, so this is no use-after-free even under ASan.
TEST(CApi, SecondCloseOfAHandleIsHarmless) {
  auto s = fieldcal::testing::latticeSnapshot();
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
  std::string path = tempPath("capi_close.json");
  writeCalibrationFile(makeCalibration(r, Unit::Centimetre, {}, {}), path);
  fieldcal_corrector* a = fieldcal_open(path.c_str(), nullptr, 0);
  fieldcal_corrector* b = fieldcal_open(path.c_str(), nullptr, 0);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  fieldcal_close(a);
  fieldcal_close(a);  // harmless
  fieldcal_close(nullptr);
  int notAHandle = 0;
  fieldcal_close(reinterpret_cast<fieldcal_corrector*>(&notAHandle));  // never opened: nothing
  double in[3] = {10, 20, 30}, out[3];
  EXPECT_EQ(fieldcal_correct(b, in, out), FIELDCAL_OK);  // the other handle is untouched
  fieldcal_close(b);
  fieldcal_close(b);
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
