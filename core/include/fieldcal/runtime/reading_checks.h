// In-tree (not installed): the checks a reading passes before it is corrected, and the
// check of what the correction gave, shared by the C API (fieldcal.h) and `fieldcal-cli
// correct`, so both refuse the same readings and say why in the same words.
//
// Finite in, finite out, or a clear error: a reading is refused when a coordinate is not
// finite or lies beyond any tracker's range, |coordinate| > kMaxReadingMetres (10^6 m,
// converted to the calibration's units: 10^9 mm, 10^8 cm, 10^6 m, ...), and a quaternion
// when a component is not finite or its length is not between kMinQuaternionNorm and
// kMaxQuaternionNorm. Within these bounds no squared distance or norm overflows, but a
// caller still checks the correction with checkCorrected before reporting success.
#pragma once

#include "fieldcal/base/units.h"

namespace fieldcal {

// No electromagnetic tracker measures beyond a few metres; a million metres is far past
// any range, and far below where the kernels' squared distances overflow (about 1e154).
constexpr double kMaxReadingMetres = 1e6;
// A quaternion's length must lie in [kMinQuaternionNorm, kMaxQuaternionNorm] (the
// corrector normalises it; a length of 1e200 would overflow to a zero quaternion).
constexpr double kMinQuaternionNorm = 1e-6;
constexpr double kMaxQuaternionNorm = 1e6;

enum class ReadingProblem {
  None,
  NonFinitePosition,        // a coordinate is NaN or infinite
  NonFiniteOrientation,     // a quaternion component is NaN or infinite
  ZeroOrientation,          // the quaternion is (nearly) zero: it has no direction
  PositionOutOfRange,       // |coordinate| > kMaxReadingMetres (in the calibration's units)
  OrientationOutOfRange,    // the quaternion's length is above kMaxQuaternionNorm
  NonFiniteCorrection,      // the correction came out NaN or infinite
};

struct ReadingCheck {
  ReadingProblem problem = ReadingProblem::None;
  // The offending component: 0..2 for x,y,z; 0..3 for w,x,y,z of the quaternion (0 for
  // a zero or too long quaternion); for NonFiniteCorrection, 0..2 for the corrected
  // x,y,z and 3..6 for the corrected w,x,y,z.
  int component = 0;
  explicit operator bool() const { return problem == ReadingProblem::None; }
};

// The largest |coordinate| accepted, in `unit` (kMaxReadingMetres converted).
double maxReadingCoordinate(Unit unit);

// A position x,y,z, in the calibration's units `unit`. Without a unit the bound is the
// most lenient one (10^9, as for millimetres), for callers that do not know the unit.
ReadingCheck checkPosition(const double position[3], Unit unit);
ReadingCheck checkPosition(const double position[3]);
// A pose: the position, then the orientation quaternion w,x,y,z (any length in
// [kMinQuaternionNorm, kMaxQuaternionNorm]: the corrector normalises it).
ReadingCheck checkPose(const double position[3], const double quaternion[4], Unit unit);
ReadingCheck checkPose(const double position[3], const double quaternion[4]);

// The result of a correction: `n` values (3 for a position, 7 for a position and a
// quaternion) must all be finite; NonFiniteCorrection names the first that is not.
ReadingCheck checkCorrected(const double* values, int n);

// What is wrong, in one phrase: "position is not finite", ...; empty for None.
const char* readingProblemText(ReadingProblem problem);

}  // namespace fieldcal
