"""Zero-copy numpy views of library memory that refuse to read it once it is stale.

A field, a particle array or a mesh array lives in memory the library owns and reallocates
when the mesh is replaced or the particle count changes (the generation counters say when).
The views here are ``numpy.ndarray`` subclasses over that memory.  Each carries a guard that
records the generation (and count) it was made for and keeps the owning Scene or Mesh alive;
every element access, assignment, ufunc, numpy function, repr, copy and conversion checks the
guard first and raises :class:`pywear.StaleViewError` instead of touching freed memory.  Views
made from a view (slices, reshapes, transposes) share its guard; results that own their data
(copies, arithmetic results, fancy indexing) are plain ndarrays.

``numpy.asarray(view)`` deliberately returns an unguarded ndarray over the same memory: that is
the escape hatch for C-speed loops, and it is only safe while the view is not stale.
"""

import numpy as np

from ._wear_cffi import ffi, lib
from .errors import StaleViewError

__all__ = ["GuardedArray", "FieldView", "ParticleArrayView", "MeshArrayView", "make_view"]


def make_view(cls, guard, ptr, ctype, dtype, shape, writeable=True):
    """A ``cls`` view of ``prod(shape)`` items of ``dtype`` at ``ptr`` protected by guard."""
    count = 1
    for s in shape:
        count *= int(s)
    if count == 0 or ptr == ffi.NULL:
        root = np.zeros(shape, dtype=dtype)
    else:
        nbytes = count * np.dtype(dtype).itemsize
        buf = ffi.buffer(ffi.cast(ctype + " *", ptr), nbytes)
        root = np.frombuffer(buf, dtype=dtype).reshape(shape)
    if not writeable:
        root.flags.writeable = False
    guard.root = root
    view = root.view(cls)
    view._guard = guard
    return view


def _check_arg(x):
    if isinstance(x, GuardedArray):
        x._check()
        return x.view(np.ndarray)
    return x


def _check_nested(x):
    """Check every GuardedArray in a (nested) list/tuple/dict of arguments."""
    if isinstance(x, GuardedArray):
        x._check()
    elif isinstance(x, (list, tuple)):
        for y in x:
            _check_nested(y)
    elif isinstance(x, dict):
        for y in x.values():
            _check_nested(y)


def _finish(result):
    """Drop the guard from results that do not share the guarded memory."""
    if isinstance(result, GuardedArray):
        guard = getattr(result, "_guard", None)
        if guard is None or not np.may_share_memory(result.view(np.ndarray), guard.root):
            return result.view(np.ndarray)
        return result
    if isinstance(result, tuple):
        return tuple(_finish(r) for r in result)
    if isinstance(result, list):
        return [_finish(r) for r in result]
    return result


