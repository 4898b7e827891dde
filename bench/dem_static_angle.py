#!/usr/bin/env python3
"""Seed 001's static angle test (§2.2.1, Table 1): a 46 mm x 105 mm pipe filled with the
seed-001 soil and lifted at 10 mm/s; the pile's angle measured from six views 30 degrees apart
(pywear.dem.static_angle / pile_angle).  The seed measured 35.69 deg (std 1.16 over the
views) and EDEM gave 35.55 deg (std 1.09).

usage (from a build tree's environment, see docs/dem.md):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
        python bench/dem_static_angle.py [--lift-speed 0.01] [--diameter 0.046] \
        [--height 0.105] [--seed 1] [--rolling-friction 0.2] [--calibrate 35.69]
The full test is ~2e10 particle-steps (an hour or more on one core); --lift-speed 0.1 lifts
ten times faster, and with --time-step-fraction 0.3 --insert-fraction 0.3 --rest-time 0.6
--threads 2 (the run in docs/dem.md) it was ~1.2e9 particle-steps, 274 s of CPU.  Prints progress
with wall and CPU time; appends a row to docs/dem_static_angle.csv (with the CPU time, the
load and the settings); --save keeps the final pile for re-measuring.

--calibrate TARGET searches the soil-soil rolling friction mu_r for which the pile stands at
TARGET degrees (regula falsi once two runs bracket it, secant before), one full run per
mu_r (fill included: the fill's packing depends on mu_r too).  Runs already in the CSVs with
the same settings are reused, so an interrupted search resumes where it stopped; with none,
it starts from --start.  It stops when a run is within --tolerance of the target.
--plot only redraws docs/dem_static_angle_calibration.svg from the full-size rows of the CSVs.
"""
import argparse
import csv
import os
import time

import numpy as np

from pywear import dem, materials

SEED_EXPERIMENT, SEED_EDEM = 35.69, 35.55  # deg, seed 001 Table 1
DOCS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs")
# the settings that change the physics of a run (threads do not: bit-identical results)
SETTINGS = ("diameter_m", "height_m", "lift_speed_m_s", "seed", "rolling",
            "time_step_fraction", "rest_time_s", "insert_fraction", "sleep_distance_m",
            "outer_step_s")


def soil_with_rolling_friction(soil, mur):
    """A copy of the soil Material with contact.soil.rolling_friction = mur (named after it),
    every other number as the file (soil-steel pairs keep the steel's coefficients)."""
    props = {k: (soil[k], soil.unit(k)) for k in soil.keys() if not isinstance(soil[k], str)}
    props["contact.soil.rolling_friction"] = (mur, "1")
    return materials.Material.new(f"{soil.name}_mur{mur:.4f}", "soil", props)


def settings_row(a):
    return {"diameter_m": a.diameter, "height_m": a.height, "lift_speed_m_s": a.lift_speed,
            "seed": a.seed, "rolling": a.rolling, "time_step_fraction": a.time_step_fraction,
            "rest_time_s": a.rest_time, "insert_fraction": a.insert_fraction,
            "sleep_distance_m": a.sleep_distance, "outer_step_s": a.outer_step}


