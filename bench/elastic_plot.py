#!/usr/bin/env python3
"""Plot bench/elastic_accuracy.c's CSV: error against wall time, P1 against P2, one panel per
case.  Plain SVG written by hand so the bench needs nothing beyond Python's standard library.

usage: elastic_plot.py results.csv out.svg
"""
import csv
import math
import sys

PANELS = [
    ("le10", "err1", "NAFEMS LE10: |error| of sigma_yy at D"),
    ("le10_graded", "err1", "LE10, mesh graded to D (s^1.5): |error| at D"),
    ("le1", "err1", "NAFEMS LE1: |error| of sigma_yy at D"),
    ("lame_nu0.3", "err1", "Lame, nu = 0.3: |error| of u_r at bore"),
    ("lame_nu0.3", "err2", "Lame, nu = 0.3: |error| of hoop stress at bore"),
    ("lame_nu0.4999", "err1", "Lame, nu = 0.4999: |error| of u_r at bore"),
    ("lame_nu0.4999", "err2", "Lame, nu = 0.4999: |error| of hoop stress at bore"),
    ("chisel", "err1", "chisel plate: |error| of the tip displacement"),
    ("chisel", "err2", "chisel plate: |error| of von Mises at the probe"),
    ("chisel_file", "err1", "chisel (mesh file): |error| of the tip displacement"),
    ("chisel_file", "err2", "chisel (mesh file): |error| of von Mises at the probe"),
    ("le10", "err1", "LE10: |error| at D against peak memory", "maxrss_kB"),
    ("chisel", "err1", "chisel: |error| of tip displacement vs memory",
     "maxrss_kB"),
]
XLABEL = {"first_step_s": "wall time of the first step (analyse + factor + solve), s",
          "maxrss_kB": "peak resident memory of the run, MB"}
COLOURS = {"1": "#d62728", "2": "#1f77b4"}
W, H, PAD = 420, 300, 58


def load(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f)]


def points(rows, case, col, xcol):
    pts = {}
    for r in rows:
        if r["case"] != case:
            continue
        t, e = float(r[xcol]), abs(float(r[col]))
        if xcol == "maxrss_kB":
            t /= 1024.0
        if t > 0 and e > 0 and math.isfinite(e):
            pts.setdefault(r["order"], []).append((t, e, int(r["dofs"])))
    return pts


def panel(rows, case, col, title, ox, oy, xcol="first_step_s"):
    pts = points(rows, case, col, xcol)
    allp = [p for v in pts.values() for p in v]
    if not allp:
        return ""
    lt = [math.log10(p[0]) for p in allp]
    le = [math.log10(p[1]) for p in allp]
    t0, t1 = math.floor(min(lt)), math.ceil(max(lt))
    e0, e1 = math.floor(min(le)), math.ceil(max(le))
    t1 = max(t1, t0 + 1)
    e1 = max(e1, e0 + 1)

    def X(t):
        return ox + PAD + (math.log10(t) - t0) / (t1 - t0) * (W - PAD - 15)

    def Y(e):
        return oy + H - PAD + -(math.log10(e) - e0) / (e1 - e0) * (H - PAD - 30)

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
               f'font-size="11">{XLABEL[xcol]}</text>')
    out.append(f'<text x="{ox + 14}" y="{oy + H / 2}" font-size="11" text-anchor="middle" '
               f'transform="rotate(-90 {ox + 14} {oy + H / 2})">relative error</text>')
    for order, p in sorted(pts.items()):
        p.sort(key=lambda q: q[2])  # by mesh size
        c = COLOURS.get(order, "#000")
        path = " ".join(f"{X(t):.1f},{Y(e):.1f}" for t, e, _ in p)
        out.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="2"/>')
        for t, e, n in p:
            out.append(f'<circle cx="{X(t):.1f}" cy="{Y(e):.1f}" r="3.5" fill="{c}">'
                       f'<title>P{order}: {n} dofs, x = {t:.3g}, error {e:.3g}</title></circle>')
        lx, ly = ox + W - 70, oy + 40 + 16 * (int(order) - 1)
        out.append(f'<line x1="{lx}" y1="{ly}" x2="{lx + 18}" y2="{ly}" stroke="{c}" '
                   f'stroke-width="2"/><text x="{lx + 22}" y="{ly + 4}" font-size="11">'
                   f'P{order}</text>')
    return "\n".join(out)


def main():
    rows = load(sys.argv[1])
    shown = [p for p in PANELS if points(rows, p[0], p[1], p[3] if len(p) > 3 else
                                         "first_step_s")]
    cols = 2
    nrow = (len(shown) + cols - 1) // cols
    body = [panel(rows, p[0], p[1], p[2], (i % cols) * W, (i // cols) * H, *p[3:])
            for i, p in enumerate(shown)]
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{cols * W}" height="{nrow * H}" '
           f'font-family="sans-serif">\n<rect width="100%" height="100%" fill="white"/>\n'
           + "\n".join(body) + "\n</svg>\n")
    with open(sys.argv[2], "w") as f:
        f.write(svg)


if __name__ == "__main__":
    main()
