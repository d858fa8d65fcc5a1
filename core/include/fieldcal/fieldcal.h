/** \file fieldcal.h
 * \brief The fieldcal C API: load a calibration file and correct tracker readings from any
 * language with a C FFI.
 *
 * No exception crosses this interface. Once a corrector is open, every function may be
 * called on it from several threads at once; fieldcal_close must not race with them.
 * Lengths are in the calibration's units (fieldcal_units); the file format is described
 * in docs/FORMATS.md.
 *
 * A tracker loop opens a calibration once, corrects each reading, and closes it:
 * \code
 * #include <fieldcal/fieldcal.h>
 * #include <stdio.h>
 *
 * int correct_one(const char* path, const double reading[3], double corrected[3]) {
 *   char err[512];
 *   fieldcal_corrector* c = fieldcal_open(path, err, sizeof err);
 *   if (!c) {
 *     fprintf(stderr, "cannot load %s: %s\n", path, err);
 *     return -1;
 *   }
 *   int status = fieldcal_correct(c, reading, corrected);
 *   if (status == FIELDCAL_ERROR_INVALID_READING)
 *     fprintf(stderr, "reading skipped: not a finite position\n");
 *   else if (status != FIELDCAL_OK)
 *     fprintf(stderr, "fieldcal_correct failed (status %d)\n", status);
 *   fieldcal_close(c);
 *   return status == FIELDCAL_OK ? 0 : -1;
 * }
 * \endcode
 */
#ifndef FIELDCAL_FIELDCAL_H
#define FIELDCAL_FIELDCAL_H

#include <stddef.h>

#include "fieldcal/fieldcal_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** \brief What a correcting call returns: FIELDCAL_OK, or why it did nothing.
 *
 * The values are part of the ABI and never change; the functions return them as int. */
typedef enum fieldcal_status {
  /** The call succeeded and wrote its outputs. */
  FIELDCAL_OK = 0,
  /** The corrector or a required input or output pointer was NULL. */
  FIELDCAL_ERROR_NULL_ARGUMENT = 1,
  /** A reading cannot be corrected: a coordinate or quaternion component is NaN or
   * infinite; a coordinate is beyond any tracker's range (|coordinate| over 10^6 m,
   * converted to the calibration's units: 10^9 mm, 10^8 cm, 10^6 m, about 3.9e7 in,
   * 3.3e6 ft); the quaternion's length is not between 1e-6 and 1e6 (zero, or so long it
   * cannot be normalised); or the correction itself came out NaN or infinite. Never NaN
   * with FIELDCAL_OK. The outputs are not written (fieldcal_correct_batch: see there). */
  FIELDCAL_ERROR_INVALID_READING = 2,
  /** The library could not complete the call (out of memory, no thread could be started).
   * The outputs may be partly written. */
  FIELDCAL_ERROR_INTERNAL = 3
} fieldcal_status;

/** \brief An open calibration, ready to correct readings. Opaque. */
typedef struct fieldcal_corrector fieldcal_corrector;

/**
 * \brief Opens and verifies a calibration file.
 *
 * The file is checked as the tools check it (format, version, sizes, finite numbers, and
 * that the mapping reproduces its own node values).
 * \param path   the calibration file (JSON, docs/FORMATS.md).
 * \param err    where to write a NUL-terminated message: "" on success, the reason (with
 *               the file name) on failure; may be NULL.
 * \param errlen the size of err in bytes; a longer message is truncated.
 * \return the corrector, to be freed with fieldcal_close; NULL on failure.
 */
FIELDCAL_EXPORT fieldcal_corrector* fieldcal_open(const char* path, char* err, size_t errlen);

/**
 * \brief Corrects one position reading.
 * \param c   an open corrector.
 * \param in  the reading x, y, z in tracker space, in the calibration's units.
 * \param out the corrected position; may alias in.
 * \return a fieldcal_status: FIELDCAL_OK, FIELDCAL_ERROR_NULL_ARGUMENT, or
 *         FIELDCAL_ERROR_INVALID_READING when a coordinate is not finite or out of range,
 *         or the correction is not finite (out is then not written).
 */
FIELDCAL_EXPORT int fieldcal_correct(const fieldcal_corrector* c, const double in[3],
                                     double out[3]);

