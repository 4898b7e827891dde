/* Surface geometry and node recession: wear volume per triangle -> a motion of every node
 * along its inward normal that removes the same volume (to first order in the step). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "archard.h"

#define ARCHARD_SMOOTH_COS 0.8660254037844386 /* cos 30 degrees */

int archard_geom_init(ArchardGeom *g, int64_t nn, double *xyz, int64_t nt, const int64_t *tris) {
  memset(g, 0, sizeof *g);
  g->nn = nn;
  g->nt = nt;
  g->xyz = xyz;
  g->tris = tris;
  g->area = calloc((size_t)(nt > 0 ? nt : 1), sizeof *g->area);
  g->normal = calloc((size_t)(nt > 0 ? nt : 1) * 3, sizeof *g->normal);
  g->edge = calloc((size_t)(nn > 0 ? nn : 1), sizeof *g->edge);
  g->adj_off = calloc((size_t)nn + 1, sizeof *g->adj_off);
  g->adj_tri = calloc((size_t)(nt > 0 ? nt : 1) * 3, sizeof *g->adj_tri);
  if (!g->area || !g->normal || !g->edge || !g->adj_off || !g->adj_tri) {
    archard_geom_free(g);
    return -1;
  }
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++)
      g->adj_off[tris[3 * t + k] + 1]++;
  for (int64_t i = 0; i < nn; i++)
    g->adj_off[i + 1] += g->adj_off[i];
  int64_t *fill = calloc((size_t)(nn > 0 ? nn : 1), sizeof *fill);
  if (!fill) {
    archard_geom_free(g);
    return -1;
  }
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      int64_t v = tris[3 * t + k];
      g->adj_tri[g->adj_off[v] + fill[v]++] = t;
    }
  free(fill);
  archard_geom_update(g);
  return 0;
}

void archard_geom_free(ArchardGeom *g) {
  free(g->area);
  free(g->normal);
  free(g->edge);
  free(g->adj_off);
  free(g->adj_tri);
  memset(g, 0, sizeof *g);
}

static double dist3(const double *a, const double *b) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

void archard_geom_update(ArchardGeom *g) {
  for (int64_t i = 0; i < g->nn; i++)
    g->edge[i] = INFINITY;
  for (int64_t t = 0; t < g->nt; t++) {
    const int64_t *v = g->tris + 3 * t;
    const double *a = g->xyz + 3 * v[0], *b = g->xyz + 3 * v[1], *c = g->xyz + 3 * v[2];
    double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                   ab[0] * ac[1] - ab[1] * ac[0]};
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    g->area[t] = 0.5 * len;
    for (int k = 0; k < 3; k++)
      g->normal[3 * t + k] = len > 0 ? n[k] / len : 0;
    for (int k = 0; k < 3; k++) {
      double l = dist3(g->xyz + 3 * v[k], g->xyz + 3 * v[(k + 1) % 3]);
      g->edge[v[k]] = fmin(g->edge[v[k]], l);
      g->edge[v[(k + 1) % 3]] = fmin(g->edge[v[(k + 1) % 3]], l);
    }
  }
}

