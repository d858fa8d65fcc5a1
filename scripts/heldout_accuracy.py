"""K-fold held-out accuracy of fit configurations, through the real `fieldcal-cli`.

usage: /usr/bin/python3 scripts/heldout_accuracy.py [--cli PATH] [--work DIR] [--cases LIST]
           [--configs LIST.json] [--seeds FIRST-LAST] [--outside-threshold-h X] [--json OUT.json]

(Debian's /usr/bin/python3: the standard library plus numpy and scipy.)

Cases: the measured snapshots in resources/samples/measured/ (fob-desk-left,
anser-duplo-standard, fob-freezer-right) and simulated sites, `fieldcal-cli simulate
--profile P --seed S --room R` for P in ac, dc and S in --seeds (default 1-3), in the
documented cave (room 0: ac1, ...) and in a rearranged room (room = seed: ac1r1, ...).
Simulated sites are cached in WORK/sites/NAME and reused on later runs with the same --work
(so that several binaries are compared on identical sites; delete the folder to renew them).
--cases takes a comma-separated list of case names (any acS, acSrR, dcS, dcSrR is
simulated on demand) or NAME=PATH/snapshot.csv for another snapshot.

Folds: the nodes of a case are shuffled with random.Random(20261216 + crc32(name)) and
node at shuffled position p goes to fold p % 5. For each fold the configuration is fitted on
the other folds' rows (train.csv: the snapshot's comment lines, its header and those rows,
all columns, verbatim) and judged at the fold's nodes (test.csv: x,y,z = the measured
point as written in the snapshot, and the true point). Held-out nodes are never fitted.

Configurations (table rows), replaced by --configs FILE.json, an ordered object
{"name": ["fit", "args", ...] | "none" | "scipy-tps" | "scipy-linear"
          | {"cli": "/other/fieldcal-cli", "args": [...]}, ...}:
  none           no correction, the error is |meas - true|
  [args]         `CLI fit train.csv -o cal.json ARGS`, `CLI correct cal.json test.csv --quality`
  scipy-tps      scipy.interpolate.RBFInterpolator(P, Q - P, kernel="thin_plate_spline",
                 degree=1) on the training nodes (P measured, Q true); prediction P + f(P)
  scipy-linear   the same with kernel="linear" (polyharmonic r)
An argument "cm2:V" is replaced by V cm^2 in the case's units (from its "# units:" comment:
mm, cm, m, in, ft) and "cm:V" by V cm: the paper's R^2 = 100 cm^2 is written "cm2:100".
A configuration that fails in any fold of a case (fit or correct exits non-zero, SciPy
raises) is reported as failed for that case, with the reason.

Inside / outside: a held-out node is "outside" when the `outside` column (its distance
beyond the convex hull of the training nodes' measured points) of `correct --quality` is
> X h (X = --outside-threshold-h, default 0; with 0 a tolerance of 1e-9 h absorbs rounding),
h the case's mean node spacing (`mean_node_spacing` of `fit --json` on the full snapshot with
the first CLI configuration that fits it, else the mean nearest-neighbour distance of the
measured points). The distance is taken, per fold, from the first CLI configuration (in
order) whose correction succeeded with --quality, and is used for every configuration.

Output (stdout, Markdown): one table per case (mean, p95, max over the held-out nodes, and
the mean and max inside and outside the hull) and a summary over cases. --json writes the
raw numbers: per case and configuration the per-node errors (in node order), the folds,
the outside distances and flags, and failures. Progress goes to stderr.
"""
import argparse, csv, json, math, os, random, re, shutil, subprocess, sys, tempfile, time, zlib

import numpy as np
from scipy.interpolate import RBFInterpolator
from scipy.spatial import cKDTree

