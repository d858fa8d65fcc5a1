#!/usr/bin/env bash
# `correct` streams: a reading written to its stdin comes out at once, before the input
# ends; a closed output pipe ends it quietly; --on-error skip reports and drops bad lines.
source "$(dirname "$0")/lib.sh" "$@"

H="true_x,true_y,true_z,meas_x,meas_y,meas_z"
{ echo "$H"; for i in 0 1 2; do for j in 0 1 2; do for k in 0 1; do
  echo "$((i*50)),$((j*50)),$((k*50)),$((i*50+i)),$((j*50+2)),$((k*50-j))"; done; done; done; } > snap.csv
"$CLI" fit snap.csv -o cal.json --r2 900 > /dev/null || { echo "fit failed"; exit 1; }

checks=$((checks + 1))
python3 - "$CLI" <<'PY' || fail "streaming: output did not appear before end of input"
import subprocess, sys, select, time
p = subprocess.Popen([sys.argv[1], "correct", "cal.json"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
def line_within(seconds):
    r, _, _ = select.select([p.stdout], [], [], seconds)
    return p.stdout.readline().decode() if r else None
p.stdin.write(b"x,y,z\n"); p.stdin.flush()
assert line_within(5) == "x,y,z\n"
for i in range(3):
    t0 = time.time()
    p.stdin.write(b"%d,10,20\n" % (i * 10)); p.stdin.flush()
    out = line_within(5)
    assert out and out.count(",") == 2, out
    print("reading %d came back in %.1f ms: %s" % (i, 1000 * (time.time() - t0), out.strip()))
p.stdin.close()
assert p.wait(5) == 0
PY

# A closed output pipe: exit quietly (no crash, no error spam).
checks=$((checks + 1))
python3 -c '
print("x,y,z")
for i in range(200000): print("%d,10,20" % (i % 100))' > big.csv
err=$("$CLI" correct cal.json big.csv 2>&1 >/dev/null | head -1)
"$CLI" correct cal.json big.csv 2>err.txt | head -3 > /dev/null
rc=${PIPESTATUS[0]}
if [ "$rc" -ge 128 ]; then fail "closed pipe: killed by signal $((rc-128))"; fi
[ -s err.txt ] && fail "closed pipe: printed $(cat err.txt)"

# --on-error skip: bad lines reported with their line number, the rest corrected.
printf 'x,y,z\n1,2,3\nbad,2,3\n4,5,6\n' > mixed.csv
checks=$((checks + 1))
out=$("$CLI" correct cal.json mixed.csv --on-error skip 2>err.txt)
[ "$(echo "$out" | wc -l)" -eq 3 ] || fail "skip: expected header + 2 rows, got: $out"
grep -q "mixed.csv:3:1" err.txt || fail "skip: warning names the line: $(cat err.txt)"
# --on-error stop (default): rows before the bad line were already streamed; exit 1.
checks=$((checks + 1))
out=$("$CLI" correct cal.json mixed.csv 2>err.txt); rc=$?
[ $rc -eq 1 ] || fail "stop: exit $rc"
[ "$(echo "$out" | wc -l)" -eq 2 ] || fail "stop: expected header + 1 row before the error"
# A very long line is refused, bounded.
checks=$((checks + 1))
{ echo "x,y,z"; head -c 3000000 /dev/zero | tr '\0' '1'; echo; } > long.csv
"$CLI" correct cal.json long.csv > /dev/null 2>err.txt; rc=$?
[ $rc -eq 1 ] && grep -q "longer than" err.txt || fail "long line: exit $rc $(cat err.txt)"
finish
