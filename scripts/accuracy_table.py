"""Straight-line accuracy of several fit configurations on simulated rooms (docs/ACCURACY.md,
the second judge beside scripts/heldout_accuracy.py's held-out nodes).

usage: python3 scripts/accuracy_table.py [path/to/fieldcal-cli] [workdir] [FIRST-LAST]
Simulates AC and DC sites with seeds FIRST..LAST (default 1-6), in the documented cave and
in as many rearranged rooms (24 sites for six seeds), fits each configuration, and prints Markdown tables per site and their
means: the largest corrected deviation on the site's held-out tracks (the 2nd, 4th, ...
track of its file: the ones that `fit --tracks` does not use to choose), the RMS and
largest 3D error on a dense check grid of single readings inside the tracks' span, and
the leave-one-out RMS at the nodes.
"""
import csv, json, math, os, subprocess, sys, tempfile
CLI = sys.argv[1] if len(sys.argv) > 1 else "build/app/cli/fieldcal-cli"
WORK = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="fieldcal-accuracy-")
FIRST, LAST = map(int, (sys.argv[3] if len(sys.argv) > 3 else "1-6").split("-"))
configs = {
 "default": [],
 "default, 1se rule": ["--selection-rule", "1se"],
 "auto + tracks (paper's proposal)": ["--tracks", "TRACKS"],
 "paper (hmq,pos,none,R2=100)": ["--kernel","hmq","--target","position","--poly","none","--r2","100"],
 "hmq pos none (R2 tuned)": ["--kernel","hmq","--target","position","--poly","none"],
 "hmq disp linear (R2 tuned)": ["--kernel","hmq","--target","displacement","--poly","linear"],
 "r disp linear (lambda tuned)": ["--kernel","r","--target","displacement","--poly","linear"],
 "r3 disp linear (lambda tuned)": ["--kernel","r3","--target","displacement","--poly","linear"],
 "r3 disp linear, lambda=0": ["--kernel","r3","--target","displacement","--poly","linear","--smoothing","0"],
 "r3 disp linear, lambda=10 h^3 (the earlier default's usual choice)": ["--kernel","r3","--target","displacement","--poly","linear","--smoothing","H3*10"],
}
# Smoothing is given relative to the kernel at the node spacing h (lambda = s * phi(h)),
# as `auto` does, so that it means the same in every room and unit: "H3*s" and "H1*s".
def resolve(arg, h):
    if arg.startswith("H3*"): return repr(float(arg[3:]) * h**3)
    if arg.startswith("H1*"): return repr(float(arg[3:]) * h)
    return arg
sites = []
# Two profiles x the seeds in the documented cave (room 0: the seed varies only noise and
# placement) and in six rearranged rooms (room = seed: the metal moved and resized).
for room in [0, 1]:
    for prof in ["ac", "dc"]:
        for seed in range(FIRST, LAST + 1):
            arrangement = seed * room
            name = f"{prof}{seed}" + (f"r{arrangement}" if arrangement else "")
            d = os.path.join(WORK, name)
            if not os.path.exists(d + "/snapshot.csv"):
                subprocess.run([CLI, "simulate", "--profile", prof, "--seed", str(seed), "--room",
                                str(arrangement), "-o", d], check=True, capture_output=True)
            # A dense check grid in the same room: single readings (like tracks) with exact
            # truth at a 10x10x6 lattice; its points strictly inside the tracks' span
            # (25..215 cm on every axis) are a second, denser judge than the 9 lines.
            if not os.path.exists(d + "/check.csv"):
                subprocess.run([CLI, "simulate", "--profile", prof, "--seed", str(100 + seed), "--room",
                                str(arrangement), "--lattice", "10x10x6", "--samples", "1",
                                "--placement-sd", "0", "--tracks", "0", "-o", d + "/check"],
                               check=True, capture_output=True)
                rows = list(csv.DictReader(l for l in open(d + "/check/snapshot.csv") if not l.startswith("#")))
                with open(d + "/check.csv", "w") as f:
                    f.write("x,y,z,true_x,true_y,true_z\n")
                    for r in rows:
                        t = [float(r["true_" + c]) for c in "xyz"]
                        if all(25 <= v <= 215 for v in t):
                            f.write("%s,%s,%s,%r,%r,%r\n" % (r["meas_x"], r["meas_y"], r["meas_z"], *t))
            # Held-out tracks: the 2nd, 4th, ... track of the file (the ones `fit --tracks`
            # does not use to choose), so every configuration is judged on the same lines.
            lines = [l for l in open(d + "/tracks.csv") if not l.startswith("#")]
            order = []
            for l in lines[1:]:
                n = l.split(",", 1)[0]
                if n not in order: order.append(n)
            held = set(order[1::2])
            with open(d + "/heldout.csv", "w") as f:
                f.write(lines[0])
                f.writelines(l for l in lines[1:] if l.split(",", 1)[0] in held)
            # The other half (the tracks `fit --tracks` chooses on), to show how much the
            # verdict depends on which lines judge.
            with open(d + "/choosing.csv", "w") as f:
                f.write(lines[0])
                f.writelines(l for l in lines[1:] if l.split(",", 1)[0] not in held)
            # The same snapshot without its lattice indices: auto then scores by the
            # leave-one-out error instead of leaving out lattice planes.
            with open(d + "/snapshot.csv") as src, open(d + "/snapshot_noijk.csv", "w") as f:
                for l in src:
                    f.write(l if l.startswith("#") else l.split(",", 3)[3])
            sites.append(d)

