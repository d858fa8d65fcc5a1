// The tracker's pose solution: exact inversion of the undistorted dipole model, the
// hemisphere choice, and the effect of one small object.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

#include "fieldcal/sim/cave.h"
#include "fieldcal/sim/dipole.h"
#include "fieldcal/sim/random.h"
#include "fieldcal/sim/tracker.h"

using namespace fieldcal::sim;

namespace {

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // Angle of a b^T, robust for tiny angles (via the quaternion's vector part).
  const Eigen::Quaterniond q(a * b.transpose());
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

Eigen::Matrix3d randomRotation(NormalRng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return q.toRotationMatrix();
}

// A random point of the cave (metres) inside [0.1, 2.3]^3.
Eigen::Vector3d randomCavePoint(NormalRng& rng) {
  return Eigen::Vector3d(0.1 + 2.2 * rng.uniform(), 0.1 + 2.2 * rng.uniform(),
                         0.1 + 2.2 * rng.uniform());
}

}  // namespace

// With no metal, the tracker reports the true pose: position within 1e-6 cm (1e-8 m) and
// orientation within 1e-8 rad, for many random poses in the working hemisphere, for both
// profiles' transmitters (the AC one is mounted tilted).
TEST(Tracker, InvertsUndistortedModelExactly) {
  for (Profile profile : {Profile::Ac, Profile::Dc}) {
    const Room room = makeCaveRoom(profile, /*metal=*/false);
    ASSERT_TRUE(room.dipoles.empty());
    const TrackerModel model = makeTrackerModel(room);
    NormalRng rng(42);
    double worstPos = 0.0;
    double worstRot = 0.0;
    for (int n = 0; n < 1000; ++n) {
      const Eigen::Vector3d p = randomCavePoint(rng);
      const Eigen::Matrix3d r = randomRotation(rng);
      ASSERT_GT((p - room.transmitter.position).dot(model.hemisphere), 0.0);
      const Eigen::Matrix3d s = sensorMeasurement(distortedCoilFields(room, p), r);
      const PoseSolution sol = solvePose(model, s);
      EXPECT_TRUE(sol.converged);
      worstPos = std::max(worstPos, (sol.pose.position - p).norm());
      worstRot = std::max(worstRot, rotationAngle(sol.pose.rotation, r));
    }
    EXPECT_LT(worstPos, 1e-8) << profileName(profile);
    EXPECT_LT(worstRot, 1e-8) << profileName(profile);
  }
}

// The closed form alone is already exact on undistorted data (it is the start of the
// least-squares refinement).
TEST(Tracker, ClosedFormIsExactWithoutDistortion) {
  const Room room = makeCaveRoom(Profile::Ac, false);
  const TrackerModel model = makeTrackerModel(room);
  NormalRng rng(7);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p = randomCavePoint(rng);
    const Eigen::Matrix3d r = randomRotation(rng);
    const Pose pose =
        closedFormPose(model, sensorMeasurement(primaryCoilFields(room.transmitter, p), r));
    EXPECT_LT((pose.position - p).norm(), 1e-9);
    EXPECT_LT(rotationAngle(pose.rotation, r), 1e-9);
  }
}

// The dipole field is even in the offset, so the mirror point through the transmitter
// gives the same measurement; the tracker reports the hemisphere-side solution.
TEST(Tracker, HemisphereChoosesTheWorkVolumeSide) {
  const Room room = makeCaveRoom(Profile::Ac, false);
  const TrackerModel model = makeTrackerModel(room);
  NormalRng rng(3);
  for (int n = 0; n < 50; ++n) {
    const Eigen::Vector3d p = randomCavePoint(rng);
    const Eigen::Vector3d mirror = 2.0 * room.transmitter.position - p;
    const Eigen::Matrix3d r = randomRotation(rng);
    const Eigen::Matrix3d sMirror =
        sensorMeasurement(primaryCoilFields(room.transmitter, mirror), r);
    const Eigen::Matrix3d sTrue = sensorMeasurement(primaryCoilFields(room.transmitter, p), r);
    EXPECT_LT((sMirror - sTrue).norm(), 1e-12 * sTrue.norm());
    EXPECT_LT((solvePose(model, sMirror).pose.position - p).norm(), 1e-8);
  }
}

