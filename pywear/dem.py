"""Helpers and scenes for the DEM effect (plugin ``dem``); docs/dem.md is the guide.

* ``rayleigh_timestep``: EDEM's Rayleigh step (needs no scene).
* Soil-bin factory: ``insert_spheres`` (seeded random sequential insertion, no overlaps),
  ``soil_bin`` (insert, settle under gravity until the kinetic energy per particle is below a
  threshold, measure, save), ``solid_fraction`` and ``bed_height`` (measurements).
* Tool pass: ``tool_pass`` drives a tool surface (e.g. ``plate``) through soil laid out from a
  saved bin (``SoilSource``), in a full bin or a moving window that inserts settled soil ahead
  of the tool and removes it behind; statistics over the test zone of ``Zones``.
* Static angle test (seed 001 §2.2.1): ``static_angle`` fills a pipe, lifts it, and measures
  the pile with ``pile_angle`` from six views 30 degrees apart.

SI units throughout.  Everything runs through the public scene API (particles, effects,
series, save); nothing reaches into the plugin.
"""

import math

import numpy as np

from .errors import ArgumentError, RangeError

__all__ = ["rayleigh_timestep", "soil_particle", "insert_spheres", "solid_fraction",
           "bed_height", "SoilBin", "soil_bin", "soil_bin_recipe", "box_walls", "settle",
           "SoilSource", "plate",
           "Zones", "ToolPass", "tool_pass", "triangle_areas", "archard_wear", "ArchardWear",
           "WEAR_CONSTANT_SEED001", "pipe", "pile_angle", "StaticAngle",
           "static_angle"]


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
    of a soil material: a pywear Material, or a name in the data directories
    (materials/soil/<soil>.toml)."""
    from . import materials
    m = soil if isinstance(soil, materials.Material) else materials.load("soil", soil)
    bulk = m.real("bulk_density") if "bulk_density" in m else None
    return (m.real("particle.radius"),
            (m.real("particle.size_factor_min"), m.real("particle.size_factor_max")),
            m.real("density"), bulk)


# ---- insertion ---------------------------------------------------------------------------
def insert_spheres(lo, hi, count, radius, size_factor=(0.95, 1.05), seed=1, gap=0.0,
                   max_tries=2000, inside=None):
    """Random sequential insertion of ``count`` spheres in the box [lo, hi] (m), none
    overlapping another or a face of the box.

    Radii are radius * U(size_factor) (uniform, as seed 001 randomises 0.95-1.05); ``gap``
    (m) is kept free between surfaces.  Deterministic for a seed (numpy's PCG64).  Random
    sequential addition jams near a solid fraction of 0.38 for equal spheres, and well before
    that a free place gets rare (a few per cent of random tries near 0.3): a sphere that
    finds none in ``max_tries`` tries stops the insertion with RangeError.  More tries only
    place the spheres that would have failed: every result that succeeds is the same for any
    max_tries (the same draws).
    inside: optional callable(p, r) -> bool further restricting where a sphere of radius r
    may sit (e.g. within a pipe).  Returns (positions (count, 3), radii (count,))."""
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
    if isinstance(max_tries, bool) or not isinstance(max_tries, (int, np.integer)) or max_tries < 1:
        raise RangeError(f"{where}: max_tries = {max_tries!r}: must be an integer >= 1")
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
            if inside is not None and not inside(p, r):
                continue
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
                             f"the box: sphere {i} found no free place in max_tries = "
                             f"{max_tries} random tries at solid fraction {frac:.3f} (free "
                             f"places get rare well before random insertion jams near 0.38): "
                             f"raise max_tries, make the box taller or count smaller")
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
    kinetic_energy_per_particle (J, at the end); settled (bool); size (m); seed;
    target_bulk_density (kg/m^3 or None); deposition_friction_scale (the friction scale the
    saved bed was poured with, 1: the soil's own); trials (scale, core bulk density kg/m^3,
    simulated s) of every pour; simulated_time (s, all pours and relaxations)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"<SoilBin {self.count} particles, bed {1e3 * self.bed_height:.1f} mm, bulk "
                f"{self.bulk_density:.0f} kg/m^3 (core {self.core_bulk_density:.0f}), "
                f"{'settled' if self.settled else 'NOT settled'} after {self.settle_time:g} s>")


def _soil_scene(soil, wall_material, walls, duration, time_step_fraction, **params):
    from .scene import Scene
    from .materials import Material
    scene = Scene()
    if isinstance(soil, Material):  # a material made in code: the scene carries it
        scene.add_material(soil)
        soil = soil.name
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


# The deposition knob of target_bulk_density: the soil-soil static and rolling friction are
# multiplied by a scale while the bed is poured (more friction: looser; none: random close
# packing), then Table 2 is restored and the bed relaxes.  2 is as far as it goes: at 2 x Table 2
# (mu 1.08, mu_r 0.6) the core is ~7 % looser, and from 1.5 to 2 it hardly moves (docs/dem.md).
DEPOSIT_SCALE_MAX = 2.0


def _deposition_soil(soil, scale):
    """A copy of the soil (a Material or a name) named <name>_deposit whose soil-soil static
    and rolling friction are ``scale`` times its own; every other property is the soil's."""
    from . import materials
    m = soil if isinstance(soil, materials.Material) else materials.load("soil", soil)
    name = f"{m.name}_deposit"
    own = (f"contact.{m.name}.", f"contact.{m.kind}.")  # soil-soil pairs: by name or by kind
    props = {}
    for key in m.keys():
        value = m[key]
        if isinstance(value, str):
            continue
        k = f"contact.{name}." + key[len(own[0]):] if key.startswith(own[0]) else key
        if any(key.startswith(o) for o in own) and key.endswith(("static_friction",
                                                                 "rolling_friction")):
            value = value * scale
        props[k] = (value, m.unit(key))
    return materials.Material.new(name, m.kind, props)


def _pour(soil, pos, rad, rho, walls, duration, time_step_fraction, wall_material,
          ke_per_particle, max_time, dem_params, relax_soil=None):
    """Settle spheres in a bin; with relax_soil, settle again in a new scene made of it
    (friction restored; the springs of the first pour are not carried over).  Returns (scene,
    simulated time s, kinetic energy per particle J, settled)."""
    scene = _soil_scene(soil, wall_material, walls, duration, time_step_fraction, **dem_params)
    scene.particles.add(pos, rad, 0, rho)
    scene.inserted_mass = float(np.sum(scene.particles.array("mass")))
    scene.setup()
    t, ke, ok = settle(scene, ke_per_particle, max_time)
    if relax_soil is None:
        return scene, t, ke, ok
    x = np.array(scene.particles.array("position"))
    r = np.array(scene.particles.array("radius"))
    scene.close()
    scene = _soil_scene(relax_soil, wall_material, walls, duration, time_step_fraction,
                        **dem_params)
    scene.particles.add(x, r, 0, rho)
    scene.setup()
    t2, ke, ok2 = settle(scene, ke_per_particle, max_time)
    return scene, t + t2, ke, ok and ok2


def _measure_bed(scene, lx, ly, column, radius, rho):
    """(positions, radii, mass kg, bed height m, core solid fraction or nan)."""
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
    return x, r, mass, h, phi


def soil_bin(size, soil="seed001_soil", seed=1, path=None, particle_density=None,
             radius=None, size_factor=None, insert_fraction=0.25, packing_guess=0.58,
             ke_per_particle=1e-10, max_time=2.0, duration=0.01, time_step_fraction=0.15,
             wall_material="65Mn", target_bulk_density=None, density_tolerance=0.01,
             max_trials=8, **dem_params):
    """Fill a box with the polydisperse soil, settle it under gravity, measure, save.

    size = (lx, ly, depth) in m: the bin's footprint and the depth of settled bed wanted.  The
    number of particles is depth lx ly packing_guess / (mean sphere volume); they are inserted
    without overlaps (``insert_spheres``, seeded) at ``insert_fraction`` in a column of the
    height that takes, and settle in a box with floor, sides and ends (``box_walls``) until
    the kinetic energy per particle is below ``ke_per_particle`` (J).  radius, size_factor
    and particle_density default to the soil material's (seed 001: 1.5 mm, 0.95-1.05,
    2550 kg/m^3); further keyword arguments go to the dem effect (e.g. rolling).  soil: a
    material name in the data directories or a pywear Material (e.g. with another friction).

    target_bulk_density (kg/m^3, optional): the core bulk density wanted (the core as in
    SoilBin: the bed's interior, as a field sample measures it).  The same inserted spheres are
    poured with the soil-soil static and rolling friction times a scale (higher: looser, 0:
    random close packing), then the soil's own values are restored and the bed relaxes; the
    scale is searched by regula falsi (Illinois) until the core is within density_tolerance
    (relative) of the target, at most max_trials pours.  The saved bin is the relaxed one, so
    a tool pass sees the soil's own contact parameters.  A target outside what the scale
    reaches (0 to DEPOSIT_SCALE_MAX) is refused with the measured range.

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
    if target_bulk_density is not None:
        target = _positive(where, "target_bulk_density", target_bulk_density, "kg/m^3")
        densest = math.pi / math.sqrt(18) * rho  # no packing of spheres is denser
        if target >= densest:
            raise RangeError(f"{where}: target_bulk_density = {target:g} kg/m^3: must be below "
                             f"{densest:.0f} kg/m^3 (the densest packing of spheres, 0.7405 of "
                             f"the particle density {rho:g} kg/m^3); a poured bed reaches at "
                             f"most ~0.64 of it")
        if not (isinstance(density_tolerance, (int, float)) and 0 < density_tolerance < 0.2):
            raise RangeError(f"{where}: density_tolerance = {density_tolerance!r}: must be in "
                             f"(0, 0.2) (relative)")
        if not (isinstance(max_trials, int) and max_trials >= 3):
            raise RangeError(f"{where}: max_trials = {max_trials!r}: must be an integer >= 3")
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
    dem_params.setdefault("history_field", "contact_history")  # saved with the bin
    walls = box_walls(lx, ly)
    trials = []  # (scale, core bulk density kg/m^3, simulated time s) of every pour

    def pour(scale):
        dep = soil if scale == 1.0 else _deposition_soil(soil, scale)
        scene, t, ke, ok = _pour(dep, pos, rad, rho, walls, duration, time_step_fraction,
                                 wall_material, ke_per_particle, max_time, dem_params,
                                 relax_soil=None if scale == 1.0 else soil)
        meas = _measure_bed(scene, lx, ly, column, radius, rho)
        trials.append((scale, meas[4] * rho, t))
        return scene, (t, ke, ok), meas

    scene, run, meas = pour(1.0)
    inserted = scene.inserted_mass  # as the plugin computes it (the same for every pour)
    scale = 1.0
    if target_bulk_density is not None:
        if not math.isfinite(meas[4]):
            scene.close()
            raise RangeError(f"{where}: size = {size!r} m has no core (two diameters inside "
                             f"the walls and below the top) to measure target_bulk_density on: "
                             f"make the bin at least {6 * 4 * radius:g} m wide and deep")
        tol = density_tolerance * target

        def off(rho_core):
            return rho_core - target

        a = (1.0, off(meas[4] * rho))  # (scale, density - target): decreasing in the scale
        if abs(a[1]) > tol:
            end = DEPOSIT_SCALE_MAX if a[1] > 0 else 0.0
            scene.close()
            scene, run, meas = pour(end)
            b = (end, off(meas[4] * rho))
            if abs(b[1]) > tol and (b[1] > 0) == (a[1] > 0):
                got = sorted(q[1] for q in trials)
                scene.close()
                side = "looser" if a[1] > 0 else "denser"
                raise RangeError(
                    f"{where}: target_bulk_density = {target:g} kg/m^3 is not reachable: the "
                    f"core of this bin settles to {got[0]:.0f}-{got[-1]:.0f} kg/m^3 when poured "
                    f"with the soil-soil friction times 0-{DEPOSIT_SCALE_MAX:g} (measured: "
                    + ", ".join(f"x{s_:g}: {r_:.0f}" for s_, r_, _ in trials)
                    + f"), and the target is {side} still; allowed: within "
                    f"{100 * density_tolerance:g} % of that range (kg/m^3)")
            lo_s, hi_s = (a, b) if a[0] < b[0] else (b, a)  # lo_s: less friction, denser
            last = None  # which end the latest pour replaced
            while abs(off(meas[4] * rho)) > tol:
                if len(trials) >= max_trials:
                    scene.close()
                    raise RangeError(
                        f"{where}: target_bulk_density = {target:g} kg/m^3 not reached within "
                        f"{100 * density_tolerance:g} % in max_trials = {max_trials} pours ("
                        + ", ".join(f"x{s_:g}: {r_:.0f}" for s_, r_, _ in trials)
                        + " kg/m^3): the core's noise exceeds the tolerance; raise "
                          "density_tolerance or make the bin larger")
                # regula falsi, kept off the bracket's ends (the core is noisy, not smooth)
                width = hi_s[0] - lo_s[0]
                s_new = lo_s[0] - lo_s[1] * width / (hi_s[1] - lo_s[1])
                s_new = min(max(s_new, lo_s[0] + 0.05 * width), hi_s[0] - 0.05 * width)
                scene.close()
                scene, run, meas = pour(s_new)
                f_new = off(meas[4] * rho)
                # Illinois: an end kept twice in a row has its residual halved, so the
                # bracket shrinks from both sides
                if f_new > 0:  # still too dense: more friction
                    lo_s = (s_new, f_new)
                    if last == "lo":
                        hi_s = (hi_s[0], 0.5 * hi_s[1])
                    last = "lo"
                else:
                    hi_s = (s_new, f_new)
                    if last == "hi":
                        lo_s = (lo_s[0], 0.5 * lo_s[1])
                    last = "hi"
        scale = trials[-1][0]
    t, ke, ok = run
    x, r, mass, h, phi = meas
    result = SoilBin(path=None if path is None else str(path), count=len(r), mass=mass,
                     inserted_mass=inserted, bed_height=h, bulk_density=mass / (lx * ly * h),
                     core_solid_fraction=phi, core_bulk_density=phi * rho,
                     particle_density=rho, settle_time=t, kinetic_energy_per_particle=ke,
                     settled=ok, size=(lx, ly, depth), seed=seed,
                     soil=getattr(soil, "name", soil), target_bulk_density=target_bulk_density,
                     deposition_friction_scale=scale, trials=trials,
                     simulated_time=sum(q[2] for q in trials))
    if path is not None:
        scene.text = (f"# soil bin made by pywear.dem.soil_bin\n[soil_bin]\n"
                      f"soil = \"{getattr(soil, 'name', soil)}\"\n"
                      f"size = [{lx:.17g}, {ly:.17g}, {depth:.17g}]\nseed = {int(seed)}\n"
                      f"bed_height = {h:.17g}\nparticle_density = {rho:.17g}\n"
                      f"deposition_friction_scale = {scale:.17g}\n"
                      + ("" if target_bulk_density is None else
                         f"target_bulk_density = {float(target_bulk_density):.17g}\n"))
        scene.save(str(path))
    scene.close()
    return result


def soil_bin_recipe(path):
    """The keyword arguments of ``soil_bin`` written in a TOML file's [soil_bin] table (e.g.
    data/scenes/seed001_bin.toml; data only, nothing is executed).  A key that is not an
    argument of soil_bin is refused naming the closest one.  Use:
    ``dem.soil_bin(**{**dem.soil_bin_recipe(path), "size": (0.04, 0.04, 0.02)})``."""
    import difflib
    import inspect
    import tomllib
    with open(path, "rb") as f:
        try:
            doc = tomllib.load(f)
        except tomllib.TOMLDecodeError as exc:
            raise ArgumentError(f"soil_bin_recipe: {path}: {exc}") from None
    if set(doc) != {"soil_bin"}:
        raise ArgumentError(f"soil_bin_recipe: {path}: tables {sorted(doc)}: need exactly one, "
                            f"[soil_bin]")
    known = [k for k in inspect.signature(soil_bin).parameters if k not in ("dem_params",)]
    recipe = dict(doc["soil_bin"])
    for key in recipe:
        if key not in known:
            near = difflib.get_close_matches(key, known, n=1)
            raise ArgumentError(f"soil_bin_recipe: {path}: unknown key {key!r} in [soil_bin]"
                                + (f" (did you mean {near[0]!r}?)" if near else "")
                                + f"; known: {', '.join(known)}")
    if "size" in recipe:
        recipe["size"] = tuple(recipe["size"])
    return recipe


# ---- tool pass: soil source, tool, zones, moving window ----------------------------------
# Overlap (fraction of the radius) accepted where new soil meets old: the contacts of a settled
# bed overlap by ~1e-3 R (its weight on Hertz springs), a sphere that moved into the new slab's
# place overlaps far more and is left out.
_SEAM_TOL = 0.01
# The most history slots a row of the history field holds: a particle field has at most 256
# components (the core's WEAR_FIELD_NCOMP_MAX), a row is 2 + 7 per slot: 36, far above a
# sphere's coordination (12-14)
HISTORY_SLOTS_MAX = (256 - 2) // 7

class SoilSource:
    """Settled soil cut in slabs along x from a bin saved by ``soil_bin``.

    The slabs come from the bin's interior in x (``margin`` m from each end wall, default two
    diameters, so the packing the end walls ordered is left out) at consecutive positions, so
    consecutive slabs continue the same packing without a seam; after the interior's end the
    cut starts again at its beginning (one seam per interior length).  y and z are the bin's:
    a pass uses the bin's floor and side walls.

    Contact histories: a bin saved by the dem effect keeps its particle-pair and plane-wall
    histories (tangential springs, EPSD rolling springs) in the particle field
    ``history_field`` (the effect's parameter of that name, which soil_bin sets to
    "contact_history").  With
    ``histories`` (default) each copy laid out by ``tool_pass`` is handed the springs it had
    in the bin with every partner copied from the same pass over the interior (ids remapped)
    and with the floor and side walls; a pair cut by the seam where the interior starts
    again, or by a sphere left out, starts without a spring.  ``histories=False`` lays the
    soil out without springs (the comparison in docs/dem.md)."""

    def __init__(self, path, margin=None, histories=True, history_field="contact_history"):
        from .scene import Scene
        import tomllib
        with Scene.load(str(path)) as s:
            meta = tomllib.loads(s.text or "").get("soil_bin")
            if not meta:
                raise ArgumentError(f"SoilSource: {path}: not a bin saved by soil_bin (no "
                                    f"[soil_bin] in its scene text)")
            p = s.particles
            self.x = np.array(p.array("position"))
            self.r = np.array(p.array("radius"))
            self.m = np.array(p.array("mass"))
            ids = np.array(p.array("ids"))
            rows = np.array(s.field(history_field)) if histories and \
                history_field in s.fields else None
        self.size = tuple(meta["size"])
        self.soil = meta["soil"]
        self.bed_height = float(meta["bed_height"])
        self.particle_density = float(meta["particle_density"])
        self.history_field = history_field
        lx = self.size[0]
        margin = 4 * float(self.r.max()) if margin is None else float(margin)
        self.a, self.b = margin, lx - margin
        if not self.b - self.a > 4 * float(self.r.max()):
            raise RangeError(f"SoilSource: margin = {margin:g} m leaves no interior in a bin "
                             f"{lx:g} m long")
        order = np.argsort(self.x[:, 0], kind="stable")
        self.x, self.r, self.m = self.x[order], self.r[order], self.m[order]
        self._histories(ids[order], None if rows is None else rows[order])
        self.cursor = self.a
        self.lap = 0      # passes over the interior started so far, minus one
        self.dropped = 0  # spheres left out at the seams of a wrap
        self.last = None  # (source index, lap) of each sphere of the latest take
        self.handed = 0   # histories handed to copies (each pair once, on its lower id's row)
        self.cut = 0      # histories left out: a row would need more than HISTORY_SLOTS_MAX
        self.copy_id = np.full(len(self.r), -1, dtype=np.int64)  # id of each latest copy
        self.copy_lap = np.full(len(self.r), -1, dtype=np.int64)

    def _histories(self, ids, rows):
        """The saved histories as entries (source index, partner: source index or -1 - wall,
        ht, hr) seen from each end (a pair twice, (-ht, -hr) from the other side), grouped by
        source index (CSR: self.h_start)."""
        n = len(ids)
        self.h_count = 0
        if rows is None or rows.ndim != 2 or rows.shape[0] != n or (rows.shape[1] - 2) % 7:
            self.h_start = np.zeros(n + 1, dtype=np.int64)
            self.h_partner = np.zeros(0, dtype=np.int64)
            self.h_ht = self.h_hr = np.zeros((0, 3))
            return
        index = {int(i): k for k, i in enumerate(ids)}
        own, partner, ht, hr = [], [], [], []
        for k in range(n):
            row = rows[k]
            if row[0] != ids[k]:  # not written for this particle
                continue
            for q in range(int(row[1])):
                slot = row[2 + 7 * q: 9 + 7 * q]
                b = int(slot[0])
                if b < 0:
                    own.append(k), partner.append(b)
                    ht.append(slot[1:4]), hr.append(slot[4:7])
                elif b in index:
                    j = index[b]
                    own += [k, j]
                    partner += [j, k]
                    ht += [slot[1:4], -slot[1:4]]
                    hr += [slot[4:7], -slot[4:7]]
        own = np.asarray(own, dtype=np.int64)
        order = np.argsort(own, kind="stable")
        # partners >= 0 are source indices from here on, walls stay -1 - w
        self.h_partner = np.asarray(partner, dtype=np.int64)[order]
        self.h_ht = np.asarray(ht, dtype=float).reshape(-1, 3)[order]
        self.h_hr = np.asarray(hr, dtype=float).reshape(-1, 3)[order]
        self.h_start = np.searchsorted(own[order], np.arange(n + 1)).astype(np.int64)
        self.h_count = len(order)

    def take(self, length):
        """The next slab, ``length`` m of source, as (positions with x measured from the slab's
        start, radii, masses).  ``last`` holds each sphere's (source index, lap)."""
        parts, done = [], 0.0
        while done < length - 1e-15:
            c0 = self.cursor
            c1 = min(self.b, c0 + (length - done))
            sel = np.flatnonzero((self.x[:, 0] >= c0) & (self.x[:, 0] < c1))
            xs = self.x[sel].copy()
            xs[:, 0] += done - c0
            rs, ms = self.r[sel], self.m[sel]
            if parts:  # after a wrap: drop the spheres that overlap the part before the seam
                px, pr = parts[-1][0], parts[-1][1]
                near = px[:, 0] >= done - 4 * float(self.r.max())
                if np.any(near) and len(rs):
                    d = np.linalg.norm(xs[:, None, :] - px[near][None, :, :], axis=2)
                    keep = np.all(d >= rs[:, None] + pr[near][None, :]
                                  - _SEAM_TOL * rs[:, None], axis=1)
                    self.dropped += int(np.sum(~keep))
                    xs, rs, ms, sel = xs[keep], rs[keep], ms[keep], sel[keep]
            parts.append((xs, rs, ms, sel, np.full(len(sel), self.lap, dtype=np.int64)))
            done += c1 - c0
            if c1 >= self.b:
                self.cursor = self.a
                self.lap += 1
            else:
                self.cursor = c1
        self.last = (np.concatenate([q[3] for q in parts]), np.concatenate([q[4] for q in parts]))
        return (np.concatenate([q[0] for q in parts]), np.concatenate([q[1] for q in parts]),
                np.concatenate([q[2] for q in parts]))

    def hand_over(self, scene, picked, ids):
        """Give the copies just added to ``scene`` (the last len(ids) particles; ``picked``:
        their (source index, lap)) the histories they had in the bin, through the dem effect's
        history field: pairs with copies of the same lap and plane walls.  A pair goes on the
        row of its lower id (an earlier copy's row when the partner was laid out before), as
        the effect writes them, so a row needs no more slots than the effect's own; a row
        that would still need more than the field holds (HISTORY_SLOTS_MAX) keeps the first
        ones and the rest start without a spring (counted in ``cut``).  Returns the number of
        histories handed over."""
        src, lap = picked
        ids = np.asarray(ids, dtype=np.int64)
        self.copy_id[src] = ids
        self.copy_lap[src] = lap
        if self.h_count == 0 or len(ids) == 0:
            return 0
        slots = {}  # row's particle id -> [(partner id or -1 - wall, source entry, sign)]
        pairs = {}  # (lower id, higher id) -> (source entry, sign giving the lower id's view)
        for k in range(len(ids)):
            own = int(ids[k])
            slots.setdefault(own, [])
            e = np.arange(self.h_start[src[k]], self.h_start[src[k] + 1])
            b = self.h_partner[e]
            wall = b < 0
            mate = np.zeros(len(b), dtype=bool)
            mate[~wall] = self.copy_lap[b[~wall]] == lap[k]
            for q in e[wall | mate]:
                if self.h_partner[q] < 0:
                    slots[own].append((int(self.h_partner[q]), q, 1.0))
                    continue
                # once per pair: when a take wraps, a source sphere copied twice keeps only its
                # latest copy's lap, so a pair may be seen from one of its ends only
                other = int(self.copy_id[self.h_partner[q]])
                key = (own, other) if own < other else (other, own)
                if key not in pairs:
                    pairs[key] = (q, 1.0 if own < other else -1.0)
        for (lo, hi), (q, sign) in pairs.items():  # an earlier copy's row when it is the lower
            slots.setdefault(lo, []).append((hi, q, sign))
        name = self.history_field
        p_ids = np.asarray(scene.particles.array("ids"))
        order = np.argsort(p_ids, kind="stable")
        keys = np.fromiter(slots, dtype=np.int64, count=len(slots))
        pos = np.minimum(np.searchsorted(p_ids[order], keys), len(order) - 1)
        present = p_ids[order][pos] == keys  # a copy already removed has no row
        keys, index = keys[present], order[pos[present]]
        have = scene.field_info(name)["ncomp"] if name in scene.fields else 0
        old = np.asarray(scene.field(name)) if have else None
        used = {}
        for key, i in zip(keys, index):  # slots already written on an earlier copy's row
            used[int(key)] = int(old[i, 1]) if old is not None and old[i, 0] == key else 0
        need = min(HISTORY_SLOTS_MAX, max(used[k] + len(v) for k, v in slots.items()))
        if need == 0:
            return 0
        ncomp = 2 + 7 * need
        if have >= ncomp:
            ncomp = have
        elif have:  # the effect writes it again, as wide as it needs, after every outer step
            scene.remove_field(name)
            for k in used:  # the new field starts empty
                used[k] = 0
        view = scene.add_field(name, "1", "particle", ncomp)
        cap = (ncomp - 2) // 7
        handed = 0
        for key, i in zip(keys, index):
            entries = slots[int(key)]
            row = view[i]
            u = used[int(key)]
            if u == 0:
                row[:] = 0
                row[0] = key
            keep = entries[:max(0, cap - u)]
            self.cut += len(entries) - len(keep)
            for n, (partner, q, sign) in enumerate(keep, start=u):
                row[2 + 7 * n] = partner
                row[3 + 7 * n: 6 + 7 * n] = sign * self.h_ht[q]
                row[6 + 7 * n: 9 + 7 * n] = sign * self.h_hr[q]
            row[1] = u + len(keep)
            handed += len(keep)
        self.handed += handed
        return handed


