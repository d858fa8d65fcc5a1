// Progress, cancel and threads of the automatic choice (select/progress.h): the result
// with several threads is the serial one bit for bit, progress rises to its total one
// call at a time, and a cancel stops the choice early with FitCancelled and no result.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "fieldcal/base/errors.h"
#include "fieldcal/select/kfold.h"
#include "fieldcal/select/model_select.h"
#include "fieldcal/select/progress.h"
#include "fieldcal/select/recommended_fit.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {

FitProblem latticeProblem(int nx, int ny, int nz, double noise = 0.4, unsigned seed = 3) {
  auto s = fieldcal::testing::latticeSnapshot(nx, ny, nz, noise, seed);
  return FitProblem(s.measuredPoints(), s.truePoints());
}

// Equal as bits (NaN equal to NaN), so that "the same numbers" means exactly that.
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSameBits(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(sameBits(a[i], b[i])) << what << "[" << i << "]";
}

void expectSameSelection(const ModelSelection& a, const ModelSelection& b) {
  EXPECT_EQ(a.chosen, b.chosen);
  EXPECT_TRUE(sameBits(a.score, b.score));
  EXPECT_TRUE(sameBits(a.threshold, b.threshold));
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const ModelCandidate &x = a.candidates[i], &y = b.candidates[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.error, y.error) << x.name;
    EXPECT_TRUE(sameBits(x.options.r2, y.options.r2)) << x.name;
    EXPECT_TRUE(sameBits(x.options.smoothing, y.options.smoothing)) << x.name;
    EXPECT_TRUE(sameBits(x.heldOut.mean, y.heldOut.mean)) << x.name;
    EXPECT_TRUE(sameBits(x.heldOut.se, y.heldOut.se)) << x.name;
    EXPECT_TRUE(sameBits(x.loocvMean, y.loocvMean)) << x.name;
    EXPECT_TRUE(sameBits(x.loocvRms, y.loocvRms)) << x.name;
    EXPECT_TRUE(sameBits(x.effectiveDof, y.effectiveDof)) << x.name;
    EXPECT_TRUE(sameBits(x.pairedSe, y.pairedSe)) << x.name;
    expectSameBits(x.heldOutErrors, y.heldOutErrors, x.name);
  }
}

void expectSameFit(const RecommendedFit& a, const RecommendedFit& b) {
  ASSERT_TRUE(a.selection && b.selection);
  expectSameSelection(*a.selection, *b.selection);
  EXPECT_EQ(modelSpecToJson(a.spec), modelSpecToJson(b.spec));
  ASSERT_EQ(a.fit.model.coefficients.size(), b.fit.model.coefficients.size());
  for (std::size_t i = 0; i < a.fit.model.coefficients.size(); ++i)
    for (int d = 0; d < 3; ++d)
      EXPECT_TRUE(sameBits(a.fit.model.coefficients[i][d], b.fit.model.coefficients[i][d]));
}

// Progress as recorded by a callback (which core calls one at a time).
struct Recorder {
  std::vector<Progress> calls;
  std::mutex mutex;
  std::function<void(const Progress&)> callback() {
    return [this](const Progress& p) {
      // Concurrent calls would be a bug: try_lock fails then.
      ASSERT_TRUE(mutex.try_lock());
      calls.push_back(p);
      mutex.unlock();
    };
  }
};

}  // namespace

TEST(SelectThreads, SeveralThreadsGiveTheSerialChoiceBitForBit) {
  const FitProblem problem = latticeProblem(6, 6, 4);  // 144 nodes: Eigen's solver
  const ModelSpec spec = recommendedSpec();
  RecommendOptions serial, parallel;
  serial.threads = 1;
  parallel.threads = 3;
  const RecommendedFit a = recommendFit(problem, spec, serial);
  const RecommendedFit b = recommendFit(problem, spec, parallel);
  expectSameFit(a, b);
}

TEST(SelectThreads, OneTunedFamilyOverThreadsIsTheSerialOne) {
  // A fixed kernel leaves one family: its grid values go to the threads.
  const FitProblem problem = latticeProblem(5, 5, 4);
  const std::vector<FitOptions> grid = [&] {
    ModelSpec spec = recommendedSpec();
    spec.kernel = {Kernel::hmq(), PartOrigin::User, ""};
    spec.target = {Target::Displacement, PartOrigin::User, ""};
    return candidateFamilies(problem, spec).at(0).grid;
  }();
  ASSERT_GT(grid.size(), 1u);
  const Folds folds = makeFolds(problem.size(), 10, 1997);
  const TunedKFold a = tunedKFold(problem, grid, folds, nullptr, "", 1);
  const TunedKFold b = tunedKFold(problem, grid, folds, nullptr, "", 4);
  EXPECT_EQ(a.chosen, b.chosen);
  EXPECT_EQ(a.chosenPerFold, b.chosenPerFold);
  EXPECT_EQ(a.error, b.error);
  expectSameBits(a.loocvMean, b.loocvMean, "loocvMean");
  expectSameBits(a.effectiveDof, b.effectiveDof, "dof");
  expectSameBits(a.heldOut.errors, b.heldOut.errors, "held out");
}

TEST(SelectThreads, AboveTheDenseThresholdTooWhenAsked) {
  // 7x7x10 = 490 nodes, 494 unknowns: the LAPACK path, two factorisations at once.
  const FitProblem problem = latticeProblem(7, 7, 10);
  ModelSpec spec = recommendedSpec();
  spec.folds = 5;
  RecommendOptions serial, parallel;
  serial.threads = 1;
  parallel.threads = 2;
  expectSameFit(recommendFit(problem, spec, serial), recommendFit(problem, spec, parallel));
}

