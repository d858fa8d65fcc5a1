// The paper's accuracy metric (§4.1): along a straight line, two coordinates of the
// corrected points should equal known constants; a sample's deviation is its distance
// from the true line in those two coordinates. Accuracy is the largest deviation.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fieldcal/io/tracks.h"

namespace fieldcal {

class Corrector;

struct DeviationStats {
  double max = 0.0;
  double rms = 0.0;
  double mean = 0.0;
};

struct LineEvaluation {
  std::string name;
  int axis = 0;
  std::size_t samples = 0;
  DeviationStats before;  // raw tracker readings
  DeviationStats after;   // corrected readings
  // Angular error (degrees) against the true orientation, when the track has both.
  std::optional<DeviationStats> angleBefore, angleAfter;
};

struct TrackEvaluation {
  std::vector<LineEvaluation> lines;
  std::size_t samples = 0;
  DeviationStats before;
  DeviationStats after;
  std::optional<DeviationStats> angleBefore, angleAfter;  // degrees
};

// Deviation of a point from its sample's true line (distance in the two fixed coordinates).
double lineDeviation(const Eigen::Vector3d& p, const TrackSample& sample, int axis);

// Evaluates raw and corrected deviations. A null corrector means "no correction"
// (after == before).
TrackEvaluation evaluateTracks(const Corrector* corrector, const TrackSet& tracks);

}  // namespace fieldcal
