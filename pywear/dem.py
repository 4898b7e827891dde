"""Helpers and scenes for the DEM effect (plugin ``dem``); docs/dem.md is the guide.

* ``rayleigh_timestep``: EDEM's Rayleigh step (needs no scene).
* Soil-bin factory: ``insert_spheres`` (seeded random sequential insertion, no overlaps),
  ``soil_bin`` (insert, settle under gravity until the kinetic energy per particle is below a
  threshold, measure, save), ``solid_fraction`` and ``bed_height`` (measurements).

SI units throughout.  Everything runs through the public scene API (particles, effects,
series, save); nothing reaches into the plugin.
"""

import math

import numpy as np

from .errors import ArgumentError, RangeError

__all__ = ["rayleigh_timestep", "soil_particle", "insert_spheres", "solid_fraction",
           "bed_height", "SoilBin", "soil_bin", "box_walls"]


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


# ---- checks ------------------------------------------------------------------------------
def _positive(where, key, value, unit):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
            or not math.isfinite(value) or value <= 0:
        raise RangeError(f"{where}: {key} = {value!r} {unit}: must be a finite number > 0 "
                         f"{unit}")
    return float(value)


def _box(where, lo, hi):
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if lo.shape != (3,) or hi.shape != (3,) or not np.all(np.isfinite(lo)) \
            or not np.all(np.isfinite(hi)):
        raise ArgumentError(f"{where}: lo = {lo!r}, hi = {hi!r}: need 3 finite numbers each (m)")
    if not np.all(hi > lo):
        raise RangeError(f"{where}: lo = {lo.tolist()}, hi = {hi.tolist()} m: every hi must "
                         f"exceed lo")
    return lo, hi


def soil_particle(soil="seed001_soil"):
    """(radius m, size factor (min, max), particle density kg/m^3, bulk density kg/m^3 or None)
    of a soil material from the data directories (materials/soil/<soil>.toml)."""
    from . import materials
    m = materials.load("soil", soil)
    bulk = m.real("bulk_density") if "bulk_density" in m else None
    return (m.real("particle.radius"),
            (m.real("particle.size_factor_min"), m.real("particle.size_factor_max")),
            m.real("density"), bulk)


# ---- insertion ---------------------------------------------------------------------------
def insert_spheres(lo, hi, count, radius, size_factor=(0.95, 1.05), seed=1, gap=0.0,
                   max_tries=200):
    """Random sequential insertion of ``count`` spheres in the box [lo, hi] (m), none
    overlapping another or a face of the box.

    Radii are radius * U(size_factor) (uniform, as seed 001 randomises 0.95-1.05); ``gap``
    (m) is kept free between surfaces.  Deterministic for a seed (numpy's PCG64).  Random
    sequential addition jams near a solid fraction of 0.38 for equal spheres: ask for at
    most ~0.3 or the insertion fails with RangeError after ``max_tries`` misses per sphere.
    Returns (positions (count, 3), radii (count,))."""
    where = "insert_spheres"
    lo, hi = _box(where, lo, hi)
    radius = _positive(where, "radius", radius, "m")
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
        raise RangeError(f"{where}: count = {count!r}: must be an integer >= 0")
    fmin, fmax = (float(f) for f in size_factor)
    if not (0 < fmin <= fmax):
        raise RangeError(f"{where}: size_factor = {size_factor!r}: need 0 < min <= max")
    if not (math.isfinite(gap) and gap >= 0):
        raise RangeError(f"{where}: gap = {gap!r} m: must be >= 0 m")
    rng = np.random.default_rng(seed)
    radii = radius * rng.uniform(fmin, fmax, size=count)
    rmax = radius * fmax
    if np.any(hi - lo <= 2 * rmax):
        raise RangeError(f"{where}: box {(hi - lo).tolist()} m is not wider than a particle "
                         f"(diameter {2 * rmax:g} m)")
    h = 2 * rmax + gap
    ncell = np.maximum(1, np.floor((hi - lo) / h).astype(int))
    cells = {}
    pos = np.empty((count, 3))
    for i in range(count):
        r = radii[i]
        for _ in range(max_tries):
            p = lo + r + rng.random(3) * (hi - lo - 2 * r)
            c = np.minimum(((p - lo) / h).astype(int), ncell - 1)
            ok = True
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for j in cells.get((c[0] + dx, c[1] + dy, c[2] + dz), ()):
                            d = p - pos[j]
                            need = r + radii[j] + gap
                            if d @ d < need * need:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                pos[i] = p
                cells.setdefault((c[0], c[1], c[2]), []).append(i)
                break
        else:
            vol = np.prod(hi - lo)
            frac = float(np.sum(4 / 3 * np.pi * radii[:i] ** 3) / vol)
            raise RangeError(f"{where}: could place only {i} of count = {count} spheres in "
                             f"the box (solid fraction {frac:.3f}; random insertion jams near "
                             f"0.38): make the box taller or count smaller")
    return pos, radii


