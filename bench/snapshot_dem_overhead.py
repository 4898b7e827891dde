"""Overhead of the snapshot effect on a real DEM run: 4096 soil grains (seed 001 soil,
R = 1.5 mm) in a box with a plate tool moving through them at 1 m/s, 20 outer steps of 1 ms,
run with and without a snapshot at every outer step (the heaviest use); the same scene, the same
run, so the ratio is the overhead.  Medians of REPEAT runs of each, alternated.

    PYTHONPATH=build WEAR_DATA_PATH=data \
    WEAR_PLUGIN_PATH=build/plugins/snapshot:build/plugins/dem python bench/snapshot_dem_overhead.py
"""

import pathlib
import statistics
import tempfile
import time

import numpy as np

import pywear

REPEAT = 3
STEPS = 20
SIDE = 16          # grains per box edge: 16^3 = 4096


def run(prefix):
    s = pywear.Scene()
    g = np.arange(SIDE) * 3.2e-3 + 1.6e-3
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    s.particles.add(pos, np.full(len(pos), 1.5e-3), material=0, density=2650.0)
    L = SIDE * 3.2e-3
    plate = np.array([[-2e-3, 0, 0], [-2e-3, L, 0], [-2e-3, L, L / 2], [-2e-3, 0, L / 2]])
    s.add_surface("tool", plate, np.array([[0, 1, 2], [0, 2, 3]])).set_motion(velocity=(1, 0, 0))
    s.add_effect("dem", duration=1e-3, materials="seed001_soil", wall_material="65Mn",
                 walls=f"0,0,0, 0,0,1; 0,0,0, 0,1,0; 0,{L},0, 0,-1,0; {L},0,0, -1,0,0",
                 accumulate=True)
    if prefix is not None:
        s.add_effect("snap", "snapshot", output=str(prefix), every=1)
    s.setup()
    t0 = time.perf_counter()
    s.run(STEPS)
    wall = time.perf_counter() - t0
    s.close()
    return wall


def main():
    plain, snap = [], []
    with tempfile.TemporaryDirectory() as d:
        for k in range(REPEAT):
            plain.append(run(None))
            snap.append(run(pathlib.Path(d) / f"r{k}"))
        files = list(pathlib.Path(d).glob("r0_*.h5"))   # the initial state and one per step
        size = sum(p.stat().st_size for p in files) / len(files)
    a, b = statistics.median(plain), statistics.median(snap)
    print("particles,outer_steps,dem_s,dem_with_snapshots_s,overhead,ms_per_snapshot,"
          "MB_per_snapshot")
    print(f"{SIDE ** 3},{STEPS},{a:.3f},{b:.3f},{b / a - 1:.3%},{1e3 * (b - a) / STEPS:.1f},"
          f"{size / 1e6:.3f}")


if __name__ == "__main__":
    main()
