// The local (partition-of-unity) fit past the dense limit: against the global fit on
// held-out points at N = 4096, exact at the nodes, the fast corrector against the
// reference evaluation, the calibration file (round trip, tampering refused), the C API.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <nlohmann/json.hpp>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/fieldcal.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/io/snapshot_problem.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/model/local_fit.h"
#include "fieldcal/model/model_options.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/select/local_recommended.h"
#include "fieldcal/select/recommended_fit.h"
#include "synthetic.h"

using namespace fieldcal;
using fieldcal::testing::analyticWarp;
using fieldcal::testing::latticeSnapshot;

namespace {

FitOptions hmq(double r2) {
  FitOptions o;
  o.kernel = Kernel::hmq();
  o.r2 = r2;
  return o;
}

// Random true points inside the lattice (240 x 240 x [30, 210]) and their readings.
struct Probe {
  std::vector<Eigen::Vector3d> truth, meas;
};
Probe probes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Probe h;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d t(10 + 220 * u(rng), 10 + 220 * u(rng), 40 + 160 * u(rng));
    h.truth.push_back(t);
    h.meas.push_back(analyticWarp(t));
  }
  return h;
}

double rmsError(const Model& m, const Probe& h) {
  Corrector c(m);
  double s = 0;
  for (std::size_t i = 0; i < h.truth.size(); ++i) s += (c.correct(h.meas[i]) - h.truth[i]).squaredNorm();
  return std::sqrt(s / double(h.truth.size()));
}

LocalNodes nodesOf(const Snapshot& s) { return localNodesOf(makeFitProblem(s)); }

// A field of orientation errors: a smooth rotation vector of a few degrees.
Eigen::Quaterniond errorAt(const Eigen::Vector3d& p) {
  return rotationExp(Eigen::Vector3d(0.05 * std::sin(p.x() / 90), 0.04 * std::cos(p.y() / 70), 0.03 + 0.0002 * p.z()));
}

Snapshot withOrientations(Snapshot s) {
  for (auto& n : s.nodes) {
    n.measQuat = rotationExp(Eigen::Vector3d(0.1, -0.2, 0.3) + 0.001 * n.truePos);
    n.trueQuat = (errorAt(n.measPos) * *n.measQuat).normalized();
  }
  return s;
}

std::string tempPath(const char* name) { return ::testing::TempDir() + name; }

}  // namespace

// Past the dense limit the local fit must predict held-out points as well as the global
// fit: within 2 % of its RMS error, at N = 4096 (a 16 x 16 x 16 lattice, noisy readings).
TEST(LocalFit, PredictsHeldOutPointsAsTheGlobalFitAtN4096) {
  const Snapshot s = latticeSnapshot(16, 16, 16, 0.3, 3);
  ASSERT_EQ(s.nodes.size(), 4096u);
  const FitOptions o = hmq(1000);
  const Model global = FitProblem(s.measuredPoints(), s.truePoints()).fit(o).model;
  const LocalFitResult local = fitLocal(nodesOf(s), o);
  ASSERT_TRUE(local.fit.model.local.has_value());
  EXPECT_GE(local.boxCount, 8u);
  const Probe h = probes(3000, 11);
  const double eg = rmsError(global, h), el = rmsError(local.fit.model, h);
  RecordProperty("global_rms", std::to_string(eg));
  RecordProperty("local_rms", std::to_string(el));
  EXPECT_LE(el, 1.02 * eg) << "global " << eg << " local " << el;
  // And the two corrections agree to a small fraction of the correction itself.
  Corrector cg(global), cl(local.fit.model);
  double diff = 0, corr = 0;
  for (const auto& p : h.meas) {
    diff += (cg.correct(p) - cl.correct(p)).squaredNorm();
    corr += (cg.correct(p) - p).squaredNorm();
  }
  EXPECT_LE(std::sqrt(diff / corr), 0.02);
}

