"""Particles of a scene (structure of arrays) as zero-copy numpy views."""

import numpy as np

from ._wear_cffi import ffi, lib
from .errors import ArgumentError, _check
from .field import ParticleArrayView, ParticleGuard, make_view

__all__ = ["Particles"]

# name -> (WearParticleArray index, components, unit)
_ARRAYS = {
    "position": (lib.WEAR_P_POSITION, 3, "m"),
    "velocity": (lib.WEAR_P_VELOCITY, 3, "m/s"),
    "omega": (lib.WEAR_P_OMEGA, 3, "rad/s"),
    "force": (lib.WEAR_P_FORCE, 3, "N"),
    "torque": (lib.WEAR_P_TORQUE, 3, "N m"),
    "radius": (lib.WEAR_P_RADIUS, 1, "m"),
    "mass": (lib.WEAR_P_MASS, 1, "kg"),
}


class Particles:
    """The particles of a Scene.  Views (position, velocity, omega, force, torque, radius,
    mass, material, ids) go stale when particles are added or removed."""

    def __init__(self, scene):
        self._scene = scene

    def _raw(self):
        return lib.wear_scene_particles(self._scene._ptr_checked())

    def __len__(self):
        return int(lib.wear_particles_count(self._raw()))

    @property
    def count(self):
        return len(self)

    @property
    def generation(self):
        return int(lib.wear_particles_generation(self._raw()))

    def add(self, positions, radii, material=0, density=2550.0):
        """Append particles: positions (n, 3) in m, radii (n,) or one value in m, material ids
        (n,) or one id, density in kg/m^3 (sets the mass).  Velocity and spin start at zero.
        Returns the stable ids of the new particles."""
        try:
            xyz = np.ascontiguousarray(positions, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ArgumentError(f"positions: not an array of numbers ({exc})") from None
        if xyz.ndim == 1 and xyz.shape == (3,):
            xyz = xyz.reshape(1, 3)
        if xyz.ndim != 2 or xyz.shape[1] != 3:
            raise ArgumentError(f"positions must have shape (n, 3), got {xyz.shape}")
        n = xyz.shape[0]
        try:
            r = np.ascontiguousarray(np.broadcast_to(np.asarray(radii, dtype=np.float64), (n,)))
            mat = np.ascontiguousarray(np.broadcast_to(np.asarray(material), (n,)))
        except (TypeError, ValueError) as exc:
            raise ArgumentError(f"radii and material must be one value or {n} values ({exc})") from None
        if mat.dtype.kind not in "iu":
            raise ArgumentError(f"material ids must be integers, got dtype {mat.dtype}")
        mat = mat.astype(np.int32)
        scene = self._scene
        p = self._raw()
        before = int(lib.wear_particles_count(p))
        if n == 0:
            return np.zeros(0, dtype=np.int64)
        _check(scene._ctx, lib.wear_particles_add(
            p, n, ffi.from_buffer("double[]", xyz), ffi.from_buffer("double[]", r),
            ffi.from_buffer("int32_t[]", mat), float(density)))
        return self.ids[before:before + n].copy()

    def remove(self, mask):
        """Remove the particles where mask is true (order of the rest kept)."""
        flags = np.ascontiguousarray(np.asarray(mask, dtype=bool), dtype=np.uint8)
        if flags.shape != (len(self),):
            raise ArgumentError(f"mask must have {len(self)} entries, got shape {flags.shape}")
        _check(self._scene._ctx, lib.wear_particles_remove(self._raw(),
                                                           ffi.from_buffer("uint8_t[]", flags)))

    def _view(self, name, ptr, ctype, dtype, ncomp):
        p = self._raw()
        n = int(lib.wear_particles_count(p))
        guard = ParticleGuard(self._scene, name, int(lib.wear_particles_generation(p)), n)
        shape = (n,) if ncomp == 1 else (n, ncomp)
        return make_view(ParticleArrayView, guard, ptr, ctype, dtype, shape)

    def array(self, name):
        """One of position velocity omega force torque radius mass material ids."""
        if name == "material":
            return self._view(name, lib.wear_particles_material(self._raw()), "int32_t", np.int32, 1)
        if name == "ids":
            return self._view(name, lib.wear_particles_ids(self._raw()), "int64_t", np.int64, 1)
        if name not in _ARRAYS:
            from .errors import UnknownKeyError
            raise UnknownKeyError(f"no particle array {name!r}; known: "
                                  + ", ".join(list(_ARRAYS) + ["material", "ids"]))
        which, ncomp, _unit = _ARRAYS[name]
        return self._view(name, lib.wear_particles_array(self._raw(), which), "double",
                          np.float64, ncomp)

    position = property(lambda self: self.array("position"), doc="positions (n, 3) in m")
    velocity = property(lambda self: self.array("velocity"), doc="velocities (n, 3) in m/s")
    omega = property(lambda self: self.array("omega"), doc="angular velocities (n, 3) in rad/s")
    force = property(lambda self: self.array("force"), doc="forces (n, 3) in N")
    torque = property(lambda self: self.array("torque"), doc="torques (n, 3) in N m")
    radius = property(lambda self: self.array("radius"), doc="radii (n,) in m")
    mass = property(lambda self: self.array("mass"), doc="masses (n,) in kg")
    material = property(lambda self: self.array("material"), doc="material ids (n,)")
    ids = property(lambda self: self.array("ids"), doc="stable ids (n,)")

    def __repr__(self):
        return f"<Particles n={len(self)}>"
