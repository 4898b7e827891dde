#!/usr/bin/env python3
"""What the moving window and sleeping save, and what they cost in draft accuracy.

One settled seed-001 bin (pywear.dem.soil_bin) is the soil source; a 45-degree plate passes
through it at 1.5 m/s (seed 001's speed) in a full bin and with each option.  For each run:
the draft and the contact count averaged over the test zone (the middle third of the travel)
with their standard errors, particle-steps (all and awake), the largest particle count and the
wall time.  Then the window at 1, 2 and 3 m/s (seed 001's other speeds).  Writes
docs/dem_window.csv and docs/dem_window.svg.

usage (from a build tree's environment, see docs/dem.md):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
        python bench/dem_window.py [--quick] [--duration 1e-3]
    ... python bench/dem_window.py --seeds 12,13   # full / sleeping / window on other bins
    ... nice -n 5 python bench/dem_window.py --histories [--runs "full bin;window + hold"]
        [--sources 12,13,13L] [--travel 0.12]   # the comparison with the contact histories
        carried into the layout (seeds 12 and 13 and a source twice as long, seed 13), rows
        appended to docs/dem_window_histories.csv, plot docs/dem_window_histories.svg; each
        run against the full bin of its source and travel, and pooled over the sources of one
        travel (the mean difference with its combined error)
    ... nice -n 10 python bench/dem_window.py --histories --sources 11L,14L --travel 0.36 \
        --runs "window + hold;full bin;full bin, sleep 2 x depth"   # the long comparison
    Why sleeping at 2 x depth lowered CNSP at 120 mm: bench/dem_window_sleep.py.
    Whether the window itself lowers the draft (many sources, one setting at a time):
    bench/dem_window_bias.py.
"""
import csv
import math
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dem_svg  # noqa: E402
from pywear import dem  # noqa: E402

QUICK = "--quick" in sys.argv
HERE = os.path.dirname(os.path.abspath(__file__))
DOCS = os.path.join(HERE, "..", "docs")
BIN = (0.06, 0.04, 0.025) if not QUICK else (0.04, 0.03, 0.02)
DEPTH = 0.012 if not QUICK else 0.008
TRAVEL = 0.12 if not QUICK else 0.06
TOOL = dem.plate(0.016 if not QUICK else 0.01, 0.03, 45)
# outer step (s): the committed docs/dem_window.csv and dem_window_seeds.csv were made with
# 2.5 ms, before two fixes to sleeping (docs/dem.md); the --histories rows with 1 ms (kept
# here so that they compare); tool_pass's default is now 0.5 ms (runs named '0.5 ms steps')
DURATION = float(sys.argv[sys.argv.index("--duration") + 1]) if "--duration" in sys.argv else 1e-3


def run(label, speed=1.5, window=None, histories=True, **kw):
    """One tool_pass on SRC; its row (printed)."""
    src = dem.SoilSource(SRC, histories=histories)
    duration = kw.pop("duration", DURATION)
    t = time.perf_counter()
    cpu = time.process_time()
    r = dem.tool_pass(src, TOOL, speed, DEPTH, TRAVEL, window=window, duration=duration, **kw)
    wall = time.perf_counter() - t
    cpu = time.process_time() - cpu
    # the standard error from means of 4 ms blocks of rows (longer than the draft's
    # correlation time): std / sqrt(rows) treats correlated rows as independent.  (The rows
    # of docs/dem_window_histories.csv with 0.5 ms steps were made with 4-row, 2 ms blocks.)
    blocks = []
    b = max(1, round(4e-3 / duration))
    for series in (r.draft_series, r.contacts_series):
        v = series[r.zone == 1]
        v = v[:len(v) // b * b].reshape(-1, b).mean(axis=1)
        blocks.append(float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan"))
    row = dict(label=label, speed=speed, window="" if window is None else
               f"{window[0]:g}/{window[1]:g}", sleep_distance=kw.get("sleep_distance",
                                                                       0.5 * window[1] if window else 0),
               draft_N=r.draft, draft_err_N=r.draft_err, contacts=r.contacts,
               contacts_err=r.contacts_err, test_rows=r.test_rows,
               particle_steps=r.particle_steps, awake_steps=r.awake_steps,
               max_particles=r.max_particles, inserted=r.inserted, dropped=r.dropped,
               draft_err_blocks_N=blocks[0], contacts_err_blocks=blocks[1],
               wall_s=wall, cpu_s=cpu, load=os.getloadavg()[0], histories=int(histories),
               handed=r.histories,
               hold_distance=kw.get("hold_distance", max(0.0, window[1] - 6 * float(src.r.max()))
                                    if window else 0),
               vertical_N=r.vertical, vertical_err_N=r.vertical_err, duration_ms=duration * 1e3)
    print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                    for k, v in row.items()), flush=True)
    return row


