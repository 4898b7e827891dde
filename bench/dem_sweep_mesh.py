#!/usr/bin/env python3
"""The conventional sweep's surface (data/tools/sweep_cs.toml) for bench/dem_sweep_speeds.py.

The DEM needs only the sweep's boundary triangles, which the CGAL geometry plugin makes
(``pywear.geometry.build("sweep", tetrahedralise=False)``: the same surface that
``pywear.geometry.sweep(ribbed=False)`` tetrahedralises).  A DEM build needs no CGAL, so this
script is run once with a build that has the geometry plugin and writes the triangles to
out/dem_sweep/sweep_cs.npz (nodes m, tris, regions, region names), which the bench reads.

It also checks the frame tool_pass expects (leading edge at x = 0 and the tool behind it,
bottom at z = 0, centred on y = 0) and prints the planform's closed forms against the mesh.

usage (a build with -Dgeometry=enabled, e.g. the main checkout's):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/geometry \
        python3 bench/dem_sweep_mesh.py [out.npz]
"""
import math
import os
import sys

import numpy as np
from pywear import geometry

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "out", "dem_sweep",
                                                         "sweep_cs.npz")


def main():
    params = geometry.tool_params("sweep_cs")
    shape = params.pop("shape")
    t = geometry.build(shape, tetrahedralise=False, **params)
    nodes, tris, regions = t.surface
    lo, hi = nodes.min(axis=0), nodes.max(axis=0)
    span, chord, thick = params["span"], params["chord"], params["sweep_thickness"]
    length = span / 2 / math.tan(math.radians(params["wing_angle"])) + chord  # nose to tips' back
    # tool_pass's frame: nose (leading edge) at x = 0, everything behind it; bottom at z = 0
    checks = [("x max (leading edge)", hi[0], 0.0), ("x min", lo[0], -length),
              ("y min", lo[1], -span / 2), ("y max", hi[1], span / 2),
              ("z min (bottom)", lo[2], 0.0), ("z max (top)", hi[2], thick)]
    for name, got, want in checks:
        ok = abs(got - want) < 1e-9
        print(f"{name:22s} {got: .6f} m (expected {want: .6f}) {'ok' if ok else 'WRONG'}")
        if not ok:
            sys.exit(f"dem_sweep_mesh: {name} = {got} m, expected {want} m")
    # the flat plate has no part above z = thickness: at 60 mm depth no shank reaches the surface
    names = ["wing", "edge", "shank"]
    os.makedirs(os.path.dirname(os.path.abspath(OUT)), exist_ok=True)
    np.savez(OUT, nodes=nodes, tris=tris, regions=regions, region_names=np.array(names),
             span=span, chord=chord, thickness=thick, length=length,
             volume=t.info["volume_surface"])
    area = {n: t.info[f"area_{n}"] for n in names}
    print(f"{len(tris)} triangles, {len(nodes)} nodes, volume {t.info['volume_surface']:.6e} m^3 "
          f"(closed form {t.info['volume_exact']:.6e}); areas (m^2): "
          + ", ".join(f"{k} {v:.5f}" for k, v in area.items()) + f"; written {OUT}")


if __name__ == "__main__":
    main()
