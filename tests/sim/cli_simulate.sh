#!/bin/sh
# fieldcal-cli simulate through the real binary: usage errors, output, determinism.
# usage: cli_simulate.sh FIELDCAL_CLI WORKDIR
set -u
CLI=$1
WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
fail=0
check() {  # check EXPECTED_RC DESCRIPTION COMMAND...
  want=$1; what=$2; shift 2
  "$@" >"$WORK/out" 2>"$WORK/err"
  rc=$?
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL: $what: exit $rc, expected $want"; cat "$WORK/err"; fail=1
  else
    echo "ok: $what"
  fi
}
check 0 "--help" "$CLI" simulate --help
grep -q "usage: fieldcal-cli simulate" "$WORK/out" || { echo "FAIL: --help text"; fail=1; }
check 2 "missing --profile" "$CLI" simulate -o "$WORK/a"
check 2 "bad profile" "$CLI" simulate --profile xy -o "$WORK/a"
check 2 "missing -o" "$CLI" simulate --profile ac
check 2 "bad lattice" "$CLI" simulate --profile ac --lattice 6x6 -o "$WORK/a"
check 2 "negative seed" "$CLI" simulate --profile ac --seed -3 -o "$WORK/a"
check 2 "unknown option" "$CLI" simulate --profile ac --colour red -o "$WORK/a"
: >"$WORK/file"
check 1 "output is a file" "$CLI" simulate --profile ac -o "$WORK/file"
check 0 "small dc site" "$CLI" simulate --profile dc --seed 9 --lattice 3x3x2 --samples 4 --tracks 1 --track-points 5 -o "$WORK/s1"
check 0 "same again" "$CLI" simulate --profile dc --seed 9 --lattice 3x3x2 --samples 4 --tracks 1 --track-points 5 -o "$WORK/s2"
for f in snapshot.csv tracks.csv README.md; do
  cmp -s "$WORK/s1/$f" "$WORK/s2/$f" || { echo "FAIL: $f not reproduced"; fail=1; }
done
# 18 nodes + 1 header; 3 tracks x 5 samples + 1 header (comment lines excluded)
[ "$(grep -vc '^#' "$WORK/s1/snapshot.csv")" -eq 19 ] || { echo "FAIL: node count"; fail=1; }
[ "$(grep -vc '^#' "$WORK/s1/tracks.csv")" -eq 16 ] || { echo "FAIL: track sample count"; fail=1; }
grep -q "^# transmitter: 250,120,250$" "$WORK/s1/snapshot.csv" || { echo "FAIL: transmitter comment"; fail=1; }
check 0 "no metal" "$CLI" simulate --profile ac --no-metal --noise 0 --placement-sd 0 --lattice 2x2x2 --samples 1 --tracks 0 -o "$WORK/clean"
grep -q "max 0 cm" "$WORK/clean/README.md" || { echo "FAIL: empty room should be exact"; cat "$WORK/clean/README.md"; fail=1; }
check 2 "negative room" "$CLI" simulate --profile ac --room -1 -o "$WORK/a"
check 0 "rearranged room" "$CLI" simulate --profile dc --seed 9 --room 4 --lattice 3x3x2 --samples 4 --tracks 1 --track-points 5 -o "$WORK/r4"
grep -q "^# room_arrangement: 4$" "$WORK/r4/snapshot.csv" || { echo "FAIL: room arrangement recorded"; fail=1; }
grep -q -- "--room 4 -o DIR" "$WORK/r4/README.md" || { echo "FAIL: README command has --room"; fail=1; }
cmp -s "$WORK/s1/snapshot.csv" "$WORK/r4/snapshot.csv" && { echo "FAIL: --room 4 gave the same site"; fail=1; }
exit $fail
