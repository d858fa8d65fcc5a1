#include "fieldcal/sim/dipole.h"

namespace fieldcal::sim {

Eigen::Matrix3d dipoleTensor(const Eigen::Vector3d& offset) {
  const double r2 = offset.squaredNorm();
  const double r = std::sqrt(r2);
  const double r3 = r2 * r;
  const Eigen::Vector3d u = offset / r;
  return (3.0 * u * u.transpose() - Eigen::Matrix3d::Identity()) / r3;
}

Eigen::Vector3d dipoleField(const Eigen::Vector3d& moment, const Eigen::Vector3d& offset) {
  return kMu0Over4Pi * (dipoleTensor(offset) * moment);
}

Eigen::Matrix3d dipoleFieldJacobian(const Eigen::Vector3d& moment, const Eigen::Vector3d& offset) {
  const double r2 = offset.squaredNorm();
  const double r = std::sqrt(r2);
  const double r5 = r2 * r2 * r;
  const double r7 = r5 * r2;
  const double rm = offset.dot(moment);
  const Eigen::Matrix3d sym =
      rm * Eigen::Matrix3d::Identity() + offset * moment.transpose() + moment * offset.transpose();
  return kMu0Over4Pi * (3.0 * sym / r5 - 15.0 * rm * (offset * offset.transpose()) / r7);
}

}  // namespace fieldcal::sim
