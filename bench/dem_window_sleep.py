#!/usr/bin/env python3
"""Why sleeping at 2 x depth lowered CNSP at 120 mm of travel (docs/dem.md, moving window).

Same scene as bench/dem_window.py --histories (seed 13's 60 mm source, 16 x 30 mm plate at
45 deg, 12 mm deep, 1.5 m/s, 120 mm of travel, 1 ms outer steps, springs carried).

--replicas K: each run of --runs (default: full bin; full bin, sleep 2 x depth; window + hold)
    K times with the tool's start shifted by 0.1 mm each time (the same experiment, a
    different realisation: DEM trajectories diverge).  The spread of the K test-zone means is
    the run-to-run noise, to set beside the one-run block error the study quotes.
--diagnose: the full bin and sleep 2 x depth once each, looking after every outer step at
    the particles (a sleeper's velocity is exactly 0: it is frozen for the step):
    the share of particles moving faster than sleep_speed (5 mm/s) by distance ahead of the
    tool's swept box in the full bin (how far the tool's disturbance reaches), the sleepers
    touched by a particle faster than 5 mm/s (they wake at the next outer step) and by one
    faster than 50 mm/s (a hard hit on a rigid sleeper) by distance, and the tool contacts
    by where they are on the plate (front face lower / upper half, the outer 3 mm at either
    side, the leading edge, the back face).
--layout: the full bin laid out with the tool held 200 mm before the soil, 20 outer steps:
    the median speed and the share faster than 5 mm/s per 10 mm of x after 1, 5, 10 and 20
    steps, and where the source's seams fall (a laid-out bin is not at rest at its seams).
--relax T (with --replicas, full-bin runs without sleeping: its parameters cannot change
    after setup): the laid-out soil settles for T s before the tool enters (a test of what
    the layout's unsettled seams do to the comparison).  --first k: start at replica k.
Options: --duration (s), --wake-speed (m/s), --sleep (sleep_distance in depths), --source.
Rows appended to docs/dem_window_sleep.csv; --summary prints the table of replica means and
draws docs/dem_window_sleep.svg (draft and CNSP against the outer step) from it.

usage: PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
    nice -n 10 python bench/dem_window_sleep.py --replicas 4
"""
import csv
import math
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dem_svg  # noqa: E402
import dem_window as dw  # noqa: E402  (the study's scene, runs and block errors)
from pywear import dem  # noqa: E402
from pywear import scene as scene_mod  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "docs", "dem_window_sleep.csv")
WIDTH, LENGTH, RAKE = 0.016, 0.03, 45.0  # dw.TOOL's plate
SLEEP_SPEED = 5e-3  # the dem effect's default sleep_speed (m/s)


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def source(spec):
    seed, lx = int(spec.rstrip("L")), dw.BIN[0] * (2 if spec.endswith("L") else 1)
    path = os.path.join(tempfile.gettempdir(), f"dem_window_hist{seed}_{lx:g}.h5")
    if not os.path.exists(path):  # soil_bin is deterministic: a bin made before is reused
        dem.soil_bin((lx, dw.BIN[1], dw.BIN[2]), seed=seed, path=path)
    return seed, lx, path


