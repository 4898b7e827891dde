/* A ball worn against a flat, driven through the 'archard' effect the way a scene drives it:
 * per window, a contact model writes the per-triangle fields contact_force_slip (sum F_n d_t)
 * and normal_impulse (sum F_n dt) on the ball's surface, then the effect wears the ball.
 *
 * The ball: the lower cap (polar radius up to r_max) of a sphere of radius R whose lowest point
 * is the origin, meshed with nr rings of 6k nodes around a centre node (a hexagonal disc mapped
 * onto the sphere), an open surface.  The flat: the half-space z < z_p, rigid, unworn, sliding
 * along x by L per window; between them an elastic foundation (Winkler layer) of stiffness kw:
 * pressure kw * max(0, z_p - z), integrated exactly over each (linear) triangle, z_p found by
 * bisection so the normal load is F.
 *
 * Why the scar law holds.  Archard's law makes the local recession rate along z equal
 * (K/H) p.  While the ball and the flat stay in contact over the scar, every point of the
 * scar recedes along z at the same rate (the rate at which the flat approaches), so (K/H) p is
 * uniform: the wear-steady pressure is uniform over the scar, p = F / (pi a^2), and the scar
 * is the flat cut of the sphere by z = h.  The removed volume is the cap, pi h^2 (R - h/3),
 * and equals (K/H) F s, so for h << R: d = 2a = (64 R K F s / (pi H))^(1/4).  The Winkler
 * layer reaches that steady state: a point deeper in the layer carries more pressure and
 * wears faster, so the penetration evens out over a distance of the order 1 / ((K/H) kw).
 * The layer's own penetration (F / (pi a^2 kw)) does not enter h: the flat cut of the worn
 * ball is at the depth of its lowest point.
 *
 * Used by test_archard_scar.c (the scar law within 1 % after refinement) and by
 * bench/wear_accuracy.c (error against the step controls). */
#ifndef ARCHARD_SCAR_MODEL_H
#define ARCHARD_SCAR_MODEL_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wear/wear.h"

typedef struct ScarBall {
  int nr;
  int64_t nn, nt;
  double *xyz;
  int64_t *tris;
} ScarBall;

/* The cap mesh; 0 or -1 (memory). */
static int scar_ball_make(ScarBall *b, double R, double r_max, int nr) {
  memset(b, 0, sizeof *b);
  b->nr = nr;
  b->nn = 1 + 3 * (int64_t)nr * (nr + 1);
  b->nt = 6 * (int64_t)nr * nr;
  b->xyz = calloc((size_t)b->nn * 3, sizeof *b->xyz);
  b->tris = calloc((size_t)b->nt * 3, sizeof *b->tris);
  if (!b->xyz || !b->tris)
    return -1;
  /* ring k: 6k nodes starting at index 1 + 3k(k-1), angles 2 pi j / (6k) */
  for (int k = 1; k <= nr; k++) {
    const double r = r_max * k / nr;
    for (int j = 0; j < 6 * k; j++) {
      const double phi = 2 * M_PI * j / (6.0 * k);
      double *x = b->xyz + 3 * (1 + 3 * (int64_t)k * (k - 1) + j);
      x[0] = r * cos(phi);
      x[1] = r * sin(phi);
      x[2] = R - sqrt(R * R - r * r);
    }
  }
  /* the centre fan, then the strips between rings k-1 and k, walking both by angle */
  int64_t t = 0;
  for (int j = 0; j < 6; j++) {
    b->tris[3 * t] = 0;
    b->tris[3 * t + 1] = 1 + j;
    b->tris[3 * t + 2] = 1 + (j + 1) % 6;
    t++;
  }
  for (int k = 2; k <= nr; k++) {
    const int64_t in0 = 1 + 3 * (int64_t)(k - 1) * (k - 2), out0 = 1 + 3 * (int64_t)k * (k - 1);
    const int nin = 6 * (k - 1), nout = 6 * k;
    int i = 0, o = 0;
    while (i < nin || o < nout) {
      const double ai = 2 * M_PI * (i + 1) / nin, ao = 2 * M_PI * (o + 1) / nout;
      b->tris[3 * t] = in0 + i % nin;
      b->tris[3 * t + 1] = out0 + o % nout;
      if (o < nout && (i >= nin || ao <= ai + 1e-12)) {
        b->tris[3 * t + 2] = out0 + (o + 1) % nout;
        o++;
      } else {
        b->tris[3 * t + 2] = in0 + (i + 1) % nin;
        i++;
      }
      t++;
    }
  }
  /* outward (downward at the bottom of the ball) by the right-hand rule */
  for (int64_t q = 0; q < b->nt; q++) {
    int64_t *v = b->tris + 3 * q;
    const double *p0 = b->xyz + 3 * v[0], *p1 = b->xyz + 3 * v[1], *p2 = b->xyz + 3 * v[2];
    double nz = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    if (nz > 0) {
      int64_t s = v[1];
      v[1] = v[2];
      v[2] = s;
    }
  }
  return t == b->nt ? 0 : -1;
}

