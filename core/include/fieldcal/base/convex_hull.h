// Convex hull of a point set as face planes: the fit uses it to tell interior nodes from
// those on the hull, the trust estimate to measure how far a reading lies outside.
// Geometry only, so it sits below both.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fieldcal {

// Convex hull faces (outward unit normal, offset) of a point set. Coplanar points give a
// flat slab: the plane from both sides and the edges of their hull in the plane, so a
// point off the plane is outside by its distance from it. Empty when the points are
// (nearly) collinear.
void convexHullPlanes(const std::vector<Eigen::Vector3d>& points,
                      std::vector<Eigen::Vector3d>& normals, std::vector<double>& offsets);

}  // namespace fieldcal
