"""Scene files: TOML read with tomllib (data only; nothing in a scene file is executed).

    [scene]
    name = "demo"
    steps = 20
    output = "demo.h5"            # optional; relative to the current directory

    [mesh]                        # optional
    kind = "box"                  # lo, hi (m), n (cells: one int or three), order (1 or 2)
    lo = [0.0, 0.0, 0.0]
    hi = [0.1, 0.02, 0.02]
    n = [10, 2, 2]
    #   kind = "cylinder": radius, length (m), nr, nz, order
    #   kind = "file": path (read with meshio, relative to the scene file), optional
    #   [mesh.regions] table naming region tags: 1 = "tip"

    [materials]                   # kind = name (or a list of names)
    steel = "25CrMo4"

    [effects.fill]                # the plugin is the instance name before a '.', or plugin =
    field = "temperature"
    value = 1123.15

    [effects."probe.tip"]         # instance "probe.tip" of plugin "probe"
    fields = "temperature"

Parameter values go to the plugin by TOML type (bool, integer, float, string; an array of
scalars becomes comma-separated text) and are validated by the library at setup.  Structural
errors are raised here, naming the file: malformed TOML (FormatError with line and column), an
unknown table or key (UnknownKeyError naming the closest known one), a wrong type
(ArgumentError), a mesh file that does not exist (WearIOError naming the resolved path).
"""

import contextlib
import difflib
import io
import os
import re
import tomllib

from .errors import (ArgumentError, FormatError, UnknownKeyError, WearError, WearIOError,
                     error_for_status)
from .materials import KINDS, load as load_material
from .mesh import Mesh
from .scene import Scene

__all__ = ["load", "load_file", "load_text", "parse", "TABLES", "SCENE_KEYS", "MESH_KEYS"]

TABLES = ("scene", "mesh", "materials", "effects")
SCENE_KEYS = ("name", "steps", "output")
MESH_KEYS = {
    "box": ("kind", "lo", "hi", "n", "order"),
    "cylinder": ("kind", "radius", "length", "nr", "nz", "order"),
    "file": ("kind", "path", "regions"),
}
_MESH_REQUIRED = {"box": ("lo", "hi", "n"), "cylinder": ("radius", "length", "nr", "nz"),
                  "file": ("path",)}


def _closest(key, known):
    match = difflib.get_close_matches(str(key), list(known), n=1, cutoff=0.0)
    return match[0] if match else None


def _unknown(origin, what, key, known, where=""):
    hint = _closest(key, known)
    text = f"{origin}: unknown {what} {key!r}{where}"
    if hint is not None:
        text += f" (did you mean {hint!r}?"
        text += f" known: {', '.join(known)})"
    return UnknownKeyError(text)


def _with_prefix(prefix, exc):
    """The same kind of WearError with prefix added to its message."""
    new = error_for_status(exc.status)(f"{prefix}: {exc.message}", exc.status)
    return new


