"""The snapshot effect on a real DEM run (soil settling in a box while a plate tool moves
through it), read back with h5py: counts and times, values equal bit for bit to the scene's
arrays, an XDMF index whose every dataset path exists with the shape it states, a restart that
continues the series without repeating a time, refusals; and `pywear show` reading /meta
through the library (wear_file_meta) with the line it printed through h5py before."""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import pywear

h5py = pytest.importorskip("h5py")

DURATION = 2e-3    # s of DEM time per outer step
INTERVAL = 5e-3    # s between snapshots
STEPS = 10


def _dem_built():
    return any(p.name == "dem" and p.built for p in pywear.registry.scan())


needs_dem = pytest.mark.skipif(not _dem_built(), reason="the dem plugin is not built")


def _scene(prefix):
    """125 soil grains (R = 1.5 mm, a 5 x 5 x 5 lattice 0.2 mm apart) on the floor of a box,
    and a 2-triangle vertical plate entering them at 0.5 m/s; snapshots every INTERVAL."""
    s = pywear.Scene()
    g = np.arange(5) * 3.2e-3 + 1.6e-3
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    s.particles.add(pos, np.full(len(pos), 1.5e-3), material=0, density=2650.0)
    plate = np.array([[-2e-3, 0, 0], [-2e-3, 16e-3, 0], [-2e-3, 16e-3, 10e-3], [-2e-3, 0, 10e-3]])
    tool = s.add_surface("tool", plate, np.array([[0, 1, 2], [0, 2, 3]]))
    tool.set_motion(velocity=(0.5, 0, 0))
    s.add_effect("dem", duration=DURATION, materials="seed001_soil", wall_material="65Mn",
                 walls="0,0,0, 0,0,1; 0,0,0, 0,1,0; 0,0.016,0, 0,-1,0; 0.016,0,0, -1,0,0",
                 accumulate=True)
    s.add_effect("snap", "snapshot", output=str(prefix), interval=INTERVAL)
    return s


def _clock(steps):
    t = 0.0  # the core adds each step's advance to the clock in this order
    for _ in range(steps):
        t += DURATION
    return t


def _index_members(xdmf_path):
    """(time, [(dataset file, path, dims, number type, precision)]) per snapshot, in order."""
    root = ET.parse(xdmf_path).getroot()     # well-formed XML, or this raises
    assert root.tag == "Xdmf"
    series = root.find("Domain/Grid")
    assert series.get("GridType") == "Collection" and series.get("CollectionType") == "Temporal"
    out = []
    for member in series.findall("Grid"):
        t = float(member.find("Time").get("Value"))
        items = []
        for item in member.iter("DataItem"):
            assert item.get("Format") == "HDF"
            fname, dset = item.text.strip().split(":", 1)
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            items.append((fname, dset, dims, item.get("NumberType"), int(item.get("Precision"))))
        kinds = [g.find("Topology").get("TopologyType") for g in member.findall("Grid")]
        assert kinds == ["Polyvertex", "Triangle"]
        out.append((t, items))
    return out


@needs_dem
def test_series_values_and_index(tmp_path):
    prefix = tmp_path / "run"
    with _scene(prefix) as s:
        s.setup()
        s.run(STEPS)
        # first step at or past each multiple of 5 ms: 3 (6 ms), 5, 8, 10, plus the start
        steps = [0, 3, 5, 8, 10]
        files = sorted(p.name for p in tmp_path.glob("run_*.h5"))
        assert files == [f"run_{k:06d}.h5" for k in range(len(steps))]
        for k, step in enumerate(steps):
            with h5py.File(tmp_path / files[k], "r") as f:
                assert f.attrs["step"] == step and f.attrs["index"] == k
                assert f.attrs["time"] == _clock(step)     # the DEM's clock, exactly
                assert f.attrs["format"] == b"libwear-snapshot-1"
        # the last snapshot is the scene now: bit for bit (np.array_equal on float64 arrays
        # read back as float64; no tolerance, the file holds the same doubles)
        p = s.particles
        with h5py.File(tmp_path / files[-1], "r") as f:
            for name in ("position", "velocity", "omega", "force", "torque"):
                assert f["particles"][name].dtype == np.float64
                assert np.array_equal(f["particles"][name][()], np.asarray(p.array(name)))
            assert np.array_equal(f["particles/radius"][()][:, 0], np.asarray(p.radius))
            assert np.array_equal(f["particles/material"][()], np.asarray(p.material))
            assert np.array_equal(f["particles/id"][()], np.asarray(p.ids))
            tool = s.surface("tool")
            t = f.attrs["time"]
            assert np.array_equal(f["surfaces/tool/nodes"][()], tool.positions(t))
            assert np.array_equal(f["surfaces/tool/tris"][()], np.asarray(tool.tris))
            surface_fields = [n for n in s.fields if s.field_info(n)["location"] == "surface"]
            assert "contact_force_slip" in surface_fields     # the DEM's wear inputs
            for name in surface_fields:
                got = f["surfaces/tool/fields"][name][()]
                assert np.array_equal(got.reshape(np.shape(s.field(name))),
                                      np.asarray(s.field(name)))
            # the grains moved (a real run, not the initial state written again)
            with h5py.File(tmp_path / files[0], "r") as f0:
                assert not np.array_equal(f0["particles/position"][()],
                                          f["particles/position"][()])
    members = _index_members(tmp_path / "run.xdmf")
    assert [m[0] for m in members] == [_clock(k) for k in steps]   # %.17g: exact round trip
    for t, items in members:
        for fname, dset, dims, ntype, prec in items:
            with h5py.File(tmp_path / fname, "r") as f:
                assert dset in f, (fname, dset)
                d = f[dset]
                assert d.shape == dims, (fname, dset)
                assert d.dtype.kind == ("f" if ntype == "Float" else "i")
                assert d.dtype.itemsize == prec