def run_once(a, mur):
    """One static angle run with soil-soil rolling friction mur (None: the soil file's);
    returns the CSV row."""
    t, cpu = time.perf_counter(), time.process_time()

    def log(msg):  # progress with wall and CPU time: the full test runs for an hour or more
        print(f"[{time.perf_counter() - t:7.0f} s wall {time.process_time() - cpu:7.0f} s cpu, "
              f"load {os.getloadavg()[0]:.1f}] {msg}", flush=True)

    soil = materials.load("soil", a.soil)
    if mur is not None:
        soil = soil_with_rolling_friction(soil, mur)
    mur = soil.real("contact.soil.rolling_friction")
    log(f"soil {soil.name}: soil-soil rolling friction {mur:g}")
    extra = {"sleep_distance": a.sleep_distance} if a.sleep_distance else {}
    r = dem.static_angle(diameter=a.diameter, height=a.height, lift_speed=a.lift_speed,
                         soil=soil, seed=a.seed, rolling=a.rolling, threads=a.threads,
                         time_step_fraction=a.time_step_fraction, rest_time=a.rest_time,
                         insert_fraction=a.insert_fraction, duration=a.outer_step, log=log,
                         **extra)
    wall, cpu = time.perf_counter() - t, time.process_time() - cpu
    load = os.getloadavg()[0]
    if a.save:
        np.savez(a.save.replace("{mur}", f"{mur:g}"), positions=r.positions, radii=r.radii)
    print(r)
    print("views (deg, 0..150 by 30):", " ".join(f"{v:.2f}" for v in r.views))
    print(f"seed 001: experiment {SEED_EXPERIMENT} deg, EDEM {SEED_EDEM} deg; ours "
          f"{r.angle:.2f} deg ({r.angle - SEED_EXPERIMENT:+.2f}) at mu_r {mur:g}; {r.count} "
          f"spheres, simulated settle/lift/rest {r.times[0]:.2f}/{r.times[1]:.2f}/"
          f"{r.times[2]:.2f} s, wall {wall:.0f} s, CPU {cpu:.0f} s, load {load:.1f}", flush=True)
    row = settings_row(a)
    row.update({"soil_rolling_friction": f"{mur:g}", "spheres": r.count,
                "angle_deg": f"{r.angle:.3f}", "std_deg": f"{r.std:.3f}"})
    row.update({f"view{30 * k}_deg": f"{v:.3f}" for k, v in enumerate(r.views)})
    row.update({"wall_s": f"{wall:.0f}", "cpu_s": f"{cpu:.0f}", "load_1min": f"{load:.1f}",
                "threads": a.threads, "settle_lift_rest_s": "/".join(f"{q:.2f}" for q in r.times),
                "fill_spheres": r.fill_count})
    return row


def append_row(path, row):
    """Append a row; an existing file keeps its columns (older files lack a few)."""
    if os.path.exists(path) and os.path.getsize(path):
        with open(path, newline="") as f:
            fields = next(csv.reader(f))
    else:
        fields = list(row)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fields, extrasaction="ignore")
        if f.tell() == 0:
            w.writeheader()
        w.writerow(row)


def same_settings(row, a):
    """Whether a CSV row was run with a's physics settings (columns an older file lacks take
    the defaults they had: no sleeping, 10 ms outer steps)."""
    want = settings_row(a)
    defaults = {"sleep_distance_m": 0.0, "outer_step_s": 0.01}
    for k in SETTINGS:
        have = row.get(k) or defaults.get(k)
        if have is None:
            return False
        if k == "rolling":
            if have != want[k]:
                return False
        elif abs(float(have) - float(want[k])) > 1e-12 * max(1.0, abs(float(want[k]))):
            return False
    return True


def done_runs(a, paths, file_mur):
    """(mu_r, angle) of the runs in the CSVs with a's settings; rows without a rolling friction
    column were run with the soil file's (file_mur)."""
    out = []
    for p in paths:
        if not os.path.exists(p):
            continue
        with open(p, newline="") as f:
            for row in csv.DictReader(f):
                if same_settings(row, a):
                    out.append((float(row.get("soil_rolling_friction") or file_mur),
                                float(row["angle_deg"])))
    return out


def next_mur(points, target):
    """Regula falsi on the nearest pair bracketing the target, else the secant through the
    two points nearest to it (mu_r kept in (0, 1])."""
    above = [p for p in points if p[1] >= target]
    below = [p for p in points if p[1] < target]
    if above and below:
        (m0, t0), (m1, t1) = min(above, key=lambda p: p[1]), max(below, key=lambda p: p[1])
    else:
        (m0, t0), (m1, t1) = sorted(points, key=lambda p: abs(p[1] - target))[:2]
    if t0 == t1:
        raise SystemExit(f"calibrate: mu_r {m0:g} and {m1:g} give the same angle {t0:.2f} deg")
    m = m1 + (target - t1) * (m0 - m1) / (t0 - t1)
    return min(1.0, max(0.01, round(m, 4)))


