"""Meshes: generators checked against exact volumes and areas through the numpy views."""

import math

import meshio
import numpy as np
import pytest

import pywear


def tet_volumes(nodes, tets):
    a, b, c, d = (nodes[tets[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6.0


def tri_areas(nodes, tris):
    a, b, c = (nodes[tris[:, i]] for i in range(3))
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


def test_box_volume_and_area_from_views():
    lo, hi, n = np.array([0.0, -0.01, 0.002]), np.array([0.1, 0.01, 0.012]), (5, 4, 3)
    mesh = pywear.Mesh.box(lo, hi, n)
    L = hi - lo
    nodes, tets, tris = mesh.nodes, mesh.tets, mesh.tris
    assert nodes.shape == ((n[0] + 1) * (n[1] + 1) * (n[2] + 1), 3)
    assert tets.shape == (6 * n[0] * n[1] * n[2], 4)          # Kuhn: 6 tets per cell
    assert tris.shape == (4 * (n[0] * n[1] + n[1] * n[2] + n[0] * n[2]), 3)
    vols = tet_volumes(nodes, tets)
    # Every Kuhn tet has the volume of its cell / 6, positive (not inverted).  Tolerance:
    # round-off of a 3x3 determinant of O(1e-2) m coordinates, relative 1e-12.
    cell = np.prod(L / n)
    assert np.allclose(vols, cell / 6.0, rtol=1e-12, atol=0)
    assert vols.sum() == pytest.approx(np.prod(L), rel=1e-12)
    assert mesh.volume() == pytest.approx(np.prod(L), rel=1e-12)
    area = 2 * (L[0] * L[1] + L[1] * L[2] + L[0] * L[2])
    assert tri_areas(nodes, tris).sum() == pytest.approx(area, rel=1e-12)
    assert mesh.area() == pytest.approx(area, rel=1e-12)
    regions = mesh.regions
    assert set(regions) == {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"}
    faces = {"xmin": L[1] * L[2], "xmax": L[1] * L[2], "ymin": L[0] * L[2],
             "ymax": L[0] * L[2], "zmin": L[0] * L[1], "zmax": L[0] * L[1]}
    areas = tri_areas(nodes, tris)
    for name, expected in faces.items():
        rid = regions[name]
        assert areas[mesh.tri_regions == rid].sum() == pytest.approx(expected, rel=1e-12)
        assert mesh.area(name) == pytest.approx(expected, rel=1e-12)
    # Outward normals (right-hand rule): the flux of x through the boundary is the volume
    # (divergence theorem, exact for a linear field on flat faces; round-off 1e-12).
    a, b, c = (nodes[tris[:, i]] for i in range(3))
    normals = 0.5 * np.cross(b - a, c - a)
    centroid = (a + b + c) / 3.0
    flux = np.einsum("ij,ij->", centroid, normals) / 3.0
    assert flux == pytest.approx(np.prod(L), rel=1e-12)


def test_box_quality():
    q = pywear.Mesh.box([0, 0, 0], [1, 1, 1], 2).quality()
    assert q["ntets"] == 48 and q["ninverted"] == 0 and q["ndegenerate"] == 0
    # all Kuhn tets of a cube are congruent: volume (1/2)^3 / 6, dihedral angles 45..90 deg
    # are not all present; only the extremes are checked to round-off.
    assert q["min_volume"] == pytest.approx(1 / 48, rel=1e-12)
    assert q["max_volume"] == pytest.approx(1 / 48, rel=1e-12)
    assert q["max_dihedral_deg"] == pytest.approx(90.0, abs=1e-9)


def test_quadratic_box():
    m = pywear.Mesh.box([0, 0, 0], [2, 1, 1], [2, 1, 1], order=2)
    assert m.order == 2 and m.tets.shape[1] == 10
    # 10-node tets: corners plus edge midpoints, so the grid doubles: (2n+1) nodes per axis.
    assert m.node_count == 5 * 3 * 3
    assert m.volume() == pytest.approx(2.0, rel=1e-12)
    nodes, tets = m.nodes, m.tets
    # VTK order: edges 01 12 20 03 13 23 are nodes 4..9, at the midpoints (exact in binary
    # for these coordinates).
    for k, (i, j) in enumerate([(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)]):
        np.testing.assert_allclose(nodes[tets[:, 4 + k]],
                                   0.5 * (nodes[tets[:, i]] + nodes[tets[:, j]]), atol=1e-15)


def test_cylinder_volume_is_the_inscribed_prism():
    radius, length = 0.02, 0.05
    m = pywear.Mesh.cylinder(radius, length, 2, 3)
    nodes = m.nodes
    r = np.hypot(nodes[:, 0], nodes[:, 1])
    nt = int(np.sum(np.isclose(r, radius, rtol=1e-12) & (nodes[:, 2] == 0.0)))
    assert nt >= 6
    # Flat faces between nodes on the circle: the volume is the inscribed nt-gon times length.
    prism = 0.5 * nt * radius ** 2 * math.sin(2 * math.pi / nt) * length
    assert m.volume() == pytest.approx(prism, rel=1e-12)
    assert tet_volumes(nodes, m.tets).min() > 0
    assert m.area("top") == pytest.approx(0.5 * nt * radius ** 2 * math.sin(2 * math.pi / nt),
                                          rel=1e-12)
    assert set(m.regions) == {"side", "bottom", "top"}


def test_meshio_round_trip(tmp_path):
    mesh = pywear.Mesh.box([0, 0, 0], [0.3, 0.2, 0.1], [3, 2, 1])
    path = tmp_path / "box.vtu"
    mesh.to_meshio().write(path)
    # VTU keeps the region ids (cell data "region") but meshio writes no field_data, so the
    # names are passed back in; a .msh file would carry them as physical names.
    names = {rid: name for name, rid in mesh.regions.items()}
    back = pywear.Mesh.from_meshio(meshio.read(path), region_names=names)
    # VTU stores float64 and int64 exactly: bit-exact round trip.
    np.testing.assert_array_equal(back.nodes, mesh.nodes)
    np.testing.assert_array_equal(back.tets, mesh.tets)
    np.testing.assert_array_equal(back.tris, mesh.tris)
    assert back.regions == mesh.regions
    np.testing.assert_array_equal(back.tri_regions, mesh.tri_regions)
    assert back.volume() == mesh.volume()


def test_from_meshio_without_triangles_extracts_boundary():
    box = pywear.Mesh.box([0, 0, 0], [1, 1, 1], 2)
    m = meshio.Mesh(box.nodes.copy(), [("tetra", box.tets.copy())])
    back = pywear.Mesh.from_meshio(m)
    assert list(back.regions) == ["boundary"]
    assert back.tri_count == box.tri_count
    assert back.area() == pytest.approx(6.0, rel=1e-12)


def test_from_arrays_gmsh_tags():
    box = pywear.Mesh.box([0, 0, 0], [1, 1, 1], 1)
    tags = np.where(box.tri_regions == box.regions["zmax"], 7, 3)
    m = pywear.Mesh.from_arrays(box.nodes, box.tets, box.tris, tags, {7: "tip", 3: "body"})
    assert set(m.regions) == {"tip", "body"}
    assert m.area("tip") == pytest.approx(1.0, rel=1e-12)
    assert m.area("body") == pytest.approx(5.0, rel=1e-12)


def test_bad_meshes_are_refused():
    nodes = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    with pytest.raises(pywear.MeshError, match="node index 4"):
        pywear.Mesh.from_arrays(nodes, [[0, 1, 2, 4]])
    inverted = pywear.Mesh.from_arrays(nodes, [[0, 2, 1, 3]])
    assert inverted.quality()["ninverted"] == 1
    with pytest.raises(pywear.MeshError):
        inverted.check()
    with pytest.raises(pywear.ArgumentError):
        pywear.Mesh.from_arrays(nodes[:, :2], [[0, 1, 2, 3]])


def test_mesh_views_are_guarded():
    m = pywear.Mesh.box([0, 0, 0], [1, 1, 1], 1)
    tets = m.tets
    assert not tets.flags.writeable
    m.make_quadratic()          # new tets array: the old view must not read it
    with pytest.raises(pywear.StaleViewError, match="mesh array 'tets' view is stale"):
        tets.sum()
    assert m.tets.shape[1] == 10


def test_mesh_given_to_scene_becomes_borrowed():
    m = pywear.Mesh.box([0, 0, 0], [1, 1, 1], 1)
    scene = pywear.Scene()
    scene.set_mesh(m)
    assert m.owner is scene and scene.mesh is m
    assert m.volume() == pytest.approx(1.0, rel=1e-12)
    with pytest.raises(pywear.ArgumentError):
        pywear.Scene().set_mesh(m)          # already owned by a scene
    other = m.copy()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [2, 1, 1], 1))
    with pytest.raises(pywear.StaleViewError):
        m.volume()                           # the scene freed it: no use after free
    assert other.volume() == pytest.approx(1.0, rel=1e-12)
    assert scene.mesh.volume() == pytest.approx(2.0, rel=1e-12)
    scene.close()
