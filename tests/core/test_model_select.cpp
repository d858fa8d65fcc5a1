// Model selection: the chosen candidate is the one with the smallest leave-one-out error,
// checked against brute-force leave-one-out refits (independent of Rippa's formula), and
// on constructed data whose best model is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "brute_force.h"
#include "fieldcal/errors.h"
#include "fieldcal/model_select.h"
#include "fieldcal/r2_select.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {
// RMS over nodes of |f_{-k}(P_k) - Q_k|, by N refits.
double bruteForceLoocv(const std::vector<Eigen::Vector3d>& P, const std::vector<Eigen::Vector3d>& Q,
                       const FitOptions& o) {
  double sum = 0;
  for (std::size_t k = 0; k < P.size(); ++k)
    sum += fieldcal::testing::bruteForceLooError(P, Q, k, o).squaredNorm();
  return std::sqrt(sum / double(P.size()));
}
}  // namespace

TEST(ModelSelect, ChoosesTheSmallestBruteForceLeaveOneOutError) {
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3, 0.6, 13);
  auto P = s.measuredPoints(), Q = s.truePoints();
  ModelSelection sel = selectModel(FitProblem(P, Q));
  ASSERT_EQ(sel.candidates.size(), defaultModelCandidates().size());
  std::string bestName;
  double best = 1e300;
  for (const auto& c : sel.candidates) {
    double brute = bruteForceLoocv(P, Q, c.options);
    EXPECT_NEAR(c.loocvRms, brute, 1e-7 * brute) << c.name;
    if (brute < best) {
      best = brute;
      bestName = c.name;
    }
  }
  EXPECT_EQ(modelName(sel.best), bestName);
  EXPECT_DOUBLE_EQ(sel.loocvRms, std::min_element(sel.candidates.begin(), sel.candidates.end(),
                                                  [](const auto& a, const auto& b) {
                                                    return a.loocvRms < b.loocvRms;
                                                  })->loocvRms);
}

TEST(ModelSelect, RanksByBruteForceLeaveOneOutOverTheInteriorNodes) {
  // 6 x 6 x 4 nodes: 4 x 4 x 2 = 32 interior ones, so the interior criterion applies. The
  // interior figure and the ranking are checked against brute-force refits.
  auto s = fieldcal::testing::latticeSnapshot(6, 6, 4, 0.6, 21);
  auto P = s.measuredPoints(), Q = s.truePoints();
  FitProblem problem(P, Q);
  ASSERT_EQ(std::count(problem.interior().begin(), problem.interior().end(), true), 32);
  ModelSelection sel = selectModel(problem, defaultModelCandidates(problem, 0.0));
  EXPECT_EQ(sel.criterion, "loocv_interior_rms");
  EXPECT_EQ(sel.candidates.size(), defaultModelCandidates().size() + 4);  // + smoothed r3, r
  double best = 1e300;
  FitOptions bestOptions;
  for (const auto& c : sel.candidates) {
    double sum = 0;
    for (std::size_t k = 0; k < P.size(); ++k)
      if (problem.interior()[k]) sum += fieldcal::testing::bruteForceLooError(P, Q, k, c.options).squaredNorm();
    const double brute = std::sqrt(sum / 32.0);
    EXPECT_NEAR(c.loocvInteriorRms, brute, 1e-7 * brute) << c.name << " smoothing " << c.options.smoothing;
    if (brute < best) best = brute, bestOptions = c.options;
  }
  EXPECT_EQ(modelName(sel.best), modelName(bestOptions));
  EXPECT_EQ(sel.best.smoothing, bestOptions.smoothing);
  EXPECT_NEAR(sel.score, best, 1e-7 * best);
}

