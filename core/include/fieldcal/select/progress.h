// Progress, cancel and threads of the automatic choices (recommended_fit.h): what a front
// end passes in (SelectControl), and the counter the selection shares between its worker
// threads (Work). The unit of work is one factorisation-sized step: one grid value of a
// tuned family, one simple family, one R^2 evaluation, the final fit.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <utility>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/parallel.h"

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

// The selection's parallelFor (base/parallel.h): task(i) for i in [0, n) on `threads`
// threads (1 or less: serial), taking no further task once `work` is cancelled; each task
// writes only its own slot, so the result is that of the serial loop.
template <class Task>
void parallelFor(std::size_t n, int threads, const Work* work, Task&& task) {
  ParallelOptions options;
  options.threads = threads > 1 ? unsigned(threads) : 1u;
  options.cancel = work ? work->control().cancel : nullptr;
  fieldcal::parallelFor(n, options, std::forward<Task>(task));
}

}  // namespace fieldcal
