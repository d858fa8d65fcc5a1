#!/usr/bin/env bash
# The whole pipeline on a synthetic snapshot: fit (defaults and each R^2 method), correct
# (pass-through columns, round-trip numbers, unit conversion), evaluate, compare.
source "$(dirname "$0")/lib.sh" "$@"

python3 - <<'PY'
import math, random
random.seed(3)
def warp(x, y, z):
    return (x + 0.08*(y-120) + 10*math.sin(z/80), y + 0.05*x + 8*math.cos(x/70), z + 0.0004*(x-120)**2)
with open("snap.csv", "w") as f, open("repeat.csv", "w") as g:
    for out in (f, g):
        out.write("# units: cm\ni,j,k,true_x,true_y,true_z,meas_x,meas_y,meas_z\n")
    for i in range(6):
        for j in range(6):
            for k in range(4):
                p = (i*48, j*48, 30 + k*60)
                m = warp(*p)
                f.write("%d,%d,%d,%r,%r,%r,%r,%r,%r\n" % (i, j, k, *p, *[c + random.gauss(0, 0.3) for c in m]))
                g.write("%d,%d,%d,%r,%r,%r,%r,%r,%r\n" % (i, j, k, *p, *[c + random.gauss(0, 0.3) for c in m]))
with open("tracks.csv", "w") as f:
    f.write("track,axis,meas_x,meas_y,meas_z,true_x,true_y,true_z\n")
    for t, (ax, c) in enumerate([(0, (0, 100, 90)), (1, (130, 0, 150)), (2, (60, 170, 0))]):
        for s in range(30):
            p = list(c); p[ax] = 10 + s*7
            m = warp(*p)
            p[ax] = ""
            f.write("L%d,%s,%r,%r,%r,%s,%s,%s\n" % (t, "xyz"[ax], *m, *p))
with open("readings.csv", "w") as f:
    f.write("t,x,y,z,quality\n")
    for s in range(50):
        p = warp(20 + s*4, 100, 120)
        f.write('%d,%r,%r,%r,"ok, good"\n' % (s, *p))
with open("readings_mm.csv", "w") as f:
    f.write("# units: mm\nx,y,z\n")
    p = warp(100, 100, 100)
    f.write("%r,%r,%r\n" % tuple(10*c for c in p))
PY

expect_ok "fit defaults" "$CLI" fit snap.csv -o cal.json
checks=$((checks + 1)); grep -q '"format": "fieldcal-calibration"' cal.json || fail "format key"
checks=$((checks + 1)); grep -q '"method": "auto"' cal.json || fail "default r2 method is auto"
for m in franke loocv 250; do expect_ok "fit --r2 $m" "$CLI" fit snap.csv -o cal_$m.json --r2 $m; done
expect_ok "fit --r2 tracks" "$CLI" fit snap.csv -o cal_tracks.json --r2 tracks --tracks tracks.csv
# A fixed model skips its O(N^3) leave-one-out figure unless asked (--loocv) and says so;
# every choice computes it.
checks=$((checks + 1)); "$CLI" fit snap.csv -o cal_fixed.json --r2 250 --json |
  python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["loocv_rms"] is None, d["loocv_rms"]' || fail "fixed fit without --loocv"
checks=$((checks + 1)); "$CLI" fit snap.csv -o cal_fixed.json --r2 250 | grep -q "leave-one-out not computed (a fixed model: --loocv computes it)" || fail "fixed fit says it skipped leave-one-out"
checks=$((checks + 1)); "$CLI" fit snap.csv -o cal_fixed_loo.json --r2 250 --loocv --json |
  python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["loocv_rms"] > 0, d["loocv_rms"]' || fail "fixed fit with --loocv"