def repeat(seeds):
    """Full bin, full bin with sleeping at 2 x depth, window: one source bin per seed; rows
    appended to docs/dem_window_seeds.csv."""
    global SRC
    out = os.path.join(DOCS, "dem_window_seeds.csv")
    for seed in seeds:
        SRC = os.path.join(tempfile.gettempdir(), f"dem_window_source{seed}.h5")
        dem.soil_bin(BIN, seed=seed, path=SRC)
        rows = [run("full bin"), run("full bin, sleep 2 x depth", sleep_distance=2 * DEPTH),
                run("window", window=(0.04, 0.06), sleep_distance=2 * DEPTH)]
        new = not os.path.exists(out)
        with open(out, "a", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["seed"] + list(rows[0]))
            if new:
                w.writeheader()
            for r in rows:
                w.writerow(dict(seed=seed, **r))


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


RUNS = {  # label: tool_pass keyword arguments (window: 40 mm behind, 60 mm ahead)
    "full bin": {},
    "full bin, sleep 2 x depth": dict(sleep_distance=2 * DEPTH),
    "window": dict(window=(0.04, 0.06), sleep_distance=2 * DEPTH, hold_distance=0),
    "window, no histories": dict(window=(0.04, 0.06), sleep_distance=2 * DEPTH,
                                 hold_distance=0, histories=False),
    "window + hold": dict(window=(0.04, 0.06), sleep_distance=2 * DEPTH),
    "full bin, sleep 3 x depth": dict(sleep_distance=3 * DEPTH),
    "window + hold, sleep 3 x depth": dict(window=(0.04, 0.06), sleep_distance=3 * DEPTH),
    # a touched sleeper wakes at the next outer step: half the step, half the lag
    # (bench/dem_window_sleep.py; rows without duration_ms in the CSV are 1 ms)
    "window + hold, 0.5 ms steps": dict(window=(0.04, 0.06), sleep_distance=2 * DEPTH,
                                        duration=5e-4),
    "full bin, sleep 2 x depth, 0.5 ms steps": dict(sleep_distance=2 * DEPTH, duration=5e-4),
}


def with_histories():
    """The runs of RUNS (--runs, keys separated by ";"; default all) with the source's contact
    histories carried into the layout, on the source bins of --sources (default 12,13,13L:
    seeds 12 and 13, 60 mm long, and seed 13 twice as long, one wrap instead of three), for
    --travel m (default TRAVEL).  Each row's CPU time and the load beside it; rows appended to
    docs/dem_window_histories.csv (plot: --plot), and each run compared with the full bin of
    the same source and travel in combined standard errors (from 4-row block means)."""
    global SRC, TRAVEL
    TRAVEL = float(arg("--travel", TRAVEL))
    labels = arg("--runs", ";".join(RUNS)).split(";")  # labels hold commas
    out = os.path.join(DOCS, arg("--csv", "dem_window_histories.csv"))
    for spec in arg("--sources", "12,13,13L").split(","):
        seed, lx = int(spec.rstrip("L")), BIN[0] * (2 if spec.endswith("L") else 1)
        SRC = os.path.join(tempfile.gettempdir(), f"dem_window_hist{seed}_{lx:g}.h5")
        if not os.path.exists(SRC):  # soil_bin is deterministic: a bin made before is reused
            cpu = time.process_time()
            b = dem.soil_bin((lx, BIN[1], BIN[2]), seed=seed, path=SRC)
            print(f"source bin seed {seed}, {lx * 1e3:g} mm: {b}, "
                  f"{time.process_time() - cpu:.0f} s CPU", flush=True)
        runs = []
        for label in labels:
            kw = dict(RUNS[label])
            runs.append(dict(seed=seed, source_mm=round(lx * 1e3), travel_mm=round(TRAVEL * 1e3),
                             **run(label, **kw)))
        old = []
        if os.path.exists(out):
            with open(out) as f:
                old = list(csv.DictReader(f))
        fields = list(dict.fromkeys([k for r in old + runs for k in r]))
        with open(out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields, restval="")
            w.writeheader()
            w.writerows(old + runs)
    compare_and_plot(out)


