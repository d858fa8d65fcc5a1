// Convex hull face planes by an incremental hull (see convex_hull.h).
#include "fieldcal/base/convex_hull.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace fieldcal {

namespace {
struct Face {
  std::array<int, 3> v;  // counter-clockwise seen from outside
  Eigen::Vector3d n;
  double d;
  bool alive = true;
};

Face makeFace(const std::vector<Eigen::Vector3d>& p, int a, int b, int c) {
  Face f;
  f.v = {a, b, c};
  Eigen::Vector3d n = (p[size_t(b)] - p[size_t(a)]).cross(p[size_t(c)] - p[size_t(a)]);
  double len = n.norm();
  f.n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  f.d = f.n.dot(p[size_t(a)]);
  return f;
}

// The hull of coplanar points as a flat slab: the in-plane edges of their 2D convex hull
// (Andrew's monotone chain) and the plane itself from both sides, so that a reading off
// the plane is outside by its distance from the plane.
void planarHullPlanes(const std::vector<Eigen::Vector3d>& p, const Eigen::Vector3d& normal,
                      std::vector<Eigen::Vector3d>& normals, std::vector<double>& offsets) {
  Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Eigen::Vector2d> q;
  q.reserve(p.size());
  for (const auto& x : p) q.emplace_back(u.dot(x), v.dot(x));
  std::sort(q.begin(), q.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * q.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  for (std::size_t i = q.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  hull.resize(k - 1);  // counter-clockwise; the last point repeats the first
  if (hull.size() < 3) return;
  const double d = normal.dot(p.front());
  normals.push_back(normal);
  offsets.push_back(d);
  normals.push_back(-normal);
  offsets.push_back(-d);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    Eigen::Vector2d out(b.y() - a.y(), a.x() - b.x());  // right of a->b: outside for CCW
    if (!(out.norm() > 0)) continue;
    out.normalize();
    Eigen::Vector3d n3 = out.x() * u + out.y() * v;
    normals.push_back(n3);
    offsets.push_back(n3.dot(a.x() * u + a.y() * v));
  }
}
}  // namespace

// Incremental convex hull: start from a non-degenerate tetrahedron, add each point that
// lies outside, replacing the faces it sees by a fan to their horizon.
void convexHullPlanes(const std::vector<Eigen::Vector3d>& p, std::vector<Eigen::Vector3d>& normals,
                      std::vector<double>& offsets) {
  normals.clear();
  offsets.clear();
  const int n = int(p.size());
  if (n < 4) return;
  Eigen::Vector3d lo = p[0], hi = p[0];
  for (const auto& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double eps = 1e-9 * std::max(1.0, (hi - lo).norm());
  // Initial tetrahedron: extreme in x, farthest from it, farthest from the line, from the plane.
  int i0 = 0, i1 = -1, i2 = -1, i3 = -1;
  for (int i = 0; i < n; ++i)
    if (p[size_t(i)].x() < p[size_t(i0)].x()) i0 = i;
  double best = 0;
  for (int i = 0; i < n; ++i)
    if (double d = (p[size_t(i)] - p[size_t(i0)]).norm(); d > best) best = d, i1 = i;
  if (i1 < 0) return;
  best = 0;
  Eigen::Vector3d dir = (p[size_t(i1)] - p[size_t(i0)]).normalized();
  for (int i = 0; i < n; ++i)
    if (double d = (p[size_t(i)] - p[size_t(i0)]).cross(dir).norm(); d > best) best = d, i2 = i;
  if (best <= eps) return;
  best = 0;
  Eigen::Vector3d pn = (p[size_t(i1)] - p[size_t(i0)]).cross(p[size_t(i2)] - p[size_t(i0)]).normalized();
  for (int i = 0; i < n; ++i)
    if (double d = std::abs(pn.dot(p[size_t(i)] - p[size_t(i0)])); d > best) best = d, i3 = i;
  if (best <= eps) {  // coplanar: a flat slab
    planarHullPlanes(p, pn, normals, offsets);
    return;
  }
  std::vector<Face> faces;
  Eigen::Vector3d centroid = (p[size_t(i0)] + p[size_t(i1)] + p[size_t(i2)] + p[size_t(i3)]) / 4;
  auto addOriented = [&](int a, int b, int c) {
    Face f = makeFace(p, a, b, c);
    if (f.n.dot(centroid) - f.d > 0) f = makeFace(p, a, c, b);  // point outward
    faces.push_back(f);
  };
  addOriented(i0, i1, i2);
  addOriented(i0, i1, i3);
  addOriented(i0, i2, i3);
  addOriented(i1, i2, i3);
  for (int i = 0; i < n; ++i) {
    if (i == i0 || i == i1 || i == i2 || i == i3) continue;
    const Eigen::Vector3d& q = p[size_t(i)];
    std::vector<std::size_t> visible;
    for (std::size_t f = 0; f < faces.size(); ++f)
      if (faces[f].alive && faces[f].n.dot(q) - faces[f].d > eps) visible.push_back(f);
    if (visible.empty()) continue;
    // Horizon: directed edges of visible faces whose reverse is not on a visible face.
    std::map<std::pair<int, int>, int> edges;
    for (std::size_t f : visible) {
      const auto& v = faces[f].v;
      for (int k = 0; k < 3; ++k) ++edges[{v[size_t(k)], v[size_t((k + 1) % 3)]}];
      faces[f].alive = false;
    }
    for (const auto& [e, count] : edges) {
      (void)count;
      if (edges.count({e.second, e.first})) continue;
      Face f = makeFace(p, e.first, e.second, i);
      faces.push_back(f);
    }
  }
  for (const auto& f : faces)
    if (f.alive && f.n.squaredNorm() > 0.5) {
      normals.push_back(f.n);
      offsets.push_back(f.d);
    }
}

}  // namespace fieldcal