class _Reader:
    def __init__(self, origin, base_dir):
        self.origin = origin
        self.base_dir = base_dir

    # ---- value checks -------------------------------------------------------------------------
    def fail(self, where, text):
        return ArgumentError(f"{self.origin}: {where}: {text}")

    def number(self, value, where):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(where, f"expected a number, got {type(value).__name__} {value!r}")
        value = float(value)
        if value != value or value in (float("inf"), float("-inf")):
            raise self.fail(where, f"expected a finite number, got {value}")
        return value

    def integer(self, value, where, minimum=None):
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(where, f"expected an integer, got {type(value).__name__} {value!r}")
        if minimum is not None and value < minimum:
            raise self.fail(where, f"must be >= {minimum}, got {value}")
        if value > 2 ** 31 - 1:
            raise self.fail(where, f"{value} is too large")
        return value

    def string(self, value, where):
        if not isinstance(value, str):
            raise self.fail(where, f"expected a string, got {type(value).__name__} {value!r}")
        return value

    def table(self, value, where):
        if not isinstance(value, dict):
            raise self.fail(where, f"expected a table, got {type(value).__name__} {value!r}")
        return value

    def vec3(self, value, where, integer=False):
        if not integer or not isinstance(value, int) or isinstance(value, bool):
            if not isinstance(value, list) or len(value) != 3:
                raise self.fail(where, f"expected 3 {'integers' if integer else 'numbers'}, got {value!r}")
        else:
            value = [value] * 3
        if integer:
            return [self.integer(v, where, minimum=1) for v in value]
        return [self.number(v, where) for v in value]

    def keys(self, table, known, where):
        for key in table:
            if key not in known:
                raise _unknown(self.origin, "key", key, known, where)

    # ---- sections ----------------------------------------------------------------------------
    def scene_meta(self, data):
        meta = {}
        table = self.table(data.get("scene", {}), "[scene]")
        self.keys(table, SCENE_KEYS, " in [scene]")
        if "name" in table:
            meta["name"] = self.string(table["name"], "[scene] name")
        if "steps" in table:
            meta["steps"] = self.integer(table["steps"], "[scene] steps", minimum=0)
        if "output" in table:
            meta["output"] = self.string(table["output"], "[scene] output")
        return meta

    def mesh(self, table):
        table = self.table(table, "[mesh]")
        if "kind" not in table:
            raise self.fail("[mesh]", "missing 'kind' (one of " + ", ".join(MESH_KEYS) + ")")
        kind = self.string(table["kind"], "[mesh] kind")
        if kind not in MESH_KEYS:
            raise _unknown(self.origin, "mesh kind", kind, list(MESH_KEYS))
        self.keys(table, MESH_KEYS[kind], f" in [mesh] (kind = {kind!r})")
        for key in _MESH_REQUIRED[kind]:
            if key not in table:
                raise self.fail("[mesh]", f"kind = {kind!r} needs {key!r}")
        order = self.integer(table.get("order", 1), "[mesh] order")
        try:
            if kind == "box":
                return Mesh.box(self.vec3(table["lo"], "[mesh] lo"),
                                self.vec3(table["hi"], "[mesh] hi"),
                                self.vec3(table["n"], "[mesh] n", integer=True), order)
            if kind == "cylinder":
                return Mesh.cylinder(self.number(table["radius"], "[mesh] radius"),
                                     self.number(table["length"], "[mesh] length"),
                                     self.integer(table["nr"], "[mesh] nr"),
                                     self.integer(table["nz"], "[mesh] nz"), order)
            return self.mesh_file(table)
        except WearError as exc:
            if exc.message.startswith(self.origin):
                raise
            raise _with_prefix(f"{self.origin}: [mesh]", exc) from None

    def mesh_file(self, table):
        rel = self.string(table["path"], "[mesh] path")
        if "\0" in rel:
            raise self.fail("[mesh] path", "contains a NUL character")
        path = os.path.normpath(os.path.join(self.base_dir, os.path.expanduser(rel)))
        names = {}
        if "regions" in table:
            for tag, name in self.table(table["regions"], "[mesh.regions]").items():
                try:
                    names[int(tag)] = self.string(name, f"[mesh.regions] {tag}")
                except ValueError:
                    raise self.fail("[mesh.regions]", f"keys are integer region tags, got {tag!r}") from None
        if not os.path.isfile(path):
            why = "is not a file" if os.path.exists(path) else "does not exist"
            raise WearIOError(f"{self.origin}: [mesh] path = {rel!r}: mesh file {path} {why}")
        import meshio
        chatter = io.StringIO()
        try:
            # meshio prints on failure and may even call sys.exit(): keep both in here.
            with contextlib.redirect_stdout(chatter), contextlib.redirect_stderr(chatter):
                m = meshio.read(path)
        except OSError as exc:
            raise WearIOError(f"{self.origin}: [mesh] cannot read mesh file {path}: {exc}") from None
        except (Exception, SystemExit) as exc:  # meshio raises many kinds on a malformed file
            detail = " ".join(chatter.getvalue().split()) or f"{type(exc).__name__}: {exc}"
            raise FormatError(f"{self.origin}: [mesh] cannot read mesh file {path}: "
                              f"{detail}") from None
        return Mesh.from_meshio(m, region_names=names or None)

    def materials(self, scene, table):
        table = self.table(table, "[materials]")
        for kind, names in table.items():
            if kind not in KINDS:
                raise _unknown(self.origin, "material kind", kind, KINDS, " in [materials]")
            if isinstance(names, str):
                names = [names]
            if not isinstance(names, list):
                raise self.fail(f"[materials] {kind}", f"expected a name or a list of names, got {names!r}")
            for name in names:
                name = self.string(name, f"[materials] {kind}")
                try:
                    scene.add_material(load_material(kind, name))
                except WearError as exc:
                    raise _with_prefix(f"{self.origin}: [materials] {kind} = {name!r}", exc) from None

    def effects(self, scene, table):
        table = self.table(table, "[effects]")
        for instance, params in self._flatten_effects(table, ""):
            params = dict(params)
            plugin = params.pop("plugin", None)
            where = f"[effects.{instance}]"
            if plugin is not None:
                plugin = self.string(plugin, f"{where} plugin")
            try:
                effect = scene.add_effect(instance, plugin)
                for key, value in params.items():
                    effect.set_param(key, value)
            except WearError as exc:
                raise _with_prefix(f"{self.origin}: {where}", exc) from None

    def _flatten_effects(self, table, prefix):
        """(instance, params) pairs; nested tables are dotted instances ([effects.probe.tip]
        is instance "probe.tip")."""
        for name, value in table.items():
            instance = prefix + name
            if not name:
                raise self.fail("[effects]", "an effect instance needs a name")
            if not isinstance(value, dict):
                raise self.fail(f"[effects] {instance}",
                                f"expected a table [effects.{instance}], got {value!r}")
            params = {k: v for k, v in value.items() if not isinstance(v, dict)}
            subs = {k: v for k, v in value.items() if isinstance(v, dict)}
            if params or not subs:
                yield instance, params
            if subs:
                yield from self._flatten_effects(subs, instance + ".")