def _add_without_overlap(scene, xs, rs, density, x_from, source=None):
    """Add spheres, dropping those overlapping a particle already in the scene by more than
    _SEAM_TOL of their radius (only particles
    with x >= x_from are tested: the new slab's neighbours).  source: the SoilSource the
    spheres were just taken from, to hand the copies their contact histories.  Returns the
    number dropped."""
    p = scene.particles
    keep = np.ones(len(rs), dtype=bool)
    if len(p):
        x = np.asarray(p.array("position"))
        r = np.asarray(p.array("radius"))
        near = x[:, 0] >= x_from
        if np.any(near) and len(rs):
            d = np.linalg.norm(xs[:, None, :] - x[near][None, :, :], axis=2)
            keep = np.all(d >= rs[:, None] + r[near][None, :] - _SEAM_TOL * rs[:, None],
                          axis=1)
    if np.any(keep):
        ids = p.add(xs[keep], rs[keep], 0, density)
        if source is not None and source.last is not None:
            source.hand_over(scene, (source.last[0][keep], source.last[1][keep]), ids)
    return int(np.sum(~keep))


def plate(width, length, rake_deg, nw=2, nl=2):
    """A flat rectangular tool, width (m, along y, centred on y = 0) by length (m, up the
    plate), its leading (bottom) edge on the y axis, rising backwards at rake_deg from the
    horizontal: it moves in +x and lifts the soil.  Returns (nodes, tris)."""
    _positive("plate", "width", width, "m")
    _positive("plate", "length", length, "m")
    if not (0 < rake_deg <= 90):
        raise RangeError(f"plate: rake_deg = {rake_deg!r} deg: must be in (0, 90]")
    a = math.radians(rake_deg)
    nodes = []
    for j in range(nl + 1):
        s = length * j / nl
        for i in range(nw + 1):
            nodes.append((-s * math.cos(a), -width / 2 + width * i / nw, s * math.sin(a)))
    tris = []
    for j in range(nl):
        for i in range(nw):
            q = j * (nw + 1) + i
            tris += [(q, q + 1, q + nw + 2), (q, q + nw + 2, q + nw + 1)]
    return np.array(nodes), np.array(tris, dtype=np.int64)


