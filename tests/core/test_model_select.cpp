// Model selection: the scores are checked against brute-force leave-one-out refits
// (independent of Rippa's formula); rule Minimum takes the smallest, the one-standard-error
// rule the fewest degrees of freedom within one standard error of it (checked against
// brute-force degrees of freedom and a direct implementation of the rule); and constructed
// data whose best model is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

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
  ModelSelection sel = selectModel(FitProblem(P, Q), defaultModelCandidates(), SelectionRule::Minimum);
  EXPECT_EQ(sel.rule, "minimum");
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
  ModelSelection sel = selectModel(problem, defaultModelCandidates(problem, 0.0), SelectionRule::Minimum);
  EXPECT_EQ(sel.criterion, "loocv_interior_rms");
  EXPECT_EQ(sel.candidates.size(), defaultModelCandidates().size() + 6);  // + smoothed r3, r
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

namespace {
// tr H by n refits: the fitted value at node j when the targets are the unit vector e_x
// at node j and zero elsewhere (displacement target: Q = P + e_x at node j).
double bruteForceDof(const std::vector<Eigen::Vector3d>& P, const FitOptions& o) {
  double trace = 0;
  for (std::size_t j = 0; j < P.size(); ++j) {
    std::vector<Eigen::Vector3d> Q = P;
    Q[j].x() += 1.0;
    const FitResult fit = FitProblem(P, Q).fit(o);
    trace += fit.model.evaluate(P[j]).x() - P[j].x();
  }
  return trace;
}
}  // namespace

TEST(ModelSelect, EffectiveDegreesOfFreedomMatchTheTraceOfTheBruteForceHatMatrix) {
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 3, 0.8, 5);
  auto P = s.measuredPoints(), Q = s.truePoints();
  FitProblem problem(P, Q);
  for (const FitOptions& o : defaultModelCandidates(problem, 0.0)) {
    if (o.kernel.usesR2()) continue;  // the multiquadrics: their R^2 is tuned first
    const double dof = problem.leaveOneOut(o).effectiveDof;
    EXPECT_NEAR(dof, bruteForceDof(P, o), 1e-6 * double(P.size())) << modelName(o) << " " << o.smoothing;
    if (o.smoothing == 0) EXPECT_NEAR(dof, double(P.size()), 1e-6);  // an interpolant
    else EXPECT_LT(dof, double(P.size()) - 1);
    EXPECT_GE(dof, 4.0 - 1e-6);  // the linear tail is never smoothed away
  }
}

TEST(ModelSelect, OneStandardErrorRuleTakesTheFewestDegreesOfFreedomNearTheBest) {
  // Noisy nodes (1.5 cm) on a smooth warp: several candidates score within one standard
  // error of each other. The rule is re-implemented here from brute-force leave-one-out
  // errors over the interior nodes and brute-force degrees of freedom.
  auto s = fieldcal::testing::latticeSnapshot(6, 6, 4, 1.5, 8);
  auto P = s.measuredPoints(), Q = s.truePoints();
  FitProblem problem(P, Q);
  const auto candidates = defaultModelCandidates(problem, 0.0);
  ModelSelection sel = selectModel(problem, candidates);
  ModelSelection minimum = selectModel(problem, candidates, SelectionRule::Minimum);
  EXPECT_EQ(sel.rule, "one_standard_error");
  ASSERT_EQ(sel.candidates.size(), candidates.size());
  std::vector<std::vector<double>> sq(candidates.size());
  std::vector<double> mse(candidates.size()), dof(candidates.size());
  std::size_t best = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const FitOptions& o = sel.candidates[i].options;
    for (std::size_t k = 0; k < P.size(); ++k)
      if (problem.interior()[k]) sq[i].push_back(fieldcal::testing::bruteForceLooError(P, Q, k, o).squaredNorm());
    for (double v : sq[i]) mse[i] += v / double(sq[i].size());
    dof[i] = o.kernel.usesR2() ? double(P.size()) : bruteForceDof(P, o);
    if (mse[i] < mse[best]) best = i;
  }
  double var = 0;
  for (double v : sq[best]) var += (v - mse[best]) * (v - mse[best]) / double(sq[best].size() - 1);
  const double threshold = mse[best] + std::sqrt(var / double(sq[best].size()));
  std::size_t expected = best;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (mse[i] <= threshold && dof[i] < dof[expected] - 1e-6) expected = i;
  EXPECT_EQ(minimum.chosen, best);
  EXPECT_EQ(sel.chosen, expected) << "chose " << sel.candidates[sel.chosen].name << " "
                                  << sel.candidates[sel.chosen].options.smoothing;
  EXPECT_NEAR(sel.threshold * sel.threshold, threshold, 1e-6 * threshold);
  EXPECT_NEAR(sel.bestScore, std::sqrt(mse[best]), 1e-7 * sel.bestScore);
  EXPECT_EQ(sel.best.smoothing, sel.candidates[sel.chosen].options.smoothing);
  // On this noisy site the rule does move: a smoother candidate than the minimum's.
  EXPECT_LT(sel.candidates[sel.chosen].effectiveDof, minimum.candidates[minimum.chosen].effectiveDof);
  EXPECT_GT(sel.score, sel.bestScore);
}

