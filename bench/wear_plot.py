#!/usr/bin/env python3
"""Plot bench/wear_accuracy.c's CSV: the worn profile's error at 5 km against wall time, one
panel per knob, each point labelled with the knob's value (and the number of DEM windows).
Plain SVG written by hand so the bench needs nothing beyond Python's standard library.

usage: wear_plot.py results.csv out.svg
"""
import csv
import math
import sys

PANELS = [
    ("max_step", "max_step_m", "max_step (m; windows follow)"),
    ("max_step_no_stats", "max_step_m", "max_step, rate test off"),
    ("recession_fraction", "recession_fraction", "recession_fraction"),
    ("rings", "rings", "mesh (rings across the cap)"),
]
SERIES = [("profile_error", "#d62728", "profile: max |z - z_exact| / h"),
          ("d_error", "#1f77b4", "scar diameter: |d / d_law - 1|")]
W, H, PAD = 440, 310, 60


def load(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f)]


def value(s):
    try:
        v = abs(float(s))
    except ValueError:
        return None
    return v if v > 0 and math.isfinite(v) else None


def panel(rows, knob, col, title, ox, oy):
    rows = [r for r in rows if r["knob"] == knob and not r["d_error"].startswith("nan")]
    pts = [(float(r["wall_s"]), value(r[c]), r[col], r["windows"], c) for r in rows
           for c, _, _ in SERIES]
    pts = [p for p in pts if p[1] is not None and p[0] > 0]
    if not pts:
        return ""
    lt = [math.log10(p[0]) for p in pts]
    le = [math.log10(p[1]) for p in pts]
    t0, t1 = math.floor(min(lt)), math.ceil(max(lt))
    e0, e1 = math.floor(min(le)), math.ceil(max(le))
    t1, e1 = max(t1, t0 + 1), max(e1, e0 + 1)

    def X(t):
        return ox + PAD + (math.log10(t) - t0) / (t1 - t0) * (W - PAD - 15)

    def Y(e):
        return oy + H - PAD - (math.log10(e) - e0) / (e1 - e0) * (H - PAD - 30)

    out = [f'<rect x="{ox + PAD}" y="{oy + 30}" width="{W - PAD - 15}" height="{H - PAD - 30}" '
           f'fill="none" stroke="#444"/>',
           f'<text x="{ox + W / 2 + 20}" y="{oy + 20}" text-anchor="middle" font-size="13">'
           f'{title}</text>']
    for k in range(t0, t1 + 1):
        x = X(10.0 ** k)
        out.append(f'<line x1="{x:.1f}" y1="{oy + H - PAD}" x2="{x:.1f}" y2="{oy + 30}" '
                   f'stroke="#ddd"/>')
        out.append(f'<text x="{x:.1f}" y="{oy + H - PAD + 16}" text-anchor="middle" '
                   f'font-size="11">1e{k}</text>')
    for k in range(e0, e1 + 1):
        y = Y(10.0 ** k)
        out.append(f'<line x1="{ox + PAD}" y1="{y:.1f}" x2="{ox + W - 15}" y2="{y:.1f}" '
                   f'stroke="#ddd"/>')
        out.append(f'<text x="{ox + PAD - 6}" y="{y + 4:.1f}" text-anchor="end" '
                   f'font-size="11">1e{k}</text>')
    out.append(f'<text x="{ox + W / 2 + 20}" y="{oy + H - 18}" text-anchor="middle" '
               f'font-size="11">wall time, s (median of 3)</text>')
    for c, colour, _ in SERIES:
        line = sorted((p for p in pts if p[4] == c), key=lambda p: p[0])
        if len(line) > 1:
            d = " ".join(f"{X(p[0]):.1f},{Y(p[1]):.1f}" for p in line)
            out.append(f'<polyline points="{d}" fill="none" stroke="{colour}"/>')
        for p in line:
            out.append(f'<circle cx="{X(p[0]):.1f}" cy="{Y(p[1]):.1f}" r="3" fill="{colour}"/>')
            if c == "profile_error":
                out.append(f'<text x="{X(p[0]) + 5:.1f}" y="{Y(p[1]) - 5:.1f}" font-size="10">'
                           f'{p[2]} ({p[3]} w)</text>')
    return "\n".join(out)


def main():
    rows = load(sys.argv[1])
    cols = 2
    nrow = (len(PANELS) + cols - 1) // cols
    width, height = cols * W, nrow * H + 40
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'font-family="sans-serif">', f'<rect width="{width}" height="{height}" fill="white"/>']
    for k, (knob, col, title) in enumerate(PANELS):
        parts.append(panel(rows, knob, col, title, (k % cols) * W, (k // cols) * H))
    y = nrow * H + 20
    for i, (_, colour, label) in enumerate(SERIES):
        x = 20 + i * 330
        parts.append(f'<circle cx="{x}" cy="{y - 4}" r="4" fill="{colour}"/>')
        parts.append(f'<text x="{x + 10}" y="{y}" font-size="12">{label}</text>')
    parts.append(f'<text x="{width - 10}" y="{y}" text-anchor="end" font-size="11">'
                 f'labels: knob value (DEM windows)</text>')
    parts.append("</svg>")
    with open(sys.argv[2], "w") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
