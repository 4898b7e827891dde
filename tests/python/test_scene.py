"""Scenes built in Python: the decay demo against its closed form, plugin loading, observer,
save/load/checkpoint, logging."""

import logging
import subprocess
import sys

import h5py
import numpy as np
import pytest

import pywear
from conftest import analytic_temperature

# Tolerance for T(n) = 293.15 + 830 exp(-n/20): decay multiplies by exp(-dt/tau) each step, so
# after n steps the relative round-off is a few n ulp; 1e-12 leaves a wide margin for n <= 100.
RTOL = 1e-12


def demo(n=(4, 2, 1)):
    scene = pywear.Scene()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [0.1, 0.02, 0.01], n))
    scene.add_effect("fill", field="temperature", unit="K", value=1123.15)
    scene.add_effect("decay", field="temperature", tau=20.0, target=293.15, dt=1.0)
    scene.add_effect("probe", fields="temperature")
    return scene


def test_decay_matches_closed_form():
    with demo() as scene:
        assert scene.run(30) == 30 and scene.step_count == 30
        T = scene.field("temperature")
        np.testing.assert_allclose(T, analytic_temperature(30), rtol=RTOL, atol=0)
        s = scene.series("probe")
        n = np.arange(1, 31)
        np.testing.assert_array_equal(s["step"], n)
        np.testing.assert_allclose(s["time[s]"], n * 1.0, rtol=1e-15)   # dt = 1 s per step
        expected = 293.15 + 830.0 * np.exp(-n / 20.0)
        for col in ("temperature.min[K]", "temperature.max[K]", "temperature.mean[K]"):
            np.testing.assert_allclose(s[col], expected, rtol=RTOL, atol=0)
        clocks = {e.name: (e.clock_kind, e.clock) for e in scene.effects}
        assert clocks["decay"] == ("time", 30.0)
        assert clocks["probe"][0] == "once"


def test_decay_from_toml(demo_scene):
    assert demo_scene.meta == {"name": "demo", "steps": 20}
    demo_scene.run(demo_scene.meta["steps"])
    np.testing.assert_allclose(demo_scene.field("temperature"), analytic_temperature(20),
                               rtol=RTOL, atol=0)


def test_gradient_fill():
    # fill sets value + g . x once; with g = (100, 0, -50) K/m the field is linear in x, z.
    scene = pywear.Scene()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [0.1, 0.02, 0.01], (4, 2, 2)))
    scene.add_effect("fill", field="temperature", unit="K", value=300.0,
                     gradient=[100.0, 0.0, -50.0])
    scene.setup()
    x = scene.mesh.nodes
    np.testing.assert_allclose(scene.field("temperature"), 300.0 + 100.0 * x[:, 0] - 50.0 * x[:, 2],
                               rtol=1e-14)


CHILD = r"""
import json, pywear
scene = pywear.Scene()
scene.set_mesh(pywear.Mesh.box([0, 0, 0], [1, 1, 1], 1))
scene.add_effect("fill", field="temperature", value=1.0)
scene.add_effect("probe", fields="temperature")
scene.run(2)
maps = open("/proc/self/maps").read()
print(json.dumps({"loaded": scene.loaded_plugins, "count": pywear.context().loaded_count,
                  "decay_mapped": "wear-decay" in maps, "fill_mapped": "wear-fill" in maps}))
"""


def test_only_named_plugins_are_opened(subprocess_env):
    # A fresh process, so no earlier test opened anything: the scene opens fill and probe and
    # nothing else (decay is on the plugin path but never mapped; dem is not even built).
    out = subprocess.run([sys.executable, "-c", CHILD], env=subprocess_env, check=True,
                         capture_output=True, text=True).stdout
    import json
    got = json.loads(out)
    assert sorted(got["loaded"]) == ["fill", "probe"]
    assert got["count"] == 2
    assert got["fill_mapped"] and not got["decay_mapped"]