K = 5
FOLD_SEED = 20261216
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MEASURED = {
    "fob-desk-left": "resources/samples/measured/fob-desk-left/snapshot.csv",
    "anser-duplo-standard": "resources/samples/measured/anser-duplo-standard/snapshot.csv",
    "fob-freezer-right": "resources/samples/measured/fob-freezer-right/snapshot.csv",
}
SHORT = {"fob-desk-left": "desk-left", "anser-duplo-standard": "duplo", "fob-freezer-right": "freezer"}
CM_PER_UNIT = {"mm": 0.1, "cm": 1.0, "m": 100.0, "in": 2.54, "inch": 2.54, "ft": 30.48}
# The rows of docs/ACCURACY.md: no correction, the paper, SciPy's two usual choices, each
# candidate of the recommended fit fixed (its own parameter still tuned as auto tunes it),
# and the default with both selection rules.
DEFAULT_CONFIGS = [
    ("no correction", "none"),
    ("paper (hmq, position, no tail, R2=100 cm2)",
     ["--kernel", "hmq", "--target", "position", "--poly", "none", "--r2", "cm2:100"]),
    ("SciPy thin-plate spline + linear tail", "scipy-tps"),
    ("SciPy polyharmonic r + linear tail", "scipy-linear"),
    ("rigid", ["--model", "rigid"]),
    ("affine", ["--model", "affine"]),
    ("hmq/position/none (paper's model, R2 tuned)", ["--kernel", "hmq", "--target", "position", "--poly", "none"]),
    ("hmq/displacement/linear (R2 tuned)", ["--kernel", "hmq", "--target", "displacement", "--poly", "linear"]),
    ("hmq/displacement/plane (R2 tuned)", ["--kernel", "hmq", "--target", "displacement", "--poly", "plane"]),
    ("r/displacement/linear (lambda tuned)", ["--kernel", "r", "--target", "displacement", "--poly", "linear"]),
    ("r/displacement/plane (lambda tuned)", ["--kernel", "r", "--target", "displacement", "--poly", "plane"]),
    ("r3/displacement/linear (lambda tuned)", ["--kernel", "r3", "--target", "displacement", "--poly", "linear"]),
    ("r3/displacement/plane (lambda tuned)", ["--kernel", "r3", "--target", "displacement", "--poly", "plane"]),
    ("default, --selection-rule 1se", ["--selection-rule", "1se"]),
    ("default (fit with no options)", []),
]
SIM_RE = re.compile(r"^(ac|dc)(\d+)(?:r(\d+))?$")
REQUIRED = ["true_x", "true_y", "true_z", "meas_x", "meas_y", "meas_z"]


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def die(msg):
    log("heldout_accuracy: error: " + msg)
    sys.exit(2)


# ---------------------------------------------------------------- configurations
def parse_config(name, spec, default_cli):
    if spec in ("none", "scipy-tps", "scipy-linear"):
        return dict(name=name, kind=spec, cli=None, args=[])
    if isinstance(spec, list) and all(isinstance(a, str) for a in spec):
        return dict(name=name, kind="cli", cli=default_cli, args=list(spec))
    if isinstance(spec, dict) and isinstance(spec.get("args", []), list):
        cli = spec.get("cli", default_cli)
        if not isinstance(cli, str):
            die("configuration %r: \"cli\" must be a path" % name)
        return dict(name=name, kind="cli", cli=resolve_cli(cli), args=[str(a) for a in spec.get("args", [])])
    die("configuration %r: expected a list of arguments, \"none\", \"scipy-tps\", \"scipy-linear\" "
        "or {\"cli\": PATH, \"args\": [...]}" % name)


def resolve_cli(path):
    for p in (path, os.path.join(REPO, path)):
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return os.path.abspath(p)
    die("no executable fieldcal-cli at %s" % path)


def resolve_args(args, cm_per_unit):
    out = []
    for a in args:
        m = re.match(r"^cm(2?):(.+)$", a)
        if m:
            v = float(m.group(2)) / (cm_per_unit ** (2 if m.group(1) else 1))
            a = "%.12g" % v
        out.append(a)
    return out


