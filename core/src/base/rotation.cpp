#include "fieldcal/base/rotation.h"

#include <cmath>

namespace fieldcal {

Eigen::Vector3d rotationLog(const Eigen::Quaterniond& qIn) {
  Eigen::Quaterniond q = qIn.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // same rotation, angle <= pi
  Eigen::Vector3d v = q.vec();
  double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order: angle ~ 2|v|
  double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

Eigen::Quaterniond rotationExp(const Eigen::Vector3d& v) {
  double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  Eigen::Vector3d axis = v / angle;
  double h = 0.5 * angle;
  Eigen::Quaterniond q(std::cos(h), 0, 0, 0);
  q.vec() = axis * std::sin(h);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

Eigen::Vector3d orientationError(const Eigen::Quaterniond& measured, const Eigen::Quaterniond& truth) {
  return rotationLog(truth.normalized() * measured.normalized().conjugate());
}

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // atan2 of the relative rotation's parts: accurate near zero, where acos(dot) loses
  // half the digits (acos(1 - eps) = 2e-8).
  Eigen::Quaterniond r = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(r.vec().norm(), std::abs(r.w()));
}

Eigen::Quaterniond meanRotation(const std::vector<Eigen::Quaterniond>& qs) {
  if (qs.empty()) return Eigen::Quaterniond::Identity();
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  const Eigen::Vector4d first = qs.front().coeffs();
  for (const auto& q : qs) {
    Eigen::Vector4d c = q.coeffs();
    sum += c.dot(first) < 0 ? Eigen::Vector4d(-c) : c;
  }
  if (sum.norm() < 1e-12) return qs.front().normalized();
  Eigen::Quaterniond m;
  m.coeffs() = sum.normalized();
  return m;
}

}  // namespace fieldcal