def block_err(v, duration=1e-3):
    """Standard error from means of 4 ms blocks of rows (as bench/dem_window.py; the rows of
    docs/dem_window_sleep.csv with 0.5 ms steps were made with 4-row, 2 ms blocks)."""
    b = max(1, round(4e-3 / duration))
    v = v[:len(v) // b * b].reshape(-1, b).mean(axis=1)
    return float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else float("nan")


class Watch:
    """Called after every outer step of a tool_pass (Scene.run wrapped): what the docstring
    at the top lists, accumulated over the test zone's steps."""

    def __init__(self, src, depth, speed, duration, zones_x):
        self.src, self.depth, self.speed, self.duration = src, depth, speed, duration
        self.zx = zones_x  # (test start, test end) on the leading edge's x
        self.x0 = -2 * float(src.r.max())  # tool_pass's default start
        self.rmax = float(src.r.max())
        self.bins = np.arange(0.0, 0.0605, 0.003)  # distance ahead of the swept box (m)
        nb = len(self.bins) - 1
        self.moving = np.zeros(nb)
        self.count = np.zeros(nb)
        self.asleep = np.zeros(nb)
        self.touched = np.zeros(nb)  # sleepers touched by a particle faster than 5 mm/s
        self.hit = np.zeros(nb)  # ... by one faster than 50 mm/s
        self.where = {}
        self.rows = 0
        self.steps = 0

    def __call__(self, scene):
        self.steps += 1
        xt = self.x0 + self.speed * self.steps * self.duration  # leading edge now
        xmid = xt - 0.5 * self.speed * self.duration
        if not self.zx[0] <= xmid < self.zx[1]:
            return
        self.rows += 1
        p = scene.particles
        x = np.array(p.array("position"))
        v = np.array(p.array("velocity"))
        r = np.array(p.array("radius"))
        speed = np.linalg.norm(v, axis=1)
        asleep = np.all(v == 0.0, axis=1)
        # the box the tool sweeps over the coming step (as sleep.c): plate at xt .. xt + v dt
        ly, bed = self.src.size[1], self.src.bed_height
        a = math.radians(RAKE)
        lo = np.array([xt - LENGTH * math.cos(a), ly / 2 - WIDTH / 2, bed - self.depth])
        hi = np.array([xt + self.speed * self.duration, ly / 2 + WIDTH / 2,
                       bed - self.depth + LENGTH * math.sin(a)])
        d = np.linalg.norm(np.maximum(0, np.maximum(lo - x, x - hi)), axis=1)
        ahead = x[:, 0] > hi[0]
        k = np.digitize(d, self.bins) - 1
        ok = ahead & (k >= 0) & (k < len(self.count))
        np.add.at(self.count, k[ok], 1)
        np.add.at(self.moving, k[ok & (speed > SLEEP_SPEED)], 1)
        np.add.at(self.asleep, k[ok & asleep], 1)
        # sleepers touched by awake particles (neighbours by x cells of 2 rmax)
        for limit, acc in ((SLEEP_SPEED, self.touched), (0.05, self.hit)):
            fast = np.flatnonzero(~asleep & (speed > limit))
            slp = np.flatnonzero(asleep & ok)
            if not len(fast) or not len(slp):
                continue
            cell = 2 * self.rmax
            cf = np.floor(x[fast, 0] / cell).astype(int)
            cs = np.floor(x[slp, 0] / cell).astype(int)
            mark = np.zeros(len(slp), dtype=bool)
            for c in np.unique(cs):
                si = slp[cs == c]
                fi = fast[np.abs(cf - c) <= 1]
                if not len(fi):
                    continue
                dd = np.linalg.norm(x[si][:, None, :] - x[fi][None, :, :], axis=2)
                mark[np.flatnonzero(cs == c)] = np.any(dd < r[si][:, None] + r[fi][None, :],
                                                       axis=1)
            np.add.at(acc, k[slp[mark]], 1)
        # tool contacts by place on the plate: n faces the soil ahead, u runs up the plate
        p0 = np.array([xt, ly / 2, bed - self.depth])
        n = np.array([math.sin(a), 0, math.cos(a)])
        u = np.array([-math.cos(a), 0, math.sin(a)])
        q = x - p0
        h, s, yy = q @ n, q @ u, np.abs(q[:, 1])
        on_face = (s >= 0) & (s <= LENGTH) & (yy <= WIDTH / 2)
        # distance to the plate (a rectangle): clamp the in-plane coordinates
        sc, yc = np.clip(s, 0, LENGTH), np.minimum(yy, WIDTH / 2)
        dist = np.sqrt(h ** 2 + (s - sc) ** 2 + (yy - yc) ** 2)
        touch = dist < r
        cls = np.where(~on_face & (s < 0), "leading edge",
              np.where(~on_face & (s > LENGTH), "top edge",
              np.where(~on_face | (yy > WIDTH / 2 - 0.003), "outer 3 mm / sides",
              np.where(h < 0, "back face",
              np.where(s < LENGTH / 2, "front, lower half", "front, upper half")))))
        for c in np.unique(cls[touch]):
            self.where[c] = self.where.get(c, 0) + int(np.sum(touch & (cls == c)))
        self.where["all (positions)"] = self.where.get("all (positions)", 0) + int(np.sum(touch))
        self.where["contacts_end (series)"] = (self.where.get("contacts_end (series)", 0)
                                               + float(scene.series("dem")["contacts_end"][-1]))


def watched_pass(src, watch, travel=None, **kw):
    """dw.run's tool_pass on src (a SoilSource or a bin path) with watch called after every
    outer step (Scene.run wrapped)."""
    src = src if isinstance(src, dem.SoilSource) else dem.SoilSource(src)
    orig = scene_mod.Scene.run

    def run(self, nsteps, *a, **k):
        taken = orig(self, nsteps, *a, **k)
        watch(self)
        return taken

    scene_mod.Scene.run = run
    try:
        return dem.tool_pass(src, dw.TOOL, 1.5, dw.DEPTH,
                             travel or dw.TRAVEL, duration=dw.DURATION, **kw)
    finally:
        scene_mod.Scene.run = orig


def one(label, start, seed, lx, path, relax=0.0, **kw):
    """One tool_pass, its row.  relax > 0 (s, full bin only): the tool starts relax x speed
    further back (out of the soil) and the pass runs that much longer, with sleeping off
    until then, so the laid-out soil settles awake before the tool comes; the zones stay
    where they were (the same soil is measured)."""
    cpu = time.process_time()
    src = dem.SoilSource(path, histories=kw.pop("histories", True))
    speed, travel = 1.5, dw.TRAVEL
    zones = dem.Zones(start + travel / 3, start + 2 * travel / 3)
    if relax > 0:
        sleep = {k: kw[k] for k in ("sleep_distance", "hold_distance") if k in kw}
        steps = [0]

        def hook(scene):  # sleeping off from the first step's end until the tool is back
            steps[0] += 1
            if steps[0] == 1 and sleep:
                scene.effect("dem").set(**{k: 0.0 for k in sleep})
            elif steps[0] == round(relax / dw.DURATION) and sleep:
                scene.effect("dem").set(**sleep)
        r = watched_pass(src, hook, travel=travel + relax * speed, start=start - relax * speed,
                         zones=zones, **kw)
    else:
        r = dem.tool_pass(src, dw.TOOL, speed, dw.DEPTH, travel, start=start, zones=zones,
                          duration=dw.DURATION, **kw)
    row = dict(seed=seed, source_mm=round(lx * 1e3), travel_mm=round(dw.TRAVEL * 1e3),
               label=label + (f", relaxed {relax * 1e3:g} ms" if relax else ""),
               start_mm=round(start * 1e3, 3), duration_ms=dw.DURATION * 1e3,
               draft_N=r.draft,
               draft_err_blocks_N=block_err(r.draft_series[r.zone == 1], dw.DURATION),
               contacts=r.contacts,
               contacts_err_blocks=block_err(r.contacts_series[r.zone == 1], dw.DURATION),
               awake_share=r.awake_steps / r.particle_steps, dropped=r.dropped,
               cpu_s=time.process_time() - cpu, load=os.getloadavg()[0])
    print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                    for k, v in row.items()), flush=True)
    return row


