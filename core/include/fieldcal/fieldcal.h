/* fieldcal C API: load a calibration file and correct tracker readings from any
 * language with a C FFI. No exception crosses this interface; every function is safe to
 * call from several threads on the same corrector once it is open. */
#ifndef FIELDCAL_FIELDCAL_H
#define FIELDCAL_FIELDCAL_H

#include <stddef.h>

#include "fieldcal/fieldcal_export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fieldcal_corrector fieldcal_corrector;

/* Opens and verifies a calibration file. On failure returns NULL and, when err is not
 * NULL, writes a NUL-terminated message of at most errlen bytes. */
FIELDCAL_EXPORT fieldcal_corrector* fieldcal_open(const char* path, char* err, size_t errlen);

/* Corrects one reading (tracker space, the calibration's units). in and out may alias.
 * Returns 0 on success, non-zero when an argument is NULL or the input is not finite. */
FIELDCAL_EXPORT int fieldcal_correct(const fieldcal_corrector* c, const double in[3],
                                  double out[3]);

/* Corrects a pose: the position as fieldcal_correct, the orientation (unit quaternion
 * w,x,y,z, Hamilton, rotating sensor-frame vectors into the tracker frame) by the
 * interpolated orientation error: q_out = G(p) q_in. Without an orientation model in the
 * calibration (see fieldcal_has_orientation) the quaternion is copied through. Returns 0
 * on success, non-zero for NULL arguments, non-finite input or a zero quaternion. */
FIELDCAL_EXPORT int fieldcal_correct_pose(const fieldcal_corrector* c, const double in_pos[3],
                                       const double in_quat[4], double out_pos[3],
                                       double out_quat[4]);

/* Trust of a correction at a reading: *outside = distance beyond the convex hull of the
 * snapshot's measured nodes (0 inside; calibration units), *jacobian_det = determinant
 * of the correction's Jacobian, *fold = 1 where the map is not one-to-one (det <= 0.2
 * or >= 5). Any output pointer may be NULL. Returns 0 on success. */
FIELDCAL_EXPORT int fieldcal_quality(const fieldcal_corrector* c, const double in[3],
                                  double* outside, double* jacobian_det, int* fold);

/* 1 when the calibration corrects orientations, else 0. */
FIELDCAL_EXPORT int fieldcal_has_orientation(const fieldcal_corrector* c);

/* Corrects n readings stored as x,y,z triples. Returns 0 on success. */
FIELDCAL_EXPORT int fieldcal_correct_batch(const fieldcal_corrector* c, const double* in,
                                        double* out, size_t n);

/* Number of centres, and the calibration's length unit ("cm", "in", ...). */
FIELDCAL_EXPORT size_t fieldcal_center_count(const fieldcal_corrector* c);
FIELDCAL_EXPORT const char* fieldcal_units(const fieldcal_corrector* c);

/* Library version string, e.g. "0.1.0". */
FIELDCAL_EXPORT const char* fieldcal_version(void);

/* Frees a corrector; NULL is allowed. */
FIELDCAL_EXPORT void fieldcal_close(fieldcal_corrector* c);

#ifdef __cplusplus
}
#endif

#endif /* FIELDCAL_FIELDCAL_H */