def test_param_type_errors():
    scene = pywear.Scene()
    with pytest.raises(pywear.ArgumentError, match="unsupported type dict"):
        scene.add_effect("decay", tau={"a": 1})
    e = scene.add_effect("probe", fields="temperature")
    with pytest.raises(pywear.RangeError):
        e.set_param("series", 2 ** 70)


def test_step_before_anything_fails_cleanly():
    scene = pywear.Scene()
    scene.add_effect("probe", fields="nosuchfield")
    with pytest.raises(pywear.WearError):
        scene.run(1)
    assert scene.step_count == 0


def test_observer_stop_keeps_steps():
    seen = []

    def observer(scene, step):
        seen.append(step)
        return step >= 3              # stop after the third step

    with demo() as scene:
        assert scene.run(10, observer=observer) == 3
        assert seen == [1, 2, 3] and scene.step_count == 3
        np.testing.assert_allclose(scene.field("temperature"), analytic_temperature(3),
                                   rtol=RTOL, atol=0)
        # and the run can go on from there
        assert scene.run(2) == 2
        np.testing.assert_allclose(scene.field("temperature"), analytic_temperature(5),
                                   rtol=RTOL, atol=0)


def test_observer_exception_is_reraised():
    def observer(scene, step):
        if step == 2:
            raise ZeroDivisionError("from the observer")

    with demo() as scene:
        with pytest.raises(ZeroDivisionError, match="from the observer"):
            scene.run(10, observer=observer)
        assert scene.step_count == 2
        np.testing.assert_allclose(scene.field("temperature"), analytic_temperature(2),
                                   rtol=RTOL, atol=0)


def test_observer_cannot_close_the_running_scene():
    def observer(scene, step):
        scene.close()

    with demo() as scene:
        with pytest.raises(pywear.StateError):
            scene.run(3, observer=observer)
        assert not scene.closed and scene.step_count == 1


def test_progress_bar(capsys):
    with demo() as scene:
        scene.run(5, progress=True)
    err = capsys.readouterr().err
    assert "5/5" in err


def test_save_load_round_trip_bit_exact(tmp_path):
    path = tmp_path / "demo.h5"
    with demo() as scene:
        scene.text = "# made in Python\n"
        scene.add_field("stress", "Pa", "element", ncomp=6)[:] = np.arange(6.0)
        scene.run(7)
        scene.save(path)
        before = {name: scene.field(name).copy() for name in scene.fields}
        nodes, tets = scene.mesh.nodes.copy(), scene.mesh.tets.copy()
        series = scene.series("probe")
        regions = scene.mesh.regions
    assert path.exists() and path.with_suffix(".xdmf").exists()
    with pywear.Scene.load(path) as back:
        assert back.fields == list(before)
        for name, values in before.items():
            got = back.field(name)
            assert got.shape == values.shape
            # bit-exact: compare the bytes, not within a tolerance
            assert np.asarray(got).tobytes() == values.tobytes()
        assert back.mesh.nodes.tobytes() == nodes.tobytes()
        np.testing.assert_array_equal(back.mesh.tets, tets)
        assert back.mesh.regions == regions
        s = back.series("probe")
        assert list(s) == list(series)
        for col in series:
            assert s[col].tobytes() == series[col].tobytes()
        assert back.text == "# made in Python\n"
        assert back.step_count == 7
        assert [e.name for e in back.effects] == ["fill", "decay", "probe"]
        assert not back.is_setup


def demo_without_fill():
    """The demo with the initial temperature written from Python instead of by fill."""
    scene = pywear.Scene()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [0.1, 0.02, 0.01], (4, 2, 1)))
    scene.add_field("temperature", "K", "node")[:] = 1123.15
    scene.add_effect("decay", field="temperature", tau=20.0, target=293.15, dt=1.0)
    scene.add_effect("probe", fields="temperature")
    return scene


