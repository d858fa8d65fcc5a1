#!/usr/bin/env python3
"""Writes a fieldcal snapshot CSV as each peer format fieldcal-cli import reads, from the
formats' published descriptions (docs/FORMATS.md "Importing peers' tables"), and checks an
imported snapshot against the original node by node.

  make_tables.py write SNAPSHOT.csv OUTDIR      -> OUTDIR/table.xml, calib.asc, true.fcsv, readings.fcsv
  make_tables.py check FORMAT SNAPSHOT.csv IMPORTED.csv

Numbers are written with repr() (the shortest text that reads back to the same double),
so the positions a table carries come back exactly; the COVISE true points come from its
DIM/MIN/MAX lattice (checked against the snapshot to the snapshot's own text precision)
and the orientations from a 3x3 matrix or an angle-axis pair (checked to 1e-9 rad).
"""
import csv
import math
import sys


def read_snapshot(path):
    meta, rows = {}, []
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if l.strip()]
    body = []
    for l in lines:
        if l.lstrip().startswith("#"):
            k, _, v = l.lstrip()[1:].partition(":")
            meta[k.strip()] = v.strip()
        else:
            body.append(l)
    for r in csv.DictReader(body):
        rows.append({k: r[k] for k in r})
    return meta, rows


def vec(r, p):
    return [float(r[p + a]) for a in "xyz"]


def quat(r, p):
    if p + "qw" not in r:
        return None
    q = [float(r[p + c]) for c in ("qw", "qx", "qy", "qz")]
    n = math.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return [w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2]


