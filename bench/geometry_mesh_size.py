#!/usr/bin/env python3
"""What accuracy costs in the geometry plugin: for the chisel point and the conventional sweep,
with and without Mesh_3's sliver perturbation, the knob target_edge against the element count, the
meshing wall time (median of several runs), the volume error of the tet mesh against the
polyhedron's closed form, the carbide volume error (chisel) and the element quality.  Writes
docs/geometry_bench.csv and docs/geometry_bench.svg (plain SVG, standard library only).

With --brs, the ribbed sweep instead (on the test's smaller sweep unless --full-sweep): the
design's centre meshed with the scalar sizes and with the graded size field (process time,
tets, quality), then every distinct point of seed 001's Box-Behnken design and the 16 corners
of its factor box with the graded field at a coarse size, each checked to be a valid closed
solid (docs/geometry_bench_brs.csv and .svg; --quick: the comparison's first two rows and the
centre only).

    PYTHONPATH=build WEAR_PLUGIN_PATH=build/plugins/geometry WEAR_DATA_PATH=data \\
        python3 bench/geometry_mesh_size.py [--quick] [--repeat N] [--brs [--full-sweep]]
        python3 bench/geometry_mesh_size.py --brs --only 10/2/45/10   # chosen points, printed
    python3 bench/geometry_mesh_size.py --brs --suite     # the 41 at the test suite's settings
    python3 bench/geometry_mesh_size.py --stages          # where a point's time goes

--suite: the design at the settings of tests/c/plugins_geometry/brs_design.h (the smaller
plate the suite's geometry_brs_design_* tests use, the same field), docs/
geometry_bench_brs_suite.csv and .svg.  --stages: for a few points (--only, default three), at the
suite's and the previous coarse settings, the process time of the surface alone (rib
polygons, corefinement, the plugin's surface check), of the tet mesh without sliver
perturbation and with it (docs/geometry_bench_brs_stages.csv).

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
    "chisel": (dict(shape="chisel"), [0.012, 0.008, 0.006, 0.004]),
    "chisel_no_perturb": (dict(shape="chisel", perturb=False), [0.012, 0.008, 0.006, 0.004]),
    "sweep_cs": (dict(shape="sweep"), [0.012, 0.008, 0.006]),
    "sweep_cs_no_perturb": (dict(shape="sweep", perturb=False), [0.012, 0.008, 0.006, 0.004]),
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


COLOURS = {"chisel": "#d62728", "chisel_no_perturb": "#ff9896", "sweep_cs": "#1f77b4",
           "sweep_cs_no_perturb": "#aec7e8"}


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


# --brs: the ribbed sweep, on a smaller sweep (span 0.12 m, chord 0.05 m, neck 0.03 m; the same
# ribs, fewer of them; the suite's test used it until it ran all 41 points) unless --full-sweep
# (or --suite: the suite's still smaller plate).  Coarse settings of the design runs: 12 mm, graded 0.5, sliver
# perturbation (exudation is refused with a graded field, docs/geometry.md).
SMALL_SWEEP = dict(span=0.12, chord=0.05, neck_length=0.03)
BRS_CENTRE = dict(phi=0.01, h=0.00125, theta=45.0, lam=0.0055)
BRS_COARSE = dict(target_edge=0.012, grading=0.5, perturb=True, exude=False)
# the test suite's settings (tests/c/plugins_geometry/brs_design.h, BRS_SUITE): the coarse
# field above on the smallest plate that holds one rib on each wing at all 41 points (span
# 0.06 m: the 15 mm ribs at 45 deg need it; chord 0.05 m: the 15 mm ribs across the travel)
SUITE_SWEEP = dict(span=0.06, chord=0.05, neck_length=0.02, rib_margin=0.003)
SUITE_MESH = BRS_COARSE
# scalar against graded at the design's centre, at equal fineness on the ribs: the same
# protecting balls (edge_size, half the rib height) in every row
BRS_COMPARE = [
    ("scalar 12 mm", dict(target_edge=0.012, perturb=True, exude=False)),
    ("graded 0.5, to 12 mm", dict(target_edge=0.012, grading=0.5, perturb=True, exude=False)),
    ("graded 1, to 12 mm", dict(target_edge=0.012, grading=1.0, perturb=True, exude=False)),
    ("graded 0.25, to 12 mm", dict(target_edge=0.012, grading=0.25, perturb=True, exude=False)),
]
BRS_COLUMNS = ["case", "phi_m", "h_m", "theta_deg", "lam_m", "target_edge_m", "grading",
               "feature_size_m", "edge_size_m", "nodes", "tets", "cpu_s", "wall_s",
               "volume_rel_error", "boundary_defects", "off_surface_m", "inverted", "flat",
               "min_dihedral_deg", "max_radius_edge", "ribs", "valid"]


def surface_volume(nodes, tris):
    a, b, c = (nodes[tris[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


def boundary_defects(mesh):
    """Faces of one tet only that are not boundary triangles (and the reverse), plus boundary
    edges not shared by exactly two triangles once each way: 0 for a valid closed solid."""
    t = np.asarray(mesh.tets)[:, :4]
    faces = np.sort(np.concatenate([t[:, [1, 2, 3]], t[:, [0, 2, 3]], t[:, [0, 1, 3]],
                                    t[:, [0, 1, 2]]]), axis=1)
    uniq, count = np.unique(faces, axis=0, return_counts=True)
    once = {tuple(f) for f in uniq[count == 1]}
    tris = np.asarray(mesh.tris)
    bnd = {tuple(f) for f in np.sort(tris, axis=1)}
    defects = len(once ^ bnd) + int(np.sum(count > 2))
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    directed, n = np.unique(e, axis=0, return_counts=True)
    rev = {tuple(d) for d in directed}
    defects += int(np.sum(n != 1)) + sum((b, a) not in rev for a, b in directed)
    return defects


def off_surface(mesh, nodes, tris):
    """Largest distance of a boundary node to the input surface: every face of the sweep is a
    plane, so the distance to the nearest plane among the triangles whose box holds the node."""
    x = np.asarray(mesh.nodes)[np.unique(np.asarray(mesh.tris))]
    a, b, c = (nodes[tris[:, k]] for k in range(3))
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1)[:, None]
    lo, hi = np.minimum(np.minimum(a, b), c) - 1e-9, np.maximum(np.maximum(a, b), c) + 1e-9
    worst = 0.0
    for chunk in np.array_split(x, max(1, len(x) // 200)):
        inside = np.all((chunk[:, None, :] >= lo) & (chunk[:, None, :] <= hi), axis=2)
        d = np.abs(np.einsum("pk,tk->pt", chunk, n) - np.einsum("tk,tk->t", a, n))
        d = np.where(inside, d, np.inf).min(axis=1)
        worst = max(worst, float(d.max()))
    return worst


def brs_one(case, ribs, params):
    surf = geometry.build("sweep", ribbed=True, tetrahedralise=False, **ribs,
                          **{k: v for k, v in params.items() if k in SUITE_SWEEP}).surface
    nodes, tris = np.asarray(surf[0], dtype=float), np.asarray(surf[1])
    c0, w0 = time.process_time(), time.perf_counter()
    tool = geometry.build("sweep", ribbed=True, **ribs, **params)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    m, info = tool.mesh, tool.info
    q = m.quality()
    vs = surface_volume(nodes, tris)
    row = {"case": case, "phi_m": ribs["phi"], "h_m": ribs["h"], "theta_deg": ribs["theta"],
           "lam_m": ribs["lam"], "target_edge_m": params["target_edge"],
           "grading": params.get("grading", 0.0), "feature_size_m": info["feature_size"],
           "edge_size_m": info["edge_size"], "nodes": m.node_count, "tets": m.tet_count,
           "cpu_s": cpu, "wall_s": wall, "volume_rel_error": (m.volume() - vs) / vs,
           "boundary_defects": boundary_defects(m), "off_surface_m": off_surface(m, nodes, tris),
           "inverted": q["ninverted"], "flat": q["ndegenerate"],
           "min_dihedral_deg": info["min_dihedral"], "max_radius_edge": info["max_radius_edge"],
           "ribs": int(info["ribs"])}
    # the solid checks of tests/c/plugins_geometry/brs_design.h (its tolerances, its reasons):
    # a valid closed solid on the input surface, with the surface's volume
    row["valid"] = int(row["boundary_defects"] == 0 and row["inverted"] == 0 and
                       row["flat"] == 0 and row["off_surface_m"] <= 1e-9 and
                       abs(row["volume_rel_error"]) <= 1e-5)
    print(", ".join(f"{k}={row[k]:.4g}" if isinstance(row[k], float) else f"{k}={row[k]}"
                    for k in BRS_COLUMNS), file=sys.stderr, flush=True)
    return row


def brs_corners():
    keys = ("phi", "h", "theta", "lam")
    out = []
    for corner in range(16):
        out.append({k: geometry.RIB_RANGES[k][(corner >> i) & 1] for i, k in enumerate(keys)})
    return out


def run_brs(quick, full_sweep, only=None, suite=False):
    plate = {} if full_sweep else SUITE_SWEEP if suite else SMALL_SWEEP
    coarse = BRS_COARSE
    rows = []
    for label, params in ([] if only or suite else BRS_COMPARE[:2] if quick else BRS_COMPARE):
        rows.append(brs_one(label, BRS_CENTRE, dict(**plate, **params)))
    design = []
    for run in geometry.box_behnken(center_points=1) + brs_corners():
        if run not in design:
            design.append(run)
    if quick:
        design = [BRS_CENTRE]
    if only:
        design = [r for r in design if brs_label(r) in only]
    for run in design:
        try:
            mesh = SUITE_MESH if suite else coarse
            rows.append(brs_one("design", run, dict(**plate, **mesh)))
        except Exception as err:  # a refused mesh is a result too: an invalid row, the reason
            print(f"{brs_label(run)}: {err}", file=sys.stderr, flush=True)
            row = {k: float("nan") for k in BRS_COLUMNS}
            row.update(case="design", phi_m=run["phi"], h_m=run["h"], theta_deg=run["theta"],
                       lam_m=run["lam"], valid=0, ribs=0, nodes=0, tets=1, cpu_s=1e-3)
            rows.append(row)
    return rows


STAGE_POINTS = ["10/1.25/45/5.5", "10/0.5/45/1", "5/0.5/0/1"]
STAGE_COLUMNS = ["settings", "point", "ribs", "tets", "surface_cpu_s", "mesh3_cpu_s",
                 "perturb_cpu_s", "total_cpu_s"]


def brs_stages(only):
    """Process time of the surface alone, of the tets without perturbation (less the surface)
    and of the perturbation (with it, less without), per point and settings."""
    design = [r for r in geometry.box_behnken(center_points=1) + brs_corners()]
    runs = [r for r in design if brs_label(r) in (only or STAGE_POINTS)]
    runs = list({brs_label(r): r for r in runs}.values())
    settings = [("suite", SUITE_SWEEP, SUITE_MESH), ("previous", SMALL_SWEEP, BRS_COARSE)]
    rows = []
    for name, plate, mesh in settings:
        for run in runs:
            if name == "previous" and not only and brs_label(run) == "5/0.5/0/1":
                continue  # 40 s of CPU at the previous settings (docs/geometry.md): left out
            cpu = []
            for params in (dict(tetrahedralise=False), dict(mesh, perturb=False), mesh):
                c0 = time.process_time()
                tool = geometry.build("sweep", ribbed=True, **run, **plate, **params)
                cpu.append(time.process_time() - c0)
            row = {"settings": name, "point": brs_label(run), "ribs": int(tool.info["ribs"]),
                   "tets": tool.mesh.tet_count, "surface_cpu_s": cpu[0],
                   "mesh3_cpu_s": cpu[1] - cpu[0], "perturb_cpu_s": cpu[2] - cpu[1],
                   "total_cpu_s": cpu[2]}
            rows.append(row)
            print(", ".join(f"{k}={row[k]:.4g}" if isinstance(row[k], float) else
                            f"{k}={row[k]}" for k in STAGE_COLUMNS), file=sys.stderr, flush=True)
    return rows


def brs_label(r):
    """phi/h/theta/lambda in mm, mm, deg, mm: 10/1.25/45/5.5 for the design's centre."""
    return f'{r["phi"] * 1e3:g}/{r["h"] * 1e3:g}/{r["theta"]:g}/{r["lam"] * 1e3:g}'


