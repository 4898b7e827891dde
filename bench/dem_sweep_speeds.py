#!/usr/bin/env python3
"""Seed 001's conventional sweep (CS) at 60 mm depth and 1, 1.5, 2, 3 m/s: draft (TR),
contact count (CNSP) and Archard wear (AW: tool_pass's test-zone sums of F_n x slip per
triangle, W = 0.8e-12 m^2/N) against the seed's EDEM results, with coarse-grained soil in a
moving window.

The sweep is data/tools/sweep_cs.toml (span 250 mm, chord 80 mm, 6 mm plate, flat), its
surface made once by bench/dem_sweep_mesh.py (needs the CGAL geometry plugin; this script does
not).  Each pass is pywear.dem.tool_pass with a moving window and sleeping through soil laid
out from a settled bin (pywear.dem.soil_bin: Table 2 soil, radius 1.5 mm x s x U(0.95, 1.05),
particle density, stiffness, friction, restitution and Rayleigh fraction kept; docs/
dem_accuracy.md), in a bin narrower and shallower than the seed's (docs/dem_sweep.md argues
the sizes).  The studies:

  s-study   at 1.5 m/s, s = 3 and 2 (--s 3,2,1.5 adds 1.5): do draft and CNSP x s^2 converge?
  speeds    at 1, 1.5, 2, 3 m/s at the finest s run (--s-fine, default 2)
  shortcuts at s = 3 and 1.5 m/s: the window against the full bin, a bin 150 mm wider and
            a bed 30 mm deeper, one at a time
  bins      at the finest s and 1.5 m/s on a second source bin (insertion seed 22)

Settled bins and finished passes are cached in out/dem_sweep/ (not in git): a second run only
writes the CSV, the plot and the table; delete a pass's files there to rerun it.  Writes
docs/dem_sweep.csv and docs/dem_sweep.svg (--quick: a tiny version, a 0.4 x scaled sweep at
24 mm depth, into out/dem_sweep_quick/).

usage (repository root; a build with the dem plugin, see docs/dem.md):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
        nice -n 5 python3 bench/dem_sweep_speeds.py [--quick] [--only s-study|speeds|shortcuts|bins]
        [--s 3,2] [--s-fine 2] [--plot]
--plot only redraws the SVG and reprints the table from the CSV.
"""
import csv
import json
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dem_accuracy_pass  # noqa: E402  (mean_err: the AR(1)-widened standard error)
import dem_sweep_plot  # noqa: E402
from pywear import dem  # noqa: E402
from pywear.errors import RangeError  # noqa: E402


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


QUICK = "--quick" in sys.argv
ONLY = arg("--only", None)
ROOT = os.path.join(HERE, "..")
CACHE = os.path.join(ROOT, "out", "dem_sweep_quick" if QUICK else "dem_sweep")
OUT_DIR = CACHE if QUICK else os.path.join(ROOT, "docs")
MESH = os.path.join(ROOT, "out", "dem_sweep", "sweep_cs.npz")

# seed 001 section 3.5: EDEM, CS at 60 mm depth, test-zone means (TR N, CNSP, AW mm)
SEED = {1.0: (116.08, 1381.87, 0.141), 1.5: (129.66, 1298.23, 0.168),
        2.0: (144.52, 1218.08, 0.196), 3.0: (183.99, 1087.49, 0.323)}

R0 = 1.5e-3          # m, seed 001's radius at s = 1
SEED_NO = 21         # the settled bins' insertion seed
if QUICK:
    SCALE = 0.4      # the sweep scaled down in x, y and z (span 100 mm)
    DEPTH = 0.024    # m, 0.4 x 60 mm
    WIDTH = 0.14     # m, span + 2 x 20 mm
    BED = 0.04       # m asked (settles a little higher)
    SRC_LX = 0.08    # m, source bin length
    WINDOW = (0.115, 0.06)   # m behind / ahead of the leading edge
    SLEEP = 0.025    # m
    TRAVEL, TEST = 0.14, (0.11, 0.14)   # m; test zone on the leading edge's x
    S_STUDY, S_FINE, SPEEDS = [3.0], 3.0, [1.5, 3.0]
