#!/usr/bin/env bash
# Hostile CSV readings through the real binary (issue 16, items 6, 7, 8a, 9, 12b): readings
# beyond any tracker's range, a very wide header, duplicate columns, a NUL byte deep in the
# file, lines just over 1 MiB. Each is refused with file:line(:column) and a non-zero exit,
# or (with --on-error skip) reported and skipped; never NaN with success, never a crash.
source "$(dirname "$0")/lib.sh" "$@"

# A hang guard, not a timing threshold.
T="timeout 60"

expect_ok "simulate" "$CLI" simulate --profile ac --seed 1 -o sim
expect_ok "fit" "$CLI" fit sim/snapshot.csv -o cal.json --r2 2000
# The orientation model is fitted when the snapshot has orientations.
expect_ok "fit with orientations" "$CLI" fit sim/snapshot.csv -o calq.json --r2 2000

# expect_rows NAME FILE N: FILE has N lines.
expect_lines() {
  checks=$((checks + 1))
  local n
  n=$(wc -l < "$2")
  if [ "$n" -eq "$3" ]; then echo "ok: $1 ($n lines)"; else fail "$1: $n lines, expected $3"; fi
}
# expect_no_nan NAME FILE: no NaN or infinity in FILE.
expect_no_nan() {
  checks=$((checks + 1))
  if grep -qi 'nan\|inf' "$2"; then fail "$1: NaN or infinity in the output: $(head -c 300 "$2")"; else echo "ok: $1"; fi
}

# --- item 6: finite in, finite out, or a clear error ---------------------------------------
printf 'x,y,z\n1,2,3\n1e200,0,0\n4,5,6\n' > huge.csv
expect_error "huge coordinate" "huge.csv:3:1: position is beyond any tracker's range" $T "$CLI" correct cal.json huge.csv
$T "$CLI" correct cal.json huge.csv > huge.out 2>/dev/null
expect_no_nan "huge coordinate: no NaN written" huge.out
expect_lines "huge coordinate: the row before it is written" huge.out 2
$T "$CLI" correct cal.json huge.csv --on-error skip > huge_skip.out 2> huge_skip.err
checks=$((checks + 1))
if [ $? -ne 0 ] || ! grep -q "huge.csv:3:1: position is beyond any tracker's range.*(line skipped)" huge_skip.err; then
  fail "huge coordinate with --on-error skip: $(cat huge_skip.err)"
else echo "ok: huge coordinate skipped -> $(cat huge_skip.err)"; fi
expect_lines "huge coordinate skipped: the other rows are written" huge_skip.out 3
expect_no_nan "huge coordinate skipped: no NaN" huge_skip.out
# 1e154 to 1e300: every magnitude where the squared distance overflows; and just past the bound.
for v in 1.3e154 -2e160 1e300 2e8; do
  printf 'x,y,z\n0,%s,0\n' "$v" > big.csv
  expect_error "coordinate $v" "big.csv:2:3: position is beyond any tracker's range" $T "$CLI" correct cal.json big.csv
done
# The bound is 10^6 m in the input's units: 9e5 m is accepted, 2e6 m refused.
printf '# units: m\nx,y,z\n9e5,0,0\n' > far_ok.csv
expect_ok "9e5 m is within range" $T "$CLI" correct cal.json far_ok.csv -o far_ok.out
expect_no_nan "9e5 m: finite" far_ok.out
printf '# units: m\nx,y,z\n2e6,0,0\n' > far_m.csv
expect_error "2e6 m is beyond range" "far_m.csv:3:1: position is beyond any tracker's range" $T "$CLI" correct cal.json far_m.csv
# Quality columns are finite too, or the line is refused.
expect_error "huge coordinate --quality" "huge.csv:3:1:" $T "$CLI" correct cal.json huge.csv --quality
# A quaternion of length 1e200 is not corrected to (0,0,0,0) with success.
if grep -q '"orientation": null' calq.json; then
  echo "note: the simulated snapshot has no orientations; quaternion case not run"
