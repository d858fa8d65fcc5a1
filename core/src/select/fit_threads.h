// The thread policy of a recommended fit, one for every front end: how many threads score
// the candidates, and whether BLAS runs single-threaded meanwhile (recommendFit applies it).
#pragma once

#include <cstddef>

#include "fieldcal/model/model_spec.h"

namespace fieldcal::detail {

struct FitThreads {
  int candidates = 0;               // SelectControl::threads (0: selectionThreads decides)
  bool singleThreadedBlas = false;  // hold a ScopedSingleThreadedBlas while the fit runs
};

// The threads of a fit of `unknowns` (nodes plus tail terms). In order:
// - FIELDCAL_THREADS=N in the environment (read at every fit, for measurements): N
//   candidate threads (1: serial), BLAS as it is;
// - under an address-space limit (`ulimit -v`), one thread: every thread reserves its
//   stack and a 64 MiB malloc arena of address space; at 200 MB a choice on two threads
//   ran out where one fits;
// - when the caller owns BLAS's thread count (`ownsBlas`: the CLI runs one fit and nothing
//   else), a choice (not a fixed model), dense, at or past the solver's LAPACK threshold
//   (kLapackMinUnknowns, model/lapack_threshold.h):
//   the candidates on every core and BLAS on one each (ScopedSingleThreadedBlas);
// - else `requested`.
FitThreads planFitThreads(std::size_t unknowns, R2Method method, bool local, bool ownsBlas, int requested);

// While it lives, OpenBLAS computes on one thread (its openblas_set_num_threads, found as
// a weak symbol; with another BLAS, or none, it does nothing). Why: two threaded
// factorisations at once oversubscribe the cores, and one after the other leaves
// OpenBLAS's less parallel steps (the panel factorisations, dpotri's triangular inverse)
// on one core. Measured on a 2-core machine, the automatic fit of `simulate --profile ac
// --seed 1 --lattice 15x10x15` (N = 2250), with freed memory kept for reuse: 13.2 s serial
// with threaded BLAS, 9.2 s with two candidates at once and single-threaded BLAS. The
// desktop app does not do this: BLAS's thread count is global, and its pool may be running
// another fit.
class ScopedSingleThreadedBlas {
 public:
  ScopedSingleThreadedBlas();
  ~ScopedSingleThreadedBlas();
  ScopedSingleThreadedBlas(const ScopedSingleThreadedBlas&) = delete;
  ScopedSingleThreadedBlas& operator=(const ScopedSingleThreadedBlas&) = delete;
  static bool available();

 private:
  int previous_ = 0;
};

}  // namespace fieldcal::detail