# ---------------------------------------------------------------- cases
def read_snapshot(path):
    comments, data = [], []
    with open(path, newline="") as f:
        for line in f:
            if line.startswith("#"):
                comments.append(line.rstrip("\r\n"))
            elif line.strip():
                data.append(line)
    rows = list(csv.reader(data))
    if not rows:
        die("%s: no header" % path)
    header = [h.strip() for h in rows[0]]
    rows = rows[1:]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        die("%s: missing columns %s" % (path, ",".join(missing)))
    for n, r in enumerate(rows):
        if len(r) != len(header):
            die("%s: data row %d has %d fields, the header %d" % (path, n + 1, len(r), len(header)))
    units = "cm"
    for c in comments:
        m = re.match(r"^#\s*units\s*:\s*(\S+)", c, re.I)
        if m:
            units = m.group(1).lower()
    if units not in CM_PER_UNIT:
        die("%s: unknown units %r" % (path, units))
    col = {h: i for i, h in enumerate(header)}
    meas_s = [[r[col["meas_" + a]].strip() for a in "xyz"] for r in rows]
    true_s = [[r[col["true_" + a]].strip() for a in "xyz"] for r in rows]
    return dict(comments=comments, header=header, rows=rows, units=units,
                meas_s=meas_s, true_s=true_s,
                P=np.array(meas_s, dtype=float), Q=np.array(true_s, dtype=float))


def simulate(cli, work, name):
    m = SIM_RE.match(name)
    prof, seed, room = m.group(1), int(m.group(2)), int(m.group(3) or 0)
    d = os.path.join(work, "sites", name)
    snap = os.path.join(d, "snapshot.csv")
    if os.path.exists(snap):
        log("[%s] reusing the cached site %s" % (name, snap))
        return snap
    tmp = d + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    log("[%s] simulate --profile %s --seed %d --room %d" % (name, prof, seed, room))
    r = subprocess.run([cli, "simulate", "--profile", prof, "--seed", str(seed), "--room", str(room),
                        "-o", tmp], capture_output=True, text=True)
    if r.returncode or not os.path.exists(os.path.join(tmp, "snapshot.csv")):
        die("simulate %s failed: %s" % (name, last_line(r.stderr)))
    shutil.rmtree(d, ignore_errors=True)
    os.rename(tmp, d)
    return snap


def case_list(spec, seeds, cli, work):
    if spec:
        items = [s.strip() for s in spec.split(",") if s.strip()]
    else:
        items = list(MEASURED)
        for room in (0, 1):
            for prof in ("ac", "dc"):
                for s in seeds:
                    items.append("%s%d" % (prof, s) + ("r%d" % s if room else ""))
    cases = []
    for it in items:
        if "=" in it:
            name, path = it.split("=", 1)
        elif it in MEASURED:
            name, path = it, os.path.join(REPO, MEASURED[it])
        elif SIM_RE.match(it):
            name, path = it, simulate(cli, work, it)
        elif os.path.isfile(it):
            name, path = os.path.basename(os.path.dirname(os.path.abspath(it))) or it, it
        else:
            die("unknown case %r (a measured name, acS[rR], dcS[rR], NAME=PATH or a snapshot path)" % it)
        if not os.path.isfile(path):
            die("case %s: no file %s" % (name, path))
        c = read_snapshot(path)
        c.update(name=name, path=os.path.abspath(path), short=SHORT.get(name, name))
        n = len(c["rows"])
        if n < K:
            die("case %s: %d nodes, fewer than %d folds" % (name, n, K))
        order = list(range(n))
        random.Random(FOLD_SEED + zlib.crc32(name.encode())).shuffle(order)
        fold = [0] * n
        for pos, node in enumerate(order):
            fold[node] = pos % K
        c["fold"] = fold
        cases.append(c)
    return cases


