/* threads = 2 when OpenMP gives the plugin fewer threads than it asks for (OMP_THREAD_LIMIT=1
 * here; the same happens when a caller runs the scene inside a parallel region of its own,
 * where nested teams have one thread): the sub-step loop then cannot give each thread one of
 * the pair pass's blocks as its particle range, and takes the walls pass's ranges of equal
 * work for every thread instead (the blocks shared out among the team).  216 colliding spheres
 * with friction, EPSD rolling friction and three plane walls, 1200 steps in 3 outer steps with
 * neighbour-list rebuilds: positions, velocities, spins, forces and torques must equal the
 * threads = 1 run bit for bit (every sum is made in the serial order whatever the ranges). */
#include <stdint.h>
#include <stdlib.h>

#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3;

/* n^3 spheres on a jittered lattice (neighbours overlapping by ~2.5 %), random velocities and
 * spins, three walls touching the first layers; the same scene for every call. */
static WearScene *box(WearCtx *ctx, int n, int threads) {
  uint64_t lcg = 2468;
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.5, 0.3, &eff);
  dem_corner_walls(ctx, eff, R);
  wear_effect_set_string(eff, "rolling", "epsd");
  CHECK_OK(ctx, wear_effect_set_int(eff, "threads", threads));
  wear_effect_set_real(eff, "duration", 400 * 3e-7); /* 400 steps: 3e-7 s is below 15 % of
                                                      * the Rayleigh step (3.3e-6 s) */
  dem_jittered_lattice(s, n, R, RHO, &lcg);
  return s;
}

static const WearParticleArray arrays[5] = {WEAR_P_POSITION, WEAR_P_VELOCITY, WEAR_P_OMEGA,
                                            WEAR_P_FORCE, WEAR_P_TORQUE};

/* The five per-particle arrays after 3 outer steps, and the rebuild count. */
static double *run(int threads, int64_t *n, double *rebuilds) {
  WearCtx *ctx = dem_ctx();
  WearScene *s = box(ctx, 6, threads);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 3));
  *n = wear_particles_count(wear_scene_particles(s));
  double *out = malloc((size_t)*n * 15 * sizeof *out);
  for (int k = 0; k < 5; k++)
    memcpy(out + (size_t)k * 3 * *n, dem_arr(s, arrays[k]), (size_t)*n * 3 * sizeof *out);
  *rebuilds = dem_series_last(s, "rebuilds");
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  return out;
}

int main(void) {
  /* before the plugin (and with it the OpenMP library) is loaded: libgomp reads it then */
  setenv("OMP_THREAD_LIMIT", "1", 1);
  setenv("OMP_WAIT_POLICY", "passive", 0);
  int64_t n1, n2;
  double reb1, reb2;
  double *a = run(1, &n1, &reb1), *b = run(2, &n2, &reb2);
  CHECK(n1 == n2);
  const char *names[5] = {"x", "v", "w", "f", "t"};
  int all = 1;
  for (int k = 0; k < 5; k++) {
    int same = !memcmp(a + (size_t)k * 3 * n1, b + (size_t)k * 3 * n1,
                       (size_t)n1 * 3 * sizeof(double));
    printf("%s %s ", names[k], same ? "bit-identical" : "DIFFER");
    all &= same;
  }
  printf("(threads 2 in a team of 1 vs threads 1, %lld spheres, 1200 steps, %g / %g "
         "neighbour-list rebuilds)\n",
         (long long)n1, reb1, reb2);
  CHECK(all);
  CHECK(reb1 >= 1 && reb1 == reb2); /* the rebuild path was exercised, at the same steps */
  free(a);
  free(b);
  CHECK_DONE();
}
