// The core's thread utility (fieldcal/base/parallel.h): coverage, exceptions, cancel, grain.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/parallel.h"

namespace fieldcal {
namespace {

ParallelOptions on(unsigned threads) {
  ParallelOptions o;
  o.threads = threads;
  return o;
}

TEST(Parallel, RunsEveryIndexExactlyOnce) {
  for (std::size_t n : {0u, 1u, 7u, 1000u})
    for (unsigned threads : {1u, 2u, 8u}) {
      std::vector<std::atomic<int>> runs(n);
      parallelFor(n, on(threads), [&](std::size_t i) { ++runs[i]; });
      for (std::size_t i = 0; i < n; ++i)
        EXPECT_EQ(runs[i].load(), 1) << "n " << n << " threads " << threads;
    }
}

TEST(Parallel, RangesCoverEveryIndexExactlyOnce) {
  for (std::size_t n : {0u, 1u, 7u, 1000u})
    for (unsigned threads : {1u, 2u, 8u}) {
      std::vector<std::atomic<int>> runs(n);
      std::atomic<std::size_t> calls{0};
      parallelForRanges(n, on(threads), [&](std::size_t b, std::size_t e) {
        ++calls;
        EXPECT_LE(b, e);
        EXPECT_LE(e, n);
        for (std::size_t i = b; i < e; ++i) ++runs[i];
      });
      for (std::size_t i = 0; i < n; ++i)
        EXPECT_EQ(runs[i].load(), 1) << "n " << n << " threads " << threads;
      EXPECT_LE(calls.load(), std::max<std::size_t>(1, std::min<std::size_t>(n, threads)));
    }
}

TEST(Parallel, RethrowsTheLowestTasksExceptionAfterRunningTheOthers) {
  for (unsigned threads : {1u, 2u, 8u}) {
    std::vector<std::atomic<int>> runs(100);
    try {
      parallelFor(runs.size(), on(threads), [&](std::size_t i) {
        ++runs[i];
        if (i == 17 || i == 3 || i == 60) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 3");
    }
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  }
}

TEST(Parallel, StopOnErrorStillRethrowsTheSerialLoopsException) {
  for (unsigned threads : {1u, 2u, 8u}) {
    std::vector<std::atomic<int>> runs(1000);
    ParallelOptions o = on(threads);
    o.stopOnError = true;
    try {
      parallelFor(runs.size(), o, [&](std::size_t i) {
        ++runs[i];
        if (i == 5 || i == 6 || i == 400) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 5");
    }
    for (std::size_t i = 0; i <= 5; ++i)
      EXPECT_EQ(runs[i].load(), 1);  // every task below the error ran
    if (threads == 1) {  // and none after it
      EXPECT_EQ(
          std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r.load() == 1; }), 6);
    }
  }
}

TEST(Parallel, CancellationStopsTakingTasksAndComesFirst) {
  for (unsigned threads : {1u, 2u, 8u}) {
    std::atomic<bool> cancel{false};
    std::atomic<std::size_t> ran{0};
    ParallelOptions o = on(threads);
    o.cancel = &cancel;
    EXPECT_THROW(parallelFor(1000, o,
                             [&](std::size_t i) {
                               ++ran;
                               if (i == 0) throw std::runtime_error("an error below the cancel");
                               if (i == 10) cancel = true;
                               while (i > 10 && !cancel) std::this_thread::yield();
                             }),
                 FitCancelled);
    // Tasks 0 to 10, and at most the one task each other thread had taken by then.
    EXPECT_LE(ran.load(), 10u + threads);
    EXPECT_GE(ran.load(), 11u);

    ran = 0;
    EXPECT_THROW(parallelFor(1000, o, [&](std::size_t) { ++ran; }),
                 FitCancelled);  // set before the start
    EXPECT_EQ(ran.load(), 0u);
    EXPECT_THROW(parallelForRanges(1000, o, [&](std::size_t, std::size_t) { ++ran; }),
                 FitCancelled);
    EXPECT_EQ(ran.load(), 0u);
    EXPECT_NO_THROW(parallelFor(0, o, [&](std::size_t) { ++ran; }));  // nothing to cancel
  }
}

TEST(Parallel, ATaskThrowingFitCancelledCancels) {
  for (unsigned threads : {1u, 2u, 8u}) {
    std::atomic<std::size_t> ran{0};
    std::atomic<bool> thrown{false};
    EXPECT_THROW(parallelFor(1000, on(threads),
                             [&](std::size_t i) {
                               ++ran;
                               if (i == 1) throw std::runtime_error("below");
                               if (i == 20) {
                                 thrown = true;
                                 throw FitCancelled();
                               }
                               while (i > 20 && !thrown) std::this_thread::yield();
                             }),
                 FitCancelled);
    EXPECT_LE(ran.load(), 20u + threads);
  }
}

TEST(Parallel, GrainCapsTheThreadCount) {
  EXPECT_EQ(parallelThreads(0, 8, 64), 1u);
  EXPECT_EQ(parallelThreads(63, 8, 64), 1u);
  EXPECT_EQ(parallelThreads(128, 8, 64), 2u);
  EXPECT_EQ(parallelThreads(64 * 5 + 63, 8, 64), 5u);
  EXPECT_EQ(parallelThreads(100000, 8, 64), 8u);
  EXPECT_EQ(parallelThreads(7, 8), 7u);
  EXPECT_EQ(parallelThreads(100000, 0), std::max(1u, std::thread::hardware_concurrency()));

  // The ranges follow the count: 300 items at 64 a thread are 4 ranges of 75.
  ParallelOptions o = on(8);
  o.grain = 64;
  std::mutex m;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  parallelForRanges(300, o, [&](std::size_t b, std::size_t e) {
    std::lock_guard<std::mutex> lock(m);
    ranges.emplace_back(b, e);
  });
  std::sort(ranges.begin(), ranges.end());
  const std::vector<std::pair<std::size_t, std::size_t>> expected{
      {0, 75}, {75, 150}, {150, 225}, {225, 300}};
  EXPECT_EQ(ranges, expected);

  // And the distinct threads that run tasks are at most that many.
  std::vector<std::thread::id> ids;
  parallelFor(300, o, [&](std::size_t) {
    std::lock_guard<std::mutex> lock(m);
    if (std::find(ids.begin(), ids.end(), std::this_thread::get_id()) == ids.end())
      ids.push_back(std::this_thread::get_id());
  });
  EXPECT_LE(ids.size(), 4u);
}

}  // namespace
}  // namespace fieldcal
