"""Scenes: mesh, fields, particles, surfaces, materials, effects, time series; stepping; files.

Two phases, as in the C API: build the scene (mesh, fields, effects with their parameters),
``setup()`` (loads only the plugins the effects name, validates the parameters, orders the
effects), then ``step()`` / ``run()``.  ``run()`` and ``step()`` call ``setup()`` first when it
has not been done.
"""

import sys

import numpy as np

from ._context import _cpath, _cstr, _pystr, context
from ._wear_cffi import ffi, lib
from .errors import (ArgumentError, RangeError, StaleViewError, StateError, UnknownKeyError,
                     _check)
from .field import FieldGuard, FieldView, make_view
from .materials import Material
from .mesh import Mesh
from .particles import Particles
from .surface import Surface

__all__ = ["Scene", "Effect", "Series"]

_CLOCKS = {lib.WEAR_CLOCK_TIME: "time", lib.WEAR_CLOCK_DISTANCE: "distance",
           lib.WEAR_CLOCK_ONCE: "once"}
_INT64_MIN, _INT64_MAX = -(2 ** 63), 2 ** 63 - 1


def _destroy_scene(ptr):
    lib.wear_scene_destroy(ffi.new("WearScene **", ptr))


def _location(location, surface):
    if isinstance(location, str):
        out = ffi.new("int *")
        status = lib.wear_location_from_name(_cstr(location, "location"), out)
        if status != lib.WEAR_OK:
            names = [_pystr(lib.wear_location_name(i)) for i in range(lib.WEAR_LOC_COUNT)]
            raise UnknownKeyError(f"unknown field location {location!r}; known: {', '.join(names)}")
        return int(out[0])
    if isinstance(location, (int, np.integer)) and not isinstance(location, bool):
        if not 0 <= int(location) < lib.WEAR_LOC_COUNT:
            raise RangeError(f"location {location} outside 0..{lib.WEAR_LOC_COUNT - 1}")
        return int(location)
    raise ArgumentError(f"location must be a name such as 'node', not {type(location).__name__}")


def _param_text(value):
    """A list of scalars as the comma-separated text plugins take for vectors and lists."""
    parts = []
    for v in value:
        if isinstance(v, (bool, np.bool_)):
            parts.append("true" if v else "false")
        elif isinstance(v, (int, np.integer)):
            parts.append(str(int(v)))
        elif isinstance(v, (float, np.floating)):
            parts.append(repr(float(v)))
        elif isinstance(v, str):
            parts.append(v)
        else:
            return None
    return ",".join(parts)


def _meta_from_text(text):
    """The [scene] table of a stored scene file ({} when the text is not one)."""
    import tomllib
    try:
        table = tomllib.loads(text).get("scene", {})
    except (tomllib.TOMLDecodeError, RecursionError):
        return {}
    if not isinstance(table, dict):
        return {}
    return {k: v for k, v in table.items() if k in ("name", "steps", "output")}


