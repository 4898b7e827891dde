#!/usr/bin/env python3
"""Plot and table of bench/dem_sweep_speeds.py: draft and CNSP x s^2 against speed (ours and
seed 001's EDEM), and the draft along the travel of every pass (the zones).

    python3 bench/dem_sweep_plot.py docs/dem_sweep.csv out.svg [cache folder with the series]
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


if __name__ == "__main__":
    rows = read_csv(sys.argv[1])
    plot(rows, sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None)
    print(markdown(rows))
