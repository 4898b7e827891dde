#!/usr/bin/env python3
"""What accuracy costs in the DEM: the draft and the wear rate of a tool in a soil bin against
CPU time, for the time step, the particle radius (coarse graining) and the bin's size.

A 16 mm x 20 mm plate at 45 degrees rake, 10 mm deep, passes 100 mm at 1.5 m/s (seed 001's
speed) through a full bin of settled seed-001 soil (bench/dem_accuracy_pass.py).  Each pass
gives, over the test zone (leading edge 15-90 mm into the soil, 50 outer steps of 1 ms), the
draft (N) and the wear rate W = Sigma F_n x slip distance per metre of travel (N), each with
its standard error, and the Archard volume rate K/H W with seed 001's wear factor
K/H = 0.8e-12 m^2/N.  Knobs, one at a time from the base case (15 % Rayleigh, s = 1, bin 3 x
the tool's width and 2 x its depth), each against its finest setting:

  time step   5, 10, 15, 20, 30, 40 % of the Rayleigh step (reference 5 %)
  radius      coarse graining s = 1, 1.5, 2, 3: R = 1.5 mm x s (reference s = 1)
  bin width   2, 3, 4, 6 x the tool's width (reference 6 x)
  bin depth   1.5, 2, 3 x the tool's depth (reference 3 x)

The laid-out soil is handed the contact springs it had in the settled bin (SoilSource
histories, as tool_pass does); a control knob lays the base case out without them.  The time
step is run on four settled bins (seeds 11-14: its wear trend is the study's strongest claim,
and the spread of the four per-bin slopes gives the slope's error), the radius on two (11, 12),
the springs control on four, the bin size on two (11, 12); the table shows the mean over
bins.
Settled bins are built once per (s, width, depth, seed) and cached in out/dem_accuracy/ (not in
git; a bin saved without contact histories is built again), as is each pass, one file per pass
keyed by its settings and whether the springs were handed over (delete the folder to rerun).
Two runs with different --only may share the cache at once (a bin is built under a lock).
Writes docs/dem_accuracy.csv and docs/dem_accuracy.svg (--quick: a smaller version into out/).

usage (from the repository root of a build tree, see docs/dem.md):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
        nice -n 10 python3 bench/dem_accuracy.py [--quick] [--only KNOB,...] [--bins SEED,...]
--only runs some knobs (time_step, radius, bin_width, bin_depth, springs), --bins some source
bins (seeds 11-14), the CSV and plot then holding only them.
"""
import csv
import fcntl
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dem_accuracy_pass  # noqa: E402
import dem_accuracy_plot  # noqa: E402
from pywear import dem  # noqa: E402
from pywear.errors import RangeError  # noqa: E402

QUICK = "--quick" in sys.argv
# --only time_step,radius: run these knobs alone (the CSV and the plot then hold only them)
ONLY = sys.argv[sys.argv.index("--only") + 1].split(",") if "--only" in sys.argv else None
# --bins 11: only the source bins of these seeds
BINS = [int(v) for v in sys.argv[sys.argv.index("--bins") + 1].split(",")] \
    if "--bins" in sys.argv else None
ROOT = os.path.join(HERE, "..")
CACHE = os.path.join(ROOT, "out", "dem_accuracy_quick" if QUICK else "dem_accuracy")
OUT_DIR = CACHE if QUICK else os.path.join(ROOT, "docs")

R0 = 1.5e-3          # m, seed 001's particle radius (s = 1); radii R x U(0.95, 1.05)
SPEED = 1.5          # m/s, seed 001
TOOL_W, TOOL_L, RAKE = 0.016, 0.02, 45.0   # m, m, degrees
DEPTH = 0.01         # m, the tool's working depth
TRAVEL = 0.05 if QUICK else 0.10           # m
TEST = (0.012, 0.045) if QUICK else (0.015, 0.09)  # m: leading-edge x of the test zone
ARCHARD = 0.8e-12    # m^2/N, seed 001's wear factor (NM360): volume per (normal force x slip)
# width in tool widths, bed in tool depths; springs 1: the laid-out soil gets its contact
# histories from the bin (SoilSource(histories=True), tool_pass's default), 0: it starts without
BASE = dict(s=1.0, width=3.0, bed=2.0, frac=0.15, springs=1)

