#!/usr/bin/env python3
"""What accuracy costs in the geometry plugin: for the chisel point, the conventional sweep and
the seed-001 optimum ribbed sweep, the one knob target_edge against the element count, the
meshing wall time (median of several runs), the volume error of the tet mesh against the
polyhedron's closed form, the carbide volume error (chisel) and the element quality.  Writes
docs/geometry_bench.csv and docs/geometry_bench.svg (plain SVG, standard library only).

    PYTHONPATH=build WEAR_PLUGIN_PATH=build/plugins/geometry WEAR_DATA_PATH=data \\
        python3 bench/geometry_mesh_size.py [--quick] [--repeat N]

Runs on one core of a shared machine: compare the times with each other, not across machines.
"""
import argparse
import csv
import math
import os
import statistics
import sys
import time

import numpy as np

import pywear
from pywear import geometry

CASES = {
    "chisel": (dict(shape="chisel"), [0.012, 0.008, 0.006, 0.004, 0.003]),
    "sweep_cs": (dict(shape="sweep"), [0.012, 0.008, 0.006, 0.004]),
    "sweep_brs_optimum": (dict(shape="sweep", ribbed=True), [0.012, 0.008, 0.006, 0.004]),
}
COLUMNS = ["case", "target_edge_m", "nodes", "tets", "time_median_s", "time_min_s",
           "surface_time_s", "volume_rel_error", "carbide_rel_error", "min_dihedral_deg",
           "max_radius_edge", "repeats"]


def one(params, target):
    t0 = time.perf_counter()
    tool = geometry.build(target_edge=target, **params)
    dt = time.perf_counter() - t0
    return tool, dt


def surface_time(params):
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        geometry.build(tetrahedralise=False, **params)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def carbide_error(tool):
    if tool.info["carbide_exact"] <= 0:
        return float("nan")
    return (tool.info["carbide_mesh"] - tool.info["carbide_exact"]) / tool.info["carbide_exact"]


def run(quick, repeat):
    rows = []
    for case, (params, targets) in CASES.items():
        if quick:
            targets = targets[:2]
        ts = surface_time(params)
        for target in targets:
            times, tool = [], None
            for _ in range(repeat):
                tool, dt = one(params, target)
                times.append(dt)
            m, info = tool.mesh, tool.info
            rows.append({
                "case": case, "target_edge_m": target, "nodes": m.node_count,
                "tets": m.tet_count, "time_median_s": statistics.median(times),
                "time_min_s": min(times), "surface_time_s": ts,
                "volume_rel_error": (m.volume() - info["volume_exact"]) / info["volume_exact"],
                "carbide_rel_error": carbide_error(tool),
                "min_dihedral_deg": info["min_dihedral"],
                "max_radius_edge": info["max_radius_edge"], "repeats": repeat})
            print(", ".join(f"{k}={rows[-1][k]:.4g}" if isinstance(rows[-1][k], float)
                            else f"{k}={rows[-1][k]}" for k in COLUMNS), file=sys.stderr)
    return rows


COLOURS = {"chisel": "#d62728", "sweep_cs": "#1f77b4", "sweep_brs_optimum": "#2ca02c"}


def svg(rows, path):
    """Two log-log panels: tets against target_edge, and median time against tets."""
    W, H, PAD = 440, 320, 60
    panels = [("target_edge_m", "tets", "element count vs target_edge [m]"),
              ("tets", "time_median_s", "meshing time [s] (median) vs tets")]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{H + 30}" '
           'font-family="sans-serif" font-size="11">',
           '<rect width="100%" height="100%" fill="white"/>']
    for k, (xc, yc, title) in enumerate(panels):
        ox = k * W
        xs = [math.log10(r[xc]) for r in rows]
        ys = [math.log10(r[yc]) for r in rows]
        x0, x1 = math.floor(min(xs) * 2) / 2, math.ceil(max(xs) * 2) / 2
        y0, y1 = math.floor(min(ys)), math.ceil(max(ys))
        x1, y1 = max(x1, x0 + 0.5), max(y1, y0 + 1)

        def X(v):
            return ox + PAD + (math.log10(v) - x0) / (x1 - x0) * (W - PAD - 20)

        def Y(v):
            return H - PAD + 20 - (math.log10(v) - y0) / (y1 - y0) * (H - PAD - 20)

        out.append(f'<text x="{ox + W / 2}" y="16" text-anchor="middle">{title}</text>')
        out.append(f'<rect x="{ox + PAD}" y="20" width="{W - PAD - 20}" height="{H - PAD}" '
                   'fill="none" stroke="black"/>')
        e = y0
        while e <= y1:
            out.append(f'<text x="{ox + PAD - 4}" y="{Y(10 ** e) + 4}" text-anchor="end">'
                       f'1e{e:g}</text>')
            e += 1
        e = x0
        while e <= x1 + 1e-9:
            out.append(f'<text x="{X(10 ** e)}" y="{H - PAD + 34}" text-anchor="middle">'
                       f'{10 ** e:.3g}</text>')
            e += 0.5
        for case, colour in COLOURS.items():
            pts = sorted((r[xc], r[yc]) for r in rows if r["case"] == case)
            if not pts:
                continue
            d = " ".join(f"{X(a):.1f},{Y(b):.1f}" for a, b in pts)
            out.append(f'<polyline points="{d}" fill="none" stroke="{colour}"/>')
            for a, b in pts:
                out.append(f'<circle cx="{X(a):.1f}" cy="{Y(b):.1f}" r="3" fill="{colour}"/>')
        for i, (case, colour) in enumerate(COLOURS.items()):
            out.append(f'<text x="{ox + PAD + 8}" y="{38 + 14 * i}" fill="{colour}">{case}'
                       '</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="two sizes per case")
    ap.add_argument("--repeat", type=int, default=3, help="runs per size (median taken)")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs"))
    a = ap.parse_args()
    rows = run(a.quick, a.repeat)
    csv_path = os.path.join(a.out, "geometry_bench.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    svg(rows, os.path.join(a.out, "geometry_bench.svg"))
    print(f"wrote {csv_path} and geometry_bench.svg")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
