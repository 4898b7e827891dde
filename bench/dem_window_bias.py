#!/usr/bin/env python3
"""Does the moving window bias the draft?  Full bin against windows of other sizes, one
setting changed at a time, on many 120 mm source bins, 360 mm of travel.

Each run's test-zone means (two zones, fixed before any run: 'A' 120-240 mm, the middle third
the earlier rows used; 'B' 100-300 mm, longer for smaller errors, after the window's removal
and the layout's seam settling have started, 90 mm before the full bin's end wall) with errors
from means of 4 ms and 8 ms blocks of rows, and the soil's state around the tool (mass per mm,
solid fraction under and in the cut layer, share moving and asleep, in 5 mm slices from the
tool's leading edge) averaged over snapshots taken every 5 ms while the tool is in zone B.
Rows are appended to docs/dem_window_bias.csv (runs) and docs/dem_window_bias_profile.csv
(slices); --analyse compares each run with the full bin of its source, pools over sources and
draws docs/dem_window_bias.svg.

usage (from a build tree's environment, see docs/dem.md):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
        chrt --idle 0 python bench/dem_window_bias.py --sources 15,16 --runs "full bin;window"
    ... python bench/dem_window_bias.py --analyse
"""
import csv
import fcntl
import math
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dem_svg  # noqa: E402
from pywear import dem  # noqa: E402
from pywear import scene as scene_module  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DOCS = os.path.join(HERE, "..", "docs")
BIN = (0.12, 0.04, 0.025)  # the 120 mm source bins of docs/dem.md's long run
DEPTH = 0.012
TRAVEL = 0.36
SPEED = 1.5
TOOL = dem.plate(0.016, 0.03, 45)
DURATION = 5e-4           # tool_pass's default outer step
SLEEP = 2 * DEPTH         # the sleep distance of the earlier window rows
ZONES = {"A": (0.12, 0.24), "B": (0.10, 0.30)}
PROBE_EVERY = 10          # outer steps between snapshots (5 ms, 7.5 mm of travel)
SLICE = 0.005             # m
U_RANGE = (-0.08, 0.12)   # slices from the leading edge (m)

RUNS = {  # label: tool_pass keyword arguments; one setting changed from "window" at a time
    "full bin": {},
    "window": dict(window=(0.04, 0.06), sleep_distance=SLEEP),
    "window, ahead 1.5x": dict(window=(0.04, 0.09), sleep_distance=SLEEP),
    "window, ahead 2x": dict(window=(0.04, 0.12), sleep_distance=SLEEP),
    "window, behind 2x": dict(window=(0.08, 0.06), sleep_distance=SLEEP),
    "window, sleep 3 x depth": dict(window=(0.04, 0.06), sleep_distance=3 * DEPTH),
    "window, hold 36 mm": dict(window=(0.04, 0.06), sleep_distance=SLEEP, hold_distance=0.036),
    "full bin, sleep 2 x depth": dict(sleep_distance=SLEEP),
}


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


