#!/usr/bin/env bash
# fieldcal-cli bake on the bundled AC site, every format: the files' layout, their values
# against `fieldcal-cli correct` at the grid points (independent of the baker's sampling),
# the report, halving the step, and a baked calib.asc that `fieldcal-cli import` reads.
# Usage: cli.sh CLI SOURCE_ROOT WORK
source "$2/tests/cli/lib.sh" "$1" "$2/tests/cli" "$3"
SAMPLE="$2/resources/samples"

expect_ok "fit sample" "$CLI" fit "$SAMPLE/ac/snapshot.csv" -o ac.json
expect_ok "bake mha" "$CLI" bake ac.json --format mha --step 10 -o ac.mha --report mha.json
expect_ok "bake mha, half the step" "$CLI" bake ac.json --format mha --step 5 -o ac5.mha --report mha5.json
expect_ok "bake mha RAS" "$CLI" bake ac.json --format mha --step 10 --space RAS -o ras.mha --report ras.json
expect_ok "bake vrjuggler" "$CLI" bake ac.json --format vrjuggler --units ft --step 1 -o calibration.table --report vrj.json
expect_ok "bake covise" "$CLI" bake ac.json --format covise --units mm --step 100 --margin 100 -o calib.asc --report covise.json

checks=$((checks + 1))
python3 - "$CLI" <<'PY' || fail "baked tables against fieldcal-cli correct"
import json, struct, subprocess, sys
cli = sys.argv[1]

def correct(points_cm):
    """fieldcal-cli correct on x,y,z in cm (the calibration's units)."""
    text = "x,y,z\n" + "".join("%r,%r,%r\n" % p for p in points_cm)
    out = subprocess.run([cli, "correct", "ac.json", "-"], input=text, capture_output=True, text=True, check=True).stdout
    rows = [l.split(",") for l in out.splitlines() if l and not l.startswith("#")][1:]
    return [tuple(float(v) for v in r[:3]) for r in rows]

def read_mha(path):
    raw = open(path, "rb").read()
    end = raw.index(b"ElementDataFile = LOCAL\n") + len(b"ElementDataFile = LOCAL\n")
    head = dict(l.split(" = ", 1) for l in raw[:end].decode().splitlines())
    dims = [int(v) for v in head["DimSize"].split()]
    n = dims[0] * dims[1] * dims[2]
    vals = struct.unpack("<%dd" % (3 * n), raw[end:])
    assert len(raw) - end == 24 * n
    return head, dims, vals

# mha, LPS: file point q = (-10 x, -10 y, 10 z) for a tracker point (x, y, z) cm; the
# value is the displacement in the file's axes and mm.
for path, rep, sign in (("ac.mha", "mha.json", (-1, -1, 1)), ("ras.mha", "ras.json", (1, 1, 1))):
    head, dims, vals = read_mha(path)
    r = json.load(open(rep))
    assert head["NDims"] == "3" and head["ElementNumberOfChannels"] == "3" and head["ElementType"] == "MET_DOUBLE"
    assert head["TransformMatrix"] == "1 0 0 0 1 0 0 0 1"
    origin = [float(v) for v in head["Offset"].split()]
    step = float(head["ElementSpacing"].split()[0])
    assert step == 100.0 and r["grid"]["step"] == 100.0 and dims == r["grid"]["dims"], (step, dims, r["grid"])
    assert r["points"] == dims[0] * dims[1] * dims[2] and r["space"] == ("LPS" if sign[0] < 0 else "RAS")
    pts, qs = [], []
    for k in range(dims[2]):
        for j in range(dims[1]):
            for i in range(dims[0]):
                q = (origin[0] + i * step, origin[1] + j * step, origin[2] + k * step)
                qs.append(q)
                pts.append(tuple(sign[a] * q[a] / 10 for a in range(3)))
    got = correct(pts)
    worst = 0
    for n, (q, c) in enumerate(zip(qs, got)):
        expect = [sign[a] * c[a] * 10 - q[a] for a in range(3)]
        worst = max(worst, max(abs(vals[3 * n + a] - expect[a]) for a in range(3)))
    assert worst < 1e-9, worst  # mm: the same doubles up to the x10 and the subtraction
    print("%s: %s points, |mha - correct| <= %.2g mm; error max %.3f rms %.3f mm at %d samples" % (
        path, r["points"], worst, r["error"]["max"], r["error"]["rms"], r["error"]["samples"]))

# Halving the step: trilinear error about / 4 (tolerance [3, 5]: the field is not a polynomial).
r10, r5 = json.load(open("mha.json")), json.load(open("mha5.json"))
ratio = r10["error"]["rms"] / r5["error"]["rms"]
assert 3 <= ratio <= 5, ratio
print("mha step 100 -> 50 mm: rms %.4f -> %.4f mm (x%.2f), max %.3f -> %.3f mm" % (
    r10["error"]["rms"], r5["error"]["rms"], ratio, r10["error"]["max"], r5["error"]["max"]))