class Effect:
    """One effect of a scene: an instance of a plugin with its parameters and clock."""

    def __init__(self, scene, ptr):
        self._scene = scene
        self._ptr = ptr

    def _raw(self):
        self._scene._ptr_checked()
        return self._ptr

    @property
    def name(self):
        return _pystr(lib.wear_effect_name(self._raw()))

    @property
    def plugin(self):
        return _pystr(lib.wear_effect_plugin(self._raw()))

    @property
    def clock(self):
        """Seconds, metres or steps so far (see clock_kind)."""
        return float(lib.wear_effect_clock(self._raw()))

    @property
    def clock_kind(self):
        """"time", "distance" or "once" (known after setup)."""
        kind = int(lib.wear_effect_clock_kind(self._raw()))
        return _CLOCKS.get(kind, str(kind))

    def set(self, **params):
        """Set parameters by Python type: bool, int, float, str (a list of scalars becomes
        comma-separated text).  Validated against the plugin's table at setup."""
        for key, value in params.items():
            self.set_param(key, value)
        return self

    def set_param(self, key, value):
        e = self._raw()
        ctx = self._scene._ctx
        ckey = _cstr(key, "parameter name")
        where = f"parameter {key!r} of effect {self.name!r}"
        if isinstance(value, (bool, np.bool_)):
            status = lib.wear_effect_set_bool(e, ckey, 1 if value else 0)
        elif isinstance(value, (int, np.integer)):
            if not _INT64_MIN <= int(value) <= _INT64_MAX:
                raise RangeError(f"{where}: {value} does not fit a 64-bit integer")
            status = lib.wear_effect_set_int(e, ckey, int(value))
        elif isinstance(value, (float, np.floating)):
            status = lib.wear_effect_set_real(e, ckey, float(value))
        elif isinstance(value, str):
            status = lib.wear_effect_set_string(e, ckey, _cstr(value, where))
        elif isinstance(value, (list, tuple)) and (text := _param_text(value)) is not None:
            status = lib.wear_effect_set_string(e, ckey, _cstr(text, where))
        else:
            raise ArgumentError(f"{where}: unsupported type {type(value).__name__} "
                                "(use bool, int, float, str or a list of those)")
        _check(ctx, status)

    def __repr__(self):
        try:
            return f"<Effect {self.name!r} plugin={self.plugin!r} clock={self.clock:g}>"
        except StaleViewError:
            return "<Effect (scene closed)>"


class Series(dict):
    """Columns of a time series: {column: 1-D array}.  Columns are named as the effect wrote
    them ("time[s]"); a name without its unit ("time") finds the same column."""

    def __missing__(self, key):
        if isinstance(key, str):
            for col in self:
                if col.split("[", 1)[0] == key:
                    return self[col]
        raise KeyError(key)

    def units(self):
        """{column: unit} ("" where the column has none)."""
        return {c: (c.split("[", 1)[1].rstrip("]") if "[" in c else "") for c in self}