class Probe:
    """Snapshots of the soil around the tool, taken after every PROBE_EVERY-th outer step of
    tool_pass (Scene.run is wrapped: tool_pass itself has no hook)."""

    def __init__(self, src):
        self.src, self.calls, self.shots = src, 0, []
        self.start = -2 * float(src.r.max())  # tool_pass's default start

    def __call__(self, scene):
        self.calls += 1
        if self.calls % PROBE_EVERY:
            return
        xt = self.start + SPEED * self.calls * DURATION
        if not ZONES["B"][0] <= xt < ZONES["B"][1]:
            return
        p = scene.particles
        x = np.asarray(p.array("position"))
        r = np.asarray(p.array("radius"))
        v = np.asarray(p.array("velocity"))
        edges = np.arange(U_RANGE[0], U_RANGE[1] + 1e-12, SLICE)
        k = np.digitize(x[:, 0] - xt, edges) - 1
        ok = (k >= 0) & (k < len(edges) - 1)
        vol = 4 / 3 * math.pi * r ** 3
        ly, h, d = self.src.size[1], self.src.bed_height, 2 * float(self.src.r.max())
        inner = np.abs(x[:, 1] - ly / 2) < ly / 2 - d  # a diameter from the side walls
        low = inner & (x[:, 2] > d) & (x[:, 2] < h - DEPTH)  # under the tool's path
        cut = inner & (x[:, 2] >= h - DEPTH) & (x[:, 2] < h - d)  # the layer it cuts
        speed = np.linalg.norm(v, axis=1)
        n = len(edges) - 1

        def per_slice(w, mask):
            return np.bincount(k[ok & mask], weights=w[ok & mask], minlength=n)

        one = np.ones(len(r))
        self.shots.append(dict(
            mass=per_slice(vol, one > 0) * self.src.particle_density / SLICE,  # kg/m
            phi_low=per_slice(vol, low) / (SLICE * (ly - 2 * d) * (h - DEPTH - d)),
            phi_cut=per_slice(vol, cut) / (SLICE * (ly - 2 * d) * (DEPTH - d)),
            count=per_slice(one, one > 0),
            moving=per_slice((speed > 5e-3).astype(float), one > 0),
            asleep=per_slice((speed == 0).astype(float), one > 0)))

    def profile(self):
        """Per slice: mean over the snapshots (moving/asleep as shares of the particles)."""
        if not self.shots:
            return []
        mean = {q: np.mean([s[q] for s in self.shots], axis=0) for q in self.shots[0]}
        count = np.maximum(mean["count"], 1e-12)
        u = np.arange(U_RANGE[0], U_RANGE[1] - 1e-12, SLICE) + SLICE / 2
        return [dict(u_mm=round(u[i] * 1e3, 2), mass_kg_per_m=mean["mass"][i],
                     phi_low=mean["phi_low"][i], phi_cut=mean["phi_cut"][i],
                     moving=mean["moving"][i] / count[i], asleep=mean["asleep"][i] / count[i],
                     snapshots=len(self.shots)) for i in range(len(u))]


PROBE = None
_run = scene_module.Scene.run


def _probed_run(self, nsteps, *a, **kw):
    taken = _run(self, nsteps, *a, **kw)
    if PROBE is not None:
        PROBE(self)
    return taken


scene_module.Scene.run = _probed_run