@needs_dem
def test_restart_continues_without_duplicates(tmp_path):
    prefix = tmp_path / "run"
    with _scene(prefix) as s:
        s.setup()
        s.run(4)
        s.checkpoint(tmp_path / "ck.h5")
        s.run(STEPS - 4)
    reference = (tmp_path / "run.xdmf").read_text()
    with h5py.File(tmp_path / "run_000004.h5", "r") as f:
        want = f["particles/position"][()]
    with pywear.Scene.load(tmp_path / "ck.h5") as r:
        r.setup()
        assert len(_index_members(tmp_path / "run.xdmf")) == 2   # cut back to the checkpoint's
        r.run(STEPS - 4)
    times = [m[0] for m in _index_members(tmp_path / "run.xdmf")]
    assert times == sorted(set(times)) and len(times) == 5
    assert (tmp_path / "run.xdmf").read_text() == reference
    with h5py.File(tmp_path / "run_000004.h5", "r") as f:
        # the DEM restarts bit-identically (issue #5), so the snapshot does too
        assert np.array_equal(f["particles/position"][()], want)


@pytest.mark.parametrize("params, error, words", [
    ({"interval": -1.0}, pywear.RangeError, ["interval", "-1", "allowed [0, 1e+12] s"]),
    ({"interval": float("inf")}, pywear.RangeError, ["interval", "inf", "1e+12] s"]),
    ({}, pywear.RangeError, ["interval = 0 s and every = 0 steps", "(0, 1e+12] s",
                              "[1, 1000000000] steps"]),
    ({"interval": 1.0, "every": 3}, pywear.RangeError, ["set exactly one"]),
    ({"every": 2.5}, pywear.WearError, ["every"]),
])
def test_bad_parameters_refused(tmp_path, params, error, words):
    with pywear.Scene() as s:
        s.add_field("t", "K", "particle")      # a time effect, so interval is usable
        s.add_effect("decay", field="t")
        try:
            s.add_effect("snap", "snapshot", output=str(tmp_path / "x"), **params)
        except pywear.WearError as exc:   # a wrong type is refused when set
            assert isinstance(exc, error)
            message = str(exc)
        else:
            with pytest.raises(error) as info:
                s.setup()
            message = str(info.value)
        for w in words:
            assert w in message, message


