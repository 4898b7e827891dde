#!/usr/bin/env python3
"""CCT-style plot of the quench plugin for 25CrMo4: one command,

    python3 bench/quench_cct.py [BUILD_DIR]      (default: build)

draws docs/quench_cct.svg: the cooling curves of six points on the axis of the Jominy bar
(1.5, 5, 9, 13, 20, 50 mm from the quenched end; the scene of the test quench_jominy, run by
`test_quench_scene cct`) over the transformation start lines of the plugin's own kinetics
(Li et al. 1998 isothermal start times tau0(T) S(0.01) of ferrite, pearlite and bainite, each
where the model runs it, with Ae3, Ae1, Bs and Ms; printed by `test_quench_formulas cct`,
which compiles metallurgy.c).  Start lines are isothermal (TTT) starts: a cooling curve that
crosses one has not necessarily started that reaction (Scheil's sum decides), which is why the
plot is "CCT-style".  The SVG is written by hand (no plotting package needed)."""
import csv
import io
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
K = 273.15


def run(exe, args):
    env = dict(os.environ)
    build = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(exe))))
    env["WEAR_PLUGIN_PATH"] = os.path.join(build, "plugins", "quench")
    env["WEAR_DATA_PATH"] = os.path.join(ROOT, "data")
    out = subprocess.run([exe] + args, env=env, check=True, capture_output=True, text=True)
    return out.stdout


def main():
    build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))
    tdir = os.path.join(build, "tests", "c", "plugins_quench")
    lines = run(os.path.join(tdir, "test_quench_formulas"), ["cct"]).splitlines()
    temps = dict(zip(lines[0].split()[1::2], map(float, lines[0].split()[2::2])))
    starts = list(csv.DictReader(io.StringIO("\n".join(lines[1:]))))
    curves = list(csv.reader(io.StringIO(run(os.path.join(tdir, "test_quench_scene"), ["cct"]))))
    head, rows = curves[0], [[float(v) for v in r] for r in curves[1:] if r]
    labels = ["1.5 mm", "5 mm", "9 mm", "13 mm", "20 mm", "50 mm"]

    x0, y0, w, h = 80, 40, 640, 420
    ta, tb, Ta, Tb = -1.0, 4.0, 0.0, 900.0  # log10 s, degC

    def X(t):
        return x0 + (math.log10(max(t, 10 ** ta)) - ta) / (tb - ta) * w

    def Y(T):
        return y0 + h - (T - Ta) / (Tb - Ta) * h

    o = ['<svg xmlns="http://www.w3.org/2000/svg" width="900" height="520" '
         'font-family="sans-serif">',
         f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="black"/>',
         f'<text x="{x0 + w / 2}" y="24" text-anchor="middle" font-size="14">25CrMo4 (grain '
         'size 8): Jominy cooling curves over the Li et al. start lines</text>',
         f'<text x="{x0 + w / 2}" y="{y0 + h + 36}" text-anchor="middle" font-size="12">time '
         '(s)</text>',
         f'<text x="24" y="{y0 + h / 2}" text-anchor="middle" font-size="12" '
         f'transform="rotate(-90 24 {y0 + h / 2})">temperature (°C)</text>']
    for e in range(int(ta), int(tb) + 1):
        o.append(f'<line x1="{X(10 ** e)}" y1="{y0}" x2="{X(10 ** e)}" y2="{y0 + h}" '
                 'stroke="#ddd"/>')
        o.append(f'<text x="{X(10 ** e)}" y="{y0 + h + 16}" text-anchor="middle" '
                 f'font-size="11">1e{e}</text>')
    for T in range(0, 901, 100):
        o.append(f'<line x1="{x0}" y1="{Y(T)}" x2="{x0 + w}" y2="{Y(T)}" stroke="#ddd"/>')
        o.append(f'<text x="{x0 - 6}" y="{Y(T) + 4}" text-anchor="end" font-size="11">{T}</text>')
    for name, colour in (("Ae3_K", "#888"), ("Ae1_K", "#888"), ("Bs_K", "#c60"),
                         ("Ms_K", "red")):
        T = temps[name] - K
        o.append(f'<line x1="{x0}" y1="{Y(T)}" x2="{x0 + w}" y2="{Y(T)}" stroke="{colour}" '
                 'stroke-dasharray="5,4"/>')
        o.append(f'<text x="{x0 + w + 4}" y="{Y(T) + 4}" font-size="11" fill="{colour}">'
                 f'{name[:-2]} {T:.0f} °C</text>')
    ranges = {"ferrite": (temps["Bs_K"], temps["Ae3_K"]), "pearlite": (temps["Bs_K"], temps["Ae1_K"]),
              "bainite": (temps["Ms_K"], temps["Bs_K"])}
    for name, colour in (("ferrite", "#06c"), ("pearlite", "#090"), ("bainite", "#c60")):
        lo, hi = ranges[name]
        pts = [(float(r[f"{name}_start_s"]), float(r["T_K"])) for r in starts
               if lo < float(r["T_K"]) < hi and math.isfinite(float(r[f"{name}_start_s"]))]
        pts = [(t, T - K) for t, T in pts if 10 ** ta <= t <= 10 ** tb]
        if pts:
            d = " ".join(f"{X(t):.1f},{Y(T):.1f}" for t, T in pts)
            o.append(f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="2.5"/>')
            t, T = min(pts, key=lambda p: p[0])
            o.append(f'<text x="{X(t) + 4}" y="{Y(T) - 4}" font-size="11" fill="{colour}">'
                     f'{name} start</text>')
    for c, label in enumerate(labels, start=1):
        pts = [(r[0], r[c] - K) for r in rows if r[0] >= 10 ** ta]
        d = " ".join(f"{X(t):.1f},{Y(T):.1f}" for t, T in pts)
        o.append(f'<polyline points="{d}" fill="none" stroke="black" stroke-width="1"/>')
        t, T = pts[-1]
        o.append(f'<text x="{X(t) - 4}" y="{Y(T) - 4}" text-anchor="end" font-size="10">'
                 f'{label}</text>')
    o.append("</svg>")
    out = os.path.join(ROOT, "docs", "quench_cct.svg")
    with open(out, "w") as f:
        f.write("\n".join(o) + "\n")
    print(f"wrote {out}: {len(rows)} output times, {len(starts)} start-line temperatures")


if __name__ == "__main__":
    main()