# ---------------------------------------------------------------- running
def last_line(text):
    """stderr's last line; when a usage text follows the message, the last line before it."""
    lines = [l.strip() for l in (text or "").splitlines() if l.strip()]
    usage = next((i for i, l in enumerate(lines) if l.lower().startswith("usage:")), None)
    if usage:
        lines = lines[:usage]
    return lines[-1] if lines else "(no message)"


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def write_fold_files(case, f, d):
    os.makedirs(d, exist_ok=True)
    train, test = os.path.join(d, "train.csv"), os.path.join(d, "test.csv")
    with open(train, "w", newline="") as out:
        for c in case["comments"]:
            out.write(c + "\n")
        w = csv.writer(out, lineterminator="\n")
        w.writerow(case["header"])
        for node, r in enumerate(case["rows"]):
            if case["fold"][node] != f:
                w.writerow(r)
    idx = [node for node in range(len(case["rows"])) if case["fold"][node] == f]
    with open(test, "w", newline="") as out:
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["x", "y", "z", "true_x", "true_y", "true_z"])
        for node in idx:
            w.writerow(case["meas_s"][node] + case["true_s"][node])
    return train, test, idx


def read_corrected(path, case, idx):
    with open(path, newline="") as f:
        rows = list(csv.reader(l for l in f if not l.startswith("#") and l.strip()))
    header = [h.strip() for h in rows[0]]
    rows = rows[1:]
    col = {h: i for i, h in enumerate(header)}
    if len(rows) != len(idx):
        raise ValueError("correct wrote %d rows for %d held-out nodes" % (len(rows), len(idx)))
    for r, node in zip(rows, idx):
        if [r[col["true_" + a]].strip() for a in "xyz"] != case["true_s"][node]:
            raise ValueError("correct output rows do not line up with test.csv")
    xyz = np.array([[float(r[col[a]]) for a in "xyz"] for r in rows])
    outside = np.array([float(r[col["outside"]]) for r in rows]) if "outside" in col else None
    return xyz, outside


def cli_config(cfg, case, train, test, idx, d):
    """Returns (corrected points, outside distances or None); raises RuntimeError on failure."""
    os.makedirs(d, exist_ok=True)
    cal, out = os.path.join(d, "cal.json"), os.path.join(d, "out.csv")
    for p in (cal, out):
        if os.path.exists(p):
            os.remove(p)
    r = run([cfg["cli"], "fit", train, "-o", cal] + cfg["resolved"])
    if r.returncode:
        raise RuntimeError("fit: " + last_line(r.stderr))
    r = run([cfg["cli"], "correct", cal, test, "--quality", "-o", out])
    if r.returncode:  # an older binary without --quality: correct without it
        r2 = run([cfg["cli"], "correct", cal, test, "-o", out])
        if r2.returncode:
            raise RuntimeError("correct: " + last_line(r.stderr))
    try:
        return read_corrected(out, case, idx)
    except (ValueError, KeyError, IndexError) as e:
        raise RuntimeError("correct output: %s" % e)


def scipy_config(kind, Ptr, Qtr, Pte):
    kernel = "thin_plate_spline" if kind == "scipy-tps" else "linear"
    try:
        f = RBFInterpolator(Ptr, Qtr - Ptr, kernel=kernel, degree=1)
        pred = Pte + f(Pte)
    except Exception as e:
        raise RuntimeError("%s: %s" % (type(e).__name__, str(e).splitlines()[0] if str(e) else ""))
    if not np.all(np.isfinite(pred)):
        raise RuntimeError("non-finite prediction")
    return pred


def node_spacing(case, configs, d):
    """(h, source, h_nearest_neighbour)."""
    dist, _ = cKDTree(case["P"]).query(case["P"], k=2)
    h_nn = float(np.mean(dist[:, 1]))
    os.makedirs(d, exist_ok=True)
    for cfg in configs:
        if cfg["kind"] != "cli":
            continue
        args = cfg["resolved"] + ([] if "--json" in cfg["resolved"] else ["--json"])
        r = run([cfg["cli"], "fit", case["path"], "-o", os.path.join(d, "cal.json")] + args)
        if r.returncode:
            continue
        try:
            h = float(json.loads(r.stdout)["mean_node_spacing"])
        except (ValueError, KeyError, TypeError):
            continue
        if math.isfinite(h) and h > 0:
            return h, "fit --json (%s)" % cfg["name"], h_nn
    return h_nn, "nearest-neighbour mean of the measured points", h_nn