# ---- measurements ------------------------------------------------------------------------
def solid_fraction(positions, radii, lo, hi, spacing=None):
    """Fraction of the box [lo, hi] (m) inside the spheres, by sampling a regular grid of
    points (spacing m, default radius / 8 of the smallest sphere: one sphere's sampled volume
    is then within 1.5 % and 0.1 % on average over random offsets, so a random bed's errors
    average out; a lattice aligned with the grid errs +1.5 %, +0.6 % at radius / 16).  Bulk
    density = solid fraction x particle density."""
    lo, hi = _box("solid_fraction", lo, hi)
    x = np.asarray(positions, dtype=float).reshape(-1, 3)
    r = np.asarray(radii, dtype=float).reshape(-1)
    if spacing is None:
        spacing = float(r.min()) / 8 if r.size else float(np.min(hi - lo)) / 16
    spacing = _positive("solid_fraction", "spacing", spacing, "m")
    n = np.maximum(1, np.round((hi - lo) / spacing).astype(int))
    step = (hi - lo) / n
    axes = [lo[k] + (np.arange(n[k]) + 0.5) * step[k] for k in range(3)]
    inside = np.zeros(tuple(n), dtype=bool)
    for c, rad in zip(x, r):
        a = np.maximum(0, np.floor((c - rad - lo) / step).astype(int))
        b = np.minimum(n, np.ceil((c + rad - lo) / step).astype(int) + 1)
        if np.any(b <= a):
            continue
        gx, gy, gz = (axes[k][a[k]:b[k]] - c[k] for k in range(3))
        d2 = gx[:, None, None] ** 2 + gy[None, :, None] ** 2 + gz[None, None, :] ** 2
        inside[a[0]:b[0], a[1]:b[1], a[2]:b[2]] |= d2 <= rad * rad
    return float(inside.mean())


def bed_height(positions, radii, lo, hi, cell=None):
    """Mean height (m, above lo[2]) of the top of a bed in the box's footprint [lo, hi]: the
    highest sphere top z + r in each column of side ``cell`` (default 4 mean radii), averaged
    over the columns (an empty column counts 0)."""
    lo, hi = _box("bed_height", lo, hi)
    x = np.asarray(positions, dtype=float).reshape(-1, 3)
    r = np.asarray(radii, dtype=float).reshape(-1)
    if cell is None:
        cell = 4 * float(r.mean())
    cell = _positive("bed_height", "cell", cell, "m")
    n = np.maximum(1, np.floor((hi[:2] - lo[:2]) / cell).astype(int))
    ij = np.floor((x[:, :2] - lo[:2]) / ((hi[:2] - lo[:2]) / n)).astype(int)
    keep = np.all((ij >= 0) & (ij < n), axis=1)
    top = np.zeros(tuple(n))
    np.maximum.at(top, (ij[keep, 0], ij[keep, 1]), x[keep, 2] + r[keep] - lo[2])
    return float(top.mean())


# ---- the soil-bin factory ----------------------------------------------------------------
def box_walls(lx, ly, ends=True):
    """The 'walls' parameter of a bin [0, lx] x [0, ly] x [0, inf): floor, the two sides and
    (ends) the two end walls, normals into the bin."""
    walls = [(0, 0, 0, 0, 0, 1), (0, 0, 0, 0, 1, 0), (0, ly, 0, 0, -1, 0)]
    if ends:
        walls += [(0, 0, 0, 1, 0, 0), (lx, 0, 0, -1, 0, 0)]
    return "; ".join(", ".join(f"{v:.17g}" for v in w) for w in walls)


