// The CLI's split of the cores while it chooses a model on a system past the solver's
// LAPACK threshold (400 unknowns): the candidates on every core, each factorisation on
// one (OpenBLAS single-threaded). Two threaded factorisations at once oversubscribe the
// cores, and one after the other leaves OpenBLAS's less parallel steps (the panel
// factorisations, dpotri's triangular inverse) on one core. Measured on this 2-core
// machine, the automatic fit of `simulate --profile ac --seed 1 --lattice 15x10x15`
// (N = 2250), with freed memory kept for reuse: 13.2 s serial with threaded BLAS, 9.2 s
// with two candidates at once and single-threaded BLAS.
//
// OpenBLAS only (its openblas_set_num_threads, found as a weak symbol; with another
// LAPACK, or none, this does nothing and the selection stays serial above 400). The
// desktop app does not do this: BLAS's thread count is global, and its pool may be
// running another fit.
#pragma once

#include <algorithm>
#include <thread>

extern "C" void openblas_set_num_threads(int) __attribute__((weak));
extern "C" int openblas_get_num_threads(void) __attribute__((weak));

namespace fieldcal::cli {

class ScopedSingleThreadedBlas {
 public:
  ScopedSingleThreadedBlas() {
    if (!available()) return;
    previous_ = openblas_get_num_threads();
    openblas_set_num_threads(1);
  }
  ~ScopedSingleThreadedBlas() {
    if (previous_ > 0) openblas_set_num_threads(previous_);
  }
  ScopedSingleThreadedBlas(const ScopedSingleThreadedBlas&) = delete;
  ScopedSingleThreadedBlas& operator=(const ScopedSingleThreadedBlas&) = delete;
  static bool available() { return openblas_set_num_threads != nullptr && openblas_get_num_threads != nullptr; }
  // The candidates' threads once BLAS is single-threaded: one per core.
  static int candidateThreads() { return int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u)); }

 private:
  int previous_ = 0;
};

}  // namespace fieldcal::cli
