/* The threads parameter (OpenMP force loop), through the public API, on 343 colliding spheres
 * with friction and EPSD rolling friction in free space:
 *   - the forces of threads = 2 and 3 equal the serial ones (threads = 1) bit for bit (each
 *     particle's force is summed over its pairs in the same order, then its plane walls), the
 *     torques to round-off (a pair's two torque terms are added together before they reach
 *     the particle);
 *   - threads = 2 and 3 give bit-identical trajectories over 1600 steps with rebuilds, and a
 *     second threads = 2 run repeats the first bit for bit;
 *   - with threads = 2, linear and angular momentum are conserved to round-off (pair forces
 *     are equal and opposite, the EPSD torques a couple). */
#include <stdint.h>
#include <stdlib.h>

#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3;

/* n^3 spheres on a jittered lattice (touching neighbours), random velocities and spins; the
 * same scene for every call. */
static WearScene *box(WearCtx *ctx, int n, int threads, int walls, WearEffect **eff) {
  uint64_t lcg = 12345;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.5, 0.3, eff);
  if (walls)
    dem_corner_walls(ctx, *eff, R);
  wear_effect_set_real(*eff, "gravity_z", 0);
  wear_effect_set_string(*eff, "rolling", "epsd");
  CHECK_OK(ctx, wear_effect_set_int(*eff, "threads", threads));
  dem_jittered_lattice(s, n, R, RHO, &lcg);
  return s;
}

typedef struct Snap {
  int64_t n;
  double *x, *f, *t;
  double P[3], L[3], pscale, lscale;
} Snap;

static void snap(WearScene *s, Snap *o) {
  WearParticles *p = wear_scene_particles(s);
  const int64_t n = wear_particles_count(p);
  o->n = n;
  o->x = malloc((size_t)n * 3 * sizeof *o->x);
  o->f = malloc((size_t)n * 3 * sizeof *o->f);
  o->t = malloc((size_t)n * 3 * sizeof *o->t);
  memcpy(o->x, dem_arr(s, WEAR_P_POSITION), (size_t)n * 3 * sizeof *o->x);
  memcpy(o->f, dem_arr(s, WEAR_P_FORCE), (size_t)n * 3 * sizeof *o->f);
  memcpy(o->t, dem_arr(s, WEAR_P_TORQUE), (size_t)n * 3 * sizeof *o->t);
  const double *x = o->x, *v = dem_arr(s, WEAR_P_VELOCITY), *w = dem_arr(s, WEAR_P_OMEGA);
  const double *m = dem_arr(s, WEAR_P_MASS), *r = dem_arr(s, WEAR_P_RADIUS);
  memset(o->P, 0, sizeof o->P);
  memset(o->L, 0, sizeof o->L);
  o->pscale = o->lscale = 0;
  for (int64_t i = 0; i < n; i++) {
    const double *xi = x + 3 * i, *vi = v + 3 * i, *wi = w + 3 * i;
    double I = 0.4 * m[i] * r[i] * r[i];
    double xv[3] = {xi[1] * vi[2] - xi[2] * vi[1], xi[2] * vi[0] - xi[0] * vi[2],
                    xi[0] * vi[1] - xi[1] * vi[0]};
    for (int c = 0; c < 3; c++) {
      o->P[c] += m[i] * vi[c];
      o->L[c] += m[i] * xv[c] + I * wi[c];
      o->pscale += fabs(m[i] * vi[c]);
      o->lscale += fabs(m[i] * xv[c]) + fabs(I * wi[c]);
    }
  }
}

static void unsnap(Snap *o) {
  free(o->x);
  free(o->f);
  free(o->t);
}

/* Run the box with this many threads for nouter outer steps of 'duration'; snapshot before
 * (s0, may be NULL) and after. */
static void run(int threads, int walls, double duration, int nouter, Snap *s0, Snap *s1) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = box(ctx, 7, threads, walls, &eff);
  wear_effect_set_real(eff, "duration", duration);
  CHECK_OK(ctx, wear_scene_setup(s));
  if (s0)
    snap(s, s0);
  CHECK_OK(ctx, wear_scene_run(s, nouter));
  snap(s, s1);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static double max_abs(const double *a, int64_t n) {
  double m = 0;
  for (int64_t i = 0; i < n; i++)
    m = fmax(m, fabs(a[i]));
  return m;
}

