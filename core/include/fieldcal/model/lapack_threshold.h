// The one size threshold of the dense fit: where its system stops being small (kLapackMinUnknowns).
#pragma once

namespace fieldcal {

// Unknowns of a dense fit's system (nodes plus tail terms) from which it counts as large.
// One threshold, because each use follows from the first:
//  - the saddle solver factorises with LAPACK from here on (model/saddle_solver.h); below
//    it Eigen does, on one thread: for small systems a threaded LAPACK's start-up costs
//    more than the whole factorisation, and the interactive R^2 slider refits at that
//    size many times a second;
//  - a fit of a small system reuses one matrix per thread (fit.cpp): there a fresh
//    buffer's page faults cost more than the LU;
//  - the automatic choice scores its candidates on every core only below it
//    (selectionThreads, with the measurements in model_select.cpp): above it the LAPACK
//    factorisation already runs on every core, and two at once were slower than one after
//    the other; fieldcal-cli fit there runs the candidates on every core with
//    single-threaded BLAS instead, when it can (select/fit_threads.h).
inline constexpr int kLapackMinUnknowns = 400;

}  // namespace fieldcal
