/* Neighbour-list rebuilds with threads: the pair list built by the team (each thread its range
 * of cells, the parts joined in thread order) and the pair histories carried across a rebuild
 * by particle index.
 *
 * 1. 512 colliding spheres with friction, EPSD rolling friction and three plane walls, a small
 *    skin (0.05 of the smallest radius) so that the lists are rebuilt every ~25 steps, 1200
 *    steps in 3 outer steps, threads 1, 2 and 3: positions, velocities, spins, forces,
 *    torques and the exported contact histories (history_field: every touching pair's
 *    tangential and rolling springs by particle id) bit-identical; once with the spheres in
 *    lattice order (worked on in place: the pair list re-sorted by lower particle) and once
 *    added in a shuffled order (the cell-order buffers, the list in the build's order).  A
 *    part joined out of order changes the pair order and with it the sums (round-off, then
 *    the trajectories): the shuffled run fails then (checked by joining the parts in
 *    reverse: threads 3 differ); in lattice order it would not, as there a sphere's touching
 *    pairs with higher-id partners all come from one part.
 * 2. The carrying itself, against a run without rebuilds: two spheres in an oblique frictional
 *    impact (the tangential spring loads through the contact) and a third far away.  When the
 *    third one flies at 50 m/s the lists are rebuilt every ~12 steps (skin 0.3 mm, 15 um a
 *    step); at rest, never (the first build only).  The pair list is the same single pair
 *    either way, so the two spheres must come out bit for bit the same, for threads 1 and 2:
 *    a history dropped, zeroed or taken from another pair at a rebuild changes their
 *    tangential force and fails it (checked by halving a carried spring: x, v, w differ). */
#include <stdint.h>
#include <stdlib.h>

#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3;
static const double DT = 3e-7; /* s: below 15 % of the Rayleigh step (3.3e-6 s) */

static const WearParticleArray arrays[5] = {WEAR_P_POSITION, WEAR_P_VELOCITY, WEAR_P_OMEGA,
                                            WEAR_P_FORCE, WEAR_P_TORQUE};

typedef struct Run {
  int64_t n;
  double *x;    /* the five arrays, 15 per particle */
  double *hist; /* the history field, nh values */
  int64_t nh;
  double rebuilds;
} Run;

static void grab(WearScene *s, Run *out, int with_hist) {
  WearCtx *ctx = wear_scene_ctx(s);
  out->n = wear_particles_count(wear_scene_particles(s));
  out->x = malloc((size_t)out->n * 15 * sizeof *out->x);
  for (int k = 0; k < 5; k++)
    memcpy(out->x + (size_t)k * 3 * out->n, dem_arr(s, arrays[k]),
           (size_t)out->n * 3 * sizeof *out->x);
  out->hist = NULL;
  out->nh = 0;
  if (with_hist) {
    WearField *f = NULL;
    CHECK_OK(ctx, wear_scene_field(s, "contact_history", &f));
    out->nh = wear_field_count(f) * wear_field_ncomp(f);
    out->hist = malloc((size_t)(out->nh ? out->nh : 1) * sizeof *out->hist);
    memcpy(out->hist, wear_field_data(f), (size_t)out->nh * sizeof *out->hist);
  }
  out->rebuilds = dem_series_last(s, "rebuilds");
}

/* dem_test.h's jittered lattice (n^3 spheres of R x U(0.95, 1.05) at spacing 1.95 R, jitter
 * 0.05 R, velocities U(-0.5, 0.5) m/s, spins U(-100, 100) rad/s), the spheres added in an
 * order shuffled by the same LCG: far from spatial, so that the pair pass goes through the
 * cell-order buffers and the pair list keeps the order the cells were scanned in. */
static void shuffled_lattice(WearScene *s, int n, double rho, uint64_t *lcg) {
  const int m = n * n * n;
  double *q = malloc((size_t)m * 10 * sizeof *q); /* x, y, z, r, v, w per sphere */
  const double h = 1.95 * R;
  int at = 0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      for (int k = 0; k < n; k++, at++) {
        double *o = q + 10 * at;
        o[3] = R * (0.95 + 0.1 * dem_urand(lcg));
        o[0] = i * h + 0.05 * R * dem_urand(lcg);
        o[1] = j * h + 0.05 * R * dem_urand(lcg);
        o[2] = k * h + 0.05 * R * dem_urand(lcg);
        for (int c = 0; c < 6; c++)
          o[4 + c] = c < 3 ? dem_urand(lcg) - 0.5 : 200 * (dem_urand(lcg) - 0.5);
      }
  for (int a = m - 1; a > 0; a--) { /* Fisher-Yates */
    int b = (int)(dem_urand(lcg) * (a + 1));
    for (int c = 0; c < 10; c++) {
      double t = q[10 * a + c];
      q[10 * a + c] = q[10 * b + c];
      q[10 * b + c] = t;
    }
  }
  for (int a = 0; a < m; a++) {
    const double *o = q + 10 * a;
    dem_add(s, o[0], o[1], o[2], o[3], rho, o[4], o[5], o[6]);
    double *om = dem_arr(s, WEAR_P_OMEGA);
    memcpy(om + 3 * a, o + 7, 3 * sizeof(double));
  }
  free(q);
}

