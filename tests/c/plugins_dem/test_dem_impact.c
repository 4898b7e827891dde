/* Analytic Hertz impacts through the public scene API: a sphere on a plane wall and two
 * spheres head on, elastic (e = 1): maximum overlap, peak force and contact duration against
 * Hertz theory; then the restitution that comes out of the damping model against the input e,
 * for EDEM's beta(e) map and the exact map, with and without the attractive-force clamp. */
#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3;

typedef struct Impact {
  double dmax, fmax, t_in, t_out, v_out;
} Impact;

/* Run outer steps of one time step each until the contact has ended; wall: sphere on the plane
 * z = 0; otherwise two spheres along x. */
static Impact impact(int wall, double v0, double e, double dt, const char *map, int clamp) {
  Impact out = {0, 0, NAN, NAN, NAN};
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, e, 0.5, 0.0, &eff);
  wear_effect_set_real(eff, "time_step", dt);
  wear_effect_set_real(eff, "duration", dt);
  wear_effect_set_real(eff, "gravity_z", 0);
  wear_effect_set_string(eff, "rolling", "none");
  wear_effect_set_string(eff, "restitution_map", map);
  wear_effect_set_bool(eff, "clamp_attractive", clamp);
  const double gap = 2 * v0 * dt;
  if (wall) {
    wear_effect_set_string(eff, "walls", "0,0,0, 0,0,1");
    dem_add(s, 0, 0, R + gap, R, RHO, 0, 0, -v0);
  } else {
    dem_add(s, -R - gap / 2, 0, 0, R, RHO, 0.5 * v0, 0, 0);
    dem_add(s, R + gap / 2, 0, 0, R, RHO, -0.5 * v0, 0, 0);
  }
  CHECK_OK(ctx, wear_scene_setup(s));
  double prev = -gap, t = 0;
  for (int k = 0; k < 2000000; k++) {
    CHECK_OK(ctx, wear_scene_step(s));
    t += dt;
    const double *x = dem_arr(s, WEAR_P_POSITION), *f = dem_arr(s, WEAR_P_FORCE);
    double delta = wall ? R - x[2] : 2 * R - (x[3] - x[0]);
    double force = wall ? f[2] : -f[0];
    if (delta > out.dmax)
      out.dmax = delta;
    if (force > out.fmax)
      out.fmax = force;
    if (prev <= 0 && delta > 0)
      out.t_in = t - dt * delta / (delta - prev);
    if (prev > 0 && delta <= 0) {
      out.t_out = t - dt * delta / (delta - prev);
      const double *v = dem_arr(s, WEAR_P_VELOCITY);
      out.v_out = wall ? v[2] : v[3] - v[0];
      break;
    }
    prev = delta;
  }
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  return out;
}

static void hertz_case(int wall) {
  const double E = 2 * G * (1 + NU), estar = 1 / (2 * (1 - NU * NU) / E);
  const double m = dem_sphere_mass(R, RHO);
  const double mstar = wall ? m : m / 2, rstar = wall ? R : R / 2, v0 = 1.0;
  const double dmax = pow(15 * mstar * v0 * v0 / (16 * estar * sqrt(rstar)), 0.4);
  const double fmax = 4.0 / 3.0 * estar * sqrt(rstar) * pow(dmax, 1.5);
  const double th = 2.87 * pow(mstar * mstar / (rstar * estar * estar * v0), 0.2);
  /* t_c = 2 (delta_max / v0) int_0^1 dx / sqrt(1 - x^{5/2}) = 2.9432 delta_max / v0 */
  const double th_exact = 2.9432 * dmax / v0;
  Impact r = impact(wall, v0, 1.0, th / 4000, "edem", 0);
  double dur = r.t_out - r.t_in;
  printf("%s: delta_max %.6e m (Hertz %.6e, %+.3f %%), F_max %.6e N (Hertz %.6e, %+.3f %%), "
         "duration %.6e s (2.87 formula %.6e, %+.3f %%; exact %.6e, %+.3f %%), v_out/v_in "
         "%.6f\n",
         wall ? "sphere-wall" : "sphere-sphere", r.dmax, dmax, 100 * (r.dmax / dmax - 1),
         r.fmax, fmax, 100 * (r.fmax / fmax - 1), dur, th, 100 * (dur / th - 1), th_exact,
         100 * (dur / th_exact - 1), r.v_out / v0);
  CHECK_CLOSE(r.dmax / dmax, 1, 0.005, "Hertz maximum overlap, dt = T_h/4000");
  CHECK_CLOSE(r.fmax / fmax, 1, 0.005, "Hertz peak force");
  CHECK_CLOSE(dur / th_exact, 1, 0.005, "Hertz contact duration 2.9432 delta_max / v");
  CHECK_CLOSE(dur / th, 1, 0.01, "EDEM's T_h = 2.87 (m*^2/(R* E*^2 v))^(1/5) is rounded");
  CHECK_CLOSE(r.v_out / v0, 1, 1e-4, "e = 1 is elastic");
}

int main(void) {
  hertz_case(1);
  hertz_case(0);
  /* restitution sweep */
  static const double es[] = {0.1, 0.3, 0.5, 0.6, 0.8, 0.95};
  static const char *maps[] = {"edem", "exact"};
  const double th = 9.6e-5;
  for (int mp = 0; mp < 2; mp++)
    for (int clamp = 0; clamp < 2; clamp++)
      for (size_t k = 0; k < sizeof es / sizeof es[0]; k++) {
        Impact r = impact(1, 1.0, es[k], th / 1000, maps[mp], clamp);
        double eo = r.v_out / 1.0;
        printf("restitution map %s clamp %d: e in %.3f out %.4f (%+.2f %%)\n", maps[mp], clamp,
               es[k], eo, 100 * (eo / es[k] - 1));
        if (mp == 1 || clamp == 0)
          CHECK_CLOSE(eo / es[k], 1, 0.005,
                      "unclamped EDEM map and the exact map: e out = e in to 0.5 % at "
                      "dt = T_h/1000");
        if (mp == 0 && clamp == 1 && es[k] == 0.6)
          CHECK_CLOSE(eo, 0.632, 0.01, "PHYSICS.md: 0.6 gives 0.632 measured with clamping");
      }
  CHECK_DONE();
}