def qconj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def qmat(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def angle_between(a, b):
    # 2 atan2(|v|, |w|) of a b^-1: accurate near zero, where acos of the dot product is not
    d = qmul(a, qconj(b))
    return 2 * math.atan2(math.sqrt(d[1] ** 2 + d[2] ** 2 + d[3] ** 2), abs(d[0]))


def lattice(rows):
    """DIM, MIN, MAX of the snapshot's lattice (from the i,j,k and true columns)."""
    n = [max(int(r[c]) for r in rows) + 1 for c in "ijk"]
    lo = [min(vec(r, "true_")[a] for r in rows) for a in range(3)]
    hi = [max(vec(r, "true_")[a] for r in rows) for a in range(3)]
    return n, lo, hi


def write(snapshot, outdir):
    _, rows = read_snapshot(snapshot)
    # VR Juggler / Gadgeteer CalibrationTable: X, Y, Z attributes = true point, text = reading.
    with open(outdir + "/table.xml", "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<CalibrationTable>\n')
        for r in rows:
            t, m = vec(r, "true_"), vec(r, "meas_")
            f.write('  <Offset X="%r" Y="%r" Z="%r">%r %r %r</Offset>\n' % tuple(t + m))
        f.write("  <Alpha X=\"0\" Y=\"0\" Z=\"0\"/>\n</CalibrationTable>\n")
    # COVISE calib.asc: DIM/MIN/MAX, rows i j k reading m0..m8 (M column by column, M =
    # R_meas R_true^T), row j at lattice y index ny-1-j (OpenCOVER's reader).
    n, lo, hi = lattice(rows)
    with open(outdir + "/calib.asc", "w") as f:
        f.write("% written by tests/import/make_tables.py\n")
        f.write("DIM %d %d %d\nMIN %r %r %r\nMAX %r %r %r\n" % tuple(n + lo + hi))
        for r in rows:
            i, j, k = int(r["i"]), int(r["j"]), int(r["k"])
            m = qmat(qmul(quat(r, "meas_"), qconj(quat(r, "true_"))))
            cols = [m[row][col] for col in range(3) for row in range(3)]
            f.write("%d %d %d    %r %r %r    " % ((i, n[1] - 1 - j, k) + tuple(vec(r, "meas_"))))
            f.write(" ".join(repr(c) for c in cols) + "\n")
    # Slicer fcsv pair: true points in LPS, readings in RAS (x, y negated), labels N-i-j-k,
    # orientation as angle (degrees) and axis, in RAS in both files.
    def angle_axis(q):
        w = max(-1.0, min(1.0, q[0]))
        s = math.sqrt(max(0.0, 1 - w * w))
        if s < 1e-15:
            return [0.0, 0.0, 0.0, 1.0]
        return [2 * math.degrees(math.acos(w)), q[1] / s, q[2] / s, q[3] / s]

    def ras_from_lps(q):
        return [q[0], -q[1], -q[2], q[3]]

    for name, prefix, space in (("true.fcsv", "true_", "LPS"), ("readings.fcsv", "meas_", "RAS")):
        with open(outdir + "/" + name, "w") as f:
            f.write("# Markups fiducial file version = 4.13\n# CoordinateSystem = %s\n" % space)
            f.write("# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n")
            for idx, r in enumerate(rows):
                p = vec(r, prefix)
                # The snapshot is taken as LPS: a RAS file has x and y negated.
                if space == "RAS":
                    p = [-p[0], -p[1], p[2]]
                o = angle_axis(ras_from_lps(quat(r, prefix)))
                label = "N-%s-%s-%s" % (r["i"], r["j"], r["k"])
                f.write("%d,%r,%r,%r,%r,%r,%r,%r,1,1,0,%s,,\n" % tuple([idx] + p + o + [label]))


def check(fmt, snapshot, imported):
    _, want = read_snapshot(snapshot)
    meta, got = read_snapshot(imported)
    bad = []
    if len(got) != len(want):
        print("FAIL: %d nodes imported, %d expected" % (len(got), len(want)))
        return 1
    n, lo, hi = lattice(want)
    worst = {"true": 0.0, "meas": 0.0, "angle": 0.0}
    for w, g in zip(want, got):
        wt, wm, gt, gm = vec(w, "true_"), vec(w, "meas_"), vec(g, "true_"), vec(g, "meas_")
        if gm != wm:
            bad.append("reading %s != %s" % (gm, wm))
        if fmt == "covise":
            ijk = [int(g[c]) for c in "ijk"]
            if [ijk[0], n[1] - 1 - ijk[1], ijk[2]] != [int(w[c]) for c in "ijk"]:
                bad.append("lattice index %s for node %s" % (ijk, [w[c] for c in "ijk"]))
            steps = [ijk[0], n[1] - 1 - ijk[1], ijk[2]]
            grid = [lo[a] + steps[a] * ((hi[a] - lo[a]) / (n[a] - 1)) for a in range(3)]
            # the lattice formula, to rounding; the snapshot's text has 4 decimals (5e-5)
            worst["true"] = max(worst["true"], max(abs(a - b) for a, b in zip(gt, wt)))
            if max(abs(a - b) for a, b in zip(gt, grid)) > 1e-12 * max(1.0, max(map(abs, hi))):
                bad.append("true %s != lattice point %s" % (gt, grid))
            if max(abs(a - b) for a, b in zip(gt, wt)) > 5e-5:
                bad.append("true %s != snapshot's %s beyond its text precision" % (gt, wt))
            gq, gtq = quat(g, "meas_"), quat(g, "true_")
            if gtq != [1.0, 0.0, 0.0, 0.0]:
                bad.append("covise true orientation is not the identity: %s" % gtq)
            want_g = qmul(quat(w, "meas_"), qconj(quat(w, "true_")))
            a = angle_between(qmul(gq, qconj(gtq)), want_g)
            worst["angle"] = max(worst["angle"], a)
            if a > 1e-9:
                bad.append("orientation error differs by %g rad" % a)
        else:
            if gt != wt:
                bad.append("true %s != %s" % (gt, wt))
        if fmt == "fcsv":
            for p in ("meas_", "true_"):
                a = angle_between(quat(g, p), quat(w, p))
                worst["angle"] = max(worst["angle"], a)
                if a > 1e-9:
                    bad.append("%sq differs by %g rad" % (p, a))
        if fmt == "vrjuggler" and ("i" in g or "meas_qw" in g):
            bad.append("vrjuggler import has columns the format does not carry")
    for b in bad[:10]:
        print("FAIL: " + b)
    print("%s: %d nodes compared; max |true - snapshot| %.3g, max angle %.3g rad" %
          (fmt, len(got), worst["true"], worst["angle"]))
    return 1 if bad else 0


if __name__ == "__main__":
    if sys.argv[1] == "write":
        write(sys.argv[2], sys.argv[3])
        sys.exit(0)
    sys.exit(check(sys.argv[2], sys.argv[3], sys.argv[4]))
