#!/usr/bin/env python3
"""Plot and table of bench/dem_sweep_speeds.py: draft and CNSP x s^2 against speed (ours and
seed 001's EDEM), and the draft along the travel of every pass (the zones).

    python3 bench/dem_sweep_plot.py docs/dem_sweep.csv out.svg [cache folder with the series
        [the sweep's mesh .npz: also the wear's split over the sweep's faces]]
"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import svg_plot  # noqa: E402

SEED_COLOUR = "#000000"
COLOURS = {1.5: "#ff7f0e", 2.0: "#1f77b4", 3.0: "#2ca02c", 4.0: "#9467bd"}  # by s


def colour(s):
    return COLOURS.get(float(s), "#d62728")


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            if k not in ("study",):
                try:
                    r[k] = float(v)
                except (TypeError, ValueError):
                    pass
    return rows


def _seed_points(rows):
    seen = {}
    for r in rows:
        seen[r["speed"]] = (r["seed_tr"], r["seed_cnsp"])
    return sorted((v, tr, c) for v, (tr, c) in seen.items())


def _speed_panel(ax, rows, col, err, seed_col, title, ylabel):
    parts = ax.frame(title, "speed (m/s)", ylabel)
    seed = _seed_points(rows)
    parts.append(svg_plot.polyline([(ax.X(v), ax.Y(x)) for v, *_y in seed
                                    for x in [_y[seed_col]]], SEED_COLOUR))
    for v, *y in seed:
        parts.append(svg_plot.marker(ax.X(v), ax.Y(y[seed_col]), SEED_COLOUR, 4,
                                     f"seed 001 EDEM: {y[seed_col]:g}"))
    by_s = {}
    for r in rows:
        if r.get("variant", "window") not in ("window", ""):
            continue
        by_s.setdefault(r["s"], {})[r["speed"]] = r  # a pass in both studies counts once
    for s, passes in sorted(by_s.items()):
        pts = sorted((v, r[col], r[err]) for v, r in passes.items())
        c = colour(s)
        if len(pts) > 1:
            parts.append(svg_plot.polyline([(ax.X(v), ax.Y(y)) for v, y, _ in pts], c))
        for v, y, e in pts:
            parts.append(svg_plot.errorbar(ax.X(v), ax.Y(y - 2 * e), ax.Y(y + 2 * e), c))
            parts.append(svg_plot.marker(ax.X(v), ax.Y(y), c, 3, f"s = {s:g}: {y:.1f} +- {e:.1f}"))
    return parts


def _legend(x, y, rows):
    parts = [svg_plot.marker(x, y, SEED_COLOUR, 4), svg_plot.text(x + 8, y + 4,
                                                                  "seed 001, EDEM (CS)")]
    for k, s in enumerate(sorted({r["s"] for r in rows})):
        parts += [svg_plot.marker(x, y + 16 * (k + 1), colour(s), 3),
                  svg_plot.text(x + 8, y + 16 * (k + 1) + 4,
                                f"ours, R = 1.5 mm x {s:g} (bars: 2 std. errors)")]
    return parts


def _shortcut_panel(ax, rows):
    """What each shortcut changes: the window pass over the variant that undoes it, - 1."""
    parts = ax.frame("shortcuts, s = 3, 1.5 m/s: window / variant - 1", "", "relative (%)")
    base = {r["s"]: r for r in rows if r["study"] == "shortcuts" and r["variant"] == "window"}
    var = [r for r in rows if r["study"] == "shortcuts" and r["variant"] != "window"
           and r["s"] in base]
    for k, r in enumerate(var):
        b = base[r["s"]]
        for j, (col, err, c) in enumerate((("draft", "draft_err", "#1f77b4"),
                                            ("cnsp", "cnsp_err", "#2ca02c"))):
            v = 100 * (b[col] / r[col] - 1)
            e = 100 * abs(b[col] / r[col]) * ((r[err] / r[col]) ** 2
                                              + (b[err] / b[col]) ** 2) ** 0.5
            x = ax.X(k + 0.85 + 0.3 * j)
            parts.append(svg_plot.errorbar(x, ax.Y(max(ax.y0, v - 2 * e)),
                                           ax.Y(min(ax.y1, v + 2 * e)), c))
            parts.append(svg_plot.marker(x, ax.Y(min(max(v, ax.y0), ax.y1)), c, 3,
                                         f"{r['variant']} {col}: {v:+.0f} +- {e:.0f} %"))
        parts.append(svg_plot.text(ax.X(k + 1), ax.Y(ax.y0) + 16, r["variant"], 10, "middle"))
    parts.append(svg_plot.text(ax.X(0.55), ax.Y(ax.y1) + 14, "draft", 10, colour="#1f77b4"))
    parts.append(svg_plot.text(ax.X(0.55), ax.Y(ax.y1) + 28, "CNSP", 10, colour="#2ca02c"))
    return parts


def _has_aw(r):
    return isinstance(r.get("aw_mm"), float) and r["aw_mm"] > 0


def _finest_speeds(rows):
    """{speed: row} of the finest s with an AW at every speed it ran (the speeds study)."""
    by_s = {}
    for r in rows:
        if r["study"] == "speeds" and r.get("variant", "window") == "window" and _has_aw(r):
            by_s.setdefault(r["s"], {})[r["speed"]] = r
    return by_s[min(by_s)] if by_s else {}


def _aw_trend_panel(ax, rows):
    """AW over 1.5 m/s's, the seed's and ours: ours per metre of travel (the test zone's AW;
    every pass has the same test zone) and per second (x speed: a fixed simulated time)."""
    parts = ax.frame("AW trend: AW / AW at 1.5 m/s", "speed (m/s)", "ratio to 1.5 m/s")
    seed = sorted({r["speed"]: r["seed_aw_mm"] for r in rows if _has_aw(r)}.items())
    ref = dict(seed).get(1.5)
    ours = _finest_speeds(rows)
    if ref is None or 1.5 not in ours:
        return parts
    parts.append(svg_plot.polyline([(ax.X(v), ax.Y(a / ref)) for v, a in seed], SEED_COLOUR))
    for v, a in seed:
        parts.append(svg_plot.marker(ax.X(v), ax.Y(a / ref), SEED_COLOUR, 4,
                                     f"seed 001 AW {a:g} mm: {a / ref:.2f}"))
    b = ours[1.5]
    for label, scale, c in (("per metre", lambda v: 1.0, "#1f77b4"),
                            ("per second", lambda v: v / 1.5, "#9467bd")):
        pts = []
        for v, r in sorted(ours.items()):
            q = r["aw_mm"] / b["aw_mm"] * scale(v)
            e = q * ((r["aw_err_mm"] / r["aw_mm"]) ** 2 + (b["aw_err_mm"] / b["aw_mm"]) ** 2
                     * (v != 1.5)) ** 0.5
            pts.append((v, q, e))
        parts.append(svg_plot.polyline([(ax.X(v), ax.Y(q)) for v, q, _ in pts], c))
        for v, q, e in pts:
            parts.append(svg_plot.errorbar(ax.X(v), ax.Y(q - 2 * e), ax.Y(q + 2 * e), c))
            parts.append(svg_plot.marker(ax.X(v), ax.Y(q), c, 3,
                                         f"ours {label}: {q:.2f} +- {e:.2f}"))
        k = max(pts)
        parts.append(svg_plot.text(ax.X(k[0]) - 4, ax.Y(k[1]) - 6, f"ours, {label}", 10, "end",
                                   c))
    return parts


def _aw_absolute_panel(ax, rows):
    parts = ax.frame("AW (mm), log scale: seed 001 against ours", "speed (m/s)", "AW (mm)")
    seed = sorted({r["speed"]: r["seed_aw_mm"] for r in rows if _has_aw(r)}.items())
    parts.append(svg_plot.polyline([(ax.X(v), ax.Y(a)) for v, a in seed], SEED_COLOUR))
    for v, a in seed:
        parts.append(svg_plot.marker(ax.X(v), ax.Y(a), SEED_COLOUR, 4, f"seed 001: {a:g} mm"))
    ours = sorted(_finest_speeds(rows).items())
    if ours:
        c = colour(ours[0][1]["s"])
        parts.append(svg_plot.polyline([(ax.X(v), ax.Y(r["aw_mm"])) for v, r in ours], c))
        for v, r in ours:
            parts.append(svg_plot.marker(ax.X(v), ax.Y(r["aw_mm"]), c, 3,
                                         f"ours (test zone, {1e3 * r['test_travel']:.0f} mm of "
                                         f"travel): {r['aw_mm']:.3g} mm"))
    return parts


def _s_panel(ax, rows):
    """The s-study at 1.5 m/s: draft, CNSP x s^2 and AW over their values at the finest s."""
    parts = ax.frame("s-study, 1.5 m/s: value / value at the finest s", "coarse-graining s",
                     "ratio")
    st = {r["s"]: r for r in rows if r["study"] == "s-study" and _has_aw(r)}
    if len(st) < 2:
        return parts
    fine = st[min(st)]
    for j, (col, err, c, name) in enumerate((("draft", "draft_err", "#1f77b4", "draft"),
                                             ("cnsp_x_s2", "cnsp_err", "#2ca02c", "CNSP x s^2"),
                                             ("aw_mm", "aw_err_mm", "#d62728", "AW"))):
        pts = []
        for s_, r in sorted(st.items()):
            e_r = r[err] * (s_ ** 2 if col == "cnsp_x_s2" else 1) / r[col]
            e_f = fine[err] * (fine["s"] ** 2 if col == "cnsp_x_s2" else 1) / fine[col]
            q = r[col] / fine[col]
            pts.append((s_ + 0.03 * (j - 1), q,
                        q * (e_r ** 2 + e_f ** 2 * (r is not fine)) ** 0.5))
        parts.append(svg_plot.polyline([(ax.X(x), ax.Y(q)) for x, q, _ in pts], c))
        for x, q, e in pts:
            parts.append(svg_plot.errorbar(ax.X(x), ax.Y(max(ax.y0, q - 2 * e)),
                                           ax.Y(min(ax.y1, q + 2 * e)), c))
            parts.append(svg_plot.marker(ax.X(x), ax.Y(q), c, 3, f"{name}: {q:.2f} +- {e:.2f}"))
        parts.append(svg_plot.text(ax.X(ax.x0) + 6, ax.Y(ax.y1) + 14 * (j + 1), name, 10,
                                   colour=c))
    return parts


def plot(rows, path, cache=None):
    shortcuts = [r for r in rows if r["study"] == "shortcuts"]
    rows = [r for r in rows if r.get("variant", "window") in ("window", "")]
    speeds = [r["speed"] for r in rows]
    xlim = (min(speeds + [1.0]) - 0.2, max(speeds + [3.0]) + 0.2)
    tr = [r["seed_tr"] for r in rows] + [r["draft"] + 2 * r["draft_err"] for r in rows] + \
        [r["draft"] - 2 * r["draft_err"] for r in rows] + [0.0]
    cn = [r["seed_cnsp"] for r in rows] + [r["cnsp_x_s2"] + 2 * r["cnsp_err"] * r["s"] ** 2
                                           for r in rows] + [0.0]
    for r in rows:
        r["cnsp_x_s2_err"] = r["cnsp_err"] * r["s"] ** 2
    w, h = 420, 320
    a1 = svg_plot.Axes(0, 0, w, h, 58, xlim, (min(tr), 1.1 * max(tr)))
    a2 = svg_plot.Axes(w, 0, w, h, 58, xlim, (min(cn), 1.1 * max(cn)))
    parts = _speed_panel(a1, rows, "draft", "draft_err", 0, "draft (TR), 60 mm deep",
                         "draft (N)")
    parts += _speed_panel(a2, rows, "cnsp_x_s2", "cnsp_x_s2_err", 1,
                          "contacts on the sweep (CNSP) x s^2", "CNSP x s^2")
    parts += _legend(w * 2 + 10, 50, rows)
    if any(r["variant"] != "window" for r in shortcuts):
        n = sum(r["variant"] != "window" for r in shortcuts)
        a4 = svg_plot.Axes(2 * w, h, w, h, 58, (0.5, n + 0.5), (-60.0, 60.0))
        parts += _shortcut_panel(a4, shortcuts)
    width = 3 * w
    series = []
    for r in rows:
        f = None if cache is None else os.path.join(cache, f"pass_s{r['s']:g}_v{r['speed']:g}.npz")
        if f and os.path.exists(f) and (r["s"], r["speed"]) not in [q[:2] for q in series]:
            d = np.load(f)
            series.append((r["s"], r["speed"], d["x_tool"], d["draft"], d["zone"]))
    height = h
    if series:
        xs = np.concatenate([q[2] for q in series])
        ds = np.concatenate([q[3] for q in series])
        a3 = svg_plot.Axes(0, h, 2 * w, h, 58, (float(xs.min()), float(xs.max())),
                           (min(0.0, float(ds.min())), float(ds.max())))
        parts += a3.frame("draft along the travel (one outer step a point; test zone "
                          "between the dashed lines)", "leading edge x (m)", "draft (N)")
        dash = {v: k for k, v in enumerate(sorted({q[1] for q in series}))}
        for s, v, x, d, z in series:
            c = colour(s)
            width_line = 0.6 + 0.5 * dash[v]
            parts.append(svg_plot.polyline([(a3.X(a), a3.Y(b)) for a, b in zip(x, d)], c,
                                           width_line))
            k = len(x) - 1
            parts.append(svg_plot.text(a3.X(x[k]) + 3, a3.Y(d[k]), f"s {s:g}, {v:g} m/s",
                                       9, colour=c))
        x_test = [float(x[z == 1].min()) for _, _, x, _, z in series if np.any(z == 1)]
        for xt in sorted(set(round(v, 4) for v in x_test))[:1]:
            y0, y1 = a3.Y(a3.y0), a3.Y(a3.y1)
            parts.append(f'<line x1="{a3.X(xt):.1f}" x2="{a3.X(xt):.1f}" y1="{y0:.1f}" '
                         f'y2="{y1:.1f}" stroke="#888" stroke-dasharray="4 3"/>')
        height = 2 * h
    aw_rows = [r for r in rows if _has_aw(r)]
    if aw_rows:
        ours = _finest_speeds(rows)
        trend = [1.0] + [r["seed_aw_mm"] / ours[1.5]["seed_aw_mm"] for r in ours.values()] \
            if 1.5 in ours else [1.0]
        if 1.5 in ours:
            b = ours[1.5]
            trend += [(r["aw_mm"] + 2 * r["aw_err_mm"]) / b["aw_mm"] * f
                      for v, r in ours.items() for f in (1.0, v / 1.5)]
        a5 = svg_plot.Axes(0, height, w, h, 58, xlim, (0.0, 1.1 * max(trend)))
        parts += _aw_trend_panel(a5, rows)
        vals = [r["aw_mm"] for r in aw_rows] + [r["seed_aw_mm"] for r in aw_rows]
        a6 = svg_plot.Axes(w, height, w, h, 58, xlim, (min(vals), max(vals)), ylog=True)
        parts += _aw_absolute_panel(a6, rows)
        st = [r for r in aw_rows if r["study"] == "s-study"]
        if len(st) > 1:
            fine = {c: min(st, key=lambda r: r["s"])[c] for c in ("draft", "cnsp_x_s2", "aw_mm")}
            q = [r[c] / fine[c] for r in st for c in fine] + [1.0]
            a7 = svg_plot.Axes(2 * w, height, w, h, 58,
                               (min(r["s"] for r in st) - 0.2, max(r["s"] for r in st) + 0.2),
                               (min(0.0, min(q)), 1.3 * max(q)))
            parts += _s_panel(a7, rows)
        height += h
    svg_plot.write(path, width, height, parts)


def markdown(rows):
    head = ("| study | variant | s (R mm) | speed (m/s) | draft (N) | seed TR (N) | draft vs seed | "
            "CNSP | CNSP x s^2 | seed CNSP | vs seed | vertical (N) | particles (max) | "
            "particle-steps (awake) | CPU s (load) |\n|" + "---|" * 15)
    out = [head]
    for r in rows:
        out.append(
            f"| {r['study']} | {r.get('variant') or 'window'} | {r['s']:g} ({1e3 * r['radius']:g}) | {r['speed']:g} | "
            f"{r['draft']:.1f} ± {r['draft_err']:.1f} | {r['seed_tr']:g} | "
            f"{100 * r['draft_vs_seed']:+.0f} % | {r['cnsp']:.0f} ± {r['cnsp_err']:.0f} | "
            f"{r['cnsp_x_s2']:.0f} | {r['seed_cnsp']:g} | {100 * r['cnsp_x_s2_vs_seed']:+.0f} % | "
            f"{r['vertical']:.1f} ± {r['vertical_err']:.1f} | {r['max_particles']:.0f} | "
            f"{r['particle_steps']:.3g} ({r['awake_steps']:.3g}) | {r['cpu_s']:.0f} "
            f"({r['load']:.0f}) |")
    return "\n".join(out)


def aw_markdown(rows):
    """The wear table: AW over the test zone (W = 0.8e-12 m^2/N) against the seed's, its trend
    over speed (ratios to 1.5 m/s) and what it is made of, one row per pass with an AW."""
    ours = _finest_speeds(rows)
    b = ours.get(1.5)
    head = ("| study | s | speed (m/s) | AW ours (mm) | seed AW (mm) | seed / ours | ratio to "
            "1.5 m/s: ours per m (per s) | seed | sum F_n slip / travel (N) | mean F_n (N) | "
            "slip / travel | deepest triangle (mm) | test travel (mm) |\n|" + "---|" * 13)
    out = [head]
    for r in rows:
        if not _has_aw(r) or r.get("variant", "window") != "window":
            continue
        same = r["study"] == "speeds" and b is not None and r["s"] == b["s"]
        ratio = (f"{r['aw_mm'] / b['aw_mm']:.2f} "
                 f"({r['aw_mm'] / b['aw_mm'] * r['speed'] / 1.5:.2f})" if same else "")
        seed_ratio = f"{r['seed_aw_mm'] / b['seed_aw_mm']:.2f}" if same else ""
        out.append(
            f"| {r['study']} | {r['s']:g} | {r['speed']:g} | {r['aw_mm']:.3g} ± "
            f"{r['aw_err_mm']:.2g} | {r['seed_aw_mm']:g} | {r['seed_aw_mm'] / r['aw_mm']:.3g} | "
            f"{ratio} | {seed_ratio} | {r['wear_rate']:.0f} ± {r['wear_rate_err']:.0f} | "
            f"{r['normal_force']:.0f} | {r['slip'] / r['test_travel']:.3g} | "
            f"{r['depth_max_mm']:.2g} | {1e3 * r['test_travel']:.0f} |")
    return "\n".join(out)


def _face_groups(mesh):
    """Each triangle's group: its region (wing, edge, shank) and, for faces lying flat, top or
    bottom (by the centroid's height), for the vertical ones side.  (group names, index)"""
    m = np.load(mesh)
    n, t = m["nodes"], m["tris"]
    normal = np.cross(n[t[:, 1]] - n[t[:, 0]], n[t[:, 2]] - n[t[:, 0]])
    flat = np.abs(normal[:, 2]) > 0.5 * np.linalg.norm(normal, axis=1)
    zc = n[t].mean(axis=1)[:, 2]
    mid = 0.5 * (n[:, 2].min() + n[:, 2].max())
    names = [str(m["region_names"][k]) + (" " + ("top" if z > mid else "bottom") if f
                                          else " side")
             for k, f, z in zip(m["regions"], flat, zc)]
    groups = sorted(set(names))
    return groups, np.array([groups.index(g) for g in names])


def region_markdown(rows, cache, mesh):
    """Where the wear input goes on the sweep, one row per face group: its share of the area,
    and per speed of the speeds study (its cached per-triangle sums) its share of sum F_n slip,
    its share of the normal impulse and its mean depth over the whole sweep's AW."""
    groups, index = _face_groups(mesh)
    passes = []
    for v, r in sorted(_finest_speeds(rows).items()):
        f = os.path.join(cache, f"pass_s{r['s']:g}_v{v:g}.npz")
        if os.path.exists(f):
            d = np.load(f)
            if "tri_slip_force" in d:
                passes.append((v, d["tri_area"], d["tri_slip_force"], d["tri_impulse"]))
    if not passes:
        return ""
    out = ["| faces | area | " + " | ".join(f"{v:g} m/s: F_n slip, impulse, depth / AW"
                                              for v, *_ in passes) + " |",
           "|---|---|" + "---|" * len(passes)]
    a = passes[0][1]
    for k, g in enumerate(groups):
        sel = index == k
        cells = [f"{100 * fs[sel].sum() / fs.sum():.0f} %, {100 * imp[sel].sum() / imp.sum():.0f}"
                 f" %, {fs[sel].sum() / a_[sel].sum() / (fs.sum() / a_.sum()):.2g}"
                 for _, a_, fs, imp in passes]
        out.append(f"| {g} | {100 * a[sel].sum() / a.sum():.1f} % | " + " | ".join(cells) + " |")
    return "\n".join(out)


if __name__ == "__main__":
    rows = read_csv(sys.argv[1])
    plot(rows, sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None)
    print(markdown(rows))
    print()
    print(aw_markdown(rows))
    if len(sys.argv) > 4:  # the sweep's mesh (bench/dem_sweep_mesh.py): where the wear goes
        print()
        print(region_markdown(rows, sys.argv[3], sys.argv[4]))

