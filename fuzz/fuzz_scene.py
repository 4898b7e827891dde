#!/usr/bin/env python3
"""Atheris target: bytes as scene-file TOML through pywear's scene reader, setup and a step.

    pip install atheris
    PYTHONPATH=build python fuzz/fuzz_scene.py [CORPUS_DIR] -max_total_time=120

Only pywear.WearError and the ValueError family count as a correct answer to bad input;
anything else (TypeError, AttributeError, RecursionError, ...) or a crash of the process is a
finding.  With no corpus directory a temporary one is seeded from built-in scenes and the
repository's data/scenes/*.toml, and a dictionary of scene-file tokens is passed to libFuzzer.

Bounds kept by the harness, not by pywear (they are resource limits, not validity rules):
meshes of more than MAX_CELLS cells are skipped, and [mesh] kind = "file" only reads the
sample mesh in the harness's own directory, so the fuzzer cannot make it read /dev/zero.
"""

import glob
import os
import sys
import tempfile

import atheris

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MAX_CELLS = 2000

# The plugin and data paths of the build tree on PYTHONPATH, unless set already.
for _entry in sys.path:
    if _entry and glob.glob(os.path.join(_entry, "pywear", "_wear_cffi*.so")):
        os.environ.setdefault("WEAR_PLUGIN_PATH", os.pathsep.join(
            os.path.join(_entry, "plugins", n) for n in ("probe", "fill", "decay")))
        break
os.environ.setdefault("WEAR_DATA_PATH", os.path.join(TOP, "data"))

# tomllib is instrumented too, so that coverage guides the fuzzer through TOML syntax.
for _name in [m for m in sys.modules if m == "tomllib" or m.startswith("tomllib.")]:
    del sys.modules[_name]
with atheris.instrument_imports(include=["pywear", "tomllib"]):
    import tomllib
    import pywear
    from pywear import scenefile

WORK = tempfile.mkdtemp(prefix="fuzz-scene-")
SAMPLE = os.path.join(WORK, "part.vtu")
pywear.Mesh.box([0, 0, 0], [1, 1, 1], 1).to_meshio().write(SAMPLE)

SEEDS = [
    b'[scene]\nname = "demo"\nsteps = 3\n\n[mesh]\nkind = "box"\nlo = [0.0, 0.0, 0.0]\n'
    b'hi = [0.1, 0.02, 0.01]\nn = [2, 1, 1]\n\n[effects.fill]\nfield = "temperature"\n'
    b'unit = "K"\nvalue = 1123.15\n\n[effects.decay]\ntau = 20.0\ntarget = 293.15\ndt = 1.0\n'
    b'\n[effects.probe]\nfields = "temperature"\n',
    b'[mesh]\nkind = "cylinder"\nradius = 0.01\nlength = 0.02\nnr = 1\nnz = 1\norder = 2\n'
    b'[effects.fill]\nfield = "hardness"\nlocation = "element"\ngradient = [1, 2, 3]\nvalue = 1\n',
    b'[mesh]\nkind = "file"\npath = "part.vtu"\n[effects."probe.tip"]\nfields = "t"\n'
    b'[effects.fill]\nfield = "t"\n',
    b'[materials]\nsteel = "25CrMo4"\nsoil = ["seed001_soil"]\n[effects.dem]\n',
    b'[scene]\nsteps = 1\n[effects.x]\nplugin = "decay"\nfield = "f"\ntau = 0.0\n',
]

DICT_TOKENS = ["[scene]", "[mesh]", "[materials]", "[effects.", "[effects.\"", "plugin",
               "kind", "box", "cylinder", "file", "path", "lo", "hi", "n", "order", "radius",
               "length", "nr", "nz", "steps", "name", "output", "regions", "fill", "decay",
               "probe", "dem", "quench", "field", "fields", "unit", "location", "node",
               "element", "face", "value", "gradient", "tau", "target", "dt", "series",
               "steel", "soil", "quenchant", "abrasive", "25CrMo4", "seed001_soil", "water",
               "part.vtu", "true", "false", "inf", "nan", "-0.0", "1e308", "= ", "\"", "'''",
               "[[", "]]", "{", "}", ",", "\\u0000"]

ACCEPTED = (pywear.WearError, ValueError)


def _too_big(data):
    """Resource bound on generated meshes and mesh files (see the module docstring)."""
    mesh = data.get("mesh") if isinstance(data, dict) else None
    if not isinstance(mesh, dict):
        return False
    kind = mesh.get("kind")
    order = mesh.get("order", 1)
    factor = 8 if order == 2 else 1
    if kind == "box":
        n = mesh.get("n")
        n = [n] * 3 if isinstance(n, int) else n
        if isinstance(n, list) and all(isinstance(x, int) for x in n):
            cells = 1
            for x in n:
                cells *= max(abs(x), 1)
            return cells * factor > MAX_CELLS
    if kind == "cylinder":
        nr, nz = mesh.get("nr"), mesh.get("nz")
        if isinstance(nr, int) and isinstance(nz, int):
            return abs(nr) ** 2 * abs(nz) * 6 * factor > MAX_CELLS
    if kind == "file":
        path = mesh.get("path")
        return not (isinstance(path, str) and os.path.normpath(path) == "part.vtu")
    return False


def TestOneInput(data):
    try:
        parsed = tomllib.loads(data.decode("utf-8"))
    except Exception:
        parsed = None                      # invalid input: pywear must reject it too
    if parsed is not None and _too_big(parsed):
        return
    scene = None
    try:
        scene = scenefile.load_text(data, base_dir=WORK)
        scene.setup()
        scene.step()
    except ACCEPTED:
        pass
    finally:
        if scene is not None:
            scene.close()


def main():
    args = list(sys.argv)
    if not any(not a.startswith("-") for a in args[1:]):
        corpus = tempfile.mkdtemp(prefix="fuzz-scene-corpus-")
        seeds = list(SEEDS)
        for path in glob.glob(os.path.join(TOP, "data", "scenes", "*.toml")):
            with open(path, "rb") as f:
                seeds.append(f.read())
        for i, seed in enumerate(seeds):
            with open(os.path.join(corpus, f"seed{i:03d}.toml"), "wb") as f:
                f.write(seed)
        args.append(corpus)
    if not any(a.startswith("-dict=") for a in args):
        dict_path = os.path.join(WORK, "scene.dict")
        with open(dict_path, "w") as f:
            for tok in DICT_TOKENS:
                f.write('"' + tok.replace("\\", "\\\\").replace('"', '\\"') + '"\n')
        args.append("-dict=" + dict_path)
    if not any(a.startswith("-max_len=") for a in args):
        args.append("-max_len=4096")
    atheris.Setup(args, TestOneInput)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
