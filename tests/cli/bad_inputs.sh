#!/usr/bin/env bash
# The bad-input table, through the real binary: each malformed input gives a message
# naming file, line (and column), exits non-zero, and leaves an existing output intact.
source "$(dirname "$0")/lib.sh" "$@"

H="true_x,true_y,true_z,meas_x,meas_y,meas_z"
good_rows() { for i in 0 1 2 3 4 5 6 7; do echo "$((i*10)),$((i%3)),$((i%2*7)),$((i*10+1+(i*i)%7)),$((i%3+1+(i*i*i)%5)),$((i%2*7+2))"; done; }
{ echo "$H"; good_rows; } > good.csv
printf '' > empty.csv
echo "$H" > header_only.csv
{ echo "true_x,true_y,meas_x,meas_y,meas_z"; echo "1,2,3,4,5"; } > missing_column.csv
{ echo "$H"; good_rows; echo "1,2,3,abc,5,6"; } > words.csv
{ echo "$H"; echo "1,2,NaN,4,5,6"; good_rows; } > nan.csv
{ echo "$H"; echo "1,2,3,4,inf,6"; } > inf.csv
{ echo "$H"; echo "1e400,2,3,4,5,6"; } > overflow.csv
{ echo "$H"; good_rows; echo "1,2,3,4,5"; } > short_row.csv
{ echo "$H"; good_rows; echo "99,99,99,1,1,2"; } > duplicate.csv
{ echo "# units: parsecs"; echo "$H"; good_rows; } > units.csv
head -c 3000 /dev/urandom > garbage.csv; printf '\0' >> garbage.csv
{ echo "track,axis,meas_x,meas_y,meas_z,true_x,true_y,true_z"; good_rows | sed 's/^/t1,x,/'; } > tracks_as_snapshot.csv
mkdir -p adir