/* 1: a jittered lattice of 8^3 spheres (overlapping neighbours, random velocities and spins),
 * in lattice order (spatially sorted: worked on in place) or shuffled; walls touching the
 * first layers. */
static Run lattice(int threads, int shuffled) {
  WearCtx *ctx = dem_ctx();
  uint64_t lcg = 97531;
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.5, 0.3, &eff);
  dem_corner_walls(ctx, eff, R);
  CHECK_OK(ctx, wear_effect_set_string(eff, "rolling", "epsd"));
  CHECK_OK(ctx, wear_effect_set_int(eff, "threads", threads));
  CHECK_OK(ctx, wear_effect_set_real(eff, "skin", 0.05));
  CHECK_OK(ctx, wear_effect_set_string(eff, "history_field", "contact_history"));
  wear_effect_set_real(eff, "duration", 400 * DT);
  if (shuffled)
    shuffled_lattice(s, 8, RHO, &lcg);
  else
    dem_jittered_lattice(s, 8, R, RHO, &lcg);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 3));
  Run out;
  grab(s, &out, 1);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  return out;
}

/* 2: spheres A and B in an oblique impact (B just touching A, 0.4 R off its axis, 0.2 m/s
 * towards it and 0.05 m/s across: friction loads the tangential spring; Hertz contact time
 * ~115 us, ~380 steps), C 20 R away at speed vc. */
static Run oblique(int threads, double vc) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.5, 0.3, &eff);
  CHECK_OK(ctx, wear_effect_set_string(eff, "rolling", "epsd"));
  CHECK_OK(ctx, wear_effect_set_int(eff, "threads", threads));
  CHECK_OK(ctx, wear_effect_set_real(eff, "skin", 0.2)); /* 0.3 mm: A and B alone (B moves
                                                          * 72 um) never use it up */
  CHECK_OK(ctx, wear_effect_set_real(eff, "gravity_z", 0));
  wear_effect_set_real(eff, "duration", 400 * DT);
  dem_add(s, 0, 0, 0, R, RHO, 0, 0, 0);
  dem_add(s, 1.95 * R, 0.4 * R, 0, R, RHO, -0.2, 0.05, 0);
  dem_add(s, 0, 20 * R, 0, R, RHO, 0, vc, 0);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 3));
  Run out;
  grab(s, &out, 0);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  return out;
}

static int same_arrays(const Run *a, const Run *b, int64_t np, const char *what) {
  const char *names[5] = {"x", "v", "w", "f", "t"};
  int all = 1;
  printf("%s:", what);
  for (int k = 0; k < 5; k++) { /* the first np particles of each array */
    int same = !memcmp(a->x + (size_t)k * 3 * a->n, b->x + (size_t)k * 3 * b->n,
                       (size_t)np * 3 * sizeof(double));
    printf(" %s %s", names[k], same ? "same" : "DIFFER");
    all &= same;
  }
  return all;
}

static void run_free(Run *r) {
  free(r->x);
  free(r->hist);
}

int main(void) {
  setenv("OMP_WAIT_POLICY", "passive", 0);
  /* 1: threads 1, 2, 3 over many rebuilds, in place and through the cell-order buffers */
  for (int shuffled = 0; shuffled <= 1; shuffled++) {
  Run ref = lattice(1, shuffled);
  for (int t = 2; t <= 3; t++) {
    Run r = lattice(t, shuffled);
    CHECK(r.n == ref.n);
    char what[64];
    snprintf(what, sizeof what, "lattice%s, threads %d vs 1", shuffled ? " (shuffled)" : "", t);
    int same = same_arrays(&ref, &r, ref.n, what);
    int hist = r.nh == ref.nh && !memcmp(r.hist, ref.hist, (size_t)r.nh * sizeof *r.hist);
    printf(", histories (%lld values) %s; %g / %g rebuilds in 1200 steps\n", (long long)r.nh,
           hist ? "same" : "DIFFER", ref.rebuilds, r.rebuilds);
    CHECK(same && hist);
    CHECK(r.rebuilds == ref.rebuilds);
    run_free(&r);
  }
  /* about every 25 steps (49 when written): the threaded rebuild is what this part exercises */
  CHECK(ref.rebuilds >= 40);
  CHECK(ref.nh > 0);
  run_free(&ref);
  }
  /* 2: carried histories against no rebuild (A and B: the first 2 particles) */
  for (int t = 1; t <= 2; t++) {
    Run still = oblique(t, 0), flying = oblique(t, 50);
    char what[64];
    snprintf(what, sizeof what, "oblique impact, threads %d, rebuilds vs none", t);
    int same = same_arrays(&still, &flying, 2, what);
    printf("; %g vs %g rebuilds\n", flying.rebuilds, still.rebuilds);
    CHECK(same);
    CHECK(still.rebuilds == 1 && flying.rebuilds >= 80); /* 1: the first build; 97 when written */
    /* the contact really loaded the tangential spring: B left with a spin */
    const double *wb = still.x + 2 * 3 * still.n + 3;
    CHECK(fabs(wb[2]) > 1.0);
    run_free(&still);
    run_free(&flying);
  }
  CHECK_DONE();
}