def parse(text, origin="<scene text>"):
    """The TOML of a scene file as a dict (FormatError with line and column on bad TOML)."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc)
        m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
        lineno, colno = (int(m.group(1)), int(m.group(2))) if m else (None, None)
        raise FormatError(f"{origin}: invalid TOML: {msg}", lineno=lineno, colno=colno) from None
    except RecursionError:
        raise FormatError(f"{origin}: invalid TOML: arrays or tables nested too deeply") from None


def load_text(text, base_dir=None, origin="<scene text>"):
    """A Scene from TOML text; relative paths are resolved against base_dir (default: the
    current directory)."""
    if isinstance(text, (bytes, bytearray)):
        try:
            text = bytes(text).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise FormatError(f"{origin}: not UTF-8 text ({exc})") from None
    if not isinstance(text, str):
        raise ArgumentError(f"scene text must be str or bytes, not {type(text).__name__}")
    data = parse(text, origin)
    reader = _Reader(origin, os.path.abspath(base_dir) if base_dir is not None else os.getcwd())
    for key in data:
        if key not in TABLES:
            raise _unknown(origin, "table", key, TABLES)
    meta = reader.scene_meta(data)
    scene = Scene()
    try:
        scene.text = text
        if "mesh" in data:
            scene.set_mesh(reader.mesh(data["mesh"]))
        if "materials" in data:
            reader.materials(scene, data["materials"])
        if "effects" in data:
            reader.effects(scene, data["effects"])
    except BaseException:
        scene.close()
        raise
    scene.meta = meta
    return scene


def load_file(path):
    """A Scene from a scene file; relative paths in it are relative to its directory."""
    path = os.fspath(path)
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    full = os.path.abspath(path)
    try:
        with open(full, "rb") as f:
            data = f.read()
    except OSError as exc:
        raise WearIOError(f"cannot read scene file {full}: {exc.strerror or exc}") from None
    scene = load_text(data, base_dir=os.path.dirname(full), origin=path)
    scene.source = full
    return scene


def _looks_like_text(source):
    return source == "" or "\n" in source or "=" in source or source.lstrip().startswith("[")


def load(source, base_dir=None):
    """A Scene from a scene file path (str or os.PathLike) or from TOML text (str or bytes).
    A str is a path unless it contains a newline or '=' or starts with '[' and names no
    existing file."""
    if isinstance(source, (bytes, bytearray)):
        return load_text(source, base_dir)
    if isinstance(source, os.PathLike):
        return load_file(source)
    if isinstance(source, str):
        if "\0" not in source and os.path.isfile(source):
            return load_file(source)
        if _looks_like_text(source):
            return load_text(source, base_dir)
        return load_file(source)
    raise ArgumentError(f"a scene source is a path or TOML text, not {type(source).__name__}")