def replicas(K):
    seed, lx, path = source(arg("--source", "13"))
    labels = arg("--runs", "full bin;full bin, sleep 2 x depth;window + hold").split(";")
    rmax = 0.0015 * 1.05
    rows = []
    first = int(arg("--first", 0))  # to add replicas to those of an earlier call
    for k in range(first, first + K):
        start = -2 * rmax - 1e-4 * k  # the default start, then 0.1 mm further back each time
        for label in labels:
            kw = dict(dw.RUNS[label])
            if "--wake-speed" in sys.argv:
                kw["wake_speed"] = float(arg("--wake-speed", 0))
            rows.append(one(label, start, seed, lx, path, float(arg("--relax", 0)), **kw))
            new = not os.path.exists(OUT)
            with open(OUT, "a", newline="") as f:  # each row as it comes (runs are long)
                w = csv.DictWriter(f, fieldnames=list(rows[0]))
                if new:
                    w.writeheader()
                w.writerow(rows[-1])
    summary(OUT)
    plot(OUT)


def summary(path):
    """Per run label (and outer step): mean of the replicas' test-zone means, their spread
    (sample std), the standard error of the mean (std / sqrt K) and the typical one-run block
    error; then each label against the full bin in combined errors of the means."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    groups = {}
    for r in rows:
        groups.setdefault((r["seed"], r["source_mm"], r["duration_ms"], r["label"]), []).append(r)
    stats = {}
    print("| source | outer step (ms) | run | K | draft (N): mean ± s.e. (spread; one-run error) "
          "| CNSP: mean ± s.e. (spread; one-run error) |\n|---|---|---|---|---|---|")
    for key, g in groups.items():
        out = []
        for q, e in (("draft_N", "draft_err_blocks_N"), ("contacts", "contacts_err_blocks")):
            v = np.array([float(r[q]) for r in g])
            one_err = float(np.median([float(r[e]) for r in g]))
            sd = float(v.std(ddof=1)) if len(v) > 1 else float("nan")
            out.append((float(v.mean()), sd / math.sqrt(len(v)), sd, one_err))
        stats[key] = out
        print(f"| seed {key[0]}, {key[1]} mm | {key[2]} | {key[3]} | {len(g)} | "
              + " | ".join(f"{m:.2f} ± {se:.2f} ({sd:.2f}; {oe:.2f})" for m, se, sd, oe in out)
              + " |")
    # without sleeping the outer step only sets how often the series is written: a full bin
    # at any step is the reference of its source
    refs = {k[:2]: v for k, v in stats.items() if k[3] == "full bin"}
    for key, st in stats.items():
        ref = refs.get(key[:2])
        if ref is None or key[3] == "full bin":
            continue
        for name, a, b in (("draft", st[0], ref[0]), ("CNSP", st[1], ref[1])):
            se = math.hypot(a[1], b[1])
            print(f"  {key[3]} ({key[2]} ms): {name} {a[0]:.2f} vs {b[0]:.2f}: "
                  f"{(a[0] - b[0]) / b[0]:+.0%}, {(a[0] - b[0]) / se:+.1f} combined errors of "
                  f"the means")


def plot(path):
    """docs/dem_window_sleep.svg: draft and CNSP (replica means ± their standard errors)
    against the outer step, per run and source; the full bin (no sleeping: the step does not
    matter) drawn at both steps."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    groups = {}
    for r in rows:
        groups.setdefault((r["source_mm"], r["label"]), {}).setdefault(
            float(r["duration_ms"]), []).append(r)
    steps = sorted({float(r["duration_ms"]) for r in rows})
    panels = []
    for q, title in (("draft_N", "test-zone draft (N)"), ("contacts", "test-zone CNSP")):
        series = []
        for (src, label), by in groups.items():
            if "relaxed" in label:
                continue
            pts = []
            for d in steps if label == "full bin" else sorted(by):
                g = by.get(d) or next(iter(by.values()))
                v = np.array([float(r[q]) for r in g])
                err = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else 0.0
                pts.append((d, float(v.mean()), err))
            series.append((f"{label}, {src} mm source", pts))
        panels.append(dict(series=series, title=title + ", seed 13, 120 mm travel",
                           xlabel="outer step (ms)", ylabel=title))
    out = os.path.join(os.path.dirname(path), "dem_window_sleep.svg")
    dem_svg.write(out, panels)
    print("wrote", out)


