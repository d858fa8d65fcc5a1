// Orientation correction: the error field G = R_true R_meas^T interpolated over the nodes
// in rotation vectors about the nodes' mean error. Exact at the nodes, smooth between,
// safe across the 180-degree cut, stored and verified in the calibration, and the same
// through the C API.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fieldcal/model/fit.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/fieldcal.h"
#include "fieldcal/base/rotation.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {
// A smooth, position-dependent orientation error of up to ~`scale` radians about a
// tilted axis, composed with `base` (e.g. a 180-degree rotation).
Eigen::Quaterniond errorAt(const Eigen::Vector3d& p, double scale, const Eigen::Quaterniond& base) {
  Eigen::Vector3d v(std::sin(p.x() / 90), std::cos(p.y() / 110), std::sin((p.z() + p.x()) / 130));
  return base * rotationExp(scale * v);
}

struct PoseSite {
  FitProblem problem;
  std::vector<Eigen::Quaterniond> meas, truth;
};

PoseSite poseSite(double scale, const Eigen::Quaterniond& base) {
  auto s = fieldcal::testing::latticeSnapshot();
  PoseSite site{FitProblem(s.measuredPoints(), s.truePoints()), {}, {}};
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    Eigen::Quaterniond sensor = rotationExp(Eigen::Vector3d(0.3, -0.2, 0.1 * double(i % 7)));
    site.truth.push_back(sensor);
    site.meas.push_back(errorAt(s.nodes[i].measPos, scale, base).conjugate() * sensor);  // G^-1 q_true
  }
  site.problem.setOrientations(site.meas, site.truth);
  return site;
}

double poseAngle(const Corrector& c, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                 const Eigen::Quaterniond& want) {
  double in[4] = {q.w(), q.x(), q.y(), q.z()}, pos[3], out[4];
  c.correctPose(p.data(), in, pos, out);
  return angleBetween(Eigen::Quaterniond(out[0], out[1], out[2], out[3]), want);
}
}  // namespace

TEST(Rotation, LogExpRoundTripAndAccurateSmallAngles) {
  for (double a : {1e-9, 1e-3, 0.5, 2.0, 3.1})
    for (Eigen::Vector3d axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 2, -2).normalized()}) {
      Eigen::Vector3d v = a * axis;
      EXPECT_LT((rotationLog(rotationExp(v)) - v).norm(), 1e-12 * std::max(1.0, a));
    }
  Eigen::Quaterniond q = rotationExp({1e-9, 0, 0});
  EXPECT_NEAR(angleBetween(q, Eigen::Quaterniond::Identity()), 1e-9, 1e-20);
  EXPECT_NEAR(angleBetween(q, Eigen::Quaterniond(-q.coeffs())), 0.0, 1e-15);  // q ~ -q
}

TEST(Orientation, ExactAtNodesAndSmoothBetween) {
  PoseSite site = poseSite(0.3, Eigen::Quaterniond::Identity());
  FitOptions o;
  o.r2 = 2000;
  FitResult r = site.problem.fit(o);
  ASSERT_TRUE(r.model.orientation);
  Corrector c(r.model);
  ASSERT_TRUE(c.hasOrientation());
  for (std::size_t i = 0; i < site.meas.size(); ++i)
    EXPECT_LT(poseAngle(c, site.problem.measured()[i], site.meas[i], site.truth[i]), 1e-9);
  // Between nodes: along a line the corrected orientation varies smoothly (steps of 1 cm
  // change it by less than 0.2 degrees) and matches the analytic field to a few degrees.
  Eigen::Quaterniond q = rotationExp({0.3, -0.2, 0.1});
  double prev = -1;
  double worst = 0;
  for (int s = 0; s <= 200; ++s) {
    Eigen::Vector3d p(20 + s, 100, 120);
    double in[4] = {q.w(), q.x(), q.y(), q.z()}, pos[3], out[4];
    c.correctPose(p.data(), in, pos, out);
    Eigen::Quaterniond got(out[0], out[1], out[2], out[3]);
    double ang = angleBetween(got, q);
    if (prev >= 0) {
      EXPECT_LT(std::abs(ang - prev), 0.2 * M_PI / 180);
    }
    prev = ang;
    worst = std::max(worst, angleBetween(got, errorAt(p, 0.3, Eigen::Quaterniond::Identity()) * q));
  }
  EXPECT_LT(worst, 2.0 * M_PI / 180);
}