def run_case(ci, ncases, case, configs, work, thr_h):
    name, n = case["name"], len(case["rows"])
    cpu = CM_PER_UNIT[case["units"]]
    cfgs = [dict(c, resolved=resolve_args(c["args"], cpu)) for c in configs]
    cdir = os.path.join(work, "runs", name)
    h, h_source, h_nn = node_spacing(case, cfgs, os.path.join(cdir, "full"))
    log("[%d/%d %s] %d nodes, %s, h = %.4g (%s)" % (ci, ncases, name, n, case["units"], h, h_source))
    res = {c["name"]: dict(errors=[None] * n, failed=False, reason=None) for c in cfgs}
    outside = [None] * n
    outside_from = [None] * K
    for f in range(K):
        fdir = os.path.join(cdir, "fold%d" % f)
        train, test, idx = write_fold_files(case, f, fdir)
        tr = np.array([case["fold"][i] != f for i in range(n)])
        Ptr, Qtr = case["P"][tr], case["Q"][tr]
        Pte, Qte = case["P"][idx], case["Q"][idx]
        for k, cfg in enumerate(cfgs):
            r = res[cfg["name"]]
            if r["failed"]:
                continue
            log("[%d/%d %s] fold %d/%d: %s" % (ci, ncases, name, f + 1, K, cfg["name"]))
            try:
                if cfg["kind"] == "none":
                    pred = Pte
                elif cfg["kind"] == "cli":
                    pred, od = cli_config(cfg, case, train, test, idx, os.path.join(fdir, "cfg%d" % k))
                    if od is not None and outside_from[f] is None:
                        outside_from[f] = cfg["name"]
                        for node, v in zip(idx, od):
                            outside[node] = float(v)
                else:
                    pred = scipy_config(cfg["kind"], Ptr, Qtr, Pte)
            except RuntimeError as e:
                r["failed"], r["reason"] = True, "fold %d: %s" % (f + 1, e)
                log("    fails: %s" % r["reason"])
                continue
            err = np.linalg.norm(pred - Qte, axis=1)
            for node, e in zip(idx, err):
                r["errors"][node] = float(e)
    thr = thr_h * h if thr_h > 0 else 1e-9 * h
    flags = [None if o is None else bool(o > thr) for o in outside]
    for cfg in cfgs:
        r = res[cfg["name"]]
        r.update(kind=cfg["kind"], cli=cfg["cli"], args=cfg["resolved"])
        if r["failed"]:
            r["errors"] = [e for e in r["errors"]]  # partial, for the record
            r["stats"] = None
            continue
        e = np.array(r["errors"])
        ins = np.array([fl is False for fl in flags])
        out = np.array([fl is True for fl in flags])
        st = dict(mean=float(e.mean()), p95=float(np.percentile(e, 95)), max=float(e.max()))
        for key, m in (("inside", ins), ("outside", out)):
            st[key + "_mean"] = float(e[m].mean()) if m.any() else None
            st[key + "_max"] = float(e[m].max()) if m.any() else None
        r["stats"] = st
    none_err = np.linalg.norm(case["P"] - case["Q"], axis=1)
    return dict(name=name, short=case["short"], path=case["path"], units=case["units"], nodes=n,
                fold=case["fold"], h=h, h_source=h_source, h_nearest_neighbour=h_nn,
                outside_threshold=thr, outside_threshold_h=thr_h, outside_distance=outside,
                outside=flags, outside_from=outside_from,
                n_inside=sum(1 for fl in flags if fl is False), n_outside=sum(1 for fl in flags if fl is True),
                n_unknown=sum(1 for fl in flags if fl is None),
                uncorrected_mean=float(none_err.mean()), configs=res)


# ---------------------------------------------------------------- output
def fmt(x):
    if x is None:
        return "–"
    if not math.isfinite(x):
        return str(x)
    if x == 0:
        return "0"
    v = float("%.3g" % x)
    a = abs(v)
    if a < 1e-3 or a >= 1e6:
        return "%.3g" % v
    return "%.*f" % (max(0, 2 - int(math.floor(math.log10(a)))), v)


def md(s):
    return str(s).replace("|", "\\|").replace("\n", " ")


