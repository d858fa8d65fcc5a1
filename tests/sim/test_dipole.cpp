// Dipole field and its Jacobian against closed forms and finite differences.
#include <gtest/gtest.h>

#include "fieldcal/sim/dipole.h"
#include "fieldcal/sim/room.h"

using namespace fieldcal::sim;

TEST(Dipole, OnAxisAndEquatorialFields) {
  const Eigen::Vector3d m(0.0, 0.0, 2.0);
  const double r = 1.5;
  // On axis B = (mu0/4pi) 2 m / r^3; on the equator B = -(mu0/4pi) m / r^3.
  const Eigen::Vector3d axial = dipoleField(m, Eigen::Vector3d(0, 0, r));
  const Eigen::Vector3d equatorial = dipoleField(m, Eigen::Vector3d(r, 0, 0));
  const double scale = kMu0Over4Pi * 2.0 / (r * r * r);
  EXPECT_NEAR(axial.z(), 2.0 * scale, 1e-15 * scale);
  EXPECT_NEAR(equatorial.z(), -scale, 1e-15 * scale);
  EXPECT_NEAR(axial.x(), 0.0, 1e-30);
}

TEST(Dipole, JacobianMatchesCentralDifferences) {
  const Eigen::Vector3d m(0.3, -0.7, 1.1);
  const Eigen::Vector3d r(0.8, 1.3, -0.6);
  const Eigen::Matrix3d j = dipoleFieldJacobian(m, r);
  const double h = 1e-6;
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(c);
    const Eigen::Vector3d fd = (dipoleField(m, r + e) - dipoleField(m, r - e)) / (2 * h);
    // Central differences: O(h^2) truncation, relative error well below 1e-7.
    EXPECT_LT((fd - j.col(c)).norm(), 1e-7 * j.norm()) << "column " << c;
  }
}

TEST(Dipole, PermeableSphereConvention) {
  // A sphere with alpha = 4 pi a^3 I in a uniform field B0 carries m = alpha B0 / mu0,
  // whose field on its axis at distance d is 2 a^3 B0 / d^3.
  Room room;
  room.transmitter.position = Eigen::Vector3d(100.0, 0, 0);  // far away: nearly uniform drive
  room.transmitter.moment = 1e6;
  const double a = 0.1;
  const double pi = 3.14159265358979323846;
  room.dipoles.push_back(
      {"sphere", Eigen::Vector3d::Zero(), 4.0 * pi * a * a * a * Eigen::Matrix3d::Identity()});
  const Eigen::Vector3d p(-0.5, 0, 0);
  const Eigen::Matrix3d induced =
      distortedCoilFields(room, p) - primaryCoilFields(room.transmitter, p);
  const Eigen::Vector3d b0 = primaryCoilFields(room.transmitter, Eigen::Vector3d::Zero()).col(0);
  const double expected = 2.0 * a * a * a * b0.x() / 0.125;
  EXPECT_NEAR(induced(0, 0), expected, 1e-12 * std::abs(expected));
}