def compare_and_plot(path):
    """Each row against the full bin of its source and travel: the difference and how many
    combined standard errors it is; the plot of draft and CNSP per source."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    key = lambda r: (r["seed"], r["source_mm"], r.get("travel_mm") or "120")  # noqa: E731
    full = {key(r): r for r in rows if r["label"] == "full bin"}
    for r in rows:
        ref = full.get(key(r))
        if ref is None or r is ref:
            continue
        for q, e in (("draft_N", "draft_err_blocks_N"), ("contacts", "contacts_err_blocks")):
            a, b = float(r[q]), float(ref[q])
            se = math.hypot(float(r[e]), float(ref[e]))
            print(f"  seed {r['seed']}, {r['source_mm']} mm source, {key(r)[2]} mm travel, "
                  f"{r['label']}: {q} {a:.3g} vs {b:.3g}: {(a - b) / b:+.0%}, "
                  f"{(a - b) / se:+.2f} combined standard errors")
    # pooled over the sources of one travel: the mean of the per-source differences (equal
    # weights) with its error sqrt(sum of the combined variances) / n, the sources being
    # independent bins
    pooled = {}
    for r in rows:
        ref = full.get(key(r))
        if ref is None or r is ref:
            continue
        for q, e in (("draft_N", "draft_err_blocks_N"), ("contacts", "contacts_err_blocks")):
            pooled.setdefault((key(r)[2], r["label"], q), []).append(
                (float(r[q]) - float(ref[q]), math.hypot(float(r[e]), float(ref[e])),
                 float(ref[q])))
    for (travel, label, q), d in sorted(pooled.items()):
        if len(d) < 2:
            continue
        mean = sum(v[0] for v in d) / len(d)
        err = math.sqrt(sum(v[1] ** 2 for v in d)) / len(d)
        base = sum(v[2] for v in d) / len(d)
        print(f"  pooled over {len(d)} sources, {travel} mm travel, {label}: {q} difference "
              f"{mean:+.3g} ± {err:.2g} ({mean / base:+.0%} of the full bin's mean "
              f"{base:.3g}), {mean / err:+.2f} combined standard errors")
    sources = sorted({key(r) for r in rows})
    print("| source | travel (mm) | run | draft (N) | CNSP | particle-steps | awake | dropped "
          "| CPU (s) | load |\n|---|---|---|---|---|---|---|---|---|---|")
    for src in sources:
        for r in rows:
            if key(r) != src:
                continue
            ps, aw = float(r["particle_steps"]), float(r["awake_steps"])
            ref = full.get(src)
            share = f" ({ps / float(ref['particle_steps']):.0%})" if ref else ""
            awake = f" ({aw / float(ref['particle_steps']):.0%})" if ref else ""
            print(f"| seed {r['seed']}, {r['source_mm']} mm | {src[2]} | {r['label']} | "
                  f"{float(r['draft_N']):.2f} ± {float(r['draft_err_blocks_N']):.2f} | "
                  f"{float(r['contacts']):.1f} ± {float(r['contacts_err_blocks']):.1f} | "
                  f"{ps:.3g}{share} | {aw:.3g}{awake} | {r['dropped']} of {r['inserted']} | "
                  f"{float(r['cpu_s']):.0f} | {float(r['load']):.0f} |")
    panels = []
    for q, e, title in (("draft_N", "draft_err_blocks_N", "test-zone draft (N)"),
                        ("contacts", "contacts_err_blocks", "test-zone CNSP")):
        series = []
        for label in RUNS:
            pts = [(k, float(r[q]), float(r[e])) for k, s in enumerate(sources)
                   for r in rows if key(r) == s and r["label"] == label]
            if pts:
                series.append((label, pts))
        panels.append(dict(series=series, title=title + " per source",
                           xlabel="source: " + ", ".join(f"{k}: seed {s[0]} {s[1]} mm / {s[2]}"
                                                         for k, s in enumerate(sources)),
                           ylabel=title))
    dem_svg.write(os.path.join(DOCS, "dem_window_histories.svg"), panels)
    print("wrote", path, "and the .svg")


if __name__ == "__main__":
    if "--histories" in sys.argv:
        with_histories()
        sys.exit(0)
    if "--plot" in sys.argv:
        compare_and_plot(os.path.join(DOCS, "dem_window_histories.csv"))
        sys.exit(0)
    if "--seeds" in sys.argv:  # e.g. --seeds 12,13: the comparison repeated on other bins
        repeat([int(v) for v in sys.argv[sys.argv.index("--seeds") + 1].split(",")])
        sys.exit(0)
    SRC = os.path.join(tempfile.gettempdir(), "dem_window_source.h5")
    t = time.perf_counter()
    b = dem.soil_bin(BIN, seed=11, path=SRC)
    print(f"source bin {b} in {time.perf_counter() - t:.1f} s wall", flush=True)
    rows = [run("full bin")]
    for f in (1, 2, 3):
        rows.append(run(f"full bin, sleep {f} x depth", sleep_distance=f * DEPTH))
    win = (0.04, 0.06) if not QUICK else (0.025, 0.04)
    rows.append(run("window", window=win, sleep_distance=2 * DEPTH))
    for v in (1.0, 2.0, 3.0):
        rows.append(run(f"window {v:g} m/s", speed=v, window=win, sleep_distance=2 * DEPTH))
    name = "dem_window_quick" if QUICK else "dem_window"
    with open(os.path.join(DOCS, name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    at15 = [r for r in rows if r["speed"] == 1.5]
    dem_svg.write(os.path.join(DOCS, name + ".svg"), [
        dict(series=[("test-zone draft, 1.5 m/s", [(r["awake_steps"] / 1e6, r["draft_N"],
                                                    r["draft_err_N"]) for r in at15])],
             title="draft vs work (full bin, sleeping, window)",
             xlabel="awake particle-steps (millions)", ylabel="draft (N)"),
        dict(series=[("window + sleeping", [(r["speed"], r["draft_N"], r["draft_err_N"])
                                            for r in rows if r["label"].startswith("window")])],
             title="draft vs speed", xlabel="speed (m/s)", ylabel="draft (N)")])
    print("wrote", os.path.join(DOCS, name + ".csv"))
