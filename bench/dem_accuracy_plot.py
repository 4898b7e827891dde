"""The plot of bench/dem_accuracy.py: per knob, the draft's and the wear rate's deviation from
the finest setting (%) against the CPU time of one pass (process time, s, log), with bars of
+-2 standard errors (inside them the deviation is noise).  Where a knob ran on several bins the points are
their mean.  Plain SVG via bench/svg_plot.py.

usage: dem_accuracy_plot.py docs/dem_accuracy.csv out.svg   (re-plots a written CSV)
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import svg_plot  # noqa: E402

TITLES = {"time_step": "time step (% of Rayleigh; ref 5 %)",
          "radius": "coarse graining s (R = 1.5 mm s; ref 1)",
          "bin_width": "bin width / tool width (ref 6)",
          "bin_depth": "bed depth / tool depth (ref 3)"}
SERIES = [("draft", "#1f77b4", "draft"), ("wear", "#d62728", "wear rate (F_n x slip per m)")]
W, H, PAD = 460, 320, 60


def label(knob, v):
    return f"{100 * v:g}%" if knob == "time_step" else f"{v:g}"


def shown(rows, knob):
    """The rows plotted for a knob: the mean over bins where there is one."""
    rows = [r for r in rows if r["knob"] == knob]
    means = [r for r in rows if str(r["seed"]) == "mean"]
    return means or rows


def panel(rows, knob, ox, oy):
    rows = shown(rows, knob)
    if not rows:
        return []
    ys = [0.0]
    for c, _, _ in SERIES:
        ys += [100 * (r[c + "_dev"] + s * 2 * r[c + "_dev_err"]) for r in rows for s in (-1, 1)]
    # a bar of several hundred per cent would flatten the rest: the axis stops at -100 / +200 %
    # and longer bars are cut at the box
    lo, hi = max(min(ys), -100.0), min(max(ys), 200.0)
    ax = svg_plot.Axes(ox, oy, W, H, PAD, [r["cpu_s"] for r in rows], (lo, hi), xlog=True,
                       minor=True)

    def Y(v):
        return ax.Y(min(max(v, lo), hi))

    out = ax.frame(TITLES.get(knob, knob), "CPU s per pass (process time, one thread)",
                   "deviation from the finest (%)")
    out.append(f'<line x1="{ax.X(10.0 ** ax.x0):.1f}" x2="{ax.X(10.0 ** ax.x1):.1f}" '
               f'y1="{ax.Y(0):.1f}" y2="{ax.Y(0):.1f}" stroke="#888"/>')
    for k, (c, colour, name) in enumerate(SERIES):
        pts = sorted(rows, key=lambda r: r["cpu_s"])
        # the two series sit 3 px apart so that their bars do not hide each other
        dx = 3 * (2 * k - 1)
        out.append(svg_plot.polyline([(ax.X(r["cpu_s"]) + dx, Y(100 * r[c + "_dev"]))
                                      for r in pts], colour))
        for r in pts:
            x, y = ax.X(r["cpu_s"]) + dx, Y(100 * r[c + "_dev"])
            e = 200 * r[c + "_dev_err"]
            if e > 0:
                out.append(svg_plot.errorbar(x, Y(100 * r[c + "_dev"] - e),
                                             Y(100 * r[c + "_dev"] + e), colour))
            out.append(svg_plot.marker(x, y, colour, tip=f"{name}, {label(knob, r['value'])}: "
                                       f"{100 * r[c + '_dev']:+.1f} % +- {e:.1f} % (2 SE)"))
            dev = 100 * r[c + "_dev"]
            off = f" ({name.split()[0]} {dev:+.0f} %, off scale)" if not lo <= dev <= hi else ""
            if k == 0 or off:  # an off-scale point sits on the box's edge: its label inside
                ty = y + 14 + 12 * k if dev > hi else y - 6 - 12 * k if off else y - 6
                out.append(svg_plot.text(x + 5, ty, label(knob, r["value"]) + off))
    return out


def write(path, rows):
    # the springs control changes no cost: it is in the table, not on a cost axis
    knobs = [k for k in dict.fromkeys(r["knob"] for r in rows) if k in TITLES]
    cols = 2
    nrow = (len(knobs) + cols - 1) // cols
    parts = []
    for i, knob in enumerate(knobs):
        parts += panel(rows, knob, (i % cols) * W, (i // cols) * H)
    for k, (_, colour, name) in enumerate(SERIES):
        parts.append(svg_plot.marker(14 + 200 * k, nrow * H + 12, colour))
        parts.append(svg_plot.text(22 + 200 * k, nrow * H + 16, name, size=11, colour=colour))
    parts.append(svg_plot.text(10, nrow * H + 34, "bars: +-2 standard errors of the deviation "
                               "(inside them it is noise); labels: the knob's value", size=11))
    svg_plot.write(path, cols * W, nrow * H + 44, parts)


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("value", "cpu_s", "draft_dev", "draft_dev_err", "wear_dev", "wear_dev_err"):
            r[k] = float(r[k])
    return rows


if __name__ == "__main__":
    write(sys.argv[2], load(sys.argv[1]))
