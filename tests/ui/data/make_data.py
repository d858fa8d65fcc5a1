#!/usr/bin/env python3
"""Writes the small deterministic test site used by the GUI tests: a 4x4x3 lattice
(40 cm spacing) under a smooth analytic warp, straight-line tracks through it, a
repeat snapshot with small differences, and a malformed file."""
import math

def warp(x, y, z):
    dx = 9.0 * math.sin(x / 70.0) * math.cos(z / 90.0) + 0.04 * y
    dy = 6.0 * math.cos(y / 60.0) * math.sin(x / 110.0) - 0.03 * z
    dz = 7.0 * math.sin((x + y) / 95.0) + 0.05 * z
    return dx, dy, dz

def lattice(scale=1.0, jitter=0.0):
    rows = []
    n = 0
    for k in range(3):
        for j in range(4):
            for i in range(4):
                t = (i * 40.0, j * 40.0, k * 40.0)
                d = warp(*t)
                e = (jitter * math.sin(n * 1.7), jitter * math.cos(n * 2.3), jitter * math.sin(n * 0.9))
                m = tuple(t[a] + scale * d[a] + e[a] for a in range(3))
                rows.append((i, j, k) + t + m)
                n += 1
    return rows

def write_snapshot(path, rows):
    with open(path, "w") as f:
        f.write("# units: cm\n# transmitter: 140,130,20\n")
        f.write("i,j,k,true_x,true_y,true_z,meas_x,meas_y,meas_z\n")
        for r in rows:
            f.write("%d,%d,%d,%.1f,%.1f,%.1f,%.6f,%.6f,%.6f\n" % r)

write_snapshot("snapshot.csv", lattice())
write_snapshot("repeat.csv", lattice(scale=1.0, jitter=0.8))

with open("tracks.csv", "w") as f:
    f.write("# units: cm\ntrack,axis,meas_x,meas_y,meas_z,true_x,true_y,true_z\n")
    lines = [("x1", 0, (None, 60.0, 20.0)), ("x2", 0, (None, 100.0, 60.0)),
             ("y1", 1, (30.0, None, 40.0)), ("z1", 2, (70.0, 50.0, None))]
    for name, axis, fixed in lines:
        for s in range(13):
            v = 5.0 + s * 10.0 if axis != 2 else 2.0 + s * 6.5
            t = [fixed[a] if fixed[a] is not None else v for a in range(3)]
            d = warp(*t)
            m = [t[a] + d[a] for a in range(3)]
            tv = ["%.1f" % t[a] for a in range(3)]
            f.write("%s,%s,%.6f,%.6f,%.6f,%s,%s,%s\n" % ((name, "xyz"[axis]) + tuple(m) + tuple(tv)))

with open("bad.csv", "w") as f:
    f.write("# units: cm\ni,j,k,true_x,true_y,true_z,meas_x,meas_y,meas_z\n")
    f.write("0,0,0,0,0,0,1,1,1\n0,0,1,0,0,40,1,oops,41\n")
