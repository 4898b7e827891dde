/* Accuracy against cost of the number of DEM windows, with the real 'dem' effect: the bed and
 * turning disc of tests/c/plugins_archard/test_archard_dem.c (232 seed-001 spheres, 40 ms
 * windows, W exaggerated to 1e-6 m^2/N) worn to s = 160 m of the reference travel with the
 * rate test off, so the windows are 160 m / max_step: 2 to 32.  The error: the largest
 * difference of the disc's node heights from the 32-window run, over its largest depth.  The
 * DEM is deterministic; one run each (a window costs ~0.3 s).  CSV on stdout.  Build and run:
 * bench/wear_dem_windows.sh (needs the dem plugin built). */
#include <stdio.h>

#define CHECK_OK(ctx, expr)                                                                   \
  do {                                                                                        \
    if ((expr) != WEAR_OK) {                                                                  \
      fprintf(stderr, "%s: %s\n", #expr, wear_ctx_last_error(ctx));                           \
      exit(1);                                                                                \
    }                                                                                         \
  } while (0)

#include "dem_bed.h" /* tests/c/plugins_archard: the bin, the disc, the settled bed */
#include "test_ctx.h" /* tests/c: test_now */

static const double S_END = 160;

static void quiet(void *user, int level, const char *message) {
  (void)user;
  if (level >= WEAR_LOG_WARNING)
    fprintf(stderr, "[log %d] %s\n", level, message);
}

/* Wear the disc to S_END with one window per max_step; returns the wall time, fills z. */
static double run(WearCtx *ctx, const ScarBall *d, const double *pos, const double *rad,
                  const int32_t *mat, int64_t np, double max_step, double *z, int *windows) {
  WearSurface *disc;
  WearScene *s = dem_bed_scene(ctx, d, &disc, 1);
  CHECK_OK(ctx, wear_particles_add(wear_scene_particles(s), np, pos, rad, mat, 2550));
  WearEffect *e;
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  CHECK_OK(ctx, wear_effect_set_real(e, "W", W_EXAG));
  CHECK_OK(ctx, wear_effect_set_real(e, "window_distance", OMEGA * 0.006 * T_WIN));
  CHECK_OK(ctx, wear_effect_set_real(e, "target_distance", S_END));
  CHECK_OK(ctx, wear_effect_set_real(e, "max_step", max_step));
  CHECK_OK(ctx, wear_effect_set_real(e, "min_step", max_step));
  CHECK_OK(ctx, wear_effect_set_real(e, "stats_tolerance", 10)); /* the rate test off */
  CHECK_OK(ctx, wear_scene_setup(s));
  const double t0 = test_now();
  *windows = 0;
  while (wear_effect_clock(e) < S_END * (1 - 1e-12) && *windows < 1000) {
    CHECK_OK(ctx, wear_scene_step(s));
    (*windows)++;
  }
  const double wall = test_now() - t0;
  for (int64_t i = 0; i < d->nn; i++)
    z[i] = wear_surface_nodes(disc)[3 * i + 2];
  wear_scene_destroy(&s);
  return wall;
}

int main(void) {
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx))
    return 1;
  wear_ctx_set_log(ctx, quiet, NULL, WEAR_LOG_WARNING);
  ScarBall d;
  if (dem_bed_disc(&d))
    return 1;
  /* settle once on the disc at rest */
  WearScene *bed = dem_bed_settled(ctx, &d);
  WearParticles *pb = wear_scene_particles(bed);
  const int64_t np = wear_particles_count(pb);
  double *pos = malloc((size_t)np * 3 * sizeof *pos), *rad = malloc((size_t)np * sizeof *rad);
  int32_t *mat = malloc((size_t)np * sizeof *mat);
  memcpy(pos, wear_particles_array(pb, WEAR_P_POSITION), (size_t)np * 3 * sizeof *pos);
  memcpy(rad, wear_particles_array(pb, WEAR_P_RADIUS), (size_t)np * sizeof *rad);
  memcpy(mat, wear_particles_material(pb), (size_t)np * sizeof *mat);
  wear_scene_destroy(&bed);
  const double steps[] = {5, 10, 20, 40, 80}; /* the first is the reference */
  double *zref = malloc((size_t)d.nn * sizeof *zref), *z = malloc((size_t)d.nn * sizeof *z);
  printf("max_step_m,windows,wall_s,max_depth_m,profile_error\n");
  for (int k = 0; k < 5; k++) {
    int windows;
    const double wall = run(ctx, &d, pos, rad, mat, np, steps[k], k ? z : zref, &windows);
    double depth = 0, err = 0;
    for (int64_t i = 0; i < d.nn; i++) {
      depth = fmax(depth, -(k ? z : zref)[i]);
      if (k)
        err = fmax(err, fabs(z[i] - zref[i]));
    }
    double dref = 0;
    for (int64_t i = 0; i < d.nn; i++)
      dref = fmax(dref, -zref[i]);
    printf("%g,%d,%.4g,%.6g,%.6g\n", steps[k], windows, wall, depth, err / dref);
    fflush(stdout);
  }
  free(pos), free(rad), free(mat), free(zref), free(z);
  scar_ball_free(&d);
  wear_ctx_destroy(&ctx);
  return 0;
}
