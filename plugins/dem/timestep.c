/* The Rayleigh time step, EDEM's reference for the DEM step (PHYSICS.md §1):
 *   T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766),
 * R the radius of the smallest particle.  EDEM advises 10-40 % of it; the seed runs 15 %.
 * The plugin refuses a step above T_R itself (the stable limit it documents, docs/dem.md). */
#include <math.h>

#include "dem.h"

double dem_rayleigh_step(double radius, double density, double shear_modulus, double poisson) {
  return M_PI * radius * sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766);
}
