#include "fieldcal/sim/tracker.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <cmath>

#include "fieldcal/sim/dipole.h"

namespace fieldcal::sim {

namespace {

// Nearest rotation (Frobenius norm) to a 3x3 matrix, via the SVD.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& a) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

// Rodrigues' formula: exp([w]x).
Eigen::Matrix3d expRotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d k = skew(w / angle);
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix96d = Eigen::Matrix<double, 9, 6>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector9d flatten(const Eigen::Matrix3d& m) { return Eigen::Map<const Vector9d>(m.data()); }

// Residual e = S - R^T F0(p) (scaled by 1/|S|) and its Jacobian with respect to
// (dp, w), where the update is p + dp, R exp([w]x), i.e. R^T -> (I - [w]x) R^T.
void residualAndJacobian(const TrackerModel& model, const Eigen::Matrix3d& s, double scale,
                         const Pose& pose, Vector9d& e, Matrix96d* jac) {
  const Transmitter& tx = model.transmitter;
  const Eigen::Matrix3d f0 = primaryCoilFields(tx, pose.position);
  const Eigen::Matrix3d rt = pose.rotation.transpose();
  const Eigen::Matrix3d predicted = rt * f0;
  e = flatten(s - predicted) * scale;
  if (jac == nullptr) return;
  const Eigen::Vector3d offset = pose.position - tx.position;
  // d(R^T F0)/dp_j: column i of F0 is the field of coil i, whose Jacobian is known.
  Eigen::Matrix3d dF[3];
  for (int i = 0; i < 3; ++i) {
    const Eigen::Matrix3d ji = dipoleFieldJacobian(tx.moment * tx.orientation.col(i), offset);
    for (int j = 0; j < 3; ++j) dF[j].col(i) = ji.col(j);
  }
  for (int j = 0; j < 3; ++j) jac->col(j) = -flatten(rt * dF[j]) * scale;
  for (int k = 0; k < 3; ++k) {
    // d/dw_k of (I - [w]x) R^T F0 = -[e_k]x R^T F0; the residual's derivative is its negative.
    jac->col(3 + k) = flatten(skew(Eigen::Vector3d::Unit(k)) * predicted) * scale;
  }
}

}  // namespace

Eigen::Matrix3d sensorMeasurement(const Eigen::Matrix3d& coilFields,
                                  const Eigen::Matrix3d& sensorRotation) {
  return sensorRotation.transpose() * coilFields;
}

Pose closedFormPose(const TrackerModel& model, const Eigen::Matrix3d& measurement) {
  const Transmitter& tx = model.transmitter;
  const double c = kMu0Over4Pi * tx.moment;
  const Eigen::Matrix3d m =
      tx.orientation * (measurement.transpose() * measurement) * tx.orientation.transpose();
  const double trace = m.trace();
  const double range = std::pow(6.0 * c * c / trace, 1.0 / 6.0);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  Eigen::Vector3d u = eig.eigenvectors().col(2);  // eigenvalues ascending: the largest
  if (u.dot(model.hemisphere) < 0.0) u = -u;
  Pose pose;
  pose.position = tx.position + range * u;
  // F0^-1 = R_tx^T T^-1 / c with T^-1 = |r|^3 (1.5 u u^T - I).
  const Eigen::Matrix3d tInv =
      range * range * range * (1.5 * u * u.transpose() - Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d f0Inv = tx.orientation.transpose() * tInv / c;
  pose.rotation = nearestRotation(measurement * f0Inv).transpose();
  return pose;
}

PoseSolution solvePose(const TrackerModel& model, const Eigen::Matrix3d& measurement,
                       int maxIterations) {
  PoseSolution sol;
  sol.pose = closedFormPose(model, measurement);
  const double scale = 1.0 / measurement.norm();
  Vector9d e;
  Matrix96d jac;
  residualAndJacobian(model, measurement, scale, sol.pose, e, &jac);
  double cost = e.squaredNorm();
  double lambda = 1e-6;
  for (int it = 0; it < maxIterations; ++it) {
    sol.iterations = it + 1;
    const Matrix6d jtj = jac.transpose() * jac;
    const Vector6d g = jac.transpose() * e;
    Matrix6d damped = jtj;
    for (int k = 0; k < 6; ++k) damped(k, k) *= (1.0 + lambda);
    const Vector6d delta = -damped.ldlt().solve(g);
    Pose trial;
    trial.position = sol.pose.position + delta.head<3>();
    trial.rotation = sol.pose.rotation * expRotation(delta.tail<3>());
    Vector9d eTrial;
    residualAndJacobian(model, measurement, scale, trial, eTrial, nullptr);
    const double trialCost = eTrial.squaredNorm();
    const bool small = delta.head<3>().norm() < 1e-13 && delta.tail<3>().norm() < 1e-13;
    if (trialCost <= cost) {
      sol.pose = trial;
      cost = trialCost;
      lambda = std::max(lambda * 0.1, 1e-12);
      residualAndJacobian(model, measurement, scale, sol.pose, e, &jac);
      if (small) {
        sol.converged = true;
        break;
      }
    } else {
      if (small) {
        sol.converged = true;  // no further decrease possible at this precision
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e12) break;
    }
  }
  // Re-orthonormalise against drift from the multiplicative updates.
  sol.pose.rotation = nearestRotation(sol.pose.rotation);
  sol.residual = std::sqrt(cost);
  return sol;
}

}  // namespace fieldcal::sim