class SoilBin:
    """What ``soil_bin`` made: the scene file and what was measured on the settled bed.

    path: the saved scene (HDF5, particles only; None when not saved); count; mass (kg, total);
    inserted_mass (kg); bed_height (m); bulk_density (kg/m^3, mass / (lx ly bed_height));
    core_solid_fraction and core_bulk_density (in a core box two diameters inside the walls
    and below the top); particle_density (kg/m^3); settle_time (s, simulated);
    kinetic_energy_per_particle (J, at the end); settled (bool); size (m); seed."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"<SoilBin {self.count} particles, bed {1e3 * self.bed_height:.1f} mm, bulk "
                f"{self.bulk_density:.0f} kg/m^3 (core {self.core_bulk_density:.0f}), "
                f"{'settled' if self.settled else 'NOT settled'} after {self.settle_time:g} s>")


def _soil_scene(soil, wall_material, walls, duration, time_step_fraction, **params):
    from .scene import Scene
    scene = Scene()
    scene.add_effect("dem", "dem", materials=soil, wall_material=wall_material, walls=walls,
                     duration=duration, time_step_fraction=time_step_fraction, **params)
    return scene


def settle(scene, ke_per_particle=1e-10, max_time=2.0, series="dem"):
    """Run a DEM scene in outer steps until the kinetic energy per particle (J) falls below
    ``ke_per_particle`` or ``max_time`` (s, simulated) has passed.  Returns (time run s,
    final kinetic energy per particle J, settled bool)."""
    _positive("settle", "ke_per_particle", ke_per_particle, "J")
    _positive("settle", "max_time", max_time, "s")
    def last(col):
        return float(scene.series(series)[col][-1])

    t0 = last("time") if series in scene.series_names else 0.0
    t, ke = 0.0, math.inf
    n = max(1, len(scene.particles))
    while t < max_time:
        scene.run(1)
        t = last("time") - t0
        ke = last("kinetic_energy") / n
        if ke < ke_per_particle:
            return t, ke, True
    return t, ke, False


def soil_bin(size, soil="seed001_soil", seed=1, path=None, particle_density=None,
             radius=None, size_factor=None, insert_fraction=0.25, packing_guess=0.58,
             ke_per_particle=1e-10, max_time=2.0, duration=0.01, time_step_fraction=0.15,
             wall_material="65Mn", **dem_params):
    """Fill a box with the polydisperse soil, settle it under gravity, measure, save.

    size = (lx, ly, depth) in m: the bin's footprint and the depth of settled bed wanted.  The
    number of particles is depth lx ly packing_guess / (mean sphere volume); they are inserted
    without overlaps (``insert_spheres``, seeded) at ``insert_fraction`` in a column of the
    height that takes, and settle in a box with floor, sides and ends (``box_walls``) until
    the kinetic energy per particle is below ``ke_per_particle`` (J).  radius, size_factor
    and particle_density default to the soil material's (seed 001: 1.5 mm, 0.95-1.05,
    2550 kg/m^3); further keyword arguments go to the dem effect (e.g. rolling).

    path: where to save the settled scene (scene.save: HDF5 with the particles); reuse it with
    Scene.load(path).  Returns a SoilBin with the measurements."""
    where = "soil_bin"
    try:
        lx, ly, depth = (float(v) for v in size)
    except (TypeError, ValueError):
        raise ArgumentError(f"{where}: size = {size!r}: need (lx, ly, depth) in m") from None
    for key, v in (("size[0] (lx)", lx), ("size[1] (ly)", ly), ("size[2] (depth)", depth)):
        _positive(where, key, v, "m")
    if not (0 < insert_fraction <= 0.35):
        raise RangeError(f"{where}: insert_fraction = {insert_fraction!r}: must be in (0, 0.35] "
                         f"(random insertion jams near 0.38)")
    r0, sf0, rho0, _ = soil_particle(soil)
    radius = r0 if radius is None else _positive(where, "radius", radius, "m")
    size_factor = sf0 if size_factor is None else size_factor
    rho = rho0 if particle_density is None else _positive(where, "particle_density",
                                                          particle_density, "kg/m^3")
    fmin, fmax = size_factor
    mean_r3 = radius ** 3 * (fmax ** 4 - fmin ** 4) / (4 * (fmax - fmin)) if fmax > fmin \
        else (radius * fmin) ** 3
    vmean = 4 / 3 * math.pi * mean_r3
    count = int(math.ceil(depth * lx * ly * packing_guess / vmean))
    # the centres keep a radius from the faces: size the column on the volume they can reach
    d = 2 * radius * fmax
    if lx <= 2 * d or ly <= 2 * d:
        raise RangeError(f"{where}: size = {size!r} m: lx and ly must exceed two diameters "
                         f"({2 * d:g} m)")
    column = count * vmean / (insert_fraction * (lx - d) * (ly - d)) + d
    pos, rad = insert_spheres((0, 0, 0), (lx, ly, column), count, radius, size_factor, seed)
    scene = _soil_scene(soil, wall_material, box_walls(lx, ly), duration, time_step_fraction,
                        **dem_params)
    scene.particles.add(pos, rad, 0, rho)
    inserted = float(np.sum(scene.particles.array("mass")))
    scene.setup()
    t, ke, ok = settle(scene, ke_per_particle, max_time)
    x = np.array(scene.particles.array("position"))
    r = np.array(scene.particles.array("radius"))
    mass = float(np.sum(scene.particles.array("mass")))
    h = bed_height(x, r, (0, 0, 0), (lx, ly, column))
    margin = 4 * radius
    core_lo, core_hi = (margin, margin, margin), (lx - margin, ly - margin, h - margin)
    if lx > 3 * margin and ly > 3 * margin and h > 3 * margin:
        phi = solid_fraction(x, r, core_lo, core_hi)
    else:
        phi = float("nan")
    result = SoilBin(path=None if path is None else str(path), count=len(r), mass=mass,
                     inserted_mass=inserted, bed_height=h, bulk_density=mass / (lx * ly * h),
                     core_solid_fraction=phi, core_bulk_density=phi * rho,
                     particle_density=rho, settle_time=t, kinetic_energy_per_particle=ke,
                     settled=ok, size=(lx, ly, depth), seed=seed, soil=soil)
    if path is not None:
        scene.save(str(path))
    scene.close()
    return result