static double max_diff(const double *a, const double *b, int64_t n) {
  double m = 0;
  for (int64_t i = 0; i < n; i++)
    m = fmax(m, fabs(a[i] - b[i]));
  return m;
}

int main(void) {
  /* 1. the forces of one step (the Verlet step ends with the forces at the new positions) */
  const double one = 3e-7; /* one step: below 15 % of the Rayleigh step (3.3e-6 s) */
  Snap a1, a2, a3;
  run(1, 1, one, 1, NULL, &a1);
  run(2, 1, one, 1, NULL, &a2);
  run(3, 1, one, 1, NULL, &a3);
  const int64_t m = 3 * a1.n;
  int f_same = !memcmp(a1.f, a2.f, (size_t)m * sizeof(double)) &&
               !memcmp(a1.f, a3.f, (size_t)m * sizeof(double));
  int x_same = !memcmp(a1.x, a2.x, (size_t)m * sizeof(double));
  double tscale = max_abs(a1.t, m);
  double dt2 = max_diff(a1.t, a2.t, m) / tscale, dt3 = max_diff(a1.t, a3.t, m) / tscale;
  printf("one step, 343 spheres, 3 plane walls: forces threads 2 and 3 vs 1 %s, positions %s, torques max "
         "|diff| / max |t|: %.2e (2), %.2e (3)\n",
         f_same ? "bit-identical" : "DIFFER", x_same ? "bit-identical" : "DIFFER", dt2, dt3);
  CHECK(f_same && x_same);
  /* round-off: a torque is a sum of ~6 pair terms, each (a x F_t + M_r) added in one piece;
   * 1e-14 is ~50 ulp of the largest torque, a real bug (a lost or doubled term) is O(1) */
  CHECK(dt2 < 1e-14 && dt3 < 1e-14);
  unsnap(&a1);
  unsnap(&a2);
  unsnap(&a3);

  /* 2. trajectories: 2 vs 3 threads and a repeat, 1600 steps (4 outer steps of 400) */
  Snap b0, b2, b3, b2r, b1;
  const double dur = 400 * 3e-7;
  run(2, 0, dur, 4, &b0, &b2);
  run(3, 0, dur, 4, NULL, &b3);
  run(2, 0, dur, 4, NULL, &b2r);
  run(1, 0, dur, 4, NULL, &b1);
  const int64_t mb = 3 * b2.n;
  int same23 = !memcmp(b2.x, b3.x, (size_t)mb * sizeof(double)) &&
               !memcmp(b2.t, b3.t, (size_t)mb * sizeof(double));
  int same22 = !memcmp(b2.x, b2r.x, (size_t)mb * sizeof(double)) &&
               !memcmp(b2.t, b2r.t, (size_t)mb * sizeof(double));
  double dx1 = max_diff(b2.x, b1.x, mb);
  double dp = 0, dl = 0;
  for (int c = 0; c < 3; c++) {
    dp = fmax(dp, fabs(b2.P[c] - b0.P[c]) / b0.pscale);
    dl = fmax(dl, fabs(b2.L[c] - b0.L[c]) / b0.lscale);
  }
  printf("1600 steps: threads 2 vs 3 %s, threads 2 twice %s; vs threads 1 max |dx| %.2e m "
         "(round-off grown by the collisions); threads 2: |dP|/sum|p| %.2e, |dL|/sum|l| %.2e, "
         "sum |p| went to %.3f times its start (the contacts are real)\n",
         same23 ? "bit-identical" : "DIFFER", same22 ? "bit-identical" : "DIFFER", dx1, dp, dl,
         b2.pscale / b0.pscale);
  CHECK(same23);
  CHECK(same22);
  /* the serial run differs only by round-off grown over 1600 steps: far below a radius */
  CHECK(dx1 < 1e-3 * R);
  /* round-off over 1600 steps of ~2000 contacts (the momentum test's 5e-17, 2e-15 figures for
   * one thread); the contacts are real: the initial overlaps (h = 1.95 R) push the spheres
   * apart, so sum |p| changes many times over */
  CHECK(dp < 1e-14);
  CHECK(dl < 1e-13);
  CHECK(b2.pscale > 2 * b0.pscale);
  unsnap(&b0);
  unsnap(&b2);
  unsnap(&b3);
  unsnap(&b2r);
  unsnap(&b1);
  CHECK_DONE();
}
