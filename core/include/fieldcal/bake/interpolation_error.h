/// \file
/// How far a baked table, interpolated the way its runtime interpolates it, is from the
/// calibration itself, at points between the grid's points inside the nodes' hull.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "fieldcal/bake/field.h"
#include "fieldcal/bake/table.h"

namespace fieldcal::bake {

/// The result of estimateError, in output units.
struct InterpolationError {
  std::size_t samples = 0;  ///< points compared (inside the hull)
  double max = 0.0;         ///< largest |table(q) - f(q)|
  double rms = 0.0;         ///< root mean square of the same
  Eigen::Vector3d maxAt = Eigen::Vector3d::Zero();  ///< the reading q where the max is
  const char* method = "";  ///< "trilinear" or "opencover"
};

/// The 7 points between the points of every cell of `grid`: the three edge midpoints,
/// three face centres and the centre next to the cell's lower corner (offsets with
/// components 0 or 1/2, all but (0, 0, 0)).
std::vector<Eigen::Vector3d> refinedSamples(const Grid& grid);

/// Trilinear interpolation of per-point `values` on `grid` at q (the cell containing q,
/// clamped to the grid's cells: extrapolates linearly outside).
Eigen::Vector3d interpolateTrilinear(const Grid& grid, const std::vector<Eigen::Vector3d>& values,
                                     const Eigen::Vector3d& q);

/// What OpenCOVER's VRTracker::interpolate returns for the reading `q` from a Covise
/// table: the interior row whose reading is nearest q (searched within 2 points of the
/// grid point nearest `trueGuess`, which is where OpenCOVER's global search ends when the
/// table does not fold), the first of its 8 neighbouring cells whose 6 face planes (each
/// through 3 corner readings) enclose q, else the last one tried, and along every axis
/// the true coordinate linear in the ratio of q's distances to the two planes.
Eigen::Vector3d interpolateOpenCover(const Table& table, const Eigen::Vector3d& q, const Eigen::Vector3d& trueGuess);

/// The error of `table` against `field`: trilinear (VrJuggler, Mha: the table's own
/// refinedSamples) or OpenCOVER's scheme (Covise: refinedSamples of a grid with the
/// table's step over `readingBox`, the nodes' readings' bounds), at the samples inside
/// the nodes' hull.
InterpolationError estimateError(const Table& table, const FrameField& field, const Box& readingBox,
                                 unsigned threads = 0);

}  // namespace fieldcal::bake