TEST(SelectProgress, RisesOneCallAtATimeToTheTotal) {
  const FitProblem problem = latticeProblem(5, 5, 4);
  const ModelSpec spec = recommendedSpec();
  const std::size_t units = selectionUnits(candidateFamilies(problem, spec)) + 1;  // + the final fit
  for (int threads : {1, 3}) {
    Recorder rec;
    RecommendOptions o;
    o.threads = threads;
    o.progress = rec.callback();
    recommendFit(problem, spec, o);
    ASSERT_FALSE(rec.calls.empty());
    std::size_t last = 0;
    for (const Progress& p : rec.calls) {
      EXPECT_EQ(p.total, units);
      EXPECT_GE(p.done, last);
      EXPECT_FALSE(p.what.empty());
      last = p.done;
    }
    EXPECT_EQ(rec.calls.back().done, units) << threads << " threads";
    EXPECT_EQ(rec.calls.size(), units) << "one call per unit";
  }
}

TEST(SelectProgress, TheR2MethodsReportTooAndAFixedFitDoesNot) {
  const FitProblem problem = latticeProblem(5, 5, 4);
  ModelSpec spec = recommendedSpec();
  spec.method = R2Method::Loocv;
  Recorder rec;
  RecommendOptions o;
  o.progress = rec.callback();
  recommendFit(problem, spec, o);
  ASSERT_FALSE(rec.calls.empty());
  EXPECT_EQ(rec.calls.back().done, rec.calls.back().total);
  for (std::size_t i = 1; i < rec.calls.size(); ++i) EXPECT_GE(rec.calls[i].done, rec.calls[i - 1].done);

  spec.method = R2Method::Fixed;
  spec.r2 = {100.0, PartOrigin::User, ""};
  Recorder fixed;
  o.progress = fixed.callback();
  recommendFit(problem, spec, o);
  EXPECT_TRUE(fixed.calls.empty());
}

TEST(SelectProgress, TheChoiceByTracksCountsItsTrackEvaluations) {
  const FitProblem problem = latticeProblem(5, 5, 4);
  const TrackSet tracks = fieldcal::testing::straightTracks();
  const ModelSpec spec = recommendedSpec();
  const auto families = candidateFamilies(problem, spec);
  RecommendOptions serial, parallel;
  serial.threads = 1;
  parallel.threads = 3;
  serial.tracks = parallel.tracks = &tracks;
  Recorder rec;
  parallel.progress = rec.callback();
  const RecommendedFit a = recommendFit(problem, spec, serial), b = recommendFit(problem, spec, parallel);
  expectSameFit(a, b);
  for (std::size_t i = 0; i < a.selection->candidates.size(); ++i)
    EXPECT_TRUE(sameBits(a.selection->candidates[i].trackDeviation, b.selection->candidates[i].trackDeviation));
  ASSERT_FALSE(rec.calls.empty());
  EXPECT_EQ(rec.calls.back().total, selectionUnits(families) + families.size() + 1);
  EXPECT_EQ(rec.calls.back().done, rec.calls.back().total);
  EXPECT_EQ(rec.calls.size(), rec.calls.back().total);
}

TEST(SelectCancel, StopsEarlyWithFitCancelledAndNoResult) {
  const FitProblem problem = latticeProblem(5, 5, 4);
  const ModelSpec spec = recommendedSpec();
  const std::size_t units = selectionUnits(candidateFamilies(problem, spec)) + 1;
  for (int threads : {1, 2}) {
    std::atomic<bool> cancel{false};
    std::size_t calls = 0;
    RecommendOptions o;
    o.threads = threads;
    o.cancel = &cancel;
    o.progress = [&](const Progress& p) {
      ++calls;
      if (p.done >= 3) cancel = true;  // as a user pressing Cancel early
    };
    EXPECT_THROW(recommendFit(problem, spec, o), FitCancelled);
    // Each thread finishes at most the unit it had started.
    EXPECT_LE(calls, std::size_t(3 + threads)) << threads << " threads";
    EXPECT_LT(calls, units / 2);
  }
}

TEST(SelectCancel, IsNotAFitErrorAndCancelsTheR2MethodsToo) {
  static_assert(!std::is_base_of_v<FitError, FitCancelled>, "a skipped candidate must not swallow a cancel");
  const FitProblem problem = latticeProblem(5, 5, 4);
  ModelSpec spec = recommendedSpec();
  spec.method = R2Method::Loocv;
  std::atomic<bool> cancel{true};
  RecommendOptions o;
  o.cancel = &cancel;
  EXPECT_THROW(recommendFit(problem, spec, o), FitCancelled);
  spec.method = R2Method::Auto;
  EXPECT_THROW(recommendFit(problem, spec, o), FitCancelled);
}

TEST(SelectThreads, ParallelForRethrowsTheLowestTasksError) {
  std::vector<int> done(20, 0);
  try {
    parallelFor(20, 4, nullptr, [&](std::size_t i) {
      done[i] = 1;
      if (i == 5 || i == 13) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 5");
  }
  EXPECT_EQ(std::count(done.begin(), done.end(), 1), 20);  // an error does not stop the others
}

TEST(SelectThreads, TheAutomaticCountIsWithinTheMachine) {
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  for (std::size_t unknowns : {50u, 148u, 404u, 1004u, 5000u}) {
    const int t = selectionThreads(unknowns, 0);
    EXPECT_GE(t, 1);
    EXPECT_LE(t, std::max(cores, 1));
  }
  EXPECT_EQ(selectionThreads(1004, 3), 3);
}