def check_grid_errors(cal, d):
    out = subprocess.run([CLI, "correct", cal, d + "/check.csv"], capture_output=True, text=True, check=True)
    errs = []
    for r in csv.DictReader(out.stdout.splitlines()):
        errs.append(math.sqrt(sum((float(r[c]) - float(r["true_" + c])) ** 2 for c in "xyz")))
    return max(errs), math.sqrt(sum(e * e for e in errs) / len(errs))

spacing = {}
for d in sites:
    out = subprocess.run([CLI, "fit", d + "/snapshot.csv", "-o", d + "/cal.json", "--json", "--kernel", "r3"],
                         capture_output=True, text=True, check=True)
    spacing[d] = json.loads(out.stdout)["mean_node_spacing"]
res = {}
for name, args in configs.items():
    row = []
    for d in sites:
        cal = d + "/cal.json"
        snapshot = d + ("/snapshot_noijk.csv" if "NOIJK" in args else "/snapshot.csv")
        out = subprocess.run([CLI, "fit", snapshot, "-o", cal, "--json"] +
                             [resolve(a.replace("TRACKS", d + "/tracks.csv"), spacing[d]) for a in args if a != "NOIJK"],
                             capture_output=True, text=True)
        if out.returncode:
            row.append(dict(track=float("nan"), choosing=float("nan"), loocv=float("nan"),
                            grid_max=float("nan"), grid_rms=float("nan")))
            continue
        fit = json.loads(out.stdout)
        ev = json.loads(subprocess.run([CLI, "evaluate", cal, d + "/heldout.csv", "--json"],
                                       capture_output=True, text=True, check=True).stdout)
        ev_choose = json.loads(subprocess.run([CLI, "evaluate", cal, d + "/choosing.csv", "--json"],
                                              capture_output=True, text=True, check=True).stdout)
        gmax, grms = check_grid_errors(cal, d)
        row.append(dict(track=ev["overall"]["after"]["max"], choosing=ev_choose["overall"]["after"]["max"],
                        loocv=fit["loocv_rms"] if fit["loocv_rms"] is not None else float("nan"),
                        grid_max=gmax, grid_rms=grms))
    res[name] = row

def table(key, title):
    print("\n" + title)
    print("| configuration | " + " | ".join(os.path.basename(d) for d in sites) + " | mean |")
    print("|---|" + "---|" * (len(sites) + 1))
    for name, row in res.items():
        vals = [r[key] for r in row]
        print("| %s | " % name + " | ".join("%.2f" % v for v in vals) + " | **%.2f** |" % (sum(vals) / len(vals)))

table("track", "Largest deviation on the held-out tracks (cm):")
table("grid_rms", "RMS 3D error on the check grid inside the tracks' span (cm):")
table("grid_max", "Largest 3D error on the check grid (cm):")
table("loocv", "Leave-one-out RMS error at the nodes (cm):")
table("choosing", "Largest deviation on the other tracks, the 1st, 3rd, ... (cm; `auto + tracks` chose on them):")
