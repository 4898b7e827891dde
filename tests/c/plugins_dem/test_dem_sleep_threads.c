/* Sleeping with threads = 2 (the OpenMP pair pass and plane walls) gives the result of
 * threads = 1.  A small bed like test_dem_window_sleep.c's, its spheres added in a shuffled
 * order (so that the force loop works in cell order through its permutation, not in place),
 * in a box of five plane walls and no surface (so the plane walls run threaded as well),
 * falls and settles with threads = 1 until every sphere sleeps, and is checkpointed.  From
 * that checkpoint, with threads = 1 and with threads = 2: one outer step, then a sphere
 * dropped at 0.5 m/s onto the sleeping bed, two outer steps.  Checked:
 *   - the asleep bed is exactly still (bit for bit) in the outer step before the drop;
 *   - the dropped sphere stops in the top layer (a sphere-sleeper pair wrongly taken for two
 *     sleepers through a wrong permutation lookup would let it fall through) and wakes
 *     sleepers (the touched marks, written from the threaded pair pass);
 *   - threads = 2 gives the same sleeper counts after each outer step and the same woken
 *     count as threads = 1, and the positions to round-off.
 * The settling itself is run once only (threads = 1): which sphere falls below sleep_speed in
 * which outer step is a threshold, so round-off of the threaded torques may move a sphere's
 * falling asleep by one outer step (seen: 248 against 249 sleepers in one step of 20). */
#include <stdint.h>
#include <stdlib.h>

#include "dem_test.h"

static uint64_t lcg;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

static const double BX = 0.045, BY = 0.024, R = 1.5e-3;
enum { NAFTER = 3, NMAX = 1024 };

/* the bed, shuffled, settled with threads = 1 until all sleep; checkpointed to ck */
static int64_t settle(const char *ck) {
  WearCtx *ctx = dem_ctx();
  WearScene *s = NULL;
  WearEffect *eff;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", &eff));
  char walls[256];
  snprintf(walls, sizeof walls, "0,0,0, 0,0,1; 0,0,0, 1,0,0; %g,0,0, -1,0,0; 0,0,0, 0,1,0; "
           "0,%g,0, 0,-1,0", BX, BY);
  CHECK_OK(ctx, wear_effect_set_string(eff, "walls", walls));
  CHECK_OK(ctx, wear_effect_set_real(eff, "duration", 0.005));
  CHECK_OK(ctx, wear_effect_set_real(eff, "sleep_distance", 0.01));
  CHECK_OK(ctx, wear_effect_set_real(eff, "sleep_speed", 0.01));
  CHECK_OK(ctx, wear_effect_set_int(eff, "threads", 1));
  lcg = 4242;
  static double xyz[3 * NMAX], rad[NMAX];
  int m = 0;
  const double h = 2.25 * R;
  for (int k = 0; k < 5; k++)
    for (int j = 0; j < (int)(BY / h); j++)
      for (int i = 0; i < (int)(BX / h) && m < NMAX; i++, m++) {
        xyz[3 * m] = (i + 0.5) * h + 0.05 * R * urand();
        xyz[3 * m + 1] = (j + 0.5) * h + 0.05 * R * urand();
        xyz[3 * m + 2] = (k + 0.5) * h;
        rad[m] = R * (0.95 + 0.1 * urand());
      }
  for (int q = m - 1; q > 0; q--) { /* Fisher-Yates: neighbours far apart in index */
    int r = (int)(urand() * (q + 1));
    for (int c = 0; c < 3; c++) {
      double t = xyz[3 * q + c];
      xyz[3 * q + c] = xyz[3 * r + c];
      xyz[3 * r + c] = t;
    }
    double t = rad[q];
    rad[q] = rad[r];
    rad[r] = t;
  }
  WearParticles *p = wear_scene_particles(s);
  for (int q = 0; q < m; q++) {
    int32_t mat = 0;
    CHECK_OK(ctx, wear_particles_add(p, 1, xyz + 3 * q, rad + q, &mat, 2550));
  }
  CHECK_OK(ctx, wear_scene_setup(s));
  int k = 0;
  do { /* the series is empty before the first outer step */
    CHECK_OK(ctx, wear_scene_run(s, 1));
    k++;
  } while (k < 30 && dem_series_last(s, "sleeping") < m);
  printf("%d spheres (shuffled): all asleep after %d outer steps: %s\n", m, k,
         dem_series_last(s, "sleeping") == m ? "yes" : "NO");
  CHECK(dem_series_last(s, "sleeping") == m);
  CHECK_OK(ctx, wear_scene_checkpoint(s, ck));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  return m;
}

