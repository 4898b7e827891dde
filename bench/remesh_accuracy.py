#!/usr/bin/env python3
"""What accuracy costs in the remesh plugin: a faceted cylinder (R = 10 mm, L = 20 mm) at
several input resolutions n, each remeshed with target_edge = its own mean boundary edge (the
plugin's default, 0), carrying a smooth hardness field on the nodes.  For each level: element
count before and after, the remesh wall time (median of several runs) with 1 node field and with
33 (the 32 extra ones cost the field transfer), the volume error after the remesh, and the error of
the transferred hardness against its closed form at the new nodes (max and RMS; and at the
interior nodes only, r < R - h, away from the curved side where new nodes lie outside the old
facets and are snapped).  A linear field rides along: exact to round-off at interior nodes (the
transfer is barycentric), its boundary error is the snapping's.  Writes
docs/remesh_accuracy.csv and docs/remesh_accuracy.svg (plain SVG, standard library only).

    PYTHONPATH=build WEAR_PLUGIN_PATH=build/plugins/remesh WEAR_DATA_PATH=data \\
        python3 bench/remesh_accuracy.py [--quick] [--repeat N]

Runs on one core of a shared machine: compare the times with each other, not across machines.
"""
import argparse
import csv
import math
import os
import statistics
import time

import numpy as np

import pywear

R, L = 0.01, 0.02
LEVELS = [(3, 4), (4, 6), (6, 8), (8, 12), (12, 16)]
EXTRA = 32
COLUMNS = ["nr", "nz", "nodes_in", "tets_in", "nodes_out", "tets_out", "h_mean_m",
           "time_1field_s", "time_33fields_s", "transfer_per_field_s", "volume_rel_error",
           "hardness_max_err_HV", "hardness_rms_err_HV", "hardness_rms_err_interior_HV",
           "linear_max_err_interior", "linear_max_err_boundary", "min_dihedral_deg", "repeats"]


def hardness(x):
    """A smooth hardness field (HV): a case-hardened skin over a core, varying along the axis."""
    r = np.hypot(x[:, 0], x[:, 1])
    return 350.0 + 150.0 * (r / R) ** 2 + 40.0 * np.sin(2 * math.pi * x[:, 2] / L)


def linear(x):
    return 1.0 + 2.0 * x[:, 0] - 3.0 * x[:, 1] + 5.0 * x[:, 2]


def row_h(scene):
    return scene.series("remesh")["target_edge[m]"][0]


def one(nr, nz, extra_fields):
    mesh = pywear.Mesh.cylinder(radius=R, length=L, nr=nr, nz=nz)
    with pywear.Scene() as scene:
        scene.set_mesh(mesh)
        x0 = scene.mesh.nodes.copy()
        scene.add_field("hardness", "HV", location="node")[:] = hardness(x0)
        scene.add_field("linear", "1", location="node")[:] = linear(x0)
        for k in range(extra_fields):
            scene.add_field(f"phase{k}", "1", location="node")[:] = hardness(x0) / (k + 1)
        nin, tin = scene.mesh.node_count, scene.mesh.tet_count
        v0 = scene.mesh.volume()
        scene.add_effect("remesh", seed=7)
        scene.setup()
        t0 = time.perf_counter()
        scene.step()
        dt = time.perf_counter() - t0
        m = scene.mesh
        x1 = m.nodes
        err = scene.field("hardness") - hardness(x1)
        lin = np.abs(scene.field("linear") - linear(x1))
        inner = np.hypot(x1[:, 0], x1[:, 1]) < R - row_h(scene)
        row = scene.series("remesh")
        return dict(nodes_in=nin, tets_in=tin, nodes_out=m.node_count, tets_out=m.tet_count,
                    h_mean_m=row["target_edge[m]"][0], time=dt,
                    volume_rel_error=m.volume() / v0 - 1,
                    hardness_max_err_HV=float(np.max(np.abs(err))),
                    hardness_rms_err_HV=float(np.sqrt(np.mean(err ** 2))),
                    hardness_rms_err_interior_HV=float(np.sqrt(np.mean(err[inner] ** 2))),
                    linear_max_err_interior=float(np.max(lin[inner])),
                    linear_max_err_boundary=float(np.max(lin[~inner])),
                    min_dihedral_deg=m.quality()["min_dihedral_deg"])


