// Model selection by K-fold cross-validation: the fold errors and the nested choice of
// R^2 or lambda are checked against brute-force refits (independent of Rippa's formula and
// its block downdate), the rules against direct implementations, and constructed data
// whose best model is known (noise only: no correction; a rigid motion: rigid).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "brute_force.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/select/kfold.h"
#include "fieldcal/select/model_select.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/model/simple_models.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {

using Points = std::vector<Eigen::Vector3d>;

// Nodes of `points` outside `fold`.
Points without(const Points& points, const std::vector<std::size_t>& fold) {
  std::set<std::size_t> out(fold.begin(), fold.end());
  Points kept;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!out.count(i)) kept.push_back(points[i]);
  return kept;
}

// Mean over the training nodes of |f_{-k}(P_k) - Q_k|, by one refit per node.
double bruteForceLooMean(const Points& P, const Points& Q, const FitOptions& o) {
  double sum = 0;
  for (std::size_t k = 0; k < P.size(); ++k) sum += fieldcal::testing::bruteForceLooError(P, Q, k, o).norm();
  return sum / double(P.size());
}

FitOptions options(Kernel k, Target t, PolyTail p, double r2 = 0, double smoothing = 0) {
  FitOptions o;
  o.kernel = k;
  o.target = t;
  o.poly = p;
  o.r2 = r2;
  o.smoothing = smoothing;
  return o;
}

}  // namespace

TEST(KFold, FoldsPartitionTheNodesTheSameWayEveryTime) {
  const Folds a = makeFolds(37, 10, 1997), b = makeFolds(37, 10, 1997), c = makeFolds(37, 10, 7);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_EQ(a.size(), 10u);
  std::vector<int> seen(37, 0);
  for (const auto& f : a) {
    EXPECT_TRUE(f.size() == 3 || f.size() == 4);
    for (std::size_t i : f) ++seen[i];
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_EQ(makeFolds(4, 10, 1).size(), 4u);  // never more folds than nodes
  EXPECT_THROW(makeFolds(10, 1, 1), FitError);
  // Pinned: the same folds on every platform (SplitMix64, not std::shuffle); the value
  // comes from an independent Python implementation of SplitMix64 + Fisher-Yates.
  EXPECT_EQ(makeFolds(6, 3, 1997), (Folds{{2, 5}, {0, 1}, {3, 4}}));
}

TEST(KFold, SummaryStatistics) {
  const ErrorSummary s = summarizeErrors({1, 2, 3, 4, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);  // 3 + 0.85 * (4 - 3)
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(7.5));
  EXPECT_NEAR(s.se, std::sqrt(5.0 / 3.0 / 4.0), 1e-15);
}

TEST(KFold, HeldOutErrorsEqualBruteForceRefitsWithoutTheFold) {
  // One parameter value: the block formula's errors against refits on the training nodes.
  auto s = fieldcal::testing::latticeSnapshot(5, 4, 4, 0.5, 11);
  const Points P = s.measuredPoints(), Q = s.truePoints();
  const FitProblem problem(P, Q);
  const Folds folds = makeFolds(P.size(), 7, 3);
  for (const FitOptions& o :
       {options(Kernel::hmq(), Target::Position, PolyTail::None, 900),
        options(Kernel::hmq(), Target::Displacement, PolyTail::Linear, 2500),
        options(Kernel::polyharmonic(1), Target::Displacement, PolyTail::Linear, 0, 20),
        options(Kernel::polyharmonic(3), Target::Displacement, PolyTail::Linear, 0, 0)}) {
    const TunedKFold t = tunedKFold(problem, {o}, folds);
    ASSERT_TRUE(t.error.empty()) << t.error;
    for (const auto& fold : folds) {
      const auto brute = fieldcal::testing::bruteForceGroupErrors(P, Q, fold, o);
      for (std::size_t a = 0; a < fold.size(); ++a)
        EXPECT_NEAR(t.heldOut.errors[fold[a]], brute[a].norm(), 1e-7 * (1 + brute[a].norm())) << modelName(o);
    }
    EXPECT_NEAR(t.loocvMean[0], bruteForceLooMean(P, Q, o), 1e-7 * t.loocvMean[0]) << modelName(o);
  }
}

TEST(KFold, TheParameterIsChosenInsideEachTrainingFoldByItsOwnLeaveOneOut) {
  // Nested: for every fold, the grid value with the smallest leave-one-out mean over the
  // training nodes alone (brute force: one refit per training node and value), then the
  // held-out errors of the training fit with that value (brute force again).
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3, 0.8, 5);
  const Points P = s.measuredPoints(), Q = s.truePoints();
  const FitProblem problem(P, Q);
  const Folds folds = makeFolds(P.size(), 4, 9);
  std::vector<FitOptions> grid;
  for (double r2 : {200.0, 1500.0, 9000.0})
    grid.push_back(options(Kernel::hmq(), Target::Displacement, PolyTail::Linear, r2));
  const TunedKFold t = tunedKFold(problem, grid, folds);
  ASSERT_TRUE(t.error.empty());
  ASSERT_EQ(t.chosenPerFold.size(), folds.size());
  std::set<std::size_t> chosenValues;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    const Points Pt = without(P, folds[f]), Qt = without(Q, folds[f]);
    std::size_t best = 0;
    std::vector<double> scores;
    for (const auto& o : grid) scores.push_back(bruteForceLooMean(Pt, Qt, o));
    best = std::size_t(std::min_element(scores.begin(), scores.end()) - scores.begin());
    EXPECT_EQ(t.chosenPerFold[f], best) << "fold " << f;
    chosenValues.insert(best);
    const auto brute = fieldcal::testing::bruteForceGroupErrors(P, Q, folds[f], grid[best]);
    for (std::size_t a = 0; a < folds[f].size(); ++a)
      EXPECT_NEAR(t.heldOut.errors[folds[f][a]], brute[a].norm(), 1e-7 * (1 + brute[a].norm()));
  }
  // The full fit's value: the smallest leave-one-out mean over all nodes.
  std::vector<double> all;
  for (const auto& o : grid) all.push_back(bruteForceLooMean(P, Q, o));
  EXPECT_EQ(t.chosen, std::size_t(std::min_element(all.begin(), all.end()) - all.begin()));
}