/**
 * \brief Corrects a pose: a position and an orientation.
 *
 * The position is corrected as by fieldcal_correct. The orientation (a quaternion w, x,
 * y, z, Hamilton convention, rotating sensor-frame vectors into the tracker frame; any
 * length from 1e-6 to 1e6, it is normalised) is corrected by the interpolated orientation error:
 * q_out = G(p) q_in. Without an orientation model in the calibration (see
 * fieldcal_has_orientation) the normalised quaternion is passed through.
 * \param c        an open corrector.
 * \param in_pos   the position x, y, z, in the calibration's units.
 * \param in_quat  the orientation w, x, y, z.
 * \param out_pos  the corrected position.
 * \param out_quat the corrected orientation, a unit quaternion.
 * \return a fieldcal_status: FIELDCAL_OK, FIELDCAL_ERROR_NULL_ARGUMENT, or
 *         FIELDCAL_ERROR_INVALID_READING for a non-finite or out-of-range value, a
 *         quaternion too short or too long, or a correction that is not finite.
 */
FIELDCAL_EXPORT int fieldcal_correct_pose(const fieldcal_corrector* c, const double in_pos[3],
                                          const double in_quat[4], double out_pos[3],
                                          double out_quat[4]);

/**
 * \brief How far a correction at a reading can be trusted.
 *
 * The first call builds the convex hull of the snapshot's measured nodes (then cached).
 * \param c            an open corrector.
 * \param in           the reading x, y, z, in the calibration's units.
 * \param outside      the distance beyond the hull of the measured nodes (0 inside; in
 *                     the calibration's units): beyond it the correction extrapolates.
 * \param jacobian_det the determinant of the correction's Jacobian at the reading.
 * \param fold         1 where the map is not one-to-one (det <= 0.2 or >= 5), else 0.
 * Any of outside, jacobian_det and fold may be NULL.
 * \return a fieldcal_status: FIELDCAL_OK, FIELDCAL_ERROR_NULL_ARGUMENT (c or in),
 *         FIELDCAL_ERROR_INVALID_READING (a coordinate not finite or out of range, or an
 *         outside distance or determinant that is not finite; nothing written), or
 *         FIELDCAL_ERROR_INTERNAL when the hull could not be built.
 */
FIELDCAL_EXPORT int fieldcal_quality(const fieldcal_corrector* c, const double in[3],
                                     double* outside, double* jacobian_det, int* fold);

/**
 * \brief Whether the calibration corrects orientations.
 * \param c an open corrector, or NULL.
 * \return 1 when it has an orientation model, else 0 (also for NULL).
 */
FIELDCAL_EXPORT int fieldcal_has_orientation(const fieldcal_corrector* c);

/**
 * \brief Corrects n position readings at once, on all cores for large n.
 *
 * Every reading is checked before any is corrected.
 * \param c   an open corrector.
 * \param in  n readings stored as x, y, z triples (3 n doubles).
 * \param out the n corrected triples; may alias in.
 * \param n   the number of readings; with 0, in and out may be NULL.
 * \return a fieldcal_status: FIELDCAL_OK, FIELDCAL_ERROR_NULL_ARGUMENT,
 *         FIELDCAL_ERROR_INVALID_READING when any coordinate is not finite or out of
 *         range (nothing is written), or when a correction came out not finite (then out
 *         has been written and must not be used), or FIELDCAL_ERROR_INTERNAL.
 */
FIELDCAL_EXPORT int fieldcal_correct_batch(const fieldcal_corrector* c, const double* in,
                                           double* out, size_t n);

/**
 * \brief The number of centres (measured nodes) of the calibration's model.
 * \param c an open corrector, or NULL.
 * \return the number of centres; 0 for NULL.
 */
FIELDCAL_EXPORT size_t fieldcal_center_count(const fieldcal_corrector* c);

/**
 * \brief The calibration's length unit.
 * \param c an open corrector, or NULL.
 * \return "mm", "cm", "m", "in" or "ft" (a static string); "" for NULL.
 */
FIELDCAL_EXPORT const char* fieldcal_units(const fieldcal_corrector* c);

/**
 * \brief The library's version.
 * \return a static string, e.g. "0.1.0".
 */
FIELDCAL_EXPORT const char* fieldcal_version(void);

/**
 * \brief Frees a corrector.
 *
 * What is guaranteed: fieldcal_close(NULL) does nothing; closing a pointer that is not an
 * open corrector (one already closed, or one fieldcal_open never returned) does nothing
 * either: the library keeps the set of open correctors and looks the pointer up there,
 * without reading the memory it points to. So a second close of the same handle is
 * harmless. What is not: if fieldcal_open has since returned the same address for a new
 * corrector (freed memory may be reused), a stale close closes that new corrector. Every
 * other function takes the handle as it is: using a closed handle with them is undefined.
 * \param c the corrector to free; NULL is allowed (nothing happens).
 */
FIELDCAL_EXPORT void fieldcal_close(fieldcal_corrector* c);

#ifdef __cplusplus
}
#endif

#endif /* FIELDCAL_FIELDCAL_H */