def diagnose():
    seed, lx, path = source(arg("--source", "13"))
    src = dem.SoilSource(path)
    travel = dw.TRAVEL
    start = -2 * float(src.r.max())
    zx = (start + travel / 3, start + 2 * travel / 3)
    f = float(arg("--sleep", 2))
    out = {}
    for label, kw in (("full bin", {}), (f"full bin, sleep {f:g} x depth",
                                         dict(sleep_distance=f * dw.DEPTH))):
        w = Watch(src, dw.DEPTH, 1.5, dw.DURATION, zx)
        cpu = time.process_time()
        r = watched_pass(path, w, **kw)
        print(f"{label}: {r}, {time.process_time() - cpu:.0f} s CPU", flush=True)
        out[label] = (w, r)
    print("\ndistance ahead of the swept box (mm) | " + " | ".join(
        f"{lab}: moving > 5 mm/s, asleep, sleepers touched > 5 mm/s, > 50 mm/s (per step)"
        for lab in out))
    for b in range(len(w.count)):
        cells = []
        for lab, (w, _) in out.items():
            n = max(w.count[b], 1)
            cells.append(f"{w.moving[b] / n:.0%}, {w.asleep[b] / n:.0%}, "
                         f"{w.touched[b] / w.rows:.1f}, {w.hit[b] / w.rows:.2f}")
        print(f"{w.bins[b] * 1e3:.0f}-{w.bins[b + 1] * 1e3:.0f} | " + " | ".join(cells))
    print("\ntool contacts per test-zone step, by place on the plate:")
    keys = sorted({k for w, _ in out.values() for k in w.where})
    for k in keys:
        print(f"  {k}: " + ", ".join(f"{lab} {w.where.get(k, 0) / w.rows:.2f}"
                                     for lab, (w, _) in out.items()))


