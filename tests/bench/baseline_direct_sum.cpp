// Deliberately includes no headers: this file is compiled with -march=native, and any
// inline function it shared with the rest of the program could be picked by the linker
// for every caller, making the binary unportable.
#include "baseline_direct_sum.h"

extern "C" void fieldcal_baseline_hmq(const double* cx, const double* cy, const double* cz,
                                      const double* ax, const double* ay, const double* az,
                                      int n, double r2, const double* in, double* out, int m) {
  for (int j = 0; j < m; ++j) {
    const double x = in[3 * j], y = in[3 * j + 1], z = in[3 * j + 2];
    double sx = 0, sy = 0, sz = 0;
    for (int i = 0; i < n; ++i) {
      double dx = x - cx[i], dy = y - cy[i], dz = z - cz[i];
      double p = __builtin_sqrt(dx * dx + dy * dy + dz * dz + r2);
      sx += ax[i] * p;
      sy += ay[i] * p;
      sz += az[i] * p;
    }
    out[3 * j] = sx;
    out[3 * j + 1] = sy;
    out[3 * j + 2] = sz;
  }
}