TEST(ModelSelect, SmoothedCandidatesFollowTheNodeSpacing) {
  // Scaling the site by 10 scales h by 10: lambda = s * phi(h) scales by 10^3 for r^3 and
  // by 10 for r, so the candidate set means the same in any unit.
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 4, 0.4, 3);
  std::vector<Eigen::Vector3d> P = s.measuredPoints(), Q = s.truePoints(), P10, Q10;
  for (std::size_t i = 0; i < P.size(); ++i) P10.push_back(10 * P[i]), Q10.push_back(10 * Q[i]);
  auto a = defaultModelCandidates(FitProblem(P, Q), 0.0);
  auto b = defaultModelCandidates(FitProblem(P10, Q10), 0.0);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double k = a[i].kernel.family == KernelFamily::Polyharmonic ? a[i].kernel.exponent : 0;
    EXPECT_NEAR(b[i].smoothing, a[i].smoothing * std::pow(10.0, k), 1e-9 * b[i].smoothing);
  }
  // A user's smoothing replaces the smoothed variants.
  EXPECT_EQ(defaultModelCandidates(FitProblem(P, Q), 0.5).size(), defaultModelCandidates().size());
}

TEST(ModelSelect, AnAffineDistortionIsFittedExactlyNotByThePapersModel) {
  // Q = M P + t: every candidate with a linear tail reproduces it exactly (leave-one-out
  // error at rounding level); the paper's HMQ on true points without a tail cannot.
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 4);
  Eigen::Matrix3d M;
  M << 1.02, 0.05, 0, -0.03, 0.98, 0.02, 0.01, 0, 1.04;
  std::vector<Eigen::Vector3d> P = s.measuredPoints(), Q;
  for (const auto& p : P) Q.push_back(M * p + Eigen::Vector3d(4, -3, 7));
  ModelSelection sel = selectModel(FitProblem(P, Q));
  EXPECT_EQ(sel.best.poly, PolyTail::Linear);
  EXPECT_LT(sel.loocvRms, 1e-6);
  for (const auto& c : sel.candidates) {
    if (c.name == "hmq/position/none") {
      EXPECT_GT(c.loocvRms, 1e-3);
    }
  }
}

TEST(ModelSelect, FailuresAreRecordedNotChosen) {
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 4, 0.4, 9);
  FitProblem p(s.measuredPoints(), s.truePoints());
  std::vector<FitOptions> cands = defaultModelCandidates();
  FitOptions bad;
  bad.kernel = Kernel::polyharmonic(3);
  bad.poly = PolyTail::None;  // ill-posed: must be recorded, not chosen
  cands.push_back(bad);
  ModelSelection sel = selectModel(p, cands);
  for (const auto& c : sel.candidates) EXPECT_GE(c.score, sel.score);
  EXPECT_TRUE(std::isinf(sel.candidates.back().loocvRms));
  EXPECT_NE(sel.candidates.back().error.find("linear polynomial tail"), std::string::npos)
      << sel.candidates.back().error;
  EXPECT_THROW(selectModel(p, {bad}), FitError);
}

TEST(ModelSelect, ByTracksRanksOnTheChoosingHalfOnly) {
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 4, 0.4, 3);
  auto tracks = fieldcal::testing::straightTracks(20);
  auto [choose, report] = splitTracks(tracks);
  ASSERT_EQ(choose.tracks.size(), 2u);  // L0, L2
  ASSERT_EQ(report.tracks.size(), 2u);  // L1, L3
  EXPECT_EQ(choose.tracks[1].name, "L2");
  EXPECT_EQ(report.tracks[0].name, "L1");
  FitProblem p(s.measuredPoints(), s.truePoints());
  ModelSelection sel = selectModelByTracks(p, choose);
  for (const auto& c : sel.candidates) {
    EXPECT_GE(c.trackDeviation, sel.trackDeviation) << c.name;
    EXPECT_DOUBLE_EQ(c.trackDeviation, tracksObjective(p, c.options, choose)) << c.name;
  }
  EXPECT_THROW(selectModelByTracks(p, TrackSet{}), FitError);
}