def layout(steps=20):
    seed, lx, path = source(arg("--source", "13"))
    src = dem.SoilSource(path)
    rmax = float(src.r.max())
    seams = [rmax + k * (src.b - src.a) for k in range(1, 4)]
    print(f"seed {seed}, {lx * 1e3:g} mm source: interior {(src.b - src.a) * 1e3:.1f} mm, "
          f"seams of the layout at x = " + ", ".join(f"{v * 1e3:.0f}" for v in seams) + " mm")
    edges = np.arange(0, 0.155, 0.01)
    done = [0]
    kw = dict(sleep_distance=float(arg("--sleep", 2)) * dw.DEPTH) if "--sleep" in sys.argv \
        else {}

    def look(scene):
        done[0] += 1
        if done[0] in (1, 5, 10, steps):
            v = np.linalg.norm(np.array(scene.particles.array("velocity")), axis=1)
            x = np.array(scene.particles.array("position"))[:, 0]
            cells = []
            for a, b in zip(edges[:-1], edges[1:]):
                q = v[(x >= a) & (x < b)]
                if len(q):
                    cells.append(f"{np.median(q) * 1e3:.1f} ({np.mean(q > SLEEP_SPEED):.0%}"
                                 + (f", {np.mean(q == 0):.0%} asleep)" if kw else ")"))
            print(f"after {done[0]} ms, x from 0 by 10 mm: median speed mm/s (share > 5 mm/s): "
                  + " ".join(cells), flush=True)
        if done[0] >= steps:
            raise StopIteration  # the rest of the pass is not needed

    try:  # travel 0.3 m from 200 mm before the soil: a 130 mm bin; stopped after `steps`
        watched_pass(src, look, start=-0.2, zones=dem.Zones(0, 0.01), travel=0.3, **kw)
    except StopIteration:
        pass
    print(f"spheres left out at the seams: {src.dropped}")


if __name__ == "__main__":
    if "--duration" in sys.argv:
        dw.DURATION = float(arg("--duration", dw.DURATION))
    if "--replicas" in sys.argv:
        replicas(int(arg("--replicas", 4)))
    elif "--layout" in sys.argv:
        layout()
    elif "--summary" in sys.argv:
        summary(OUT)
        plot(OUT)
    else:
        diagnose()