static void scar_ball_free(ScarBall *b) {
  free(b->xyz);
  free(b->tris);
  memset(b, 0, sizeof *b);
}

/* Integral over triangle (p0, p1, p2) of max(0, zp - z), exact for the linear z: the polygon
 * where z < zp (clipped by one plane) split into a fan. */
static double scar_tri_penetration(const double *p0, const double *p1, const double *p2,
                                   double zp, double *area_out, double *nz_out) {
  const double *p[3] = {p0, p1, p2};
  double poly[4][3];
  int np = 0;
  for (int k = 0; k < 3; k++) {
    const double *a = p[k], *b = p[(k + 1) % 3];
    const double ga = zp - a[2], gb = zp - b[2];
    if (ga >= 0)
      memcpy(poly[np++], a, sizeof poly[0]);
    if ((ga >= 0) != (gb >= 0)) {
      const double s = ga / (ga - gb);
      for (int c = 0; c < 3; c++)
        poly[np][c] = a[c] + s * (b[c] - a[c]);
      np++;
    }
  }
  double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                 e1[0] * e2[1] - e1[1] * e2[0]};
  const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  *area_out = 0.5 * len;
  *nz_out = len > 0 ? fabs(n[2]) / len : 0;
  double sum = 0;
  for (int k = 1; k + 1 < np; k++) {
    const double *a = poly[0], *b = poly[k], *c = poly[k + 1];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double m[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                   u[0] * w[1] - u[1] * w[0]};
    const double A = 0.5 * sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    sum += A * (3 * zp - a[2] - b[2] - c[2]) / 3.0;
  }
  return sum;
}

/* Per-triangle normal force (N) from the Winkler layer, with z_p solved for a vertical load F.
 * Returns z_p. */
static double scar_contact(int64_t nt, const int64_t *tris, const double *x, double kw,
                           double F, double *force) {
  double zmin = INFINITY;
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++)
      zmin = fmin(zmin, x[3 * tris[3 * t + k] + 2]);
  double lo = zmin, hi = zmin + 1e-3; /* a millimetre of layer is far more than F needs here */
  for (int it = 0; it < 60; it++) { /* 1 mm / 2^60: far below a nanometre */
    const double mid = 0.5 * (lo + hi);
    double total = 0;
    for (int64_t t = 0; t < nt; t++) {
      double A, nz;
      const int64_t *v = tris + 3 * t;
      const double pen = scar_tri_penetration(x + 3 * v[0], x + 3 * v[1], x + 3 * v[2], mid, &A, &nz);
      total += kw * pen * nz;
    }
    if (total > F)
      hi = mid;
    else
      lo = mid;
  }
  const double zp = 0.5 * (lo + hi);
  for (int64_t t = 0; t < nt; t++) {
    double A, nz;
    const int64_t *v = tris + 3 * t;
    force[t] = kw * scar_tri_penetration(x + 3 * v[0], x + 3 * v[1], x + 3 * v[2], zp, &A, &nz);
  }
  return zp;
}

/* The removed cap's depth h for a volume V on a sphere of radius R: pi h^2 (R - h/3) = V
 * (Newton from the small-h value), and its scar diameter 2 sqrt(2 R h - h^2). */
static double scar_depth_for_volume(double R, double V) {
  double h = sqrt(V / (M_PI * R));
  for (int it = 0; it < 50; it++)
    h -= (M_PI * h * h * (R - h / 3) - V) / (M_PI * (2 * h * R - h * h));
  return h;
}

static double scar_diameter_for_depth(double R, double h) { return 2 * sqrt(2 * R * h - h * h); }

#endif
