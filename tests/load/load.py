#!/usr/bin/env python3
"""Under load: N readings through `fieldcal-cli correct` (generated on the fly into its
stdin, its stdout counted and checked by a second process) and through the C API, with
peak RSS measured (wait4 rusage for the CLI; getrusage inside the C API run).
usage: load.py CLI TOOLS N [MAX_RSS_MIB]"""
import os, subprocess, sys, tempfile, time

cli, tools, n = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), int(sys.argv[3])
max_rss_mib = float(sys.argv[4]) if len(sys.argv) > 4 else 64.0
work = tempfile.mkdtemp(prefix="fieldcal-load-")
snap = os.path.join(work, "snap.csv")
with open(snap, "w") as f:
    f.write("true_x,true_y,true_z,meas_x,meas_y,meas_z\n")
    for i in range(5):
        for j in range(5):
            for k in range(4):
                x, y, z = 50 * i, 50 * j, 60 * k
                f.write("%d,%d,%d,%.3f,%.3f,%.3f\n" % (x, y, z, x + 0.01 * y, y + 1.5, z - 0.02 * x))
cal = os.path.join(work, "cal.json")
subprocess.run([cli, "fit", snap, "-o", cal], check=True, stdout=subprocess.DEVNULL)

t0 = time.time()
gen = subprocess.Popen([tools, "gen", str(n)], stdout=subprocess.PIPE)
cor = subprocess.Popen([cli, "correct", cal, "-"], stdin=gen.stdout, stdout=subprocess.PIPE)
gen.stdout.close()
chk = subprocess.Popen([tools, "check", str(n)], stdin=cor.stdout)
cor.stdout.close()
_, status, usage = os.wait4(cor.pid, 0)
cor.returncode = os.waitstatus_to_exitcode(status)
gen.wait(); chk.wait()
elapsed = time.time() - t0
rss_mib = usage.ru_maxrss / 1024.0
print("cli: %d readings in %.1f s (%.0f ns/reading end to end), correct's peak RSS %.1f MiB"
      % (n, elapsed, 1e9 * elapsed / max(n, 1), rss_mib))
ok = True
for name, p in (("generator", gen), ("correct", cor), ("checker", chk)):
    if p.returncode != 0:
        print("FAIL: %s exited %d" % (name, p.returncode)); ok = False
if rss_mib > max_rss_mib:
    print("FAIL: correct's peak RSS %.1f MiB > %.0f MiB" % (rss_mib, max_rss_mib)); ok = False

t0 = time.time()
capi = subprocess.run([tools, "capi", cal, str(n)])
print("capi: %.1f s" % (time.time() - t0))
if capi.returncode != 0:
    print("FAIL: C API run exited %d" % capi.returncode); ok = False
sys.exit(0 if ok else 1)
