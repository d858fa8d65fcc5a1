#!/usr/bin/env python3
"""What a user waits for when fitting, end to end, beside SciPy, in one run.

For each lattice, `fieldcal-cli simulate --profile ac --seed 1 --lattice L` writes a
snapshot (positions and orientations). Then, each as its own process, wall time and peak
RSS (/usr/bin/time):
  - fixed: `fieldcal-cli fit SNAP --kernel hmq --r2 R2 -o cal.json` (read, fit positions
    and orientations, write, verify the written file);
  - auto:  `fieldcal-cli fit SNAP -o cal.json` (the model chosen by 10-fold
    cross-validation over the candidate families), for N up to --auto-max;
  - SciPy end to end: a Python process that reads the same CSV, fits
    RBFInterpolator(meas, true - meas, kernel="multiquadric", epsilon=1/sqrt(R2),
    degree=1) (the same interpolant of the positions only; SciPy's multiquadric is
    -sqrt(1 + (r/R)^2)), checks it at the nodes and writes its coefficients as JSON;
    the bare constructor's time is printed too ("one-shot fit").
Both libraries use the machine's OpenBLAS with its default threads unless
FIELDCAL_BENCH_THREADS is set. Run with Debian's python3 (python3-scipy):
    /usr/bin/python3 tests/bench/fit_end_to_end.py build/app/cli/fieldcal-cli [LATTICE ...]
LATTICE as for simulate (default 6x6x4 10x10x10 15x10x15 16x16x16).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

SCIPY_SCRIPT = r"""
import csv, json, sys, time
import numpy as np
from scipy.interpolate import RBFInterpolator
path, r2, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
with open(path) as f:
    rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
head, data = rows[0], np.array(rows[1:], dtype=float)
col = {name: i for i, name in enumerate(head)}
meas = data[:, [col["meas_x"], col["meas_y"], col["meas_z"]]]
true = data[:, [col["true_x"], col["true_y"], col["true_z"]]]
t0 = time.perf_counter()
rbf = RBFInterpolator(meas, true - meas, kernel="multiquadric", epsilon=1 / np.sqrt(r2), degree=1)
fit_s = time.perf_counter() - t0
residual = float(np.abs(meas + rbf(meas) - true).max())
with open(out, "w") as f:
    json.dump({"coefficients": rbf._coeffs.tolist(), "residual": residual}, f)
print(json.dumps({"fit_s": fit_s, "residual": residual}))
"""


def timed(cmd, env):
    """Runs cmd under /usr/bin/time; returns (wall s, peak RSS MiB, stdout)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        p = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", t.name] + cmd, env=env,
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr))
        wall, rss = t.read().split()[-2:]
    return float(wall), float(rss) / 1024.0, p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cli")
    ap.add_argument("lattices", nargs="*", default=["6x6x4", "10x10x10", "15x10x15", "16x16x16"])
    ap.add_argument("--r2", type=float, default=1000.0, help="R^2 of the fixed fits (cm^2)")
    ap.add_argument("--auto-max", type=int, default=2250, help="largest N of the automatic fit")
    a = ap.parse_args()
    env = dict(os.environ)
    threads = os.environ.get("FIELDCAL_BENCH_THREADS")
    if threads:
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
            env[var] = threads
    print("threads: %s; R^2 of the fixed fits %g cm^2" % (threads or "OpenBLAS default", a.r2))
    print("| N | fixed fit, fieldcal-cli | SciPy end to end | ratio | SciPy one-shot fit | "
          "automatic fit, fieldcal-cli | automatic / one-shot SciPy | peak RSS fixed / auto / SciPy |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for lattice in a.lattices:
            site = os.path.join(tmp, lattice)
            subprocess.run([a.cli, "simulate", "--profile", "ac", "--seed", "1", "--lattice", lattice,
                            "-o", site], check=True, capture_output=True, env=env)
            snap = os.path.join(site, "snapshot.csv")
            n = sum(1 for line in open(snap) if not line.startswith("#")) - 1
            out = os.path.join(tmp, "cal.json")
            fixed, fixed_rss, _ = timed([a.cli, "fit", snap, "--kernel", "hmq", "--r2", repr(a.r2), "-o", out], env)
            sp, sp_rss, sp_out = timed(["/usr/bin/python3", "-c", SCIPY_SCRIPT, snap, repr(a.r2),
                                        os.path.join(tmp, "scipy.json")], env)
            one_shot = json.loads(sp_out.strip().splitlines()[-1])["fit_s"]
            if n <= a.auto_max:
                auto, auto_rss, _ = timed([a.cli, "fit", snap, "-o", out], env)
                auto_s, ratio, auto_m = "%.2f s" % auto, "%.1f" % (auto / one_shot), "%.0f" % auto_rss
            else:
                auto_s, ratio, auto_m = "–", "–", "–"
            print("| %d | %.2f s | %.2f s | %.1f× | %.3f s | %s | %s | %.0f / %s / %.0f MiB |" % (
                n, fixed, sp, sp / fixed, one_shot, auto_s, ratio, fixed_rss, auto_m, sp_rss))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