class GuardedArray(np.ndarray):
    """ndarray over library memory that checks its guard before every access."""

    _guard = None

    def __array_finalize__(self, obj):
        if obj is not None:
            self._guard = getattr(obj, "_guard", None)

    def _check(self):
        guard = self._guard
        if guard is not None:
            guard.check()

    @property
    def is_stale(self):
        """True when the memory behind this view was reallocated or freed."""
        guard = self._guard
        return guard is not None and guard.stale_reason() is not None

    @property
    def generation(self):
        """The generation this view was made for."""
        return None if self._guard is None else self._guard.generation

    # -- element access ---------------------------------------------------------------------
    def __getitem__(self, key):
        self._check()
        _check_nested(key)
        return _finish(super().__getitem__(key))

    def __setitem__(self, key, value):
        self._check()
        _check_nested(key)
        _check_nested(value)
        super().__setitem__(key, value)

    def __iter__(self):
        self._check()
        for i in range(len(self)):
            yield self[i]

    def __len__(self):
        return super().__len__()

    @property
    def flat(self):
        self._check()
        return self.view(np.ndarray).flat

    def __contains__(self, value):
        self._check()
        return super().__contains__(value)

    # -- numpy protocols ------------------------------------------------------------------------
    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        args = [_check_arg(x) for x in inputs]
        outs = kwargs.get("out")
        if outs is not None:
            kwargs["out"] = tuple(_check_arg(o) for o in outs)
        if "where" in kwargs:
            kwargs["where"] = _check_arg(kwargs["where"])
        result = getattr(ufunc, method)(*args, **kwargs)
        if outs is not None:
            if isinstance(result, tuple):
                return tuple(o if isinstance(o, GuardedArray) else r for o, r in zip(outs, result))
            if len(outs) == 1 and isinstance(outs[0], GuardedArray):
                return outs[0]
        return result

    def __array_function__(self, func, types, args, kwargs):
        _check_nested(args)
        _check_nested(kwargs)
        return _finish(super().__array_function__(func, types, args, kwargs))

    def __array__(self, dtype=None, copy=None):
        self._check()
        arr = self.view(np.ndarray)
        if dtype is not None and np.dtype(dtype) != arr.dtype:
            return arr.astype(dtype)
        if copy:
            return arr.copy()
        return arr

    # -- conversions that read the memory -----------------------------------------------------
    def __repr__(self):
        self._check()
        text = repr(self.view(np.ndarray))
        name = type(self).__name__
        if text.startswith("array("):
            text = name + "(" + text[len("array("):].replace("\n      ", "\n" + " " * (len(name) + 1))
        return text

    def __str__(self):
        self._check()
        return str(self.view(np.ndarray))

    def __format__(self, spec):
        self._check()
        return format(self.view(np.ndarray), spec)

    def __float__(self):
        self._check()
        return float(self.view(np.ndarray))

    def __int__(self):
        self._check()
        return int(self.view(np.ndarray))

    def __index__(self):
        self._check()
        return self.view(np.ndarray).__index__()

    def __bool__(self):
        self._check()
        return bool(self.view(np.ndarray))

    def __copy__(self):
        return self.copy()

    def __deepcopy__(self, memo=None):
        return self.copy()

    def __reduce__(self):
        # Pickle the values, not the view: a view of library memory cannot travel.
        self._check()
        return self.view(np.ndarray).copy().__reduce__()

    def __reduce_ex__(self, protocol):
        self._check()
        return self.view(np.ndarray).copy().__reduce_ex__(protocol)

    def copy(self, order="C"):
        """A plain ndarray copy (it owns its memory and never goes stale)."""
        self._check()
        return self.view(np.ndarray).copy(order=order)

    def tolist(self):
        self._check()
        return self.view(np.ndarray).tolist()

    def tobytes(self, order="C"):
        self._check()
        return self.view(np.ndarray).tobytes(order=order)

    def item(self, *args):
        self._check()
        return self.view(np.ndarray).item(*args)

    def astype(self, dtype, *args, **kwargs):
        self._check()
        return _finish(self.view(np.ndarray).astype(dtype, *args, **kwargs))


def _wrap_method(name):
    base = getattr(np.ndarray, name)

    def method(self, *args, **kwargs):
        self._check()
        _check_nested(args)
        _check_nested(kwargs)
        return _finish(base(self, *args, **kwargs))

    method.__name__ = name
    method.__doc__ = base.__doc__
    return method


# ndarray methods implemented in C that read or write the memory without going through
# __getitem__ or a ufunc (sum, mean, max, ... are ufunc reductions: __array_ufunc__ checks).
for _name in ("fill", "sort", "argsort", "partition", "argpartition", "searchsorted",
              "nonzero", "tofile", "dump", "dumps", "byteswap", "put", "take", "choose",
              "compress", "repeat", "diagonal", "trace", "dot", "clip", "round", "cumsum",
              "cumprod", "flatten", "argmax", "argmin"):
    if hasattr(np.ndarray, _name):
        setattr(GuardedArray, _name, _wrap_method(_name))
del _name


class FieldView(GuardedArray):
    """A scene field: shape (count,) for one component, else (count, ncomp)."""

    @property
    def field_name(self):
        return None if self._guard is None else self._guard.name

    @property
    def unit(self):
        return None if self._guard is None else self._guard.unit

    @property
    def location(self):
        return None if self._guard is None else self._guard.location


class ParticleArrayView(GuardedArray):
    """A particle array (position, velocity, ..., ids)."""


class MeshArrayView(GuardedArray):
    """A mesh array (nodes, tets, tris, tri_regions)."""


_MESH_LOCATIONS = {lib.WEAR_LOC_NODE, lib.WEAR_LOC_ELEMENT, lib.WEAR_LOC_FACE}