TEST(SimpleModels, RecoverAKnownRigidAndAffineMotionExactly) {
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3);
  const Points P = s.truePoints();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(5, -7, 2);
  Eigen::Matrix3d A;
  A << 1.02, 0.05, 0, -0.03, 0.98, 0.02, 0.01, 0, 1.04;
  Points Qr, Qa;
  for (const auto& p : P) Qr.push_back(R * p + t), Qa.push_back(A * p + t);
  const Model rigid = fitSimpleModel(FitProblem(P, Qr), ModelForm::Rigid);
  const Model affine = fitSimpleModel(FitProblem(P, Qa), ModelForm::Affine);
  const Model none = fitSimpleModel(FitProblem(P, Qa), ModelForm::None);
  EXPECT_EQ(rigid.form, ModelForm::Rigid);
  for (std::size_t i = 0; i < P.size(); ++i) {
    EXPECT_LT((rigid.evaluate(P[i]) - Qr[i]).norm(), 1e-9);
    EXPECT_LT((affine.evaluate(P[i]) - Qa[i]).norm(), 1e-9);
    EXPECT_EQ(none.evaluate(P[i]), P[i]);
  }
  // A rigid fit to an affine motion stays a proper rotation.
  const Model r2 = fitSimpleModel(FitProblem(P, Qa), ModelForm::Rigid);
  const Eigen::Matrix3d Rf = r2.polyCoefficients.bottomRows<3>().transpose() + Eigen::Matrix3d::Identity();
  EXPECT_LT((Rf.transpose() * Rf - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_GT(Rf.determinant(), 0);
  for (const auto& a : rigid.coefficients) EXPECT_TRUE(a.isZero(0));
  EXPECT_THROW(fitSimpleModel(FitProblem(P, Qa), ModelForm::Interpolant), FitError);
}

TEST(SimpleModels, KFoldOfASimpleModelEqualsRefitsOnTheTrainingNodes) {
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3, 1.0, 2);
  const Points P = s.measuredPoints(), Q = s.truePoints();
  const FitProblem problem(P, Q);
  const Folds folds = makeFolds(P.size(), 5, 4);
  for (ModelForm form : {ModelForm::None, ModelForm::Rigid, ModelForm::Affine}) {
    const HeldOut h = simpleKFold(problem, form, folds);
    for (const auto& fold : folds) {
      const Model m = fitSimpleModel(FitProblem(without(P, fold), without(Q, fold)), form);
      for (std::size_t k : fold) EXPECT_NEAR(h.errors[k], (m.evaluate(P[k]) - Q[k]).norm(), 1e-9) << modelFormName(form);
    }
  }
}