else:
    SCALE = 1.0
    DEPTH = 0.06     # m, seed 001
    WIDTH = 0.35     # m: span 0.25 + 2 x 50 mm beside the wing tips (docs/dem_sweep.md)
    BED = 0.10       # m asked: settles to ~0.11, ~50 mm below the sweep (the seed: 90 mm)
    SRC_LX = 0.12    # m: the source is laid out in slabs and wraps (a seam per ~95 mm)
    WINDOW = (0.28, 0.10)    # behind: the sweep is 258.5 mm long; ahead: 100 mm
    SLEEP = 0.065    # m: the tool's swept box + 65 mm awake (the bed top is 54 mm above it)
    TRAVEL, TEST = 0.35, (0.27, 0.35)   # m: test zone once the whole sweep is in the soil
    S_STUDY = [float(v) for v in arg("--s", "3,2").split(",")]
    S_FINE = float(arg("--s-fine", "2"))
    SPEEDS = [1.0, 1.5, 2.0, 3.0]
# s, outer step: tool_pass's default when these passes ran (main has since moved it to 0.5 ms:
# at sleep 2 x depth 1 ms lowered the plate's CNSP and draft, docs/dem.md); here the sleepers
# are only the window's front, 65 mm and more ahead of the nose (docs/dem_sweep.md)
DURATION = 1e-3


def sweep_tool():
    """The CS surface (nodes m, tris) in tool_pass's frame, scaled for --quick."""
    if not os.path.exists(MESH):
        sys.exit(f"dem_sweep_speeds: {MESH} is missing: run bench/dem_sweep_mesh.py once with "
                 f"a build that has the geometry plugin (see its docstring)")
    m = np.load(MESH)
    return m["nodes"] * SCALE, m["tris"]


# The shortcuts measured one at a time at s = 3 and 1.5 m/s (--only shortcuts): the window
# against the full bin, and the bin 150 mm wider (125 mm beside each tip) or 30 mm deeper
# (the seed's 90 mm below the sweep); and the finest s's 1.5 m/s pass on a second source bin
# (--only bins).  name: (window, bin width m, bed depth asked m, the bin's insertion seed)
VARIANTS = {"": (WINDOW, WIDTH, BED, SEED_NO), "full": (None, WIDTH, BED, SEED_NO),
            "wide": (WINDOW, WIDTH + 0.15, BED, SEED_NO),
            "deep": (WINDOW, WIDTH, BED + 0.03, SEED_NO),
            "seed22": (WINDOW, WIDTH, BED, 22)}
S_SHORTCUTS = 3.0 if not QUICK else 3.0


def source_bin(s, width=WIDTH, bed=BED, seed=SEED_NO):
    """The settled bin of soil scaled by s, built once (cached with its measurements)."""
    name = f"bin_s{s:g}_seed{seed}" + ("" if (width, bed) == (WIDTH, BED) else
                                           f"_w{width:g}_d{bed:g}")
    path, meta_path = os.path.join(CACHE, name + ".h5"), os.path.join(CACHE, name + ".json")
    if not os.path.exists(meta_path):
        c0, w0 = time.process_time(), time.perf_counter()
        # poured at 30 % of the Rayleigh step (the fill's path does not matter, its rest state
        # does: a settled contact's overlap is the Hertz static one, independent of the step;
        # the passes run at the seed's 15 %); "at rest" at the same speed for every s: the
        # kinetic-energy threshold per particle scales with the mass, s^3
        # seeded insertion at a solid fraction of 0.25 can jam among coarse spheres (as in
        # bench/dem_accuracy.py): then 0.2
        for fill in (0.25, 0.2):
            try:
                b = dem.soil_bin((SRC_LX, width, bed), seed=seed, radius=R0 * s, path=path,
                                 insert_fraction=fill, time_step_fraction=0.3,
                                 ke_per_particle=1e-10 * s ** 3, max_time=1.0)
                break
            except RangeError as err:
                if fill == 0.2:
                    raise
                print(f"  {name}: {err}; inserting at 0.2", flush=True)
        meta = dict(count=b.count, bed_height=b.bed_height, bulk_density=b.bulk_density,
                    core_bulk_density=b.core_bulk_density, settled=b.settled,
                    insert_fraction=fill, settle_time=b.settle_time, cpu_s=time.process_time() - c0,
                    wall_s=time.perf_counter() - w0, load=os.getloadavg()[0])
        if not b.settled:
            raise RuntimeError(f"{name}: the bin did not settle: {b}")
        with open(meta_path, "w") as f:
            json.dump(meta, f, indent=1)
        print(f"  built {name}: {b} in {meta['cpu_s']:.0f} CPU s", flush=True)
    with open(meta_path) as f:
        return path, json.load(f)


