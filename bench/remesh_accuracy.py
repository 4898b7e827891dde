#!/usr/bin/env python3
"""What accuracy costs in the remesh plugin: a faceted cylinder (R = 10 mm, L = 20 mm) at
several input resolutions n, each remeshed with target_edge = its own mean boundary edge (the
plugin's default, 0), carrying a smooth hardness field on the nodes.  For each level: element
count before and after, the remesh wall and CPU time (medians of several runs; the CPU time is
what counts on a loaded machine) with 1 node field and with 33 (the 32 extra ones cost the
field transfer), the volume error after the remesh, and the error of
the transferred hardness against its closed form at the new nodes (max and RMS; and at the
nodes with r < R - h, away from the curved side where new nodes lie outside the old facets and
are snapped).  A linear field rides along: exact to round-off at the nodes inside the part (the
transfer is barycentric); at the boundary nodes its error is the snapping's.  Writes
docs/remesh_accuracy.csv and docs/remesh_accuracy.svg (plain SVG, standard library only).

    PYTHONPATH=build WEAR_PLUGIN_PATH=build/plugins/remesh WEAR_DATA_PATH=data \\
        python3 bench/remesh_accuracy.py [--quick] [--repeat N]

With --chisel (or --chisel-only) it also remeshes a worn chisel at four sizes: the geometry
plugin's seed-000 chisel point meshed at target_edge e, worn by archard (a uniform 100 kPa on the
faces that meet the soil: the front, the nose's slanted sides and the underside of the front
60 mm; W = 1e-12 m^2/N over 5 km in two outer steps, about 0.5-0.9 mm deep), then remeshed with
target_edge = e, carrying a smooth hardness field (harder towards the carbide nose) and a linear
field on the nodes.  Columns as
for the cylinder, plus the CPU time of the step and the sharp-edge (feature) length before and
after; a size whose remesh is refused gets a row with the message in `failed` (and is left out
of the plot).  Writes docs/remesh_chisel.csv and docs/remesh_chisel.svg.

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
           "linear_max_err_interior", "linear_max_err_boundary", "min_dihedral_deg", "repeats",
           "cpu_1field_s", "cpu_33fields_s", "cpu_transfer_per_field_s"]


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
        t0, c0 = time.perf_counter(), time.process_time()
        scene.step()
        dt, dc = time.perf_counter() - t0, time.process_time() - c0
        m = scene.mesh
        x1 = m.nodes
        err = scene.field("hardness") - hardness(x1)
        lin = np.abs(scene.field("linear") - linear(x1))
        inner = np.hypot(x1[:, 0], x1[:, 1]) < R - row_h(scene)
        on_boundary = np.zeros(m.node_count, dtype=bool)
        on_boundary[np.asarray(m.tris).ravel()] = True
        row = scene.series("remesh")
        return dict(nodes_in=nin, tets_in=tin, nodes_out=m.node_count, tets_out=m.tet_count,
                    h_mean_m=row["target_edge[m]"][0], time=dt, cpu=dc,
                    volume_rel_error=m.volume() / v0 - 1,
                    hardness_max_err_HV=float(np.max(np.abs(err))),
                    hardness_rms_err_HV=float(np.sqrt(np.mean(err ** 2))),
                    hardness_rms_err_interior_HV=float(np.sqrt(np.mean(err[inner] ** 2))),
                    linear_max_err_interior=float(np.max(lin[~on_boundary])),
                    linear_max_err_boundary=float(np.max(lin[on_boundary])),
                    min_dihedral_deg=m.quality()["min_dihedral_deg"])


CHISEL_LEVELS = [0.012, 0.008, 0.006, 0.004]  # target_edge of the chisel and of its remesh, m
CHISEL_COLUMNS = ["target_edge_m", "nodes_in", "tets_in", "nodes_out", "tets_out",
                  "time_s", "cpu_s", "volume_rel_error", "volume_offset_m",
                  "feature_length_before_m",
                  "feature_length_rel_change", "hole_wall_ridges_before_m",
                  "hole_wall_ridges_after_m", "hardness_max_err_HV", "hardness_rms_err_HV",
                  "linear_max_err_interior", "linear_max_err_boundary", "snapped_nodes",
                  "max_snap_m", "min_dihedral_deg", "max_depth_m", "repeats", "failed"]
CHISEL_LENGTH = 0.25  # the chisel's default length (data/tools/chisel.toml): the nose at x = L


def chisel_hardness(x):
    """Harder towards the nose (the carbide's neighbourhood), with a smooth variation across."""
    return (450.0 + 300.0 * np.exp(-(CHISEL_LENGTH - x[:, 0]) / 0.03)
            + 40.0 * np.cos(2 * math.pi * x[:, 1] / 0.05))


def worn_chisel(edge):
    """The chisel meshed at edge (m) worn by archard: returns (worn mesh, largest depth)."""
    from pywear import geometry
    mesh = geometry.chisel(target_edge=edge)
    with pywear.Scene() as scene:
        scene.set_mesh(mesh)
        tool = scene.surface_from_mesh("tool")
        x = np.array(tool.nodes)
        t = np.array(tool.tris)
        a, b, c = x[t[:, 0]], x[t[:, 1]], x[t[:, 2]]
        n = np.cross(b - a, c - a)
        area = 0.5 * np.linalg.norm(n, axis=1)
        n /= 2 * area[:, None]
        cx = (a[:, 0] + b[:, 0] + c[:, 0]) / 3
        loaded = (n[:, 0] > 0.2) | ((n[:, 2] < -0.9) & (cx > CHISEL_LENGTH - 0.06))
        p = 1e5  # Pa
        scene.add_field("contact_force_slip", "N m", location="surface", surface="tool")[:] = \
            np.where(loaded, p * area * 1.0, 0.0)  # a window of 1 m of sliding
        scene.add_field("normal_impulse", "N s", location="surface", surface="tool")[:] = \
            np.where(loaded, p * area * 1e-3, 0.0)
        scene.add_effect("archard", W=1e-12, window_distance=1.0, target_distance=5000.0,
                         max_step=2500.0)
        scene.setup()
        scene.step()
        scene.step()
        depth = float(scene.series("archard")["max_depth[m]"][-1])
        return scene.mesh.copy(), depth


def feature_length(mesh, feature_angle=30.0, apart="mount"):
    """Total length (m) of the boundary edges that are sharp (normals of their two triangles
    more than feature_angle apart, the remesh effect's default) or region boundaries, and
    separately of the sharp edges inside region `apart`: the chisel's bolt-hole walls are
    16-gon prisms whose 22.5 degree ridges are not features, so Mesh_3 facets cut across them
    and leave ridges steeper than 30 degrees here and there, different in every mesh."""
    apart_id = mesh.regions.get(apart, -1)
    x = np.asarray(mesh.nodes)
    t = np.asarray(mesh.tris)
    reg = np.asarray(mesh.tri_regions)
    n = np.cross(x[t[:, 1]] - x[t[:, 0]], x[t[:, 2]] - x[t[:, 0]])
    n /= np.linalg.norm(n, axis=1)[:, None]
    edges = {}
    for k in range(3):
        for tri, (a, b) in enumerate(zip(t[:, k], t[:, (k + 1) % 3])):
            edges.setdefault((min(a, b), max(a, b)), []).append(tri)
    cos_lim = math.cos(math.radians(feature_angle))
    total = inside = 0.0
    for (a, b), tris in edges.items():
        t0, t1 = tris[0], tris[-1]
        length = float(np.linalg.norm(x[a] - x[b]))
        if reg[t0] != reg[t1]:
            total += length
        elif np.dot(n[t0], n[t1]) < cos_lim:
            if reg[t0] == apart_id:
                inside += length
            else:
                total += length
    return total, inside


def chisel_one(worn, target):
    with pywear.Scene() as scene:
        scene.set_mesh(worn.copy())
        x0 = scene.mesh.nodes.copy()
        scene.add_field("hardness", "HV", location="node")[:] = chisel_hardness(x0)
        scene.add_field("linear", "1", location="node")[:] = linear(x0)
        nin, tin = scene.mesh.node_count, scene.mesh.tet_count
        scene.add_effect("remesh", seed=7, target_edge=target)
        scene.setup()
        t0, c0 = time.perf_counter(), time.process_time()
        scene.step()
        dt, dc = time.perf_counter() - t0, time.process_time() - c0
        m = scene.mesh
        x1 = m.nodes
        err = scene.field("hardness") - chisel_hardness(x1)
        lin = np.abs(scene.field("linear") - linear(x1))
        on_boundary = np.zeros(m.node_count, dtype=bool)
        on_boundary[np.asarray(m.tris).ravel()] = True
        row = {k.split("[", 1)[0]: float(v[0]) for k, v in scene.series("remesh").items()}
        (f0, w0), (f1, w1) = feature_length(worn), feature_length(m)
        return dict(target_edge_m=target, nodes_in=nin, tets_in=tin, nodes_out=m.node_count,
                    tets_out=m.tet_count, time_s=dt, cpu_s=dc,
                    volume_rel_error=row["volume_after"] / row["volume_before"] - 1,
                    volume_offset_m=row["volume_offset"],
                    feature_length_before_m=f0, feature_length_rel_change=f1 / f0 - 1,
                    hole_wall_ridges_before_m=w0, hole_wall_ridges_after_m=w1,
                    hardness_max_err_HV=float(np.max(np.abs(err))),
                    hardness_rms_err_HV=float(np.sqrt(np.mean(err ** 2))),
                    linear_max_err_interior=float(np.max(lin[~on_boundary])),
                    linear_max_err_boundary=float(np.max(lin[on_boundary])),
                    snapped_nodes=int(row["snapped_nodes"]), max_snap_m=row["max_snap"],
                    min_dihedral_deg=m.quality()["min_dihedral_deg"])


def print_row(row, columns):
    print(" ".join(f"{k}={row[k]:.4g}" if isinstance(row[k], float) else f"{k}={row[k]}"
                   for k in columns), flush=True)


def run_chisel(levels, repeat):
    rows = []
    for target in levels:
        worn, depth = worn_chisel(target)
        print(f"worn chisel at {target} m: {worn.node_count} nodes, {worn.tet_count} tets, "
              f"largest depth {depth * 1e3:.3f} mm", flush=True)
        try:
            runs = [chisel_one(worn, target) for _ in range(repeat)]
        except pywear.MeshError as e:
            # a size whose remesh is refused is a result too: recorded, not plotted
            why = str(e).splitlines()
            print(f"  remesh refused at {target} m: {why[0]} ... {why[-1]}", flush=True)
            row = {k: float("nan") for k in CHISEL_COLUMNS}
            row.update(target_edge_m=target, nodes_in=worn.node_count, tets_in=worn.tet_count,
                       max_depth_m=depth, repeats=0, failed=" ".join(why))
            rows.append(row)
            continue
        row = dict(runs[-1], time_s=statistics.median(r["time_s"] for r in runs),
                   cpu_s=statistics.median(r["cpu_s"] for r in runs), max_depth_m=depth,
                   repeats=repeat, failed="")
        rows.append(row)
        print_row(row, CHISEL_COLUMNS)
    return rows


def chisel_svg(rows, path):
    """Two log-log panels: hardness error against target_edge, CPU time against tets."""
    panels = [("target_edge (m)", "hardness error (HV)", "target_edge_m",
               [("hardness_max_err_HV", "#c00", "max"), ("hardness_rms_err_HV", "#06c", "rms")]),
              ("tets after remesh", "remesh time (s)", "tets_out",
               [("cpu_s", "#c00", "CPU"), ("time_s", "#06c", "wall")])]
    _panels_svg([r for r in rows if not r["failed"]], panels, path)


def _panels_svg(rows, panels, path, W=360, H=260, M=50):
    """Two log-log panels side by side, each W x H px with margin M."""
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


def run(levels, repeat):
    rows = []
    for nr, nz in levels:
        t1, t9, c1, c9 = [], [], [], []
        for _ in range(repeat):
            r1 = one(nr, nz, 0)
            r9 = one(nr, nz, EXTRA)
            t1.append(r1.pop("time"))
            c1.append(r1.pop("cpu"))
            t9.append(r9["time"])
            c9.append(r9["cpu"])
        row = dict(nr=nr, nz=nz, **r1, time_1field_s=statistics.median(t1),
                   time_33fields_s=statistics.median(t9), cpu_1field_s=statistics.median(c1),
                   cpu_33fields_s=statistics.median(c9), repeats=repeat)
        row["transfer_per_field_s"] = (row["time_33fields_s"] - row["time_1field_s"]) / EXTRA
        row["cpu_transfer_per_field_s"] = (row["cpu_33fields_s"] - row["cpu_1field_s"]) / EXTRA
        rows.append(row)
        print_row(row, COLUMNS)
    return rows


def svg(rows, path):
    """Two log-log panels: hardness error against h, and remesh time against tets."""
    panels = [("mean edge h (m)", "hardness error (HV)", "h_mean_m",
               [("hardness_max_err_HV", "#c00", "max"), ("hardness_rms_err_HV", "#06c", "rms"),
                ("hardness_rms_err_interior_HV", "#090", "rms interior")]),
              ("tets after remesh", "remesh CPU time (s)", "tets_out",
               [("cpu_1field_s", "#c00", "1 field"), ("cpu_33fields_s", "#06c", "33 fields")])]
    _panels_svg(rows, panels, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the three coarsest levels, one run")
    ap.add_argument("--repeat", type=int, default=3, help="runs per level (median)")
    ap.add_argument("--out", default="docs")
    ap.add_argument("--chisel", action="store_true", help="also the worn chisel")
    ap.add_argument("--chisel-only", action="store_true", help="only the worn chisel")
    a = ap.parse_args()
    if a.chisel or a.chisel_only:
        crows = run_chisel(CHISEL_LEVELS[:2] if a.quick else CHISEL_LEVELS,
                           1 if a.quick else a.repeat)
        path = os.path.join(a.out, "remesh_chisel.csv")
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=CHISEL_COLUMNS)
            w.writeheader()
            for r in crows:
                w.writerow({k: r[k] for k in CHISEL_COLUMNS})
        chisel_svg(crows, os.path.join(a.out, "remesh_chisel.svg"))
        print(f"wrote {path} and remesh_chisel.svg")
        if a.chisel_only:
            return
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