echo "previous calibration" > keep.json
for case in "empty.csv:empty.csv: file is empty" \
            "header_only.csv:header_only.csv:1: header but no data rows" \
            "missing_column.csv:missing_column.csv:1: missing required column 'true_z'" \
            "words.csv:words.csv:10:7: expected a number in column 'meas_x', got 'abc'" \
            "nan.csv:nan.csv:2:5: non-finite value in column 'true_z'" \
            "inf.csv:inf.csv:2:9: non-finite value in column 'meas_y'" \
            "overflow.csv:overflow.csv:2:1: number out of range" \
            "short_row.csv:short_row.csv:10:10: expected 6 fields, got 5" \
            "duplicate.csv:duplicate.csv:10: duplicate node" \
            "units.csv:units.csv:1:10: unknown units 'parsecs'" \
            "tracks_as_snapshot.csv:tracks_as_snapshot.csv:1: this is a tracks file" \
            "garbage.csv:garbage.csv" \
            "adir:adir: is a directory" \
            "missing.csv:missing.csv: cannot open"; do
  file=${case%%:*}
  want=${case#*:}
  expect_error "fit $file" "$want" "$CLI" fit "$file" -o keep.json
  checks=$((checks + 1))
  [ "$(cat keep.json)" = "previous calibration" ] || fail "fit $file clobbered keep.json"
done
expect_error "garbage is called binary" "binary data" "$CLI" fit garbage.csv -o keep.json

# Calibration files: truncated, altered, foreign.
expect_ok "fit good" "$CLI" fit good.csv -o cal.json --r2 100
head -c 300 cal.json > truncated.json
sed 's/^ "r2": \([0-9.e+-]*\)/ "r2": 1\1/' cal.json > altered_r2.json
python3 - <<'PY' 2>/dev/null || awk 'BEGIN{}{print}' cal.json > altered_coef.json
import json
j = json.load(open("cal.json"))
j["coefficients"][2][0] *= 1.01
json.dump(j, open("altered_coef.json", "w"))
j = json.load(open("cal.json")); j["version"] = 99
json.dump(j, open("future.json", "w"))
PY
echo '{"type": "FeatureCollection", "features": []}' > foreign.json
printf 'x,y,z\n1,2,3\n' > in.csv
expect_error "truncated calibration" "truncated.json:" "$CLI" correct truncated.json in.csv
expect_error "altered R^2" "does not reproduce its node values" "$CLI" correct altered_r2.json in.csv
[ -f altered_coef.json ] && expect_error "altered coefficient" "does not reproduce" "$CLI" correct altered_coef.json in.csv
[ -f future.json ] && expect_error "future version" "unsupported calibration version 99" "$CLI" correct future.json in.csv
expect_error "foreign JSON" "not a fieldcal calibration" "$CLI" correct foreign.json in.csv
expect_error "snapshot given as calibration" "invalid JSON" "$CLI" correct good.csv in.csv
expect_error "calibration is a directory" "is a directory" "$CLI" correct adir in.csv

# Bad rows in correct's input, and the output file left intact.
echo "previous output" > keep.csv
printf 'x,y,z\n1,2,3\n4,five,6\n' > bad_row.csv
expect_error "correct bad row" "bad_row.csv:3:3: expected a number in column 'y', got 'five'" "$CLI" correct cal.json bad_row.csv -o keep.csv
checks=$((checks + 1)); [ "$(cat keep.csv)" = "previous output" ] || fail "correct clobbered keep.csv"
printf 'a,b,c\n1,2,3\n' > no_xyz.csv
expect_error "correct without x,y,z" "no_xyz.csv:1: missing required column 'x'" "$CLI" correct cal.json no_xyz.csv
# correct reads with the snapshot reader's CSV dialect, so it refuses what fit refuses, in
# the same words at the same line and column.
printf 'x,y,z\n1,2,3\n4,5\n' > short_xyz.csv
expect_error "correct short row" "short_xyz.csv:3:4: expected 3 fields, got 2" "$CLI" correct cal.json short_xyz.csv
printf 'x,y,z\n1,"2,3\n' > open_quote.csv
expect_error "correct unterminated quote" "open_quote.csv:2:3: unterminated quoted field" "$CLI" correct cal.json open_quote.csv
printf 'x,y,x\n1,2,3\n' > dup_x.csv
expect_error "correct duplicate column" "dup_x.csv:1:5: duplicate column 'x' in header" "$CLI" correct cal.json dup_x.csv
printf '# units: parsecs\nx,y,z\n1,2,3\n' > parsecs.csv
expect_error "correct unknown units" "parsecs.csv:1:10: unknown units 'parsecs'" "$CLI" correct cal.json parsecs.csv
printf 'x,y,z\n1,2,inf\n' > inf_xyz.csv
expect_error "correct non-finite" "inf_xyz.csv:2:5: non-finite value in column 'z'" "$CLI" correct cal.json inf_xyz.csv
expect_error "correct binary" "garbage.csv" "$CLI" correct cal.json garbage.csv
expect_error "correct binary is called binary" "binary data" "$CLI" correct cal.json garbage.csv
expect_error "correct empty input" "empty.csv: file is empty" "$CLI" correct cal.json empty.csv
expect_error "evaluate missing tracks" "nope.csv: cannot open" "$CLI" evaluate cal.json nope.csv
expect_error "compare bad B" "words.csv:10:7" "$CLI" compare good.csv words.csv

# Usage mistakes exit 2.
"$CLI" fit good.csv > /dev/null 2>&1; rc=$?; checks=$((checks + 1)); [ $rc -eq 2 ] || fail "fit without -o: exit $rc, expected 2"
"$CLI" fit good.csv -o x.json --r2 banana > /dev/null 2>&1; rc=$?; checks=$((checks + 1)); [ $rc -eq 2 ] || fail "bad --r2: exit $rc"
"$CLI" fit good.csv -o x.json --frobnicate > /dev/null 2>&1; rc=$?; checks=$((checks + 1)); [ $rc -eq 2 ] || fail "unknown option: exit $rc"
expect_error "unknown option named" "fieldcal-cli fit: unknown option '--frobnicate'" "$CLI" fit good.csv -o x.json --frobnicate
expect_error "option without its value" "option --r2 needs a value" "$CLI" fit good.csv -o x.json --r2
expect_error "short option with its value attached" "unknown option '-o=x.json'" "$CLI" fit good.csv -o=x.json
expect_error "flag given a value" "option --json takes no value" "$CLI" fit good.csv -o x.json --json=yes
expect_error "bad number" "--bins needs an integer, got 'many'" "$CLI" compare good.csv good.csv --bins many
expect_error "extra argument" "unexpected argument 'extra'" "$CLI" simulate --profile ac -o sim extra
checks=$((checks + 1)); [ ! -e x.json ] || fail "no file written on a usage error"
"$CLI" nosuch > /dev/null 2>&1; rc=$?; checks=$((checks + 1)); [ $rc -eq 2 ] || fail "unknown subcommand: exit $rc"
for sub in fit correct evaluate compare trustmap simulate; do
  checks=$((checks + 1)); "$CLI" $sub --help | grep -q "usage: fieldcal-cli $sub" || fail "$sub --help"
  checks=$((checks + 1)); "$CLI" $sub -h | grep -q "usage: fieldcal-cli $sub" || fail "$sub -h"
done
# The version is the one the calibration files record as their tool_version.
checks=$((checks + 1))
want=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["provenance"]["tool_version"])' cal.json)
[ "$("$CLI" --version)" = "$want" ] || fail "--version prints '$("$CLI" --version)', the files record '$want'"
checks=$((checks + 1)); [[ "$want" == "fieldcal "* ]] || fail "tool_version is '$want'"
finish