def brs_svg(rows, path, settings="graded 0.5 to 12 mm"):
    """Per design point (in order): tets (bars) and process time (dots), log scale."""
    pts = [r for r in rows if r["case"] == "design"]
    W, H, PAD = 880, 320, 60
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H + 40}" '
           'font-family="sans-serif" font-size="11">',
           '<rect width="100%" height="100%" fill="white"/>',
           f'<text x="{W / 2}" y="16" text-anchor="middle">ribbed sweep, {settings}: tets '
           '(bars, left) and process time [s] (dots, right) per design point</text>',
           f'<rect x="{PAD}" y="20" width="{W - 2 * PAD}" height="{H - PAD}" fill="none" '
           'stroke="black"/>']
    lt = [math.log10(r["tets"]) for r in pts]
    ls = [math.log10(max(r["cpu_s"], 1e-3)) for r in pts]
    t0, t1 = math.floor(min(lt)), math.ceil(max(lt))
    s0, s1 = math.floor(min(ls)), math.ceil(max(ls))
    t1, s1 = max(t1, t0 + 1), max(s1, s0 + 1)
    bw = (W - 2 * PAD) / max(1, len(pts))

    def Y(v, a, b):
        return H - PAD + 20 - (v - a) / (b - a) * (H - PAD - 20)

    for e in range(t0, t1 + 1):
        out.append(f'<text x="{PAD - 4}" y="{Y(e, t0, t1) + 4}" text-anchor="end">1e{e}</text>')
    for e in range(s0, s1 + 1):
        out.append(f'<text x="{W - PAD + 4}" y="{Y(e, s0, s1) + 4}">1e{e}</text>')
    for i, r in enumerate(pts):
        x = PAD + i * bw
        ok = r["valid"]
        y = Y(lt[i], t0, t1)
        out.append(f'<rect x="{x + 2:.1f}" y="{y:.1f}" width="{bw - 4:.1f}" '
                   f'height="{H - PAD + 20 - y:.1f}" fill="{"#aec7e8" if ok else "#ff9896"}"/>')
        out.append(f'<circle cx="{x + bw / 2:.1f}" cy="{Y(ls[i], s0, s1):.1f}" r="3" '
                   'fill="#d62728"/>')
        label = f'{r["phi_m"] * 1e3:g}/{r["h_m"] * 1e3:g}/{r["theta_deg"]:g}/{r["lam_m"] * 1e3:g}'
        out.append(f'<text transform="translate({x + bw / 2:.1f},{H - PAD + 26}) rotate(60)" '
                   f'font-size="8">{label}</text>')
    out.append(f'<text x="{PAD}" y="{H + 36}" font-size="10">labels: phi/h/theta/lambda '
               '(mm, mm, deg, mm); blue: valid closed solid (no inverted or flat tet, boundary '
               '= faces of one tet, closed, on the input surface to 1e-9 m), volume to 1e-5'
               '</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="two sizes per case")
    ap.add_argument("--repeat", type=int, default=3, help="runs per size (median taken)")
    ap.add_argument("--brs", action="store_true", help="the ribbed sweep (see above)")
    ap.add_argument("--full-sweep", action="store_true",
                    help="--brs on the default sweep (span 0.25 m), not the test's small one")
    ap.add_argument("--only", nargs="+", metavar="PHI/H/THETA/LAM",
                    help="--brs: only these design points (mm, mm, deg, mm, e.g. 10/2/45/10), "
                         "printed; the documented table and plot are not written")
    ap.add_argument("--suite", action="store_true",
                    help="--brs: the design at the test suite's settings (brs_design.h)")
    ap.add_argument("--stages", action="store_true",
                    help="where the time of a design point goes (see above)")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs"))
    a = ap.parse_args()
    if a.stages:
        rows = brs_stages(set(a.only) if a.only else None)
        csv_path = os.path.join(a.out, "geometry_bench_brs_stages.csv")
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=STAGE_COLUMNS)
            w.writeheader()
            for r in rows:
                w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
        print(f"wrote {csv_path}")
        return
    if a.brs and a.only:
        rows = run_brs(False, a.full_sweep, set(a.only), a.suite)
        print(f"{sum(r['valid'] for r in rows)} of {len(rows)} valid")
        return
    if a.brs:
        rows = run_brs(a.quick, a.full_sweep, suite=a.suite)
        csv_path = os.path.join(a.out, "geometry_bench_brs_suite.csv" if a.suite else
                                "geometry_bench_brs.csv")
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=BRS_COLUMNS)
            w.writeheader()
            for r in rows:
                w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
        brs_svg(rows, os.path.join(a.out, "geometry_bench_brs_suite.svg" if a.suite else
                                   "geometry_bench_brs.svg"),
                "the suite's plate, graded 0.5 to 12 mm" if a.suite else "graded 0.5 to 12 mm")
        design = [r for r in rows if r["case"] == "design"]
        print(f"wrote {csv_path} and its .svg; "
              f"{sum(r['valid'] for r in design)} of {len(design)} design points valid")
        return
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