else
  printf 'x,y,z,qw,qx,qy,qz\n1,2,3,1e200,0,0,0\n' > bigq.csv
  expect_error "quaternion of length 1e200" "bigq.csv:2:7: orientation quaternion is too long" $T "$CLI" correct calq.json bigq.csv
fi

# Finite but absurd coordinates in the tables themselves (a snapshot, a tracks file, a
# peer's table): refused at their field. Before, a snapshot with one reading at 1e200 was
# refused as "duplicate node ... line 14" (the tolerance grew with the box), one with a
# true point at 1e200 as "no candidate model could be fitted", and compare took it.
python3 - <<'PY' || fail "python absurd tables"
def edit(src, dst, column, value, row=3):
    lines = open(src).read().splitlines()
    h = next(i for i, l in enumerate(lines) if not l.startswith("#"))
    cols = lines[h].split(",")
    r = lines[h + 1 + row].split(",")
    col = 1 + sum(len(f) + 1 for f in r[:cols.index(column)])
    r[cols.index(column)] = value
    lines[h + 1 + row] = ",".join(r)
    open(dst, "w").write("\n".join(lines) + "\n")
    open(dst + ".want", "w").write("%s:%d:%d: '%s' %s is beyond any tracker's range" % (dst, h + 2 + row, col, column, value))
edit("sim/snapshot.csv", "abs_meas.csv", "meas_x", "1e200")
edit("sim/snapshot.csv", "abs_true.csv", "true_y", "-1e12")
edit("sim/tracks.csv", "abs_track.csv", "meas_z", "2e8")
PY
expect_error "snapshot reading at 1e200" "$(cat abs_meas.csv.want)" $T "$CLI" fit abs_meas.csv -o abs.json
expect_error "snapshot true point at -1e12" "$(cat abs_true.csv.want)" $T "$CLI" fit abs_true.csv -o abs.json
expect_error "compare with a true point at -1e12" "$(cat abs_true.csv.want)" $T "$CLI" compare sim/snapshot.csv abs_true.csv
expect_error "tracks reading at 2e8 cm" "$(cat abs_track.csv.want)" $T "$CLI" evaluate cal.json abs_track.csv
expect_error "a baked COVISE table edited to 1e200" "beyond any tracker's range" \
  bash -c "$T '$CLI' bake cal.json --format covise --step 50 -o t.asc >/dev/null 2>&1 && awk '/^0 0 0 / { \$4 = \"1e200\" } { print }' t.asc > t2.asc && $T '$CLI' import t2.asc -o t.csv"
checks=$((checks + 1))
[ ! -e abs.json ] && [ ! -e t.csv ] || fail "a refused table wrote an output"
# The same i,j,k with another true point: the snapshots do not share a lattice (compare
# matched the readings of different places and reported 0 cm).
python3 - <<'PY' || fail "python lattice"
lines = open("sim/snapshot.csv").read().splitlines()
h = next(i for i, l in enumerate(lines) if not l.startswith("#"))
cols = lines[h].split(",")
out = lines[:h + 1]
for l in lines[h + 1:]:
    r = l.split(",")
    r[cols.index("true_x")] = repr(float(r[cols.index("true_x")]) + 20.0)
    out.append(",".join(r))
open("shifted.csv", "w").write("\n".join(out) + "\n")
PY
expect_error "compare: same indices, true points 20 cm apart" "shifted.csv:" $T "$CLI" compare sim/snapshot.csv shifted.csv
expect_error "compare: the message says why" "the snapshots do not share a lattice" $T "$CLI" compare sim/snapshot.csv shifted.csv

# --- item 7: the header is read in linear time ----------------------------------------------
# 200 000 distinct four-letter names: one line under 1 MiB (a quadratic duplicate search
# took minutes on it). Read by `correct` (the stream) and by `fit` (a whole table).
awk 'BEGIN { a = "abcdefghijklmnopqrstuvwxyz0123456789"; n = 0;
  for (i = 1; i <= 36 && n < 200000; i++) for (j = 1; j <= 36 && n < 200000; j++)
    for (k = 1; k <= 36 && n < 200000; k++) for (l = 1; l <= 36 && n < 200000; l++) {
      printf "%s%s%s%s,", substr(a,i,1), substr(a,j,1), substr(a,k,1), substr(a,l,1); n++ }
  printf "x,y,z\n"; for (m = 0; m < 200000; m++) printf "0,"; printf "1,2,3\n" }' > wide.csv