class Scene:
    """A WearScene.  Use as a context manager or call close() to free it deterministically;
    views and handles taken from it keep it alive (and raise once it is closed)."""

    def __init__(self, _ptr=None, _ctx=None):
        self._ctx = _ctx or context()
        self._ctx.sync_log_level()
        if _ptr is None:
            out = ffi.new("WearScene **")
            _check(self._ctx, lib.wear_scene_create(self._ctx.ptr, out))
            _ptr = out[0]
        self._ptr = ffi.gc(_ptr, _destroy_scene)
        self._mesh_serial = 0
        self._mesh_handle = None
        self._running = False
        self._observer = None
        self._observer_exc = None
        self._stop_requested = False
        self._bar = None
        self._handle = None
        #: [scene] table of the scene file this came from: name, steps, output
        self.meta = {}
        #: path of the scene file (None when built in Python or from text)
        self.source = None

    # ---- lifetime -----------------------------------------------------------------------
    def _ptr_or_none(self):
        return self._ptr

    def _ptr_checked(self):
        ptr = self._ptr
        if ptr is None:
            raise StaleViewError("the scene was closed")
        return ptr

    def _idle(self, what):
        if self._running:
            raise StateError(f"cannot {what} while the scene is running (from its observer)")
        return self._ptr_checked()

    def close(self):
        """Free the scene now.  Views and handles taken from it raise StaleViewError after."""
        if self._running:
            raise StateError("cannot close a scene while it is running (from its observer)")
        ptr = self._ptr
        self._ptr = None
        if ptr is not None:
            ffi.gc(ptr, None)
            _destroy_scene(ptr)

    @property
    def closed(self):
        return self._ptr is None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def context(self):
        return self._ctx

    # ---- construction from files ----------------------------------------------------------
    @classmethod
    def from_toml(cls, source, base_dir=None):
        """A scene from a TOML scene file (a path) or TOML text; see pywear.scenefile."""
        from . import scenefile
        return scenefile.load(source, base_dir=base_dir)

    @classmethod
    def load(cls, path):
        """A scene read from a file written by save() or checkpoint() (not set up)."""
        ctx = context()
        out = ffi.new("WearScene **")
        status = lib.wear_scene_load(ctx.ptr, _cpath(path), out)
        if status != lib.WEAR_OK:
            if out[0] != ffi.NULL:
                _destroy_scene(out[0])
            _check(ctx, status)
        scene = cls(_ptr=out[0], _ctx=ctx)
        scene.source = str(path)
        scene.meta = _meta_from_text(scene.text)
        return scene

    def save(self, path):
        """Write mesh, fields, particles, surfaces, series and /meta to path (HDF5) and an
        XDMF file beside it (same name, .xdmf)."""
        _check(self._ctx, lib.wear_scene_save(self._ptr_checked(), _cpath(path)))

    def checkpoint(self, path):
        """save() plus each effect's state and clock, so Scene.load + setup resumes."""
        _check(self._ctx, lib.wear_scene_checkpoint(self._ptr_checked(), _cpath(path)))

    @property
    def text(self):
        """Free text stored under /meta/scene (the TOML the scene came from)."""
        return _pystr(lib.wear_scene_text(self._ptr_checked()))

    @text.setter
    def text(self, value):
        _check(self._ctx, lib.wear_scene_set_text(self._ptr_checked(), _cstr(value, "scene text")))

    # ---- mesh --------------------------------------------------------------------------------
    def set_mesh(self, mesh):
        """Give the mesh to the scene.  The Mesh becomes a handle of the scene's mesh; fields
        on the old mesh are resized (and their views go stale)."""
        if not isinstance(mesh, Mesh):
            raise ArgumentError(f"set_mesh takes a pywear.Mesh, not {type(mesh).__name__}")
        self._idle("replace the mesh")
        mesh._give_to(self)
        self._mesh_handle = mesh
        return mesh

    @property
    def mesh(self):
        """The scene's mesh (a borrowed Mesh handle) or None."""
        ptr = lib.wear_scene_mesh(self._ptr_checked())
        if ptr == ffi.NULL:
            return None
        handle = self._mesh_handle
        if handle is not None and handle._ptr_and_reason()[0] == ptr:
            return handle
        self._mesh_handle = Mesh._borrowed(self, ptr)
        return self._mesh_handle

    # ---- fields ------------------------------------------------------------------------------
    def _field_view(self, fptr):
        name = _pystr(lib.wear_field_name(fptr))
        guard = FieldGuard(self, name, fptr)
        ncomp = int(lib.wear_field_ncomp(fptr))
        count = int(lib.wear_field_count(fptr))
        shape = (count,) if ncomp == 1 else (count, ncomp)
        return make_view(FieldView, guard, lib.wear_field_data(fptr), "double", np.float64, shape)

    def add_field(self, name, unit="1", location="node", ncomp=1, surface=None):
        """Create a field (or get the existing one with the same name, location and ncomp) and
        return its view.  location: node, element, face, surface (give surface=) or particle."""
        loc = _location(location, surface)
        out = ffi.new("WearField **")
        csurf = ffi.NULL if surface is None else _cstr(surface, "surface name")
        if isinstance(ncomp, bool) or not isinstance(ncomp, (int, np.integer)):
            raise ArgumentError(f"ncomp must be an integer, not {type(ncomp).__name__}")
        _check(self._ctx, lib.wear_scene_add_field(self._ptr_checked(), _cstr(name, "field name"),
                                                   _cstr(unit, "unit"), loc, int(ncomp), csurf,
                                                   out))
        return self._field_view(out[0])

    def field(self, name):
        """A zero-copy view of a field (FieldView); it raises StaleViewError once the field's
        storage is reallocated (mesh replaced, particles added)."""
        out = ffi.new("WearField **")
        _check(self._ctx, lib.wear_scene_field(self._ptr_checked(), _cstr(name, "field name"), out))
        return self._field_view(out[0])

    @property
    def fields(self):
        """Field names."""
        ptr = self._ptr_checked()
        return [_pystr(lib.wear_field_name(lib.wear_scene_field_at(ptr, i)))
                for i in range(int(lib.wear_scene_field_count(ptr)))]

    def field_info(self, name):
        """{name, unit, location, ncomp, count, surface} of a field."""
        out = ffi.new("WearField **")
        _check(self._ctx, lib.wear_scene_field(self._ptr_checked(), _cstr(name, "field name"), out))
        f = out[0]
        return {"name": _pystr(lib.wear_field_name(f)), "unit": _pystr(lib.wear_field_unit(f)),
                "location": _pystr(lib.wear_location_name(lib.wear_field_location(f))),
                "ncomp": int(lib.wear_field_ncomp(f)), "count": int(lib.wear_field_count(f)),
                "surface": _pystr(lib.wear_field_surface(f))}

    def remove_field(self, name):
        _check(self._ctx, lib.wear_scene_remove_field(self._idle("remove a field"),
                                                      _cstr(name, "field name")))

    # ---- particles, surfaces, materials ---------------------------------------------------------
    @property
    def particles(self):
        """The scene's particles (views: position, velocity, ..., ids; add(), remove())."""
        self._ptr_checked()
        return Particles(self)

    @property
    def surfaces(self):
        """{name: Surface} in the scene's order."""
        ptr = self._ptr_checked()
        result = {}
        for i in range(int(lib.wear_scene_surface_count(ptr))):
            s = Surface(self, lib.wear_scene_surface_at(ptr, i))
            result[s.name] = s
        return result

    def surface(self, name):
        out = ffi.new("WearSurface **")
        _check(self._ctx, lib.wear_scene_surface(self._ptr_checked(), _cstr(name, "surface name"),
                                                 out))
        return Surface(self, out[0])

    def add_surface(self, name, nodes, tris, regions=None):
        """A rigid triangle surface: nodes (n, 3) in m, tris (k, 3), regions (k,) ids."""
        xyz = np.ascontiguousarray(nodes, dtype=np.float64)
        if xyz.ndim != 2 or xyz.shape[1] != 3:
            raise ArgumentError(f"surface nodes must have shape (n, 3), got {xyz.shape}")
        tri = np.ascontiguousarray(tris)
        if tri.ndim != 2 or tri.shape[1] != 3 or (tri.size and tri.dtype.kind not in "iu"):
            raise ArgumentError(f"surface tris must be integers of shape (k, 3), got {tri.shape} "
                                f"{tri.dtype}")
        tri = tri.astype(np.int64)
        if tri.size and (tri.min() < 0 or tri.max() >= xyz.shape[0]):
            from .errors import MeshError
            raise MeshError(f"surface {name!r}: node index outside 0..{xyz.shape[0] - 1}")
        if regions is None:
            reg = np.zeros(tri.shape[0], dtype=np.int32)
        else:
            reg = np.ascontiguousarray(regions, dtype=np.int32)
            if reg.shape != (tri.shape[0],):
                raise ArgumentError(f"regions must have {tri.shape[0]} entries")
        out = ffi.new("WearSurface **")
        _check(self._ctx, lib.wear_scene_add_surface(
            self._idle("add a surface"), _cstr(name, "surface name"), xyz.shape[0],
            ffi.from_buffer("double[]", xyz), tri.shape[0], ffi.from_buffer("int64_t[]", tri),
            ffi.from_buffer("int32_t[]", reg), out))
        return Surface(self, out[0])

    def surface_from_mesh(self, name, regions=None):
        """The boundary triangles of the scene's mesh in the given regions (a list of names, a
        comma-separated string, or None for all) as a surface."""
        if regions is None:
            creg = ffi.NULL
        else:
            if not isinstance(regions, str):
                regions = ",".join(regions)
            creg = _cstr(regions, "regions")
        out = ffi.new("WearSurface **")
        _check(self._ctx, lib.wear_scene_surface_from_mesh(
            self._idle("add a surface"), _cstr(name, "surface name"), creg, out))
        return Surface(self, out[0])

    def add_material(self, material):
        """Add a copy of a Material to the scene."""
        if not isinstance(material, Material):
            raise ArgumentError(f"add_material takes a pywear Material, not {type(material).__name__}")
        _check(self._ctx, lib.wear_scene_add_material(self._ptr_checked(), material._raw()))

    @property
    def materials(self):
        """{name: Material} held by the scene."""
        ptr = self._ptr_checked()
        result = {}
        for i in range(int(lib.wear_scene_material_count(ptr))):
            m = Material(lib.wear_scene_material_at(ptr, i), self._ctx, _owner=self)
            result[m.name] = m
        return result

    def material(self, name):
        out = ffi.new("WearMaterial **")
        _check(self._ctx, lib.wear_scene_material(self._ptr_checked(),
                                                  _cstr(name, "material name"), out))
        return Material(out[0], self._ctx, _owner=self)

    # ---- effects --------------------------------------------------------------------------
    def add_effect(self, instance, plugin=None, **params):
        """Add an effect: instance name (unique, e.g. "probe" or "probe.tip"), the plugin
        implementing it (default: the instance name before the first '.'), parameters by
        Python type (bool, int, float, str).  Returns the Effect."""
        if not isinstance(instance, str) or not instance:
            raise ArgumentError("effect instance must be a non-empty string")
        if plugin is None:
            plugin = instance.split(".", 1)[0]
        out = ffi.new("WearEffect **")
        _check(self._ctx, lib.wear_scene_add_effect(self._idle("add an effect"),
                                                    _cstr(instance, "effect instance"),
                                                    _cstr(plugin, "plugin name"), out))
        effect = Effect(self, out[0])
        effect.set(**params)
        return effect

    @property
    def effects(self):
        """The effects (in execution order after setup)."""
        ptr = self._ptr_checked()
        return [Effect(self, lib.wear_scene_effect_at(ptr, i))
                for i in range(int(lib.wear_scene_effect_count(ptr)))]

    def effect(self, instance):
        out = ffi.new("WearEffect **")
        _check(self._ctx, lib.wear_scene_effect(self._ptr_checked(),
                                                _cstr(instance, "effect instance"), out))
        return Effect(self, out[0])

    @property
    def loaded_plugins(self):
        """Names of the plugin modules this scene caused to be opened."""
        text = _pystr(lib.wear_scene_plugins(self._ptr_checked()))
        return [p for p in (s.strip() for s in text.split(",")) if p]

    # ---- stepping -----------------------------------------------------------------------------
    def setup(self):
        """Load the named plugins, validate parameters, order effects, run their setup."""
        _check(self._ctx, lib.wear_scene_setup(self._idle("set up")))
        return self

    @property
    def is_setup(self):
        return bool(lib.wear_scene_is_setup(self._ptr_checked()))

    @property
    def step_count(self):
        return int(lib.wear_scene_step_count(self._ptr_checked()))

    def step(self):
        """One outer step (every effect once, in order); sets up first when needed."""
        ptr = self._idle("step")
        if not lib.wear_scene_is_setup(ptr):
            self.setup()
        _check(self._ctx, lib.wear_scene_step(ptr))

    def run(self, nsteps, progress=False, observer=None):
        """Take nsteps outer steps; returns the number taken.

        progress: show a tqdm bar on stderr.  observer: callable(scene, step) called after
        every step; a truthy return stops the run early (the steps taken are kept, no error).
        An exception raised by the observer stops the run and is re-raised here."""
        if isinstance(nsteps, bool) or not isinstance(nsteps, (int, np.integer)):
            raise ArgumentError(f"nsteps must be an integer, not {type(nsteps).__name__}")
        if nsteps < 0:
            raise RangeError(f"nsteps = {nsteps}: must be >= 0")
        if observer is not None and not callable(observer):
            raise ArgumentError("observer must be callable(scene, step)")
        ptr = self._idle("run")
        if not lib.wear_scene_is_setup(ptr):
            self.setup()
        start = int(lib.wear_scene_step_count(ptr))
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=int(nsteps), unit="step", file=sys.stderr, leave=True,
                       desc=self.meta.get("name") or "pywear")
        self._observer, self._bar = observer, bar
        self._observer_exc, self._stop_requested = None, False
        self._handle = ffi.new_handle(self)
        self._running = True
        try:
            _check(self._ctx, lib.wear_scene_set_observer(ptr, lib._pywear_observer, self._handle))
            status = lib.wear_scene_run(ptr, int(nsteps))
        finally:
            self._running = False
            lib.wear_scene_set_observer(ptr, ffi.NULL, ffi.NULL)
            self._handle = None
            self._observer, self._bar = None, None
            if bar is not None:
                bar.close()
        exc, self._observer_exc = self._observer_exc, None
        if exc is not None:
            raise exc
        taken = int(lib.wear_scene_step_count(ptr)) - start
        if status == lib.WEAR_ERR_CANCELLED and self._stop_requested:
            lib.wear_ctx_clear_error(self._ctx.ptr)
            return taken
        _check(self._ctx, status)
        return taken

    def _on_step(self, step):
        try:
            if self._bar is not None:
                self._bar.update(1)
            if self._observer is not None and self._observer(self, step):
                self._stop_requested = True
                return 1
            return 0
        except BaseException as exc:  # KeyboardInterrupt too: stop cleanly, re-raise after
            self._observer_exc = exc
            return 1

    # ---- series -----------------------------------------------------------------------------
    @property
    def series_names(self):
        ptr = self._ptr_checked()
        return [_pystr(lib.wear_scene_series_name(ptr, i))
                for i in range(int(lib.wear_scene_series_count(ptr)))]

    def series(self, name):
        """A time series as {column: array} (copies); see Series."""
        nrows, ncols = ffi.new("int64_t *"), ffi.new("int *")
        data, columns = ffi.new("const double **"), ffi.new("const char **")
        _check(self._ctx, lib.wear_scene_series(self._ptr_checked(), _cstr(name, "series name"),
                                                nrows, ncols, data, columns))
        n, m = int(nrows[0]), int(ncols[0])
        names = [c.strip() for c in _pystr(columns[0]).split(",")] if m else []
        if n and m and data[0] != ffi.NULL:
            table = np.frombuffer(ffi.buffer(data[0], n * m * 8), dtype=np.float64)
            table = table.reshape(n, m).copy()
        else:
            table = np.zeros((n, m))
        return Series((col, table[:, j].copy()) for j, col in enumerate(names))

    def append_series(self, name, row):
        """Append one row {column: value} to a series (columns "name[unit]")."""
        cols = list(row)
        values = np.ascontiguousarray([float(row[c]) for c in cols], dtype=np.float64)
        _check(self._ctx, lib.wear_scene_series_append(
            self._ptr_checked(), _cstr(name, "series name"), _cstr(",".join(cols), "columns"),
            len(cols), ffi.from_buffer("double[]", values)))

    def __repr__(self):
        if self._ptr is None:
            return "<Scene (closed)>"
        name = self.meta.get("name")
        return (f"<Scene{' ' + repr(name) if name else ''} fields={self.fields} "
                f"effects={[e.name for e in self.effects]} steps={self.step_count}"
                f"{' set up' if self.is_setup else ''}>")


@ffi.def_extern()
def _pywear_observer(user, scene_ptr, step):
    try:
        scene = ffi.from_handle(user)
    except Exception:  # pragma: no cover - a handle we did not make
        return 1
    return scene._on_step(int(step))

