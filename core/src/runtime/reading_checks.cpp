#include "fieldcal/runtime/reading_checks.h"

#include <cmath>

namespace fieldcal {

ReadingCheck checkPosition(const double position[3]) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(position[k])) return {ReadingProblem::NonFinitePosition, k};
  return {};
}

ReadingCheck checkPose(const double position[3], const double quaternion[4]) {
  if (ReadingCheck c = checkPosition(position); !c) return c;
  double n2 = 0;
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(quaternion[k])) return {ReadingProblem::NonFiniteOrientation, k};
    n2 += quaternion[k] * quaternion[k];
  }
  // The threshold the corrector's normalisation needs (a norm above 1e-6).
  if (!(n2 > 1e-12)) return {ReadingProblem::ZeroOrientation, 0};
  return {};
}

const char* readingProblemText(ReadingProblem problem) {
  switch (problem) {
    case ReadingProblem::None: return "";
    case ReadingProblem::NonFinitePosition: return "position is not finite";
    case ReadingProblem::NonFiniteOrientation: return "orientation quaternion is not finite";
    case ReadingProblem::ZeroOrientation: return "orientation quaternion is zero";
  }
  return "";
}

}  // namespace fieldcal
