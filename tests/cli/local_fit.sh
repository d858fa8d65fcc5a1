#!/bin/bash
# The local (partition-of-unity) fit through the real CLI: a ~20 000-node simulated
# snapshot fits past the dense limit automatically, the file is a version 2 calibration
# with its boxes, it loads (verified) and corrects; --local forces it on a small snapshot.
# Usage: local_fit.sh CLI SRC WORK
source "$2/lib.sh" "$1" "$2" "$3"
SAMPLE=$2/../../resources/samples

# 28 x 28 x 25 = 19 600 nodes (the file cap is 20 000); few samples per node keep it quick.
expect_ok "simulate 19600 nodes" "$CLI" simulate --profile ac --seed 1 --lattice 28x28x25 --samples 4 \
  --tracks 1 -o big
expect_ok "fit 19600 nodes (local past the dense limit)" \
  sh -c "'$CLI' fit big/snapshot.csv --kernel hmq --r2 300 -o big.json > fit.out 2> fit.err"
checks=$((checks + 1))
grep -q "local fit (partition of unity)" fit.out || fail "the fit does not say it is local: $(cat fit.out)"
checks=$((checks + 1))
grep -q '"version": 2' big.json || fail "a local calibration is version 2"
checks=$((checks + 1))
grep -q '"method": "partition-of-unity"' big.json || fail "the calibration has no local section"
expect_ok "evaluate the local calibration" sh -c "'$CLI' evaluate big.json big/tracks.csv > eval.out"
checks=$((checks + 1))
# The straight-line tracks come out straight: the overall RMS deviation at least 5x smaller
# (columns: overall, n, max before, rms before, max after, rms after).
awk '$1 == "overall" && NF == 6 { if ($6 + 0 < 0.2 * $4) ok = 1 } END { exit !ok }' eval.out ||
  fail "the local calibration does not straighten the tracks: $(cat eval.out)"
printf 'x,y,z\n120,120,120\n60,200,90\n' > readings.csv
expect_ok "correct with the local calibration" sh -c "'$CLI' correct big.json readings.csv > corrected.csv"

# Below the limit only on --local; the JSON summary and the file say so.
expect_ok "fit --local a small snapshot" \
  sh -c "'$CLI' fit '$SAMPLE/ac/snapshot.csv' --local --kernel r3 --smoothing 0 -o small.json --json > small.out"
checks=$((checks + 1))
grep -q 'partition of unity' small.out || fail "--local did not fit the local model"
expect_ok "fit without --local stays dense" \
  sh -c "'$CLI' fit '$SAMPLE/ac/snapshot.csv' --kernel r3 --smoothing 0 -o dense.json > dense.out"
checks=$((checks + 1))
grep -q '"version": 1' dense.json || fail "a dense calibration stays version 1"
expect_error "R^2 by tracks is refused for a local fit" "not available for a local fit" \
  "$CLI" fit "$SAMPLE/ac/snapshot.csv" --local --r2 tracks --tracks "$SAMPLE/ac/tracks.csv" -o t.json
finish
