/* The time step: the Rayleigh step of the seed-001 soil (R_min = 0.95 x 1.5 mm, 2550 kg/m3,
 * G = 1e8 Pa, nu = 0.3) is 2.4426e-5 s (seed 001 §2.2.2) and 15 % of it 3.664e-6 s; a step
 * above the stable limit is refused with the limit in the message; 99 % of it runs. */
#include "dem_test.h"

static WearScene *soil_scene(WearCtx *ctx, WearEffect **eff) {
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", eff)); /* defaults: seed001_soil, 65Mn */
  WearParticles *p = wear_scene_particles(s);
  double xyz[6] = {0, 0, 0.01, 0.01, 0, 0.01}, r[2] = {1.425e-3, 1.575e-3};
  int32_t mat[2] = {0, 0};
  CHECK_OK(ctx, wear_particles_add(p, 2, xyz, r, mat, 2550));
  CHECK_OK(ctx, wear_effect_set_string(*eff, "walls", "0,0,0, 0,0,1"));
  return s;
}

int main(void) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = soil_scene(ctx, &eff);
  CHECK_OK(ctx, wear_effect_set_real(eff, "duration", 1e-4));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  double tr = dem_series_last(s, "rayleigh_step"), dt = dem_series_last(s, "time_step");
  printf("Rayleigh step %.6e s, 15 %%: %.6e s, substep %.6e s\n", tr, dt,
         dem_series_last(s, "substep"));
  CHECK_CLOSE(tr, 2.4426e-5, 0.00005e-5, "seed 001 prints 2.4426e-5 s");
  CHECK_CLOSE(dt, 3.664e-6, 0.0005e-6, "seed 001: 15 % of the Rayleigh step");
  CHECK(dem_series_last(s, "substep") <= dt);
  wear_scene_destroy(&s);

  /* refused above the limit, by fraction and by seconds */
  s = soil_scene(ctx, &eff);
  CHECK_OK(ctx, wear_effect_set_real(eff, "time_step_fraction", 1.2));
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "above the stable limit 2.44255e-05 s");
  wear_scene_destroy(&s);
  s = soil_scene(ctx, &eff);
  CHECK_OK(ctx, wear_effect_set_real(eff, "time_step", 3e-5));
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "time step 3e-05 s is above");
  wear_scene_destroy(&s);

  /* 99 % of the limit runs (two spheres settling on a wall) and stays finite */
  s = soil_scene(ctx, &eff);
  CHECK_OK(ctx, wear_effect_set_real(eff, "time_step_fraction", 0.99));
  CHECK_OK(ctx, wear_effect_set_real(eff, "duration", 0.05));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 4));
  const double *x = dem_arr(s, WEAR_P_POSITION);
  printf("at 99 %% of the limit: z = %.6e, %.6e m after 0.2 s\n", x[2], x[5]);
  CHECK(isfinite(x[2]) && x[2] > 1.3e-3 && x[2] < 1.43e-3);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
