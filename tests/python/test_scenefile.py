"""Scene files: structure errors raised in Python, parameter errors from the C validation,
relative paths."""

import os

import numpy as np
import pytest

import pywear
from conftest import DEMO, analytic_temperature


def with_effect(extra):
    return DEMO + "\n" + extra


def test_scene_text_is_stored(demo_text):
    with pywear.Scene.from_toml(demo_text) as scene:
        assert scene.text == demo_text
        assert scene.meta["name"] == "demo"
        assert sorted(e.name for e in scene.effects) == ["decay", "fill", "probe"]


def test_demo_file_in_data(tmp_path):
    path = os.path.join(os.environ["WEAR_DATA_PATH"], "scenes", "demo.toml")
    if not os.path.exists(path):
        pytest.skip(f"{path} not written yet")
    with pywear.Scene.from_toml(path) as scene:
        scene.run(scene.meta["steps"])
        np.testing.assert_allclose(scene.field("temperature"),
                                   analytic_temperature(scene.meta["steps"]), rtol=1e-12)


def test_malformed_toml_reports_line_and_column():
    text = '[scene]\nname = "x"\nsteps = = 3\n'
    with pytest.raises(pywear.FormatError) as info:
        pywear.Scene.from_toml(text)
    assert info.value.lineno == 3 and info.value.colno is not None
    assert "line 3" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_unknown_table_and_keys_name_the_closest():
    with pytest.raises(pywear.UnknownKeyError, match=r"unknown table 'efects'.*did you mean 'effects'"):
        pywear.Scene.from_toml(DEMO.replace("[effects.probe]", "[efects.probe]"))
    with pytest.raises(pywear.UnknownKeyError, match=r"'stesp'.*did you mean 'steps'"):
        pywear.Scene.from_toml(DEMO.replace("steps = 20", "stesp = 20"))
    with pytest.raises(pywear.UnknownKeyError, match=r"'hii'.*did you mean 'hi'"):
        pywear.Scene.from_toml(DEMO.replace("hi = ", "hii = "))
    with pytest.raises(pywear.UnknownKeyError, match=r"mesh kind 'bx'.*did you mean 'box'"):
        pywear.Scene.from_toml(DEMO.replace('kind = "box"', 'kind = "bx"'))
    with pytest.raises(ValueError):    # every structural error is also a ValueError
        pywear.Scene.from_toml(DEMO.replace('n = [4, 2, 1]', 'n = "four"'))


def test_not_built_plugin(unbuilt_plugin):
    scene = pywear.Scene.from_toml(with_effect(f"[effects.{unbuilt_plugin}]\n"))
    with pytest.raises(pywear.NotBuiltError, match="not built"):
        scene.setup()
    assert unbuilt_plugin not in scene.loaded_plugins


def test_unknown_plugin():
    scene = pywear.Scene.from_toml(with_effect('[effects.extra]\nplugin = "nosuch"\n'))
    # libwear reports an unknown plugin as an unknown name (WEAR_ERR_KEY), with the path
    # it searched.
    with pytest.raises(pywear.WearError, match=r"unknown plugin 'nosuch'.*wear-nosuch\.so"):
        scene.setup()


def test_unknown_parameter_names_the_closest_known():
    scene = pywear.Scene.from_toml(DEMO.replace("tau = 20.0", "tua = 20.0"))
    with pytest.raises(pywear.UnknownKeyError, match=r"unknown parameter 'tua'; did you mean 'tau'"):
        scene.setup()


def test_out_of_range_gives_range_and_unit():
    scene = pywear.Scene.from_toml(DEMO.replace("tau = 20.0", "tau = -1.0"))
    with pytest.raises(pywear.RangeError) as info:
        scene.setup()
    msg = str(info.value)
    assert "tau = -1 s" in msg and "(0, 1e+12] s" in msg


def test_wrong_parameter_type():
    scene = pywear.Scene.from_toml(DEMO.replace("tau = 20.0", 'tau = "long"'))
    with pytest.raises(pywear.ArgumentError, match="tau must be a real number in s"):
        scene.setup()
    with pytest.raises(pywear.ArgumentError, match="unsupported type"):
        pywear.Scene.from_toml(DEMO.replace("tau = 20.0", "tau = 1979-05-27"))


