// A tracking site: a transmitter of three orthogonal dipole coils and metal objects
// modelled as induced dipoles (first-order Born approximation; see docs/SIMULATOR.md).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fieldcal::sim {

// The transmitter: coil i is a dipole of moment `moment * orientation.col(i)` at
// `position` (room frame, metres). `orientation` maps transmitter axes to room axes.
struct Transmitter {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
  double moment = 1.0;  // A m^2 per coil
};

// A point scatterer: in a primary field B0 at its centre it carries the induced moment
// m = alpha B0 / mu0, with alpha a symmetric 3x3 polarisability (m^3). A highly
// permeable sphere of radius a has alpha = 4 pi a^3 I (ferromagnetic, along the field);
// a perfectly conducting sphere in an AC field has alpha = -2 pi a^3 I (eddy currents,
// opposing the field). Elongated objects get an anisotropic alpha or several dipoles.
struct InducedDipole {
  std::string object;  // name of the object this dipole belongs to
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d polarisability = Eigen::Matrix3d::Zero();
};

// A described object of the room (for the site README): its dipoles are in Room::dipoles.
struct RoomObject {
  std::string name;
  std::string description;
};

struct Room {
  std::string name;
  Transmitter transmitter;
  std::vector<RoomObject> objects;
  std::vector<InducedDipole> dipoles;
};

// Polarisability of an axially symmetric object: `along` on the unit axis `axis`,
// `across` perpendicular to it (both m^3).
Eigen::Matrix3d axialPolarisability(const Eigen::Vector3d& axis, double along, double across);

// Primary (undistorted) coil fields at `point`: column i is coil i's field (tesla).
Eigen::Matrix3d primaryCoilFields(const Transmitter& transmitter, const Eigen::Vector3d& point);

// Coil fields at `point` including every induced dipole of the room (first order: each
// dipole is driven by the primary field only, no object-object coupling):
//   F(p) = F0(p) + sum_d (1/4pi) T(p - p_d) alpha_d F0(p_d).
Eigen::Matrix3d distortedCoilFields(const Room& room, const Eigen::Vector3d& point);

}  // namespace fieldcal::sim
