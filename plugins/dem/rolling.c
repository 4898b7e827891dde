/* Rolling friction (PHYSICS.md §1):
 *   EDEM standard (type A): tau_i = -mu_r F_n R_i w_i/|w_i|, R_i the distance from the contact
 *     point to the centre of body i, w_i the body's own spin;
 *   EDEM RVD (LIGGGHTS cdt): tau_i = -mu_r F_n R* w_rel/|w_rel|, w_rel = w_i - w_j, and the
 *     opposite torque on j.
 *   EPSD (elastic-plastic spring-dashpot, EDEM's type C; Jiang et al. 2005, Ai et al. 2011,
 *     as LIGGGHTS epsd2 states it): a rolling spring torque M_k, incremented by
 *     -k_r w_t dt with w_t the tangential part of w_i - w_j and k_r = S_t R*^2 (S_t the
 *     tangential Hertz-Mindlin stiffness of the contact, LIGGGHTS epsd2's choice), capped at
 *     |M_k| <= mu_r R* F_n (full mobilisation), plus, while below the cap, a viscous torque
 *     -C_r w_t with C_r = 2 eta_r sqrt(I_r k_r) (Ai et al.'s dashpot, off for eta_r = 0 as in
 *     epsd2), the sum capped at the same limit.  It is the only model here that holds a sphere at rest on a slope below
 *     atan(mu_r): the spring supplies a torque without a spin.
 * F_n is the elastic (Hertz) part of the normal force, never negative.  A spin of exactly
 * zero gets no torque from standard and rvd. */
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

void dem_rolling_epsd(const DemModel *m, double mur, double fn_el, double st, double rstar,
                      double ir, const double n[3], const double wi[3], const double wj[3],
                      double dt_hist, double hr[3], double ti[3], double tj[3]) {
  double wr[3] = {wi[0], wi[1], wi[2]};
  if (wj) {
    wr[0] -= wj[0];
    wr[1] -= wj[1];
    wr[2] -= wj[2];
  }
  const double wn = dem_dot(wr, n);
  const double wt[3] = {wr[0] - wn * n[0], wr[1] - wn * n[1], wr[2] - wn * n[2]};
  /* keep the stored torque in the current tangent plane (the contact frame turns with the
   * pair), with its length */
  double h2 = dem_dot(hr, hr);
  if (h2 > 0) {
    double hn = dem_dot(hr, n);
    double q[3] = {hr[0] - hn * n[0], hr[1] - hn * n[1], hr[2] - hn * n[2]};
    double q2 = dem_dot(q, q);
    double s = q2 > 0 ? sqrt(h2 / q2) : 0;
    hr[0] = q[0] * s;
    hr[1] = q[1] * s;
    hr[2] = q[2] * s;
  }
  const double kr = st * rstar * rstar;
  const double kdt = kr * dt_hist;
  hr[0] -= kdt * wt[0];
  hr[1] -= kdt * wt[1];
  hr[2] -= kdt * wt[2];
  const double lim = mur * rstar * (fn_el > 0 ? fn_el : 0);
  double t[3] = {hr[0], hr[1], hr[2]};
  double t2 = dem_dot(hr, hr);
  if (t2 > lim * lim) { /* fully mobilised: the spring slips, no dashpot */
    double s = lim / sqrt(t2);
    for (int c = 0; c < 3; c++)
      t[c] = hr[c] *= s;
  } else if (m->roll_damping > 0) { /* spring + dashpot, the sum capped too */
    const double cr = 2.0 * m->roll_damping * sqrt(ir * kr);
    for (int c = 0; c < 3; c++)
      t[c] -= cr * wt[c];
    double d2 = dem_dot(t, t);
    if (d2 > lim * lim) {
      double s = lim / sqrt(d2);
      for (int c = 0; c < 3; c++)
        t[c] *= s;
    }
  }
  ti[0] += t[0];
  ti[1] += t[1];
  ti[2] += t[2];
  if (tj) {
    tj[0] -= t[0];
    tj[1] -= t[1];
    tj[2] -= t[2];
  }
}