def test_dotted_instances():
    text = with_effect('[effects.probe.tip]\nfields = "temperature"\nseries = "tip"\n'
                       '[effects."probe.heel"]\nfields = "temperature"\nseries = "heel"\n')
    with pywear.Scene.from_toml(text) as scene:
        assert {e.name: e.plugin for e in scene.effects}["probe.tip"] == "probe"
        scene.run(2)
        assert {"probe", "tip", "heel"} <= set(scene.series_names)
        assert len(scene.series("tip")["step"]) == 2


def write_mesh(path):
    box = pywear.Mesh.box([0, 0, 0], [0.2, 0.1, 0.1], (2, 1, 1))
    box.to_meshio().write(path)
    return box


def test_mesh_file_relative_to_scene_file(tmp_path, monkeypatch):
    sub = tmp_path / "case"
    sub.mkdir()
    box = write_mesh(sub / "part.vtu")
    text = DEMO.replace('kind = "box"\nlo = [0.0, 0.0, 0.0]\nhi = [0.1, 0.02, 0.01]\nn = [4, 2, 1]',
                        'kind = "file"\npath = "part.vtu"')
    assert 'path = "part.vtu"' in text
    (sub / "scene.toml").write_text(text)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    with pywear.Scene.from_toml(sub / "scene.toml") as scene:
        assert scene.mesh.node_count == box.node_count
        assert scene.mesh.volume() == pytest.approx(0.2 * 0.1 * 0.1, rel=1e-12)
        assert scene.source == str(sub / "scene.toml")
        scene.run(1)
    # also found through a relative path to the scene file
    monkeypatch.chdir(tmp_path)
    with pywear.Scene.from_toml(os.path.join("case", "scene.toml")) as scene:
        assert scene.mesh.node_count == box.node_count


def test_missing_mesh_file_names_the_path(tmp_path):
    (tmp_path / "scene.toml").write_text('[mesh]\nkind = "file"\npath = "nope/part.msh"\n')
    with pytest.raises(pywear.WearIOError) as info:
        pywear.Scene.from_toml(tmp_path / "scene.toml")
    assert str(tmp_path / "nope" / "part.msh") in str(info.value)
    assert isinstance(info.value, OSError)


def test_missing_scene_file(tmp_path):
    with pytest.raises(pywear.WearIOError, match="cannot read scene file .*absent.toml"):
        pywear.Scene.from_toml(tmp_path / "absent.toml")


def test_bad_mesh_file_is_a_format_error(tmp_path):
    (tmp_path / "bad.vtu").write_text("this is not xml")
    (tmp_path / "scene.toml").write_text('[mesh]\nkind = "file"\npath = "bad.vtu"\n')
    with pytest.raises(pywear.FormatError, match="bad.vtu"):
        pywear.Scene.from_toml(tmp_path / "scene.toml")


def test_mesh_generator_error_names_the_file():
    with pytest.raises(pywear.RangeError, match=r"<scene text>: \[mesh\].*lo < hi"):
        pywear.Scene.from_toml(DEMO.replace("hi = [0.1, 0.02, 0.01]", "hi = [-0.1, 0.02, 0.01]"))


def test_deep_nesting_is_a_format_error():
    with pytest.raises(pywear.FormatError):
        pywear.Scene.from_toml("x = " + "[" * 5000 + "]" * 5000)


def test_materials_table():
    path = os.path.join(os.environ["WEAR_DATA_PATH"], "materials", "steel", "25CrMo4.toml")
    if not os.path.exists(path):
        pytest.skip(f"{path} not written yet")
    with pywear.Scene.from_toml(DEMO + '\n[materials]\nsteel = "25CrMo4"\n') as scene:
        assert "25CrMo4" in scene.materials
    with pytest.raises(pywear.UnknownKeyError, match="did you mean 'steel'"):
        pywear.Scene.from_toml('[materials]\nsteal = "25CrMo4"\n')
    with pytest.raises(pywear.WearError, match=r"\[materials\] steel = 'nosuch'"):
        pywear.Scene.from_toml('[materials]\nsteel = "nosuch"\n')
