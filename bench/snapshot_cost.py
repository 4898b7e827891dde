"""Cost of the snapshot effect: wall time and bytes of one snapshot against the particle
count, with the core's own writer (Scene.save of the same particles) timed in the same run as
the peer; and the cost of the XDMF index rewrite as the series grows.

    PYTHONPATH=build WEAR_DATA_PATH=data \
    WEAR_PLUGIN_PATH=build/plugins/snapshot:build/plugins/probe python bench/snapshot_cost.py

Prints two CSV tables (medians of REPEAT runs) and writes docs/snapshot_cost.csv.  Needs no
physics plugin: the snapshot effect counts outer steps (every = 1), so each step is one
snapshot and nothing else."""

import csv
import os
import pathlib
import statistics
import sys
import tempfile
import time

import numpy as np

import pywear

REPEAT = 7
COUNTS = (1_000, 10_000, 100_000, 300_000)
SERIES = (1, 100, 1000)       # snapshots already listed when the timed one is written


def _scene(n, prefix):
    s = pywear.Scene()
    rng = np.random.default_rng(1)
    s.particles.add(rng.random((n, 3)), np.full(n, 1e-3), material=0, density=2650.0)
    for name in ("velocity", "omega", "force"):
        s.particles.array(name)[:] = rng.random((n, 3))
    s.add_effect("snap", "snapshot", output=str(prefix), every=1, initial=False)
    s.setup()
    return s


def _median_time(fn):
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def per_particle_count(tmp):
    rows = []
    for n in COUNTS:
        s = _scene(n, tmp / f"p{n}")
        snap = _median_time(s.step)
        save = _median_time(lambda: s.save(tmp / f"save{n}.h5"))
        size = os.path.getsize(tmp / f"p{n}_000000.h5")
        rows.append({"particles": n, "snapshot_ms": 1e3 * snap, "save_ms": 1e3 * save,
                     "ratio_snapshot_over_save": snap / save, "snapshot_MB": size / 1e6,
                     "bytes_per_particle": size / n})
        s.close()
    return rows


def per_series_length(tmp):
    rows = []
    for k in SERIES:
        s = _scene(100, tmp / f"k{k}")
        s.run(k)          # k snapshots listed already
        t = _median_time(s.step)
        rows.append({"snapshots_listed": k, "snapshot_ms": 1e3 * t,
                     "index_kB": os.path.getsize(tmp / f"k{k}.xdmf") / 1e3})
        s.close()
    return rows


def _print(rows):
    w = csv.DictWriter(sys.stdout, fieldnames=list(rows[0]))
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})


def main():
    with tempfile.TemporaryDirectory() as d:
        tmp = pathlib.Path(d)
        a = per_particle_count(tmp)
        b = per_series_length(tmp)
    _print(a)
    print()
    _print(b)
    out = pathlib.Path(__file__).resolve().parents[1] / "docs" / "snapshot_cost.csv"
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(a[0]))
        w.writeheader()
        for r in a:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})


if __name__ == "__main__":
    main()
