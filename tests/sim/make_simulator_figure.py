#!/usr/bin/env python3
"""Draws docs/simulator_errors.svg from the bundled sample site (real simulator output)
and prints the local-warp figures quoted in docs/SIMULATOR.md.

Left: |reported - true| at the 144 lattice nodes against the distance from the
transmitter, AC and DC. Right: top view of the room with the AC snapshot's warped
lattice at one height. Run from the repository root:
    python3 tests/sim/make_simulator_figure.py
Object outlines follow sim/src/cave.cpp.
"""
import csv
import math

SAMPLES = "resources/samples"
OUT = "docs/simulator_errors.svg"
PROJECTOR = (122.5, 130.0, -135.0)  # centre of the projector's dipoles (cm)
NEAR_PROJECTOR = 170.0              # kNearProjectorCm


def read_snapshot(path):
    tx = None
    lines = []
    with open(path) as f:
        for line in f:
            if line.startswith("# transmitter:"):
                tx = tuple(float(v) for v in line.split(":", 1)[1].split(","))
            elif not line.startswith("#"):
                lines.append(line)
    rows = []
    for r in csv.DictReader(lines):
        t = tuple(float(r["true_" + a]) for a in "xyz")
        m = tuple(float(r["meas_" + a]) for a in "xyz")
        rows.append({"ijk": (int(r["i"]), int(r["j"]), int(r["k"])), "true": t, "meas": m})
    return tx, rows


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def local_strain(rows):
    """Per node: the largest relative change of a lattice-neighbour spacing, |dm - dt| / |dt|."""
    by_ijk = {r["ijk"]: r for r in rows}
    out = []
    for (i, j, k), r in by_ijk.items():
        worst = 0.0
        for di, dj, dk in ((1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)):
            n = by_ijk.get((i + di, j + dj, k + dk))
            if n is None:
                continue
            dt = [a - b for a, b in zip(n["true"], r["true"])]
            dm = [a - b for a, b in zip(n["meas"], r["meas"])]
            worst = max(worst, dist(dm, dt) / math.sqrt(sum(v * v for v in dt)))
        out.append((r, worst))
    return out


def print_strain(name, rows):
    near = [s for r, s in local_strain(rows) if dist(r["true"], PROJECTOR) <= NEAR_PROJECTOR]
    far = [s for r, s in local_strain(rows) if dist(r["true"], PROJECTOR) > NEAR_PROJECTOR]
    print(f"{name}: local strain near the projector mean {sum(near) / len(near):.3f} max {max(near):.3f}; "
          f"elsewhere mean {sum(far) / len(far):.3f} max {max(far):.3f}")


