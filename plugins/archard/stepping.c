/* The distance step: how far the worn shape may be advanced in one go, and the checks that
 * refuse a step (a flipped triangle or tet, a node that would wear through the part). */
#include <math.h>
#include <stddef.h>

#include "archard.h"

double archard_recession_limit(const ArchardGeom *g, const double *rate, double fraction,
                               int64_t *node) {
  double best = INFINITY;
  *node = -1;
  for (int64_t i = 0; i < g->nn; i++)
    if (rate[i] > 0) {
      double ds = fraction * g->edge[i] / rate[i];
      if (ds < best) {
        best = ds;
        *node = i;
      }
    }
  return best;
}

/* Moller-Trumbore: distance along d from o to triangle abc, or INFINITY. */
static double ray_hit(const double *o, const double *d, const double *a, const double *b,
                      const double *c) {
  double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
                 d[0] * e2[1] - d[1] * e2[0]};
  double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
  if (fabs(det) < 1e-300)
    return INFINITY;
  double inv = 1.0 / det;
  double s[3] = {o[0] - a[0], o[1] - a[1], o[2] - a[2]};
  double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv;
  if (u < -1e-12 || u > 1 + 1e-12)
    return INFINITY;
  double qv[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
                  s[0] * e1[1] - s[1] * e1[0]};
  double v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) * inv;
  if (v < -1e-12 || u + v > 1 + 1e-12)
    return INFINITY;
  double t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) * inv;
  return t > 0 ? t : INFINITY;
}

void archard_thickness(const ArchardGeom *g, const double *rate, const double *dir,
                       double *thick) {
  for (int64_t i = 0; i < g->nn; i++) {
    thick[i] = INFINITY;
    if (!(rate[i] > 0))
      continue;
    const double *o = g->xyz + 3 * i, *d = dir + 3 * i;
    for (int64_t t = 0; t < g->nt; t++) {
      const int64_t *v = g->tris + 3 * t;
      if (v[0] == i || v[1] == i || v[2] == i)
        continue;
      const double *n = g->normal + 3 * t;
      if (d[0] * n[0] + d[1] * n[1] + d[2] * n[2] <= 1e-6)
        continue; /* entering material, not leaving it */
      double h = ray_hit(o, d, g->xyz + 3 * v[0], g->xyz + 3 * v[1], g->xyz + 3 * v[2]);
      if (h < thick[i])
        thick[i] = h;
    }
  }
}

int archard_surface_inverts(const ArchardGeom *g, const double *xnew, int64_t *tri) {
  for (int64_t t = 0; t < g->nt; t++) {
    const int64_t *v = g->tris + 3 * t;
    const double *a = xnew + 3 * v[0], *b = xnew + 3 * v[1], *c = xnew + 3 * v[2];
    double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                   ab[0] * ac[1] - ab[1] * ac[0]};
    const double *n0 = g->normal + 3 * t;
    /* 2 A_new cos(angle) must stay above a small fraction of 2 A_old */
    if (n[0] * n0[0] + n[1] * n0[1] + n[2] * n0[2] <= 1e-3 * 2 * g->area[t]) {
      *tri = t;
      return 1;
    }
  }
  return 0;
}

static double tet_volume(const double *x, const int64_t *v) {
  const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2], *d = x + 3 * v[3];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double z[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (w[1] * z[2] - w[2] * z[1]) - u[1] * (w[0] * z[2] - w[2] * z[0]) +
          u[2] * (w[0] * z[1] - w[1] * z[0])) / 6.0;
}

int archard_tets_invert(const double *x_new, const int64_t *tets, int nodes_per_tet,
                        const int64_t *list, int64_t nlist, const double *ref, double keep,
                        int64_t *tet) {
  for (int64_t k = 0; k < nlist; k++) {
    const int64_t *v = tets + (size_t)nodes_per_tet * (size_t)list[k];
    double v1 = tet_volume(x_new, v);
    if (!(v1 * (ref[k] > 0 ? 1 : -1) > keep * fabs(ref[k]))) {
      *tet = list[k];
      return 1;
    }
  }
  return 0;
}

void archard_tet_volumes(const double *x, const int64_t *tets, int nodes_per_tet,
                         const int64_t *list, int64_t nlist, double *vol) {
  for (int64_t k = 0; k < nlist; k++)
    vol[k] = tet_volume(x, tets + (size_t)nodes_per_tet * (size_t)list[k]);
}
