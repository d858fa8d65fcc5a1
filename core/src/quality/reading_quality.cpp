#include "fieldcal/quality/reading_quality.h"

#include "fieldcal/base/convex_hull.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace fieldcal {

TrustEstimator::TrustEstimator(const Corrector& corrector) : corrector_(corrector) {
  const auto& c = corrector.model().centers;
  convexHullPlanes(c, normals_, offsets_);
  Eigen::Vector3d lo = c.front(), hi = c.front();
  for (const auto& q : c) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  step_ = std::max(1e-9, 1e-4 * (hi - lo).norm());
}

ReadingQuality TrustEstimator::assess(const double in[3]) const noexcept {
  ReadingQuality q;
  Eigen::Vector3d p(in[0], in[1], in[2]);
  double outside = -std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < normals_.size(); ++f) outside = std::max(outside, normals_[f].dot(p) - offsets_[f]);
  q.outsideDistance = normals_.empty() ? 0.0 : std::max(0.0, outside);
  // Jacobian by central differences of the real corrector (any kernel, any tail).
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d a = p, b = p;
    a[k] += step_;
    b[k] -= step_;
    J.col(k) = (corrector_.correct(a) - corrector_.correct(b)) / (2 * step_);
  }
  q.jacobianDet = J.determinant();
  q.fold = !(q.jacobianDet > kFoldMinDet && q.jacobianDet < kFoldMaxDet);
  return q;
}

}  // namespace fieldcal
