#!/usr/bin/env python3
"""`fieldcal-cli correct` on hostile streams, through real pipes (docs/RELIABILITY.md):
  - partial lines dribbled byte by byte, slowly: nothing is emitted before a line is
    complete, and each reading comes back once its newline arrives;
  - very long lines: one over the 1 MiB limit is refused (named line), and many long
    lines under it keep memory bounded (peak RSS measured with wait4);
  - the output pipe closed while input still flows: a quiet exit, no signal, no message;
  - bad lines in the middle of a piped stream: --on-error stop writes the rows before it
    and exits 1 naming the line; --on-error skip reports each and writes the rest.
usage: streams.py CLI [MAX_RSS_MIB]"""
import os, select, subprocess, sys, tempfile, time

cli = os.path.abspath(sys.argv[1])
max_rss = float(sys.argv[2]) if len(sys.argv) > 2 else 64.0
work = tempfile.mkdtemp(prefix="fieldcal-streams-")
os.chdir(work)
with open("snap.csv", "w") as f:
    f.write("true_x,true_y,true_z,meas_x,meas_y,meas_z\n")
    for i in range(3):
        for j in range(3):
            for k in range(2):
                f.write("%d,%d,%d,%d,%d,%d\n" % (i * 50, j * 50, k * 50, i * 51, j * 50 + 2, k * 50 - j))
subprocess.run([cli, "fit", "snap.csv", "-o", "cal.json", "--r2", "900"], check=True,
               stdout=subprocess.DEVNULL)
failures = []
def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)

def readable(f, seconds):
    return bool(select.select([f], [], [], seconds)[0])

