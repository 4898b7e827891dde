#!/usr/bin/env python3
"""Bulk density of the settled seed-001 bed and what calibrates it.  Seed 001 measured
1.27 g/cm^3 in the field; our bed's core solid fraction phi gives phi x particle density.
Runs pywear.dem.soil_bin on one bin with the seed's soil and with one property changed at a
time: soil-soil static friction, rolling friction, polydispersity (size factor range), the
particle density.  Writes docs/dem_bulk_density.csv.

usage (from a build tree's environment, see docs/dem.md):
    PYTHONPATH=build WEAR_DATA_PATH=data WEAR_PLUGIN_PATH=build/plugins/dem \
        python bench/dem_bulk_density.py
"""
import csv
import os
import time

import pywear
from pywear import dem

SIZE = (0.04, 0.04, 0.02)
SEED_BULK = 1270.0  # kg/m^3, seed 001 §2.2


def soil(name, mu=0.54, mur=0.3, e=0.6, rho=2550.0, sf=(0.95, 1.05)):
    """The seed-001 soil with the soil-soil coefficients and size range given."""
    return pywear.Material.new(name, "soil", {
        "density": (rho, "kg/m^3"), "elastic.shear_modulus": (1e8, "Pa"),
        "elastic.poisson_ratio": (0.3, "1"), "particle.radius": (1.5e-3, "m"),
        "particle.size_factor_min": (sf[0], "1"), "particle.size_factor_max": (sf[1], "1"),
        f"contact.{name}.restitution": (e, "1"), f"contact.{name}.static_friction": (mu, "1"),
        f"contact.{name}.rolling_friction": (mur, "1")})


CASES = [("seed 001 soil (Table 2)", {}), ("static friction 0.3", dict(mu=0.3)),
         ("static friction 0.8", dict(mu=0.8)), ("rolling friction 0.1", dict(mur=0.1)),
         ("rolling friction 0.0", dict(mur=0.0)), ("size 0.8-1.2", dict(sf=(0.8, 1.2))),
         ("particle density 2000", dict(rho=2000.0))]

if __name__ == "__main__":
    rows = []
    for k, (label, kw) in enumerate(CASES):
        t = time.perf_counter()
        b = dem.soil_bin(SIZE, soil=soil(f"soil{k}", **kw), seed=5)
        rows.append(dict(case=label, particles=b.count, settled=b.settled,
                         settle_time_s=round(b.settle_time, 3),
                         core_solid_fraction=round(b.core_solid_fraction, 4),
                         core_bulk_density=round(b.core_bulk_density, 1),
                         bed_bulk_density=round(b.bulk_density, 1),
                         particle_density_for_1270=round(SEED_BULK / b.core_solid_fraction, 0),
                         wall_s=round(time.perf_counter() - t, 1)))
        print(rows[-1], flush=True)
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                       "dem_bulk_density.csv")
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("wrote", out)
