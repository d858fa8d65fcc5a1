// The C API: a thin, exception-proof shell over Corrector and the calibration loader.
#include "fieldcal/fieldcal.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <string>

#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/version.h"

struct fieldcal_corrector {
  fieldcal::Corrector corrector;
  fieldcal::Unit unit;
  std::unique_ptr<fieldcal::TrustEstimator> trust;  // built on first fieldcal_quality
  std::once_flag trustOnce;
};

namespace {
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
    auto* c = new fieldcal_corrector{fieldcal::Corrector(cal.model), cal.unit, nullptr, {}};
    setError(err, errlen, "");
    return c;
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
  if (!c || !in || !out) return 1;
  if (!(std::isfinite(in[0]) && std::isfinite(in[1]) && std::isfinite(in[2]))) return 2;
  c->corrector.correct(in, out);
  return 0;
}

int fieldcal_correct_pose(const fieldcal_corrector* c, const double in_pos[3], const double in_quat[4],
                          double out_pos[3], double out_quat[4]) {
  if (!c || !in_pos || !in_quat || !out_pos || !out_quat) return 1;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(in_pos[k])) return 2;
  double n2 = 0;
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(in_quat[k])) return 2;
    n2 += in_quat[k] * in_quat[k];
  }
  if (!(n2 > 1e-12)) return 2;
  c->corrector.correctPose(in_pos, in_quat, out_pos, out_quat);
  return 0;
}

int fieldcal_quality(const fieldcal_corrector* c, const double in[3], double* outside,
                     double* jacobian_det, int* fold) {
  if (!c || !in) return 1;
  if (!(std::isfinite(in[0]) && std::isfinite(in[1]) && std::isfinite(in[2]))) return 2;
  auto* m = const_cast<fieldcal_corrector*>(c);  // the lazily built hull is logically const
  try {
    std::call_once(m->trustOnce, [m] { m->trust = std::make_unique<fieldcal::TrustEstimator>(m->corrector); });
  } catch (...) {
    return 3;
  }
  fieldcal::ReadingQuality q = m->trust->assess(in);
  if (outside) *outside = q.outsideDistance;
  if (jacobian_det) *jacobian_det = q.jacobianDet;
  if (fold) *fold = q.fold ? 1 : 0;
  return 0;
}

int fieldcal_has_orientation(const fieldcal_corrector* c) {
  return c && c->corrector.hasOrientation() ? 1 : 0;
}

int fieldcal_correct_batch(const fieldcal_corrector* c, const double* in, double* out, size_t n) {
  if (!c || (n > 0 && (!in || !out))) return 1;
  for (size_t i = 0; i < 3 * n; ++i)
    if (!std::isfinite(in[i])) return 2;
  try {
    c->corrector.correctBatch(in, out, n, 0);
  } catch (...) {
    return 3;
  }
  return 0;
}

size_t fieldcal_center_count(const fieldcal_corrector* c) { return c ? c->corrector.centerCount() : 0; }

const char* fieldcal_units(const fieldcal_corrector* c) { return c ? fieldcal::unitName(c->unit) : ""; }

const char* fieldcal_version(void) { return FIELDCAL_VERSION_STRING; }

void fieldcal_close(fieldcal_corrector* c) { delete c; }

}  // extern "C"