expect_ok "a header of 200 000 names is corrected" timeout 20 "$CLI" correct cal.json wide.csv -o wide.out
expect_lines "wide: header and row written" wide.out 2
awk 'BEGIN { a = "abcdefghijklmnopqrstuvwxyz0123456789"; n = 0;
  for (i = 1; i <= 36 && n < 200000; i++) for (j = 1; j <= 36 && n < 200000; j++)
    for (k = 1; k <= 36 && n < 200000; k++) for (l = 1; l <= 36 && n < 200000; l++) {
      printf "%s%s%s%s,", substr(a,i,1), substr(a,j,1), substr(a,k,1), substr(a,l,1); n++ }
  printf "x,y,z,true_x,true_y,true_z,meas_x,meas_y,meas_z\n" }' > wide_snapshot.csv
expect_error "a snapshot with 200 000 names is read at once" "wide_snapshot.csv:1: header but no data rows" \
  timeout 20 "$CLI" fit wide_snapshot.csv -o wide.json

# --- item 12a for tables: a snapshot and a tracks file padded with an unknown column of
# about 100 MB peak at their size + 64 MiB, as a padded calibration does (they peaked at
# twice their size: every field's text was kept until the table was read).
if sanitized; then
  echo "skipped: the padded tables' memory bound (a sanitizer build keeps freed memory in quarantine)"
else
  python3 - <<'PY' || fail "python padded tables"
for src, dst, width in (("sim/snapshot.csv", "padded_snapshot.csv", 700000), ("sim/tracks.csv", "padded_tracks.csv", 370000)):
    lines = open(src).read().splitlines()
    h = next(i for i, l in enumerate(lines) if not l.startswith("#"))
    pad = "x" * width
    with open(dst, "w") as f:
        f.write("\n".join(lines[:h]) + "\n" if h else "")
        f.write(lines[h] + ",note\n")
        for l in lines[h + 1:]:
            f.write(l + "," + pad + "\n")
PY
  for run in "fit padded_snapshot.csv -o padded.json --r2 2000" "evaluate cal.json padded_tracks.csv"; do
    file=$(echo "$run" | grep -o 'padded_[a-z]*\.csv')
    size_kib=$(( $(stat -c %s "$file") / 1024 ))
    checks=$((checks + 1))
    if /usr/bin/time -f '%M' -o padded.rss $T "$CLI" $run > /dev/null 2>&1; then
      rss=$(tail -1 padded.rss)
      limit=$((size_kib + 64 * 1024))
      if [ "$rss" -le "$limit" ]; then echo "ok: $file ($size_kib KiB) peak $rss KiB <= $limit KiB"
      else fail "$file ($size_kib KiB) peak $rss KiB > its size + 64 MiB"; fi
    else
      fail "$run failed"
    fi
  done
  rm -f padded_snapshot.csv padded_tracks.csv
fi

# --- item 8a: duplicate column names --------------------------------------------------------
printf 'x,y,z,qw,qx,qy,qz,QW\n1,2,3,1,0,0,0,1\n' > dup_qw.csv
expect_error "duplicate QW" "dup_qw.csv:1:19: duplicate column 'qw' in header: column 8 'QW' (at byte 19) repeats column 4 'qw' (at byte 7)" \
  $T "$CLI" correct cal.json dup_qw.csv
