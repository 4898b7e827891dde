/* Sleeping (sleep_distance, sleep_speed): particles far from the tool that came to rest are
 * frozen for the outer step.  On a small settled seed-001 bed:
 *   - with no tool every particle at rest sleeps: the bed is then exactly still (positions
 *     unchanged bit for bit, kinetic energy 0) and the series counts them all;
 *   - a sphere dropped onto the sleeping bed does not pass through it (sleepers are obstacles)
 *     and wakes the sleepers it touches at the next outer step, also when particles were
 *     added in between;
 *   - with a plate moving through the bed, every sleeper (velocity exactly 0) lies farther
 *     than sleep_distance from the box the plate sweeps, and particles near it are awake;
 *   - a restart from a checkpoint with sleeping on continues bit-identically;
 *   - with wake_speed above the dropped sphere's speed nothing is woken. */
#include <stdint.h>

#include "dem_test.h"

static uint64_t lcg;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

static const double BX = 0.045, BY = 0.024, R = 1.5e-3;

static WearScene *bed(WearCtx *ctx, WearEffect **eff, WearSurface **tool) {
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", eff));
  char walls[256];
  snprintf(walls, sizeof walls, "0,0,0, 0,0,1; 0,0,0, 1,0,0; %g,0,0, -1,0,0; 0,0,0, 0,1,0; "
           "0,%g,0, 0,-1,0", BX, BY);
  CHECK_OK(ctx, wear_effect_set_string(*eff, "walls", walls));
  CHECK_OK(ctx, wear_effect_set_real(*eff, "duration", 0.005));
  lcg = 4242;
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
  /* a vertical plate y 6..18 mm, z 4..30 mm, made at x = -160 mm (outside the bin): set
   * moving at 1 m/s at t = 0.11 s it is at x(t) = -0.16 + t (the DEM's clock) */
  double xyz[12] = {-0.16, 0.006, 0.004, -0.16, 0.018, 0.004, -0.16, 0.018, 0.03,
                    -0.16, 0.006, 0.03};
  int64_t tri[6] = {0, 1, 2, 0, 2, 3};
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 4, xyz, 2, tri, NULL, tool));
  return s;
}

static double *copy(WearScene *s, int which) {
  int64_t n = wear_particles_count(wear_scene_particles(s));
  double *c = malloc((size_t)n * 3 * sizeof *c);
  memcpy(c, dem_arr(s, which), (size_t)n * 3 * sizeof *c);
  return c;
}

/* wake_speed above the dropped sphere's speed: it still stops on the sleeping bed (sleepers
 * are obstacles) but wakes nobody */
static void wake_threshold(WearCtx *ctx) {
  WearEffect *eff;
  WearSurface *tool;
  WearScene *s = bed(ctx, &eff, &tool);
  CHECK_OK(ctx, wear_effect_set_real(eff, "sleep_distance", 0.01));
  CHECK_OK(ctx, wear_effect_set_real(eff, "sleep_speed", 0.01));
  CHECK_OK(ctx, wear_effect_set_real(eff, "wake_speed", 1.0));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 20));
  const int64_t n = wear_particles_count(wear_scene_particles(s));
  CHECK(dem_series_last(s, "sleeping") == n);
  double ztop = 0;
  for (int64_t i = 0; i < n; i++)
    ztop = fmax(ztop, dem_arr(s, WEAR_P_POSITION)[3 * i + 2] + dem_arr(s, WEAR_P_RADIUS)[i]);
  dem_add(s, 0.5 * BX, 0.5 * BY, ztop + 1.1 * R, R, 2550, 0, 0, -0.5);
  CHECK_OK(ctx, wear_scene_run(s, 2));
  double woke = n - dem_series_last(s, "sleeping");
  double zdrop = dem_arr(s, WEAR_P_POSITION)[3 * n + 2];
  printf("wake_speed 1 m/s: dropped sphere at z %.2f mm (bed top %.2f mm), %.0f woken\n",
         1e3 * zdrop, 1e3 * ztop, woke);
  CHECK(woke == 0);
  CHECK(zdrop > ztop - 2 * R);
  wear_scene_destroy(&s);
}