checks=$((checks + 1)); python3 -c 'import json,sys; a=json.load(open("cal_fixed.json")); b=json.load(open("cal_fixed_loo.json")); assert a["selection"]["loocv_rms"] is None and b["selection"]["loocv_rms"] > 0 and a["coefficients"] == b["coefficients"]' || fail "--loocv changes only the figure"
expect_ok "fit json" "$CLI" fit snap.csv -o cal2.json --json --kernel rmq --target position --poly none --smoothing 0.01
checks=$((checks + 1)); "$CLI" fit snap.csv -o cal3.json --json | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["r2_method"]=="auto" and d["nodes"]==144' || fail "fit --json fields"
# The selection: recorded in the file with every candidate's K-fold figures; the minimum
# rule (the default) takes the smallest held-out mean, the one-standard-error rule the
# simplest within one SE of it; the specification says which parts were chosen and how.
checks=$((checks + 1)); python3 - cal.json <<'PY' || fail "default selection recorded"
import json, sys
c = json.load(open(sys.argv[1]))
s = c["selection"]
assert s["rule"] == "minimum", s["rule"]
assert s["criterion"] == "kfold_mean_error", s["criterion"]
assert s["folds"] == 10 and s["fold_seed"] == 1997, (s["folds"], s["fold_seed"])
scores = [k["held_out_mean"] for k in s["candidates"] if k["held_out_mean"] is not None]
assert abs(s["objective_value"] - min(scores)) <= 1e-12 * min(scores), (s["objective_value"], min(scores))
chosen = s["candidates"][s["chosen"]]
assert chosen["held_out_mean"] == s["objective_value"]
assert [k["model"] for k in s["candidates"]][:3] == ["none", "rigid", "affine"]
spec = c["model_spec"]
assert spec["form"]["origin"] == "chosen" and spec["kernel"]["criterion"] == "kfold_mean_error", spec
assert c["model_form"] == "interpolant" and not s["fell_back"]
PY
expect_ok "fit --selection-rule 1se" "$CLI" fit snap.csv -o cal_1se.json --selection-rule 1se
checks=$((checks + 1)); python3 - cal.json cal_1se.json <<'PY' || fail "1se rule takes the simplest within one SE"
import json, sys
d, o = (json.load(open(f))["selection"] for f in sys.argv[1:])
assert o["rule"] == "one_standard_error"
best = d["candidates"][d["chosen"]]
assert abs(o["threshold"] - (best["held_out_mean"] + best["held_out_se"])) <= 1e-9 * o["threshold"]
pick = o["candidates"][o["chosen"]]
assert pick["held_out_mean"] <= o["threshold"]
assert pick["effective_dof"] <= best["effective_dof"] + 1e-9, (pick, best)
PY
# A fixed part is the user's; the folds and their seed are options.
expect_ok "fit --kernel r3 --folds 5" "$CLI" fit snap.csv -o cal_r3.json --kernel r3 --folds 5 --fold-seed 42
checks=$((checks + 1)); python3 - cal_r3.json <<'PY' || fail "fixed kernel recorded as the user's"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["model_spec"]["kernel"] == {"value": "r3", "mu": 3.0, "origin": "user", "criterion": ""}, c["model_spec"]["kernel"]
assert c["model_spec"]["smoothing"]["criterion"] == "loocv_mean_error"
assert c["selection"]["folds"] == 5 and c["selection"]["fold_seed"] == 42
assert [k["model"] for k in c["selection"]["candidates"]] == ["r3/displacement/linear"]
PY
expect_ok "fit --model affine" "$CLI" fit snap.csv -o cal_affine.json --model affine
checks=$((checks + 1)); grep -q '"model_form": "affine"' cal_affine.json || fail "--model affine recorded"
expect_error "fit --model rigid --kernel hmq" "has no kernel" "$CLI" fit snap.csv -o cal_bad.json --model rigid --kernel hmq
expect_error "fit --folds 1" "--folds must be" "$CLI" fit snap.csv -o cal_bad.json --folds 1
expect_error "fit --fold-seed x" "--fold-seed must be" "$CLI" fit snap.csv -o cal_bad.json --fold-seed x
expect_error "fit --selection-rule bogus" "invalid --selection-rule 'best'" "$CLI" fit snap.csv -o cal_bad.json --selection-rule best
checks=$((checks + 1)); [ ! -e cal_bad.json ] || fail "no file written on a usage error"
expect_error "fit --selection-rule with --tracks" "--selection-rule applies" "$CLI" fit snap.csv -o cal_bad.json --selection-rule minimum --tracks tracks.csv

