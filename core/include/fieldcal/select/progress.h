// Progress, cancel and threads of the automatic choices (recommended_fit.h): what a front
// end passes in (SelectControl), and the counter the selection shares between its worker
// threads (Work). The unit of work is one factorisation-sized step: one grid value of a
// tuned family, one simple family, one R^2 evaluation, the final fit.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "fieldcal/base/errors.h"

namespace fieldcal {

struct Progress {
  std::size_t done = 0, total = 0;  // units of work; done rises to total
  std::string what;                 // the step just done, e.g. "hmq displacement linear: R^2 7/15"
};

struct SelectControl {
  // Called after every unit of work, on whichever thread did it (one call at a time, in
  // rising order of `done`); it must return quickly and never throw.
  std::function<void(const Progress&)> progress;
  // Polled between units of work; when set the choice throws FitCancelled.
  const std::atomic<bool>* cancel = nullptr;
  // Worker threads for independent candidates: 0 chooses (selectionThreads), 1 is serial.
  int threads = 0;
};

// The threads the selection uses on a problem of `unknowns` (nodes plus tail terms) when
// `requested` is 0 (model_select.cpp states the measurements behind it); else `requested`.
int selectionThreads(std::size_t unknowns, int requested);

// A count of units of work against a total known in advance, shared by worker threads:
// step() is thread-safe and reports in rising order; check() throws FitCancelled.
class Work {
 public:
  Work(SelectControl control, std::size_t total) : control_(std::move(control)), total_(total) {}
  Work(const Work&) = delete;
  Work& operator=(const Work&) = delete;

  bool cancelled() const { return control_.cancel && control_.cancel->load(std::memory_order_relaxed); }
  void check() const {
    if (cancelled()) throw FitCancelled();
  }
  void step(const std::string& what, std::size_t units = 1) {
    if (!control_.progress) return;
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = std::min(total_, done_ + units);
    control_.progress(Progress{done_, total_, what});
  }
  // Everything done (the rest of the units, when a step was skipped or ended early).
  void finish(const std::string& what) {
    if (!control_.progress) return;
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = total_;
    control_.progress(Progress{done_, total_, what});
  }
  const SelectControl& control() const { return control_; }

 private:
  const SelectControl control_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::mutex mutex_;
};

// Runs task(i) for i in [0, n) on `threads` threads (the calling one among them), taking
// the tasks in order as threads become free. Each task writes only its own slot, so the
// result is that of the serial loop. Stops taking tasks once `work` is cancelled; after
// all threads are joined rethrows the exception of the lowest task that threw (as the
// serial loop would have), FitCancelled first.
template <class Task>
void parallelFor(std::size_t n, int threads, const Work* work, Task&& task) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> cancelled{false};
  auto run = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      if (work && work->cancelled()) {
        cancelled = true;
        return;
      }
      try {
        task(i);
      } catch (const FitCancelled&) {
        cancelled = true;
        return;
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const std::size_t extra = threads > 1 ? std::min<std::size_t>(std::size_t(threads - 1), n > 0 ? n - 1 : 0) : 0;
  std::vector<std::thread> pool;
  pool.reserve(extra);
  try {
    for (std::size_t t = 0; t < extra; ++t) pool.emplace_back(run);
  } catch (...) {
    // no more threads: the ones started and this one do the work
  }
  run();
  for (std::thread& t : pool) t.join();
  if (cancelled) throw FitCancelled();
  for (std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace fieldcal