printf 'x,Y,z,y\n1,2,3,4\n' > dup_y.csv
expect_error "duplicate Y/y" "dup_y.csv:1:7: duplicate column 'y' in header: column 4 'y' (at byte 7) repeats column 2 'Y' (at byte 3)" \
  $T "$CLI" correct cal.json dup_y.csv
{ echo "true_x,true_y,true_z,meas_x,meas_y,meas_z,TRUE_X"; echo "1,2,3,4,5,6,7"; } > dup_snapshot.csv
expect_error "duplicate in a snapshot" "dup_snapshot.csv:1:43: duplicate column 'true_x' in header: column 7" \
  $T "$CLI" fit dup_snapshot.csv -o dup.json

# --- item 9: a NUL byte in line 1500 --------------------------------------------------------
{ echo "x,y,z"; for i in $(seq 1 1498); do echo "$i,2,3"; done; printf '7,\0008,9\n'; echo "4,5,6"; echo "7,8,9"; } > nul.csv
expect_error "NUL in line 1500" "nul.csv:1500:3: binary data (NUL byte)" $T "$CLI" correct cal.json nul.csv
$T "$CLI" correct cal.json nul.csv > nul.out 2>/dev/null
expect_lines "NUL: the header and the 1498 rows before it are written" nul.out 1499
$T "$CLI" correct cal.json nul.csv --on-error skip > nul_skip.out 2> nul_skip.err
checks=$((checks + 1))
if [ $? -ne 0 ] || ! grep -q "nul.csv:1500:3: binary data (NUL byte).*(line skipped)" nul_skip.err; then
  fail "NUL with --on-error skip: $(cat nul_skip.err)"
else echo "ok: NUL skipped -> $(cat nul_skip.err)"; fi
expect_lines "NUL skipped: every other row is written" nul_skip.out 1501
# Through a pipe, in small pieces, the same.
expect_error "NUL in line 1500 from a pipe" "<stdin>:1500:3: binary data (NUL byte)" \
  bash -c "cat nul.csv | $T '$CLI' correct cal.json -"
# A snapshot with a NUL byte names its line and column.
{ echo "true_x,true_y,true_z,meas_x,meas_y,meas_z"; echo "0,0,0,0,0,0"; printf '1,2,\0003,4,5,6\n'; } > nul_snapshot.csv
expect_error "NUL in a snapshot" "nul_snapshot.csv:3:5: binary data (NUL byte)" $T "$CLI" fit nul_snapshot.csv -o nul.json
# Binary junk before any header stays refused as binary.
{ head -c 3000 /dev/urandom | tr -d '\000'; printf '\000'; } > junk.csv
expect_error "junk" "binary data (NUL byte)" $T "$CLI" correct cal.json junk.csv --on-error skip

# --- item 12b: lines over 1 MiB -------------------------------------------------------------
# A line of 1 MiB + 1 byte, from a file and from a pipe; a line of exactly 1 MiB passes.
long_line() { head -c "$1" /dev/zero | tr '\0' 'a'; }
{ echo "x,y,z,note"; echo "1,2,3,a"; printf '1,2,3,'; long_line $((1048576 - 6 + 1)); echo; } > long.csv
expect_error "line over 1 MiB (file)" "long.csv:3: line of 1048577 bytes is longer than the limit of 1048576 bytes" \
  $T "$CLI" correct cal.json long.csv
$T "$CLI" correct cal.json long.csv > long.out 2>/dev/null
expect_lines "line over 1 MiB: the rows before it are written" long.out 2
expect_error "line over 1 MiB (pipe)" "<stdin>:3:" bash -c "cat long.csv | $T '$CLI' correct cal.json -"
{ echo "x,y,z,note"; printf '1,2,3,'; long_line $((1048576 - 6)); echo; } > exact.csv
expect_ok "a line of exactly 1 MiB" $T "$CLI" correct cal.json exact.csv -o exact.out
{ echo "true_x,true_y,true_z,meas_x,meas_y,meas_z,note"; echo "0,0,0,0,0,0,a"; printf '1,2,3,4,5,6,'; long_line 1048576; echo; } > long_snapshot.csv
expect_error "line over 1 MiB in a snapshot" "long_snapshot.csv:3: line of 1048588 bytes is longer than the limit of 1048576 bytes" \
  $T "$CLI" fit long_snapshot.csv -o long.json

finish
