/* Hard cases through the public API: an initial overlap of 20 % of the radius, a particle fired
 * at 50 m/s into a small packing, particles leaving the domain (removed, counted, warned about),
 * and a non-finite state (stops the run naming the particle and the step). */
#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3;

static void overlap20(void) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.6, 0.5, 0.3, &eff);
  wear_effect_set_real(eff, "gravity_z", 0);
  wear_effect_set_real(eff, "duration", 1e-3);
  dem_add(s, 0, 0, 0, R, RHO, 0, 0, 0);
  dem_add(s, 2 * R - 0.2 * R, 0, 0, R, RHO, 0, 0, 0);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 2));
  const double *x = dem_arr(s, WEAR_P_POSITION), *v = dem_arr(s, WEAR_P_VELOCITY);
  printf("20 %% overlap: separated to %.4f R at %.3f / %.3f m/s, momentum %.2e\n",
         (x[3] - x[0]) / R, v[0], v[3], v[0] + v[3]);
  CHECK(x[3] - x[0] > 2 * R);
  CHECK(isfinite(v[0]) && v[0] < 0 && v[3] > 0);
  CHECK(fabs(v[0] + v[3]) < 1e-12 * fabs(v[3]));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static void fired_and_escaping(void) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.6, 0.5, 0.3, &eff);
  wear_effect_set_string(eff, "walls", "0,0,0, 0,0,1");
  wear_effect_set_string(eff, "domain", "-0.05,-0.05,-0.01, 0.05,0.05,0.1");
  wear_effect_set_real(eff, "duration", 2e-3);
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      for (int k = 0; k < 3; k++)
        dem_add(s, (i - 1.5) * 2 * R, (j - 1.5) * 2 * R, R + k * 2 * R, R, RHO, 0, 0, 0);
  dem_add(s, 0.2 * R, 0.1 * R, 8 * R, R, RHO, 0, 0, -50);   /* fired into the packing */
  dem_add(s, 0.02, 0, 0.05, R, RHO, 20, 0, 0);             /* leaves through x = 0.05 */
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 5));
  double n = dem_series_last(s, "particles");
  printf("fired at 50 m/s + one escaping: %.0f particles left of 50, kinetic energy %.3e J\n", n,
         dem_series_last(s, "kinetic_energy"));
  CHECK(n < 50 && n >= 30);
  CHECK(strstr(dem_log, "left the domain") != NULL);
  const double *x = dem_arr(s, WEAR_P_POSITION);
  for (int64_t i = 0; i < (int64_t)n; i++)
    CHECK(isfinite(x[3 * i]) && x[3 * i + 2] > 0);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static void nonfinite(void) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.6, 0.5, 0.3, &eff);
  wear_effect_set_real(eff, "duration", 1e-4);
  dem_add(s, 0, 0, 0, R, RHO, 0, 0, 0);
  dem_add(s, 0.01, 0, 0, R, RHO, 0, 0, 0);
  CHECK_OK(ctx, wear_scene_setup(s));
  dem_arr(s, WEAR_P_VELOCITY)[3] = NAN;
  CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_SOLVER, "particle 1 (id 1)");
  printf("non-finite: %s\n", wear_ctx_last_error(ctx));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

int main(void) {
  overlap20();
  fired_and_escaping();
  nonfinite();
  CHECK_DONE();
}
