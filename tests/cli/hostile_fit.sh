#!/usr/bin/env bash
# Fits under a memory limit and fits that cannot work (issue 16 items 5 and 11):
# - under `ulimit -v` OpenBLAS retried a failed allocation for ever (100 % CPU for more
#   than 10 minutes at 144 or 500 nodes); with a finite address-space limit the fit now
#   uses Eigen, finishes, and a fit that does not fit in the limit fails with the memory
#   it needed;
# - every fit error names the snapshot (coplanar without --poly plane, too few nodes, a
#   singular system, out of memory);
# - a snapshot with more nodes than a calibration file holds is refused before any work.
# `timeout` is a hang guard only (a hang is the failure being tested), not a time limit.
source "$(dirname "$0")/lib.sh" "$@"

"$CLI" simulate --profile ac --seed 1 --lattice 10x10x5 -o sim500 >/dev/null || fail "simulate 500"
"$CLI" simulate --profile ac --seed 1 -o sim144 >/dev/null || fail "simulate 144"

if sanitized; then
  echo "skipped: the ulimit -v runs (a sanitizer build reserves terabytes of address space)"
else
# 1. Under a memory limit the fit finishes (it hung inside OpenBLAS before).
for snap in sim144 sim500; do
  checks=$((checks + 1))
  out=$( (ulimit -v 200000; timeout 120 "$CLI" fit $snap/snapshot.csv -o $snap.json --r2 2000) 2>&1)
  rc=$?
  if [ $rc -eq 124 ]; then fail "fit $snap under ulimit -v 200000: still running after 120 s (hang)"
  elif [ $rc -ne 0 ]; then fail "fit $snap under ulimit -v 200000: exit $rc: $out"
  else echo "ok: fit $snap under ulimit -v 200000 finished"; fi
done
# The same calibration as without the limit (Eigen and LAPACK agree to rounding).
expect_ok "fit 500 without a limit" "$CLI" fit sim500/snapshot.csv -o free.json --r2 2000
python3 - sim500.json free.json <<'PY' || fail "limited and unlimited fits differ"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
worst = max(abs(x - y) for ra, rb in zip(a["coefficients"], b["coefficients"]) for x, y in zip(ra, rb))
scale = max(abs(x) for r in b["coefficients"] for x in r)
assert worst <= 1e-8 * scale, (worst, scale)
print("ok: limited fit = unlimited fit (max coefficient difference %.1e of %.1e)" % (worst, scale))
PY
checks=$((checks + 1))

# 2. A fit larger than the limit: a clear error naming the file and the memory it needs.
# 5000 nodes: the system alone (5004^2 doubles, 191 MiB) does not fit in 195 MiB, on the
# LAPACK build's Eigen fallback and in the Eigen-only build alike.
"$CLI" simulate --profile ac --seed 1 --lattice 50x50x2 -o sim5000 >/dev/null || fail "simulate 5000"
checks=$((checks + 1))
err=$( (ulimit -v 200000; timeout 300 "$CLI" fit sim5000/snapshot.csv -o big.json --r2 2000) 2>&1 >/dev/null)
rc=$?
if [ $rc -eq 124 ]; then fail "fit 5000 nodes under ulimit -v 200000: hang"
elif [ $rc -eq 0 ]; then fail "fit 5000 nodes under ulimit -v 200000 succeeded (expected out of memory)"
elif [ $rc -ge 128 ]; then fail "fit 5000 nodes under ulimit -v 200000: killed by signal $((rc - 128)): $err"
elif [[ "$err" != *"sim5000/snapshot.csv: out of memory fitting 5000 nodes"*"MiB"* ]]; then
  fail "fit 5000 nodes: message does not name the file and the memory: $err"
else echo "ok: out of memory -> $err"; fi
[ -e big.json ] && fail "big.json written by a failed fit"
fi

# 3. Fit errors name the snapshot.
{
  echo "true_x,true_y,true_z,meas_x,meas_y,meas_z"
  for i in 0 1 2 3; do for j in 0 1 2 3; do echo "$((i*10)),$((j*10)),0,$((i*10+1)),$((j*10)),0.5"; done; done
} > coplanar.csv
expect_error "coplanar nodes name the file" "coplanar.csv: " "$CLI" fit coplanar.csv -o x.json --poly linear
{
  echo "true_x,true_y,true_z,meas_x,meas_y,meas_z"
  echo "0,0,0,0,0,0"; echo "10,0,0,10,0,0"; echo "0,10,0,0,10,0"
} > few.csv
expect_error "too few nodes name the file" "few.csv: too few nodes" "$CLI" fit few.csv -o x.json --kernel hmq --r2 100
{
  echo "true_x,true_y,true_z,meas_x,meas_y,meas_z"
  for i in 0 1 2; do for j in 0 1 2; do for k in 0 1 2; do
    echo "$((i*10)),$((j*10)),$((k*10)),$((i*10)),$((j*10)),$((k*10))"
  done; done; done
  echo "0,0,0,1e-6,0,0"  # a second node 1e-6 from the first: a singular system
} > near.csv
expect_error "near-singular nodes name the file" "near.csv: the interpolation system is singular" "$CLI" fit near.csv -o x.json --kernel hmq --r2 100
[ -e x.json ] && fail "x.json written by a failed fit"

# 4. More nodes than a calibration holds: refused at once, with the memory it would need.
python3 - <<'PY'
n = 150  # 150 x 150 x 1 = 22 500 nodes > 20 000
with open("huge.csv", "w") as f:
    f.write("true_x,true_y,true_z,meas_x,meas_y,meas_z\n")
    for i in range(n):
        for j in range(n):
            f.write("%d,%d,%d,%d.5,%d,%d\n" % (i, j, (i * j) % 7, i, j, (i * j) % 7))
PY
checks=$((checks + 1))
err=$(timeout 60 "$CLI" fit huge.csv -o huge.json 2>&1 >/dev/null)
rc=$?
if [ $rc -eq 124 ]; then fail "22 500 nodes: not refused within 60 s"
elif [[ $rc -ne 1 || "$err" != *"huge.csv: 22500 nodes: a calibration file holds at most 20000"*"GiB"* ]]; then
  fail "22 500 nodes: exit $rc, message: $err"
else echo "ok: node cap -> $err"; fi
[ -e huge.json ] && fail "huge.json written"

finish
