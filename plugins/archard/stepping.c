/* The distance step: how far the worn shape may be advanced in one go, and the checks that
 * refuse a step (a flipped triangle or tet, a node that would wear through the part). */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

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

double archard_ray_hit(const double *o, const double *d, const double *a, const double *b,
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

/* A uniform grid of buckets over the surface's bounding box; each triangle is listed in the
 * buckets its bounding box overlaps, so a ray only tests the triangles of the buckets it
 * crosses (walked in order along the ray, stopping once a hit is nearer than the next bucket):
 * O(nodes x triangles per bucket crossed) instead of O(nodes x triangles). */
typedef struct Buckets {
  double lo[3], h;
  int64_t n[3];
  int64_t *off, *tri; /* CSR: bucket -> triangles */
} Buckets;

static int64_t bucket_coord(const Buckets *b, int k, double x) {
  const double f = floor((x - b->lo[k]) / b->h);
  if (!(f > 0)) /* and NaN: no undefined conversion */
    return 0;
  if (f >= (double)b->n[k])
    return b->n[k] - 1;
  int64_t c = (int64_t)f;
  return c < 0 ? 0 : c >= b->n[k] ? b->n[k] - 1 : c;
}

static int buckets_build(Buckets *b, const ArchardGeom *g) {
  double hi[3] = {-INFINITY, -INFINITY, -INFINITY}, area = 0;
  for (int k = 0; k < 3; k++)
    b->lo[k] = INFINITY;
  for (int64_t i = 0; i < g->nn; i++)
    for (int k = 0; k < 3; k++) {
      if (!isfinite(g->xyz[3 * i + k]))
        return -1; /* the full scan then */
      b->lo[k] = fmin(b->lo[k], g->xyz[3 * i + k]);
      hi[k] = fmax(hi[k], g->xyz[3 * i + k]);
    }
  for (int64_t t = 0; t < g->nt; t++)
    area += g->area[t];
  /* buckets about two triangles across, at most ~8 per triangle */
  double ext = fmax(hi[0] - b->lo[0], fmax(hi[1] - b->lo[1], hi[2] - b->lo[2]));
  b->h = fmax(2 * sqrt(2 * area / (double)(g->nt > 0 ? g->nt : 1)), ext / 256);
  if (!(b->h > 0))
    b->h = 1;
  for (;;) {
    double cells = 1;
    for (int k = 0; k < 3; k++) {
      b->n[k] = (int64_t)floor((hi[k] - b->lo[k]) / b->h) + 1;
      cells *= (double)b->n[k];
    }
    if (cells <= 8.0 * (double)g->nt + 64)
      break;
    b->h *= 1.25;
  }
  const int64_t nc = b->n[0] * b->n[1] * b->n[2];
  b->off = calloc((size_t)nc + 1, sizeof *b->off);
  if (!b->off)
    return -1;
  for (int pass = 0; pass < 2; pass++) {
    for (int64_t t = 0; t < g->nt; t++) {
      const int64_t *v = g->tris + 3 * t;
      int64_t c0[3], c1[3];
      for (int k = 0; k < 3; k++) {
        double a = g->xyz[3 * v[0] + k], bb = g->xyz[3 * v[1] + k], c = g->xyz[3 * v[2] + k];
        c0[k] = bucket_coord(b, k, fmin(a, fmin(bb, c)) - 1e-9 * b->h);
        c1[k] = bucket_coord(b, k, fmax(a, fmax(bb, c)) + 1e-9 * b->h);
      }
      for (int64_t z = c0[2]; z <= c1[2]; z++)
        for (int64_t y = c0[1]; y <= c1[1]; y++)
          for (int64_t x = c0[0]; x <= c1[0]; x++) {
            const int64_t cell = (z * b->n[1] + y) * b->n[0] + x;
            if (pass == 0)
              b->off[cell + 1]++;
            else
              b->tri[b->off[cell]++] = t;
          }
    }
    if (pass == 0) {
      for (int64_t c = 0; c < nc; c++)
        b->off[c + 1] += b->off[c];
      b->tri = malloc((size_t)(b->off[nc] > 0 ? b->off[nc] : 1) * sizeof *b->tri);
      if (!b->tri) {
        free(b->off);
        return -1;
      }
    } else {
      for (int64_t c = nc; c > 0; c--) /* the fill shifted each start to the next */
        b->off[c] = b->off[c - 1];
      b->off[0] = 0;
    }
  }
  return 0;
}

/* The nearest triangle (not touching node i) the ray o + h d leaves the material through:
 * walk the buckets along the ray (Amanatides and Woo's traversal). */
static double ray_cast(const ArchardGeom *g, const Buckets *b, int64_t i, const double *o,
                       const double *d) {
  int64_t c[3], step[3];
  double tmax[3], tdelta[3];
  for (int k = 0; k < 3; k++) {
    c[k] = bucket_coord(b, k, o[k]);
    if (d[k] > 0) {
      step[k] = 1;
      tmax[k] = (b->lo[k] + (double)(c[k] + 1) * b->h - o[k]) / d[k];
      tdelta[k] = b->h / d[k];
    } else if (d[k] < 0) {
      step[k] = -1;
      tmax[k] = (b->lo[k] + (double)c[k] * b->h - o[k]) / d[k];
      tdelta[k] = -b->h / d[k];
    } else {
      step[k] = 0;
      tmax[k] = tdelta[k] = INFINITY;
    }
  }
  double best = INFINITY;
  for (;;) {
    const int64_t cell = (c[2] * b->n[1] + c[1]) * b->n[0] + c[0];
    for (int64_t j = b->off[cell]; j < b->off[cell + 1]; j++) {
      const int64_t t = b->tri[j];
      const int64_t *v = g->tris + 3 * t;
      if (v[0] == i || v[1] == i || v[2] == i)
        continue;
      const double *n = g->normal + 3 * t;
      if (d[0] * n[0] + d[1] * n[1] + d[2] * n[2] <= 1e-6)
        continue; /* entering material, not leaving it */
      double h = archard_ray_hit(o, d, g->xyz + 3 * v[0], g->xyz + 3 * v[1], g->xyz + 3 * v[2]);
      if (h < best)
        best = h;
    }
    const int k = tmax[0] < tmax[1] ? (tmax[0] < tmax[2] ? 0 : 2) : (tmax[1] < tmax[2] ? 1 : 2);
    /* a hit nearer than this bucket's far side cannot be beaten by a later bucket (a little
     * slack for hits on the face between two buckets) */
    if (best <= tmax[k] - 1e-12 * b->h || !isfinite(tmax[k]))
      break;
    c[k] += step[k];
    if (c[k] < 0 || c[k] >= b->n[k])
      break;
    tmax[k] += tdelta[k];
  }
  return best;
}

/* Without the buckets (out of memory): every triangle. */
static double ray_cast_all(const ArchardGeom *g, int64_t i, const double *o, const double *d) {
  double best = INFINITY;
  for (int64_t t = 0; t < g->nt; t++) {
    const int64_t *v = g->tris + 3 * t;
    if (v[0] == i || v[1] == i || v[2] == i)
      continue;
    const double *n = g->normal + 3 * t;
    if (d[0] * n[0] + d[1] * n[1] + d[2] * n[2] <= 1e-6)
      continue;
    double h = archard_ray_hit(o, d, g->xyz + 3 * v[0], g->xyz + 3 * v[1], g->xyz + 3 * v[2]);
    if (h < best)
      best = h;
  }
  return best;
}

void archard_thickness(const ArchardGeom *g, const double *rate, const double *dir,
                       double *thick) {
  int64_t moving = 0;
  for (int64_t i = 0; i < g->nn; i++)
    moving += rate[i] > 0;
  Buckets b = {0};
  const int use = moving > 0 && buckets_build(&b, g) == 0;
  for (int64_t i = 0; i < g->nn; i++) {
    thick[i] = INFINITY;
    if (!(rate[i] > 0))
      continue;
    const double *o = g->xyz + 3 * i, *d = dir + 3 * i;
    thick[i] = use ? ray_cast(g, &b, i, o, d) : ray_cast_all(g, i, o, d);
  }
  if (use) {
    free(b.off);
    free(b.tri);
  }
}

static void tri_cross(const double *x, const int64_t *v, double n[3]) {
  const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2];
  double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = ab[1] * ac[2] - ab[2] * ac[1];
  n[1] = ab[2] * ac[0] - ab[0] * ac[2];
  n[2] = ab[0] * ac[1] - ab[1] * ac[0];
}

