#!/usr/bin/env python3
"""Side-by-side timing of fieldcal and SciPy's RBFInterpolator on the same data, in one run.

For each N, writes one synthetic snapshot (a jittered lattice over a 240 cm cave with a
smooth warp), then times on exactly those nodes and the same R^2:
  - fieldcal: `fieldcal-bench --snapshot FILE --r2 R2 --json` (fit = one LU solve,
    correct = one reading at a time through the real corrector, batch on 1 thread);
  - SciPy: RBFInterpolator(P, Q - P, kernel="multiquadric", epsilon=1/R, degree=1) —
    the same interpolant up to SciPy's sign/scale convention for the multiquadric
    (-sqrt(1 + (r/R)^2) = -sqrt(r^2 + R^2)/R): fit = the constructor, batch = one call on
    M points, single = calls on one point each.
and prints the ratios. Needs python3-scipy (Debian); run with the Debian python3:
    /usr/bin/python3 tests/bench/compare_scipy.py build/tests/bench/fieldcal-bench [N ...]
Single-threaded BLAS for both unless FIELDCAL_BENCH_THREADS is set.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

threads = os.environ.get("FIELDCAL_BENCH_THREADS", "1")
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = threads

try:
    import numpy as np
    from scipy.interpolate import RBFInterpolator
except ImportError as e:  # pragma: no cover
    print("SciPy is not installed (apt-get install python3-scipy): %s" % e)
    sys.exit(0)


def site(n, rng):
    side = int(np.ceil(n ** (1 / 3)))
    h = 240.0 / (side - 1)
    k = np.arange(n)
    lattice = np.stack([k % side, (k // side) % side, k // (side * side)], axis=1).astype(float)
    t = h * (lattice + rng.uniform(-0.3, 0.3, size=(n, 3)))
    x, y, z = t[:, 0], t[:, 1], t[:, 2]
    m = np.stack([x + 0.08 * (y - 120) + 10 * np.sin(z / 80),
                  y + 0.05 * x + 8 * np.cos(x / 70),
                  z + 0.0004 * (x - 120) ** 2], axis=1)
    return m, t


def best(f, repeats=3):
    out = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        out = min(out, time.perf_counter() - t0)
    return out


def main():
    bench = sys.argv[1]
    sizes = [int(a) for a in sys.argv[2:]] or [144, 500, 1000, 4000]
    rng = np.random.default_rng(5)
    print("threads per library: %s" % threads)
    print("%6s %12s %12s %8s %12s %12s %8s %12s %12s %8s" % (
        "N", "fit fc ms", "fit scipy", "ratio", "one fc us", "one scipy", "ratio",
        "batch fc ns", "batch scipy", "ratio"))
    for n in sizes:
        meas, true = site(n, rng)
        d = np.diff(np.sort(meas[:, 0])).mean()
        h = 240.0 / (int(np.ceil(n ** (1 / 3))) - 1)
        r2 = h * h
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "snap.csv")
            with open(path, "w") as f:
                f.write("true_x,true_y,true_z,meas_x,meas_y,meas_z\n")
                for a, b in zip(true, meas):
                    f.write("%r,%r,%r,%r,%r,%r\n" % (*a, *b))
            points = 20000 if n <= 1000 else 4000
            out = subprocess.run([bench, "--snapshot", path, "--r2", repr(r2),
                                  "--points", str(points), "--json"],
                                 check=True, capture_output=True, text=True).stdout
            fc = json.loads(out)
        queries = meas.min(0) + rng.uniform(size=(points, 3)) * (meas.max(0) - meas.min(0))
        R = np.sqrt(r2)
        fit_s = best(lambda: RBFInterpolator(meas, true - meas, kernel="multiquadric",
                                             epsilon=1 / R, degree=1), 1 if n >= 4000 else 3)
        rbf = RBFInterpolator(meas, true - meas, kernel="multiquadric", epsilon=1 / R, degree=1)
        batch_s = best(lambda: rbf(queries)) / points
        singles = queries[:500]
        one_s = best(lambda: [rbf(q[None, :]) for q in singles]) / len(singles)
        print("%6d %12.3f %12.3f %8.1f %12.3f %12.3f %8.1f %12.1f %12.1f %8.1f" % (
            n, fc["fit_ms"], 1e3 * fit_s, 1e3 * fit_s / fc["fit_ms"],
            fc["ns_per_point"] / 1e3, 1e6 * one_s, 1e9 * one_s / fc["ns_per_point"],
            fc["batch_ns_per_point"], 1e9 * batch_s, 1e9 * batch_s / fc["batch_ns_per_point"]))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
