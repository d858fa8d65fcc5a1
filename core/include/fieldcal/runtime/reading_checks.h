// In-tree (not installed): the checks a reading passes before it is corrected, shared by
// the C API (fieldcal.h) and `fieldcal-cli correct`, so both refuse the same readings and
// say why in the same words.
#pragma once

namespace fieldcal {

enum class ReadingProblem {
  None,
  NonFinitePosition,     // a coordinate is NaN or infinite
  NonFiniteOrientation,  // a quaternion component is NaN or infinite
  ZeroOrientation,       // the quaternion is (nearly) zero: it has no direction
};

struct ReadingCheck {
  ReadingProblem problem = ReadingProblem::None;
  // The offending component: 0..2 for x,y,z; 0..3 for w,x,y,z of the quaternion (0 for
  // a zero quaternion).
  int component = 0;
  explicit operator bool() const { return problem == ReadingProblem::None; }
};

// A position x,y,z, in the calibration's units.
ReadingCheck checkPosition(const double position[3]);
// A pose: the position, then the orientation quaternion w,x,y,z (any non-zero length: the
// corrector normalises it).
ReadingCheck checkPose(const double position[3], const double quaternion[4]);

// What is wrong, in one phrase: "position is not finite", ...; empty for None.
const char* readingProblemText(ReadingProblem problem);

}  // namespace fieldcal
