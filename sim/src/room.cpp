#include "fieldcal/sim/room.h"

#include <cmath>

#include "fieldcal/sim/dipole.h"

namespace fieldcal::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Eigen::Matrix3d axialPolarisability(const Eigen::Vector3d& axis, double along, double across) {
  const Eigen::Vector3d u = axis.normalized();
  return across * Eigen::Matrix3d::Identity() + (along - across) * (u * u.transpose());
}

Eigen::Matrix3d primaryCoilFields(const Transmitter& transmitter, const Eigen::Vector3d& point) {
  // Column i: (mu0/4pi) T(p - p_tx) (moment * R_tx e_i).
  return (kMu0Over4Pi * transmitter.moment) * dipoleTensor(point - transmitter.position) *
         transmitter.orientation;
}

Eigen::Matrix3d distortedCoilFields(const Room& room, const Eigen::Vector3d& point) {
  Eigen::Matrix3d fields = primaryCoilFields(room.transmitter, point);
  for (const InducedDipole& d : room.dipoles) {
    // Induced moment m = alpha B0 / mu0; its field (mu0/4pi) T m = (1/4pi) T alpha B0.
    const Eigen::Matrix3d driving = primaryCoilFields(room.transmitter, d.position);
    fields += (1.0 / (4.0 * kPi)) * dipoleTensor(point - d.position) * d.polarisability * driving;
  }
  return fields;
}

}  // namespace fieldcal::sim
