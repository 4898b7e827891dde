/* Accuracy against cost of the number of DEM windows, with the real 'dem' effect: the bed and
 * turning disc of tests/c/plugins_archard/test_archard_dem.c (232 seed-001 spheres, 40 ms
 * windows, W exaggerated to 1e-6 m^2/N) worn to s = 160 m of the reference travel with the
 * rate test off, so the windows are 160 m / max_step: 2 to 32.  The error: the largest
 * difference of the disc's node heights from the 32-window run, over its largest depth.  The
 * DEM is deterministic; one run each (a window costs ~0.3 s).  CSV on stdout.  Build and run:
 * bench/wear_dem_windows.sh (needs the dem plugin built). */
#include <stdio.h>
#include <time.h>

#include "scar_model.h" /* the ring mesh of the disc */

#define CHECK_OK(ctx, expr)                                                                   \
  do {                                                                                        \
    if ((expr) != WEAR_OK) {                                                                  \
      fprintf(stderr, "%s: %s\n", #expr, wear_ctx_last_error(ctx));                           \
      exit(1);                                                                                \
    }                                                                                         \
  } while (0)

static const double BX = 0.024, R = 1.5e-3, OMEGA = 5; /* rad/s */
static const double R_BIN = 0.012;
enum { NSIDE = 12, NRING = 2, NLAYER = 8 };
static const double T_WIN = 0.04, W_EXAG = 1e-6, S_END = 160;

static uint64_t lcg;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void quiet(void *user, int level, const char *message) {
  (void)user;
  if (level >= WEAR_LOG_WARNING)
    fprintf(stderr, "[log %d] %s\n", level, message);
}

/* A scene with the 'dem' effect, the bin's walls and the disc as its floor. */
static WearScene *box_scene(WearCtx *ctx, const ScarBall *d, WearSurface **disc, int turning) {
  WearScene *s = NULL;
  WearEffect *dem;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", &dem));
  /* a round bin: NSIDE planes at R_BIN from the axis, normals inwards */
  char walls[2048];
  int n = 0;
  for (int k = 0; k < NSIDE; k++) {
    const double a = 2 * M_PI * k / NSIDE;
    n += snprintf(walls + n, sizeof walls - (size_t)n, "%s%.9g,%.9g,0, %.9g,%.9g,0",
                  k ? "; " : "", 0.5 * BX + R_BIN * cos(a), 0.5 * BX + R_BIN * sin(a), -cos(a),
                  -sin(a));
  }
  CHECK_OK(ctx, wear_effect_set_string(dem, "walls", walls));
  CHECK_OK(ctx, wear_effect_set_string(dem, "domain", "-0.01,-0.01,-0.01, 0.034,0.034,0.1"));
  CHECK_OK(ctx, wear_effect_set_real(dem, "duration", T_WIN));
  CHECK_OK(ctx, wear_scene_add_surface(s, "disc", d->nn, d->xyz, d->nt, d->tris, NULL, disc));
  if (turning) {
    double v0[3] = {0, 0, 0}, w[3] = {0, 0, OMEGA}, o[3] = {0.5 * BX, 0.5 * BX, 0};
    CHECK_OK(ctx, wear_surface_set_motion(*disc, v0, w, o));
  }
  return s;
}

/* Wear the disc to S_END with one window per max_step; returns the wall time, fills z. */
static double run(WearCtx *ctx, const ScarBall *d, const double *pos, const double *rad,
                  const int32_t *mat, int64_t np, double max_step, double *z, int *windows) {
  WearSurface *disc;
  WearScene *s = box_scene(ctx, d, &disc, 1);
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
  const double t0 = now();
  *windows = 0;
  while (wear_effect_clock(e) < S_END * (1 - 1e-12) && *windows < 1000) {
    CHECK_OK(ctx, wear_scene_step(s));
    (*windows)++;
  }
  const double wall = now() - t0;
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
  if (scar_ball_make(&d, 1.0, 1.01 * R_BIN / cos(M_PI / NSIDE), NRING))
    return 1;
  for (int64_t i = 0; i < d.nn; i++) {
    d.xyz[3 * i] += 0.5 * BX;
    d.xyz[3 * i + 1] += 0.5 * BX;
    d.xyz[3 * i + 2] = 0;
  }
  for (int64_t t = 0; t < d.nt; t++) {
    int64_t sw = d.tris[3 * t + 1];
    d.tris[3 * t + 1] = d.tris[3 * t + 2];
    d.tris[3 * t + 2] = sw;
  }
  /* settle once on the disc at rest */
  WearSurface *disc;
  WearScene *bed = box_scene(ctx, &d, &disc, 0);
  lcg = 2026;
  const double h = 2.25 * R;
  for (int k = 0; k < NLAYER; k++)
    for (int j = 0; j < (int)(BX / h); j++)
      for (int i = 0; i < (int)(BX / h); i++) {
        double xyz[3] = {(i + 0.5) * h + 0.05 * R * urand(), (j + 0.5) * h + 0.05 * R * urand(),
                         (k + 0.5) * h};
        double r = R * (0.95 + 0.1 * urand());
        int32_t mat = 0;
        if (hypot(xyz[0] - 0.5 * BX, xyz[1] - 0.5 * BX) > R_BIN - 1.1 * R)
          continue;
        CHECK_OK(ctx, wear_particles_add(wear_scene_particles(bed), 1, xyz, &r, &mat, 2550));
      }
  CHECK_OK(ctx, wear_scene_setup(bed));
  CHECK_OK(ctx, wear_scene_run(bed, 2));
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