def zone_stats(r, zone):
    """Means of draft, CNSP and vertical force over the rows with the tool's mid-step x in
    [a, b), with errors from 4 ms and 8 ms block means (rows are correlated over a few ms)."""
    a, b = ZONES[zone]
    m = (r.x_tool >= a) & (r.x_tool < b)
    out = {}
    for q, s in (("draft", r.draft_series), ("cnsp", r.contacts_series),
                 ("vertical", r.vertical_series)):
        v = s[m]
        out[f"{q}_{zone}"] = float(v.mean())
        for ms in (4, 8):
            n = max(1, round(ms * 1e-3 / DURATION))
            bl = v[:len(v) // n * n].reshape(-1, n).mean(axis=1)
            out[f"{q}_{zone}_err{ms}"] = float(bl.std(ddof=1) / math.sqrt(len(bl)))
    # the draft's drift across the zone: the slope of a line fitted to the rows (N per
    # 100 mm); compared with its error from the block means (8 ms blocks)
    x, v = r.x_tool[m], r.draft_series[m]
    out[f"draft_{zone}_slope_per_100mm"] = float(np.polyfit(x, v, 1)[0] * 0.1)
    return out


class SourceFailed(Exception):
    pass


def source_path(seed):
    return os.path.join(tempfile.gettempdir(), f"dem_window_hist{seed}_{BIN[0]:g}.h5")


def make_source(seed):
    """The 120 mm source bin of a seed (soil_bin is deterministic: one made before is
    reused); written to a temporary name first, so a second process never reads half a file."""
    path = source_path(seed)
    failed = path + ".failed"  # soil_bin could not make this seed's bin (message inside)
    while "--wait-sources" in sys.argv and not os.path.exists(path) \
            and not os.path.exists(failed):
        time.sleep(5)  # another process of this bench is making it
    if os.path.exists(failed):
        raise SourceFailed(open(failed).read())
    if not os.path.exists(path):
        tmp = path + f".{os.getpid()}.part.h5"
        cpu = time.process_time()
        try:
            b = dem.soil_bin(BIN, seed=seed, path=tmp)
        except Exception as e:
            with open(failed, "w") as f:
                f.write(f"seed {seed}: {e}")
            raise SourceFailed(f"seed {seed}: {e}")
        os.replace(tmp, path)
        print(f"source bin seed {seed}: {b}, {time.process_time() - cpu:.0f} s CPU", flush=True)
    return path


def append(path, rows):
    """Append rows to a CSV shared by several processes (locked; header on creation)."""
    with open(path, "a+", newline="") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        f.seek(0)
        new = not f.read(1)
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        if new:
            w.writeheader()
        w.writerows(rows)
        fcntl.flock(f, fcntl.LOCK_UN)


def run(seed, label):
    global PROBE
    kw = dict(RUNS[label])
    src = dem.SoilSource(make_source(seed))
    PROBE = Probe(src)
    cpu = time.process_time()
    r = dem.tool_pass(src, TOOL, SPEED, DEPTH, TRAVEL, duration=DURATION, **kw)
    cpu = time.process_time() - cpu
    w = kw.get("window")
    row = dict(seed=seed, label=label, window="" if w is None else f"{w[0]:g}/{w[1]:g}",
               sleep_distance=kw.get("sleep_distance", 0),
               hold_distance=kw.get("hold_distance", max(0.0, w[1] - 6 * float(src.r.max()))
                                    if w else 0),
               duration_ms=DURATION * 1e3, draft_thirds=r.draft, cnsp_thirds=r.contacts,
               **zone_stats(r, "A"), **zone_stats(r, "B"),
               particle_steps=r.particle_steps, awake_steps=r.awake_steps,
               max_particles=r.max_particles, inserted=r.inserted, dropped=r.dropped,
               cpu_s=cpu, load=os.getloadavg()[0])
    print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                    for k, v in row.items()), flush=True)
    append(os.path.join(DOCS, "dem_window_bias.csv"), [row])
    prof = PROBE.profile()
    if prof:
        append(os.path.join(DOCS, "dem_window_bias_profile.csv"),
               [dict(seed=seed, label=label, **p) for p in prof])
    PROBE = None


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def pooled(diffs):
    """diffs: [(difference, combined error, reference)] of independent sources.  The mean
    difference (equal weights), its error from the stated errors, sqrt(sum var) / n, and from
    the spread of the differences, std / sqrt(n) (which does not trust the block errors)."""
    d = np.array([v[0] for v in diffs])
    e = np.array([v[1] for v in diffs])
    base = float(np.mean([v[2] for v in diffs]))
    spread = float(d.std(ddof=1) / math.sqrt(len(d))) if len(d) > 1 else float("nan")
    return float(d.mean()), float(math.sqrt(np.sum(e ** 2)) / len(d)), spread, base


