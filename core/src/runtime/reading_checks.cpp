#include "fieldcal/runtime/reading_checks.h"

#include <algorithm>
#include <cmath>

namespace fieldcal {

double maxReadingCoordinate(Unit unit) { return kMaxReadingMetres / unitInMetres(unit); }

ReadingCheck checkPosition(const double position[3], Unit unit) {
  const double bound = maxReadingCoordinate(unit);
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(position[k])) return {ReadingProblem::NonFinitePosition, k};
  for (int k = 0; k < 3; ++k)
    if (std::abs(position[k]) > bound) return {ReadingProblem::PositionOutOfRange, k};
  return {};
}

ReadingCheck checkPosition(const double position[3]) { return checkPosition(position, Unit::Millimetre); }

ReadingCheck checkPose(const double position[3], const double quaternion[4], Unit unit) {
  if (ReadingCheck c = checkPosition(position, unit); !c) return c;
  double scale = 0;
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(quaternion[k])) return {ReadingProblem::NonFiniteOrientation, k};
    scale = std::max(scale, std::abs(quaternion[k]));
  }
  // The norm, computed without overflow (a component of 1e200 squares to infinity).
  double n2 = 0;
  if (scale > 0)
    for (int k = 0; k < 4; ++k) n2 += (quaternion[k] / scale) * (quaternion[k] / scale);
  const double norm = scale * std::sqrt(n2);
  // The threshold the corrector's normalisation needs (a norm above 1e-6).
  if (!(norm > kMinQuaternionNorm)) return {ReadingProblem::ZeroOrientation, 0};
  if (!(norm <= kMaxQuaternionNorm)) return {ReadingProblem::OrientationOutOfRange, 0};
  return {};
}

ReadingCheck checkPose(const double position[3], const double quaternion[4]) {
  return checkPose(position, quaternion, Unit::Millimetre);
}

ReadingCheck checkCorrected(const double* values, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(values[k])) return {ReadingProblem::NonFiniteCorrection, k};
  return {};
}

const char* readingProblemText(ReadingProblem problem) {
  switch (problem) {
    case ReadingProblem::None: return "";
    case ReadingProblem::NonFinitePosition: return "position is not finite";
    case ReadingProblem::NonFiniteOrientation: return "orientation quaternion is not finite";
    case ReadingProblem::ZeroOrientation: return "orientation quaternion is zero";
    case ReadingProblem::PositionOutOfRange:
      return "position is beyond any tracker's range (|coordinate| over 1e6 m)";
    case ReadingProblem::OrientationOutOfRange:
      return "orientation quaternion is too long (length over 1e6)";
    case ReadingProblem::NonFiniteCorrection: return "the correction is not finite";
  }
  return "";
}

}  // namespace fieldcal