TEST(ModelSelect, MinimumTakesTheSmallestBruteForceHeldOutMean) {
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3, 0.6, 13);
  const Points P = s.measuredPoints(), Q = s.truePoints();
  const FitProblem problem(P, Q);
  const Folds folds = makeFolds(P.size(), 5, kDefaultFoldSeed);
  // Fixed parameters, so that the brute force needs no nested tuning.
  ModelSpec spec;
  spec.r2.fix(1200.0);
  spec.smoothing.fix(5.0);
  const auto families = candidateFamilies(problem, spec);
  ASSERT_EQ(families.size(), 7u);  // none, rigid, affine, paper, hmq, r, r3
  const ModelSelection sel = selectModel(problem, families, SelectionRule::Minimum, folds);
  EXPECT_EQ(sel.criterion, "kfold_mean_error");
  double best = 1e300;
  std::size_t bestIndex = 0;
  for (std::size_t i = 0; i < families.size(); ++i) {
    double sum = 0;
    for (const auto& fold : folds) {
      if (families[i].form == ModelForm::Interpolant) {
        for (const auto& e : fieldcal::testing::bruteForceGroupErrors(P, Q, fold, families[i].grid[0])) sum += e.norm();
      } else {
        const Model m = fitSimpleModel(FitProblem(without(P, fold), without(Q, fold)), families[i].form);
        for (std::size_t k : fold) sum += (m.evaluate(P[k]) - Q[k]).norm();
      }
    }
    const double mean = sum / double(P.size());
    EXPECT_NEAR(sel.candidates[i].score, mean, 1e-7 * mean) << sel.candidates[i].name;
    if (mean < best) best = mean, bestIndex = i;
  }
  EXPECT_EQ(sel.chosen, bestIndex);
  EXPECT_DOUBLE_EQ(sel.bestScore, sel.score);
}

TEST(ModelSelect, OneStandardErrorTakesTheSimplestWithinOneStandardError) {
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 3, 2.0, 8);
  const FitProblem problem(s.measuredPoints(), s.truePoints());
  const auto families = candidateFamilies(problem, ModelSpec{});
  const Folds folds = makeFolds(problem.size(), 10, kDefaultFoldSeed);
  const ModelSelection min = selectModel(problem, families, SelectionRule::Minimum, folds);
  const ModelSelection se = selectModel(problem, families, SelectionRule::OneStandardError, folds);
  const ModelCandidate& best = min.chosenCandidate();
  EXPECT_DOUBLE_EQ(se.threshold, best.score + best.heldOut.se);
  // Rank: none < rigid < affine < interpolants by degrees of freedom.
  auto rank = [](const ModelCandidate& c) {
    const double form = c.form == ModelForm::None ? 0 : c.form == ModelForm::Rigid ? 1 : c.form == ModelForm::Affine ? 2 : 3;
    return std::make_pair(form, c.effectiveDof);
  };
  std::size_t expected = min.chosen;
  for (std::size_t i = 0; i < se.candidates.size(); ++i)
    if (se.candidates[i].score <= se.threshold && rank(se.candidates[i]) < rank(se.candidates[expected])) expected = i;
  EXPECT_EQ(se.chosen, expected);
  EXPECT_LE(se.score, se.threshold);
}

