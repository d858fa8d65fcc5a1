#!/usr/bin/env python3
"""Held-out accuracy of calibrations on another snapshot of the same site (docs/METHOD.md
"Past the dense limit"): corrects the measured points of SNAPSHOT with each calibration
through `fieldcal-cli correct` and prints the error statistics against its true points,
and for two calibrations the RMS of their difference. Standard library only.

    fieldcal-cli simulate --profile ac --seed 1 --lattice 16x16x16 -o A
    fieldcal-cli simulate --profile ac --seed 2 --lattice 15x15x15 -o B
    fieldcal-cli fit A/snapshot.csv --kernel hmq --r2 1000 -o global.json
    fieldcal-cli fit A/snapshot.csv --kernel hmq --r2 1000 --local -o local.json
    tests/bench/local_vs_global.py fieldcal-cli B/snapshot.csv global.json local.json
"""
import csv
import math
import os
import subprocess
import sys
import tempfile


def read_snapshot(path):
    rows = [line for line in open(path) if not line.startswith('#')]
    return list(csv.DictReader(rows))


def correct(cli, cal, points):
    with tempfile.NamedTemporaryFile('w', suffix='.csv', delete=False) as f:
        f.write('x,y,z\n')
        for p in points:
            f.write('%r,%r,%r\n' % p)
        name = f.name
    try:
        out = subprocess.run([cli, 'correct', cal, name], capture_output=True, text=True, check=True).stdout
    finally:
        os.unlink(name)
    return [tuple(float(v) for v in line.split(',')[:3]) for line in out.splitlines()
            if line and not line.startswith('#') and not line.startswith('x')]


def stats(errors):
    e = sorted(errors)
    return 'rms %.4f mean %.4f p95 %.4f max %.4f' % (math.sqrt(sum(v * v for v in e) / len(e)), sum(e) / len(e),
                                                     e[int(0.95 * len(e))], e[-1])


def main():
    cli, snapshot, cals = sys.argv[1], sys.argv[2], sys.argv[3:]
    rows = read_snapshot(snapshot)
    meas = [(float(r['meas_x']), float(r['meas_y']), float(r['meas_z'])) for r in rows]
    true = [(float(r['true_x']), float(r['true_y']), float(r['true_z'])) for r in rows]
    print('%d held-out nodes; uncorrected: %s' % (len(meas), stats([math.dist(m, t) for m, t in zip(meas, true)])))
    outs = [correct(cli, c, meas) for c in cals]
    for c, o in zip(cals, outs):
        print('%s: %s' % (c, stats([math.dist(a, t) for a, t in zip(o, true)])))
    if len(outs) == 2:
        print('difference of the two: %s' % stats([math.dist(a, b) for a, b in zip(*outs)]))


if __name__ == '__main__':
    main()