TEST(Orientation, HandlesErrorsNear180Degrees) {
  // Every node's error is about 180 degrees: a chart centred on the identity would cut
  // through the data; centred on the nodes' mean error it does not.
  Eigen::Quaterniond half(Eigen::AngleAxisd(M_PI, Eigen::Vector3d(0, 0, 1)));
  PoseSite site = poseSite(0.05, half);
  FitResult r = site.problem.fit(FitOptions{});
  Corrector c(r.model);
  for (std::size_t i = 0; i < site.meas.size(); ++i)
    EXPECT_LT(poseAngle(c, site.problem.measured()[i], site.meas[i], site.truth[i]), 1e-9);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int s = 0; s <= 100; ++s) {
    Eigen::Vector3d p(10 + 2 * s, 60 + s, 100);
    double a = poseAngle(c, p, q, errorAt(p, 0.05, half) * q);
    EXPECT_LT(a, 1.0 * M_PI / 180) << "at " << p.transpose();
  }
}

TEST(Orientation, CalibrationRoundTripVerificationAndCApi) {
  PoseSite site = poseSite(0.2, Eigen::Quaterniond::Identity());
  FitResult r = site.problem.fit(FitOptions{});
  Calibration cal = makeCalibration(r, Unit::Centimetre, {}, {});
  std::string text = calibrationToJson(cal);
  Calibration back = parseCalibration(text, "pose.json");
  ASSERT_TRUE(back.model.orientation);
  EXPECT_EQ(back.model.orientation->coefficients[5], r.model.orientation->coefficients[5]);
  auto j = nlohmann::json::parse(text);
  j["orientation"]["coefficients"][3][2] = j["orientation"]["coefficients"][3][2].get<double>() + 1e-4;
  EXPECT_THROW(parseCalibration(j.dump(), "pose.json"), InputError);

  std::string path = ::testing::TempDir() + "pose_cal.json";
  writeCalibrationFile(cal, path);
  char err[256];
  fieldcal_corrector* h = fieldcal_open(path.c_str(), err, sizeof err);
  ASSERT_NE(h, nullptr) << err;
  EXPECT_EQ(fieldcal_has_orientation(h), 1);
  Corrector ref(cal.model);
  double p[3] = {50, 60, 70}, q[4] = {0.9, 0.1, -0.3, 0.2}, po[3], qo[4], rp[3], rq[4];
  double n = std::sqrt(0.81 + 0.01 + 0.09 + 0.04);
  for (double& v : q) v /= n;
  ASSERT_EQ(fieldcal_correct_pose(h, p, q, po, qo), 0);
  ref.correctPose(p, q, rp, rq);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(po[k], rp[k]);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(qo[k], rq[k]);
  double zero[4] = {0, 0, 0, 0};
  EXPECT_NE(fieldcal_correct_pose(h, p, zero, po, qo), 0);
  EXPECT_NE(fieldcal_correct_pose(h, p, nullptr, po, qo), 0);
  fieldcal_close(h);
}

TEST(Orientation, WithoutAModelTheQuaternionPassesThrough) {
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3);
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
  Corrector c(r.model);
  EXPECT_FALSE(c.hasOrientation());
  double p[3] = {50, 60, 70}, q[4] = {0, 1, 0, 0}, po[3], qo[4];
  c.correctPose(p, q, po, qo);
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(qo[k], q[k]);
  EXPECT_THROW(FitProblem(s.measuredPoints(), s.truePoints())
                   .setOrientations(std::vector<Eigen::Quaterniond>(3), std::vector<Eigen::Quaterniond>(3)),
               FitError);
}
