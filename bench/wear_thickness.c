/* Speed of the archard plugin's thickness ray cast (plugins/archard/stepping.c, a bucket grid
 * walked along each ray) against the full scan it replaced (every triangle for every node),
 * on closed box surfaces of growing size, every node cast along its inward normal.  Both give
 * the same thicknesses (checked here, and the plate's thickness is known); the ratio is taken
 * in the same run.  Medians of 5 runs.  CSV on stdout.  Build and run: bench/wear_thickness.sh.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "archard.h"
#include "test_ctx.h" /* tests/c: test_now */

/* The full scan: Moller-Trumbore (the plugin's archard_ray_hit) against every triangle not
 * touching the node and facing along the ray (what archard_thickness did before the
 * buckets). */
static void full_scan(const ArchardGeom *g, const double *rate, const double *dir, double *th) {
  for (int64_t i = 0; i < g->nn; i++) {
    th[i] = INFINITY;
    if (!(rate[i] > 0))
      continue;
    for (int64_t t = 0; t < g->nt; t++) {
      const int64_t *v = g->tris + 3 * t;
      if (v[0] == i || v[1] == i || v[2] == i)
        continue;
      const double *n = g->normal + 3 * t, *d = dir + 3 * i;
      if (d[0] * n[0] + d[1] * n[1] + d[2] * n[2] <= 1e-6)
        continue;
      double h = archard_ray_hit(g->xyz + 3 * i, d, g->xyz + 3 * v[0], g->xyz + 3 * v[1],
                                 g->xyz + 3 * v[2]);
      th[i] = fmin(th[i], h);
    }
  }
}

/* The boundary of the box [0,1]x[0,1]x[0,0.1] with n x n x 2 cells: each face gridded and
 * split in two triangles per cell, nodes shared, outward normals. */
static int box(int n, double **xyz, int64_t **tris, int64_t *nn, int64_t *nt) {
  const int nx = n, ny = n, nz = 2;
  const int NX = nx + 1, NY = ny + 1, NZ = nz + 1;
  int64_t *id = malloc((size_t)NX * NY * NZ * sizeof *id);
  *xyz = malloc((size_t)NX * NY * NZ * 3 * sizeof **xyz);
  *tris = malloc((size_t)(4 * (nx * ny + nx * nz + ny * nz)) * 3 * sizeof **tris);
  if (!id || !*xyz || !*tris)
    return -1;
  *nn = 0;
  for (int k = 0; k < NZ; k++)
    for (int j = 0; j < NY; j++)
      for (int i = 0; i < NX; i++) {
        const int64_t c = ((int64_t)k * NY + j) * NX + i;
        id[c] = -1;
        if (i == 0 || j == 0 || k == 0 || i == nx || j == ny || k == nz) {
          id[c] = *nn;
          double *p = *xyz + 3 * *nn;
          p[0] = (double)i / nx, p[1] = (double)j / ny, p[2] = 0.1 * k / nz;
          (*nn)++;
        }
      }
#define ID(i, j, k) id[((int64_t)(k) * NY + (j)) * NX + (i)]
  *nt = 0;
  /* a quad a b c d (counter-clockwise seen from outside) into two triangles */
#define QUAD(a, b, c, d)                                                                      \
  do {                                                                                        \
    int64_t *t_ = *tris + 3 * *nt;                                                            \
    t_[0] = a, t_[1] = b, t_[2] = c, t_[3] = a, t_[4] = c, t_[5] = d;                         \
    *nt += 2;                                                                                 \
  } while (0)
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      QUAD(ID(i, j, 0), ID(i, j + 1, 0), ID(i + 1, j + 1, 0), ID(i + 1, j, 0));
      QUAD(ID(i, j, nz), ID(i + 1, j, nz), ID(i + 1, j + 1, nz), ID(i, j + 1, nz));
    }
  for (int k = 0; k < nz; k++)
    for (int i = 0; i < nx; i++) {
      QUAD(ID(i, 0, k), ID(i + 1, 0, k), ID(i + 1, 0, k + 1), ID(i, 0, k + 1));
      QUAD(ID(i, ny, k), ID(i, ny, k + 1), ID(i + 1, ny, k + 1), ID(i + 1, ny, k));
    }
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++) {
      QUAD(ID(0, j, k), ID(0, j, k + 1), ID(0, j + 1, k + 1), ID(0, j + 1, k));
      QUAD(ID(nx, j, k), ID(nx, j + 1, k), ID(nx, j + 1, k + 1), ID(nx, j, k + 1));
    }
  free(id);
  return 0;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(void) {
  printf("triangles,nodes,buckets_s,full_scan_s,speedup,max_difference_m,top_thickness_m\n");
  const int sizes[] = {8, 16, 32, 64};
  for (int k = 0; k < 4; k++) {
    double *xyz;
    int64_t *tris, nn, nt;
    if (box(sizes[k], &xyz, &tris, &nn, &nt))
      return 1;
    ArchardGeom g;
    if (archard_geom_init(&g, nn, xyz, nt, tris))
      return 1;
    double *q = malloc((size_t)nt * sizeof *q), *rate = malloc((size_t)nn * sizeof *rate);
    double *dir = malloc((size_t)nn * 3 * sizeof *dir), *a = malloc((size_t)nn * sizeof *a);
    double *b = malloc((size_t)nn * sizeof *b);
    for (int64_t t = 0; t < nt; t++)
      q[t] = g.area[t]; /* every face worn: every node cast along its inward normal */
    archard_node_rates(&g, q, NULL, rate, dir, NULL, NULL);
    double tb[5], tf[5];
    for (int r = 0; r < 5; r++) {
      double t0 = test_now();
      archard_thickness(&g, rate, dir, a);
      tb[r] = test_now() - t0;
      t0 = test_now();
      full_scan(&g, rate, dir, b);
      tf[r] = test_now() - t0;
    }
    qsort(tb, 5, sizeof tb[0], cmp);
    qsort(tf, 5, sizeof tf[0], cmp);
    double diff = 0, top = INFINITY;
    for (int64_t i = 0; i < nn; i++) {
      if (isfinite(a[i]) || isfinite(b[i]))
        diff = fmax(diff, isfinite(a[i] - b[i]) ? fabs(a[i] - b[i]) : INFINITY);
      const double *p = xyz + 3 * i;
      if (p[2] > 0.09 && p[0] > 0.01 && p[0] < 0.99 && p[1] > 0.01 && p[1] < 0.99)
        top = fmin(top, a[i]); /* an inner node of the top: the plate's 0.1 */
    }
    printf("%lld,%lld,%.4g,%.4g,%.1f,%.3g,%.6g\n", (long long)nt, (long long)nn, tb[2], tf[2],
           tf[2] / tb[2], diff, top);
    fflush(stdout);
    archard_geom_free(&g);
    free(q), free(rate), free(dir), free(a), free(b), free(xyz), free(tris);
  }
  return 0;
}
