// Many threads correcting at once through one shared Corrector and through one shared
// fieldcal_corrector* (C API), each result compared with a single-threaded reference.
// Built in the ThreadSanitizer configuration by scripts/sanitize.sh (build-tsan), where a
// data race fails the test; in the normal build it checks the results only.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "fieldcal/model/fit.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/fieldcal.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {
constexpr int kThreads = 8;
constexpr int kQueries = 400;

struct Fixture {
  Calibration cal;
  std::vector<Eigen::Vector3d> queries = fieldcal::testing::queryPoints(kQueries);
  std::vector<Eigen::Vector3d> expected;
  Fixture() {
    auto s = fieldcal::testing::latticeSnapshot(4, 4, 3);
    FitResult r = FitProblem(s.measuredPoints(), s.truePoints()).fit(FitOptions{});
    cal = makeCalibration(r, Unit::Centimetre, {}, {});
    Corrector ref(cal.model);
    for (const auto& q : queries) expected.push_back(ref.correct(q));
  }
};

template <class Body>
int runThreads(Body body) {
  std::atomic<int> mismatches{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      while (!go.load()) std::this_thread::yield();  // start together
      mismatches += body(t);
    });
  go = true;
  for (auto& th : threads) th.join();
  return mismatches.load();
}
}  // namespace

TEST(Concurrency, OneCorrectorManyThreads) {
  Fixture f;
  Corrector shared(f.cal.model);
  int bad = runThreads([&](int t) {
    int m = 0;
    for (int rep = 0; rep < 3; ++rep)
      for (int i = (t * 37) % kQueries, n = 0; n < kQueries; ++n, i = (i + 1) % kQueries) {
        const auto& q = f.queries[std::size_t(i)];
        if (shared.correct(q) != f.expected[std::size_t(i)]) ++m;
      }
    // Batches, some split over threads inside correctBatch as well.
    std::vector<double> in, out(3 * kQueries);
    for (const auto& q : f.queries) in.insert(in.end(), {q.x(), q.y(), q.z()});
    shared.correctBatch(in.data(), out.data(), kQueries, t % 2 == 0 ? 1u : 2u);
    for (int i = 0; i < kQueries; ++i)
      for (long k = 0; k < 3; ++k)
        if (out[std::size_t(3 * i + k)] != f.expected[std::size_t(i)][k]) ++m;
    return m;
  });
  EXPECT_EQ(bad, 0);
}

TEST(Concurrency, OneCApiHandleManyThreads) {
  Fixture f;
  std::string path = ::testing::TempDir() + "concurrency_cal.json";
  writeCalibrationFile(f.cal, path);
  char err[256];
  fieldcal_corrector* c = fieldcal_open(path.c_str(), err, sizeof err);
  ASSERT_NE(c, nullptr) << err;
  int bad = runThreads([&](int t) {
    int m = 0;
    for (int rep = 0; rep < 3; ++rep)
      for (int i = (t * 53) % kQueries, n = 0; n < kQueries; ++n, i = (i + 1) % kQueries) {
        const auto& q = f.queries[std::size_t(i)];
        double in[3] = {q.x(), q.y(), q.z()}, out[3];
        if (fieldcal_correct(c, in, out) != 0) ++m;
        if (Eigen::Vector3d(out[0], out[1], out[2]) != f.expected[std::size_t(i)]) ++m;
      }
    std::vector<double> in, out(3 * kQueries);
    for (const auto& q : f.queries) in.insert(in.end(), {q.x(), q.y(), q.z()});
    if (fieldcal_correct_batch(c, in.data(), out.data(), kQueries) != 0) ++m;
    for (int i = 0; i < kQueries; ++i)
      for (long k = 0; k < 3; ++k)
        if (out[std::size_t(3 * i + k)] != f.expected[std::size_t(i)][k]) ++m;
    (void)fieldcal_center_count(c);
    (void)fieldcal_units(c);
    return m;
  });
  EXPECT_EQ(bad, 0);
  fieldcal_close(c);
  std::remove(path.c_str());
}