def test_show_reads_meta_without_h5py(tmp_path, demo_text, subprocess_env):
    out = tmp_path / "out.h5"
    with pywear.Scene.from_toml(demo_text) as s:
        s.setup()
        s.run(2)
        s.save(out)
    # the line `show` printed when it read /meta with h5py (the code it replaces)
    with h5py.File(out, "r") as f:
        attrs = {k: f["meta"].attrs[k].decode() for k in
                 ("wear_version", "hdf5_version", "format", "kind") if k in f["meta"].attrs}
    expected = "meta: " + ", ".join(f"{k} {v}" for k, v in attrs.items())
    # h5py made unimportable in the child: show must not need it
    code = ("import sys; sys.modules['h5py'] = None; from pywear.cli import main; "
            f"sys.exit(main(['show', {str(out)!r}]))")
    r = subprocess.run([sys.executable, "-c", code], env=subprocess_env, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert expected in r.stdout.splitlines()


# Run by ParaView's own Python: open the index with the Xdmf3 reader (the one ParaView picks
# for .xdmf), go to the last time and print, as JSON, the times and every block's name, point
# and cell counts, array names and point coordinates.
_PARAVIEW_SCRIPT = r"""
import json, sys
from paraview import servermanager
from paraview.simple import Xdmf3ReaderT
r = Xdmf3ReaderT(FileName=[sys.argv[1]])
r.UpdatePipelineInformation()
times = list(r.TimestepValues)
r.UpdatePipeline(times[-1])
data = servermanager.Fetch(r)
blocks = {}
it = data.NewIterator()
it.InitTraversal()
while not it.IsDoneWithTraversal():
    b = it.GetCurrentDataObject()
    name = it.GetCurrentMetaData().Get(data.NAME())
    pts = b.GetPoints().GetData()
    blocks[name] = {
        "points": [list(pts.GetTuple(i)) for i in range(b.GetNumberOfPoints())],
        "cells": b.GetNumberOfCells(),
        "point_arrays": sorted(b.GetPointData().GetArrayName(i)
                               for i in range(b.GetPointData().GetNumberOfArrays())),
        "cell_arrays": sorted(b.GetCellData().GetArrayName(i)
                              for i in range(b.GetCellData().GetNumberOfArrays())),
    }
    it.GoToNextItem()
print("RESULT " + json.dumps({"times": times, "blocks": blocks}))
"""


@needs_dem
@pytest.mark.skipif(not __import__("shutil").which("pvpython"), reason="ParaView not installed")
def test_paraview_opens_the_series(tmp_path):
    import json
    prefix = tmp_path / "run"
    with _scene(prefix) as s:
        s.setup()
        s.run(STEPS)
        surface_fields = sorted(n for n in s.fields if s.field_info(n)["location"] == "surface")
    script = tmp_path / "open.py"
    script.write_text(_PARAVIEW_SCRIPT)
    r = subprocess.run(["pvpython", "--force-offscreen-rendering", str(script),
                        str(tmp_path / "run.xdmf")], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    line = [ln for ln in r.stdout.splitlines() if ln.startswith("RESULT ")]
    assert line, r.stdout + r.stderr
    got = json.loads(line[0][len("RESULT "):])
    assert got["times"] == [_clock(k) for k in (0, 3, 5, 8, 10)]
    blocks = {name.split("[")[0]: b for name, b in got["blocks"].items()}   # "particles[4]"
    assert sorted(blocks) == ["particles", "tool"]
    with h5py.File(tmp_path / "run_000004.h5", "r") as f:
        # json carries doubles by repr: what ParaView holds, bit for bit
        assert np.array_equal(np.array(blocks["particles"]["points"]),
                              f["particles/position"][()])
        assert np.array_equal(np.array(blocks["tool"]["points"]), f["surfaces/tool/nodes"][()])
    assert blocks["particles"]["cells"] == 125 and blocks["tool"]["cells"] == 2
    assert blocks["particles"]["point_arrays"] == sorted(
        ["velocity", "omega", "force", "torque", "radius", "mass", "material", "id"])
    assert blocks["tool"]["cell_arrays"] == sorted(["region"] + surface_fields)


def test_scene_file_every_steps(tmp_path, demo_text, monkeypatch):
    """From a scene file, with an integer interval (TOML integer for a real parameter) on the
    demo's decay clock (1 s per step): snapshots at 0, 4, 8 and 12 s of 12 steps."""
    monkeypatch.chdir(tmp_path)      # output is relative to the working directory
    text = demo_text + '\n[effects.snapshot]\noutput = "snaps"\ninterval = 4\n'
    with pywear.Scene.from_toml(text) as s:
        s.particles.add(np.zeros((3, 3)), np.full(3, 1e-3))
        s.setup()
        s.run(12)
    members = _index_members_any(tmp_path / "snaps.xdmf")
    assert [t for t, _ in members] == [0.0, 4.0, 8.0, 12.0]   # sums of 1.0: exact
    assert sorted(p.name for p in tmp_path.glob("snaps_*.h5")) == [
        f"snaps_{k:06d}.h5" for k in range(4)]


def _index_members_any(xdmf_path):
    root = ET.parse(xdmf_path).getroot()
    series = root.find("Domain/Grid")
    return [(float(m.find("Time").get("Value")), m) for m in series.findall("Grid")]