def test_checkpoint_resume_equals_straight_run(tmp_path):
    path = tmp_path / "ck.h5"
    with demo_without_fill() as a:
        a.run(5)
        a.checkpoint(path)
    with demo_without_fill() as c:
        c.run(10)
        straight = c.field("temperature").copy()
    with pywear.Scene.load(path) as b:
        b.setup()
        assert b.effect("decay").clock == 5.0          # restored clock
        b.run(5)
        assert b.step_count == 10
        np.testing.assert_allclose(b.field("temperature"), analytic_temperature(10),
                                   rtol=RTOL, atol=0)
        assert b.effect("decay").clock == 10.0
        assert len(b.series("probe")["step"]) == 10
        # same operations in the same order: bit-identical to the straight run
        assert np.asarray(b.field("temperature")).tobytes() == straight.tobytes()


def test_checkpoint_resume_with_fill(tmp_path):
    # fill runs at setup; on a restart it must keep the restored field, not refill it.
    path = tmp_path / "ck.h5"
    with demo() as a:
        a.run(5)
        a.checkpoint(path)
    with pywear.Scene.load(path) as b:
        b.run(5)
        np.testing.assert_allclose(b.field("temperature"), analytic_temperature(10),
                                   rtol=RTOL, atol=0)


def test_h5_layout(tmp_path):
    path = tmp_path / "demo.h5"
    with demo() as scene:
        scene.run(2)
        scene.save(path)
    # The library has closed the file: h5py (its own HDF5) may open it now.
    with h5py.File(path, "r") as f:
        assert "temperature" in f["fields"]
        assert f["meta"].attrs["wear_version"] in (pywear.__version__, pywear.__version__.encode())


def test_c_logs_arrive_in_logging(caplog):
    caplog.set_level(logging.DEBUG, logger="pywear")
    with demo() as scene:           # a new Scene passes the logger's level to the C side
        scene.setup()
    records = [r for r in caplog.records if r.name == "pywear"]
    assert any("set up" in r.getMessage() and r.levelno == logging.INFO for r in records)
    caplog.clear()
    caplog.set_level(logging.WARNING, logger="pywear")
    pywear.sync_log_level()
    with demo() as scene:
        scene.setup()
    assert not [r for r in caplog.records if r.name == "pywear" and r.levelno < logging.WARNING]


def test_surfaces_and_materials():
    scene = pywear.Scene()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [1, 2, 3], 1))
    tool = scene.surface_from_mesh("tool", ["zmax"])
    assert tool.area() == pytest.approx(2.0, rel=1e-12)          # the 1 m x 2 m top face
    wall = scene.add_surface("wall", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert wall.area() == pytest.approx(0.5, rel=1e-15)
    wall.set_motion(velocity=[1.0, 0, 0])
    np.testing.assert_allclose(wall.positions(2.0)[:, 0], [2.0, 3.0, 2.0])   # X + v t
    assert list(scene.surfaces) == ["tool", "wall"]
    m = pywear.Material.new("grit", "abrasive", {"density": (2650.0, "kg/m^3")})
    scene.add_material(m)
    assert scene.material("grit")["density"] == 2650.0
    assert scene.materials["grit"].unit("density") == "kg/m^3"
    scene.close()


def test_load_restores_meta_from_scene_text(tmp_path, demo_scene):
    demo_scene.run(1)
    demo_scene.save(tmp_path / "d.h5")
    with pywear.Scene.load(tmp_path / "d.h5") as back:
        assert back.meta == {"name": "demo", "steps": 20}


def test_threads_each_get_a_context():
    # No global state in the library: one context per thread, scenes run concurrently.
    import threading
    results, contexts = {}, {}

    def work(k):
        contexts[k] = pywear.context()
        with demo() as scene:
            scene.run(10 + k)
            results[k] = scene.field("temperature").copy()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len({id(c) for c in contexts.values()}) == 3
    for k, T in results.items():
        np.testing.assert_allclose(T, analytic_temperature(10 + k), rtol=RTOL, atol=0)