# vrjuggler: "xmin xmax ymin ymax zmin zmax", rows x y z cx cy cz in ft, x outermost.
nums = open("calibration.table").read().split()
lim = [float(v) for v in nums[:6]]
size = [int(lim[2 * a + 1] - lim[2 * a] + 1) for a in range(3)]
assert all(v == int(v) for v in lim) and size[0] <= 15 and size[1] <= 10 and size[2] <= 15, lim
rows = [nums[6 + 6 * n: 12 + 6 * n] for n in range((len(nums) - 6) // 6)]
assert len(rows) * 6 == len(nums) - 6 and len(rows) == size[0] * size[1] * size[2]
grid = [(lim[0] + i, lim[2] + j, lim[4] + k) for i in range(size[0]) for j in range(size[1]) for k in range(size[2])]
assert [tuple(float(v) for v in r[:3]) for r in rows] == grid
got = correct([tuple(v * 30.48 for v in g) for g in grid])
worst = max(abs(float(r[3 + a]) - c[a] / 30.48) for r, c in zip(rows, got) for a in range(3))
assert worst < 1e-12, worst
print("calibration.table: %d x %d x %d, |table - correct| <= %.2g ft" % (size[0], size[1], size[2], worst))

# covise: rows i j k (j from MAX down), the reading (mm) whose correction is the grid point.
lines = [l for l in open("calib.asc").read().splitlines() if not l.startswith("%")]
nx, ny, nz = (int(v) for v in lines[0].split()[1:])
mn = [float(v) for v in lines[1].split()[1:]]
mx = [float(v) for v in lines[2].split()[1:]]
rows = [l.split() for l in lines[3:]]
assert len(rows) == nx * ny * nz and all(len(r) == 15 for r in rows)
truth = [(mn[0] + int(r[0]) * (mx[0] - mn[0]) / (nx - 1), mn[1] + (ny - 1 - int(r[1])) * (mx[1] - mn[1]) / (ny - 1),
          mn[2] + int(r[2]) * (mx[2] - mn[2]) / (nz - 1)) for r in rows]
got = correct([tuple(float(v) / 10 for v in r[3:6]) for r in rows])
worst = max(abs(c[a] * 10 - t[a]) for c, t in zip(got, truth) for a in range(3))
assert worst < 1e-6, worst
rc = json.load(open("covise.json"))
assert rc["grid"]["space"] == "true" and rc["error"]["interpolation"] == "opencover"
print("calib.asc: %d x %d x %d, |correct(row) - grid point| <= %.2g mm; error max %.3f rms %.3f mm" % (
    nx, ny, nz, worst, rc["error"]["max"], rc["error"]["rms"]))
PY

# A baked calib.asc imports (fieldcal-cli import, docs/FORMATS.md "Importing peers' tables"):
# its true points are the grid, its readings the rows.
expect_ok "import the baked calib.asc" "$CLI" import calib.asc --format covise -o imported.csv
checks=$((checks + 1))
python3 - <<'PY' || fail "imported calib.asc has the baked grid and readings"
import csv
rows = list(csv.DictReader(l for l in open("imported.csv") if not l.startswith("#")))
lines = [l for l in open("calib.asc").read().splitlines() if not l.startswith("%")]
nx, ny, nz = (int(v) for v in lines[0].split()[1:])
assert len(rows) == nx * ny * nz, len(rows)
mn = [float(v) for v in lines[1].split()[1:]]
baked = {}
for l in lines[3:]:
    v = l.split()
    baked[(round(float(v[3]), 6), round(float(v[4]), 6), round(float(v[5]), 6))] = True
hits = sum(1 for r in rows if (round(float(r["meas_x"]), 6), round(float(r["meas_y"]), 6), round(float(r["meas_z"]), 6)) in baked)
assert hits == len(rows), (hits, len(rows))
# The row's 3x3 is G row-major; import reads its triples as the columns of the measured
# orientation of a sensor whose true orientation is the identity, i.e. G^T = G^-1.
rot = {}
for l in lines[3:]:
    v = l.split()
    rot[(round(float(v[3]), 6), round(float(v[4]), 6), round(float(v[5]), 6))] = [float(x) for x in v[6:15]]
worst = 0
for r in rows:
    w, x, y, z = (float(r[c]) for c in ("meas_qw", "meas_qx", "meas_qy", "meas_qz"))
    m = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    o = rot[(round(float(r["meas_x"]), 6), round(float(r["meas_y"]), 6), round(float(r["meas_z"]), 6))]
    worst = max(worst, max(abs(m[a][b] - o[3 * b + a]) for a in range(3) for b in range(3)))
assert worst < 1e-6, worst
assert abs(min(float(r["true_x"]) for r in rows) - mn[0]) < 1e-6
print("import: %d nodes, readings as baked" % len(rows))
PY
finish
