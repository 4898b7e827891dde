#!/usr/bin/env python3
"""Accuracy versus cost of the quench plugin: one command,

    python3 bench/quench_accuracy.py [BUILD_DIR]      (default: build)

runs the C driver tests/c/plugins_quench/test_quench_scene in its `bench` mode (the same scenes
as the tests, through the public API), writes docs/quench_accuracy.csv and draws
docs/quench_accuracy.svg (no plotting package needed: the SVG is written by hand).

Studies (the analytic Robin problems of PHYSICS.md section 3, k 30 W/(m K), rho 7800 kg/m^3,
cp 500 J/(kg K), R = L = 20 mm, h 1500 W/(m^2 K), 850 -> 20 C; error = largest deviation of
the centre and surface temperatures from the published table at 10, 30 and 60 s):
  space   slab, cylinder, sphere; P1 (lumped) and P2 (isoparametric, consistent) under
          refinement at rtol 1e-8;
  time    the cylinder, P2 nr = 8: IDA at rtol 1e-3..1e-8 against fixed-step backward Euler
          (same discretisation, Jacobian and KLU) at dt 2..0.01 s;
  shock   the slab at h = 1e5 W/(m^2 K) (Bi = 67) with the maximum-principle check off: the
          largest excursion outside [bath, start] against the surface node spacing, the element
          order and mass matrix, and the first output time (the rows docs/quench.md tabulates;
          not plotted);
  chisel  a 200 x 40 x 15 mm 25CrMo4 blade quenched 300 s in water, full metallurgy (the wall
          time of a part with tens of thousands of nodes).
Pass a study name as the second argument to run only that one."""
import csv
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(build, study, csv_path):
    """Run the driver, streaming its CSV into csv_path (a partial run keeps its rows)."""
    exe = os.path.join(build, "tests", "c", "plugins_quench", "test_quench_scene")
    env = dict(os.environ)
    env["WEAR_PLUGIN_PATH"] = os.path.join(build, "plugins", "quench")
    env["WEAR_DATA_PATH"] = os.path.join(ROOT, "data")
    with open(csv_path, "w") as f:
        proc = subprocess.Popen([exe, "bench", study], env=env, stdout=subprocess.PIPE, text=True)
        for line in proc.stdout:
            f.write(line)
            f.flush()
            print(line, end="", flush=True)
        if proc.wait():
            raise SystemExit(f"{exe} bench {study} failed ({proc.returncode})")
    with open(csv_path) as f:
        return list(csv.DictReader(f))


def svg_panel(x0, y0, w, h, title, series, xlabel, ylabel):
    """series: list of (label, colour, dash, [(x, y), ...]) on log-log axes."""
    pts = [p for s in series for p in s[3] if p[0] > 0 and p[1] > 0]
    if not pts:
        return ""
    lx = [math.log10(p[0]) for p in pts]
    ly = [math.log10(p[1]) for p in pts]
    xa, xb = math.floor(min(lx)), math.ceil(max(lx))
    ya, yb = math.floor(min(ly)), math.ceil(max(ly))
    xb, yb = max(xb, xa + 1), max(yb, ya + 1)

    def X(v):
        return x0 + (math.log10(v) - xa) / (xb - xa) * w

    def Y(v):
        return y0 + h - (math.log10(v) - ya) / (yb - ya) * h

    o = [f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="black"/>',
         f'<text x="{x0 + w / 2}" y="{y0 - 8}" text-anchor="middle" font-size="13">{title}</text>',
         f'<text x="{x0 + w / 2}" y="{y0 + h + 34}" text-anchor="middle" font-size="12">{xlabel}</text>',
         f'<text x="{x0 - 42}" y="{y0 + h / 2}" text-anchor="middle" font-size="12" '
         f'transform="rotate(-90 {x0 - 42} {y0 + h / 2})">{ylabel}</text>']
    for e in range(xa, xb + 1):
        xv = X(10.0 ** e)
        o.append(f'<line x1="{xv}" y1="{y0}" x2="{xv}" y2="{y0 + h}" stroke="#ddd"/>')
        o.append(f'<text x="{xv}" y="{y0 + h + 16}" text-anchor="middle" font-size="11">1e{e}</text>')
    for e in range(ya, yb + 1):
        yv = Y(10.0 ** e)
        o.append(f'<line x1="{x0}" y1="{yv}" x2="{x0 + w}" y2="{yv}" stroke="#ddd"/>')
        o.append(f'<text x="{x0 - 6}" y="{yv + 4}" text-anchor="end" font-size="11">1e{e}</text>')
    if ya <= math.log10(0.5) <= yb:
        yv = Y(0.5)
        o.append(f'<line x1="{x0}" y1="{yv}" x2="{x0 + w}" y2="{yv}" stroke="red" '
                 f'stroke-dasharray="2,3"/><text x="{x0 + w - 4}" y="{yv - 4}" '
                 f'text-anchor="end" font-size="10" fill="red">0.5 K</text>')
    for k, (label, colour, dash, p) in enumerate(series):
        p = [q for q in p if q[0] > 0 and q[1] > 0]
        if not p:
            continue
        path = " ".join(f"{X(a):.1f},{Y(b):.1f}" for a, b in p)
        o.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="1.8" '
                 f'stroke-dasharray="{dash}"/>')
        for a, b in p:
            o.append(f'<circle cx="{X(a):.1f}" cy="{Y(b):.1f}" r="2.5" fill="{colour}"/>')
        ly0 = y0 + 14 + 15 * k
        o.append(f'<line x1="{x0 + w + 12}" y1="{ly0 - 4}" x2="{x0 + w + 34}" y2="{ly0 - 4}" '
                 f'stroke="{colour}" stroke-width="1.8" stroke-dasharray="{dash}"/>')
        o.append(f'<text x="{x0 + w + 38}" y="{ly0}" font-size="11">{label}</text>')
    return "\n".join(o)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build")
    study = sys.argv[2] if len(sys.argv) > 2 else "all"
    docs = os.path.join(ROOT, "docs")
    rows = run(build, study, os.path.join(docs, "quench_accuracy.csv"))
    colours = {"slab": "#1f77b4", "cylinder": "#d62728", "sphere": "#2ca02c"}
    space = []
    for g in ("slab", "cylinder", "sphere"):
        for order in ("1", "2"):
            p = [(float(r["wall_s"]), float(r["max_err_K"])) for r in rows
                 if r["study"] == "space" and r["geometry"] == g and r["order"] == order]
            if p:
                space.append((f"{g} P{order}", colours[g], "" if order == "2" else "5,3", p))
    time_ = []
    for integ, colour in (("ida", "#9467bd"), ("euler", "#ff7f0e")):
        p = [(float(r["wall_s"]), float(r["max_err_K"])) for r in rows
             if r["study"] == "time" and r["integrator"] == integ]
        if p:
            time_.append(("IDA BDF, rtol" if integ == "ida" else "backward Euler, dt", colour, "",
                          p))
    body = [svg_panel(70, 40, 330, 280, "mesh size and order (rtol 1e-8)", space,
                      "wall time (s)", "max |error| (K)"),
            svg_panel(620, 40, 330, 280, "time integration: cylinder, P2, nr = 8", time_,
                      "wall time (s)", "max |error| (K)")]
    svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="1150" height="380" '
           'font-family="sans-serif">\n<rect width="100%" height="100%" fill="white"/>\n'
           + "\n".join(body) + "\n</svg>\n")
    if space or time_:
        with open(os.path.join(docs, "quench_accuracy.svg"), "w") as f:
            f.write(svg)


if __name__ == "__main__":
    main()