TEST(ModelSelect, NoiseWithoutStructureIsLeftUncorrected) {
  // Do no harm: the readings are the true points plus independent noise. No model can
  // predict noise at a held-out node, and every fitted one adds its own error.
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 4);
  std::mt19937 rng(4);
  std::normal_distribution<double> n01(0.0, 2.0);
  Points Q = s.truePoints(), P;
  for (const auto& q : Q) P.push_back(q + Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
  const FitProblem problem(P, Q);
  const ModelSelection sel =
      selectModel(problem, candidateFamilies(problem, ModelSpec{}), SelectionRule::Minimum,
                  makeFolds(P.size(), 10, kDefaultFoldSeed));
  EXPECT_EQ(sel.chosenCandidate().form, ModelForm::None) << sel.chosenCandidate().name;
  EXPECT_TRUE(sel.fellBack);
  ASSERT_NE(sel.bestInterpolant, ModelSelection::npos);
  EXPECT_GT(sel.candidates[sel.bestInterpolant].score, sel.score);
}

TEST(ModelSelect, ARigidMotionWithNoiseIsCorrectedRigidly) {
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 4);
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Points Q = s.truePoints(), P;
  for (const auto& q : Q) P.push_back(R * q + Eigen::Vector3d(3, 1, -2) + Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
  const FitProblem problem(P, Q);
  const ModelSelection sel =
      selectModel(problem, candidateFamilies(problem, ModelSpec{}), SelectionRule::Minimum,
                  makeFolds(P.size(), 10, kDefaultFoldSeed));
  EXPECT_EQ(sel.chosenCandidate().form, ModelForm::Rigid) << sel.chosenCandidate().name;
  EXPECT_TRUE(sel.fellBack);
}

TEST(ModelSelect, ASmoothWarpIsCorrectedByAnInterpolant) {
  auto s = fieldcal::testing::latticeSnapshot(6, 6, 4, 0.3, 1);
  const FitProblem problem(s.measuredPoints(), s.truePoints());
  const ModelSelection sel =
      selectModel(problem, candidateFamilies(problem, ModelSpec{}), SelectionRule::Minimum,
                  makeFolds(problem.size(), 10, kDefaultFoldSeed));
  EXPECT_EQ(sel.chosenCandidate().form, ModelForm::Interpolant);
  EXPECT_FALSE(sel.fellBack);
  // Far better than no correction (the warp moves nodes by ~10 cm).
  EXPECT_LT(sel.score, 0.2 * sel.candidates[0].score);
}

TEST(ModelSelect, FixedPartsNarrowTheCandidates) {
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3, 0.4, 3);
  const FitProblem problem(s.measuredPoints(), s.truePoints());
  ModelSpec spec;
  auto names = [&](const ModelSpec& sp) {
    std::vector<std::string> out;
    for (const auto& f : candidateFamilies(problem, sp)) out.push_back(familyName(f));
    return out;
  };
  EXPECT_EQ(names(spec), (std::vector<std::string>{"none", "rigid", "affine", "hmq/position/none",
                                                  "hmq/displacement/linear", "r/displacement/linear",
                                                  "r3/displacement/linear"}));
  spec.kernel.fix(Kernel::hmq());
  EXPECT_EQ(names(spec), (std::vector<std::string>{"hmq/position/none", "hmq/displacement/linear"}));
  spec.tail.fix(PolyTail::Constant);  // no default family: one made from the fixed parts
  EXPECT_EQ(names(spec), (std::vector<std::string>{"hmq/displacement/constant"}));
  ModelSpec form;
  form.form.fix(ModelForm::Affine);
  EXPECT_EQ(names(form), (std::vector<std::string>{"affine"}));
  ModelSpec lambda;
  lambda.smoothing.fix(3.0);
  for (const auto& f : candidateFamilies(problem, lambda)) {
    if (f.form != ModelForm::Interpolant) continue;
    for (const auto& g : f.grid) EXPECT_EQ(g.smoothing, 3.0);
    EXPECT_EQ(f.grid.size(), f.base.kernel.usesR2() ? r2Grid(problem).size() : 1u);
  }
}

