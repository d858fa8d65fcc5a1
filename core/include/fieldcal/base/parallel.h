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

// Runs task(i) for i in [0, n) on parallelThreads(n, ...) threads, the calling one among
// them, taking the tasks in order as threads become free. Each task must write only its
// own slot: then the result is that of the serial loop, bit for bit. After all threads
// are joined it throws FitCancelled when cancelled (by options.cancel, or a task that
// threw FitCancelled, which also stops the taking of tasks), else rethrows the exception
// of the lowest task that threw, as the serial loop would have. A thread that cannot be
// started is not an error: the threads started and the calling one do the work.
template <class Task>
void parallelFor(std::size_t n, const ParallelOptions& options, Task&& task) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> cancelled{false}, stop{false};
  std::mutex errorMutex;
  std::size_t lowest = n;
  std::exception_ptr error;
  auto run = [&] {
    // `stop` is read before a task is taken, never between taking and running it, so
    // every task below a failed one runs.
    while (!stop.load(std::memory_order_relaxed)) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
        cancelled = true;
        stop = true;
        return;
      }
      try {
        task(i);
      } catch (const FitCancelled&) {
        cancelled = true;
        stop = true;
        return;
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (i < lowest) {
          lowest = i;
          error = std::current_exception();
        }
        if (options.stopOnError) stop = true;
      }
    }
  };
  const unsigned threads = parallelThreads(n, options.threads, options.grain);
  std::vector<std::thread> pool;
  try {
    pool.reserve(threads - 1);
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(run);
  } catch (...) {
    // no more threads: the ones started and this one do the work
  }
  run();
  for (std::thread& t : pool) t.join();
  if (cancelled) throw FitCancelled();
  if (error) std::rethrow_exception(error);
}

// Runs body(begin, end) over [0, n) split in contiguous ranges, one per thread (as
// parallelFor's tasks, with its cancel and exception rules); on one thread, body(0, n).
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
  each.threads = threads;
  each.grain = 1;
  parallelFor((n + chunk - 1) / chunk, each,
              [&](std::size_t c) { body(c * chunk, std::min(n, c * chunk + chunk)); });
}

}  // namespace fieldcal