expect_ok "correct file" "$CLI" correct cal.json readings.csv -o corrected.csv
checks=$((checks + 1)); [ "$(head -1 corrected.csv)" = "t,x,y,z,quality" ] || fail "header passes through"
checks=$((checks + 1)); [ "$(wc -l < corrected.csv)" -eq 51 ] || fail "row count"
checks=$((checks + 1)); grep -q '^7,.*,"ok, good"$' corrected.csv || fail "other columns pass through, in order"
# Corrected readings lie on the true line y=100, z=120 to well under 1 cm.
checks=$((checks + 1))
python3 - <<'PY' || fail "corrected line accuracy"
import csv
rows = list(csv.DictReader(open("corrected.csv")))
worst = max(max(abs(float(r["y"]) - 100), abs(float(r["z"]) - 120)) for r in rows)
print("worst corrected deviation on the readings line: %.4f cm" % worst)
assert worst < 1.0
PY
# A quote inside an unquoted field is an ordinary character (the CSV dialect of the
# snapshot reader): `12" ruler` passes through untouched, and the reading is corrected as
# the same reading without the note.
python3 - <<'PY'
rows = [l.rstrip("\n").split(",") for l in open("readings.csv")][1:4]
with open("ruler.csv", "w") as f, open("ruler_plain.csv", "w") as g:
    f.write("x,y,z,note\n"); g.write("x,y,z\n")
    for r in rows:
        f.write("%s,%s,%s,12\" ruler\n" % (r[1], r[2], r[3])); g.write("%s,%s,%s\n" % (r[1], r[2], r[3]))
