/* Tangential contact and rolling friction against rigid-body closed forms, through the public
 * API:
 *   sliding: a sphere put on a plane with speed v0 and no spin slides with deceleration mu g
 *            until it rolls, at t_s = 2 v0 / (7 mu g), with 5/7 v0;
 *   rolling: a sphere rolling without slip (w = v / R) on a plane decelerates at
 *            (5/7) mu_r g under EDEM's standard rolling friction (torque mu_r F_n R) and stops
 *            at v0 / a; on a wall the RVD model gives the same (R* = R, w_rel = w).
 * Both Coulomb settings give the same sliding deceleration (the tangential damping is dropped
 * (spring) or included in the cut-back force (total)). */
#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3, GRAV = 9.81;

/* Equilibrium overlap under gravity on a wall of the same material. */
static double rest_overlap(void) {
  const double E = 2 * G * (1 + NU), estar = 1 / (2 * (1 - NU * NU) / E);
  double m = dem_sphere_mass(R, RHO);
  return pow(m * GRAV / (4.0 / 3.0 * estar * sqrt(R)), 2.0 / 3.0);
}

static void sliding(const char *coulomb) {
  const double mu = 0.3, v0 = 0.5;
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, mu, 0.0, &eff);
  wear_effect_set_string(eff, "walls", "0,0,0, 0,0,1");
  wear_effect_set_string(eff, "rolling", "none");
  wear_effect_set_string(eff, "coulomb", coulomb);
  const double ts = 2 * v0 / (7 * mu * GRAV);
  wear_effect_set_real(eff, "duration", ts / 20);
  dem_add(s, 0, 0, R - rest_overlap(), R, RHO, v0, 0, 0);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 4)); /* t = ts / 5 */
  double v_fifth = dem_arr(s, WEAR_P_VELOCITY)[0];
  CHECK_OK(ctx, wear_scene_run(s, 6)); /* t = ts / 2: still sliding */
  double v_half = dem_arr(s, WEAR_P_VELOCITY)[0];
  CHECK_OK(ctx, wear_scene_run(s, 20)); /* t = 1.5 ts: rolling */
  double v_end = dem_arr(s, WEAR_P_VELOCITY)[0], w_end = dem_arr(s, WEAR_P_OMEGA)[1];
  double a = (v_fifth - v_half) / (ts / 2 - ts / 5), a0 = (v0 - v_fifth) / (ts / 5);
  printf("sliding (%s): deceleration %.5f m/s^2 (mu g = %.5f, %+.3f %%; over the first fifth "
         "%+.3f %%), rolling speed %.6f m/s (5/7 v0 = %.6f, %+.3f %%), w R / v = %.6f\n",
         coulomb, a, mu * GRAV, 100 * (a / (mu * GRAV) - 1), 100 * (a0 / (mu * GRAV) - 1),
         v_end, 5.0 / 7.0 * v0,
         100 * (v_end / (5.0 / 7.0 * v0) - 1), w_end * R / v_end);
  CHECK_CLOSE(a / (mu * GRAV), 1, 0.005, "Coulomb sliding: F_t = mu F_n = mu m g");
  if (!strcmp(coulomb, "total"))
    CHECK_CLOSE(a0 / (mu * GRAV), 1, 0.005, "total: |F_t| <= mu F_n from the first step");
  else /* spring (LIGGGHTS): the first step of a contact has no spring yet and an unlimited
        * damping force c_t v_t, which here takes ~1.4 % of the momentum (docs/dem.md) */
    CHECK(a0 / (mu * GRAV) > 1.05);
  CHECK_CLOSE(v_end / (5.0 / 7.0 * v0), 1, strcmp(coulomb, "total") ? 0.05 : 0.005,
              "end of slip: v = 5/7 v0 for a solid sphere");
  CHECK_CLOSE(w_end * R / v_end, 1, 0.005, "rolling without slip (lever R - delta/2)");
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static void rolling(const char *model) {
  const double mur = 0.1, v0 = 0.1, a_th = 5.0 / 7.0 * mur * GRAV, tstop = v0 / a_th;
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.5, mur, &eff);
  wear_effect_set_string(eff, "walls", "0,0,0, 0,0,1");
  wear_effect_set_string(eff, "rolling", model);
  wear_effect_set_real(eff, "duration", tstop / 10);
  double z = R - rest_overlap();
  dem_add(s, 0, 0, z, R, RHO, v0, 0, 0);
  dem_arr(s, WEAR_P_OMEGA)[1] = v0 / (R - 0.5 * rest_overlap());
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 5));
  double v_half = dem_arr(s, WEAR_P_VELOCITY)[0];
  double x_half = dem_arr(s, WEAR_P_POSITION)[0];
  CHECK_OK(ctx, wear_scene_run(s, 7));
  double v_end = dem_arr(s, WEAR_P_VELOCITY)[0], x_end = dem_arr(s, WEAR_P_POSITION)[0];
  double a = (v0 - v_half) / (tstop / 2);
  double x_stop = v0 * v0 / (2 * a_th);
  printf("rolling (%s): deceleration %.5f m/s^2 ((5/7) mu_r g = %.5f, %+.3f %%), x(t/2) %.6f "
         "(closed form %.6f), stop distance %.6f m (closed form %.6f, %+.3f %%), v at 1.2 "
         "t_stop %.2e m/s\n",
         model, a, a_th, 100 * (a / a_th - 1), x_half, v0 * tstop / 2 - a_th * tstop * tstop / 8,
         x_end, x_stop, 100 * (x_end / x_stop - 1), v_end);
  CHECK_CLOSE(a / a_th, 1, 0.01, "rolling resistance mu_r F_n R, I = 2/5 m R^2");
  CHECK_CLOSE(x_end / x_stop, 1, 0.01, "stopping distance v0^2 / (2 a)");
  CHECK(fabs(v_end) < 0.01 * v0);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

int main(void) {
  sliding("spring");
  sliding("total");
  rolling("standard");
  rolling("rvd");
  CHECK_DONE();
}
