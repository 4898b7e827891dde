/* Seed 001's Box-Behnken design and the corners of its factor box (41 ribbed sweeps)
 * tetrahedralised at the suite's coarse settings (brs_design.h), each checked to be a valid
 * closed solid bounded by its surface, with its four regions and its ribs resolved.
 *
 *   test_geometry_brs_design K N    part K of N of the suite's points (meson runs the N side
 *                                   by side)
 *   test_geometry_brs_design rest   the points left out of the suite for its CPU budget
 *
 * The suite runs all 41 (SUITE_BUDGET above their total): ~275 s of CPU at load 11-15, in
 * parts side by side, because the protecting balls are as small as the ribs make them (half
 * of h or lambda) and Mesh_3's sliver perturber (no time limit, no target angle) keeps raising
 * angles already far above the floor (up to 76 % of a point's time, docs/geometry.md).  A
 * smaller SUITE_BUDGET leaves the costliest out (then run by 'rest').  The parts are balanced
 * by the measured costs; which point runs in which part changes no result. */
#include "brs_design.h"

/* process time (s) of each point at BRS_SUITE, in brs_design_points' order, measured on the
 * shared two-core machine at load 11-15 (docs/geometry.md): it decides only which points the
 * suite runs and in which part */
static const double COST[BRS_NPOINTS] = {
    /*  0 */ 11.6,  1.6,  8.1,  4.5,  5.7,  2.5,  1.6,  1.4,
    /*  8 */  9.0,  9.2,  2.2,  2.0,  9.6, 14.7,  1.9,  2.5,
    /* 16 */ 10.0,  9.9,  9.4,  1.7,  1.8,  2.2,  5.7,  2.5,
    /* 24 */  2.3, 19.4,  5.6,  6.7, 21.7, 22.0,  9.0,  6.3,
    /* 32 */  4.5,  7.6,  5.7,  5.8,  2.5,  6.0,  9.2,  2.3,
    /* 40 */  3.5};
/* the issue asks the suite to run the whole design: above the 41 points' total */
#define SUITE_BUDGET 1e9

/* order[]: the points by cost, costliest first (ties: the lower number first) */
static void by_cost(int order[BRS_NPOINTS]) {
  for (int i = 0; i < BRS_NPOINTS; i++)
    order[i] = i;
  for (int i = 1; i < BRS_NPOINTS; i++) /* insertion sort: stable */
    for (int j = i; j > 0 && COST[order[j]] > COST[order[j - 1]]; j--) {
      int t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
}

/* part[i]: point i's part 0 .. parts - 1, or -1 when it is left out of the suite (the
 * costliest, until the rest fit the budget); then longest processing time first: each point,
 * costliest first, to the part with the least cost so far. */
static void split(int parts, int part[BRS_NPOINTS]) {
  int order[BRS_NPOINTS], first = 0;
  double load[64] = {0}, total = 0;
  by_cost(order);
  for (int i = 0; i < BRS_NPOINTS; i++)
    total += COST[i];
  for (; first < BRS_NPOINTS && total > SUITE_BUDGET; first++) {
    total -= COST[order[first]];
    part[order[first]] = -1;
  }
  for (int i = first; i < BRS_NPOINTS; i++) {
    int best = 0;
    for (int p = 1; p < parts; p++)
      if (load[p] < load[best])
        best = p;
    part[order[i]] = best;
    load[best] += COST[order[i]];
  }
}

int main(int argc, char **argv) {
  const int rest = argc == 2 && strcmp(argv[1], "rest") == 0;
  const int part = argc > 2 ? atoi(argv[1]) : 0, parts = argc > 2 ? atoi(argv[2]) : 0;
  if (!rest && (parts < 1 || parts > 64 || part < 1 || part > parts)) {
    fprintf(stderr, "usage: %s PART PARTS (1 <= PART <= PARTS <= 64) | rest\n", argv[0]);
    return 2;
  }
  WearCtx *ctx = test_ctx();
  double x[BRS_NPOINTS][4], worst = INFINITY, predicted = 0;
  int in_part[BRS_NPOINTS];
  CHECK(brs_design_points(x) == BRS_NPOINTS);
  split(rest ? 1 : parts, in_part);
  int failed = 0, runs = 0;
  BrsCost sum = {0, 0, 0};
  const double t0 = test_now();
  for (int i = 0; i < BRS_NPOINTS; i++) {
    if (in_part[i] != (rest ? -1 : part - 1))
      continue;
    BrsCost c;
    printf("%2d ", i);
    /* floor: measured >= 1.00 deg at every point with perturbation (docs/geometry.md); 0.5
     * deg catches the slivers left without it (0.08-0.34 deg, with flat tets) */
    failed += brs_check_point(ctx, x[i], &BRS_SUITE, 0.5, &worst, &c);
    sum.surface += c.surface;
    sum.mesh += c.mesh;
    sum.checks += c.checks;
    predicted += COST[i];
    runs++;
    fflush(stdout);
  }
  if (rest)
    printf("left out of the suite: ");
  else
    printf("part %d of %d: ", part, parts);
  printf("%d BRS meshes, %d failed, worst dihedral %.2f deg; CPU %.1f s surface, "
         "%.1f s mesh, %.1f s checks (table: %.1f s); %.1f s wall\n", runs, failed,
         worst, sum.surface, sum.mesh, sum.checks, predicted, test_now() - t0);
  CHECK(runs > 0 && failed == 0);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
