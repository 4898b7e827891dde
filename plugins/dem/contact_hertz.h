/* The Hertz-Mindlin kernel of contact_hertz.c as an inline function, so that the force loop
 * (forces.c) gets it inlined; contact_hertz.c documents the model and exports dem_hertz.
 * want_vt: compute out->vt_mag (only the surface accumulators use it). */
#ifndef WEAR_DEM_CONTACT_HERTZ_H
#define WEAR_DEM_CONTACT_HERTZ_H
#include <math.h>

#include "dem.h"

#define TWO_SQRT_5_6 1.8257418583505538 /* 2 sqrt(5/6) */

static inline void dem_hertz_inline(const DemModel *m, const DemPair *pp, double delta,
                                    double rstar, double mstar, const double n[3],
                                    const double vc[3], double dt_hist, double ht[3],
                                    DemContactOut *out, int want_vt) {

  const double vn = dem_dot(vc, n);
  const double vt[3] = {vc[0] - vn * n[0], vc[1] - vn * n[1], vc[2] - vn * n[2]};
  const double srd = sqrt(rstar * delta);
  const double sn = 2.0 * pp->estar * srd;
  const double fel = (2.0 / 3.0) * sn * delta;
  const double cn = TWO_SQRT_5_6 * pp->beta * sqrt(sn * mstar);
  double fn = fel - cn * vn;
  if (m->clamp && fn < 0)
    fn = 0;
  out->fn = fn;
  out->fn_el = fel;
  out->vt_mag = want_vt ? sqrt(dem_dot(vt, vt)) : 0; /* the accumulators' slip speed */

  /* rotate the history onto the current tangent plane, keeping its length */
  double h2 = dem_dot(ht, ht);
  if (h2 > 0) {
    double hn = dem_dot(ht, n);
    double r[3] = {ht[0] - hn * n[0], ht[1] - hn * n[1], ht[2] - hn * n[2]};
    double r2 = dem_dot(r, r);
    double s = r2 > 0 ? sqrt(h2 / r2) : 0;
    ht[0] = r[0] * s;
    ht[1] = r[1] * s;
    ht[2] = r[2] * s;
  }
  ht[0] += vt[0] * dt_hist;
  ht[1] += vt[1] * dt_hist;
  ht[2] += vt[2] * dt_hist;

  const double st = 8.0 * pp->gstar * srd;
  out->st = st;
  const double ct = cn * pp->ct_cn; /* sqrt(S_t m*) = sqrt(S_n m*) sqrt(4 G* / E*) */
  const double flim = pp->mu * (fn > 0 ? fn : 0);
  double fs[3] = {-st * ht[0], -st * ht[1], -st * ht[2]};
  if (m->coulomb == DEM_COULOMB_SPRING) {
    double fs2 = dem_dot(fs, fs);
    if (fs2 > flim * flim) {
      double s = fs2 > 0 ? flim / sqrt(fs2) : 0;
      for (int c = 0; c < 3; c++) {
        out->ft[c] = fs[c] * s;
        ht[c] *= s;
      }
    } else {
      for (int c = 0; c < 3; c++)
        out->ft[c] = fs[c] - ct * vt[c];
    }
  } else {
    double ft[3] = {fs[0] - ct * vt[0], fs[1] - ct * vt[1], fs[2] - ct * vt[2]};
    double f2 = dem_dot(ft, ft);
    if (f2 > flim * flim) {
      double s = f2 > 0 ? flim / sqrt(f2) : 0;
      for (int c = 0; c < 3; c++) {
        ft[c] *= s;
        ht[c] = st > 0 ? -(ft[c] + ct * vt[c]) / st : 0;
      }
    }
    for (int c = 0; c < 3; c++)
      out->ft[c] = ft[c];
  }
}

#endif