namespace {
FitProblem latticeProblem(const Snapshot& s) {
  FitProblem p(s.measuredPoints(), s.truePoints());
  std::vector<std::array<int, 3>> ijk;
  for (const auto& n : s.nodes) ijk.push_back(*n.ijk);
  p.setLatticeIndices(ijk);
  return p;
}
}  // namespace

TEST(ModelSelect, WithLatticeIndicesScoresByLeavingOutPlanes) {
  // The score is the RMS over interior nodes of refits without each interior lattice
  // plane (checked by brute force); without indices the same snapshot is scored by LOOCV.
  auto s = fieldcal::testing::latticeSnapshot(6, 6, 4, 0.6, 21);
  auto P = s.measuredPoints(), Q = s.truePoints();
  FitProblem problem = latticeProblem(s);
  ASSERT_EQ(problem.latticePlanes().size(), 4u + 4u + 2u);
  const auto candidates = defaultModelCandidates(problem, 0.0);
  ModelSelection sel = selectModel(problem, candidates, SelectionRule::Minimum);
  EXPECT_EQ(sel.criterion, "plane_out_interior_rms");
  double best = 1e300;
  std::size_t bestIndex = 0;
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const auto& c = sel.candidates[i];
    double sq = 0;
    std::size_t n = 0;
    for (const auto& g : problem.latticePlanes()) {
      const auto e = fieldcal::testing::bruteForceGroupErrors(P, Q, g, c.options);
      for (std::size_t a = 0; a < g.size(); ++a)
        if (problem.interior()[g[a]]) sq += e[a].squaredNorm(), ++n;
    }
    const double brute = std::sqrt(sq / double(n));
    EXPECT_NEAR(c.planeOutRms, brute, 1e-7 * brute) << c.name << " " << c.options.smoothing;
    EXPECT_DOUBLE_EQ(c.score, c.planeOutRms);
    if (brute < best) best = brute, bestIndex = i;
  }
  EXPECT_EQ(sel.chosen, bestIndex);
  EXPECT_EQ(selectModel(FitProblem(P, Q), candidates).criterion, "loocv_interior_rms");
}

TEST(ModelSelect, LeavingOutPlanesChoosesWellBetweenTheNodes) {
  // Exact nodes on the analytic warp: the ground truth is the error at 500 random points
  // strictly inside the lattice (not at nodes), where the correction is used. The model
  // chosen by leaving out planes must be close to the best candidate there.
  auto s = fieldcal::testing::latticeSnapshot(6, 6, 4, 0.0, 1);
  FitProblem problem = latticeProblem(s);
  const ModelSelection sel = selectModel(problem, defaultModelCandidates(problem, 0.0));
  ASSERT_EQ(sel.criterion, "plane_out_interior_rms");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < 500; ++i) truth.push_back({20 + 200 * u(rng), 20 + 200 * u(rng), 45 + 150 * u(rng)});
  auto betweenNodesRms = [&](const FitOptions& o) {
    const Model m = problem.fit(o).model;
    double sq = 0;
    for (const auto& q : truth) sq += (m.evaluate(fieldcal::testing::analyticWarp(q)) - q).squaredNorm();
    return std::sqrt(sq / double(truth.size()));
  };
  double best = 1e300;
  double worst = 0;
  for (const auto& c : sel.candidates) {
    best = std::min(best, betweenNodesRms(c.options));
    worst = std::max(worst, betweenNodesRms(c.options));
  }
  // Measured: the choice (hmq) 0.050 cm, the best (rmq) 0.038, the worst (r, lambda = h)
  // 0.38; hmq and rmq score within 4 % of each other with the planes left out.
  ASSERT_GT(worst, 5 * best);  // the candidates differ enough for the choice to matter
  EXPECT_LE(betweenNodesRms(sel.best), 1.5 * best) << "chose " << modelName(sel.best) << " " << sel.best.smoothing;
}

TEST(ModelSelect, SelectionRuleNamesRoundTrip) {
  for (SelectionRule r : {SelectionRule::Minimum, SelectionRule::OneStandardError})
    EXPECT_EQ(parseSelectionRule(selectionRuleName(r)), r);
  EXPECT_EQ(parseSelectionRule("1se"), SelectionRule::OneStandardError);
  EXPECT_EQ(parseSelectionRule("min"), SelectionRule::Minimum);
  EXPECT_FALSE(parseSelectionRule("best"));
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
  for (const auto& c : sel.candidates) EXPECT_GE(c.score, sel.bestScore);
  EXPECT_LE(sel.score, sel.threshold);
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
