/* Measures of the worn tool: the volume between two shapes, thickness and width at a
 * section, the profile of a cross-section. */
#include <math.h>
#include <stddef.h>

#include "archard.h"

/* x0 . (x1 x x2) / 6: the signed volume of the tet (origin, x0, x1, x2). */
static double triple(const double *a, const double *b, const double *c) {
  return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
}

double archard_swept_volume(int64_t nt, const int64_t *tris, const double *x_old,
                            const double *x_new, double *per_tri) {
  double total = 0;
  for (int64_t t = 0; t < nt; t++) {
    const int64_t *v = tris + 3 * t;
    /* The origin at the triangle's first old corner keeps the sums well conditioned. */
    const double *o = x_old + 3 * v[0];
    double P[3][3], Q[3][3]; /* old and new corners relative to o */
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 3; j++) {
        P[k][j] = x_old[3 * v[k] + j] - o[j];
        Q[k][j] = x_new[3 * v[k] + j] - o[j];
      }
    /* Faces oriented out of the removed region: the old triangle as is (outward of the
     * tool), the new one reversed, the side of edge p->q as the quad (p, p', q', q). */
    double vol = triple(P[0], P[1], P[2]) + triple(Q[0], Q[2], Q[1]);
    for (int k = 0; k < 3; k++) {
      int a = k, b = (k + 1) % 3;
      const double *p = P[a], *pn = Q[a], *qn = Q[b], *q = P[b];
      if (v[a] < v[b]) /* diagonal p - q' */
        vol += triple(p, pn, qn) + triple(p, qn, q);
      else /* diagonal p' - q */
        vol += triple(p, pn, q) + triple(pn, qn, q);
    }
    if (per_tri)
      per_tri[t] = vol;
    total += vol;
  }
  return total;
}

int64_t archard_section(const ArchardGeom *g, int axis, double value, int a, int b,
                        double *extent_a, double *extent_b) {
  double lo_a = INFINITY, hi_a = -INFINITY, lo_b = INFINITY, hi_b = -INFINITY;
  int64_t nseg = 0;
  for (int64_t t = 0; t < g->nt; t++) {
    const int64_t *v = g->tris + 3 * t;
    int npts = 0;
    for (int k = 0; k < 3; k++) {
      const double *p = g->xyz + 3 * v[k], *q = g->xyz + 3 * v[(k + 1) % 3];
      double dp = p[axis] - value, dq = q[axis] - value;
      if ((dp < 0 && dq < 0) || (dp > 0 && dq > 0) || (dp == 0 && dq == 0))
        continue;
      double s = dp / (dp - dq);
      double pa = p[a] + s * (q[a] - p[a]), pb = p[b] + s * (q[b] - p[b]);
      lo_a = fmin(lo_a, pa);
      hi_a = fmax(hi_a, pa);
      lo_b = fmin(lo_b, pb);
      hi_b = fmax(hi_b, pb);
      npts++;
    }
    if (npts >= 2)
      nseg++;
  }
  *extent_a = nseg ? hi_a - lo_a : 0;
  *extent_b = nseg ? hi_b - lo_b : 0;
  return nseg;
}

int64_t archard_profile(const ArchardGeom *g, int axis, double value, int a, int b,
                        double *seg, int64_t cap) {
  int64_t nseg = 0;
  for (int64_t t = 0; t < g->nt; t++) {
    const int64_t *v = g->tris + 3 * t;
    /* An edge lying in the plane is shared by a triangle on each side: only the one whose
     * third corner is on the + side reports it, so each piece of the profile comes once. */
    int on = 0;
    double off = 0;
    for (int k = 0; k < 3; k++) {
      double d = g->xyz[3 * v[k] + axis] - value;
      if (d == 0)
        on++;
      else
        off = d;
    }
    if (on == 2 && off < 0)
      continue;
    double pts[3][2];
    int npts = 0;
    for (int k = 0; k < 3 && npts < 3; k++) {
      const double *p = g->xyz + 3 * v[k], *q = g->xyz + 3 * v[(k + 1) % 3];
      double dp = p[axis] - value, dq = q[axis] - value;
      /* the same crossing rule as archard_section, so the two measures agree */
      if ((dp < 0 && dq < 0) || (dp > 0 && dq > 0) || (dp == 0 && dq == 0))
        continue;
      double s = dp / (dp - dq);
      pts[npts][0] = p[a] + s * (q[a] - p[a]);
      pts[npts][1] = p[b] + s * (q[b] - p[b]);
      npts++;
    }
    if (npts < 2)
      continue;
    /* a corner on the plane is found by both its edges: take the two distinct points */
    int j = 1;
    if (npts == 3 && pts[1][0] == pts[0][0] && pts[1][1] == pts[0][1])
      j = 2;
    if (pts[j][0] == pts[0][0] && pts[j][1] == pts[0][1])
      continue; /* the plane only touches a corner */
    if (seg && nseg < cap) {
      seg[4 * nseg + 0] = pts[0][0];
      seg[4 * nseg + 1] = pts[0][1];
      seg[4 * nseg + 2] = pts[j][0];
      seg[4 * nseg + 3] = pts[j][1];
    }
    nseg++;
  }
  return nseg;
}
