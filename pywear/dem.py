"""Helpers for the DEM effect (plugin ``dem``) that need no scene.

Formulas as EDEM documents them (docs/dem.md); SI units throughout.
"""

import math

__all__ = ["rayleigh_timestep"]


def rayleigh_timestep(radius, density, shear_modulus, poisson):
    """Rayleigh time step T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766), in s.

    radius: of the smallest particle, m; density: kg/m^3; shear_modulus: Pa; poisson: 1.
    For the seed-001 soil (R_min = 0.95 * 1.5 mm, 2550 kg/m^3, 1e8 Pa, 0.3) it is 2.4426e-5 s;
    EDEM advises a step of 10-40 % of it.
    """
    checks = (("radius", radius, "m"), ("density", density, "kg/m^3"),
              ("shear_modulus", shear_modulus, "Pa"))
    for key, value, unit in checks:
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"rayleigh_timestep: {key} = {value!r} {unit}: must be a finite "
                             f"number > 0 {unit}")
    if not (isinstance(poisson, (int, float)) and -1.0 < poisson < 0.5):
        raise ValueError(f"rayleigh_timestep: poisson = {poisson!r}: must be in (-1, 0.5)")
    return math.pi * radius * math.sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766)
