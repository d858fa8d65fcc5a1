// The one way the core and the tools split independent work between threads (parallelFor).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "fieldcal/base/errors.h"

namespace fieldcal {

struct ParallelOptions {
  // Threads to use, the calling one among them; 0 is std::thread::hardware_concurrency().
  unsigned threads = 0;
  // At least this many items per thread: a small n uses fewer threads, where starting one
  // would cost more than it saves.
  std::size_t grain = 1;
  // When set, polled before each task: once true no further task starts, and the loop
  // throws FitCancelled after joining its threads.
  const std::atomic<bool>* cancel = nullptr;
  // After a task throws, start no further task (the tasks below it were all taken
  // before it, so the exception rethrown is still the serial loop's first).
  bool stopOnError = false;
};

// The threads parallelFor uses on n items: `threads` (0: the hardware's), at most one per
// `grain` items, at least 1.
inline unsigned parallelThreads(std::size_t n, unsigned threads, std::size_t grain = 1) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  return unsigned(std::min<std::size_t>(
      threads, std::max<std::size_t>(1, n / std::max<std::size_t>(1, grain))));
}

namespace detail {

// What parallelFor's threads share: runs one task under the cancel and exception rules.
class ParallelRun {
 public:
  explicit ParallelRun(std::size_t n, const ParallelOptions& options)
      : options_(options), lowest_(n) {}

  bool stopped() const { return stop_.load(std::memory_order_relaxed); }
  // Runs task(i) unless cancelled; false once no further task should start.
  template <class Task>
  bool run(Task& task, std::size_t i) {
    if (options_.cancel && options_.cancel->load(std::memory_order_relaxed)) return cancel();
    try {
      task(i);
    } catch (const FitCancelled&) {
      return cancel();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (i < lowest_) {
        lowest_ = i;
        error_ = std::current_exception();
      }
      if (options_.stopOnError) stop_ = true;
    }
    return !stopped();
  }
  // After the threads are joined: cancellation first, else the lowest task's exception.
  void rethrow() const {
    if (cancelled_) throw FitCancelled();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  bool cancel() {
    cancelled_ = true;
    stop_ = true;
    return false;
  }
  const ParallelOptions& options_;
  std::atomic<bool> cancelled_{false}, stop_{false};
  std::mutex mutex_;
  std::size_t lowest_;
  std::exception_ptr error_;
};

// Runs worker(w) for w in [0, threads): w = 0 and those of threads that cannot be started
// on the calling thread (after its own), the others each on a thread of its own. Returns
// after joining them.
template <class Worker>
void runWorkers(unsigned threads, Worker& worker) {
  std::vector<std::thread> pool;
  try {
    pool.reserve(threads - 1);
    for (unsigned w = 1; w < threads; ++w) pool.emplace_back([&worker, w] { worker(w); });
  } catch (...) {
    // no more threads: this one does the work of those not started
  }
  worker(0u);
  for (unsigned w = unsigned(pool.size()) + 1; w < threads; ++w) worker(w);
  for (std::thread& t : pool) t.join();
}

}  // namespace detail

// Runs task(i) for i in [0, n) on parallelThreads(n, ...) threads, the calling one among
// them, taking the tasks in order as threads become free. Each task must write only its
// own slot: then the result is that of the serial loop, bit for bit. After all threads
// are joined it throws FitCancelled when cancelled (by options.cancel, or a task that
// threw FitCancelled, which also stops the taking of tasks), else rethrows the exception
// of the lowest task that threw, as the serial loop would have. A thread that cannot be
// started is not an error: the threads started and the calling one do the work.
template <class Task>
void parallelFor(std::size_t n, const ParallelOptions& options, Task&& task) {
  detail::ParallelRun state(n, options);
  std::atomic<std::size_t> next{0};
  // `stopped` is read before a task is taken, never between taking and running it, so
  // every task below a failed one runs.
  auto worker = [&](unsigned) {
    while (!state.stopped()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || !state.run(task, i)) return;
    }
  };
  detail::runWorkers(parallelThreads(n, options.threads, options.grain), worker);
  state.rethrow();
}

// Runs body(begin, end) over [0, n) split in contiguous ranges, one per thread, the first
// on the calling thread (fixed, not taken as threads become free: a thread that starts
// late still does its own range, and the caller's time is its range only). The cancel and
// exception rules are parallelFor's, except that stopOnError is not needed: every range
// runs unless cancelled. On one thread, body(0, n).
template <class Body>
void parallelForRanges(std::size_t n, const ParallelOptions& options, Body&& body) {
  const unsigned threads = parallelThreads(n, options.threads, options.grain);
  if (threads <= 1) {
    if (n > 0 && options.cancel && options.cancel->load(std::memory_order_relaxed))
      throw FitCancelled();
    body(std::size_t(0), n);
    return;
  }
  const std::size_t chunk = (n + threads - 1) / threads;
  ParallelOptions each = options;
  each.stopOnError = false;
  detail::ParallelRun state(n, each);
  auto range = [&](std::size_t c) { body(c * chunk, std::min(n, c * chunk + chunk)); };
  auto worker = [&](unsigned w) {
    if (w * chunk < n && !state.stopped()) state.run(range, w);
  };
  detail::runWorkers(threads, worker);
  state.rethrow();
}

}  // namespace fieldcal