if QUICK:
    KNOBS = [("time_step", "frac", [0.1, 0.4], 0.1, (11,)),
             ("radius", "s", [1.0, 2.0], 1.0, (11,)),
             ("bin_width", "width", [2.0, 3.0], 3.0, (11,)),
             ("bin_depth", "bed", [2.0, 3.0], 3.0, (11,)),
             ("springs", "springs", [1, 0], 1, (11,))]
else:
    KNOBS = [("time_step", "frac", [0.05, 0.1, 0.15, 0.2, 0.3, 0.4], 0.05, (11, 12, 13, 14)),
             ("radius", "s", [1.0, 1.5, 2.0, 3.0], 1.0, (11, 12)),
             ("bin_width", "width", [2.0, 3.0, 4.0, 6.0], 6.0, (11, 12)),
             ("bin_depth", "bed", [1.5, 2.0, 3.0], 3.0, (11, 12)),
             ("springs", "springs", [1, 0], 1, (11, 12, 13, 14))]


def source_bin(s, width, bed, seed):
    """The settled bin for a scale, width and depth (in the tool's units), built once: long
    enough that the full bin is cut from its interior without a wrap (no seam)."""
    rmax = 1.05 * R0 * s
    lx = TRAVEL + 2 * DEPTH + 2 * rmax + 2 * 4 * rmax + 1e-3  # pass length + the two margins
    size = (lx, width * TOOL_W, bed * DEPTH)
    name = f"bin_s{s:g}_w{width:g}_d{bed:g}_seed{seed}"
    path, meta_path = os.path.join(CACHE, name + ".h5"), os.path.join(CACHE, name + ".json")
    # another run of the study (--only) may be building the same bin: one at a time
    with open(os.path.join(CACHE, name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        return _build_bin(name, size, s, seed, path, meta_path)


def _build_bin(name, size, s, seed, path, meta_path):
    meta = None
    if os.path.exists(meta_path):
        with open(meta_path) as f:
            meta = json.load(f)
    # a bin saved before soil_bin kept the contact histories has none to hand over: rebuild
    if meta is None or not meta.get("history_entries"):
        c0 = time.process_time()
        # soil_bin's seeded insertion at a solid fraction of 0.25 can jam in a narrow box of
        # coarse spheres (s = 1.5, seed 12 placed 1683 of 1684): then it inserts at 0.2
        for fill in (0.25, 0.2):
            try:
                b = dem.soil_bin(size, seed=seed, radius=R0 * s, path=path, insert_fraction=fill)
                break
            except RangeError as err:
                if fill == 0.2:
                    raise
                print(f"  {name}: {err}; inserting at 0.2", flush=True)
        meta = dict(count=b.count, core_bulk_density=b.core_bulk_density,
                    bulk_density=b.bulk_density, bed_height=b.bed_height, settled=b.settled,
                    insert_fraction=fill, settle_cpu_s=time.process_time() - c0,
                    history_entries=dem.SoilSource(path).h_count)
        if not b.settled:
            raise RuntimeError(f"{name}: the bin did not settle: {b}")
        if not meta["history_entries"]:
            raise RuntimeError(f"{name}: the saved bin holds no contact histories")
        with open(meta_path, "w") as f:
            json.dump(meta, f)
        print(f"  built {name}: {b} in {meta['settle_cpu_s']:.1f} CPU s", flush=True)
    return path, meta


def one(s, width, bed, frac, springs, seed):
    """One pass, cached in its own file keyed by its settings (h1: springs handed over)."""
    key = f"s{s:g}_w{width:g}_d{bed:g}_f{frac:g}_h{springs:d}_seed{seed}"
    run_path = os.path.join(CACHE, "runs", key + ".json")
    if os.path.exists(run_path):
        with open(run_path) as f:
            return json.load(f)
    path, meta = source_bin(s, width, bed, seed)
    src = dem.SoilSource(path, histories=bool(springs))
    r = dem_accuracy_pass.wear_pass(src, dem.plate(TOOL_W, TOOL_L, RAKE), SPEED, DEPTH, TRAVEL,
                                    TEST, time_step_fraction=frac)
    row = {k: v for k, v in r.items() if not hasattr(v, "__len__")}
    row.update(bin_particles=meta["count"], core_bulk_density=meta["core_bulk_density"],
               settle_cpu_s=meta["settle_cpu_s"], key=key,
               load=os.getloadavg()[0], nice=os.nice(0))
    os.makedirs(os.path.dirname(run_path), exist_ok=True)
    with open(run_path + ".part", "w") as f:
        json.dump(row, f, indent=1)
    os.replace(run_path + ".part", run_path)  # a reader never sees half a file
    print(f"  {key}: draft {row['draft_N']:.3f} +- {row['draft_err_N']:.3f} N, wear "
              f"{row['wear_N']:.4f} +- {row['wear_err_N']:.4f} N, CNSP {row['contacts']:.1f}, "
              f"{row['particles']} particles, {row['cpu_s']:.1f} CPU s, {row['wall_s']:.1f} s "
              f"wall, {row['histories']} springs handed over", flush=True)
    return row


def deviation(v, e, ref, eref):
    """v / ref - 1 and its standard error, the two errors taken as independent."""
    return v / ref - 1, math.hypot(e / ref, v * eref / ref ** 2)


def seed_mean(rows):
    """Mean over bins of the same setting; the error of a mean of independent means, and
    (spread_err) the standard error from the spread of the bins' values, std / sqrt(n)."""
    n = len(rows)
    out = dict(rows[0])
    for k in ("draft_N", "wear_N", "contacts", "cpu_s", "wall_s", "particle_steps",
              "particles", "core_bulk_density", "bed_height_mm", "histories", "load"):
        out[k] = sum(r[k] for r in rows) / n
    for k in ("draft_N", "wear_N"):
        m = out[k]
        out[k.replace("_N", "_spread_err_N")] = math.sqrt(
            sum((r[k] - m) ** 2 for r in rows) / (n - 1) / n) if n > 1 else math.nan
    for k in ("normal_N", "slip_per_m"):
        out[k] = sum(r.get(k, math.nan) for r in rows) / n
    for k in ("draft_err_N", "wear_err_N", "contacts_err", "normal_err_N", "slip_per_m_err"):
        out[k] = math.sqrt(sum(r.get(k, math.nan) ** 2 for r in rows)) / n
    out["seed"] = "mean" if n > 1 else rows[0]["seed"]
    return out


def trend(table, knob, col, seed=None):
    """Weighted least-squares line through the passes of a knob (every bin, or the bin of
    ``seed``): col against the knob's value, weights 1 / error^2, the slope's error widened by
    sqrt(reduced chi^2) when the scatter exceeds the errors.  Returns (slope, its error, value
    at 0) in col's units per unit of the knob."""
    rows = [r for r in table if r["knob"] == knob and r["seed"] != "mean" and
            (seed is None or r["seed"] == seed)]
    x = [r["value"] for r in rows]
    y = [r[col] for r in rows]
    w = [1 / r[col.replace("_N", "_err_N")] ** 2 for r in rows]
    sw = sum(w)
    xm, ym = sum(a * b for a, b in zip(w, x)) / sw, sum(a * b for a, b in zip(w, y)) / sw
    sxx = sum(a * (b - xm) ** 2 for a, b in zip(w, x))
    slope = sum(a * (b - xm) * (c - ym) for a, b, c in zip(w, x, y)) / sxx
    y0 = ym - slope * xm
    chi2 = sum(a * (c - y0 - slope * b) ** 2 for a, b, c in zip(w, x, y)) / max(len(x) - 2, 1)
    return slope, math.sqrt(1 / sxx) * math.sqrt(max(chi2, 1.0)), y0


def paired(table):
    """For knobs run on three bins or more: each setting's deviation from the reference taken
    bin by bin (the same packing on both sides), and the mean of those with its standard
    error from their spread, std / sqrt(n), an error free of the row statistics."""
    out = ""
    for knob, _, values, ref_value, seeds in KNOBS:
        rows = [r for r in table if r["knob"] == knob and r["seed"] != "mean"]
        seeds = sorted({r["seed"] for r in rows})
        if len(seeds) < 3:
            continue
        ref = {r["seed"]: r for r in rows if r["value"] == ref_value}
        for v in values:
            if v == ref_value:
                continue
            for col in ("draft_N", "wear_N"):
                d = [100 * (r[col] / ref[r["seed"]][col] - 1) for r in rows if r["value"] == v]
                m = sum(d) / len(d)
                se = math.sqrt(sum((q - m) ** 2 for q in d) / (len(d) - 1) / len(d))
                out += (f"\n{knob} {v:g} against {ref_value:g}, {col} bin by bin: "
                        + ", ".join(f"{q:+.0f}" for q in d)
                        + f" %; mean {m:+.1f} ± {se:.1f} % (spread between the {len(d)} bins)")
    return out + "\n"


def markdown(table):
    """The docs' table: one line per setting (the mean over bins where there are several)."""
    lines = ["| knob | value | spheres | tool width / d, depth / d | draft (N) | draft vs finest "
             "| wear rate (N) | wear vs finest | Archard (mm^3/m) | Σ F_n (N), Σ slip / m | CNSP "
             "| CPU s / pass |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for knob, _, values, ref_value, seeds in KNOBS:
        rows = [r for r in table if r["knob"] == knob and
                (r["seed"] == "mean" or len(seeds) == 1)]
        for r in rows:
            def dev(c):
                if r["value"] == ref_value:
                    return "reference"
                d, e = 100 * r[c + "_dev"], 100 * r[c + "_dev_err"]
                return f"{d:+.0f} ± {e:.0f} %" + ("" if abs(d) <= 2 * e else " **")
            v = f"{100 * r['value']:g} %" if knob == "time_step" else \
                ("handed over" if r["value"] else "none") if knob == "springs" else \
                f"{r['value']:g}"
            lines.append(f"| {knob} | {v} | {r['particles']:.0f} | "
                         f"{r['tool_width_over_d']:.1f}, {r['depth_over_d']:.1f} | "
                         f"{r['draft_N']:.2f} ± {r['draft_err_N']:.2f} | "
                         f"{dev('draft')} | {r['wear_N']:.3f} ± {r['wear_err_N']:.3f} | "
                         f"{dev('wear')} | {r['archard_mm3_per_m']:.2e} | "
                         f"{r.get('normal_N', math.nan):.2f}, "
                         f"{r.get('slip_per_m', math.nan):.3f} | "
                         f"{r['contacts']:.1f} | "
                         f"{r['cpu_s']:.1f} |")
    return "\n".join(lines) + "\n"


def main():
    os.makedirs(CACHE, exist_ok=True)
    table = []
    for knob, param, values, ref_value, seeds in KNOBS:
        if ONLY and knob not in ONLY:
            continue
        print(f"{knob}: {param} = {values}, reference {ref_value:g}, bins {seeds}", flush=True)
        groups = {}
        for v in values:
            cfg = dict(BASE, **{param: v})
            per_seed = []
            for seed in seeds if BINS is None else [b for b in seeds if b in BINS]:
                r = dict(one(cfg["s"], cfg["width"], cfg["bed"], cfg["frac"], cfg["springs"],
                             seed))
                meta = source_bin(cfg["s"], cfg["width"], cfg["bed"], seed)[1]
                # counted again from the layout: passes run before SoilSource.hand_over wrote a
                # pair once (8aa988a, results bit-identical) counted its pairs from both ends
                r["histories"] = dem_accuracy_pass.springs_handed(
                    dem.SoilSource(source_bin(cfg["s"], cfg["width"], cfg["bed"], seed)[0],
                                   histories=bool(cfg["springs"])), DEPTH, TRAVEL)
                r.update(knob=knob, value=v, seed=seed, bed_height_mm=1e3 * meta["bed_height"],
                         insert_fraction=meta.get("insert_fraction", 0.25), **cfg)
                per_seed.append(r)
            groups[v] = per_seed + ([seed_mean(per_seed)] if len(seeds) > 1 else [])
        for v, rows in groups.items():
            for r, ref in zip(rows, groups[ref_value]):
                r["draft_dev"], r["draft_dev_err"] = deviation(
                    r["draft_N"], r["draft_err_N"], ref["draft_N"], ref["draft_err_N"])
                r["wear_dev"], r["wear_dev_err"] = deviation(
                    r["wear_N"], r["wear_err_N"], ref["wear_N"], ref["wear_err_N"])
                if v == ref_value:
                    r["draft_dev_err"] = r["wear_dev_err"] = 0.0
                table.append(r)
    cols = ["knob", "value", "seed", "s", "width", "bed", "frac", "springs", "histories",
            "radius_mm",
            "tool_width_over_d", "depth_over_d", "bin_width_mm", "bed_asked_mm", "bed_height_mm",
            "substep_s",
            "particles", "core_bulk_density", "draft_N", "draft_err_N", "draft_spread_err_N",
            "draft_dev", "draft_dev_err", "wear_N", "wear_err_N", "wear_spread_err_N",
            "wear_dev", "wear_dev_err",
            "archard_mm3_per_m", "contacts", "contacts_err", "normal_N", "normal_err_N",
            "slip_per_m", "slip_per_m_err", "rows", "particle_steps", "cpu_s",
            "wall_s", "load", "settle_cpu_s", "insert_fraction", "within_2se"]
    for r in table:
        d = 2 * R0 * r["s"]
        r.update(radius_mm=1e3 * R0 * r["s"], tool_width_over_d=TOOL_W / d,
                 depth_over_d=DEPTH / d, bin_width_mm=1e3 * r["width"] * TOOL_W,
                 bed_asked_mm=1e3 * r["bed"] * DEPTH, archard_mm3_per_m=ARCHARD * r["wear_N"] * 1e9,
                 within_2se="ref" if r["draft_dev_err"] == 0 else
                 ("draft" if abs(r["draft_dev"]) <= 2 * r["draft_dev_err"] else "") + "," +
                 ("wear" if abs(r["wear_dev"]) <= 2 * r["wear_dev_err"] else ""))
    name = "dem_accuracy"
    with open(os.path.join(OUT_DIR, name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in table:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    dem_accuracy_plot.write(os.path.join(OUT_DIR, name + ".svg"), table)
    md = markdown(table)
    for col in ("draft_N", "wear_N") if any(r["knob"] == "time_step" for r in table) else ():
        b, e, y0 = trend(table, "time_step", col)
        seeds = sorted({r["seed"] for r in table if r["knob"] == "time_step"} - {"mean"})
        n = sum(1 for r in table if r["knob"] == "time_step" and r["seed"] != "mean")
        md += (f"\ntime step: {col} = {y0:.4g} + ({b:.4g} ± {e:.3g}) x fraction (weighted line "
               f"through the {n} passes): {100 * 0.1 * b / y0:+.1f} ± {100 * 0.1 * e / y0:.1f} % "
               f"of the zero-step value per 10 points of the "
               f"Rayleigh step, {abs(b) / e:.1f} standard errors from flat\n")
        if len(seeds) > 2:
            # the same line through each bin alone, relative to that bin's zero-step value: the
            # spread of these slopes between bins is the error that holds whatever the rows'
            # correlation (one number per independent packing)
            rel = []
            for sd in seeds:
                bs, es, ys = trend(table, "time_step", col, sd)
                rel.append(100 * 0.1 * bs / ys)
                md += (f"  seed {sd}: {rel[-1]:+.1f} ± {100 * 0.1 * es / ys:.1f} % per 10 points "
                       f"(its own line)\n")
            m = sum(rel) / len(rel)
            se = math.sqrt(sum((v - m) ** 2 for v in rel) / (len(rel) - 1) / len(rel))
            md += (f"  between the {len(rel)} bins: {m:+.1f} ± {se:.1f} % per 10 points (mean, "
                   f"std / sqrt(n) of the per-bin slopes), {abs(m) / se:.1f} standard errors "
                   f"from flat\n")
    md += paired(table)
    with open(os.path.join(CACHE, "table.md"), "w") as f:
        f.write(md)
    print(md)
    print("wrote", os.path.join(OUT_DIR, name + ".csv"), "and .svg")


if __name__ == "__main__":
    main()