def one_pass(s, speed, variant=""):
    """One pass (cached: a JSON of the results and an .npz of the series)."""
    key = f"s{s:g}_v{speed:g}" + (f"_{variant}" if variant else "")
    window, width, bed, seed = VARIANTS[variant]
    res_path = os.path.join(CACHE, f"pass_{key}.json")
    if os.path.exists(res_path):
        with open(res_path) as f:
            return json.load(f)
    path, meta = source_bin(s, width, bed, seed)
    nodes, tris = sweep_tool()
    load0 = os.getloadavg()[0]
    c0, w0 = time.process_time(), time.perf_counter()
    r = dem.tool_pass(dem.SoilSource(path), (nodes, tris), speed, DEPTH, TRAVEL,
                      zones=dem.Zones(*TEST), window=window, duration=DURATION,
                      sleep_distance=SLEEP, threads=1)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    test = r.zone == 1
    d, de, drho = dem_accuracy_pass.mean_err(r.draft_series[test])
    # the wear input per outer step (the whole tool's sum of F_n x slip, N m) as a rate per
    # metre of travel (N): its error, AR(1)-widened like the draft's, is AW's relative error
    rate = r.slip_force_series[test] / (speed * DURATION)
    wr, wre, wrho = dem_accuracy_pass.mean_err(rate)
    fn, fne, _ = dem_accuracy_pass.mean_err(r.normal_force_series[test])
    v, ve, _ = dem_accuracy_pass.mean_err(r.vertical_series[test])
    c, ce, _ = dem_accuracy_pass.mean_err(r.contacts_series[test])
    row = dict(key=key, s=s, speed=speed, variant=variant or "window", bin_seed=seed,
               window="" if window is None else f"{window[0]:g}/{window[1]:g}", width=width, depth=DEPTH, radius=R0 * s, draft=d, draft_err=de,
               draft_rho=drho, vertical=v, vertical_err=ve, cnsp=c, cnsp_err=ce,
               cnsp_x_s2=c * s * s, test_rows=int(np.sum(test)),
               # Archard over the test zone, W = seed 001's 0.8e-12 m^2/N (tool_pass)
               aw_mm=1e3 * r.aw, aw_err_mm=1e3 * r.aw * wre / wr if wr > 0 else 0.0,
               aw_per_m_mm=1e3 * r.aw_per_metre, wear_rate=r.wear_rate, wear_rate_err=wre,
               wear_rho=wrho, slip_force=float(r.tri_slip_force.sum()),
               slip=float(r.tri_slip.sum()), impulse=float(r.tri_impulse.sum()),
               contacts_begun=float(r.tri_contacts.sum()), normal_force=fn,
               normal_force_err=fne, tool_area=float(r.tri_area.sum()),
               depth_max_mm=1e3 * float(r.wear_depth.max()), test_travel=r.test_travel,
               test_duration=r.test_duration,
               particle_steps=r.particle_steps, awake_steps=r.awake_steps,
               max_particles=r.max_particles, inserted=r.inserted, dropped=r.dropped,
               seam_dropped=r.seam_dropped, histories=r.histories,
               histories_cut=getattr(r, "histories_cut", None), cpu_s=cpu, wall_s=wall,
               load=0.5 * (load0 + os.getloadavg()[0]), bin_count=meta["count"],
               bed_height=meta["bed_height"], core_bulk_density=meta["core_bulk_density"],
               bin_cpu_s=meta["cpu_s"])
    np.savez(os.path.join(CACHE, f"pass_{key}.npz"), x_tool=r.x_tool, draft=r.draft_series,
             vertical=r.vertical_series, contacts=r.contacts_series,
             particles=r.particles_series, zone=r.zone, slip_force=r.slip_force_series,
             normal_force=r.normal_force_series, tri_slip_force=r.tri_slip_force,
             tri_slip=r.tri_slip, tri_impulse=r.tri_impulse, tri_contacts=r.tri_contacts,
             tri_area=r.tri_area, wear_depth=r.wear_depth)
    with open(res_path, "w") as f:
        json.dump(row, f, indent=1)
    print(f"  {key}: draft {d:.1f} +- {de:.1f} N, CNSP {c:.0f} (x s^2 {c * s * s:.0f}), "
          f"{r.max_particles} particles max, {r.particle_steps:.3g} particle-steps "
          f"({r.awake_steps:.3g} awake), AW {1e3 * r.aw:.3g} mm, {cpu:.0f} CPU s, "
          f"{wall:.0f} s wall", flush=True)
    return row