class Zones:
    """The three zones of seed 001's bin along the travel x: stable [0, stable_end) (the tool
    enters, the force builds up), test [stable_end, test_end) (steady: statistics come from
    here), border [test_end, ...) (the end wall's influence).  The seed names the zones but not
    their sizes; ``Zones.thirds(length)`` splits a bin in equal thirds."""

    def __init__(self, stable_end, test_end):
        if not (0 <= stable_end < test_end):
            raise RangeError(f"Zones: stable_end = {stable_end!r} m, test_end = {test_end!r} m: "
                             f"need 0 <= stable_end < test_end")
        self.stable_end, self.test_end = float(stable_end), float(test_end)

    @classmethod
    def thirds(cls, length):
        return cls(length / 3, 2 * length / 3)

    def of(self, x):
        """0 stable, 1 test, 2 border for tool positions x (m)."""
        x = np.asarray(x, dtype=float)
        return np.where(x < self.stable_end, 0, np.where(x < self.test_end, 1, 2))


class ToolPass:
    """Result of ``tool_pass``: the series rows (time s, tool x m, draft N, vertical force N,
    contacts, particles), zone of each row, test-zone means with their standard errors (rows
    are outer steps; the error is the standard deviation of the row means / sqrt(rows), rows
    being as long as the force's correlation time or longer, stated in the docs),
    particle_steps (sum over outer steps of particles x substeps), awake_steps (the same for
    the particles awake, the ones the force loop works on), inserted, removed and dropped
    (overlapping the soil already there) counts, seam_dropped (left out where the source
    wraps), histories (contact histories handed to the laid-out copies, SoilSource.hand_over),
    final_particles, and wall time (s).

    The tool's wear input over the test zone only (the dem effect's accumulators read after
    the outer step before the test zone's first row and after its last, the difference), one
    entry per tool triangle: tri_slip_force (N m, sum of F_n |v_t| dt), tri_slip (m, sum of
    |v_t| dt over the contacts), tri_impulse (N s, sum of F_n dt), tri_contacts (contacts
    begun), tri_area (m^2); test_duration (s) and test_travel (m) that they cover; and per
    outer step (all rows, the whole tool) slip_force_series (N m) and normal_force_series (N:
    the normal impulse over the step's duration, the sum of |F_n| of the contacts).  Archard
    with wear_constant W (m^2/N, ``archard_wear``): wear_depth (m per triangle, W
    tri_slip_force / tri_area), aw (m, the area-weighted mean depth over the tool, seed 001's
    "AW"), aw_per_metre (m of depth per m of travel), wear_rate (N: sum of F_n slip per metre
    of travel) and wear_volume_rate (m^3 of steel per m of travel); the rates are None when
    no outer step fell in the test zone."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def archard(self, wear_constant):
        """``archard_wear`` of this pass's test zone with another wear constant (m^2/N)."""
        return archard_wear(self.tri_slip_force, self.tri_area, wear_constant,
                            self.test_travel)

    def __repr__(self):
        return (f"<ToolPass draft {self.draft:.3f} +- {self.draft_err:.3f} N, CNSP "
                f"{self.contacts:.1f} +- {self.contacts_err:.1f}, {self.particle_steps:.3g} "
                f"particle-steps ({self.awake_steps:.3g} awake), max {self.max_particles} particles>")


