#!/usr/bin/env bash
# fieldcal-cli fit stopped by SIGINT or SIGTERM while it chooses the model: it exits 130
# or 143 and leaves no file behind (neither the output nor a temporary; an existing output
# stays as it was), also when the signal comes during the write. Its progress line shows
# only on a terminal (forced here by FIELDCAL_PROGRESS=1, to know when the choice has
# begun: the signal is sent then, not after a guessed delay).
source "$(dirname "$0")/lib.sh" "$@"

# 12x12x12 = 1728 nodes: one unit of work (a factorisation) is a good fraction of a second
# and there are about 45 of them, so the choice runs long after its first progress line.
"$CLI" simulate --profile ac --seed 1 --lattice 12x12x12 -o big > /dev/null || fail "simulate"

# interrupt SIGNAL WANT_RC NAME: start the fit, wait for its first progress line, signal.
interrupt() {
  local sig=$1 want=$2 name=$3
  checks=$((checks + 1))
  rm -f err.txt
  FIELDCAL_PROGRESS=1 "$CLI" fit big/snapshot.csv -o "$name.json" > out.txt 2> err.txt &
  local pid=$! waited=0
  until grep -q "choosing" err.txt 2> /dev/null; do
    if ! kill -0 "$pid" 2> /dev/null; then break; fi
    sleep 0.02
    waited=$((waited + 1))
    [ "$waited" -lt 3000 ] || break  # a minute without progress: fail below
  done
  if ! grep -q "choosing" err.txt; then
    kill -KILL "$pid" 2> /dev/null
    fail "$name: no progress line before the fit ended: $(tr '\r' '\n' < err.txt | tail -3)"
    wait "$pid"
    return
  fi
  kill "-$sig" "$pid"
  wait "$pid"
  local rc=$?
  if [ "$rc" -ne "$want" ]; then fail "$name: exit $rc, expected $want"; return; fi
  grep -q "interrupted; $name.json was not written" err.txt || fail "$name: message: $(tr '\r' '\n' < err.txt)"
  echo "ok: $name -> exit $rc"
}

interrupt INT 130 sigint
checks=$((checks + 1))
[ ! -e sigint.json ] || fail "SIGINT left sigint.json"

interrupt TERM 143 sigterm
checks=$((checks + 1))
[ ! -e sigterm.json ] || fail "SIGTERM left sigterm.json"

# An existing output stays as it was.
echo "keep me" > kept.json
interrupt INT 130 kept
checks=$((checks + 1))
[ "$(cat kept.json)" = "keep me" ] || fail "an interrupted fit changed the existing output"

# A signal during the write (raised after the first write to the temporary file, before
# the rename, by the test-only LD_PRELOAD library SHIM, signal_in_write_shim.c): the
# temporary is removed. Under ASan the sanitizer's runtime must stay first in the list of
# libraries, which a preloaded library is not: tell it that is intended.
SHIM=$4
SMALL="$SRC/../../resources/samples/ac/snapshot.csv"
checks=$((checks + 1))
LD_PRELOAD="$SHIM" ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0" \
  "$CLI" fit "$SMALL" -o inwrite.json > /dev/null 2> err.txt
rc=$?
if [ "$rc" -ne 130 ]; then fail "signal in the write: exit $rc, expected 130: $(cat err.txt)"; else echo "ok: signal in the write -> exit 130"; fi
checks=$((checks + 1))
[ ! -e inwrite.json ] || fail "a signal in the write left inwrite.json"

# Nothing else anywhere: no temporary file of any of the runs.
checks=$((checks + 1))
left=$(ls -A | grep -E '\.tmp-' || true)
[ -z "$left" ] || fail "temporary files left behind: $left"

# Redirected, stderr has no progress line (only a terminal gets one).
checks=$((checks + 1))
"$CLI" fit "$SMALL" -o quiet.json > /dev/null 2> err.txt || fail "fit sample"
if grep -q "choosing" err.txt; then fail "progress on a redirected stderr"; else echo "ok: no progress when redirected"; fi
finish