int archard_surface_inverts(const ArchardGeom *g, const double *xnew, const double *xref,
                            int64_t *tri) {
  for (int64_t t = 0; t < g->nt; t++) {
    const int64_t *v = g->tris + 3 * t;
    double n[3], r[3];
    tri_cross(xnew, v, n);
    const double *n0 = g->normal + 3 * t;
    /* 2 A_new cos(angle) must stay above a small fraction of 2 A_old */
    int bad = n[0] * n0[0] + n[1] * n0[1] + n[2] * n0[2] <= 1e-3 * 2 * g->area[t];
    if (!bad && xref) {
      /* and the turn since the reference shape: steps of less than 90 degrees each can fold
       * a triangle over in a few (a worn edge passing the next row of nodes) */
      tri_cross(xref, v, r);
      const double lr = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
      bad = lr > 0 && n[0] * r[0] + n[1] * r[1] + n[2] * r[2] <= 1e-3 * 2 * g->area[t] * lr;
    }
    if (bad) {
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

/* ---- self-intersection of the proposed surface ------------------------------------------- */

/* Whether segment pq meets triangle abc (Moller-Trumbore on the segment, ends and edges
 * included with a relative slack: touching counts, as for CGAL's exact check in remesh). */
static int segment_hits_triangle(const double *p, const double *q, const double *a,
                                 const double *b, const double *c) {
  const double slack = 1e-10;
  double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double h[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
                 d[0] * e2[1] - d[1] * e2[0]};
  double det = e1[0] * h[0] + e1[1] * h[1] + e1[2] * h[2];
  /* parallel (or coplanar: a measure-zero case the fold check covers for neighbours) */
  const double scale = sqrt((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) *
                            (e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]) *
                            (e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]));
  if (!(fabs(det) > 1e-12 * scale))
    return 0;
  double inv = 1.0 / det;
  double s[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  double u = (s[0] * h[0] + s[1] * h[1] + s[2] * h[2]) * inv;
  if (u < -slack || u > 1 + slack)
    return 0;
  double qv[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
                  s[0] * e1[1] - s[1] * e1[0]};
  double v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) * inv;
  if (v < -slack || u + v > 1 + slack)
    return 0;
  double t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) * inv;
  return t >= -slack && t <= 1 + slack;
}