# The wear constant's allowed range: W = K / H with Archard's coefficient K <= 1 (a probability
# per asperity contact) and a hardness H >= 1 MPa (softer than any tool material), so W <= 1e-6
WEAR_CONSTANT_MAX = 1e-6  # m^2/N
# seed 001's wear factor for NM360 steel (§2.2.2)
WEAR_CONSTANT_SEED001 = 0.8e-12  # m^2/N
# the dem effect's accumulators on the tool (per triangle), in the order of ToolPass's tri_*
_TOOL_FIELDS = ("contact_force_slip", "slip_distance", "normal_impulse", "contact_count")


def _wear_constant(where, value):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
            or not math.isfinite(value) or not 0 < value <= WEAR_CONSTANT_MAX:
        raise RangeError(f"{where}: wear_constant = {value!r} m^2/N: must be in (0, "
                         f"{WEAR_CONSTANT_MAX:g}] m^2/N (W = K / H: K <= 1, H >= 1 MPa; seed "
                         f"001's NM360 steel: {WEAR_CONSTANT_SEED001:g} m^2/N)")
    return float(value)


def triangle_areas(nodes, tris):
    """Area of each triangle (m^2) of a surface (nodes m, tris indices)."""
    nodes = np.asarray(nodes, dtype=float)
    tris = np.asarray(tris, dtype=np.int64)
    a, b, c = nodes[tris[:, 0]], nodes[tris[:, 1]], nodes[tris[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


class ArchardWear:
    """Result of ``archard_wear``: depth (m per triangle), aw (m, area-weighted mean depth),
    depth_max (m), volume (m^3), wear_constant (m^2/N), travel (m), aw_per_metre (m/m),
    wear_rate (N = N m / m: sum of F_n slip per metre of travel), volume_rate (m^3/m)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"<ArchardWear AW {1e3 * self.aw:.4g} mm over {self.travel:g} m "
                f"(W {self.wear_constant:g} m^2/N), max {1e3 * self.depth_max:.4g} mm>")


def archard_wear(slip_force, area, wear_constant=WEAR_CONSTANT_SEED001, travel=None):
    """Archard's law as EDEM applies it (PHYSICS.md §2): the volume worn off a triangle is
    W sum(F_n slip) and its depth that volume over the triangle's area.

    slip_force: sum of F_n x slip distance per triangle (N m); area: per triangle (m^2, > 0);
    wear_constant W (m^2/N, in (0, 1e-6]); travel: the tool's travel the sums cover (m, > 0)
    for the rates per metre (None: those are left out, None).  The area-weighted mean depth
    (seed 001's AW) is W sum(F_n slip) / sum(area).  Returns an ArchardWear."""
    where = "archard_wear"
    w = _wear_constant(where, wear_constant)
    fs = np.asarray(slip_force, dtype=float)
    area = np.asarray(area, dtype=float)
    if fs.ndim != 1 or area.shape != fs.shape:
        raise ArgumentError(f"{where}: slip_force (shape {fs.shape}) and area (shape "
                            f"{area.shape}) need one value per triangle each")
    if not np.all(np.isfinite(fs)) or np.any(fs < 0):
        k = int(np.flatnonzero(~np.isfinite(fs) | (fs < 0))[0])
        raise RangeError(f"{where}: slip_force[{k}] = {float(fs[k])!r} N m: must be a finite "
                         f"number >= 0 N m")
    if not np.all(np.isfinite(area)) or np.any(area <= 0):
        k = int(np.flatnonzero(~np.isfinite(area) | (area <= 0))[0])
        raise RangeError(f"{where}: area[{k}] = {float(area[k])!r} m^2: every triangle needs a "
                         f"finite area > 0 m^2 (its depth is the worn volume over its area)")
    if travel is not None:
        travel = _positive(where, "travel", travel, "m")
    depth = w * fs / area
    total = float(fs.sum())
    aw = w * total / float(area.sum())
    per_m = (lambda v: None) if travel is None else (lambda v: v / travel)
    return ArchardWear(depth=depth, aw=aw, depth_max=float(depth.max()) if len(depth) else 0.0,
                       volume=w * total, wear_constant=w, travel=travel,
                       aw_per_metre=per_m(aw), wear_rate=per_m(total),
                       volume_rate=per_m(w * total))



def tool_pass(source, tool, speed, depth, travel, zones=None, window=None, duration=5e-4,
              start=None, time_step_fraction=0.15, wall_material="65Mn",
              wear_constant=WEAR_CONSTANT_SEED001, **dem_params):
    """Drive ``tool`` = (nodes, tris) (tool-local: leading edge at x = 0, bottom at z = 0,
    centred on y = 0, e.g. ``plate``) in +x at ``speed`` (m/s), its bottom ``depth`` (m) below
    the bed top, through soil from ``source`` (a SoilSource or a bin path), for ``travel`` m.

    start: the leading edge's x at t = 0 (default: two radii before the soil, which starts at
    x = 0).  window = None: the full bin, soil laid out over [0, start + travel + 2 depth +
    2 diameters] with end walls at both ends.  window = (behind, ahead) in m: only soil in
    [x_tool - behind, x_tool + ahead] is simulated; each outer step removes the particles
    behind and inserts the next slab of settled soil ahead (``SoilSource.take``), so the
    particle count stays bounded for any travel.  Both lay out the same slabs, so the soil the
    tool meets is the same.  The window needs sleeping (default sleep_distance = ahead / 2;
    the study is in docs/dem.md): the front sleeps, so each new slab continues a still
    packing, and its last three diameters are held (default hold_distance = ahead - 3
    diameters; 0: not held), so the cut face does not slump.  duration: the outer step (s); a sleeper touched by a moving particle wakes at the
    next outer step, so the step is the sleepers' lag: with 2.5 ms steps it raised the draft,
    with 1 ms it lowered CNSP and the draft at 2 depths (-14 %, -19 % at 120 mm on seed 13),
    with 0.5 ms it did not (+3 %, +3 %) at the same CPU time (docs/dem.md).  Keyword
    arguments go to the dem effect (sleep_distance, rolling, ...).
    zones: a Zones (default: thirds of the travel), on the tool's leading-edge x (with no
    outer step in its test zone the means are NaN, the sums zero and the rates None).
    wear_constant: Archard's W (m^2/N, default seed 001's 0.8e-12 for NM360) for the wear depth
    of the test zone (``archard_wear``; ToolPass.archard gives it for another W).  The tool's
    accumulators run over the whole pass (``accumulate`` defaults to true here); with
    accumulate=False the per-step values are summed over the test zone instead.
    Returns a ToolPass."""
    import time as _time
    from .scene import Scene
    where = "tool_pass"
    src = source if isinstance(source, SoilSource) else SoilSource(source)
    speed = _positive(where, "speed", speed, "m/s")
    depth = _positive(where, "depth", depth, "m")
    travel = _positive(where, "travel", travel, "m")
    if not depth < src.bed_height:
        raise RangeError(f"{where}: depth = {depth:g} m: must be below the bed height "
                         f"{src.bed_height:g} m")
    nodes, tris = (np.asarray(t) for t in tool)
    wear_constant = _wear_constant(where, wear_constant)
    tri_area = triangle_areas(nodes, tris)
    if not np.all(tri_area > 0):
        k = int(np.flatnonzero(~(tri_area > 0))[0])
        raise RangeError(f"{where}: tool triangle {k} has area {float(tri_area[k])!r} m^2: every "
                         f"triangle needs an area > 0 m^2 (its wear depth is the worn volume "
                         f"over its area)")
    # leading edge at t = 0: just before the soil, which starts at x = 0
    start = -2 * float(src.r.max()) if start is None else float(start)
    back = float(-nodes[:, 0].min())
    lx_full = start + travel + 2 * depth + 4 * float(src.r.max())
    zones = zones or Zones(start + travel / 3, start + 2 * travel / 3)
    nsteps = int(math.ceil(travel / speed / duration))
    lx, ly = lx_full, src.size[1]
    if window is None:
        walls = box_walls(lx, ly, ends=True)
    else:
        behind, ahead = (float(v) for v in window)
        if not (behind > back and ahead > 0):
            raise RangeError(f"{where}: window = {window!r} m: behind must exceed the tool's "
                             f"length along x ({back:g} m), ahead must be > 0")
        # the wall at the start of the soil stays (behind the tool, it holds the first slab as
        # the full bin's does); there is none at the front
        walls = box_walls(lx, ly, ends=False) + "; 0, 0, 0, 1, 0, 0"
        # the front must sleep, or its free face slumps in the outer step before the next slab
        # comes and the slab's spheres that would overlap it are left out
        dem_params.setdefault("sleep_distance", 0.5 * ahead)
        if not 0 < dem_params["sleep_distance"] < ahead:
            raise RangeError(f"{where}: sleep_distance = {dem_params['sleep_distance']!r} m with "
                             f"window = {window!r} m: must be in (0, ahead) so that the front "
                             f"of the window sleeps")
        # the front face is a cut: the soil it leaned on comes with the next slab.  Held, as
        # the soil going on beyond it would hold it (else it slumps, wakes the window and
        # spills into the next slab's place): the last three diameters of the window
        dem_params.setdefault("hold_distance", max(0.0, ahead - 6 * float(src.r.max())))
        hold = dem_params["hold_distance"]
        if hold and not dem_params["sleep_distance"] < hold < ahead:
            raise RangeError(f"{where}: hold_distance = {hold!r} m with window = {window!r} m "
                             f"and sleep_distance = {dem_params['sleep_distance']!r} m: must be "
                             f"0 (none) or in (sleep_distance, ahead) so that only the front "
                             f"is held")
    scene = Scene()
    dem_params.setdefault("history_field", src.history_field)  # the copies' springs come in it
    # the tool's accumulators over the whole pass: the test zone's is a difference of two reads
    accumulated = bool(dem_params.setdefault("accumulate", True))
    scene.add_effect("dem", "dem", materials=src.soil, wall_material=wall_material, walls=walls,
                     duration=duration, time_step_fraction=time_step_fraction,
                     tool="tool", **dem_params)
    x_tool0 = start
    tnodes = nodes + np.array([x_tool0, ly / 2, src.bed_height - depth])
    surf = scene.add_surface("tool", tnodes, tris)
    surf.set_motion((speed, 0, 0))
    # slabs are laid from x = rmax (no sphere crosses the wall at x = 0) to lx - rmax
    rmax = float(src.r.max())
    inserted = dropped = removed = 0
    front = lx - rmax if window is None else min(lx - rmax, x_tool0 + window[1])
    xs, rs, ms = src.take(front - rmax)
    xs[:, 0] += rmax
    dropped += _add_without_overlap(scene, xs, rs, src.particle_density, -1.0, src)
    inserted += len(rs)
    scene.setup()
    pstep = awake = 0.0
    maxp = len(scene.particles)
    ntri = len(tri_area)
    before = np.zeros((len(_TOOL_FIELDS), ntri))  # accumulated before the test zone's first row
    test_sum = np.zeros((len(_TOOL_FIELDS), ntri))  # the test zone's (accumulated: its end)
    t_before = t_after = None  # s: the test zone's start and end
    prev = np.zeros((len(_TOOL_FIELDS), ntri))
    slip_force_rows, impulse_rows = [], []  # the whole tool's, per outer step
    t0 = _time.perf_counter()
    for k in range(nsteps):
        scene.run(1)
        row = scene.series("dem")
        t_now = float(row["time"][-1])
        now = np.array([np.asarray(scene.field(f), dtype=float).reshape(ntri)
                        for f in _TOOL_FIELDS])
        step = now - prev if accumulated else now
        slip_force_rows.append(float(step[0].sum()))
        impulse_rows.append(float(step[2].sum()))
        prev = now
        if zones.of(x_tool0 + speed * (t_now - 0.5 * duration)) == 1:
            if t_before is None:
                t_before = float(row["time"][-2]) if len(row["time"]) > 1 else 0.0
            if accumulated:
                test_sum = now
            else:
                test_sum += now
            t_after = t_now
        elif accumulated and t_before is None:
            before = now
        nsub = duration / float(row["substep"][-1])
        pstep += float(row["particles"][-1]) * nsub
        awake += (float(row["particles"][-1]) - float(row["sleeping"][-1])) * nsub
        if window is not None:
            xt = x_tool0 + speed * float(row["time"][-1])
            p = scene.particles
            x = np.asarray(p.array("position"))
            gone = x[:, 0] < xt - window[0]
            if np.any(gone):
                removed += int(np.sum(gone))
                p.remove(gone)
            want = min(lx - rmax, xt + window[1] + speed * duration)
            if want > front + 1e-12:
                xs, rs, ms = src.take(want - front)
                xs[:, 0] += front
                dropped += _add_without_overlap(scene, xs, rs, src.particle_density,
                                                front - 4 * rmax, src)
                inserted += len(rs)
                front = want
        maxp = max(maxp, len(scene.particles))
    wall = _time.perf_counter() - t0
    row = scene.series("dem")
    t = np.asarray(row["time"])
    xmid = x_tool0 + speed * (t - 0.5 * duration)
    draft = -np.asarray(row["force_x"])
    vert = np.asarray(row["force_z"])
    cont = np.asarray(row["contacts"])
    zone = zones.of(xmid)
    test = zone == 1

    def mean_err(v):
        v = v[test]
        if len(v) < 2:
            return float(np.mean(v)) if len(v) else float("nan"), float("nan")
        return float(np.mean(v)), float(np.std(v, ddof=1) / math.sqrt(len(v)))

    d, de = mean_err(draft)
    c, ce = mean_err(cont)
    vz, vze = mean_err(vert)
    tri = test_sum - before if accumulated and t_before is not None else test_sum
    # no row in the test zone: the sums are zero over no travel, the rates per metre None
    test_duration = 0.0 if t_before is None else t_after - t_before
    wear = archard_wear(tri[0], tri_area, wear_constant,
                        speed * test_duration if test_duration > 0 else None)
    result = ToolPass(time=t, x_tool=xmid, draft_series=draft, vertical_series=vert,
                      contacts_series=cont, particles_series=np.asarray(row["particles"]),
                      zone=zone, draft=d, draft_err=de, vertical=vz, vertical_err=vze,
                      contacts=c, contacts_err=ce, particle_steps=pstep, awake_steps=awake,
                      max_particles=maxp, final_particles=len(scene.particles),
                      seam_dropped=src.dropped, histories=src.handed, histories_cut=src.cut,
                      inserted=inserted, removed=removed, dropped=dropped, wall_time=wall,
                      window=window, speed=speed, depth=depth, travel=travel,
                      test_rows=int(np.sum(test)), slip_force_series=np.array(slip_force_rows),
                      normal_force_series=np.array(impulse_rows) / duration,
                      tri_slip_force=tri[0], tri_slip=tri[1],
                      tri_impulse=tri[2], tri_contacts=tri[3], tri_area=tri_area,
                      test_duration=test_duration, test_travel=speed * test_duration,
                      wear_constant=wear_constant, wear_depth=wear.depth, aw=wear.aw,
                      aw_per_metre=wear.aw_per_metre, wear_rate=wear.wear_rate,
                      wear_volume_rate=wear.volume_rate)
    scene.close()
    return result


# ---- static angle test (seed 001 §2.2.1) ---------------------------------------------------
def pipe(diameter, height, segments=48):
    """An open pipe standing on z = 0: a prism of ``segments`` sides whose inscribed circle
    has the given inner diameter (m), ``height`` m tall, axis on x = y = 0.  (nodes, tris)."""
    _positive("pipe", "diameter", diameter, "m")
    _positive("pipe", "height", height, "m")
    if not (isinstance(segments, int) and segments >= 6):
        raise RangeError(f"pipe: segments = {segments!r}: must be an integer >= 6")
    rv = 0.5 * diameter / math.cos(math.pi / segments)  # vertex radius: faces at D/2
    a = 2 * math.pi * np.arange(segments) / segments
    ring = np.column_stack([rv * np.cos(a), rv * np.sin(a)])
    nodes = np.vstack([np.column_stack([ring, np.zeros(segments)]),
                       np.column_stack([ring, np.full(segments, float(height))])])
    tris = []
    for k in range(segments):
        k1 = (k + 1) % segments
        tris += [(k, k1, segments + k1), (k, segments + k1, segments + k)]
    return nodes, np.array(tris, dtype=np.int64)


def pile_angle(positions, radii, views=6, centre=None, band=(0.2, 0.8), bins=None):
    """Angle of repose of a pile (degrees) as seed 001 measures it: the pile is seen from
    ``views`` directions 180/views degrees apart (six at 30 degrees); in each view the
    silhouette's top edge (the highest sphere top in each horizontal bin) is taken on both
    sides of the centre, and a straight line is fitted (least squares) to its part between
    band[0] and band[1] of the pile's height (the toe and the rounded top left out).  Returns
    (mean, standard deviation, per-view angles = mean of the two sides, per-side angles)."""
    x = np.asarray(positions, dtype=float).reshape(-1, 3)
    r = np.asarray(radii, dtype=float).reshape(-1)
    if len(r) < 10:
        raise RangeError(f"pile_angle: {len(r)} spheres: need at least 10")
    if not (0 <= band[0] < band[1] <= 1):
        raise RangeError(f"pile_angle: band = {band!r}: need 0 <= low < high <= 1")
    c = np.median(x[:, :2], axis=0) if centre is None else np.asarray(centre, dtype=float)
    top = x[:, 2] + r
    zmax = float(top.max())
    width = 2 * float(np.median(r)) if bins is None else float(bins)
    per_view, sides = [], []
    for k in range(views):
        phi = math.pi * k / views
        u = (x[:, 0] - c[0]) * math.cos(phi) + (x[:, 1] - c[1]) * math.sin(phi)
        pair = []
        for sign in (-1, 1):
            sel = sign * u > 0
            ub = np.floor(sign * u[sel] / width).astype(int)
            if ub.size == 0:
                pair.append(float("nan"))
                continue
            edge = np.full(ub.max() + 1, -np.inf)
            np.maximum.at(edge, ub, top[sel])
            uc = (np.arange(edge.size) + 0.5) * width
            ok = np.isfinite(edge) & (edge >= band[0] * zmax) & (edge <= band[1] * zmax)
            if np.any(ok):  # the outline ends at the pile's foot: bins past a gap are strays
                gap = np.flatnonzero(~np.isfinite(edge))
                first_ok = np.flatnonzero(ok)[0]
                after = gap[gap > first_ok]
                if after.size:
                    ok[after[0]:] = False
            if np.sum(ok) < 3:
                pair.append(float("nan"))
                continue
            slope = np.polyfit(uc[ok], edge[ok], 1)[0]
            pair.append(math.degrees(math.atan(-slope)))
        sides.append(pair)
        fin = [q for q in pair if math.isfinite(q)]
        per_view.append(float(np.mean(fin)) if fin else float("nan"))
    a = np.array(per_view)
    if np.sum(np.isfinite(a)) < 2:
        raise RangeError(f"pile_angle: no pile to measure: {np.sum(np.isfinite(a))} of {views} "
                         f"views have 3 or more silhouette bins between {band[0]:g} and "
                         f"{band[1]:g} of the height {zmax:g} m (did the spheres roll away?)")
    return float(np.nanmean(a)), float(np.nanstd(a, ddof=1)), a, np.array(sides)


class StaticAngle:
    """Result of ``static_angle``: angle (degrees, mean over the views), std (degrees, over
    the views), views (per view), sides (per view and side), count (spheres in the pile),
    fill_count (in the pipe before the lift), times (s, simulated: settle, lift, rest), and
    the final positions and radii."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"<StaticAngle {self.angle:.2f} +- {self.std:.2f} deg over {len(self.views)} "
                f"views, {self.count} spheres>")


def static_angle(diameter=0.046, height=0.105, lift_speed=0.01, soil="seed001_soil", seed=1,
                 insert_fraction=0.2, packing_guess=0.58, ke_per_particle=1e-10,
                 duration=0.01, rest_time=2.0, time_step_fraction=0.15,
                 wall_material="65Mn", segments=48, log=None, **dem_params):
    """Seed 001's static angle test: a pipe of inner ``diameter`` and ``height`` (m; seed:
    46 mm x 105 mm) standing on a plate is filled with the soil (inserted loose in a taller
    feeder column, settled, struck off at ``height``), then lifted at ``lift_speed`` (m/s;
    seed: 10 mm/s) until its bottom is above the fill, and the pile left to come to rest
    (kinetic energy per particle below ``ke_per_particle`` J, at most rest_time s).  The
    angle is measured with ``pile_angle`` (six views).  soil: a name in the data directories
    or a pywear Material (added to both scenes).  log: optional callable(str) told
    the progress of each phase (a full-size run takes hours).  Returns a StaticAngle."""
    from . import materials
    from .scene import Scene
    where = "static_angle"
    # a Material built in code (e.g. a rolling friction under calibration) goes into each scene
    own = soil if isinstance(soil, materials.Material) else None
    soil_name = own.name if own is not None else soil
    diameter = _positive(where, "diameter", diameter, "m")
    height = _positive(where, "height", height, "m")
    lift_speed = _positive(where, "lift_speed", lift_speed, "m/s")
    r0, sf, rho, _ = soil_particle(soil)
    fmin, fmax = sf
    if diameter < 4 * 2 * r0 * fmax:
        raise RangeError(f"{where}: diameter = {diameter:g} m: at least 4 particle diameters "
                         f"({8 * r0 * fmax:g} m) are needed for a pile")
    mean_r3 = r0 ** 3 * (fmax ** 4 - fmin ** 4) / (4 * (fmax - fmin)) if fmax > fmin \
        else (r0 * fmin) ** 3
    vmean = 4 / 3 * math.pi * mean_r3
    R = 0.5 * diameter
    count = int(math.ceil(math.pi * R * R * height * packing_guess / vmean))
    reach = (R - r0 * fmax) ** 2 * math.pi  # area the centres can reach
    column = count * vmean / (insert_fraction * reach) + 2 * r0 * fmax
    pos, rad = insert_spheres((-R, -R, 0), (R, R, column), count, r0, sf, seed,
                              max_tries=2000,  # the box's corners outside the pipe miss too
                              inside=lambda p, r: p[0] * p[0] + p[1] * p[1] < (R - r) ** 2)
    far = 10 * diameter
    domain = f"{-far}, {-far}, -0.01, {far}, {far}, {column + 0.1}"
    # 1. fill: feeder pipe as tall as the loose column, settle, strike off at the height
    fill = Scene()
    if own is not None:
        fill.add_material(own)
    fill.add_effect("dem", "dem", materials=soil_name, wall_material=wall_material,
                    walls="0, 0, 0, 0, 0, 1", duration=duration, domain=domain,
                    time_step_fraction=time_step_fraction, **dem_params)
    fill.add_surface("pipe", *pipe(diameter, column + 2 * r0, segments))
    fill.particles.add(pos, rad, 0, rho)
    fill.setup()
    say = log or (lambda msg: None)
    say(f"fill: {count} spheres in a {column:.3f} m feeder column")
    t_settle, ke, ok = settle(fill, ke_per_particle, rest_time)
    say(f"fill settled={ok} after {t_settle:.3f} s (kinetic energy {ke:.2e} J per sphere)")
    x = np.array(fill.particles.array("position"))
    r = np.array(fill.particles.array("radius"))
    fill.close()
    keep = x[:, 2] + r <= height
    x, r = x[keep], r[keep]
    # 2. lift: a new scene (its clock starts at 0, where the pipe is made)
    lift = Scene()
    if own is not None:
        lift.add_material(own)
    lift.add_effect("dem", "dem", materials=soil_name, wall_material=wall_material,
                    walls="0, 0, 0, 0, 0, 1", duration=duration, domain=domain,
                    time_step_fraction=time_step_fraction, **dem_params)
    surf = lift.add_surface("pipe", *pipe(diameter, height, segments))
    surf.set_motion((0, 0, lift_speed))
    lift.particles.add(x, r, 0, rho)
    lift.setup()
    t_lift = (height + 2 * r0) / lift_speed
    n_lift = int(math.ceil(t_lift / duration))
    chunk = max(1, n_lift // 20)
    for done in range(0, n_lift, chunk):
        lift.run(min(chunk, n_lift - done))
        say(f"lift {min(done + chunk, n_lift)}/{n_lift} outer steps")
    t_rest, ke, ok = settle(lift, ke_per_particle, rest_time)
    say(f"rest settled={ok} after {t_rest:.3f} s (kinetic energy {ke:.2e} J per sphere)")
    xf = np.array(lift.particles.array("position"))
    rf = np.array(lift.particles.array("radius"))
    lift.close()
    mean, std, views, sides = pile_angle(xf, rf, centre=(0.0, 0.0))
    return StaticAngle(angle=mean, std=std, views=views, sides=sides, count=len(rf),
                       fill_count=int(np.sum(keep)), times=(t_settle, t_lift, t_rest),
                       positions=xf, radii=rf, diameter=diameter, height=height,
                       lift_speed=lift_speed)
