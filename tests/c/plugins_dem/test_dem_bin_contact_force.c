/* The per-triangle contact_force field (WEAR_LOC_SURFACE, 3 components, N): the mean force of
 * the particles on each tool triangle over the outer step, the load the elastic plugin puts on
 * the tool.  A small seed-001 bed (a few hundred spheres) is settled, then an 8-triangle plate
 * is driven through it at 1 m/s.  Checked, every outer step:
 *   - the sum of contact_force over the triangles equals the series' force (the same
 *     contacts, summed per triangle instead of in total): a conservation identity;
 *   - it is the mean over the outer step, also with 'accumulate' on (a force, not a sum);
 *   - the draft points against the motion. */
#include <stdint.h>

#include "dem_test.h"

static uint64_t lcg;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

static const double BX = 0.04, BY = 0.024, R = 1.5e-3;

static WearScene *bed(WearCtx *ctx, WearEffect **eff, int accumulate) {
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", eff));
  char walls[256];
  snprintf(walls, sizeof walls, "0,0,0, 0,0,1; 0,0,0, 1,0,0; %g,0,0, -1,0,0; 0,0,0, 0,1,0; "
           "0,%g,0, 0,-1,0", BX, BY);
  CHECK_OK(ctx, wear_effect_set_string(*eff, "walls", walls));
  CHECK_OK(ctx, wear_effect_set_real(*eff, "duration", 0.005));
  CHECK_OK(ctx, wear_effect_set_bool(*eff, "accumulate", accumulate));
  lcg = 77;
  WearParticles *p = wear_scene_particles(s);
  const double h = 2.25 * R;
  for (int k = 0; k < 5; k++)
    for (int j = 0; j < (int)(BY / h); j++)
      for (int i = 0; i < (int)(BX / h); i++) {
        double xyz[3] = {(i + 0.5) * h + 0.05 * R * urand(), (j + 0.5) * h + 0.05 * R * urand(),
                         (k + 0.5) * h};
        double r = R * (0.95 + 0.1 * urand());
        int32_t mat = 0;
        CHECK_OK(ctx, wear_particles_add(p, 1, xyz, &r, &mat, 2550));
      }
  /* plate in the y-z plane, y 4..20 mm, z 3..39 mm, 2 x 2 quads; made at x = 5 mm - 25 mm so
   * that with v = 1 m/s it reaches the bed (x = 0) at t = 0.02 s */
  double xyz[27];
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) {
      double *q = xyz + 3 * (3 * j + i);
      q[0] = 0.005 - 0.025;
      q[1] = 0.004 + 0.008 * i;
      q[2] = 0.003 + 0.018 * j;
    }
  int64_t tri[24];
  int t = 0;
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 2; i++) {
      int64_t a = 3 * j + i, b = a + 1, c = a + 4, d = a + 3;
      int64_t q[6] = {a, b, c, a, c, d};
      memcpy(tri + 6 * t++, q, sizeof q);
    }
  WearSurface *surf;
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 9, xyz, 8, tri, NULL, &surf));
  double v[3] = {1.0, 0, 0}, w[3] = {0, 0, 0}, o[3] = {0, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(surf, v, w, o));
  return s;
}

static void run_and_check(WearCtx *ctx, int accumulate) {
  WearEffect *eff;
  WearScene *s = bed(ctx, &eff, accumulate);
  CHECK_OK(ctx, wear_scene_setup(s));
  printf("accumulate %d: %lld spheres\n", accumulate,
         (long long)wear_particles_count(wear_scene_particles(s)));
  WearField *f = NULL;
  CHECK_OK(ctx, wear_scene_field(s, "contact_force", &f));
  CHECK(f != NULL);
  if (!f)
    return;
  CHECK(wear_field_ncomp(f) == 3);
  CHECK(!strcmp(wear_field_unit(f), "N"));
  int touched = 0;
  for (int step = 0; step < 9; step++) {
    CHECK_OK(ctx, wear_scene_run(s, 1));
    const double *d = wear_field_data(f);
    int64_t nt = wear_field_count(f);
    CHECK(nt == 8);
    double sum[3] = {0, 0, 0}, mag = 0;
    for (int64_t k = 0; k < nt; k++)
      for (int c = 0; c < 3; c++) {
        sum[c] += d[3 * k + c];
        mag += fabs(d[3 * k + c]);
      }
    double ser[3] = {dem_series_last(s, "force_x"), dem_series_last(s, "force_y"),
                     dem_series_last(s, "force_z")};
    double err = fabs(sum[0] - ser[0]) + fabs(sum[1] - ser[1]) + fabs(sum[2] - ser[2]);
    printf("  t = %.3f s: sum of contact_force (%.6g, %.6g, %.6g) N, series (%.6g, %.6g, %.6g) "
           "N, |diff| %.2e N\n",
           dem_series_last(s, "time"), sum[0], sum[1], sum[2], ser[0], ser[1], ser[2], err);
    /* the same contact forces summed in another order (per triangle, times dt / duration):
     * round-off only, 1e-12 of the sum of the magnitudes (~1e4 additions of 1e-16 each) */
    CHECK(err <= 1e-12 * mag + 1e-300);
    if (mag > 0) {
      touched++;
      CHECK(sum[0] < 0); /* the particles push the plate back against its +x motion */
    }
  }
  CHECK(touched >= 3); /* the plate is in the bed for the last 4 of the 9 outer steps */
  wear_scene_destroy(&s);
}

int main(void) {
  WearCtx *ctx = dem_ctx();
  run_and_check(ctx, 0);
  run_and_check(ctx, 1);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