/* Triangles s and t of the surface at positions x intersect (beyond what they share): with no
 * shared corner, any edge of one through the other; with one shared corner, the edge opposite
 * it through the other (two non-coplanar triangles through a common point meet along a
 * segment from it, whose far end lies on one of those edges).  Edge neighbours are the fold
 * check's (archard_surface_inverts). */
static int triangles_intersect(const double *x, const int64_t *vs, const int64_t *vt) {
  int shared = 0, si = -1, ti = -1;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (vs[i] == vt[j]) {
        shared++;
        si = i;
        ti = j;
      }
  if (shared >= 2)
    return 0;
  const double *A[3] = {x + 3 * vs[0], x + 3 * vs[1], x + 3 * vs[2]};
  const double *B[3] = {x + 3 * vt[0], x + 3 * vt[1], x + 3 * vt[2]};
  if (shared == 1)
    return segment_hits_triangle(A[(si + 1) % 3], A[(si + 2) % 3], B[0], B[1], B[2]) ||
           segment_hits_triangle(B[(ti + 1) % 3], B[(ti + 2) % 3], A[0], A[1], A[2]);
  for (int k = 0; k < 3; k++)
    if (segment_hits_triangle(A[k], A[(k + 1) % 3], B[0], B[1], B[2]) ||
        segment_hits_triangle(B[k], B[(k + 1) % 3], A[0], A[1], A[2]))
      return 1;
  return 0;
}

