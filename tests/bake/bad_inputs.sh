#!/usr/bin/env bash
# fieldcal-cli bake refuses bad input with a clear message and writes nothing.
# Usage: bad_inputs.sh CLI SOURCE_ROOT WORK
source "$2/tests/cli/lib.sh" "$1" "$2/tests/cli" "$3"
SAMPLE="$2/resources/samples"

expect_ok "fit sample" "$CLI" fit "$SAMPLE/ac/snapshot.csv" -o ac.json
echo "keep me" > kept
echo "keep me" > kept.json
expect_error "no step" "missing --step" "$CLI" bake ac.json --format mha -o kept
expect_error "zero step" "--step must be positive" "$CLI" bake ac.json --format mha --step 0 -o kept
expect_error "negative step" "--step must be positive" "$CLI" bake ac.json --format mha --step -1 -o kept
expect_error "nan step" "--step needs a finite number" "$CLI" bake ac.json --format mha --step nan -o kept
expect_error "text step" "--step needs a finite number" "$CLI" bake ac.json --format mha --step abc -o kept
expect_error "no format" "missing --format" "$CLI" bake ac.json --step 10 -o kept
expect_error "bad format" "--format must be covise, vrjuggler or mha" "$CLI" bake ac.json --format vtk --step 10 -o kept
expect_error "bad units" "--units must be" "$CLI" bake ac.json --format mha --step 10 --units furlong -o kept
expect_error "bad space" "--space must be LPS or RAS" "$CLI" bake ac.json --format mha --step 10 --space XYZ -o kept
expect_error "space without mha" "--space is for --format mha only" "$CLI" bake ac.json --format covise --step 10 --space RAS -o kept
expect_error "negative margin" "--margin must be 0 or more" "$CLI" bake ac.json --format mha --step 10 --margin -1 -o kept
expect_error "margin beyond any tracker's range" "--margin 1e+300 cm is beyond any tracker's range" "$CLI" bake ac.json --format mha --step 10 --margin 1e300 -o kept
expect_error "no output" "missing -o" "$CLI" bake ac.json --format mha --step 10
expect_error "grid too large" "cap of 1000000 grid points" "$CLI" bake ac.json --format mha --step 0.01 -o kept --report kept.json
expect_error "step wider than the box" "wider than the box to bake" "$CLI" bake ac.json --format mha --step 1e300 -o kept
expect_error "vrjuggler step" "the step must be 1 in the table's units" "$CLI" bake ac.json --format vrjuggler --step 2 --units ft -o kept
expect_error "vrjuggler too many points" "at most 15 x 10 x 15 points" "$CLI" bake ac.json --format vrjuggler --step 1 --units in -o kept
# 2011 mm: just under the AC sample's widest side in true space (2011.8 mm), so one axis gets 3
# points and the others 2.
expect_error "covise too few points" "fewer than 3 points per axis" "$CLI" bake ac.json --format covise --step 2011 --units mm -o kept
expect_error "missing calibration" "missing.json" "$CLI" bake missing.json --format mha --step 10 -o kept
printf '{\n "format": "fieldcal-calibration",\n "version": 1,\n "units": \n}\n' > broken.json
expect_error "broken calibration (file:line)" "broken.json:5:1" "$CLI" bake broken.json --format mha --step 10 -o kept
expect_error "unwritable output" "no-such-dir" "$CLI" bake ac.json --format mha --step 10 -o no-such-dir/out.mha
expect_error "unwritable report" "no-such-dir" "$CLI" bake ac.json --format mha --step 10 -o kept --report no-such-dir/r.json
checks=$((checks + 1))
[ "$(cat kept)" = "keep me" ] && [ "$(cat kept.json)" = "keep me" ] || fail "a failed bake left the existing files alone"
checks=$((checks + 1))
ls | grep -q '\.tmp' && fail "a failed bake left a temporary file: $(ls)"
finish
