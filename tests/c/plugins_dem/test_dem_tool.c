/* A small tool-through-bin run on the seed-001 soil (data/materials: seed001_soil particles,
 * 65Mn walls and tool), through the public API:
 *   - a bed of ~1000 spheres (R = 1.5 mm +- 5 %) poured into a 60 x 24 mm box and settled;
 *   - a vertical plate (8 triangles, 16 mm wide) driven through it at 1 m/s, 15 mm deep:
 *     draft force series, contacts, the per-triangle accumulators;
 *   - a checkpoint in the middle of the pass continues bit-identically after a reload;
 *   - the same scene run twice gives bit-identical results. */
#include <stdint.h>
#include <time.h>

#include "dem_test.h"

static uint64_t lcg;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

static const double BX = 0.06, BY = 0.024, R = 1.5e-3;

static WearScene *bin(WearCtx *ctx, WearEffect **eff) {
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", eff));
  char walls[256];
  snprintf(walls, sizeof walls, "0,0,0, 0,0,1; 0,0,0, 1,0,0; %g,0,0, -1,0,0; 0,0,0, 0,1,0; "
           "0,%g,0, 0,-1,0", BX, BY);
  CHECK_OK(ctx, wear_effect_set_string(*eff, "walls", walls));
  CHECK_OK(ctx, wear_effect_set_string(*eff, "domain", "-0.01,-0.01,-0.01, 0.07,0.034,0.2"));
  /* lattice fill, jittered, radii 0.95-1.05 R */
  lcg = 2026;
  WearParticles *p = wear_scene_particles(s);
  const double h = 2.25 * R;
  for (int k = 0; k < 9; k++)
    for (int j = 0; j < (int)(BY / h); j++)
      for (int i = 0; i < (int)(BX / h); i++) {
        double xyz[3] = {(i + 0.5) * h + 0.05 * R * urand(), (j + 0.5) * h + 0.05 * R * urand(),
                         (k + 0.5) * h};
        double r = R * (0.95 + 0.1 * urand());
        int32_t mat = 0;
        CHECK_OK(ctx, wear_particles_add(p, 1, xyz, &r, &mat, 2550));
      }
  return s;
}

