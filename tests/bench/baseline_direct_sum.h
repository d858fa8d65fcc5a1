// The reference the corrector's hot path is measured against (docs/PERFORMANCE.md): a
// plain vectorised direct sum of Hardy's multiquadric over structure-of-arrays centres,
// one pass, double precision, compiled with -O3 -march=native -ffast-math in its own
// translation unit. Used only by the developer benchmarks (fieldcal-bench and
// fieldcal_bench_core), never by the installed tools; it is the practical limit of the
// direct method on this machine.
#pragma once

extern "C" {
// out[3*j..] = sum_i A_i sqrt(|in_j - C_i|^2 + r2), for j < m.
void fieldcal_baseline_hmq(const double* cx, const double* cy, const double* cz,
                           const double* ax, const double* ay, const double* az, int n,
                           double r2, const double* in, double* out, int m);
}