// One small ferromagnetic object (a 4 cm steel ball) far from the volume: the error it
// causes at a fixed sensor pose is small and falls off as the object moves away
// (roughly as 1/D^3 for a dipole scatterer).
TEST(Tracker, SmallFarObjectGivesSmallErrorsFallingWithDistance) {
  Room room = makeCaveRoom(Profile::Dc, false);
  const TrackerModel model = makeTrackerModel(room);
  const double pi = 3.14159265358979323846;
  const double a = 0.04;
  const Eigen::Vector3d sensor(0.6, 1.0, 0.8);
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d away =
      Eigen::Vector3d(-1.0, 0.2, -0.6).normalized();  // away from sensor and transmitter
  std::vector<double> errors;
  for (double d : {1.0, 1.5, 2.0, 3.0, 4.0}) {
    room.dipoles = {
        {"ball", sensor + d * away, 4.0 * pi * a * a * a * Eigen::Matrix3d::Identity()}};
    const PoseSolution sol =
        solvePose(model, sensorMeasurement(distortedCoilFields(room, sensor), rot));
    errors.push_back((sol.pose.position - sensor).norm() * 100.0);  // cm
  }
  EXPECT_LT(errors.front(), 0.5);   // cm: small
  EXPECT_GT(errors.front(), 1e-4);  // but really there
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_LT(errors[k], errors[k - 1]) << "distance step " << k;
  // From 1 m to 4 m the drive at the ball drops too; the error falls by far more than 4^3 / 2.
  EXPECT_LT(errors.back(), errors.front() / 32.0);

  // Over the whole lattice volume the same ball 1 m outside the cave stays small.
  room.dipoles = {{"ball", Eigen::Vector3d(-1.0, 1.2, 1.2),
                   4.0 * pi * a * a * a * Eigen::Matrix3d::Identity()}};
  double worst = 0.0;
  for (double x = 0.2; x <= 2.21; x += 0.4)
    for (double y = 0.2; y <= 2.21; y += 0.4)
      for (double z = 0.2; z <= 2.21; z += 0.4) {
        const Eigen::Vector3d p(x, y, z);
        worst = std::max(
            worst,
            (solvePose(model, sensorMeasurement(distortedCoilFields(room, p), rot)).pose.position -
             p)
                .norm());
      }
  EXPECT_LT(worst * 100.0, 1.0);
}

// Noise on the coil couplings: the mean of n readings scatters as 1/sqrt(n). With 400
// repetitions each sd is estimated to about 3.5 % (1/sqrt(2*400)); the ratio of two
// such estimates is allowed 15 % (over 4 standard errors).
TEST(Tracker, NoiseAveragesDownAsOneOverSqrtSamples) {
  const Room room = makeCaveRoom(Profile::Ac, false);
  const TrackerModel model = makeTrackerModel(room);
  const Eigen::Vector3d p(0.6, 0.8, 0.7);
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d clean = sensorMeasurement(distortedCoilFields(room, p), rot);
  const double sigma = 5e-5 * kMu0Over4Pi * room.transmitter.moment;
  NormalRng rng(2024);
  auto scatter = [&](int n) {
    const int repeats = 400;
    std::vector<Eigen::Vector3d> means;
    for (int r = 0; r < repeats; ++r) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int s = 0; s < n; ++s) {
        Eigen::Matrix3d noisy = clean;
        for (int c = 0; c < 3; ++c)
          for (int k = 0; k < 3; ++k) noisy(k, c) += sigma * rng.normal();
        sum += solvePose(model, noisy).pose.position;
      }
      means.push_back(sum / n);
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& m : means) mean += m;
    mean /= repeats;
    double ss = 0.0;
    for (const auto& m : means) ss += (m - mean).squaredNorm();
    return std::sqrt(ss / (3.0 * (repeats - 1)));  // per-axis rms sd
  };
  const double sd1 = scatter(1);
  const double sd16 = scatter(16);
  const double sd64 = scatter(64);
  EXPECT_GT(sd1, 1e-4);  // the noise is really there (m)
  EXPECT_NEAR(sd1 / sd16, 4.0, 4.0 * 0.15);
  EXPECT_NEAR(sd1 / sd64, 8.0, 8.0 * 0.15);
}

// In a distorted field the reported position does not depend on the sensor's
// orientation, and the orientation error is the same left factor
// for every orientation: R_meas = X(p) R_true, so G = R_true R_meas^T = X(p)^T.
TEST(Tracker, DistortedOrientationErrorDependsOnPositionOnly) {
  const Room room = makeCaveRoom(Profile::Ac, true);
  const TrackerModel model = makeTrackerModel(room);
  NormalRng rng(99);
  for (int n = 0; n < 20; ++n) {
    const Eigen::Vector3d p = randomCavePoint(rng);
    const Eigen::Matrix3d f = distortedCoilFields(room, p);
    const Eigen::Matrix3d r1 = randomRotation(rng);
    const Eigen::Matrix3d r2 = randomRotation(rng);
    const PoseSolution a = solvePose(model, sensorMeasurement(f, r1));
    const PoseSolution b = solvePose(model, sensorMeasurement(f, r2));
    EXPECT_GT((a.pose.position - p).norm(), 1e-3);  // really distorted (> 1 mm)
    EXPECT_LT((a.pose.position - b.pose.position).norm(), 1e-9);
    const Eigen::Matrix3d g1 = r1 * a.pose.rotation.transpose();
    const Eigen::Matrix3d g2 = r2 * b.pose.rotation.transpose();
    EXPECT_LT((g1 - g2).norm(), 1e-8);
  }
}