void archard_node_rates(const ArchardGeom *g, const double *q, const unsigned char *fixed,
                        double *rate, double *dir, double *sweep, double *into) {
  for (int64_t i = 0; i < g->nn; i++) {
    rate[i] = 0;
    if (sweep)
      sweep[i] = 0;
    dir[3 * i] = dir[3 * i + 1] = dir[3 * i + 2] = 0;
    if (into)
      into[3 * i] = into[3 * i + 1] = into[3 * i + 2] = 0;
    if (fixed && fixed[i])
      continue;
    double vol = 0, u[3] = {0, 0, 0};
    for (int64_t j = g->adj_off[i]; j < g->adj_off[i + 1]; j++) {
      int64_t t = g->adj_tri[j];
      vol += q[t] / 3.0;
      for (int k = 0; k < 3; k++)
        u[k] -= q[t] * g->normal[3 * t + k]; /* inward */
    }
    double len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (!(vol > 0) || !(len > 0))
      continue;
    for (int k = 0; k < 3; k++)
      u[k] /= len;
    for (int k = 0; into && k < 3; k++)
      into[3 * i + k] = u[k];
    /* A node on the rim of an unworn face slides in that face's plane, so the face stays
     * where it is: u loses its components along the normals of the unworn faces at the node
     * (Gram-Schmidt over their distinct normals). */
    double basis[3][3];
    int nb = 0;
    for (int64_t j = g->adj_off[i]; j < g->adj_off[i + 1] && nb < 3; j++) {
      int64_t t = g->adj_tri[j];
      if (q[t] > 0)
        continue;
      double c[3] = {g->normal[3 * t], g->normal[3 * t + 1], g->normal[3 * t + 2]};
      /* an unworn face that continues the worn ones smoothly (its inward normal within 30
       * degrees of u) is not a held edge: it is where the worn region grows into, and sliding
       * along it would move the node by the depth over the small angle */
      if (-(c[0] * u[0] + c[1] * u[1] + c[2] * u[2]) > ARCHARD_SMOOTH_COS)
        continue;
      for (int b = 0; b < nb; b++) {
        double d = c[0] * basis[b][0] + c[1] * basis[b][1] + c[2] * basis[b][2];
        for (int k = 0; k < 3; k++)
          c[k] -= d * basis[b][k];
      }
      double cl = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      if (cl < 1e-3)
        continue; /* coplanar with a face already taken */
      for (int k = 0; k < 3; k++)
        basis[nb][k] = c[k] / cl;
      nb++;
    }
    for (int b = 0; b < nb; b++) {
      double d = u[0] * basis[b][0] + u[1] * basis[b][1] + u[2] * basis[b][2];
      for (int k = 0; k < 3; k++)
        u[k] -= d * basis[b][k];
    }
    len = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (!(len > 1e-3))
      continue; /* hemmed in by unworn faces: a corner stays */
    for (int k = 0; k < 3; k++)
      u[k] /= len;
    /* D_i: the area the node sweeps per unit of motion along u. */
    double D = 0, Dplain = 0;
    for (int64_t j = g->adj_off[i]; j < g->adj_off[i + 1]; j++) {
      int64_t t = g->adj_tri[j];
      const double *n = g->normal + 3 * t;
      D -= g->area[t] / 3.0 * (u[0] * n[0] + u[1] * n[1] + u[2] * n[2]);
      Dplain += g->area[t] / 3.0;
    }
    /* A node whose triangles face nearly opposite ways (a thin edge) sweeps little area per
     * unit of motion; below a tenth of its area it is capped so its rate stays bounded (the
     * step limit and the worn-through test then take over). */
    D = fmax(D, 0.1 * Dplain);
    rate[i] = vol / D;
    if (sweep)
      sweep[i] = D;
    for (int k = 0; k < 3; k++)
      dir[3 * i + k] = u[k];
  }
}

void archard_conserve(const ArchardGeom *g, double ds, const double *rate, const double *dir,
                      const double *sweep, double *xnew, double *target, double *per_tri,
                      int iterations) {
  /* the first-order volume of each triangle: sum over its corners of (A_t / 3) times the
   * corner's recession along the triangle's inward normal */
  for (int64_t t = 0; t < g->nt; t++) {
    const int64_t *v = g->tris + 3 * t;
    const double *n = g->normal + 3 * t;
    double sum = 0;
    for (int k = 0; k < 3; k++) {
      const double *u = dir + 3 * v[k];
      sum -= rate[v[k]] * ds * (u[0] * n[0] + u[1] * n[1] + u[2] * n[2]);
    }
    target[t] = g->area[t] / 3.0 * sum;
  }
  for (int it = 0; it < iterations; it++) {
    archard_swept_volume(g->nt, g->tris, g->xyz, xnew, per_tri);
    for (int64_t i = 0; i < g->nn; i++) {
      if (!(rate[i] > 0) || !(sweep[i] > 0))
        continue;
      double deficit = 0;
      for (int64_t j = g->adj_off[i]; j < g->adj_off[i + 1]; j++) {
        int64_t t = g->adj_tri[j];
        deficit += (target[t] - per_tri[t]) / 3.0;
      }
      const double extra = deficit / sweep[i];
      for (int k = 0; k < 3; k++)
        xnew[3 * i + k] += extra * dir[3 * i + k];
    }
  }
}
