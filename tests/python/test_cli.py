"""The pywear command, run as `python -m pywear` in a subprocess."""

import subprocess
import sys

import numpy as np
import pytest

from conftest import DEMO, analytic_temperature


def pywear_cmd(args, env, cwd=None):
    return subprocess.run([sys.executable, "-m", "pywear", *args], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=120)


def test_run_and_show(tmp_path, subprocess_env):
    scene = tmp_path / "demo.toml"
    scene.write_text(DEMO)
    out = tmp_path / "out.h5"
    r = pywear_cmd(["run", str(scene), "-o", str(out), "--steps", "12"], subprocess_env)
    assert r.returncode == 0, r.stderr
    assert out.exists() and (tmp_path / "out.xdmf").exists()
    assert "12/12" in r.stderr                       # the tqdm bar goes to stderr
    import pywear
    with pywear.Scene.load(out) as back:
        assert back.step_count == 12
        np.testing.assert_allclose(back.field("temperature"), analytic_temperature(12),
                                   rtol=1e-12)
    r = pywear_cmd(["show", str(out)], subprocess_env)
    assert r.returncode == 0, r.stderr
    assert "temperature [K] node shape (30,)" in r.stdout      # (4+1)(2+1)(1+1) nodes
    assert "probe: 12 rows" in r.stdout
    assert "wear_version " + pywear.__version__ in r.stdout
    t = analytic_temperature(12)
    assert f"min {t:.6g} max {t:.6g}" in r.stdout


def test_run_uses_scene_steps_and_output(tmp_path, subprocess_env):
    (tmp_path / "demo.toml").write_text(DEMO.replace('name = "demo"',
                                                     'name = "demo"\noutput = "res.h5"'))
    r = pywear_cmd(["run", "demo.toml", "--no-progress"], subprocess_env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "20 steps" in r.stdout and (tmp_path / "res.h5").exists()
    assert "step/s" not in r.stderr                 # --no-progress


def test_plugins(subprocess_env, unbuilt_plugin):
    r = pywear_cmd(["plugins"], subprocess_env)
    assert r.returncode == 0, r.stderr
    lines = {line.split()[0]: line for line in r.stdout.splitlines()}
    assert "built" in lines["probe"] and "requires=@fields" in lines["probe"]
    assert "provides=@field" in lines["fill"]
    assert "not built" in lines[unbuilt_plugin]


@pytest.mark.parametrize("bad, message", [
    ("[scene]\nstesp = 3\n", "did you mean 'steps'"),
    ("[scene\n", "invalid TOML"),
    (DEMO.replace("tau = 20.0", "tau = 0.0"), "(0, 1e+12] s"),
])
def test_bad_scene_exits_2(tmp_path, subprocess_env, bad, message):
    (tmp_path / "bad.toml").write_text(bad)
    r = pywear_cmd(["run", str(tmp_path / "bad.toml"), "-o", str(tmp_path / "x.h5"),
                    "--steps", "1"], subprocess_env)
    assert r.returncode == 2
    assert message in r.stderr and r.stderr.startswith("pywear: error:")
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "x.h5").exists()


def test_unbuilt_plugin_exits_2(tmp_path, subprocess_env, unbuilt_plugin):
    (tmp_path / "bad.toml").write_text(f"[effects.{unbuilt_plugin}]\n")
    r = pywear_cmd(["run", str(tmp_path / "bad.toml"), "-o", str(tmp_path / "x.h5"),
                    "--steps", "1"], subprocess_env)
    assert r.returncode == 2 and "not built" in r.stderr
    assert not (tmp_path / "x.h5").exists()


def test_show_missing_file(tmp_path, subprocess_env):
    r = pywear_cmd(["show", str(tmp_path / "none.h5")], subprocess_env)
    assert r.returncode == 2 and "none.h5" in r.stderr