def calibrate(a, out):
    file_mur = materials.load("soil", a.soil).real("contact.soil.rolling_friction")
    paths = sorted({os.path.abspath(out), os.path.abspath(os.path.join(DOCS,
                                                                        "dem_static_angle.csv"))})
    for run in range(a.max_runs + 1):
        points = done_runs(a, paths, file_mur)
        for m, ang in sorted(points):
            print(f"calibrate: mu_r {m:g} -> {ang:.2f} deg", flush=True)
        close = [p for p in points if abs(p[1] - a.calibrate) <= a.tolerance]
        if close:
            m, ang = min(close, key=lambda p: abs(p[1] - a.calibrate))
            print(f"calibrate: mu_r {m:g} gives {ang:.2f} deg, within {a.tolerance} deg of "
                  f"{a.calibrate}", flush=True)
            return
        if run == a.max_runs:
            raise SystemExit(f"calibrate: no run within {a.tolerance} deg of {a.calibrate} "
                             f"after {a.max_runs} runs (--max-runs)")
        todo = [m for m in a.start if all(abs(m - p[0]) > 1e-9 for p in points)]
        m = todo[0] if len(points) < 2 and todo else next_mur(points, a.calibrate)
        append_row(out, run_once(a, m))


def plot(paths, svg):
    """Angle against soil-soil mu_r (bars: the std over the six views), one colour per lift
    speed, the seed's experiment as a line with its view std as a band."""
    import svg_plot
    rows = []
    for p in paths:
        if os.path.exists(p):
            with open(p, newline="") as f:
                rows += [r for r in csv.DictReader(f)
                         if float(r["diameter_m"]) == 0.046 and r["rolling"] == "standard"]
    pts = [(float(r.get("soil_rolling_friction") or 0.3), float(r["angle_deg"]),
            float(r["std_deg"]), float(r["lift_speed_m_s"]), float(r.get("sleep_distance_m") or 0))
           for r in rows]
    ys = [p[1] + s * p[2] for p in pts for s in (-1, 1)] + [SEED_EXPERIMENT - 1.16,
                                                            SEED_EXPERIMENT + 1.16]
    ax = svg_plot.Axes(0, 0, 520, 340, 58, (min(p[0] for p in pts) - 0.02,
                                            max(p[0] for p in pts) + 0.02),
                       (min(ys) - 1, max(ys) + 1))
    parts = ax.frame("Full-size static angle (46 x 105 mm) against rolling friction",
                     "soil-soil rolling friction mu_r (standard, type A)", "pile angle (deg)")
    x0, x1 = ax.X(ax.x0), ax.X(ax.x1)
    band_top, band_bottom = ax.Y(SEED_EXPERIMENT + 1.16), ax.Y(SEED_EXPERIMENT - 1.16)
    parts.append(f'<rect x="{x0:.1f}" y="{band_top:.1f}" width="{x1 - x0:.1f}" '
                 f'height="{band_bottom - band_top:.1f}" fill="#999" fill-opacity="0.2"/>')
    parts.append(svg_plot.polyline([(x0, ax.Y(SEED_EXPERIMENT)), (x1, ax.Y(SEED_EXPERIMENT))],
                                   "#555"))
    parts.append(svg_plot.text(x1 - 6, ax.Y(SEED_EXPERIMENT) - 5,
                               "seed 001 experiment 35.69 +- 1.16 deg (views)", 10, "end"))
    colours = {0.1: "#1f77b4", 0.03: "#d62728", 0.01: "#2ca02c"}
    legend = []
    for m, ang, sd, v, sleep in pts:
        c = colours.get(v, "#ff7f0e")
        parts.append(svg_plot.errorbar(ax.X(m), ax.Y(ang - sd), ax.Y(ang + sd), c))
        parts.append(svg_plot.marker(ax.X(m), ax.Y(ang), c, 4 if not sleep else 2,
                                     f"mu_r {m:g}, {v:g} m/s: {ang:.2f} +- {sd:.2f} deg"))
        if v not in legend:
            legend.append(v)
    for k, v in enumerate(sorted(legend, reverse=True)):
        y = ax.Y(ax.y0) - 10 - 14 * k  # bottom right: low mu_r piles low, on the left
        parts.append(svg_plot.marker(x1 - 110, y - 4, colours.get(v, "#ff7f0e"), 4))
        parts.append(svg_plot.text(x1 - 100, y, f"lift {v:g} m/s", 10))
    if any(p[4] for p in pts):
        y = ax.Y(ax.y0) - 10 - 14 * len(legend)
        parts.append(svg_plot.text(x1 - 100, y, "small: with sleeping", 10))
    svg_plot.write(svg, 520, 340, parts)
    print(f"wrote {svg} ({len(pts)} runs)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--lift-speed", type=float, default=0.01)
    ap.add_argument("--diameter", type=float, default=0.046)
    ap.add_argument("--height", type=float, default=0.105)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rolling", default="standard")
    ap.add_argument("--soil", default="seed001_soil", help="soil material (data directories)")
    ap.add_argument("--rolling-friction", type=float,
                    help="soil-soil rolling friction coefficient (contact.soil.rolling_friction "
                    "of a copy of --soil; everything else, soil-steel included, as the file)")
    ap.add_argument("--csv", help="the CSV the run is appended to (default "
                    "docs/dem_static_angle.csv, with --calibrate "
                    "docs/dem_static_angle_calibration.csv)")
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads of the force "
                    "loop (the result is the same physics; 1 is bit-identical run to run)")
    ap.add_argument("--time-step-fraction", type=float, default=0.15,
                    help="of the Rayleigh step (seed 001: 0.15; EDEM advises 0.1-0.4)")
    ap.add_argument("--rest-time", type=float, default=2.0,
                    help="s, the most the fill and the pile may take to come to rest")
    ap.add_argument("--insert-fraction", type=float, default=0.2,
                    help="solid fraction of the loose column the pipe is filled from")
    ap.add_argument("--sleep-distance", type=float, default=0.0,
                    help="m, the dem's sleep_distance (0: no sleeping)")
    ap.add_argument("--outer-step", type=float, default=0.01,
                    help="s, the outer step (scene run duration; sleeping decides per step)")
    ap.add_argument("--save", help="write the final pile (positions, radii) to this .npz, so "
                    "it can be measured again without rerunning ({mur} is replaced by mu_r)")
    ap.add_argument("--calibrate", type=float, metavar="TARGET",
                    help="deg: search the soil-soil rolling friction giving this angle")
    ap.add_argument("--start", type=float, nargs="+", default=[0.3, 0.2],
                    help="--calibrate: the first mu_r values when the CSVs hold fewer than two")
    ap.add_argument("--tolerance", type=float, default=1.0,
                    help="deg, --calibrate stops within this of the target (default: the "
                    "seed's own std over the six views, 1.16 deg, rounded down)")
    ap.add_argument("--max-runs", type=int, default=5, help="--calibrate: at most this many")
    ap.add_argument("--plot", action="store_true", help="only write "
                    "docs/dem_static_angle_calibration.svg from the full-size rows of the CSVs")
    a = ap.parse_args()
    if a.plot:
        plot([os.path.join(DOCS, "dem_static_angle.csv"),
              os.path.join(DOCS, "dem_static_angle_calibration.csv")],
             os.path.join(DOCS, "dem_static_angle_calibration.svg"))
    elif a.calibrate is not None:
        calibrate(a, a.csv or os.path.join(DOCS, "dem_static_angle_calibration.csv"))
    else:
        append_row(a.csv or os.path.join(DOCS, "dem_static_angle.csv"),
                   run_once(a, a.rolling_friction))