PY
expect_ok "correct a pass-through field with a quote" "$CLI" correct cal.json ruler.csv -o ruler_out.csv
checks=$((checks + 1)); [ "$(grep -c ',12" ruler$' ruler_out.csv)" -eq 3 ] || fail "12\" ruler passes through: $(cat ruler_out.csv)"
checks=$((checks + 1))
"$CLI" correct cal.json ruler_plain.csv > ruler_plain_out.csv
[ "$(tail -n +2 ruler_out.csv | sed 's/,12" ruler$//')" = "$(tail -n +2 ruler_plain_out.csv)" ] || fail "the note changes the correction"
# stdin and stdout, and the same numbers as from a file.
checks=$((checks + 1)); "$CLI" correct cal.json - < readings.csv | cmp -s - corrected.csv || fail "stdin path differs from file path"
checks=$((checks + 1)); "$CLI" correct cal.json < readings.csv | cmp -s - corrected.csv || fail "implicit stdin differs"
# Units: input in mm is corrected in cm and written back in mm.
checks=$((checks + 1))
out=$("$CLI" correct cal.json readings_mm.csv | tail -1)
python3 -c "
x,y,z = map(float, '$out'.split(','))
assert abs(x - 1000) < 10 and abs(y - 1000) < 10 and abs(z - 1000) < 10, (x, y, z)" || fail "mm input corrected in mm: $out"

expect_ok "evaluate" "$CLI" evaluate cal.json tracks.csv
checks=$((checks + 1))
"$CLI" evaluate cal.json tracks.csv --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
b, a = d["overall"]["before"]["max"], d["overall"]["after"]["max"]
print("evaluate: before %.3f after %.3f cm" % (b, a))
assert len(d["lines"]) == 3 and b > 10 and a < b / 5' || fail "evaluate --json improvement"
expect_ok "compare" "$CLI" compare snap.csv repeat.csv
checks=$((checks + 1))
"$CLI" compare snap.csv repeat.csv --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
assert d["pairs"] == 144 and d["matched_by"] == "ijk"
assert 0.2 < d["median"] < 1.2 and d["p95"] >= d["median"] and d["max"] >= d["p95"], d
assert sum(d["histogram"]["counts"]) == 144' || fail "compare --json statistics"

# Orientations end to end on the bundled AC site: fit, evaluate (angles), correct qw..qz.
SAMPLE="$SRC/../../resources/samples/ac"
expect_ok "fit sample with orientations" "$CLI" fit "$SAMPLE/snapshot.csv" -o pose.json
checks=$((checks + 1))
grep -q '"chart": "rotation-vector-about-reference"' pose.json || fail "calibration has the orientation model"
checks=$((checks + 1))
"$CLI" evaluate pose.json "$SAMPLE/tracks.csv" --json | python3 -c '
import json, sys
d = json.load(sys.stdin)["overall"]["angle_deg"]
print("orientation error along the tracks: max %.2f -> %.2f deg, rms %.2f -> %.2f" % (
    d["before"]["max"], d["after"]["max"], d["before"]["rms"], d["after"]["rms"]))
assert d["after"]["rms"] < d["before"]["rms"] / 5' || fail "orientation error drops 5x (rms)"
python3 - "$SAMPLE/snapshot.csv" > nodes_pose.csv <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
print("x,y,z,qw,qx,qy,qz,true_qw,true_qx,true_qy,true_qz")
for r in rows[:20]:
    print(",".join(r[k] for k in ("meas_x","meas_y","meas_z","meas_qw","meas_qx","meas_qy","meas_qz",
                                  "true_qw","true_qx","true_qy","true_qz")))
PY
# Exactness at the nodes is a property of interpolation: the default may smooth, so fix an
# interpolating model (r3, no smoothing) for this check.
expect_ok "fit sample, interpolating" "$CLI" fit "$SAMPLE/snapshot.csv" -o pose_exact.json --kernel r3 --smoothing 0
checks=$((checks + 1))
"$CLI" correct pose_exact.json nodes_pose.csv | python3 -c '
import csv, math, sys
worst = 0
for r in csv.DictReader(sys.stdin):
    q = [float(r[k]) for k in ("qw","qx","qy","qz")]
    t = [float(r[k]) for k in ("true_qw","true_qx","true_qy","true_qz")]
    d = min(1.0, abs(sum(a*b for a, b in zip(q, t))))
    worst = max(worst, 2 * math.degrees(math.acos(d)))
print("corrected orientation at nodes: worst %.2e deg from the true orientation" % worst)
assert worst < 1e-3' || fail "correct qw..qz reproduces the true orientation at the nodes"

# --quality: trust columns appended; a reading far outside the lattice is reported.
checks=$((checks + 1))
printf 'x,y,z\n120,120,120\n900,120,120\n' | "$CLI" correct pose.json --quality > quality.csv
python3 - <<'PY' || fail "correct --quality columns"
import csv
rows = list(csv.DictReader(open("quality.csv")))
assert list(rows[0].keys()) == ["x", "y", "z", "outside", "jacobian_det", "fold"], rows[0].keys()
assert float(rows[0]["outside"]) == 0 and rows[0]["fold"] == "0", rows[0]
assert float(rows[1]["outside"]) > 500, rows[1]
print("quality: inside %s, far point outside by %s" % (rows[0]["outside"], rows[1]["outside"]))
PY
# Do no harm on a measured set where interpolation does worse than nothing (a sensor in a
# freezer): the fit says so in one line, records it, applies no correction, and still
# flags readings outside the snapshot's hull.
MEASURED="$SRC/../../resources/samples/measured"
checks=$((checks + 1))
"$CLI" fit "$MEASURED/fob-freezer-right/snapshot.csv" -o freezer.json > freezer.out 2> freezer.err || fail "fit freezer"
[ "$(grep -c 'do no harm' freezer.err)" -eq 1 ] || fail "one do-no-harm line on stderr"
checks=$((checks + 1)); grep -q '"model_form": "none"' freezer.json || fail "freezer: no correction recorded"
checks=$((checks + 1))
"$CLI" fit "$MEASURED/fob-freezer-right/snapshot.csv" -o freezer2.json --json 2>/dev/null | python3 -c '
import json, sys
d = json.load(sys.stdin)
assert d["fell_back"] is True and d["model_form"] == "none", d
assert any("do no harm" in n for n in d["notes"]), d["notes"]' || fail "fit --json records the fallback"
checks=$((checks + 1))
printf 'x,y,z\n-120,-90,-60\n-120,-90,400\n' | "$CLI" correct freezer.json --quality > freezer_q.csv
python3 - <<'PY' || fail "freezer: readings pass through, far ones flagged"
import csv
rows = list(csv.DictReader(open("freezer_q.csv")))
assert [float(rows[0][k]) for k in "xyz"] == [-120, -90, -60], rows[0]
assert float(rows[1]["outside"]) > 300, rows[1]
PY
# A planar measured set fits (the board) and says which tail it used.
checks=$((checks + 1))
"$CLI" fit "$MEASURED/anser-duplo-standard/snapshot.csv" -o board.json 2> board.err > /dev/null || fail "fit board"
grep -q "one plane" board.err || fail "planar nodes are reported"

finish