// The partition of unity of interpolants interpolates: f(P_i) = Q_i at every node, through
// the fast corrector and the reference evaluation alike; they agree between the nodes.
TEST(LocalFit, InterpolatesAtTheNodesAndTheCorrectorMatchesTheReference) {
  const Snapshot s = latticeSnapshot(12, 12, 10, 0.2, 5);
  LocalFitOptions lo;
  lo.targetBoxNodes = 150;
  const LocalFitResult r = fitLocal(nodesOf(s), hmq(800), lo);
  const Model& m = r.fit.model;
  ASSERT_GE(m.local->boxes.size(), 8u);
  Corrector c(m);
  for (const auto& n : s.nodes) {
    EXPECT_LT((m.evaluate(n.measPos) - n.truePos).norm(), 1e-7);
    EXPECT_LT((c.correct(n.measPos) - n.truePos).norm(), 1e-7);
  }
  for (const auto& q : fieldcal::testing::queryPoints(500)) EXPECT_LT((c.correct(q) - m.evaluate(q)).norm(), 1e-9);
  // Outside the grid the boundary boxes extrapolate: finite, and continuous at the edge.
  const Eigen::Vector3d far(-50, 300, 500);
  EXPECT_TRUE(c.correct(far).allFinite());
  (void)c.correct(Eigen::Vector3d(1e300, -1e300, 0));  // far beyond the grid: clamped, no box out of range
  // A reading that is not finite gives NaN (no box), never an out-of-range box.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(c.correct(Eigen::Vector3d(nan, 100, 100)).array().isNaN().all());
  EXPECT_TRUE(c.correct(Eigen::Vector3d(100, inf, 100)).array().isNaN().all());
  EXPECT_TRUE(m.evaluate(Eigen::Vector3d(100, 100, nan)).array().isNaN().all());
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (!Corrector::supports(level)) continue;
    Corrector forced(m, level);
    for (const auto& q : fieldcal::testing::queryPoints(50)) EXPECT_LT((forced.correct(q) - m.evaluate(q)).norm(), 1e-9);
  }
}