def main():
    ac_tx, ac = read_snapshot(f"{SAMPLES}/ac/snapshot.csv")
    dc_tx, dc = read_snapshot(f"{SAMPLES}/dc/snapshot.csv")
    print_strain("ac", ac)
    print_strain("dc", dc)
    W, H = 900, 430
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
           'font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>']

    # ---- left panel: error vs distance from the transmitter ----
    x0, y0, pw, ph = 60, 40, 380, 320
    dmax, emax = 400.0, 45.0
    sx = lambda d: x0 + pw * d / dmax
    sy = lambda e: y0 + ph - ph * e / emax
    svg.append(f'<text x="{x0}" y="22" font-size="14" font-weight="bold">Lattice error vs distance from the transmitter</text>')
    svg.append(f'<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>')
    for d in range(0, 401, 50):
        svg.append(f'<line x1="{sx(d):.1f}" y1="{y0 + ph}" x2="{sx(d):.1f}" y2="{y0 + ph + 4}" stroke="#444"/>')
        svg.append(f'<text x="{sx(d):.1f}" y="{y0 + ph + 17}" text-anchor="middle">{d}</text>')
    for e in range(0, 46, 5):
        svg.append(f'<line x1="{x0 - 4}" y1="{sy(e):.1f}" x2="{x0}" y2="{sy(e):.1f}" stroke="#444"/>')
        svg.append(f'<line x1="{x0}" y1="{sy(e):.1f}" x2="{x0 + pw}" y2="{sy(e):.1f}" stroke="#eee"/>')
        svg.append(f'<text x="{x0 - 7}" y="{sy(e) + 4:.1f}" text-anchor="end">{e}</text>')
    svg.append(f'<text x="{x0 + pw / 2}" y="{y0 + ph + 34}" text-anchor="middle">distance of the node from the transmitter (cm)</text>')
    svg.append(f'<text x="18" y="{y0 + ph / 2}" text-anchor="middle" transform="rotate(-90 18 {y0 + ph / 2})">|reported - true| (cm)</text>')
    for rows, tx, colour, shape in ((dc, dc_tx, "#1f5fbf", "square"), (ac, ac_tx, "#c8321e", "circle")):
        for r in rows:
            d = dist(r["true"], tx)
            e = dist(r["meas"], r["true"])
            near = dist(r["true"], PROJECTOR) <= NEAR_PROJECTOR
            fill = colour if near else "none"
            if shape == "circle":
                svg.append(f'<circle cx="{sx(d):.1f}" cy="{sy(e):.1f}" r="3.2" fill="{fill}" stroke="{colour}"/>')
            else:
                svg.append(f'<rect x="{sx(d) - 2.8:.1f}" y="{sy(e) - 2.8:.1f}" width="5.6" height="5.6" fill="{fill}" stroke="{colour}"/>')
    lx, ly = x0 + 12, y0 + 16
    svg.append(f'<circle cx="{lx}" cy="{ly}" r="3.2" fill="none" stroke="#c8321e"/><text x="{lx + 10}" y="{ly + 4}">ac (Polhemus-like), seed 1</text>')
    svg.append(f'<rect x="{lx - 2.8}" y="{ly + 15}" width="5.6" height="5.6" fill="none" stroke="#1f5fbf"/><text x="{lx + 10}" y="{ly + 22}">dc (Ascension-like), seed 1</text>')
    svg.append(f'<circle cx="{lx}" cy="{ly + 36}" r="3.2" fill="#888" stroke="#888"/><text x="{lx + 10}" y="{ly + 40}">filled: within {NEAR_PROJECTOR:.0f} cm of the projector</text>')

    # ---- right panel: top view, AC warped lattice at height j ----
    j_layer = 2
    vx0, vy0, vw = 500, 40, 380
    xmin, xmax, zmin, zmax = -130.0, 360.0, -170.0, 350.0
    scale = vw / (xmax - xmin)
    vh = (zmax - zmin) * scale
    X = lambda x: vx0 + (x - xmin) * scale
    Z = lambda z: vy0 + (z - zmin) * scale * (ph / vh)  # squeeze to the panel height
    zs = scale * (ph / vh)
    layer_y = next(r["true"][1] for r in ac if r["ijk"][1] == j_layer)
    svg.append(f'<text x="{vx0}" y="22" font-size="14" font-weight="bold">Top view, ac snapshot at y = {layer_y:g} cm</text>')
    svg.append(f'<rect x="{vx0}" y="{vy0}" width="{vw}" height="{ph}" fill="#fafafa" stroke="#444"/>')
    # floor rebar mesh (under the whole floor)
    svg.append(f'<rect x="{X(-30):.1f}" y="{Z(-30):.1f}" width="{300 * scale:.1f}" height="{300 * zs:.1f}" fill="none" stroke="#bbb" stroke-dasharray="2 3"/>')
    svg.append(f'<text x="{X(-28):.1f}" y="{Z(-30) - 4:.1f}" fill="#888">floor rebar</text>')
    # cave
    svg.append(f'<rect x="{X(0):.1f}" y="{Z(0):.1f}" width="{240 * scale:.1f}" height="{240 * zs:.1f}" fill="none" stroke="#000" stroke-width="1.5"/>')
    svg.append(f'<text x="{X(120):.1f}" y="{Z(0) - 4:.1f}" text-anchor="middle">back wall (z = 0)</text>')
    # girder, truss
    svg.append(f'<line x1="{X(-100):.1f}" y1="{Z(40):.1f}" x2="{X(340):.1f}" y2="{Z(40):.1f}" stroke="#7a4" stroke-width="3" opacity="0.6"/>')
    svg.append(f'<text x="{X(-120):.1f}" y="{Z(40) - 4:.1f}" fill="#5a3">steel girder (y 320)</text>')
    svg.append(f'<line x1="{X(-50):.1f}" y1="{Z(200):.1f}" x2="{X(290):.1f}" y2="{Z(200):.1f}" stroke="#a7a" stroke-width="3" stroke-dasharray="6 4" opacity="0.7"/>')
    svg.append(f'<text x="{X(-120):.1f}" y="{Z(200) - 4:.1f}" fill="#868">Al truss, ac only (y 320)</text>')
    # projector, columns, desk
    svg.append(f'<rect x="{X(100):.1f}" y="{Z(-150):.1f}" width="{45 * scale:.1f}" height="{30 * zs:.1f}" fill="#555"/>')
    svg.append(f'<text x="{X(150):.1f}" y="{Z(-135) + 4:.1f}">projector</text>')
    for cx in (-60, 300):
        svg.append(f'<rect x="{X(cx) - 5:.1f}" y="{Z(-80) - 5:.1f}" width="10" height="10" fill="#333"/>')
    svg.append(f'<text x="{X(-60):.1f}" y="{Z(-80) + 18:.1f}" text-anchor="middle">column</text>')
    svg.append(f'<text x="{X(300):.1f}" y="{Z(-80) + 18:.1f}" text-anchor="middle">column</text>')
    svg.append(f'<rect x="{X(-10):.1f}" y="{Z(305):.1f}" width="{80 * scale:.1f}" height="{30 * zs:.1f}" fill="none" stroke="#333"/>')
    svg.append(f'<text x="{X(75):.1f}" y="{Z(325):.1f}">steel desk</text>')
    # transmitters
    for (tx, label, colour, dy) in ((ac_tx, "ac transmitter (y 250)", "#c8321e", -22), (dc_tx, "dc transmitter (y 120)", "#1f5fbf", 6)):
        svg.append(f'<path d="M {X(tx[0]):.1f} {Z(tx[2]) - 6:.1f} l 6 10 l -12 0 z" fill="{colour}"/>')
        svg.append(f'<text x="{X(tx[0]) - 8:.1f}" y="{Z(tx[2]) + dy + 12:.1f}" text-anchor="end" fill="{colour}">{label}</text>')
    # nominal and warped lattice of the layer
    layer = {(r["ijk"][0], r["ijk"][2]): r for r in ac if r["ijk"][1] == j_layer}
    ni = max(i for i, _ in layer) + 1
    nk = max(k for _, k in layer) + 1
    for key in ("true", "meas"):
        colour, width = ("#999", 0.8) if key == "true" else ("#c8321e", 1.4)
        for i in range(ni):
            pts = " ".join(f'{X(layer[(i, k)][key][0]):.1f},{Z(layer[(i, k)][key][2]):.1f}' for k in range(nk))
            svg.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="{width}"/>')
        for k in range(nk):
            pts = " ".join(f'{X(layer[(i, k)][key][0]):.1f},{Z(layer[(i, k)][key][2]):.1f}' for i in range(ni))
            svg.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="{width}"/>')
    for r in layer.values():
        svg.append(f'<circle cx="{X(r["meas"][0]):.1f}" cy="{Z(r["meas"][2]):.1f}" r="2.2" fill="#c8321e"/>')
    svg.append(f'<text x="{vx0 + 6}" y="{vy0 + ph + 17}">grey: true lattice; red: as the ac tracker reports it</text>')
    svg.append(f'<text x="{W / 2}" y="{H - 10}" text-anchor="middle" fill="#555">Generated by tests/sim/make_simulator_figure.py from resources/samples/ac and dc (fieldcal-cli simulate).</text>')
    svg.append("</svg>")
    with open(OUT, "w") as f:
        f.write("\n".join(svg) + "\n")


if __name__ == "__main__":
    main()
