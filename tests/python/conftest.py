"""Shared fixtures.  `meson test pytest` sets PYTHONPATH, WEAR_PLUGIN_PATH and WEAR_DATA_PATH
(tests/meson.build); when pytest is run by hand with only PYTHONPATH=<build>, the last two are
derived from the build directory here, before the library reads them."""

import glob
import os
import pathlib
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _build_root():
    for entry in sys.path:
        if entry and glob.glob(os.path.join(entry, "pywear", "_wear_cffi*.so")):
            return pathlib.Path(entry)
    return None


_build = _build_root()
if "WEAR_PLUGIN_PATH" not in os.environ and _build is not None:
    os.environ["WEAR_PLUGIN_PATH"] = os.pathsep.join(
        str(_build / "plugins" / name) for name in ("probe", "fill", "decay", "snapshot"))
os.environ.setdefault("WEAR_DATA_PATH", str(REPO / "data"))

import pywear  # noqa: E402  (after the environment is complete)

# The demo of the brief: fill 1123.15 K, decay towards 293.15 K with tau = 20 s, dt = 1 s,
# probe the temperature.  After n steps T = 293.15 + 830 exp(-n / 20) at every node.
DEMO = """\
[scene]
name = "demo"
steps = 20

[mesh]
kind = "box"
lo = [0.0, 0.0, 0.0]
hi = [0.1, 0.02, 0.01]
n = [4, 2, 1]

[effects.fill]
field = "temperature"
unit = "K"
value = 1123.15

[effects.decay]
field = "temperature"
tau = 20.0
target = 293.15
dt = 1.0

[effects.probe]
fields = "temperature"
"""


def analytic_temperature(n):
    import math
    return 293.15 + 830.0 * math.exp(-n / 20.0)


@pytest.fixture
def demo_text():
    return DEMO


@pytest.fixture
def demo_scene():
    scene = pywear.Scene.from_toml(DEMO)
    yield scene
    if not scene.closed:
        scene.close()


@pytest.fixture
def subprocess_env():
    """Environment for a child Python that imports pywear from this build."""
    env = dict(os.environ)
    paths = [p for p in sys.path if p and glob.glob(os.path.join(p, "pywear", "_wear_cffi*.so"))]
    env["PYTHONPATH"] = os.pathsep.join(paths + [env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return env


@pytest.fixture
def unbuilt_plugin():
    """The name of a known plugin this build leaves out (its 'not built' answer is what the
    test checks); skipped in a configuration that builds every known plugin."""
    import pywear
    for info in pywear.registry.scan():
        if not info.built:
            return info.name
    pytest.skip("every known plugin is built in this configuration")
