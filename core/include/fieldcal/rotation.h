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
// Angle between two orientations, radians in [0, pi].
double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
// A mean rotation (normalised sign-aligned quaternion sum; the chordal L2 mean's usual
// approximation), used as the chart's centre so rotation vectors stay far from the
// 180-degree cut even when the orientation error itself is near 180 degrees.
Eigen::Quaterniond meanRotation(const std::vector<Eigen::Quaterniond>& qs);

}  // namespace fieldcal
