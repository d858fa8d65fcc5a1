// The thread policy of a recommended fit (fit_threads.h).
#include "select/fit_threads.h"

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "fieldcal/base/memory_policy.h"
#include "fieldcal/model/lapack_threshold.h"

extern "C" void openblas_set_num_threads(int) __attribute__((weak));
extern "C" int openblas_get_num_threads(void) __attribute__((weak));

namespace fieldcal::detail {

bool ScopedSingleThreadedBlas::available() {
  return openblas_set_num_threads != nullptr && openblas_get_num_threads != nullptr;
}

ScopedSingleThreadedBlas::ScopedSingleThreadedBlas() {
  if (!available()) return;
  previous_ = openblas_get_num_threads();
  openblas_set_num_threads(1);
}

ScopedSingleThreadedBlas::~ScopedSingleThreadedBlas() {
  if (previous_ > 0) openblas_set_num_threads(previous_);
}

FitThreads planFitThreads(std::size_t unknowns, R2Method method, bool local, bool ownsBlas, int requested) {
  FitThreads plan;
  plan.candidates = requested;
  if (const char* t = std::getenv("FIELDCAL_THREADS")) {
    plan.candidates = std::max(0, std::atoi(t));
  } else if (addressSpaceLimit() != 0) {
    plan.candidates = 1;
  } else if (ownsBlas && !local && method != R2Method::Fixed && unknowns >= std::size_t(kLapackMinUnknowns) &&
             ScopedSingleThreadedBlas::available()) {
    plan.singleThreadedBlas = true;
    plan.candidates = int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));  // one per core
  }
  return plan;
}

}  // namespace fieldcal::detail
