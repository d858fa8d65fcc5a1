// The fast corrector against the scalar reference Model::evaluate, for every kernel, with
// node counts that exercise the SIMD padding, single and batched, from many threads.
#include <gtest/gtest.h>

#include <thread>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/model/fit.h"
#include "synthetic.h"

using namespace fieldcal;

TEST(Corrector, MatchesScalarReferenceForEveryKernelAndPadding) {
  for (int nx : {2, 3, 5, 6}) {
    auto s = fieldcal::testing::latticeSnapshot(nx, 3, 3);
    FitProblem problem(s.measuredPoints(), s.truePoints());
    for (Kernel k : {Kernel::hmq(), Kernel::rmq(), Kernel{KernelFamily::Multiquadric, 0.25},
                     Kernel::polyharmonic(1), Kernel::polyharmonic(3)}) {
      FitOptions o;
      o.kernel = k;
      o.r2 = 800;
      FitResult r = problem.fit(o);
      Corrector c(r.model);
      EXPECT_EQ(c.centerCount(), s.nodes.size());
      for (const auto& q : fieldcal::testing::queryPoints(100)) {
        Eigen::Vector3d ref = r.model.evaluate(q);
        Eigen::Vector3d got = c.correct(q);
        // Summation order differs (vector lanes): allow 1e-12 relative.
        EXPECT_LT((got - ref).norm(), 1e-12 * std::max(1.0, ref.norm())) << k.name() << " n=" << s.nodes.size();
      }
    }
  }
}

TEST(Corrector, EveryCompiledSimdPathMatchesTheScalarReference) {
  auto s = fieldcal::testing::latticeSnapshot(5, 5, 5);  // 125 nodes: not a multiple of 8
  FitProblem problem(s.measuredPoints(), s.truePoints());
  int tested = 0;
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (!Corrector::supports(level)) {
      EXPECT_THROW(Corrector(problem.fit(FitOptions{}).model, level), std::invalid_argument);
      continue;
    }
    ++tested;
    for (Kernel k : {Kernel::hmq(), Kernel::rmq(), Kernel{KernelFamily::Multiquadric, 0.25},
                     Kernel::polyharmonic(1), Kernel::polyharmonic(3)}) {
      FitOptions o;
      o.kernel = k;
      o.r2 = 500;
      FitResult r = problem.fit(o);
      Corrector c(r.model, level);
      EXPECT_EQ(c.simdLevel(), level);
      for (const auto& q : fieldcal::testing::queryPoints(200, 17)) {
        Eigen::Vector3d ref = r.model.evaluate(q);
        // Tolerance: 1e-12 relative (lane-wise partial sums and FMA contraction differ
        // from the sequential scalar sum by a few ulps of the largest terms).
        EXPECT_LT((c.correct(q) - ref).norm(), 1e-12 * std::max(1.0, ref.norm()))
            << simdLevelName(level) << " " << k.name();
      }
    }
  }
  EXPECT_GE(tested, 1);
  EXPECT_NE(Corrector(problem.fit(FitOptions{}).model).simdLevel(), SimdLevel::Auto);
}

TEST(Corrector, BatchEqualsSingleAndAliasingWorks) {
  auto s = fieldcal::testing::latticeSnapshot();
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
  Corrector c(r.model);
  auto q = fieldcal::testing::queryPoints(10000);
  std::vector<double> in, out1(3 * q.size()), out2(3 * q.size());
  for (const auto& p : q) in.insert(in.end(), {p.x(), p.y(), p.z()});
  c.correctBatch(in.data(), out1.data(), q.size(), 1);
  c.correctBatch(in.data(), out2.data(), q.size(), 2);
  EXPECT_EQ(out1, out2);  // same code path per reading: bit-identical
  for (std::size_t i = 0; i < q.size(); i += 997) {
    double single[3];
    c.correct(&in[3 * i], single);
    EXPECT_EQ(single[0], out1[3 * i]);
    EXPECT_EQ(single[2], out1[3 * i + 2]);
    double alias[3] = {in[3 * i], in[3 * i + 1], in[3 * i + 2]};
    c.correct(alias, alias);
    EXPECT_EQ(alias[1], out1[3 * i + 1]);
  }
}

TEST(Corrector, ConcurrentUseOfOneInstanceIsConsistent) {
  auto s = fieldcal::testing::latticeSnapshot();
  FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
  const Corrector c(r.model);
  auto q = fieldcal::testing::queryPoints(2000);
  std::vector<Eigen::Vector3d> expected;
  for (const auto& p : q) expected.push_back(c.correct(p));
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep)
        for (std::size_t i = 0; i < q.size(); ++i)
          if (c.correct(q[i]) != expected[i]) ++mismatches[std::size_t(t)];
    });
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}
