// The tracker's own solution: it knows only the undistorted dipole model of its
// transmitter and inverts it for the sensor's position and orientation.
#pragma once

#include <Eigen/Core>

#include "fieldcal/sim/room.h"

namespace fieldcal::sim {

// Sensor pose in the room: position (m) and rotation (sensor frame -> room frame).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

// The sensor's 3x3 measurement: S(j, i) = sensor coil j's reading of transmitter coil i,
// i.e. S = R_sensor^T F with F's columns the coil fields in the room frame.
Eigen::Matrix3d sensorMeasurement(const Eigen::Matrix3d& coilFields,
                                  const Eigen::Matrix3d& sensorRotation);

// What the tracker knows: its transmitter (set up so that its reported frame is the
// room frame) and the hemisphere setting, a direction pointing from the transmitter
// into the work volume; of the two mirror solutions +r, -r it reports the one with
// r . hemisphere >= 0.
struct TrackerModel {
  Transmitter transmitter;
  Eigen::Vector3d hemisphere = Eigen::Vector3d::UnitX();
};

struct PoseSolution {
  Pose pose;
  int iterations = 0;
  double residual = 0.0;  // |S - R^T F0(p)|_F / |S|_F at the solution
  bool converged = false;
};

// Closed-form solution. With F0 = c T(r) R_tx and T = (3 u u^T - I)/|r|^3,
//   M = R_tx S^T S R_tx^T = c^2 (I + 3 u u^T) / |r|^6,
// so trace(M) = 6 c^2/|r|^6 gives the range, M's principal eigenvector gives u up to
// sign (chosen by the hemisphere), and R^T = S F0(p)^-1 projected onto SO(3).
Pose closedFormPose(const TrackerModel& model, const Eigen::Matrix3d& measurement);

// Closed form, then Levenberg-Marquardt on position and orientation minimising
// |S - R^T F0(p)|_F (the undistorted model). Exact data converge to solver precision.
PoseSolution solvePose(const TrackerModel& model, const Eigen::Matrix3d& measurement,
                       int maxIterations = 50);

}  // namespace fieldcal::sim
