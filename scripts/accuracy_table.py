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
 "hmq disp linear loocv s=0.1": ["--kernel","hmq","--target","displacement","--poly","linear","--r2","loocv","--smoothing","0.1"],
 "hmq disp linear loocv s=1": ["--kernel","hmq","--target","displacement","--poly","linear","--r2","loocv","--smoothing","1"],
}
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
res = {}
for name, args in configs.items():
    row = []
    for d in sites:
        out = subprocess.run([CLI,"fit",d+"/snapshot.csv","-o",d+"/cal.json","--json"]+[a.replace("TRACKS", d+"/tracks.csv") for a in args],capture_output=True,text=True)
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
