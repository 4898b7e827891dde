"""Rigid triangle surfaces of a scene (tools, walls): views and motion."""

import numpy as np

from ._context import _pystr
from ._wear_cffi import ffi, lib
from .errors import ArgumentError, _check
from .field import GuardedArray, SurfaceGuard, make_view

__all__ = ["Surface"]


class Surface:
    """A WearSurface owned by a Scene (the handle keeps the scene alive)."""

    def __init__(self, scene, ptr):
        self._scene = scene
        self._ptr = ptr

    def _raw(self):
        self._scene._ptr_checked()
        return self._ptr

    @property
    def name(self):
        return _pystr(lib.wear_surface_name(self._raw()))

    @property
    def node_count(self):
        return int(lib.wear_surface_node_count(self._raw()))

    @property
    def tri_count(self):
        return int(lib.wear_surface_tri_count(self._raw()))

    @property
    def generation(self):
        return int(lib.wear_surface_generation(self._raw()))

    def _view(self, what, ptr, ctype, dtype, shape, writeable):
        guard = SurfaceGuard(self._scene, self._ptr, f"{self.name}.{what}", self.generation)
        return make_view(GuardedArray, guard, ptr, ctype, dtype, shape, writeable)

    @property
    def nodes(self):
        """Reference node positions (n, 3) in m (zero-copy)."""
        s = self._raw()
        return self._view("nodes", lib.wear_surface_nodes(s), "double", np.float64,
                          (int(lib.wear_surface_node_count(s)), 3), True)

    @property
    def tris(self):
        s = self._raw()
        return self._view("tris", lib.wear_surface_tris(s), "int64_t", np.int64,
                          (int(lib.wear_surface_tri_count(s)), 3), False)

    @property
    def tri_regions(self):
        s = self._raw()
        return self._view("tri_regions", lib.wear_surface_tri_regions(s), "int32_t", np.int32,
                          (int(lib.wear_surface_tri_count(s)),), False)

    def area(self):
        """Total area in m^2."""
        out = ffi.new("double *")
        _check(self._scene._ctx, lib.wear_surface_area(self._raw(), out))
        return float(out[0])

    @property
    def motion(self):
        """(velocity m/s, omega rad/s, origin m) of the rigid motion, each a 3-array."""
        v, w, o = ffi.new("double[3]"), ffi.new("double[3]"), ffi.new("double[3]")
        _check(self._scene._ctx, lib.wear_surface_get_motion(self._raw(), v, w, o))
        return tuple(np.array(list(a)) for a in (v, w, o))

    def set_motion(self, velocity=(0, 0, 0), omega=(0, 0, 0), origin=(0, 0, 0)):
        """x(t) = origin + R(omega t)(X - origin) + velocity t."""
        vals = []
        for what, value in (("velocity", velocity), ("omega", omega), ("origin", origin)):
            arr = np.asarray(value, dtype=float)
            if arr.shape != (3,):
                raise ArgumentError(f"{what} must be 3 numbers, got shape {arr.shape}")
            vals.append([float(x) for x in arr])
        _check(self._scene._ctx, lib.wear_surface_set_motion(self._raw(), *vals))

    def positions(self, t):
        """Node positions (n, 3) at time t in s (a new array)."""
        s = self._raw()
        out = np.zeros((int(lib.wear_surface_node_count(s)), 3))
        if out.size:
            _check(self._scene._ctx, lib.wear_surface_positions(s, float(t),
                                                                 ffi.from_buffer("double[]", out)))
        return out

    def __repr__(self):
        return f"<Surface {self.name!r} nodes={self.node_count} tris={self.tri_count}>"
