#!/usr/bin/env python3
"""Convert a tetrahedral mesh in any format meshio reads (.vtu, .msh, .xdmf, ...) into the plain
text the elastic bench reads (bench/elastic_accuracy.c --chisel-text): a line "nodes tets
triangles nodes_per_tet", the node coordinates, the tets (0-based, VTK/Gmsh order), and the
boundary triangles "a b c region".  Regions come from the triangle cell data "gmsh:physical" or
"region" with names from field_data (as Gmsh and pywear.Mesh.to_meshio write them); a tag without
a name becomes "region<tag>".  Without triangles, every face used by one tet becomes region
"boundary".

usage: elastic_mesh_text.py MESH_FILE OUT.txt
"""
import sys
from collections import Counter

import meshio
import numpy as np


def boundary_faces(tets):
    """Faces used by exactly one tet, oriented outward (right-hand rule)."""
    local = [(1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1)]
    faces = [tuple(t[i] for i in f) for t in tets for f in local]
    count = Counter(tuple(sorted(f)) for f in faces)
    return [f for f in faces if count[tuple(sorted(f))] == 1]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    m = meshio.read(sys.argv[1])
    names = {}
    for name, value in (m.field_data or {}).items():
        value = np.asarray(value).reshape(-1)
        if value.size >= 2 and int(value[1]) == 2:
            names[int(value[0])] = name
    tets, tris, tags = None, [], []
    for i, block in enumerate(m.cells):
        data = np.asarray(block.data)
        if block.type in ("tetra", "tetra10"):
            if tets is not None and tets.shape[1] != data.shape[1]:
                sys.exit("elastic_mesh_text: the mesh mixes tetra and tetra10 cells")
            tets = data if tets is None else np.vstack([tets, data])
        elif block.type in ("triangle", "triangle6"):
            tris.append(data[:, :3])
            tag = np.zeros(len(data), dtype=np.int64)
            for key in ("gmsh:physical", "region"):
                if key in m.cell_data:
                    tag = np.asarray(m.cell_data[key][i]).reshape(-1).astype(np.int64)
                    break
            tags.append(tag)
    if tets is None:
        sys.exit(f"elastic_mesh_text: no tetra or tetra10 cells in {sys.argv[1]}")
    if tris:
        tri = np.vstack(tris)
        reg = [names.get(int(t), f"region{int(t)}") for t in np.concatenate(tags)]
    else:
        tri = np.array(boundary_faces(tets[:, :4].tolist()), dtype=np.int64)
        reg = ["boundary"] * len(tri)
    pts = np.asarray(m.points, dtype=float)
    if pts.shape[1] == 2:
        pts = np.hstack([pts, np.zeros((len(pts), 1))])
    with open(sys.argv[2], "w") as f:
        f.write(f"{len(pts)} {len(tets)} {len(tri)} {tets.shape[1]}\n")
        for p in pts:
            f.write(f"{p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        for t in tets:
            f.write(" ".join(str(int(v)) for v in t) + "\n")
        for t, r in zip(tri, reg):
            f.write(f"{int(t[0])} {int(t[1])} {int(t[2])} {r.replace(' ', '_')}\n")


if __name__ == "__main__":
    main()
