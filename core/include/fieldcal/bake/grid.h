/// \file
/// The regular grid a table is baked on: an origin, one step for every axis, and the
/// number of points per axis; point (i, j, k) is origin + step * (i, j, k), stored with i
/// varying fastest.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>

namespace fieldcal::bake {

/// The most points a baked table may have: 1 000 000 (100^3). The files are 24 MB (.mha,
/// doubles) and about 250 MB (calib.asc, 15 numbers a row) there; the baker holds about
/// 150 bytes per point (positions, values, rotations) and the file's bytes (measured:
/// 220 MB peak for a 593 000-point calib.asc).
inline constexpr std::size_t kMaxBakePoints = 1000000;

/// An axis-aligned box.
struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  ///< lower corner
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();  ///< upper corner
};

/// A regular grid with the same step along every axis.
struct Grid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< point (0, 0, 0)
  double step = 1.0;                                  ///< spacing, > 0
  std::array<int, 3> dims = {2, 2, 2};                ///< points per axis, >= 2

  /// dims[0] * dims[1] * dims[2].
  std::size_t count() const { return std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]); }
  /// Position of point (i, j, k) in the stored order (i fastest).
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * std::size_t(k));
  }
  /// Point (i, j, k).
  Eigen::Vector3d point(int i, int j, int k) const { return origin + step * Eigen::Vector3d(i, j, k); }
  /// The last point (dims - 1 along every axis).
  Eigen::Vector3d upper() const { return point(dims[0] - 1, dims[1] - 1, dims[2] - 1); }
};

/// The grid from box.lo with `step` that covers the box (its last point is at or beyond
/// box.hi on every axis; at least 2 points per axis). Throws Error when the step is not
/// positive and finite, the box is not finite, or the grid would have more than
/// `maxPoints` points (saying how many and which step would do).
Grid gridOverBox(const Box& box, double step, std::size_t maxPoints = kMaxBakePoints);

/// The box grown by `margin` on every side (margin >= 0).
Box grow(const Box& box, double margin);

}  // namespace fieldcal::bake
