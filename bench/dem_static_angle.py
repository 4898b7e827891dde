#!/usr/bin/env python3
"""Seed 001's static angle test (§2.2.1, Table 1): a 46 mm x 105 mm pipe filled with the
seed-001 soil and lifted at 10 mm/s; the pile's angle measured from six views 30 degrees apart
(pywear.dem.static_angle / pile_angle).  The seed measured 35.69 deg (std 1.16 over the
views) and EDEM gave 35.55 deg (std 1.09).

usage (from a build tree's environment, see docs/dem.md):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
        python bench/dem_static_angle.py [--lift-speed 0.01] [--diameter 0.046] \
        [--height 0.105] [--seed 1]
The full test is ~2e10 particle-steps (an hour or more on one core); --lift-speed 0.1 lifts
ten times faster, and with --time-step-fraction 0.3 --insert-fraction 0.3 --rest-time 0.6
--threads 2 (the run in docs/dem.md) it was ~1.2e9 particle-steps, 274 s of CPU.  Prints progress
with wall and CPU time; appends a row to docs/dem_static_angle.csv (with the CPU time, the
load and the settings); --save keeps the final pile for re-measuring.
"""
import argparse
import csv
import os
import time

import numpy as np

from pywear import dem, materials

SEED_EXPERIMENT, SEED_EDEM = 35.69, 35.55  # deg, seed 001 Table 1



def soil_with_rolling_friction(soil, mur):
    """A copy of the soil Material with contact.soil.rolling_friction = mur (named after it),
    every other number as the file."""
    props = {k: (soil[k], soil.unit(k)) for k in soil.keys() if not isinstance(soil[k], str)}
    props["contact.soil.rolling_friction"] = (mur, "1")
    return materials.Material.new(f"{soil.name}_mur{mur:.4f}", "soil", props)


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
                    "docs/dem_static_angle.csv; a new file also gets the rolling friction)")
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads of the force "
                    "loop (the result is the same physics; 1 is bit-identical run to run)")
    ap.add_argument("--time-step-fraction", type=float, default=0.15,
                    help="of the Rayleigh step (seed 001: 0.15; EDEM advises 0.1-0.4)")
    ap.add_argument("--rest-time", type=float, default=2.0,
                    help="s, the most the fill and the pile may take to come to rest")
    ap.add_argument("--insert-fraction", type=float, default=0.2,
                    help="solid fraction of the loose column the pipe is filled from")
    ap.add_argument("--save", help="write the final pile (positions, radii) to this .npz, so "
                    "it can be measured again without rerunning")
    a = ap.parse_args()
    t, cpu = time.perf_counter(), time.process_time()

    def log(msg):  # progress with wall and CPU time: the full test runs for an hour or more
        print(f"[{time.perf_counter() - t:7.0f} s wall {time.process_time() - cpu:7.0f} s cpu, "
              f"load {os.getloadavg()[0]:.1f}] {msg}", flush=True)

    soil = materials.load("soil", a.soil)
    if a.rolling_friction is not None:
        soil = soil_with_rolling_friction(soil, a.rolling_friction)
    mur = soil.real("contact.soil.rolling_friction")
    log(f"soil {soil.name}: soil-soil rolling friction {mur:g}")
    r = dem.static_angle(diameter=a.diameter, height=a.height, lift_speed=a.lift_speed,
                         soil=soil, seed=a.seed, rolling=a.rolling, threads=a.threads,
                         time_step_fraction=a.time_step_fraction, rest_time=a.rest_time,
                         insert_fraction=a.insert_fraction, log=log)
    wall, cpu = time.perf_counter() - t, time.process_time() - cpu
    load = os.getloadavg()[0]
    if a.save:
        np.savez(a.save, positions=r.positions, radii=r.radii)
    print(r)
    print("views (deg, 0..150 by 30):", " ".join(f"{v:.2f}" for v in r.views))
    print(f"seed 001: experiment {SEED_EXPERIMENT} deg, EDEM {SEED_EDEM} deg; ours "
          f"{r.angle:.2f} deg ({r.angle - SEED_EXPERIMENT:+.2f}); {r.count} spheres, simulated "
          f"settle/lift/rest {r.times[0]:.2f}/{r.times[1]:.2f}/{r.times[2]:.2f} s, wall {wall:.0f} s, "
          f"CPU {cpu:.0f} s, load {load:.1f}")
    out = a.csv or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                                "dem_static_angle.csv")
    row = {"diameter_m": a.diameter, "height_m": a.height, "lift_speed_m_s": a.lift_speed,
           "seed": a.seed, "rolling": a.rolling, "soil_rolling_friction": f"{mur:g}",
           "spheres": r.count, "angle_deg": f"{r.angle:.3f}", "std_deg": f"{r.std:.3f}"}
    row.update({f"view{30 * k}_deg": f"{v:.3f}" for k, v in enumerate(r.views)})
    row.update({"wall_s": f"{wall:.0f}", "cpu_s": f"{cpu:.0f}", "load_1min": f"{load:.1f}",
                "time_step_fraction": a.time_step_fraction, "threads": a.threads,
                "rest_time_s": a.rest_time, "insert_fraction": a.insert_fraction,
                "settle_lift_rest_s": "/".join(f"{q:.2f}" for q in r.times),
                "fill_spheres": r.fill_count})
    if os.path.exists(out):  # keep an existing file's columns (older files lack a few)
        with open(out, newline="") as f:
            fields = next(csv.reader(f))
    else:
        fields = list(row)
    with open(out, "a", newline="") as f:
        w = csv.DictWriter(f, fields, extrasaction="ignore")
        if f.tell() == 0:
            w.writeheader()
        w.writerow(row)
