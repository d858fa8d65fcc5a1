// Rotations as unit quaternions (Hamilton convention, rotating sensor-frame vectors into
// the tracker frame) and rotation vectors, the chart in which the orientation error field
// is interpolated.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace fieldcal {

// Rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion.
Eigen::Vector3d rotationLog(const Eigen::Quaterniond& q);
// Unit quaternion of a rotation vector (w >= 0).
Eigen::Quaterniond rotationExp(const Eigen::Vector3d& v);
// The orientation error of a reading, G = R_true R_measured^T (docs/METHOD.md "Orientation": the rotation
// that takes the measured orientation to the true one), as a rotation vector (axis *
// angle, radians). The GUI draws these at the nodes.
Eigen::Vector3d orientationError(const Eigen::Quaterniond& measured, const Eigen::Quaterniond& truth);

// Angle between two orientations, radians in [0, pi].
double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
// A mean rotation (normalised sign-aligned quaternion sum; the chordal L2 mean's usual
// approximation), used as the chart's centre so rotation vectors stay far from the
// 180-degree cut even when the orientation error itself is near 180 degrees.
Eigen::Quaterniond meanRotation(const std::vector<Eigen::Quaterniond>& qs);

}  // namespace fieldcal
