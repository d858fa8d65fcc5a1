"""Straight-line accuracy of several fit configurations on simulated rooms (docs/ACCURACY.md).

usage: python3 scripts/accuracy_table.py [path/to/fieldcal-cli] [workdir]
Simulates AC and DC sites with seeds 1-6, fits each configuration, evaluates on the
site's held-out tracks (the 2nd, 4th, ... track of its file: the ones that
`fit --tracks` does not use to choose) and prints the largest corrected deviation (cm)
per site and the mean.
"""
import json, os, subprocess, sys, tempfile
CLI = sys.argv[1] if len(sys.argv) > 1 else "build/app/cli/fieldcal-cli"
WORK = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="fieldcal-accuracy-")
configs = {
 "auto (default)": [],
 "auto + tracks (paper's proposal)": ["--tracks", "TRACKS"],
 "paper (hmq,pos,none,R2=100)": ["--kernel","hmq","--target","position","--poly","none","--r2","100"],
 "hmq pos none loocv": ["--kernel","hmq","--target","position","--poly","none","--r2","loocv"],
 "hmq disp none loocv": ["--kernel","hmq","--target","displacement","--poly","none","--r2","loocv"],
 "hmq disp const loocv": ["--kernel","hmq","--target","displacement","--poly","constant","--r2","loocv"],
 "hmq disp linear loocv": ["--kernel","hmq","--target","displacement","--poly","linear","--r2","loocv"],
 "rmq disp linear loocv": ["--kernel","rmq","--target","displacement","--poly","linear","--r2","loocv"],
 "r disp linear": ["--kernel","r","--target","displacement","--poly","linear"],
 "r3 disp linear": ["--kernel","r3","--target","displacement","--poly","linear"],
 "r3 disp linear, lambda=1 h^3": ["--kernel","r3","--target","displacement","--poly","linear","--smoothing","H3*1"],
 "r3 disp linear, lambda=3 h^3": ["--kernel","r3","--target","displacement","--poly","linear","--smoothing","H3*3"],
 "r3 disp linear, lambda=10 h^3": ["--kernel","r3","--target","displacement","--poly","linear","--smoothing","H3*10"],
 "r3 disp linear, lambda=30 h^3": ["--kernel","r3","--target","displacement","--poly","linear","--smoothing","H3*30"],
 "r disp linear, lambda=1 h": ["--kernel","r","--target","displacement","--poly","linear","--smoothing","H1*1"],
 "r disp linear, lambda=3 h": ["--kernel","r","--target","displacement","--poly","linear","--smoothing","H1*3"],
}
# Smoothing is given relative to the kernel at the node spacing h (lambda = s * phi(h)),
# as `auto` does, so that it means the same in every room and unit: "H3*s" and "H1*s".
def resolve(arg, h):
    if arg.startswith("H3*"): return repr(float(arg[3:]) * h**3)
    if arg.startswith("H1*"): return repr(float(arg[3:]) * h)
    return arg
sites = []
for prof in ["ac","dc"]:
    for seed in [1,2,3,4,5,6]:
        d = os.path.join(WORK, f"{prof}{seed}")
        if not os.path.exists(d+"/snapshot.csv"):
            subprocess.run([CLI,"simulate","--profile",prof,"--seed",str(seed),"-o",d],check=True,capture_output=True)
        # Held-out tracks: the 2nd, 4th, ... track of the file (the ones `fit --tracks`
        # does not use to choose), so every configuration is judged on the same lines.
        lines = [l for l in open(d + "/tracks.csv") if not l.startswith("#")]
        order = []
        for l in lines[1:]:
            name = l.split(",", 1)[0]
            if name not in order: order.append(name)
        held = set(order[1::2])
        with open(d + "/heldout.csv", "w") as f:
            f.write(lines[0])
            f.writelines(l for l in lines[1:] if l.split(",", 1)[0] in held)
        sites.append(d)
spacing = {}
for d in sites:
    out = subprocess.run([CLI,"fit",d+"/snapshot.csv","-o",d+"/cal.json","--json","--kernel","r3"],capture_output=True,text=True,check=True)
    spacing[d] = json.loads(out.stdout)["mean_node_spacing"]
res = {}
for name, args in configs.items():
    row = []
    for d in sites:
        out = subprocess.run([CLI,"fit",d+"/snapshot.csv","-o",d+"/cal.json","--json"]+[resolve(a.replace("TRACKS", d+"/tracks.csv"), spacing[d]) for a in args],capture_output=True,text=True)
        if out.returncode: row.append((float('nan'),float('nan'),float('nan'))); continue
        fit = json.loads(out.stdout)
        ev = json.loads(subprocess.run([CLI,"evaluate",d+"/cal.json",d+"/heldout.csv","--json"],capture_output=True,text=True,check=True).stdout)
        row.append((ev["overall"]["after"]["max"], ev["overall"]["after"]["rms"], fit["loocv_rms"]))
    res[name]=row
print("%-30s "%"config" + " ".join("%9s"%os.path.basename(d) for d in sites) + "   mean")
for name,row in res.items():
    print("%-30s "%name + " ".join("%9.2f"%r[0] for r in row) + "  %6.2f"%(sum(r[0] for r in row)/len(row)))
print("LOOCV rms:")
for name,row in res.items():
    print("%-30s "%name + " ".join("%9.2f"%r[2] for r in row))