def run(levels, repeat):
    rows = []
    for nr, nz in levels:
        t1, t9 = [], []
        for _ in range(repeat):
            r1 = one(nr, nz, 0)
            t1.append(r1["time"])
            t9.append(one(nr, nz, EXTRA)["time"])
        r1.pop("time")
        row = dict(nr=nr, nz=nz, **r1, time_1field_s=statistics.median(t1),
                   time_33fields_s=statistics.median(t9), repeats=repeat)
        row["transfer_per_field_s"] = (row["time_33fields_s"] - row["time_1field_s"]) / EXTRA
        rows.append(row)
        print(" ".join(f"{k}={row[k]:.4g}" if isinstance(row[k], float) else f"{k}={row[k]}"
                       for k in COLUMNS), flush=True)
    return rows


def svg(rows, path):
    """Two log-log panels: hardness error against h, and remesh time against tets."""
    W, H, M = 360, 260, 50
    panels = [("mean edge h (m)", "hardness error (HV)", "h_mean_m",
               [("hardness_max_err_HV", "#c00", "max"), ("hardness_rms_err_HV", "#06c", "rms"),
                ("hardness_rms_err_interior_HV", "#090", "rms interior")]),
              ("tets after remesh", "remesh wall time (s)", "tets_out",
               [("time_1field_s", "#c00", "1 field"), ("time_33fields_s", "#06c", "33 fields")])]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{H + 30}" '
           'font-family="sans-serif" font-size="11">']
    for p, (xl, yl, xk, series) in enumerate(panels):
        ox = p * W
        xs = [r[xk] for r in rows]
        ys = [r[k] for k, _, _ in series for r in rows if r[k] > 0]
        lx0, lx1 = math.log10(min(xs)), math.log10(max(xs))
        ly0, ly1 = math.log10(min(ys)), math.log10(max(ys))
        lx1, ly1 = max(lx1, lx0 + 1e-9), max(ly1, ly0 + 1e-9)

        def X(v):
            return ox + M + (math.log10(v) - lx0) / (lx1 - lx0) * (W - 2 * M)

        def Y(v):
            return H - M + 20 - (math.log10(v) - ly0) / (ly1 - ly0) * (H - 2 * M)

        out.append(f'<rect x="{ox + M}" y="{M - 30}" width="{W - 2 * M}" height="{H - 2 * M + 10}" '
                   'fill="none" stroke="#888"/>')
        out.append(f'<text x="{ox + W / 2}" y="{H + 5}" text-anchor="middle">{xl}</text>')
        out.append(f'<text x="{ox + 12}" y="{H / 2}" transform="rotate(-90 {ox + 12} {H / 2})" '
                   f'text-anchor="middle">{yl}</text>')
        for k, colour, label in series:
            pts = [(X(r[xk]), Y(r[k])) for r in rows if r[k] > 0]
            out.append('<polyline fill="none" stroke="%s" points="%s"/>' % (
                colour, " ".join(f"{a:.1f},{b:.1f}" for a, b in pts)))
            for a, b in pts:
                out.append(f'<circle cx="{a:.1f}" cy="{b:.1f}" r="2.5" fill="{colour}"/>')
            a, b = pts[-1]
            out.append(f'<text x="{a + 4:.1f}" y="{b:.1f}" fill="{colour}">{label}</text>')
        for v, lab in ((min(xs), f"{min(xs):.3g}"), (max(xs), f"{max(xs):.3g}")):
            out.append(f'<text x="{X(v):.1f}" y="{H - M + 34}" text-anchor="middle">{lab}</text>')
        for v in (min(ys), max(ys)):
            out.append(f'<text x="{ox + M - 4}" y="{Y(v):.1f}" text-anchor="end">{v:.3g}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the three coarsest levels, one run")
    ap.add_argument("--repeat", type=int, default=3, help="runs per level (median)")
    ap.add_argument("--out", default="docs")
    a = ap.parse_args()
    levels = LEVELS[:3] if a.quick else LEVELS
    rows = run(levels, 1 if a.quick else a.repeat)
    # observed order of the hardness error in the mean edge length, finest two levels
    if len(rows) >= 2:
        r0, r1 = rows[-2], rows[-1]
        order = math.log(r0["hardness_rms_err_HV"] / r1["hardness_rms_err_HV"]) / \
            math.log(r0["h_mean_m"] / r1["h_mean_m"])
        print(f"observed order of the RMS hardness error (two finest levels): {order:.2f}")
    csv_path = os.path.join(a.out, "remesh_accuracy.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in COLUMNS})
    svg(rows, os.path.join(a.out, "remesh_accuracy.svg"))
    print(f"wrote {csv_path} and remesh_accuracy.svg")


if __name__ == "__main__":
    main()