class FieldGuard:
    """Valid while the scene is open, still has this field object, and the field's
    generation and count are the ones the view was made for."""

    __slots__ = ("scene", "name", "ptr", "generation", "count", "unit", "location", "root",
                 "_out", "_cname")

    def __init__(self, scene, name, ptr):
        self.scene = scene          # keeps the Scene (and so its memory) alive
        self.name = name
        self.ptr = ptr
        self.generation = int(lib.wear_field_generation(ptr))
        self.count = int(lib.wear_field_count(ptr))
        self.unit = ffi.string(lib.wear_field_unit(ptr)).decode("utf-8", "replace")
        self.location = ffi.string(lib.wear_location_name(lib.wear_field_location(ptr))).decode()
        self.root = None
        self._out = ffi.new("WearField **")
        self._cname = name.encode("utf-8")

    def stale_reason(self):
        sptr = self.scene._ptr_or_none()
        if sptr is None:
            return "the scene was closed"
        ctx = lib.wear_scene_ctx(sptr)
        status = lib.wear_scene_field(sptr, self._cname, self._out)
        if status != lib.WEAR_OK or self._out[0] != self.ptr:
            lib.wear_ctx_clear_error(ctx)
            return "the field was removed from the scene"
        gen = int(lib.wear_field_generation(self.ptr))
        count = int(lib.wear_field_count(self.ptr))
        if gen != self.generation or count != self.count:
            loc = lib.wear_field_location(self.ptr)
            if loc in _MESH_LOCATIONS:
                why = "the mesh was replaced"
            elif loc == lib.WEAR_LOC_PARTICLE:
                why = "the particle count changed"
            else:
                why = "its surface changed"
            return f"{why} (generation {self.generation} -> {gen})"
        return None

    def check(self):
        reason = self.stale_reason()
        if reason is not None:
            raise StaleViewError(
                f"field '{self.name}' view is stale: {reason}; call scene.field() again")


class ParticleGuard:
    """Valid while the scene is open and the particle storage has the generation and count
    the view was made for."""

    __slots__ = ("scene", "name", "generation", "count", "root")

    def __init__(self, scene, name, generation, count):
        self.scene = scene
        self.name = name
        self.generation = generation
        self.count = count
        self.root = None

    def stale_reason(self):
        sptr = self.scene._ptr_or_none()
        if sptr is None:
            return "the scene was closed"
        p = lib.wear_scene_particles(sptr)
        gen = int(lib.wear_particles_generation(p))
        count = int(lib.wear_particles_count(p))
        if gen != self.generation or count != self.count:
            return (f"particles were added or removed (generation {self.generation} -> {gen}, "
                    f"count {self.count} -> {count})")
        return None

    def check(self):
        reason = self.stale_reason()
        if reason is not None:
            raise StaleViewError(f"particle array '{self.name}' view is stale: {reason}; "
                                 f"read scene.particles.{self.name} again")


class MeshGuard:
    """Valid while the Mesh handle is valid and its generation is unchanged."""

    __slots__ = ("mesh", "name", "generation", "root")

    def __init__(self, mesh, name, generation):
        self.mesh = mesh
        self.name = name
        self.generation = generation
        self.root = None

    def stale_reason(self):
        ptr, reason = self.mesh._ptr_and_reason()
        if ptr is None:
            return reason
        gen = int(lib.wear_mesh_generation(ptr))
        if gen != self.generation:
            return f"the mesh changed (generation {self.generation} -> {gen})"
        return None

    def check(self):
        reason = self.stale_reason()
        if reason is not None:
            raise StaleViewError(f"mesh array '{self.name}' view is stale: {reason}; "
                                 f"read mesh.{self.name} again")


class SurfaceGuard:
    """Valid while the scene is open and the surface's generation is unchanged."""

    __slots__ = ("scene", "ptr", "name", "generation", "root")

    def __init__(self, scene, ptr, name, generation):
        self.scene = scene
        self.ptr = ptr
        self.name = name
        self.generation = generation
        self.root = None

    def stale_reason(self):
        if self.scene._ptr_or_none() is None:
            return "the scene was closed"
        gen = int(lib.wear_surface_generation(self.ptr))
        if gen != self.generation:
            return f"the surface changed (generation {self.generation} -> {gen})"
        return None

    def check(self):
        reason = self.stale_reason()
        if reason is not None:
            raise StaleViewError(f"surface array '{self.name}' view is stale: {reason}; "
                                 f"read it from the surface again")
