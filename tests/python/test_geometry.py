"""pywear.geometry: the chisel point, the sweeps and a file import through the geometry plugin,
checked against the polyhedra's closed forms; the Box-Behnken design of seed 001; the stored
parameter sets."""

import math

import numpy as np
import pytest

import pywear
from pywear import geometry
from plugin_marks import needs_plugin


needs_geometry = needs_plugin("geometry")

# the plugin's chisel defaults (docs/geometry.md)
L, W, T, LN, WN, LT, D, N = 0.25, 0.05, 0.012, 0.04, 0.03, 0.025, 0.013, 16


def chisel_volume():
    wt = W + (WN - W) * (LN - LT) / LN
    hole = 0.5 * N * (D / 2) ** 2 * math.sin(2 * math.pi / N)
    return T * (W * (L - LN) + 0.5 * (W + wt) * (LN - LT) + 0.5 * (wt + WN) * LT - 2 * hole), wt


def tet_volumes(mesh):
    x = np.asarray(mesh.nodes)
    t = np.asarray(mesh.tets)[:, :4]
    a, b, c, d = (x[t[:, k]] for k in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6


@needs_geometry
def test_chisel_regions_volume_and_carbide():
    target = 0.006
    tool = geometry.build("chisel", target_edge=target)
    m = tool.mesh
    assert sorted(m.regions) == ["body", "mount", "tip"]
    exact, wt = chisel_volume()
    # facets are chords of the input surface: the volume moves by at most facet_distance
    # (target / 10) times the boundary area; only the 16-gon hole walls are re-chorded
    assert abs(m.volume() - exact) <= target / 10 * m.area()
    assert tool.info["volume_exact"] == pytest.approx(exact, rel=1e-14)
    # the carbide tip, marked by tet centroid: within one element layer of its exact volume
    v = tet_volumes(m)
    carbide = np.sum(v[tool.carbide > 0.5])
    assert abs(carbide - T * 0.5 * (wt + WN) * LT) <= wt * T * target
    assert set(np.unique(tool.carbide)) == {0.0, 1.0}
    q = m.quality()
    # floor: measured 4.7 deg (docs/geometry.md); 3 deg catches a return of slivers (~0 deg)
    assert q["ninverted"] == 0 and q["min_dihedral_deg"] > 3


@needs_geometry
def test_chisel_is_deterministic():
    # without perturbation to stay fast; the C test covers the full pipeline bit for bit
    a = geometry.chisel(target_edge=0.008, seed=4, perturb=False)
    b = geometry.chisel(target_edge=0.008, seed=4, perturb=False)
    assert np.array_equal(np.asarray(a.nodes), np.asarray(b.nodes))
    assert np.array_equal(np.asarray(a.tets), np.asarray(b.tets))


@needs_geometry
def test_sweep_cs_surface_and_brs_union_match_their_closed_forms():
    cs = geometry.build("sweep", tetrahedralise=False)
    nodes, tris, _ = cs.surface
    p = nodes[tris]
    vol = np.sum(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))) / 6
    B, al, c, t, n = 0.25, math.radians(35), 0.08, 0.006, 0.06
    assert vol == pytest.approx(t * (c * B + n * n * math.tan(al)), rel=1e-12)  # round-off
    # the BRS at the seed's optimum: the union's surface against its closed form
    brs = geometry.build("sweep", ribbed=True, tetrahedralise=False)
    nodes, tris, regions = brs.surface
    p = nodes[tris]
    vol = np.sum(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))) / 6
    # corefinement rounds its new points to doubles: 1e-9 relative is far above that
    assert vol == pytest.approx(brs.info["volume_exact"], rel=1e-9)
    assert brs.info["ribs"] >= 2 and set(np.unique(regions)) == {0, 1, 2, 3}
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    assert np.sum(area[regions == 3]) == pytest.approx(brs.info["area_rib"], rel=1e-9)


@needs_geometry
def test_sweep_refuses_phi_outside_the_seed_range():
    with pytest.raises(pywear.RangeError, match="phi"):
        geometry.sweep(ribbed=True, phi=0.02)


