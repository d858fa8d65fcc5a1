#!/usr/bin/env bash
# fieldcal-cli trustmap on the bundled AC site: the slice's shape, values that agree with
# independent checks (estimates bounded by the node errors, the padded corners outside
# the hull, the inside where the nodes are), and bad input that leaves the output alone.
source "$(dirname "$0")/lib.sh" "$@"
SAMPLE="$SRC/../../resources/samples"

expect_ok "fit sample" "$CLI" fit "$SAMPLE/ac/snapshot.csv" -o ac.json
expect_ok "trustmap json" "$CLI" trustmap ac.json "$SAMPLE/ac/snapshot.csv" -o map.csv --axis y --at 0.4 --cells 30 --json
checks=$((checks + 1))
"$CLI" trustmap ac.json "$SAMPLE/ac/snapshot.csv" -o map.csv --axis y --at 0.4 --cells 30 --json > summary.json
python3 - <<'PY' || fail "trustmap slice contents"
import csv, json
s = json.load(open("summary.json"))
lines = open("map.csv").read().splitlines()
assert lines[0].startswith("# fieldcal trust map"), lines[0]
rows = list(csv.DictReader(lines[1:]))
nu, nv = s["grid"]
assert max(nu, nv) == 30 and len(rows) == nu * nv == s["samples"], (nu, nv, len(rows))
ys = {float(r["y"]) for r in rows}
assert ys == {s["position"]}, ys  # a y slice
est = [float(r["estimated_error"]) for r in rows]
# Inverse-distance weighting never exceeds the largest node error nor goes negative.
assert 0 <= min(est) and max(est) <= s["node_loo_max"] + 1e-9, (min(est), max(est), s["node_loo_max"])
out = [float(r["outside_distance"]) for r in rows]
# The slice is the nodes' box padded by one spacing: its first sample (a corner) is
# outside the hull, its centre inside.
assert out[0] > 10, out[0]
assert out[(nv // 2) * nu + nu // 2] == 0, out[(nv // 2) * nu + nu // 2]
assert s["outside_hull"] == sum(1 for o in out if o > 0)
assert s["in_fold"] == sum(int(r["fold"]) for r in rows)
dets = [float(r["jacobian_det"]) for r in rows]
assert all(d > 0 for d in dets)
print("trustmap: %d x %d, estimated error inside mean %.2f max %.2f cm, %d outside the hull, %d in folds" % (
    nu, nv, s["estimated_error_inside_mean"], s["estimated_error_inside_max"], s["outside_hull"], s["in_fold"]))
PY

echo "keep me" > kept.csv
expect_error "trustmap on another snapshot" "was not fitted from this snapshot" \
  "$CLI" trustmap ac.json "$SAMPLE/dc/snapshot.csv" -o kept.csv
expect_error "trustmap bad axis" "--axis must be x, y or z" \
  "$CLI" trustmap ac.json "$SAMPLE/ac/snapshot.csv" -o kept.csv --axis w
expect_error "trustmap --position beyond any tracker's range" "--position 1e+300 cm is beyond any tracker's range" \
  "$CLI" trustmap ac.json "$SAMPLE/ac/snapshot.csv" -o absurd.csv --position 1e300
checks=$((checks + 1))
[ ! -e absurd.csv ] || fail "a refused --position wrote its slice"
expect_error "trustmap bad fraction" "--at must be between 0 and 1" \
  "$CLI" trustmap ac.json "$SAMPLE/ac/snapshot.csv" -o kept.csv --at 2
expect_error "trustmap missing calibration" "missing.json" \
  "$CLI" trustmap missing.json "$SAMPLE/ac/snapshot.csv" -o kept.csv
expect_error "trustmap no output" "missing -o" "$CLI" trustmap ac.json "$SAMPLE/ac/snapshot.csv"
checks=$((checks + 1))
[ "$(cat kept.csv)" = "keep me" ] || fail "a failed trustmap left the existing output alone"
finish