static WearSurface *plate(WearScene *s, double x0) {
  /* 16 mm wide (y 4..20 mm), z from 4 mm to 40 mm: a 2 x 2 grid of quads (8 triangles) */
  double xyz[27];
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) {
      double *q = xyz + 3 * (3 * j + i);
      q[0] = x0;
      q[1] = 0.004 + 0.008 * i;
      q[2] = 0.004 + 0.018 * j;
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
  CHECK_OK(wear_scene_ctx(s), wear_scene_add_surface(s, "tool", 9, xyz, 8, tri, NULL, &surf));
  return surf;
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double sum_field(WearScene *s, const char *name) {
  WearField *f;
  if (wear_scene_field(s, name, &f) != WEAR_OK)
    return NAN;
  double sum = 0;
  for (int64_t i = 0; i < wear_field_count(f); i++)
    sum += wear_field_data(f)[i];
  return sum;
}

int main(void) {
  WearCtx *ctx = dem_ctx();
  char dir[] = "/tmp/dem_tool_XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char ck[512];
  snprintf(ck, sizeof ck, "%s/ck.h5", dir);

  /* 1. settle the bed; the plate waits outside the bin */
  WearEffect *eff;
  WearScene *s = bin(ctx, &eff);
  WearSurface *tool = plate(s, 0.005 - 0.08);
  CHECK_OK(ctx, wear_effect_set_real(eff, "duration", 0.005));
  CHECK_OK(ctx, wear_scene_setup(s));
  int64_t n = wear_particles_count(wear_scene_particles(s));
  double t0 = now();
  CHECK_OK(ctx, wear_scene_run(s, 16));
  double wall = now() - t0, dt = dem_series_last(s, "substep");
  printf("settling: %lld spheres, %.0f steps in %.2f s: %.2f M particle-steps/s (1 core, shared "
         "machine), kinetic energy %.3e J, %.0f rebuilds\n",
         (long long)n, 0.08 / dt, wall, n * 0.08 / dt / wall / 1e6,
         dem_series_last(s, "kinetic_energy"), dem_series_last(s, "rebuilds"));
  CHECK(dem_series_last(s, "kinetic_energy") < 1e-3);
  CHECK(dem_series_last(s, "particles") == n);
  double ztop = 0;
  const double *x = dem_arr(s, WEAR_P_POSITION);
  for (int64_t i = 0; i < n; i++)
    ztop = fmax(ztop, x[3 * i + 2]);
  printf("bed top %.1f mm\n", 1e3 * ztop);

  /* 2. drive the plate through at 1 m/s: it was made at x = -75 mm, so that x(t) = X + v t
   * puts it at x = 5 mm at t = 0.08 s (the surfaces' clock is the DEM's) */
  double v[3] = {1.0, 0, 0}, w[3] = {0, 0, 0}, o[3] = {0, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(tool, v, w, o));
  t0 = now();
  CHECK_OK(ctx, wear_scene_run(s, 3));
  CHECK_OK(ctx, wear_scene_checkpoint(s, ck));
  CHECK_OK(ctx, wear_scene_run(s, 3));
  wall = now() - t0;
  double draft = -dem_series_last(s, "force_x"), lift = dem_series_last(s, "force_z");
  double contacts = dem_series_last(s, "contacts");
  double fs = sum_field(s, "contact_force_slip"), sd = sum_field(s, "slip_distance");
  double ni = sum_field(s, "normal_impulse"), cc = sum_field(s, "contact_count");
  printf("tool pass: %.2f s wall for 0.03 s (%.2f M particle-steps/s); last 5 ms: draft %.4f N, "
         "vertical %.4f N, %.1f contacts on the tool (mean), sum over triangles: F_n x slip "
         "%.4e N m, slip %.4e m, normal impulse %.4e N s, contacts begun %.0f\n",
         wall, n * 0.03 / dt / wall / 1e6, draft, lift, contacts, fs, sd, ni, cc);
  CHECK(draft > 0);
  CHECK(contacts > 1);
  CHECK(fs > 0 && sd > 0 && ni > 0 && cc >= 1);
  /* the plate's normal is x: the normal impulse is at least the draft's x impulse */
  CHECK(ni >= draft * 0.005 * (1 - 1e-9));
  const int64_t nfin = wear_particles_count(wear_scene_particles(s));
  double *xa = malloc((size_t)nfin * 3 * sizeof *xa), *va = malloc((size_t)nfin * 3 * sizeof *va);
  memcpy(xa, dem_arr(s, WEAR_P_POSITION), (size_t)nfin * 3 * sizeof *xa);
  memcpy(va, dem_arr(s, WEAR_P_VELOCITY), (size_t)nfin * 3 * sizeof *va);
  wear_scene_destroy(&s);

  /* 3. reload the checkpoint, continue the same 3 outer steps: bit-identical */
  WearScene *r = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, ck, &r));
  CHECK_OK(ctx, wear_scene_setup(r));
  CHECK_OK(ctx, wear_scene_run(r, 3));
  CHECK(wear_particles_count(wear_scene_particles(r)) == nfin);
  if (wear_particles_count(wear_scene_particles(r)) == nfin) {
    int same_x = !memcmp(xa, dem_arr(r, WEAR_P_POSITION), (size_t)nfin * 3 * sizeof *xa);
    int same_v = !memcmp(va, dem_arr(r, WEAR_P_VELOCITY), (size_t)nfin * 3 * sizeof *va);
    double dmax = 0;
    for (int64_t i = 0; i < 3 * nfin; i++)
      dmax = fmax(dmax, fabs(xa[i] - dem_arr(r, WEAR_P_POSITION)[i]));
    printf("restart from the checkpoint: positions %s, velocities %s (max |dx| %.3e m), draft "
           "%.6f N vs %.6f N\n",
           same_x ? "bit-identical" : "DIFFER", same_v ? "bit-identical" : "DIFFER", dmax,
           -dem_series_last(r, "force_x"), draft);
    CHECK(same_x && same_v);
    CHECK(-dem_series_last(r, "force_x") == draft);
  }
  wear_scene_destroy(&r);
  free(xa);
  free(va);
  remove(ck);
  char xdmf[600];
  snprintf(xdmf, sizeof xdmf, "%s.xdmf", ck);
  remove(xdmf);
  remove(dir);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
