/* Velocity Verlet for spheres:
 *   v += F/m dt/2, w += T/I dt/2 (I = 2/5 m r^2)   (kick)
 *   x += v dt                                      (drift)
 *   forces at the new positions with the half-step velocities
 *   v += F/m dt/2, w += T/I dt/2                   (kick)
 * Orientation is not tracked (spheres).  Every loop is elementwise, so the serial loops and
 * the team loops (any thread count) give the same numbers bit for bit: each element goes
 * through the same expressions in the same order.
 *
 * The range loops are what each thread of dem.c's parallel sub-step loop runs on its own
 * particles [i0, i1) (dem_forces_range: the same range for the walls pass, so a particle's
 * walls, kick, drift and displacement check all run on one thread and need no barrier
 * between them). */
#include "dem.h"

static inline void kick_one(int64_t i, double *v, double *w, const double *f, const double *t,
                            const double *m, const double *r, double half_dt) {
  const double a = half_dt / m[i];
  const double b = half_dt / (0.4 * m[i] * r[i] * r[i]);
  for (int k = 0; k < 3; k++) {
    v[3 * i + k] += a * f[3 * i + k];
    w[3 * i + k] += b * t[3 * i + k];
  }
}

void dem_kick(int64_t n, double *v, double *w, const double *f, const double *t,
              const double *m, const double *r, double half_dt) {
  for (int64_t i = 0; i < n; i++)
    kick_one(i, v, w, f, t, m, r, half_dt);
}

void dem_drift(int64_t n, double *x, const double *v, double dt) {
  for (int64_t i = 0; i < 3 * n; i++)
    x[i] += v[i] * dt;
}

double dem_kick_drift_range(int64_t i0, int64_t i1, double *x, double *v, double *w,
                            const double *f, const double *t, const double *m, const double *r,
                            double half_dt, double dt, const double *x_ref) {
  double dmax = 0;
  for (int64_t i = i0; i < i1; i++) {
    kick_one(i, v, w, f, t, m, r, half_dt);
    double d[3];
    for (int k = 0; k < 3; k++) { /* the serial drift's x += v dt, element by element */
      x[3 * i + k] += v[3 * i + k] * dt;
      d[k] = x[3 * i + k] - x_ref[3 * i + k];
    }
    const double d2 = dem_dot(d, d);
    dmax = d2 > dmax ? d2 : dmax;
  }
  return dmax;
}

void dem_kick_range(int64_t i0, int64_t i1, double *v, double *w, double *f, double *t,
                    const double *m, const double *r, double half_dt, const uint8_t *asleep) {
  for (int64_t i = i0; i < i1; i++) {
    if (asleep && asleep[i]) /* held in place: dem_sleep_hold's zero force and torque */
      for (int k = 0; k < 3; k++)
        f[3 * i + k] = t[3 * i + k] = 0;
    kick_one(i, v, w, f, t, m, r, half_dt);
  }
}
