"""Zero-copy field and particle views: shared memory, staleness, lifetime."""

import gc
import math
import weakref

import numpy as np
import pytest

import pywear


def box_scene(n=(2, 2, 2)):
    scene = pywear.Scene()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [1, 1, 1], n))
    return scene


def test_view_shape_and_metadata():
    scene = box_scene()
    T = scene.add_field("temperature", "K", "node")
    V = scene.add_field("velocity", "m/s", "element", ncomp=3)
    assert isinstance(T, pywear.FieldView) and T.dtype == np.float64
    assert T.shape == (27,) and V.shape == (48, 3)
    assert T.unit == "K" and T.location == "node" and T.field_name == "temperature"
    assert scene.fields == ["temperature", "velocity"]
    assert scene.field_info("velocity")["ncomp"] == 3
    assert np.all(T == 0.0)                 # new fields start at zero


def test_writes_through_the_view_reach_c():
    scene = box_scene()
    T = scene.add_field("temperature", "K", "node")
    scene.add_effect("probe", fields="temperature")
    scene.setup()
    values = np.arange(T.size, dtype=float)
    T[:] = values
    # A second view reads the same memory.
    assert np.shares_memory(np.asarray(scene.field("temperature")), np.asarray(T))
    scene.step()
    row = scene.series("probe")
    # The probe (C) sees exactly what was written: min 0, max 26, mean 13 (exact in binary).
    assert row["temperature.min"][0] == 0.0
    assert row["temperature.max"][0] == 26.0
    assert row["temperature.mean"][0] == pytest.approx(13.0, rel=1e-15)
    T += 1.0                                 # in-place ufunc on the view
    scene.step()
    assert scene.series("probe")["temperature.max[K]"][1] == 27.0


def test_stale_view_raises_after_set_mesh():
    scene = box_scene()
    T = scene.add_field("temperature", "K", "node")
    T[:] = 5.0
    part = T[3:7]                            # a slice shares the guard
    kept = T.copy()                          # a copy owns its data and never goes stale
    assert type(kept) is np.ndarray
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [1, 1, 1], 3))
    msg = r"field 'temperature' view is stale: the mesh was replaced \(generation \d+ -> \d+\); " \
          r"call scene\.field\(\) again"
    for action in (lambda: T[0], lambda: T.sum(), lambda: repr(T), lambda: str(T),
                   lambda: np.mean(T), lambda: T + 1, lambda: T.copy(), lambda: T.tolist(),
                   lambda: list(T), lambda: part[0], lambda: np.asarray(T).shape and T.max(),
                   lambda: T.__setitem__(0, 1.0), lambda: float(T[0:1])):
        with pytest.raises(pywear.StaleViewError, match=msg):
            action()
    assert len(T) == 27                      # the shape is still known, no memory is read
    assert T.is_stale and np.all(kept == 5.0)
    fresh = scene.field("temperature")
    assert fresh.shape == (64,) and np.all(fresh == 0.0)   # resized, contents reset to 0


def test_removed_field_view_is_stale():
    scene = box_scene()
    T = scene.add_field("temperature", "K", "node")
    scene.remove_field("temperature")
    with pytest.raises(pywear.StaleViewError, match="removed"):
        T.sum()


def test_view_keeps_scene_alive():
    scene = box_scene()
    T = scene.add_field("temperature", "K", "node")
    T[:] = np.linspace(0.0, 1.0, T.size)
    ref = weakref.ref(scene)
    del scene
    gc.collect()
    assert ref() is not None                 # the view's guard holds the Scene
    assert T[-1] == 1.0 and T.sum() == pytest.approx(13.5, rel=1e-15)
    view = T[::2]
    del T
    gc.collect()
    assert ref() is not None and view[0] == 0.0
    del view
    gc.collect()
    assert ref() is None                     # and nothing else does


def test_closed_scene_views_raise():
    scene = box_scene()
    T = scene.add_field("temperature", "K", "node")
    scene.close()
    with pytest.raises(pywear.StaleViewError, match="closed"):
        T[0]


def test_particles_views():
    scene = pywear.Scene()
    p = scene.particles
    r = np.array([1e-3, 2e-3])
    ids = p.add([[0, 0, 0], [1, 0, 0]], r, material=0, density=2550.0)
    assert len(p) == 2 and list(ids) == list(p.ids)
    # mass = density * 4/3 pi r^3 (round-off only)
    np.testing.assert_allclose(p.mass, 2550.0 * 4.0 / 3.0 * math.pi * r ** 3, rtol=1e-14)
    assert p.position.shape == (2, 3) and p.radius.shape == (2,)
    assert np.all(p.velocity == 0.0) and np.all(p.omega == 0.0)
    pos = p.position
    pos[1, 2] = 0.5                           # zero-copy: visible in a fresh view
    assert p.position[1, 2] == 0.5
    p.add([[2, 0, 0]], 1e-3)
    with pytest.raises(pywear.StaleViewError, match="particle array 'position' view is stale"):
        pos[0]
    assert p.position[1, 2] == 0.5 and len(p) == 3
    p.remove([True, False, False])
    assert len(p) == 2 and p.position[0, 2] == 0.5


def test_particle_field_follows_count():
    scene = pywear.Scene()
    scene.particles.add(np.zeros((4, 3)), 1e-3)
    f = scene.add_field("contacts", "1", "particle")
    assert f.shape == (4,)
    scene.particles.add(np.zeros((2, 3)), 1e-3)
    with pytest.raises(pywear.StaleViewError, match="particle count changed"):
        f.sum()
    assert scene.field("contacts").shape == (6,)


def test_wrong_field_location_is_refused():
    scene = pywear.Scene()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [1, 1, 1], [1, 1, 1]))
    with pytest.raises(ValueError, match="vertex"):
        scene.add_field("T", "K", "vertex")
    # a surface field needs an existing surface; a particle field on no particles is empty
    with pytest.raises(pywear.WearError, match="no surface 'tool'"):
        scene.add_field("wear", "m", "surface", surface="tool")
    assert scene.add_field("contacts", "1", "particle").shape == (0,)
    assert scene.fields == ["contacts"]     # nothing half-made was left behind