def analyse():
    rows = read(os.path.join(DOCS, "dem_window_bias.csv"))
    last = {}
    for r in rows:  # a run repeated (same seed and label) counts once: the latest row
        last[(r["seed"], r["label"])] = r
    rows = list(last.values())
    full = {r["seed"]: r for r in rows if r["label"] == "full bin"}
    win = {r["seed"]: r for r in rows if r["label"] == "window"}
    print("| run | zone | sources | draft: difference (N) | % of the full bin | errors "
          "(stated; spread) | CNSP: difference | % | errors (stated; spread) | "
          "particle-steps | awake | CPU (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    summary = {}
    for ref_label, refs in (("full bin", full), ("window", win)):
        for label in RUNS:
            if label == ref_label or (ref_label == "window" and not label.startswith("window")):
                continue
            mine = [r for r in rows if r["label"] == label and r["seed"] in refs]
            if not mine:
                continue
            for zone in ("A", "B"):
                line = []
                for q in ("draft", "cnsp"):
                    k, e = f"{q}_{zone}", f"{q}_{zone}_err8"
                    d = [(float(r[k]) - float(refs[r["seed"]][k]),
                          math.hypot(float(r[e]), float(refs[r["seed"]][e])),
                          float(refs[r["seed"]][k])) for r in mine]
                    m, se, sp, base = pooled(d)
                    summary[(ref_label, label, zone, q)] = (m, se, sp, base, len(d))
                    line.append(f"{m:+.3f} | {m / base:+.1%} | {se:.3f}, {m / se:+.1f}σ; "
                                f"{sp:.3f}, {m / sp:+.1f}σ")
                ps = np.mean([float(r["particle_steps"]) / float(full[r["seed"]]["particle_steps"])
                              for r in mine if r["seed"] in full]) if any(
                    r["seed"] in full for r in mine) else float("nan")
                aw = np.mean([float(r["awake_steps"]) / float(full[r["seed"]]["particle_steps"])
                              for r in mine if r["seed"] in full]) if any(
                    r["seed"] in full for r in mine) else float("nan")
                cpu = np.mean([float(r["cpu_s"]) for r in mine])
                print(f"| {label} − {ref_label} | {zone} | {len(mine)} | {line[0]} | {line[1]} "
                      f"| {ps:.0%} | {aw:.0%} | {cpu:.0f} |")
    combined = all_sources(rows, full)
    if ("window", "draft") in combined:
        print("\n| source (seed) | zone | full bin: draft (N), CNSP | window: draft (N), CNSP | "
              "draft: difference (σ) | CNSP: difference (σ) |\n|---|---|---|---|---|---|")
        cn = {v[4]: v for v in combined[("window", "cnsp")][4]}
        for v in sorted(combined[("window", "draft")][4], key=lambda v: v[4]):
            c = cn[v[4]]
            zone = "B" if v[3] == "B" else "third (1 ms full bin)"
            print(f"| {v[4]} | {zone} | {v[2]:.2f}, {c[2]:.1f} | {v[2] + v[0]:.2f}, "
                  f"{c[2] + c[0]:.1f} | {v[0]:+.2f} ± {v[1]:.2f}, {v[0] / v[2]:+.0%} "
                  f"({v[0] / v[1]:+.1f}) | {c[0]:+.2f} ± {c[1]:.2f}, {c[0] / c[2]:+.0%} "
                  f"({c[0] / c[1]:+.1f}) |")
        d = np.array([v[0] for v in combined[("window", "draft")][4]])
        print(f"spread of the per-source draft differences: std {d.std(ddof=1):.3f} N, "
              f"mean {d.mean():+.3f} ± {d.std(ddof=1) / math.sqrt(len(d)):.3f} (spread / √n)")
    print("\nper source (zone B, 8 ms block errors):")
    for seed in sorted({r["seed"] for r in rows}, key=int):
        for r in rows:
            if r["seed"] == seed:
                print(f"  seed {seed} {r['label']}: draft {float(r['draft_B']):.3f} ± "
                      f"{float(r['draft_B_err8']):.3f} (4 ms: {float(r['draft_B_err4']):.3f}), "
                      f"slope {float(r['draft_B_slope_per_100mm']):+.3f} N/100 mm, CNSP "
                      f"{float(r['cnsp_B']):.2f} ± {float(r['cnsp_B_err8']):.2f}, dropped "
                      f"{r['dropped']} of {r['inserted']}, CPU {float(r['cpu_s']):.0f} s, "
                      f"load {float(r['load']):.1f}")
    profile_panels = profiles(full)
    # the plot: per source, the window's draft against the full bin's; each setting against
    # the window on the same sources (paired); the soil's motion and packing around the tool
    series = []
    for kind, name in (("B", "zone B, full bin here"), ("3", "middle third, committed full bin")):
        pts = [(v[4], v[0], v[1]) for v in combined.get(("window", "draft"), (0,) * 5)[4]
               if v[3] == kind]
        if pts:
            series.append((name, pts))
    if ("window", "draft") in combined:
        m, e = combined[("window", "draft")][:2]
        series.append(("pooled (at x = 10)", [(10, m, e)]))
    panels = [dict(series=series, title="draft: window − full bin, per source (N)",
                   xlabel="source seed (10: pooled, inverse-variance weights)",
                   ylabel="draft difference (N)")]
    series = []
    for k, label in enumerate(lb for lb in RUNS if lb.startswith("window, ")):
        pts = [(zi + 0.1 * k, 100 * v[0] / v[3], 100 * v[1] / v[3])
               for zi, zone in enumerate(("A", "B"))
               for v in [summary.get(("window", label, zone, "draft"))] if v]
        if pts:
            n = summary.get(("window", label, "B", "draft"), (0,) * 5)[4]
            series.append((label.replace("window, ", "") + f" ({n} sources)", pts))
    panels.append(dict(series=series, title="draft: setting − window, same sources (%)",
                       xlabel="zone: 0 = A (120-240 mm), 1 = B (100-300 mm)",
                       ylabel="% of the window's draft (± stated error)"))
    dem_svg.write(os.path.join(DOCS, "dem_window_bias.svg"), panels + profile_panels)
    print("wrote docs/dem_window_bias.svg")


def all_sources(rows, full):
    """Every source at once: the sources with a full bin here in zone B (8 ms block errors),
    and seeds 11, 13 and 14, whose full bins (1 ms steps, no sleeping) are the rows of
    docs/dem_window_histories.csv, on its middle third (117-237 mm) with its 4 ms block errors
    (this bench's runs reproduce that file's window rows bit for bit).  Weighted by the
    inverse variances."""
    path = os.path.join(DOCS, "dem_window_histories.csv")
    old = {r["seed"]: r for r in read(path) if r["label"] == "full bin"
           and r["travel_mm"] == "360" and r["seed"] not in full} if os.path.exists(path) else {}
    for r in read(path) if os.path.exists(path) else []:
        if r["label"] == "full bin" and r["travel_mm"] == "360" and r["seed"] in full:
            f = full[r["seed"]]  # the same full bin with 0.5 ms outer steps
            print(f"seed {r['seed']} full bin, middle third: 1 ms steps "
                  f"{float(r['draft_N']):.3f} ± {float(r['draft_err_blocks_N']):.3f} N, CNSP "
                  f"{float(r['contacts']):.2f}; 0.5 ms {float(f['draft_thirds']):.3f} ± "
                  f"{float(f['draft_A_err4']):.3f} N, CNSP {float(f['cnsp_thirds']):.2f}")
    out = {}
    print("\n| run − full bin, all sources | sources (zone B + middle third) | draft: weighted "
          "difference (N) | % | σ | CNSP: difference | % | σ |\n|---|---|---|---|---|---|---|---|")
    for label in RUNS:
        if label == "full bin":
            continue
        line, n = [], ""
        for q, oq, oe in (("draft", "draft_N", "draft_err_blocks_N"),
                          ("cnsp", "contacts", "contacts_err_blocks")):
            d = []
            for r in rows:
                if r["label"] != label:
                    continue
                if r["seed"] in full:
                    f = full[r["seed"]]
                    d.append((float(r[f"{q}_B"]) - float(f[f"{q}_B"]),
                              math.hypot(float(r[f"{q}_B_err8"]), float(f[f"{q}_B_err8"])),
                              float(f[f"{q}_B"]), "B", int(r["seed"])))
                elif r["seed"] in old:
                    f = old[r["seed"]]
                    d.append((float(r[f"{q}_thirds"]) - float(f[oq]),
                              math.hypot(float(r[f"{q}_A_err4"]), float(f[oe])), float(f[oq]), "3",
                              int(r["seed"])))
            if not d:
                break
            w = np.array([1 / v[1] ** 2 for v in d])
            m = float(np.sum(w * [v[0] for v in d]) / w.sum())
            e = float(1 / math.sqrt(w.sum()))
            base = float(np.mean([v[2] for v in d]))
            out[(label, q)] = (m, e, base, len(d), d)
            n = f"{sum(v[3] == 'B' for v in d)} + {sum(v[3] == '3' for v in d)}"
            line.append(f"{m:+.3f} ± {e:.3f} | {m / base:+.1%} | {m / e:+.1f}")
        if len(line) == 2:
            print(f"| {label} | {n} | {line[0]} | {line[1]} |")
    return out


def profiles(full):
    """Each run's slices minus the full bin's of the same source, averaged over the sources
    (error: spread / sqrt(n)); printed, and panels for the plot."""
    path = os.path.join(DOCS, "dem_window_bias_profile.csv")
    if not os.path.exists(path):
        return []
    rows = read(path)
    by = {}
    for r in rows:
        by.setdefault((r["seed"], r["label"]), {})[float(r["u_mm"])] = r
    panels = []
    for q, title in (("mass_kg_per_m", "soil mass per length (kg/m)"),
                     ("phi_cut", "solid fraction, cut layer"),
                     ("phi_low", "solid fraction, under the cut"),
                     ("moving", "share moving > 5 mm/s")):
        series = []
        print(f"\n{title}: full bin; run − full bin (mean over sources ± spread/√n), by slice")
        for label in ["full bin"] + [lb for lb in RUNS if lb != "full bin"]:
            seeds = [s for (s, lb) in by if lb == label and (s, "full bin") in by]
            if not seeds:
                continue
            us = sorted(by[(seeds[0], label)])
            pts, txt = [], []
            for u in us:
                if label == "full bin":
                    v = np.array([float(by[(s, label)][u][q]) for s in seeds])
                else:
                    v = np.array([float(by[(s, label)][u][q]) - float(by[(s, "full bin")][u][q])
                                  for s in seeds])
                e = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else 0.0
                pts.append((u, float(v.mean()), e))
                if -40 <= u <= 70:
                    txt.append(f"{u:+.1f}: {v.mean():+.4f}±{e:.4f}")
            print(f"  {label} ({len(seeds)} sources): " + ", ".join(txt))
            if q == "moving" and label in ("full bin", "window", "window, ahead 2x"):
                seeds_pts = [(u, float(np.mean([float(by[(s, label)][u][q]) for s in seeds])), 0)
                             for u in us]
                series.append((label, seeds_pts))
            elif q != "moving" and label in ("window", "window, ahead 2x"):
                # where both hold soil: the window's ends at 60 mm ahead, 40 mm behind
                series.append((label + " − full bin", [p for p in pts if -40 < p[0] < 60]))
        if q in ("phi_cut", "moving"):
            panels.append(dict(series=series, title=title + (" (difference)" if q != "moving"
                                                             else "") + ", sources with a full bin",
                               xlabel="x − leading edge (mm)", ylabel=title))
    return panels


if __name__ == "__main__":
    if "--analyse" in sys.argv:
        analyse()
        sys.exit(0)
    labels = arg("--runs", "full bin;window").split(";")
    for label in labels:
        if label not in RUNS:
            sys.exit(f"--runs: {label!r} is not one of {list(RUNS)}")
    for seed in [int(s) for s in arg("--sources", "15").split(",")]:
        try:
            for label in labels:
                run(seed, label)
        except SourceFailed as e:  # e.g. seed 17: the random insertion jammed
            print("skipped, no source bin:", e, flush=True)
