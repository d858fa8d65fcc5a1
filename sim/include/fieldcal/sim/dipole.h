// Magnetic dipole fields, the building block of the site simulator (docs/SIMULATOR.md).
// Internal units are SI: metres, tesla, ampere square metres.
#pragma once

#include <Eigen/Core>

namespace fieldcal::sim {

// mu0 / (4 pi) in T m / A (the pre-2019 exact value; the simulator only needs a scale).
constexpr double kMu0Over4Pi = 1e-7;

// Dipole coupling tensor T(r) = (3 r^ r^T - I) / |r|^3 (1/m^3), so that the field of a
// dipole m at offset r is B = (mu0 / 4 pi) T(r) m.
Eigen::Matrix3d dipoleTensor(const Eigen::Vector3d& offset);

// Field of a magnetic dipole `moment` (A m^2) at `offset` (m) from it, in tesla:
//   B = (mu0 / 4 pi) (3 r^ (r^ . m) - m) / |r|^3.
Eigen::Vector3d dipoleField(const Eigen::Vector3d& moment, const Eigen::Vector3d& offset);

// Jacobian dB_i / dr_j of dipoleField with respect to the offset:
//   (mu0/4pi) [3 ((r.m) I + r m^T + m r^T) / |r|^5 - 15 (r.m) r r^T / |r|^7].
Eigen::Matrix3d dipoleFieldJacobian(const Eigen::Vector3d& moment, const Eigen::Vector3d& offset);

}  // namespace fieldcal::sim
