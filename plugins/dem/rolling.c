/* Rolling friction (PHYSICS.md §1):
 *   EDEM standard (type A): tau_i = -mu_r F_n R_i w_i/|w_i|, R_i the distance from the contact
 *     point to the centre of body i, w_i the body's own spin;
 *   EDEM RVD (LIGGGHTS cdt): tau_i = -mu_r F_n R* w_rel/|w_rel|, w_rel = w_i - w_j, and the
 *     opposite torque on j.
 * F_n is the elastic (Hertz) part of the normal force, never negative.  A spin of exactly
 * zero gets no torque. */
#include <math.h>

#include "dem.h"

static void against(const double w[3], double mag, double t[3], double sign) {
  double wn = sqrt(dem_dot(w, w));
  if (wn <= 0)
    return;
  double s = sign * mag / wn;
  t[0] -= s * w[0];
  t[1] -= s * w[1];
  t[2] -= s * w[2];
}

void dem_rolling(int model, double mur, double fn_el, double ai, double aj, double rstar,
                 const double wi[3], const double wj[3], double ti[3], double tj[3]) {
  if (mur <= 0 || fn_el <= 0)
    return;
  if (model == DEM_ROLL_STANDARD) {
    against(wi, mur * fn_el * ai, ti, 1.0);
    if (tj && wj)
      against(wj, mur * fn_el * aj, tj, 1.0);
  } else if (model == DEM_ROLL_RVD) {
    double wr[3] = {wi[0], wi[1], wi[2]};
    if (wj) {
      wr[0] -= wj[0];
      wr[1] -= wj[1];
      wr[2] -= wj[2];
    }
    against(wr, mur * fn_el * rstar, ti, 1.0);
    if (tj)
      against(wr, mur * fn_el * rstar, tj, -1.0);
  }
}