CUBE = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]


def write_cube_stl(path, skip=None):
    corner = [((i & 1) * 10.0, (i >> 1 & 1) * 10.0, (i >> 2 & 1) * 10.0) for i in range(8)]
    lines = ["solid c"]
    for k, q in enumerate(CUBE):
        if k == skip:
            continue
        for tri in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
            lines += [" facet normal 0 0 0", "  outer loop"]
            lines += [f"   vertex {corner[v][0]} {corner[v][1]} {corner[v][2]}" for v in tri]
            lines += ["  endloop", " endfacet"]
    lines.append("endsolid c")
    path.write_text("\n".join(lines) + "\n")


@needs_geometry
def test_read_repairs_a_cube_and_refuses_an_open_one(tmp_path):
    good = tmp_path / "cube.stl"
    write_cube_stl(good)
    m = geometry.read(good, scale=0.001, target_edge=0.004)
    # flat faces, protected edges: exact up to round-off
    assert m.volume() == pytest.approx(1e-6, rel=1e-12)
    assert list(m.regions) == ["surface"]
    bad = tmp_path / "open.stl"
    write_cube_stl(bad, skip=1)
    with pytest.raises(pywear.MeshError, match=r"open: 1 boundary loop\(s\) of 4 edges"):
        geometry.read(bad, scale=0.001)


def test_box_behnken_is_the_seeds_design():
    runs = geometry.box_behnken()
    assert len(runs) == 29  # seed 001, section 2.3: 29 trials
    distinct = {tuple(sorted(r.items())) for r in runs}
    assert len(distinct) == 25  # 24 edge midpoints + the centre
    for key, (lo, hi) in geometry.RIB_RANGES.items():
        levels = sorted({r[key] for r in runs})
        assert levels == pytest.approx([lo, 0.5 * (lo + hi), hi])
    # each run moves exactly two factors off the centre, or none
    for r in runs:
        off = sum(abs(r[k] - 0.5 * sum(geometry.RIB_RANGES[k])) > 1e-12 for k in r)
        assert off in (0, 2)


@needs_geometry
def test_stored_tools_use_the_plugins_keys_and_defaults():
    specs = {p.name: p for p in pywear.registry.params("geometry")}
    assert {"chisel", "sweep_cs", "sweep_brs_optimum"} <= set(geometry.tools())
    for name in geometry.tools():
        params = geometry.tool_params(name)
        assert set(params) <= set(specs), name
    # chisel.toml and sweep_cs.toml are the plugin's defaults: the docs describe one set
    for name in ("chisel", "sweep_cs"):
        for key, value in geometry.tool_params(name).items():
            if key != "shape":
                assert specs[key].default == pytest.approx(value), (name, key)
    brs = geometry.tool_params("sweep_brs_optimum")
    assert (brs["phi"], brs["h"], brs["theta"], brs["lam"]) == (0.00888, 0.00105, 34.46, 0.00301)


@needs_geometry
def test_graded_size_field_keys_and_refusals():
    # the graded Mesh_3 size field (docs/geometry.md, Meshing): off by default, the scalar sizes
    specs = {p.name: p for p in pywear.registry.params("geometry")}
    assert specs["grading"].unit == "1" and specs["grading"].default == 0
    assert (specs["grading"].min, specs["grading"].max) == (0, 10)
    assert specs["feature_size"].unit == "m" and specs["feature_size"].default == 0
    # refused before any meshing (the CS surface only): each message names the key
    with pytest.raises(pywear.ArgumentError, match="set exude = false"):
        geometry.build("sweep", grading=0.5)  # Mesh_3 5.5's exuder can crash on a graded mesh
    with pytest.raises(pywear.ArgumentError, match="feature_size = 0.001 m needs grading"):
        geometry.build("sweep", feature_size=0.001)
    with pytest.raises(pywear.RangeError, match="grading"):
        geometry.build("sweep", grading=20, exude=False)