// The weights are a partition of unity, smooth across box boundaries: never more than 8
// boxes, summing to 1.
TEST(LocalFit, WeightsArePartitionOfUnity) {
  const Snapshot s = latticeSnapshot(12, 12, 10);
  LocalFitOptions lo;
  lo.targetBoxNodes = 120;
  const LocalModel plan = planLocalBoxes(s.measuredPoints(), lo);
  std::size_t boxes[8];
  double w[8];
  for (const auto& q : fieldcal::testing::queryPoints(2000)) {
    const int k = localWeights(plan, q, boxes, w);
    ASSERT_GE(k, 1);
    ASSERT_LE(k, 8);
    double sum = 0;
    for (int i = 0; i < k; ++i) sum += w[i];
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

// Orientations: each box fits the rotation vectors in the model's one chart, and the
// blend reproduces the orientation error at the nodes.
TEST(LocalFit, CarriesOrientations) {
  const Snapshot s = withOrientations(latticeSnapshot(10, 10, 8, 0.1, 2));
  LocalFitOptions lo;
  lo.targetBoxNodes = 120;
  const Model m = fitLocal(nodesOf(s), hmq(800), lo).fit.model;
  ASSERT_TRUE(m.orientation.has_value());
  Corrector c(m);
  for (const auto& n : s.nodes) {
    const Eigen::Quaterniond g = (*n.trueQuat * n.measQuat->conjugate()).normalized();
    EXPECT_LT(angleBetween(m.evaluateRotation(n.measPos), g), 1e-8);
    const double in[4] = {n.measQuat->w(), n.measQuat->x(), n.measQuat->y(), n.measQuat->z()};
    double pos[3], q[4];
    c.correctPose(n.measPos.data(), in, pos, q);
    EXPECT_LT(angleBetween(Eigen::Quaterniond(q[0], q[1], q[2], q[3]), *n.trueQuat), 1e-7);
  }
}

// The calibration file records the local model (version 2, its "local" section), reads
// back bit-exactly, and the loader refuses a file whose boxes were altered.
TEST(LocalFit, CalibrationRoundTripsAndRefusesTampering) {
  const Snapshot s = withOrientations(latticeSnapshot(10, 10, 8, 0.1, 4));
  LocalFitOptions lo;
  lo.targetBoxNodes = 120;
  const LocalFitResult r = fitLocal(nodesOf(s), hmq(800), lo);
  const Calibration cal = makeCalibration(r.fit, Unit::Centimetre, {}, {});
  const std::string text = calibrationToJson(cal);
  const Calibration back = parseCalibration(text, "local.json");
  ASSERT_TRUE(back.model.local.has_value());
  EXPECT_EQ(calibrationToJson(back), text);
  Corrector a(cal.model), b(back.model);
  for (const auto& q : fieldcal::testing::queryPoints(100)) EXPECT_EQ(a.correct(q), b.correct(q));

  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["version"], kLocalCalibrationVersion);
  auto refused = [&](auto edit, const char* what) {
    nlohmann::json t = j;
    edit(t);
    EXPECT_THROW(parseCalibration(t.dump(1), "tampered.json"), InputError) << what;
  };
  refused([](nlohmann::json& t) { t["local"]["boxes"][3]["coefficients"][5][0] = t["local"]["boxes"][3]["coefficients"][5][0].get<double>() * 1.001; },
          "a box coefficient");
  refused([](nlohmann::json& t) { t["local"]["boxes"][2]["polynomial_coefficients"][0][1] = 0.5; }, "a box tail");
  refused([](nlohmann::json& t) { t["local"]["boxes"][1]["orientation_coefficients"][0][2] = 1e-3; },
          "a box orientation coefficient");
  refused([](nlohmann::json& t) { t["local"]["boxes"][0]["node_values"][0][0] = 1e6; }, "a box node value");
  refused([](nlohmann::json& t) { t["local"]["overlap"] = 0.45; }, "the overlap (bounds no longer match)");
  refused([](nlohmann::json& t) {
    auto& box = t["local"]["boxes"][4];
    for (const char* key : {"nodes", "coefficients", "node_values", "orientation_coefficients", "orientation_node_values"})
      box[key].erase(box[key].size() / 2);
  }, "a node dropped from a box");
  refused([](nlohmann::json& t) { t["coefficients"][0][0] = 1.0; }, "a global coefficient");
  refused([](nlohmann::json& t) { t["version"] = kCalibrationVersion; }, "a local section in a version 1 file");
  refused([](nlohmann::json& t) { t.erase("local"); }, "a version 2 file without its local section");
  refused([](nlohmann::json& t) { t["bounds"]["max"][0] = 1e9; t["local"]["boxes"][3]["coefficients"][5][0] = 7.0; },
          "a box coefficient with the stated bounds inflated");
}

// The C API serves a local calibration unchanged: open, correct, correct a pose.
TEST(LocalFit, CApiCorrectsWithALocalCalibration) {
  const Snapshot s = withOrientations(latticeSnapshot(10, 10, 8, 0.1, 6));
  LocalFitOptions lo;
  lo.targetBoxNodes = 120;
  const Calibration cal = makeCalibration(fitLocal(nodesOf(s), hmq(800), lo).fit, Unit::Centimetre, {}, {});
  const std::string path = tempPath("local_capi.json");
  writeCalibrationFile(cal, path);
  char err[256] = "";
  fieldcal_corrector* c = fieldcal_open(path.c_str(), err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  EXPECT_EQ(fieldcal_center_count(c), s.nodes.size());
  Corrector ref(cal.model);
  for (const auto& q : fieldcal::testing::queryPoints(100)) {
    double in[3] = {q.x(), q.y(), q.z()}, out[3];
    ASSERT_EQ(fieldcal_correct(c, in, out), FIELDCAL_OK);
    EXPECT_EQ(Eigen::Vector3d(out[0], out[1], out[2]), ref.correct(q));
  }
  const auto& n = s.nodes[17];
  double pin[3] = {n.measPos.x(), n.measPos.y(), n.measPos.z()};
  double qin[4] = {n.measQuat->w(), n.measQuat->x(), n.measQuat->y(), n.measQuat->z()}, pout[3], qout[4];
  ASSERT_EQ(fieldcal_correct_pose(c, pin, qin, pout, qout), FIELDCAL_OK);
  EXPECT_LT((Eigen::Vector3d(pout[0], pout[1], pout[2]) - n.truePos).norm(), 1e-7);
  EXPECT_LT(angleBetween(Eigen::Quaterniond(qout[0], qout[1], qout[2], qout[3]), *n.trueQuat), 1e-7);
  fieldcal_close(c);

  // A tampered local file is refused by fieldcal_open with a message.
  std::string text = calibrationToJson(cal);
  nlohmann::json j = nlohmann::json::parse(text);
  j["local"]["boxes"][0]["coefficients"][0][1] = j["local"]["boxes"][0]["coefficients"][0][1].get<double>() + 0.01;
  std::ofstream(path) << j.dump(1);
  EXPECT_EQ(fieldcal_open(path.c_str(), err, sizeof err), nullptr);
  EXPECT_NE(std::string(err).find("local model"), std::string::npos) << err;
}

// The recommended fit routes past the dense limit: the parts chosen on the central box,
// the local model fitted, and the notes say so; below it only when asked.
TEST(LocalFit, RecommendedFitChoosesOnTheCentralBox) {
  const Snapshot s = latticeSnapshot(12, 12, 10, 0.2, 8);
  ModelSpec req = recommendedSpec();
  LocalFitOptions lo;
  lo.targetBoxNodes = 150;
  const RecommendedFit r = recommendLocalFit(nodesOf(s), req, {}, lo);
  ASSERT_TRUE(r.fit.model.local.has_value());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.record.note.find("central box"), std::string::npos) << r.record.note;
  EXPECT_EQ(r.spec.form.value, ModelForm::Interpolant);
  Corrector c(r.fit.model);
  if (r.fit.model.smoothing == 0) {
    for (const auto& n : s.nodes) EXPECT_LT((c.correct(n.measPos) - n.truePos).norm(), 1e-6);
  }
  EXPECT_THROW(recommendLocalFit(nodesOf(s), [] {
                 ModelSpec t = recommendedSpec();
                 t.method = R2Method::Tracks;
                 return t;
               }(), {}, lo),
               FitError);
  EXPECT_GT(kDenseFitLimit, 4096u);
  EXPECT_TRUE(fitsLocally(kDenseFitLimit + 1));
  EXPECT_FALSE(fitsLocally(kDenseFitLimit));
}

// The measured snapshots (resources/samples/measured), 10-fold held out: the local fit with
// the recommended model's parts, on boxes made far smaller than the design's 400 nodes so
// that these small sites have several, predicts the held-out nodes within 2 % of the
// global fit with the same parts (docs/METHOD.md "Past the dense limit").
TEST(LocalFit, MeasuredSetsHeldOutAsTheGlobalFit) {
  struct Case {
    const char* folder;
    std::size_t boxNodes;
  };
  for (const Case& c : {Case{"anser-duplo-standard", 16}, Case{"fob-desk-left", 20}}) {
    const Snapshot s = readSnapshotFile(std::string(FIELDCAL_SAMPLES_DIR) + "/measured/" + c.folder + "/snapshot.csv");
    const FitOptions o = recommendFit(makeFitProblem(s), recommendedSpec()).spec.fitOptions();
    const int K = 10;
    double sg = 0, sl = 0;
    std::size_t boxes = 0;
    for (int f = 0; f < K; ++f) {
      LocalNodes train;
      std::vector<std::size_t> test;
      for (std::size_t i = 0; i < s.nodes.size(); ++i) {
        if (int(i % K) == f) {
          test.push_back(i);
        } else {
          train.measured.push_back(s.nodes[i].measPos);
          train.truth.push_back(s.nodes[i].truePos);
        }
      }
      LocalFitOptions lo;
      lo.targetBoxNodes = c.boxNodes;
      lo.minBoxNodes = c.boxNodes;
      const LocalFitResult local = fitLocal(train, o, lo);
      boxes = local.boxCount;
      Corrector cg(FitProblem(train.measured, train.truth).fit(o).model), cl(local.fit.model);
      for (std::size_t i : test) {
        sg += (cg.correct(s.nodes[i].measPos) - s.nodes[i].truePos).squaredNorm();
        sl += (cl.correct(s.nodes[i].measPos) - s.nodes[i].truePos).squaredNorm();
      }
    }
    EXPECT_GE(boxes, 2u) << c.folder;
    EXPECT_LE(std::sqrt(sl), 1.02 * std::sqrt(sg)) << c.folder << ": local " << std::sqrt(sl / double(s.nodes.size()))
                                                   << " global " << std::sqrt(sg / double(s.nodes.size()));
  }
}

// recommendFit itself (the desktop app's entry point) routes a problem past the dense limit
// to the local fit, with the problem's orientations, as the command line's path does.
TEST(LocalFit, RecommendFitRoutesPastTheDenseLimit) {
  const Snapshot s = withOrientations(latticeSnapshot(18, 17, 17, 0.1, 9));
  ASSERT_GT(s.nodes.size(), kDenseFitLimit);
  ModelSpec spec = recommendedSpec();
  ModelOptions mo;
  mo.r2 = "600";
  ASSERT_EQ(applyModelOptions(mo, spec), "");
  const RecommendedFit r = recommendFit(makeFitProblem(s), spec);
  ASSERT_TRUE(r.fit.model.local.has_value());
  ASSERT_TRUE(r.fit.model.orientation.has_value());
  EXPECT_LT(angleBetween(r.fit.model.evaluateRotation(s.nodes[100].measPos),
                         (*s.nodes[100].trueQuat * s.nodes[100].measQuat->conjugate()).normalized()),
            1e-8);
  Corrector c(r.fit.model);
  double worst = 0;
  for (const auto& n : s.nodes) worst = std::max(worst, (c.correct(n.measPos) - n.truePos).norm());
  EXPECT_LT(worst, 1e-6);
  // From the snapshot (the command line's path) the orientations are fitted too.
  const RecommendedFit full = recommendLocalFit(nodesOf(s), spec);
  ASSERT_TRUE(full.fit.model.orientation.has_value());
  EXPECT_LT(angleBetween(full.fit.model.evaluateRotation(s.nodes[100].measPos),
                         (*s.nodes[100].trueQuat * s.nodes[100].measQuat->conjugate()).normalized()),
            1e-8);
}

// Nodes in far-apart clusters: the uniform grid would be mostly empty boxes. The layout
// never exceeds the box limit, and a layout that lists nodes too often is refused with a
// clear error instead of a file the loader would refuse.
TEST(LocalFit, ClusteredNodesAreLaidOutWithinTheLimitsOrRefused) {
  std::vector<Eigen::Vector3d> pts;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));  // a dense 1 cm cluster
  for (int i = 0; i < 10; ++i) pts.emplace_back(1000 + i, 1000, 1000);     // far away
  try {
    const LocalModel plan = planLocalBoxes(pts, LocalFitOptions{});
    EXPECT_LE(plan.boxes.size(), kMaxLocalBoxes);
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("too unevenly"), std::string::npos) << e.what();
  }
}