# 1. Partial lines, dribbled.
p = subprocess.Popen([cli, "correct", "cal.json", "-"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
p.stdin.write(b"x,y,z\n"); p.stdin.flush()
check(readable(p.stdout, 5) and p.stdout.readline() == b"x,y,z\n", "dribble: header echoed at once")
got_early = False
for i in range(3):
    line = b"%d.5,10.25,20\n" % (10 * i)
    for b in line[:-1]:
        p.stdin.write(bytes([b])); p.stdin.flush()
        time.sleep(0.02)
        if readable(p.stdout, 0):
            got_early = True
    p.stdin.write(b"\n"); p.stdin.flush()
    ok = readable(p.stdout, 5)
    out = p.stdout.readline() if ok else b""
    check(ok and out.count(b",") == 2 and out.endswith(b"\n"), "dribble: reading %d back after its newline: %r" % (i, out))
check(not got_early, "dribble: nothing emitted before a line was complete")
p.stdin.close()
check(p.wait(10) == 0, "dribble: exit 0")

# 2a. One line over 1 MiB, written through a pipe: refused, naming the line, bounded.
def run_rss(args, feed, out=subprocess.DEVNULL):
    """Runs args with feed() writing to its stdin; returns (exit code, stderr, peak RSS MiB)."""
    err = tempfile.TemporaryFile()
    q = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=out, stderr=err)
    try:
        feed(q.stdin)
        q.stdin.close()
    except BrokenPipeError:
        pass
    _, status, usage = os.wait4(q.pid, 0)
    q.returncode = os.waitstatus_to_exitcode(status)
    err.seek(0)
    return q.returncode, err.read().decode(errors="replace"), usage.ru_maxrss / 1024.0

def long_line(w):
    w.write(b"x,y,z\n1,2,3\n")
    chunk = b"7" * 65536
    for _ in range(48):  # 3 MiB without a newline
        w.write(chunk)
    w.write(b"\n4,5,6\n")
rc, err, rss = run_rss([cli, "correct", "cal.json", "-"], long_line)
check(rc == 1 and "<stdin>:3:" in err and "longer than" in err, "long line: exit %d, %s" % (rc, err.strip()))
check(rss < max_rss, "long line: peak RSS %.1f MiB < %.0f" % (rss, max_rss))

# 2b. Many long lines under the limit (900 KiB extra column each, 400 lines = 350 MiB):
# corrected, and memory stays bounded (no whole-chunk buffering).
pad = b"p" * (900 * 1024)
def long_lines(w):
    w.write(b"x,y,z,note\n")
    for i in range(400):
        w.write(b"%d,2,3,%s\n" % (i % 90, pad))
counter = subprocess.Popen(["wc", "-l"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
rc, err, rss = run_rss([cli, "correct", "cal.json", "-"], long_lines, out=counter.stdin)
counter.stdin.close()
n = int(counter.stdout.read().split()[0]); counter.wait()
check(rc == 0 and n == 401, "many long lines: exit %d, %d lines out %s" % (rc, n, err.strip()))
check(rss < max_rss, "many long lines: peak RSS %.1f MiB < %.0f" % (rss, max_rss))

# 2c. The same from a file (input always ready, so nothing is flushed for lack of input):
# 200 lines of 900 KiB. Memory once grew with the file here (407 MiB for 176 MiB).
with open("long_lines.csv", "wb") as f:
    f.write(b"x,y,z,note\n")
    for i in range(200):
        f.write(b"%d,2,3,%s\n" % (i % 90, pad))
counter = subprocess.Popen(["wc", "-l"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
rc, err, rss = run_rss([cli, "correct", "cal.json", "long_lines.csv"], lambda w: None, out=counter.stdin)
counter.stdin.close()
n = int(counter.stdout.read().split()[0]); counter.wait()
os.remove("long_lines.csv")
check(rc == 0 and n == 201, "long lines from a file: exit %d, %d lines out %s" % (rc, n, err.strip()))
check(rss < max_rss, "long lines from a file: peak RSS %.1f MiB < %.0f" % (rss, max_rss))

# 3. Output pipe closed while input keeps flowing (a live stream, not a file).
r, w = os.pipe()
p = subprocess.Popen([cli, "correct", "cal.json", "-"], stdin=subprocess.PIPE, stdout=w,
                     stderr=subprocess.PIPE)
os.close(w)
p.stdin.write(b"x,y,z\n1,2,3\n"); p.stdin.flush()
os.read(r, 100)
os.close(r)  # the consumer goes away
broken = False
try:
    for i in range(2000):
        p.stdin.write(b"%d,2,3\n" % (i % 90)); p.stdin.flush()
        if i % 100 == 0:
            time.sleep(0.01)
except BrokenPipeError:
    broken = True
try:
    p.stdin.close()
except BrokenPipeError:
    pass
rc = p.wait(10)
err = p.stderr.read().decode()
check(rc >= 0 and rc < 128 and err == "", "closed output pipe: exit %d (no signal), stderr %r" % (rc, err))
check(broken or rc == 0, "closed output pipe: correct stopped reading or finished")

# 4. Bad lines in the middle of a piped stream.
bad_rows = [b"nan,2,3", b"1e999,2,3", b"1,,3", b"1,2", b"1,2,3,4", b"\"1,2,3", b"abc,2,3"]
def mixed(w):
    w.write(b"x,y,z\n")
    for i, bad in enumerate(bad_rows):
        w.write(b"%d,1,1\n" % i)
        w.write(bad + b"\n")
    w.write(b"99,1,1\n")
out = tempfile.TemporaryFile()
rc, err, _ = run_rss([cli, "correct", "cal.json", "-", "--on-error", "skip"], mixed, out=out)
out.seek(0); lines = out.read().splitlines()
warned = [l for l in err.splitlines() if "line skipped" in l]
check(rc == 0 and len(lines) == 1 + len(bad_rows) + 1, "skip: exit %d, %d lines out" % (rc, len(lines)))
check(len(warned) == len(bad_rows) and all(("<stdin>:%d:" % (3 + 2 * i)) in warned[i] for i in range(len(bad_rows))),
      "skip: one warning per bad line, naming it:\n      " + "\n      ".join(warned))
check(all(l.count(b",") == 2 and b"nan" not in l.lower() and b"inf" not in l.lower() for l in lines[1:]),
      "skip: no garbage in the output")
out = tempfile.TemporaryFile()
rc, err, _ = run_rss([cli, "correct", "cal.json", "-"], mixed, out=out)
out.seek(0); lines = out.read().splitlines()
check(rc == 1 and "<stdin>:3:" in err and len(lines) == 2, "stop: exit %d, %d lines before the error, %s" % (rc, len(lines), err.strip()))

print("%d failure(s)" % len(failures))
sys.exit(1 if failures else 0)
