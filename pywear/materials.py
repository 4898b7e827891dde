"""Materials: named property sets (steel, soil, quenchant, abrasive) from the data directories.

    >>> steel = pywear.materials.load("steel", "25CrMo4")
    >>> steel["composition.C"], steel.unit("composition.C")

A Material is a read-only mapping from dotted keys to a float (one value), a numpy array (a
table) or a str; ``unit(key)`` gives the SI unit.  Files live in
``<data dir>/materials/<kind>/<name>.toml``; the data directories are the package's own (in a
wheel), ``WEAR_DATA_PATH`` and the install directory.
"""

import collections.abc
import os

import numpy as np

from ._context import _cpath, _cstr, _pystr, context
from ._wear_cffi import ffi, lib
from .errors import ArgumentError, UnknownKeyError, _check

__all__ = ["Material", "load", "load_file", "available", "KINDS"]

KINDS = ("steel", "soil", "quenchant", "abrasive")


def _destroy_material(ptr):
    lib.wear_material_destroy(ffi.new("WearMaterial **", ptr))


class Material(collections.abc.Mapping):
    """A WearMaterial: ``m[key]`` -> float, numpy array or str; ``m.unit(key)``."""

    def __init__(self, _ptr, _ctx, _owner=None):
        self._ctx = _ctx
        self._owner = _owner  # a Scene for materials it holds; None: we own the pointer
        self._ptr = _ptr if _owner is not None else ffi.gc(_ptr, _destroy_material)

    @classmethod
    def new(cls, name, kind, properties=None):
        """A material built in code; properties: {key: value or (value, unit)}."""
        ctx = context()
        out = ffi.new("WearMaterial **")
        _check(ctx, lib.wear_material_create(ctx.ptr, _cstr(name, "material name"),
                                             _cstr(kind, "material kind"), out))
        m = cls(out[0], ctx)
        for key, value in (properties or {}).items():
            if isinstance(value, tuple) and len(value) == 2 and isinstance(value[1], str):
                m.set(key, value[0], value[1])
            else:
                m.set(key, value)
        return m

    def _raw(self):
        if self._owner is not None:
            self._owner._ptr_checked()
        return self._ptr

    @property
    def name(self):
        return _pystr(lib.wear_material_name(self._raw()))

    @property
    def kind(self):
        return _pystr(lib.wear_material_kind(self._raw()))

    def set(self, key, value, unit="1"):
        """Set a number or a table (1-D sequence of numbers) with its unit."""
        if self._owner is not None:
            raise ArgumentError("a scene's materials are copies held by the scene: change the "
                                "material before scene.add_material()")
        vals = np.ascontiguousarray(np.atleast_1d(np.asarray(value, dtype=np.float64)))
        if vals.ndim != 1:
            raise ArgumentError(f"material property {key!r} must be a number or a 1-D table")
        _check(self._ctx, lib.wear_material_set(self._raw(), _cstr(key, "property key"),
                                                _cstr(unit, "unit"), vals.size,
                                                ffi.from_buffer("double[]", vals)))

    def _get(self, key):
        n = ffi.new("int *")
        values = ffi.new("const double **")
        unit = ffi.new("const char **")
        ptr = self._raw()
        status = lib.wear_material_get(ptr, _cstr(key, "property key"), n, values, unit)
        if status == lib.WEAR_OK and n[0] >= 0:
            arr = np.array([values[0][i] for i in range(n[0])], dtype=np.float64) \
                if n[0] else np.zeros(0)
            return (float(arr[0]) if n[0] == 1 else arr), _pystr(unit[0])
        text = ffi.new("const char **")
        status2 = lib.wear_material_string(ptr, _cstr(key, "property key"), text)
        if status2 == lib.WEAR_OK:
            return _pystr(text[0]), ""
        _check(self._ctx, status if status != lib.WEAR_OK else status2)
        raise UnknownKeyError(f"material {self.name!r} has no property {key!r}")  # pragma: no cover

    def __getitem__(self, key):
        if not isinstance(key, str):
            raise UnknownKeyError(f"material keys are strings, not {type(key).__name__}")
        return self._get(key)[0]

    def unit(self, key):
        """The unit of a property ("1" dimensionless, "" for text)."""
        return self._get(key)[1]

    def real(self, key):
        """A numeric property as a float (error for tables and text)."""
        out = ffi.new("double *")
        _check(self._ctx, lib.wear_material_real(self._raw(), _cstr(key, "property key"), out))
        return float(out[0])

    def keys(self):
        ptr = self._raw()
        return [_pystr(lib.wear_material_key(ptr, i))
                for i in range(int(lib.wear_material_key_count(ptr)))]

    def __iter__(self):
        return iter(self.keys())

    def __len__(self):
        return int(lib.wear_material_key_count(self._raw()))

    def __contains__(self, key):
        return isinstance(key, str) and key in self.keys()

    def __repr__(self):
        return f"<Material {self.kind}/{self.name} ({len(self)} properties)>"


def load_file(path):
    """A Material from a TOML file."""
    ctx = context()
    out = ffi.new("WearMaterial **")
    _check(ctx, lib.wear_material_load(ctx.ptr, _cpath(path), out))
    return Material(out[0], ctx)


def load(kind, name):
    """A Material by kind ("steel", "soil", "quenchant", "abrasive") and name from the data
    directories (materials/<kind>/<name>.toml)."""
    ctx = context()
    out = ffi.new("WearMaterial **")
    _check(ctx, lib.wear_material_find(ctx.ptr, _cstr(kind, "material kind"),
                                       _cstr(name, "material name"), out))
    return Material(out[0], ctx)


def data_dirs():
    """The data directories searched, in order (those that exist)."""
    from ._context import _package_dir
    dirs = []
    pkg = _package_dir("data")
    if pkg:
        dirs.append(pkg)
    for entry in os.environ.get("WEAR_DATA_PATH", "").split(os.pathsep):
        if entry:
            dirs.append(entry)
    # The install directory is compiled into the library: find it through a file that exists
    # there (the directory holding materials/).
    found = context().find_data("materials")
    if found:
        dirs.append(os.path.dirname(found.rstrip("/")))
    seen, result = set(), []
    for d in dirs:
        real = os.path.realpath(d)
        if real not in seen and os.path.isdir(d):
            seen.add(real)
            result.append(d)
    return result


def available(kind=None):
    """Names of the materials of one kind (sorted), or {kind: names} for every kind found."""
    found = {}
    for base in data_dirs():
        root = os.path.join(base, "materials")
        if not os.path.isdir(root):
            continue
        for k in sorted(os.listdir(root)):
            sub = os.path.join(root, k)
            if not os.path.isdir(sub) or (kind is not None and k != kind):
                continue
            names = found.setdefault(k, set())
            for f in os.listdir(sub):
                if f.endswith(".toml"):
                    names.add(f[:-len(".toml")])
    if kind is not None:
        return sorted(found.get(kind, ()))
    return {k: sorted(v) for k, v in sorted(found.items())}