int main(void) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearSurface *tool;
  WearScene *s = bed(ctx, &eff, &tool);
  CHECK_OK(ctx, wear_effect_set_real(eff, "sleep_distance", 0.01));
  CHECK_OK(ctx, wear_effect_set_real(eff, "sleep_speed", 0.01));
  CHECK_OK(ctx, wear_scene_setup(s));
  WearParticles *p = wear_scene_particles(s);
  const int64_t n = wear_particles_count(p);

  /* 1. the plate waits 160 mm away, far beyond sleep_distance = 10 mm: the lattice falls,
   * settles, and every sphere that comes to rest sleeps; a sleeping bed is exactly still */
  CHECK_OK(ctx, wear_scene_run(s, 1));
  printf("%lld spheres; after 5 ms (falling) %.0f asleep\n", (long long)n,
         dem_series_last(s, "sleeping"));
  CHECK(dem_series_last(s, "sleeping") == 0); /* falling spheres are not at rest */
  CHECK_OK(ctx, wear_scene_run(s, 15));
  double *x0 = NULL;
  int all_at = -1;
  for (int k = 16; k < 20; k++) {
    if (all_at < 0 && dem_series_last(s, "sleeping") == n) {
      all_at = k;
      x0 = copy(s, WEAR_P_POSITION);
    }
    CHECK_OK(ctx, wear_scene_run(s, 1));
  }
  printf("all %lld asleep after %d outer steps (%.3f s)\n", (long long)n, all_at,
         0.005 * all_at);
  CHECK(all_at > 0 && x0 != NULL);
  if (!x0)
    x0 = copy(s, WEAR_P_POSITION);
  CHECK(!memcmp(x0, dem_arr(s, WEAR_P_POSITION), (size_t)n * 3 * sizeof *x0));
  CHECK(dem_series_last(s, "kinetic_energy") == 0);

  /* 2. a sphere dropped at 0.5 m/s onto the sleeping bed: it stops on top, and wakes the
   * sleepers it touches at the next outer step */
  double ztop = 0;
  for (int64_t i = 0; i < n; i++)
    ztop = fmax(ztop, x0[3 * i + 2] + dem_arr(s, WEAR_P_RADIUS)[i]);
  dem_add(s, 0.5 * BX, 0.5 * BY, ztop + 1.1 * R, R, 2550, 0, 0, -0.5);
  CHECK_OK(ctx, wear_scene_run(s, 1));
  /* particles added between the steps (as the moving window does) must not lose the marks
   * of the sleepers touched in the last step: one more sphere, 20 mm above a far corner */
  dem_add(s, BX - 2 * R, BY - 2 * R, ztop + 0.02, R, 2550, 0, 0, 0);
  CHECK_OK(ctx, wear_scene_run(s, 1));
  double woke = n - dem_series_last(s, "sleeping");
  double zdrop = dem_arr(s, WEAR_P_POSITION)[3 * n + 2];
  printf("dropped sphere: z %.2f mm (bed top %.2f mm); %.0f sleepers woken\n", 1e3 * zdrop,
         1e3 * ztop, woke);
  CHECK(zdrop > ztop - 2 * R); /* it rests in the top layer, not inside the bed */
  CHECK(woke >= 1);

  /* 3. the plate comes through at 1 m/s: sleepers (v exactly 0) are all farther than
   * sleep_distance from the box the plate sweeps in the outer step */
  double v[3] = {1.0, 0, 0}, w[3] = {0, 0, 0}, o[3] = {0, 0, 0};
  CHECK(fabs(dem_series_last(s, "time") - 0.11) < 1e-12);
  CHECK_OK(ctx, wear_surface_set_motion(tool, v, w, o)); /* at x = -50 mm now */
  CHECK_OK(ctx, wear_scene_run(s, 13));                 /* to x = 15 mm */
  double *xs = copy(s, WEAR_P_POSITION), *vs = copy(s, WEAR_P_VELOCITY);
  double tn = dem_series_last(s, "time");
  /* the swept box of the last outer step: x in [plate at tn - 5 ms, plate at tn] */
  double lo[3] = {-0.16 + (tn - 0.005), 0.006, 0.004}, hi[3] = {-0.16 + tn, 0.018, 0.03};
  int64_t m = wear_particles_count(p), sleepers = 0, bad = 0, near_awake = 0, near = 0;
  for (int64_t i = 0; i < m; i++) {
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
      double d = xs[3 * i + k] < lo[k] ? lo[k] - xs[3 * i + k]
                 : xs[3 * i + k] > hi[k] ? xs[3 * i + k] - hi[k] : 0;
      d2 += d * d;
    }
    int still = vs[3 * i] == 0 && vs[3 * i + 1] == 0 && vs[3 * i + 2] == 0;
    sleepers += still;
    if (still && sqrt(d2) <= 0.01)
      bad++;
    if (sqrt(d2) < 0.005) {
      near++;
      near_awake += !still;
    }
  }
  printf("plate at x = %.1f mm: %lld sleepers (series %.0f), %lld of them within the sleep "
         "distance; %lld of %lld particles within 5 mm of the plate awake\n",
         1e3 * (-0.16 + tn), (long long)sleepers, dem_series_last(s, "sleeping"),
         (long long)bad, (long long)near_awake, (long long)near);
  CHECK(sleepers == dem_series_last(s, "sleeping"));
  CHECK(bad == 0);
  CHECK(near > 0 && near_awake == near);
  CHECK(sleepers > m / 4); /* the far end of the bin sleeps */
  free(xs);
  free(vs);

  /* 4. checkpoint, 2 more outer steps; reload, the same 2: bit-identical */
  char dir[] = "/tmp/dem_sleep_XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char ck[512];
  snprintf(ck, sizeof ck, "%s/ck.h5", dir);
  CHECK_OK(ctx, wear_scene_checkpoint(s, ck));
  CHECK_OK(ctx, wear_scene_run(s, 2));
  double *xa = copy(s, WEAR_P_POSITION);
  WearScene *r = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, ck, &r));
  CHECK_OK(ctx, wear_scene_setup(r));
  CHECK_OK(ctx, wear_scene_run(r, 2));
  CHECK(wear_particles_count(wear_scene_particles(r)) == m);
  if (wear_particles_count(wear_scene_particles(r)) == m)
    CHECK(!memcmp(xa, dem_arr(r, WEAR_P_POSITION), (size_t)m * 3 * sizeof *xa));
  CHECK(dem_series_last(r, "sleeping") == dem_series_last(s, "sleeping"));
  printf("restart with sleeping: positions %s\n",
         !memcmp(xa, dem_arr(r, WEAR_P_POSITION), (size_t)m * 3 * sizeof *xa) ? "bit-identical"
                                                                              : "DIFFER");
  wear_scene_destroy(&r);
  remove(ck);
  char xdmf[600];
  snprintf(xdmf, sizeof xdmf, "%s.xdmf", ck);
  remove(xdmf);
  remove(dir);
  free(xa);
  free(x0);
  wear_scene_destroy(&s);
  wake_threshold(ctx);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
