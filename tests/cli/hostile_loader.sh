#!/usr/bin/env bash
# A calibration loader that cannot be fooled (issue 16 items 1, 8b, 12a): altered numbers
# that the old self-check let through because its tolerance grew with the file's own
# values, duplicate JSON keys, and a file padded with unknown keys (memory bound).
source "$(dirname "$0")/lib.sh" "$@"

"$CLI" simulate --profile ac --seed 1 --lattice 4x4x3 -o sim >/dev/null || fail "simulate"
# The same snapshot without quaternions: a calibration with no orientation model.
cut -d, -f1-9 sim/snapshot.csv > sim/positions.csv
expect_ok "fit (orientation)" "$CLI" fit sim/snapshot.csv -o cal.json --r2 2000
expect_ok "fit (positions only)" "$CLI" fit sim/positions.csv -o pos.json --r2 2000
expect_ok "fit (smoothing)" "$CLI" fit sim/positions.csv -o smooth.json --r2 2000 --smoothing 0.5
expect_ok "fit (rigid)" "$CLI" fit sim/positions.csv -o rigid.json --model rigid
printf 'x,y,z\n1,2,3\n100,120,110\n' > in.csv
for f in cal pos smooth rigid; do expect_ok "$f.json loads" "$CLI" correct $f.json in.csv -o $f.out.csv; done

python3 - <<'PY' || fail "python"
import json
def load(f): return json.load(open(f))
def save(j, f): json.dump(j, open(f, "w"), indent=1)
for base in ("cal", "pos"):
    j = load(base + ".json")
    j["coefficients"] = [[1e307, 1e307, 1e307] for _ in j["coefficients"]]
    save(j, base + "_coef_huge.json")
    j = load(base + ".json")
    j["coefficients"][3] = [50 * v for v in j["coefficients"][3]]
    j["bounds"] = {"min": [-1e300] * 3, "max": [1e300] * 3}
    save(j, base + "_coef50_wide.json")
    j = load(base + ".json")
    j["bounds"] = {"min": [-1e300] * 3, "max": [1e300] * 3}
    save(j, base + "_wide.json")
    j = load(base + ".json")
    j["bounds"]["max"][0] += 5
    save(j, base + "_bounds_off.json")
    j = load(base + ".json")
    j["mean_node_spacing"] = 1e300
    save(j, base + "_spacing.json")
    for r2 in (1e30, 1e300):
        j = load(base + ".json")
        j["r2"] = r2
        j["model_spec"]["r2"]["value"] = r2
        save(j, "%s_r2_%g.json" % (base, r2))
PY
for base in cal pos; do
  for m in coef_huge coef50_wide r2_1e+30 r2_1e+300; do
    expect_error "$base $m refused" "${base}_$m.json:" "$CLI" correct ${base}_$m.json in.csv -o out.csv
  done
  expect_error "$base widened bounds named" "'bounds'" "$CLI" correct ${base}_wide.json in.csv -o out.csv
  expect_error "$base bounds off the centres" "'bounds'" "$CLI" correct ${base}_bounds_off.json in.csv -o out.csv
  expect_error "$base r2 1e30 names r2" "'r2'" "$CLI" correct ${base}_r2_1e+30.json in.csv -o out.csv
  expect_error "$base node spacing altered" "'mean_node_spacing' 1e+300 is not the centres' mean nearest-neighbour distance" \
    "$CLI" correct ${base}_spacing.json in.csv -o out.csv
done
expect_error "coefficient 1e307 names the coefficients" "coefficients" "$CLI" correct pos_coef_huge.json in.csv -o out.csv
checks=$((checks + 1))
[ ! -e out.csv ] || fail "a refused calibration wrote out.csv"

# Duplicate keys anywhere: refused with line:column and the key.
sed '0,/^ "units": "cm",/s//&\n "units": "in",/' pos.json > dup_units.json
line=$(grep -n '"units": "in"' dup_units.json | cut -d: -f1)
expect_error "duplicate top-level key" "dup_units.json:$line:2: duplicate key 'units'" "$CLI" correct dup_units.json in.csv
sed '0,/^  "source_file": /s//  "source_file": "x",\n&/' pos.json > dup_nested.json
expect_error "duplicate nested key" "duplicate key 'source_file'" "$CLI" correct dup_nested.json in.csv
sed '0,/^ "units": "cm",/s//&\n "\\u0075nits": "in",/' pos.json > dup_escaped.json
expect_error "duplicate key spelled with an escape" "duplicate key 'units'" "$CLI" correct dup_escaped.json in.csv
expect_ok "distinct keys with the same prefix load" "$CLI" correct pos.json in.csv -o ok.csv

if sanitized; then
  echo "skipped: the padded file's memory bound (a sanitizer build keeps freed memory in quarantine)"
else
# A calibration padded with 200 MB of unknown keys loads within its size + 64 MiB.
python3 - <<'PY' || fail "python padding"
j = open("pos.json").read().rstrip()
assert j.endswith("}")
pad = "x" * 60000
with open("padded.json", "w") as f:
    f.write(j[:-1])
    for i in range(3400):
        f.write(',\n "pad%d": "%s"' % (i, pad))
    f.write("\n}\n")
PY
size_kib=$(( $(stat -c %s padded.json) / 1024 ))
checks=$((checks + 1))
if /usr/bin/time -f '%M' -o padded.rss "$CLI" correct padded.json in.csv -o padded.out.csv; then
  rss=$(tail -1 padded.rss)
  limit=$((size_kib + 64 * 1024))
  if [ "$rss" -le "$limit" ]; then echo "ok: padded calibration peak $rss KiB <= $limit KiB"
  else fail "padded calibration peak $rss KiB > file $size_kib KiB + 64 MiB"; fi
else
  fail "padded calibration refused"
fi
fi
rm -f padded.json
finish
