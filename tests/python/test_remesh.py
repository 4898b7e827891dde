"""The remesh effect from Python and from a TOML scene file: a faceted cylinder remeshed keeps
its volume (the per-region normal offset, to round-off) and its regions; a surface taken from
the mesh follows the new mesh with its fields carried; a bad parameter is refused at setup
naming the key.  Skipped when the remesh plugin (CGAL) is not built.  About 3 s."""

import numpy as np
import pytest

import pywear


@pytest.fixture(scope="module", autouse=True)
def remesh_built():
    try:
        info = pywear.registry.info("remesh")
    except pywear.WearError as exc:  # pragma: no cover - plugin not on the path
        pytest.skip(f"remesh plugin not available: {exc}")
    if not info.built:  # pragma: no cover - a build without CGAL
        pytest.skip(f"remesh plugin {info.status}")


CYLINDER = """\
[scene]
name = "remesh"
steps = 1

[mesh]
kind = "cylinder"
radius = 0.01
length = 0.02
nr = 3
nz = 4

[effects.remesh]
target_edge = 0.003
seed = 7
"""


def test_remesh_from_a_scene_file():
    with pywear.Scene.from_toml(CYLINDER) as scene:
        v0 = scene.mesh.volume()
        areas0 = {r: scene.mesh.area(r) for r in ("side", "bottom", "top")}
        scene.run(1)
        mesh = scene.mesh
        row = scene.series("remesh")
        # the bounds: volume and region areas to 0.1 %; the volume offset reaches
        # round-off (Newton on a cubic)
        assert mesh.volume() == pytest.approx(v0, rel=1e-9)
        for region, a0 in areas0.items():
            assert mesh.area(region) == pytest.approx(a0, rel=1e-3), region
        assert row["volume_meshed[m^3]"][0] < v0  # the chords had lost volume
        assert 0 < row["volume_offset[m]"][0] < 0.003 ** 2 / (8 * 0.01)  # below the chord sag
        q = mesh.quality()
        assert q["ninverted"] == 0 and q["min_dihedral_deg"] > 5.0
        assert row["max_radius_edge[1]"][0] < 3.0


def test_surface_from_the_mesh_follows_it():
    mesh = pywear.Mesh.box(lo=(0, 0, 0), hi=(0.01, 0.01, 0.005), n=(4, 4, 2))
    with pywear.Scene() as scene:
        scene.set_mesh(mesh)
        tool = scene.surface_from_mesh("tool")
        tool.set_motion(velocity=(1.5, 0, 0))
        depth = scene.add_field("wear_depth", "m", location="surface", surface="tool")
        depth[:] = 1e-5
        old_nodes = tool.nodes
        gen = tool.generation
        scene.add_effect("remesh", target_edge=0.002)
        scene.setup()
        scene.step()
        assert tool.generation != gen
        assert tool.tri_count == scene.mesh.tri_count
        # the old view went stale instead of reading freed memory
        with pytest.raises(pywear.WearError):
            old_nodes.sum()
        np.testing.assert_array_equal(tool.motion[0], [1.5, 0, 0])
        # an intensive field takes the nearest old triangle's value: a constant stays exact
        np.testing.assert_array_equal(scene.field("wear_depth"), 1e-5)
        assert scene.series("remesh")["surfaces_carried[1]"][0] == 1


def test_bad_parameter_names_the_key():
    text = CYLINDER.replace("target_edge = 0.003", "target_edge = -1.0")
    scene = pywear.Scene.from_toml(text)
    with pytest.raises(pywear.RangeError, match="target_edge"):
        scene.setup()
    scene.close()