COLUMNS = ["study", "key", "variant", "window", "width", "bin_seed", "s", "speed", "radius", "depth", "draft", "draft_err", "draft_rho",
           "vertical", "vertical_err", "cnsp", "cnsp_err", "cnsp_x_s2", "seed_tr", "seed_cnsp",
           "draft_vs_seed", "cnsp_x_s2_vs_seed", "test_rows", "particle_steps", "awake_steps",
           "max_particles", "inserted", "dropped", "seam_dropped", "histories", "histories_cut", "cpu_s", "wall_s", "load",
           "bin_count", "bed_height", "core_bulk_density", "bin_cpu_s",
           "aw_mm", "aw_err_mm", "seed_aw_mm", "aw_vs_seed", "aw_per_m_mm", "depth_max_mm",
           "wear_rate", "wear_rate_err", "wear_rho", "slip_force", "slip", "impulse",
           "contacts_begun", "normal_force", "normal_force_err", "tool_area", "test_travel",
           "test_duration"]


def _key(row):
    """A pass's cache key, also for rows of a CSV written before the key column."""
    if row.get("key"):
        return row["key"]
    v = row.get("variant") or "window"
    return f"s{float(row['s']):g}_v{float(row['speed']):g}" + ("" if v == "window" else f"_{v}")


def merged(path, rows):
    """The rows just run, and the CSV's rows of the studies and passes not run now (so that
    --only runs one study without dropping the others); a pass run now replaces its numbers
    in every study that lists it."""
    if not os.path.exists(path):
        return rows
    fresh = {_key(r): r for r in rows}
    done = {(r["study"], _key(r)) for r in rows}
    with open(path) as f:
        for old in csv.DictReader(f):
            if (old["study"], _key(old)) in done:
                continue
            k = _key(old)
            new = dict(old, **{c: v for c, v in fresh[k].items() if c != "study"}) \
                if k in fresh else old
            new["key"] = k
            rows.append(new)
    return rows


def main():
    if "--plot" in sys.argv:
        rows = dem_sweep_plot.read_csv(os.path.join(OUT_DIR, "dem_sweep.csv"))
        dem_sweep_plot.plot(rows, os.path.join(OUT_DIR, "dem_sweep.svg"), CACHE)
        print(dem_sweep_plot.markdown(rows))
        print(dem_sweep_plot.aw_markdown(rows))
        return
    os.makedirs(CACHE, exist_ok=True)
    jobs = []
    if ONLY in (None, "s-study"):
        jobs += [("s-study", s, 1.5) for s in S_STUDY]
    if ONLY in (None, "speeds"):
        # cheapest first (the steps go as 1 / speed), so a stopped run keeps the most speeds
        jobs += [("speeds", S_FINE, v) for v in sorted(SPEEDS, key=lambda v: -v)]
    if ONLY in (None, "shortcuts"):
        jobs += [("shortcuts", S_SHORTCUTS, 1.5, v) for v in ("", "full", "wide", "deep")]
    if ONLY in (None, "bins"):
        jobs += [("bins", S_FINE, 1.5, v) for v in ("", "seed22")]
    print(f"dem_sweep_speeds: {len(jobs)} passes, cache {CACHE}", flush=True)
    rows = []
    for study, s, v, *variant in jobs:
        print(f"{time.strftime('%H:%M:%S')} {study}: s = {s:g}, {v:g} m/s {''.join(variant)}",
              flush=True)
        row = dict(one_pass(s, v, *variant), study=study)
        window, width, _, _ = VARIANTS[variant[0] if variant else ""]
        row.setdefault("variant", variant[0] if variant and variant[0] else "window")
        row.setdefault("window", "" if window is None else f"{window[0]:g}/{window[1]:g}")
        row.setdefault("width", width)
        tr, cnsp, aw = SEED[v]
        row.update(seed_tr=tr, seed_cnsp=cnsp, draft_vs_seed=row["draft"] / tr - 1,
                   cnsp_x_s2_vs_seed=row["cnsp_x_s2"] / cnsp - 1, seed_aw_mm=aw,
                   aw_vs_seed=row["aw_mm"] / aw - 1 if "aw_mm" in row else None)
        rows.append(row)
    path = os.path.join(OUT_DIR, "dem_sweep.csv")
    rows = merged(path, rows)
    rows.sort(key=lambda r: (r["study"], -float(r["s"]), float(r["speed"]),
                             r.get("variant", "")))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for row in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    rows = dem_sweep_plot.read_csv(path)
    dem_sweep_plot.plot(rows, os.path.join(OUT_DIR, "dem_sweep.svg"), CACHE)
    print(dem_sweep_plot.markdown(rows))
    print(dem_sweep_plot.aw_markdown(rows))
    print(f"wrote {path} and dem_sweep.svg")


if __name__ == "__main__":
    main()
