#!/usr/bin/env python3
"""The real chisel point (seed 000, pywear.geometry.build("chisel")) as the elastic bench's mesh
file: writes the tets and the boundary regions (tip, body, mount) to a .vtu through meshio, and
prints, one per line as KEY=VALUE for bench/elastic_chisel.sh:
  fixed     the region held (the bolt-hole walls, whatever tag it got in the file)
  traction  the tip region's traction, from the total force asked for over the tip's area
  probe     a node of this mesh on the top face between the front hole and the tip, given
            exactly, so every refinement by tet splitting keeps it as its nearest node
  zones     the carbide box x >= length - tip_length with seed 000's carbide (E 600 GPa,
            nu 0.22, yield 3 GPa): the same centroid rule as the geometry's field `carbide`
and on stderr the mesh's size and the check that the box marks exactly the tets of `carbide`.

usage: elastic_chisel_mesh.py OUT.vtu [TARGET_EDGE_m] [FX,FY,FZ_N]
"""
import sys

import meshio
import numpy as np

from pywear import geometry

LENGTH, TIP_LENGTH, THICKNESS = 0.25, 0.025, 0.012  # the geometry's chisel defaults (m)
PROBE = (0.17, 0.0, THICKNESS)  # top face, 50 mm ahead of the front hole (x = 0.12 m)
CARBIDE = "E=600e9, nu=0.22, yield=3e9"  # sintered carbide, as the elastic tests' tip


def tri_area(x, tris):
    a, b, c = x[tris[:, 0]], x[tris[:, 1]], x[tris[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    target = float(sys.argv[2]) if len(sys.argv) > 2 else 0.008
    force = [float(v) for v in (sys.argv[3] if len(sys.argv) > 3 else "-1000,0,-500").split(",")]
    tool = geometry.build("chisel", target_edge=target)
    mesh = tool.mesh
    x, tets = np.asarray(mesh.nodes), np.asarray(mesh.tets)
    tris, reg = np.asarray(mesh.tris), np.asarray(mesh.tri_regions)
    regions = dict(mesh.regions)
    meshio.write(out, mesh.to_meshio())
    # the region names as the converter will see them in this file (a .vtu may keep only tags)
    back = meshio.read(out)
    named = {int(np.asarray(v).reshape(-1)[0]): k for k, v in (back.field_data or {}).items()}
    name_in_file = {n: named.get(rid, f"region{rid}") for n, rid in regions.items()}
    tip_area = tri_area(x, tris[reg == regions["tip"]]).sum()
    traction = [f / tip_area for f in force]
    # the carbide box against the geometry's own field
    cx = x[tets[:, :4]].mean(axis=1)[:, 0]
    box = cx >= LENGTH - TIP_LENGTH
    carbide = np.asarray(tool.carbide) > 0.5
    if not np.array_equal(box, carbide):
        sys.exit(f"elastic_chisel_mesh: the carbide box marks {box.sum()} tets, the field "
                 f"`carbide` {carbide.sum()}")
    top = np.unique(tris[reg == regions["body"]])
    top = top[np.abs(x[top, 2] - THICKNESS) < 1e-9]
    p = top[np.argmin(np.linalg.norm(x[top] - np.array(PROBE), axis=1))]
    print(f"elastic_chisel_mesh: target_edge {target} m: {len(x)} nodes, {len(tets)} tets, "
          f"{len(tris)} boundary triangles, regions {name_in_file}; tip area {tip_area:.6e} m2, "
          f"force ({force[0]:g}, {force[1]:g}, {force[2]:g}) N -> traction "
          f"({traction[0]:.6g}, {traction[1]:.6g}, {traction[2]:.6g}) Pa; carbide {box.sum()} "
          f"tets (same as the field `carbide`); probe node at ({x[p][0]:.6g}, {x[p][1]:.6g}, "
          f"{x[p][2]:.6g}) m", file=sys.stderr)
    print(f"fixed={name_in_file['mount']}")
    print(f"traction={name_in_file['tip']}: {traction[0]:.9g}, {traction[1]:.9g}, "
          f"{traction[2]:.9g}")
    print(f"probe={x[p][0]:.17g},{x[p][1]:.17g},{x[p][2]:.17g}")
    print(f"zones={LENGTH - TIP_LENGTH:.17g},-1,-1, 1,1,1: {CARBIDE}")


if __name__ == "__main__":
    main()