typedef struct Run {
  double sleeping[NAFTER];
  int still;   /* the asleep bed did not move in the outer step before the drop */
  double ztop, zdrop;
  double *x;   /* positions at the end, n + 1 */
} Run;

static void after(const char *ck, int64_t n, int threads, Run *o) {
  WearCtx *ctx = dem_ctx();
  WearScene *s = NULL;
  WearEffect *eff = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, ck, &s));
  CHECK_OK(ctx, wear_scene_effect(s, "dem", &eff));
  CHECK_OK(ctx, wear_effect_set_int(eff, "threads", threads));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK(wear_particles_count(wear_scene_particles(s)) == n);
  double *x0 = malloc((size_t)n * 3 * sizeof *x0);
  memcpy(x0, dem_arr(s, WEAR_P_POSITION), (size_t)n * 3 * sizeof *x0);
  CHECK_OK(ctx, wear_scene_run(s, 1));
  o->sleeping[0] = dem_series_last(s, "sleeping");
  o->still = !memcmp(x0, dem_arr(s, WEAR_P_POSITION), (size_t)n * 3 * sizeof *x0);
  free(x0);
  o->ztop = 0;
  for (int64_t i = 0; i < n; i++)
    o->ztop = fmax(o->ztop, dem_arr(s, WEAR_P_POSITION)[3 * i + 2] + dem_arr(s, WEAR_P_RADIUS)[i]);
  dem_add(s, 0.5 * BX, 0.5 * BY, o->ztop + 1.1 * R, R, 2550, 0, 0, -0.5);
  for (int k = 1; k < NAFTER; k++) {
    CHECK_OK(ctx, wear_scene_run(s, 1));
    o->sleeping[k] = dem_series_last(s, "sleeping");
  }
  o->zdrop = dem_arr(s, WEAR_P_POSITION)[3 * n + 2];
  o->x = malloc((size_t)(n + 1) * 3 * sizeof *o->x);
  memcpy(o->x, dem_arr(s, WEAR_P_POSITION), (size_t)(n + 1) * 3 * sizeof *o->x);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

int main(void) {
  /* spinning OpenMP threads slow a loaded shared machine several times over; libgomp reads
   * this when the plugin (linked to it) is loaded, at the first setup */
  setenv("OMP_WAIT_POLICY", "passive", 0);
  char dir[] = "/tmp/dem_sleep_threads_XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  char ck[512];
  snprintf(ck, sizeof ck, "%s/ck.h5", dir);
  const int64_t n = settle(ck);
  Run a, b;
  after(ck, n, 1, &a);
  after(ck, n, 2, &b);
  int same_counts = 1;
  for (int k = 0; k < NAFTER; k++)
    same_counts &= a.sleeping[k] == b.sleeping[k];
  double dx = 0;
  for (int64_t i = 0; i < 3 * (n + 1); i++)
    dx = fmax(dx, fabs(a.x[i] - b.x[i]));
  printf("sleepers per outer step (threads 1 / 2):");
  for (int k = 0; k < NAFTER; k++)
    printf(" %.0f/%.0f", a.sleeping[k], b.sleeping[k]);
  printf("\nasleep bed still: %d / %d; dropped sphere z %.3f / %.3f mm (bed top %.3f mm); "
         "max |dx| threads 2 vs 1: %.2e m (%.2e R)\n",
         a.still, b.still, 1e3 * a.zdrop, 1e3 * b.zdrop, 1e3 * a.ztop, dx, dx / R);
  CHECK(a.sleeping[0] == n && b.sleeping[0] == n);
  CHECK(a.still && b.still);
  CHECK(a.zdrop > a.ztop - 2 * R && b.zdrop > b.ztop - 2 * R); /* stops in the top layer */
  CHECK(a.sleeping[NAFTER - 1] < n); /* the drop woke sleepers: the marks were written */
  CHECK(same_counts);
  /* round-off only: threaded forces are bit-identical to serial, torques differ by ~1e-16
   * relative per step (test_dem_threads.c) over ~3e4 steps of a bed at rest but for one
   * impact; 1e-9 R is far above that and far below what a wrong flag does (a sleeper moved
   * or a mover frozen shifts a sphere by its speed x 5 ms, micrometres or more) */
  CHECK(dx < 1e-9 * R);
  free(a.x);
  free(b.x);
  remove(ck);
  char xdmf[600];
  snprintf(xdmf, sizeof xdmf, "%s.xdmf", ck);
  remove(xdmf);
  remove(dir);
  CHECK_DONE();
}