def short_reason(r, n=70):
    r = re.sub(r"\s+", " ", r or "")
    return r if len(r) <= n else r[:n - 1] + "…"


def print_case(c, thr_h):
    u = c["units"]
    thr = "> %g h" % thr_h if thr_h > 0 else "> 0"
    unk = " / %d unknown" % c["n_unknown"] if c["n_unknown"] else ""
    print("\n### %s (%s)\n" % (c["name"], u))
    print("%d nodes, %d folds; n inside / n outside = %d / %d%s (outside: beyond the training nodes' "
          "hull by %s, h = %s %s); errors of the held-out nodes in %s.\n"
          % (c["nodes"], K, c["n_inside"], c["n_outside"], unk, thr, fmt(c["h"]), u, u))
    print("| configuration | mean | p95 | max | inside mean | inside max | outside mean | outside max |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, r in c["configs"].items():
        if r["failed"]:
            print("| %s | fails: %s | | | | | | |" % (md(name), md(short_reason(r["reason"]))))
            continue
        s = r["stats"]
        print("| %s | %s |" % (md(name), " | ".join(fmt(s[k]) for k in (
            "mean", "p95", "max", "inside_mean", "inside_max", "outside_mean", "outside_max"))))


def print_summary(cases, names):
    paper = next((n for n in names if n.startswith("paper")), None)
    units = sorted(set(c["units"] for c in cases))
    print("\n## Summary: held-out mean error per case (%s)\n" % ", ".join(units))
    heads = [c["short"] + ("" if c["units"] == "cm" or len(units) == 1 else " (%s)" % c["units"]) for c in cases]
    cols = ["mean ratio to no correction", "worse than no correction"] + (["worse than paper"] if paper else [])
    print("| configuration | " + " | ".join(md(h) for h in heads) + " | " + " | ".join(cols) + " |")
    print("|---|" + "---:|" * (len(heads) + len(cols)))
    for name in names:
        cells, logs, worse_none, worse_paper, ok = [], [], 0, 0, 0
        for c in cases:
            r = c["configs"][name]
            if r["failed"]:
                cells.append("fails")
                continue
            m = r["stats"]["mean"]
            cells.append(fmt(m))
            ok += 1
            if c["uncorrected_mean"] > 0 and m > 0:
                logs.append(math.log(m / c["uncorrected_mean"]))
            if m > c["uncorrected_mean"]:
                worse_none += 1
            if paper:
                p = c["configs"][paper]
                if not p["failed"] and m > p["stats"]["mean"]:
                    worse_paper += 1
        ratio = fmt(math.exp(sum(logs) / len(logs))) if logs else "–"
        if logs and len(logs) < len(cases):
            ratio += " (%d of %d cases)" % (len(logs), len(cases))
        extra = [ratio, "%d of %d" % (worse_none, ok) if ok else "–"]
        if paper:
            extra.append("–" if name == paper else ("%d of %d" % (worse_paper, ok) if ok else "–"))
        print("| %s | %s | %s |" % (md(name), " | ".join(cells), " | ".join(extra)))
    print("\nmean ratio: geometric mean over the cases where the configuration works of its held-out "
          "mean error over the uncorrected one; worse: cases where its mean error is larger"
          + (" (than the paper row's where both work)" if paper else "") + ".")


def print_pooled(cases, names):
    """One table over all cases: each measured set on its own, and the simulated rooms with
    their held-out nodes pooled (all in cm); rows = configurations."""
    measured = [c for c in cases if c["name"] in MEASURED]
    simulated = [c for c in cases if c["name"] not in MEASURED]
    groups = [(c["short"] + " (%s)" % c["units"], [c]) for c in measured]
    if simulated and len(set(c["units"] for c in simulated)) == 1:
        groups.append(("%d simulated rooms, pooled (%s)" % (len(simulated), simulated[0]["units"]), simulated))
    print("\n## All cases: held-out mean / p95 / max, and mean inside / outside the hull\n")
    print("| configuration | " + " | ".join(md(g) for g, _ in groups) + " |")
    print("|---|" + "---:|" * len(groups))
    for name in names:
        cells = []
        for _, cs in groups:
            if any(c["configs"][name]["failed"] for c in cs):
                cells.append("fails")
                continue
            e = np.array([x for c in cs for x in c["configs"][name]["errors"]])
            fl = [x for c in cs for x in c["outside"]]
            ins = np.array([f is False for f in fl])
            out = np.array([f is True for f in fl])
            cells.append("%s / %s / %s; %s / %s" % (fmt(float(e.mean())), fmt(float(np.percentile(e, 95))),
                                                     fmt(float(e.max())),
                                                     fmt(float(e[ins].mean())) if ins.any() else "–",
                                                     fmt(float(e[out].mean())) if out.any() else "–"))
        print("| %s | %s |" % (md(name), " | ".join(cells)))
    counts = []
    for g, cs in groups:
        fl = [x for c in cs for x in c["outside"]]
        counts.append("%s: %d inside, %d outside" % (g, sum(1 for f in fl if f is False), sum(1 for f in fl if f is True)))
    print("\nHeld-out nodes " + "; ".join(counts) + ".")


# ---------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default="build/app/cli/fieldcal-cli", help="fieldcal-cli to run")
    ap.add_argument("--work", help="work directory (default: a fresh temporary one); caches simulated sites")
    ap.add_argument("--cases", help="comma-separated case names (default: the 3 measured + 4 per seed)")
    ap.add_argument("--configs", help="JSON file of configurations, replaces the default list")
    ap.add_argument("--seeds", default="1-3", help="simulation seeds FIRST-LAST (default 1-3)")
    ap.add_argument("--outside-threshold-h", type=float, default=0.0, metavar="X",
                    help="outside = beyond the hull by more than X h (default 0: by more than 0)")
    ap.add_argument("--json", metavar="OUT.json", help="write the raw numbers here")
    a = ap.parse_args()
    t0 = time.time()
    cli = resolve_cli(a.cli)
    m = re.match(r"^(\d+)(?:-(\d+))?$", a.seeds)
    if not m:
        die("--seeds: expected FIRST-LAST")
    seeds = list(range(int(m.group(1)), int(m.group(2) or m.group(1)) + 1))
    if a.outside_threshold_h < 0:
        die("--outside-threshold-h must be >= 0")
    work = os.path.abspath(a.work) if a.work else tempfile.mkdtemp(prefix="fieldcal-heldout-")
    os.makedirs(work, exist_ok=True)
    if a.configs:
        with open(a.configs) as f:
            spec = json.load(f)
        if not isinstance(spec, dict) or not spec:
            die("--configs: expected a non-empty JSON object")
        configs = [parse_config(k, v, cli) for k, v in spec.items()]
    else:
        configs = [parse_config(k, v, cli) for k, v in DEFAULT_CONFIGS]
    log("work directory: %s" % work)
    cases = case_list(a.cases, seeds, cli, work)
    results = [run_case(i + 1, len(cases), c, configs, work, a.outside_threshold_h) for i, c in enumerate(cases)]
    names = [c["name"] for c in configs]

    print("# Held-out accuracy (%d-fold, by node)\n" % K)
    print("`%s`; %d cases; folds: random.Random(%d + crc32(case name)) shuffle, position %% %d. "
          "Every error is at nodes the fit did not see (3 significant digits)."
          % (cli, len(cases), FOLD_SEED, K))
    for c in results:
        print_case(c, a.outside_threshold_h)
    print_summary(results, names)
    print_pooled(results, names)
    wall = time.time() - t0
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(cli=cli, work=work, folds=K, fold_seed=FOLD_SEED, seeds=seeds,
                           outside_threshold_h=a.outside_threshold_h, wall_seconds=wall,
                           configs=[dict(name=c["name"], kind=c["kind"], cli=c["cli"], args=c["args"])
                                    for c in configs],
                           cases=results), f, indent=1)
        log("wrote %s" % a.json)
    log("total wall time: %.1f s" % wall)


if __name__ == "__main__":
    main()