int archard_surface_self_intersects(const ArchardGeom *g, const double *xnew, int64_t pair[2],
                                    double where[3]) {
  pair[0] = pair[1] = -1;
  /* the triangles that moved (only they can have started to intersect) */
  unsigned char *moved = calloc((size_t)(g->nt > 0 ? g->nt : 1), 1);
  if (!moved)
    return -1;
  int64_t nmoved = 0;
  for (int64_t t = 0; t < g->nt; t++)
    for (int k = 0; k < 3 && !moved[t]; k++) {
      const int64_t i = g->tris[3 * t + k];
      if (xnew[3 * i] != g->xyz[3 * i] || xnew[3 * i + 1] != g->xyz[3 * i + 1] ||
          xnew[3 * i + 2] != g->xyz[3 * i + 2]) {
        moved[t] = 1;
        nmoved++;
      }
    }
  int found = 0;
  if (nmoved == 0) {
    free(moved);
    return 0;
  }
  /* buckets over the proposed positions */
  ArchardGeom gn = *g;
  gn.xyz = (double *)xnew;
  Buckets b = {0};
  if (buckets_build(&b, &gn)) {
    free(moved);
    return -1;
  }
  int64_t *seen = malloc((size_t)(g->nt > 0 ? g->nt : 1) * sizeof *seen);
  if (!seen) {
    free(b.off);
    free(b.tri);
    free(moved);
    return -1;
  }
  for (int64_t t = 0; t < g->nt; t++)
    seen[t] = -1;
  for (int64_t t = 0; t < g->nt && !found; t++) {
    if (!moved[t])
      continue;
    const int64_t *v = g->tris + 3 * t;
    int64_t c0[3], c1[3];
    for (int k = 0; k < 3; k++) {
      double p0 = xnew[3 * v[0] + k], p1 = xnew[3 * v[1] + k], p2 = xnew[3 * v[2] + k];
      c0[k] = bucket_coord(&b, k, fmin(p0, fmin(p1, p2)) - 1e-9 * b.h);
      c1[k] = bucket_coord(&b, k, fmax(p0, fmax(p1, p2)) + 1e-9 * b.h);
    }
    for (int64_t z = c0[2]; z <= c1[2] && !found; z++)
      for (int64_t y = c0[1]; y <= c1[1] && !found; y++)
        for (int64_t xx = c0[0]; xx <= c1[0] && !found; xx++) {
          const int64_t cell = (z * b.n[1] + y) * b.n[0] + xx;
          for (int64_t j = b.off[cell]; j < b.off[cell + 1]; j++) {
            const int64_t u = b.tri[j];
            if (u == t || seen[u] == t || (moved[u] && u < t))
              continue; /* itself, tested from another bucket, or tested as u's pair */
            seen[u] = t;
            if (triangles_intersect(xnew, v, g->tris + 3 * u)) {
              pair[0] = t;
              pair[1] = u;
              found = 1;
              break;
            }
          }
        }
  }
  if (found) {
    /* a point near the problem: the mean of the two triangles' centroids */
    for (int k = 0; k < 3; k++) {
      double sum = 0;
      for (int m = 0; m < 2; m++)
        for (int c = 0; c < 3; c++)
          sum += xnew[3 * g->tris[3 * pair[m] + c] + k];
      where[k] = sum / 6;
    }
  }
  free(seen);
  free(b.off);
  free(b.tri);
  free(moved);
  return found;
}