TEST(ModelSelect, GridsFollowTheNodeSpacing) {
  // Scaling the site by 10 scales h by 10: R^2 by 100, lambda by 10^k for r^k.
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3, 0.4, 3);
  Points P = s.measuredPoints(), Q = s.truePoints(), P10, Q10;
  for (std::size_t i = 0; i < P.size(); ++i) P10.push_back(10 * P[i]), Q10.push_back(10 * Q[i]);
  const FitProblem a(P, Q), b(P10, Q10);
  const auto ra = r2Grid(a), rb = r2Grid(b);
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_NEAR(rb[i], 100 * ra[i], 1e-9 * rb[i]);
  for (int k : {1, 3}) {
    const auto la = smoothingGrid(a, Kernel::polyharmonic(k)), lb = smoothingGrid(b, Kernel::polyharmonic(k));
    for (std::size_t i = 0; i < la.size(); ++i) EXPECT_NEAR(lb[i], la[i] * std::pow(10.0, k), 1e-9 * (1 + lb[i]));
  }
}

TEST(ModelSelect, FailuresAreRecordedNotChosen) {
  auto s = fieldcal::testing::latticeSnapshot(4, 4, 3, 0.4, 9);
  const FitProblem p(s.measuredPoints(), s.truePoints());
  std::vector<CandidateFamily> families = candidateFamilies(p, ModelSpec{});
  CandidateFamily bad;
  bad.base = options(Kernel::polyharmonic(3), Target::Displacement, PolyTail::None);  // ill-posed
  bad.grid = {bad.base};
  families.push_back(bad);
  const Folds folds = makeFolds(p.size(), 10, 1);
  const ModelSelection sel = selectModel(p, families, SelectionRule::Minimum, folds);
  EXPECT_TRUE(std::isinf(sel.candidates.back().score));
  EXPECT_NE(sel.candidates.back().error.find("linear polynomial tail"), std::string::npos) << sel.candidates.back().error;
  EXPECT_NE(sel.chosen, families.size() - 1);
  EXPECT_THROW(selectModel(p, {bad}, SelectionRule::Minimum, folds), FitError);
}

TEST(ModelSelect, ByTracksRanksOnTheChoosingHalfOnly) {
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 4, 0.4, 3);
  auto tracks = fieldcal::testing::straightTracks(20);
  auto [choose, report] = splitTracks(tracks);
  ASSERT_EQ(choose.tracks.size(), 2u);  // L0, L2
  EXPECT_EQ(choose.tracks[1].name, "L2");
  EXPECT_EQ(report.tracks[0].name, "L1");
  const FitProblem p(s.measuredPoints(), s.truePoints());
  const ModelSelection sel = selectModelByTracks(p, choose, candidateFamilies(p, ModelSpec{}),
                                                 makeFolds(p.size(), 10, 1));
  EXPECT_EQ(sel.criterion, "track_max_deviation");
  for (const auto& c : sel.candidates) {
    EXPECT_GE(c.trackDeviation, sel.score) << c.name;
    if (c.form == ModelForm::Interpolant) {
      EXPECT_DOUBLE_EQ(c.trackDeviation, tracksObjective(p, c.options, choose)) << c.name;
    }
  }
  EXPECT_THROW(selectModelByTracks(p, TrackSet{}, candidateFamilies(p, ModelSpec{}), makeFolds(p.size(), 10, 1)),
               FitError);
}
