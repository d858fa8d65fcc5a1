// The C API: a thin, exception-proof shell over Corrector and the calibration loader. The
// readings are checked by the core's reading checks (runtime/reading_checks.h), the ones
// `fieldcal-cli correct` applies, and a refused reading is FIELDCAL_ERROR_INVALID_READING.
#include "fieldcal/fieldcal.h"

#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <unordered_set>

#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/runtime/reading_checks.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/version.h"

struct fieldcal_corrector {
  fieldcal::Corrector corrector;
  fieldcal::Unit unit;
  std::unique_ptr<fieldcal::TrustEstimator> trust;  // built on first fieldcal_quality
  std::once_flag trustOnce;
};

namespace {
// The open handles. fieldcal_close frees only a pointer found here, so a second close of
// the same pointer (or a pointer never opened) does nothing, without reading the freed
// block. Locked at open and close only, never by the correcting calls.
std::mutex& liveMutex() {
  static std::mutex* m = new std::mutex;  // never destroyed: closes may run at exit
  return *m;
}
std::unordered_set<const fieldcal_corrector*>& liveHandles() {
  static auto* s = new std::unordered_set<const fieldcal_corrector*>;
  return *s;
}

void setError(char* err, size_t errlen, const char* msg) {
  if (!err || errlen == 0) return;
  size_t n = std::strlen(msg);
  if (n >= errlen) n = errlen - 1;
  std::memcpy(err, msg, n);
  err[n] = '\0';
}
}  // namespace

extern "C" {

fieldcal_corrector* fieldcal_open(const char* path, char* err, size_t errlen) {
  if (!path) {
    setError(err, errlen, "fieldcal_open: path is NULL");
    return nullptr;
  }
  try {
    fieldcal::Calibration cal = fieldcal::readCalibrationFile(path);
    std::unique_ptr<fieldcal_corrector> c(
        new fieldcal_corrector{fieldcal::Corrector(cal.model), cal.unit, nullptr, {}});
    {
      std::lock_guard<std::mutex> lock(liveMutex());
      liveHandles().insert(c.get());
    }
    setError(err, errlen, "");
    return c.release();
  } catch (const std::bad_alloc&) {
    setError(err, errlen, "fieldcal_open: out of memory");
  } catch (const std::exception& e) {
    setError(err, errlen, e.what());
  } catch (...) {
    setError(err, errlen, "fieldcal_open: unknown error");
  }
  return nullptr;
}

int fieldcal_correct(const fieldcal_corrector* c, const double in[3], double out[3]) {
  if (!c || !in || !out) return FIELDCAL_ERROR_NULL_ARGUMENT;
  if (!fieldcal::checkPosition(in, c->unit)) return FIELDCAL_ERROR_INVALID_READING;
  double result[3];
  c->corrector.correct(in, result);
  if (!fieldcal::checkCorrected(result, 3)) return FIELDCAL_ERROR_INVALID_READING;
  std::memcpy(out, result, sizeof result);
  return FIELDCAL_OK;
}

int fieldcal_correct_pose(const fieldcal_corrector* c, const double in_pos[3], const double in_quat[4],
                          double out_pos[3], double out_quat[4]) {
  if (!c || !in_pos || !in_quat || !out_pos || !out_quat) return FIELDCAL_ERROR_NULL_ARGUMENT;
  if (!fieldcal::checkPose(in_pos, in_quat, c->unit)) return FIELDCAL_ERROR_INVALID_READING;
  double result[7];
  c->corrector.correctPose(in_pos, in_quat, result, result + 3);
  if (!fieldcal::checkCorrected(result, 7)) return FIELDCAL_ERROR_INVALID_READING;
  std::memcpy(out_pos, result, 3 * sizeof(double));
  std::memcpy(out_quat, result + 3, 4 * sizeof(double));
  return FIELDCAL_OK;
}

int fieldcal_quality(const fieldcal_corrector* c, const double in[3], double* outside,
                     double* jacobian_det, int* fold) {
  if (!c || !in) return FIELDCAL_ERROR_NULL_ARGUMENT;
  if (!fieldcal::checkPosition(in, c->unit)) return FIELDCAL_ERROR_INVALID_READING;
  auto* m = const_cast<fieldcal_corrector*>(c);  // the lazily built hull is logically const
  try {
    std::call_once(m->trustOnce, [m] { m->trust = std::make_unique<fieldcal::TrustEstimator>(m->corrector); });
  } catch (...) {
    return FIELDCAL_ERROR_INTERNAL;
  }
  fieldcal::ReadingQuality q = m->trust->assess(in);
  const double values[2] = {q.outsideDistance, q.jacobianDet};
  if (!fieldcal::checkCorrected(values, 2)) return FIELDCAL_ERROR_INVALID_READING;
  if (outside) *outside = q.outsideDistance;
  if (jacobian_det) *jacobian_det = q.jacobianDet;
  if (fold) *fold = q.fold ? 1 : 0;
  return FIELDCAL_OK;
}

int fieldcal_has_orientation(const fieldcal_corrector* c) {
  return c && c->corrector.hasOrientation() ? 1 : 0;
}

int fieldcal_correct_batch(const fieldcal_corrector* c, const double* in, double* out, size_t n) {
  if (!c || (n > 0 && (!in || !out))) return FIELDCAL_ERROR_NULL_ARGUMENT;
  for (size_t i = 0; i < n; ++i)
    if (!fieldcal::checkPosition(in + 3 * i, c->unit)) return FIELDCAL_ERROR_INVALID_READING;
  try {
    c->corrector.correctBatch(in, out, n, 0);
  } catch (...) {
    return FIELDCAL_ERROR_INTERNAL;
  }
  // Readings within range give finite corrections; this pass makes sure of it.
  for (size_t i = 0; i < n; ++i)
    if (!fieldcal::checkCorrected(out + 3 * i, 3)) return FIELDCAL_ERROR_INVALID_READING;
  return FIELDCAL_OK;
}

size_t fieldcal_center_count(const fieldcal_corrector* c) { return c ? c->corrector.centerCount() : 0; }

const char* fieldcal_units(const fieldcal_corrector* c) { return c ? fieldcal::unitName(c->unit) : ""; }

const char* fieldcal_version(void) { return FIELDCAL_VERSION_STRING; }

void fieldcal_close(fieldcal_corrector* c) {
  if (!c) return;
  {
    std::lock_guard<std::mutex> lock(liveMutex());
    if (liveHandles().erase(c) == 0) return;  // not open: closed already, or never opened
  }
  delete c;
}

}  // extern "C"
