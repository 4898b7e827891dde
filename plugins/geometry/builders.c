/* Tool surfaces built from dimensions: the chisel point and the sweep are planforms (a plane
 * cell complex in x-y, x the direction of travel) extruded through their thickness in z, so
 * each is an exact polyhedron whose volume and region areas have closed forms (computed here
 * from the dimensions, independently of the triangulation, for the tests).  Ribs are convex
 * prisms standing on the sweep's wings; cgal_geometry.cpp unites them with it.
 * docs/geometry.md draws both tools and gives the dimensions. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "builders.h"

#define PI 3.14159265358979323846
#define CELL_MAX 72

/* ---- a plane cell complex and its extrusion ------------------------------------------------ */
typedef struct Cell {
  int n;               /* convex: vertices CCW (collinear ones allowed); annulus: outer loop */
  int v[CELL_MAX];
  int etag[CELL_MAX];  /* region of the wall on edge v[k] -> v[k+1] when it is a boundary */
  int tag;             /* region of its top and bottom faces */
  int annulus;         /* 1: v is the outer loop, in[] the hole (same count, same angles) */
  int in[CELL_MAX];
  int hole_tag;        /* region of the hole's wall */
} Cell;

typedef struct Plan {
  double *p; /* x, y */
  int np, cap;
  Cell *cells;
  int nc, ccap;
} Plan;

typedef struct Out {
  double *xyz;
  int64_t nv, vcap;
  int64_t *tris;
  int32_t *reg;
  int64_t nt, tcap;
} Out;

static int plan_point(Plan *P, double x, double y) {
  if (P->np == P->cap) {
    int cap = P->cap ? 2 * P->cap : 64;
    double *g = realloc(P->p, sizeof *g * 2 * (size_t)cap);
    if (!g)
      return -1;
    P->p = g;
    P->cap = cap;
  }
  P->p[2 * P->np] = x;
  P->p[2 * P->np + 1] = y;
  return P->np++;
}

static Cell *plan_cell(Plan *P, int tag) {
  if (P->nc == P->ccap) {
    int cap = P->ccap ? 2 * P->ccap : 8;
    Cell *g = realloc(P->cells, sizeof *g * (size_t)cap);
    if (!g)
      return NULL;
    P->cells = g;
    P->ccap = cap;
  }
  Cell *c = &P->cells[P->nc++];
  memset(c, 0, sizeof *c);
  c->tag = tag;
  c->hole_tag = tag;
  return c;
}

static void cell_add(Cell *c, int v, int wall) {
  c->etag[c->n] = wall;
  c->v[c->n++] = v;
}

static void plan_free(Plan *P) {
  free(P->p);
  free(P->cells);
  memset(P, 0, sizeof *P);
}

static int64_t out_vertex(Out *o, double x, double y, double z) {
  if (o->nv == o->vcap) {
    int64_t cap = o->vcap ? 2 * o->vcap : 256;
    double *g = realloc(o->xyz, sizeof *g * 3 * (size_t)cap);
    if (!g)
      return -1;
    o->xyz = g;
    o->vcap = cap;
  }
  o->xyz[3 * o->nv] = x;
  o->xyz[3 * o->nv + 1] = y;
  o->xyz[3 * o->nv + 2] = z;
  return o->nv++;
}

static int out_tri(Out *o, int64_t a, int64_t b, int64_t c, int32_t r) {
  if (o->nt == o->tcap) {
    int64_t cap = o->tcap ? 2 * o->tcap : 512;
    int64_t *g = realloc(o->tris, sizeof *g * 3 * (size_t)cap);
    if (!g)
      return -1;
    o->tris = g;
    int32_t *h = realloc(o->reg, sizeof *h * (size_t)cap);
    if (!h)
      return -1;
    o->reg = h;
    o->tcap = cap;
  }
  o->tris[3 * o->nt] = a;
  o->tris[3 * o->nt + 1] = b;
  o->tris[3 * o->nt + 2] = c;
  o->reg[o->nt++] = r;
  return 0;
}

typedef struct DirEdge {
  int a, b, wall;
} DirEdge;

static int edge_cmp(const void *x, const void *y) {
  const DirEdge *p = x, *q = y;
  if (p->a != q->a)
    return p->a < q->a ? -1 : 1;
  return (p->b > q->b) - (p->b < q->b);
}

/* Is (b, a) among the directed edges?  (sorted by a, then b) */
static int has_edge(const DirEdge *e, size_t n, int a, int b) {
  DirEdge key = {a, b, 0};
  return bsearch(&key, e, n, sizeof *e, edge_cmp) != NULL;
}

/* The planform extruded from z0 to z1: a closed, outward surface (top +z, bottom -z, a wall on
 * every boundary edge of the complex). */
static int extrude(const Plan *P, double z0, double z1, Out *o) {
  const int64_t base = o->nv;
  for (int i = 0; i < P->np; i++)
    if (out_vertex(o, P->p[2 * i], P->p[2 * i + 1], z0) < 0)
      return -1;
  for (int i = 0; i < P->np; i++)
    if (out_vertex(o, P->p[2 * i], P->p[2 * i + 1], z1) < 0)
      return -1;
#define BOT(i) (base + (i))
#define TOP(i) (base + P->np + (i))
  size_t ne = 0;
  for (int c = 0; c < P->nc; c++)
    ne += (size_t)(P->cells[c].annulus ? 2 : 1) * (size_t)P->cells[c].n;
  DirEdge *e = malloc(sizeof *e * (ne ? ne : 1));
  if (!e)
    return -1;
  ne = 0;
  for (int ci = 0; ci < P->nc; ci++) {
    const Cell *c = &P->cells[ci];
    const int n = c->n;
    for (int k = 0; k < n; k++)
      e[ne++] = (DirEdge){c->v[k], c->v[(k + 1) % n], c->etag[k]};
    if (c->annulus)
      for (int k = 0; k < n; k++)
        e[ne++] = (DirEdge){c->in[(k + 1) % n], c->in[k], c->hole_tag};
    if (!c->annulus) {
      /* a fan from the centroid: valid for a convex cell even with collinear vertices */
      double cx = 0, cy = 0;
      for (int k = 0; k < n; k++) {
        cx += P->p[2 * c->v[k]] / n;
        cy += P->p[2 * c->v[k] + 1] / n;
      }
      int64_t cb = out_vertex(o, cx, cy, z0), ct = out_vertex(o, cx, cy, z1);
      if (cb < 0 || ct < 0) {
        free(e);
        return -1;
      }
      for (int k = 0; k < n; k++) {
        int a = c->v[k], b = c->v[(k + 1) % n];
        if (out_tri(o, ct, TOP(a), TOP(b), c->tag) || out_tri(o, cb, BOT(b), BOT(a), c->tag)) {
          free(e);
          return -1;
        }
      }
    } else {
      for (int k = 0; k < n; k++) {
        int o0 = c->v[k], o1 = c->v[(k + 1) % n], i0 = c->in[k], i1 = c->in[(k + 1) % n];
        if (out_tri(o, TOP(o0), TOP(o1), TOP(i1), c->tag) ||
            out_tri(o, TOP(o0), TOP(i1), TOP(i0), c->tag) ||
            out_tri(o, BOT(o0), BOT(i1), BOT(o1), c->tag) ||
            out_tri(o, BOT(o0), BOT(i0), BOT(i1), c->tag)) {
          free(e);
          return -1;
        }
      }
    }
  }
  qsort(e, ne, sizeof *e, edge_cmp);
  for (size_t k = 0; k < ne; k++) {
    if (has_edge(e, ne, e[k].b, e[k].a))
      continue; /* shared by two cells: inside the planform */
    int a = e[k].a, b = e[k].b;
    if (out_tri(o, BOT(a), BOT(b), TOP(b), e[k].wall) ||
        out_tri(o, BOT(a), TOP(b), TOP(a), e[k].wall)) {
      free(e);
      return -1;
    }
  }
#undef BOT
#undef TOP
  free(e);
  return 0;
}

static void out_to_tool(Out *o, GeoTool *t) {
  t->surf.nv = o->nv;
  t->surf.nt = o->nt;
  t->surf.xyz = o->xyz;
  t->surf.tris = o->tris;
  t->surf.region = o->reg;
  memset(o, 0, sizeof *o);
}

static void out_free(Out *o) {
  free(o->xyz);
  free(o->tris);
  free(o->reg);
  memset(o, 0, sizeof *o);
}

void geo_tool_free(GeoTool *t) {
  if (!t)
    return;
  free(t->surf.xyz);
  free(t->surf.tris);
  free(t->surf.region);
  memset(t, 0, sizeof *t);
}

double geo_surf_volume(const RemeshSurf *s) {
  double v = 0;
  for (int64_t t = 0; t < s->nt; t++) {
    const double *a = s->xyz + 3 * s->tris[3 * t], *b = s->xyz + 3 * s->tris[3 * t + 1],
                 *c = s->xyz + 3 * s->tris[3 * t + 2];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}

void geo_surf_areas(const RemeshSurf *s, int nregions, double *area) {
  for (int r = 0; r < nregions; r++)
    area[r] = 0;
  for (int64_t t = 0; t < s->nt; t++) {
    const double *a = s->xyz + 3 * s->tris[3 * t], *b = s->xyz + 3 * s->tris[3 * t + 1],
                 *c = s->xyz + 3 * s->tris[3 * t + 2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                   u[0] * w[1] - u[1] * w[0]};
    int r = s->region[t];
    if (r >= 0 && r < nregions)
      area[r] += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
}

static void set_names(GeoTool *t, const char *const *names, int n) {
  t->nregions = n;
  for (int i = 0; i < n; i++)
    snprintf(t->names[i], GEO_NAME, "%s", names[i]);
}

/* ---- the chisel point ---------------------------------------------------------------------- */
enum { CH_TIP = 0, CH_BODY = 1, CH_MOUNT = 2 };

int geo_build_chisel(const GeoChiselDims *d, GeoTool *tool, char *msg, size_t len) {
  memset(tool, 0, sizeof *tool);
  const double L = d->length, W = d->width, T = d->thickness, Ln = d->nose_length,
               Wn = d->nose_width, Lt = d->tip_length, r = d->hole_diameter / 2,
               x1 = d->hole_x, pitch = d->hole_pitch;
  const int N = d->hole_sides;
  /* the decomposition's conditions, each with the dimensions it relates */
  if (N % 8 != 0 || N < 8 || N > 64) {
    snprintf(msg, len, "hole_sides = %d: must be a multiple of 8 in [8, 64] (the square cell "
             "around a hole shares its corners with the polygon)", N);
    return REMESH_ERR_RANGE;
  }
  if (!(Lt < Ln)) {
    snprintf(msg, len, "tip_length = %g m must be shorter than nose_length = %g m (the carbide "
             "plate lies in the tapered nose)", Lt, Ln);
    return REMESH_ERR_RANGE;
  }
  if (!(Wn <= W)) {
    snprintf(msg, len, "nose_width = %g m must not exceed width = %g m", Wn, W);
    return REMESH_ERR_RANGE;
  }
  if (!(2 * r <= 0.6 * W)) {
    snprintf(msg, len, "hole_diameter = %g m must be at most 0.6 x width = %g m", 2 * r, 0.6 * W);
    return REMESH_ERR_RANGE;
  }
  if (!(x1 - W / 2 > 0.02 * W)) {
    snprintf(msg, len, "hole_x = %g m must exceed width / 2 = %g m by 2 %% of the width (each "
             "hole sits in a square cell of side width)", x1, W / 2);
    return REMESH_ERR_RANGE;
  }
  if (!(pitch > 1.02 * W)) {
    snprintf(msg, len, "hole_pitch = %g m must exceed 1.02 x width = %g m (the holes' square "
             "cells must not touch)", pitch, 1.02 * W);
    return REMESH_ERR_RANGE;
  }
  if (!(x1 + pitch + W / 2 < L - Ln - 0.02 * W)) {
    snprintf(msg, len, "the second hole's cell ends at hole_x + hole_pitch + width / 2 = %g m, "
             "past length - nose_length = %g m where the nose begins: shorten hole_x or "
             "hole_pitch, or lengthen the point", x1 + pitch + W / 2, L - Ln);
    return REMESH_ERR_RANGE;
  }
  Plan P;
  memset(&P, 0, sizeof P);
  Out o;
  memset(&o, 0, sizeof o);
  int outer[2][CELL_MAX], inner[2][CELL_MAX];
  const double h = W / 2;
  for (int k = 0; k < 2; k++) {
    const double xc = x1 + k * pitch;
    for (int j = 0; j < N; j++) {
      const double a = 2 * PI * j / N;
      const int q = N / 8; /* corners at j = q, 3q, 5q, 7q */
      double px, py;
      /* on the square of half-side h, along the ray at angle a; corners exact */
      if (j == q) { px = xc + h; py = h; }
      else if (j == 3 * q) { px = xc - h; py = h; }
      else if (j == 5 * q) { px = xc - h; py = -h; }
      else if (j == 7 * q) { px = xc + h; py = -h; }
      else if (j < q || j > 7 * q) { px = xc + h; py = h * tan(a); }
      else if (j < 3 * q) { px = xc + h / tan(a); py = h; }
      else if (j < 5 * q) { px = xc - h; py = -h * tan(a); }
      else { px = xc - h / tan(a); py = -h; }
      outer[k][j] = plan_point(&P, px, py);
      inner[k][j] = plan_point(&P, xc + r * cos(a), r * sin(a));
    }
  }
  const int q = N / 8;
  const double xn = L - Ln, xt = L - Lt;
  const double wt = W + (Wn - W) * (Ln - Lt) / Ln; /* width where the carbide begins */
  int b0 = plan_point(&P, 0, -h), b1 = plan_point(&P, 0, h);
  int n0 = plan_point(&P, xn, -h), n1 = plan_point(&P, xn, h);
  int t0 = plan_point(&P, xt, -wt / 2), t1 = plan_point(&P, xt, wt / 2);
  int f0 = plan_point(&P, L, -Wn / 2), f1 = plan_point(&P, L, Wn / 2);
  Cell *c;
  int ok = b0 >= 0 && f1 >= 0;
  for (int k = 0; k < 2 && ok; k++)
    for (int j = 0; j < N; j++)
      ok = ok && outer[k][j] >= 0 && inner[k][j] >= 0;
  if (!ok)
    goto oom;
  /* back strip: (0,-h) -> hole 0's left side bottom to top -> (0,h) */
  if (!(c = plan_cell(&P, CH_BODY)))
    goto oom;
  cell_add(c, b0, CH_BODY);
  for (int j = 5 * q; j >= 3 * q; j--)
    cell_add(c, outer[0][j], CH_BODY);
  cell_add(c, b1, CH_BODY);
  /* the two hole cells */
  for (int k = 0; k < 2; k++) {
    if (!(c = plan_cell(&P, CH_BODY)))
      goto oom;
    c->annulus = 1;
    c->hole_tag = CH_MOUNT;
    for (int j = 0; j < N; j++) {
      cell_add(c, outer[k][j], CH_BODY);
      c->in[j] = inner[k][j];
    }
  }
  /* between the holes: hole 0's right side, hole 1's left side */
  if (!(c = plan_cell(&P, CH_BODY)))
    goto oom;
  cell_add(c, outer[0][7 * q], CH_BODY);
  for (int j = 5 * q; j >= 3 * q; j--)
    cell_add(c, outer[1][j], CH_BODY);
  for (int j = q; j >= -q; j--)
    cell_add(c, outer[0][(j + N) % N], CH_BODY);
  c->n--; /* the loop added outer[0][7q] again last */
  /* after hole 1 up to the nose */
  if (!(c = plan_cell(&P, CH_BODY)))
    goto oom;
  cell_add(c, outer[1][7 * q], CH_BODY);
  cell_add(c, n0, CH_BODY);
  cell_add(c, n1, CH_BODY);
  for (int j = q; j > -q; j--)
    cell_add(c, outer[1][(j + N) % N], CH_BODY);
  /* the steel part of the nose */
  if (!(c = plan_cell(&P, CH_BODY)))
    goto oom;
  cell_add(c, n0, CH_BODY);
  cell_add(c, t0, CH_BODY);
  cell_add(c, t1, CH_BODY);
  cell_add(c, n1, CH_BODY);
  /* the carbide tip */
  if (!(c = plan_cell(&P, CH_TIP)))
    goto oom;
  cell_add(c, t0, CH_TIP);
  cell_add(c, f0, CH_TIP);
  cell_add(c, f1, CH_TIP);
  cell_add(c, t1, CH_TIP);
  if (extrude(&P, 0, T, &o))
    goto oom;
  plan_free(&P);
  out_to_tool(&o, tool);
  static const char *const names[] = {"tip", "body", "mount"};
  set_names(tool, names, 3);
  /* closed forms */
  const double a_hole = 0.5 * N * r * r * sin(2 * PI / N);
  const double a_rect = W * xn, a_bt = 0.5 * (W + wt) * (Ln - Lt), a_tip = 0.5 * (wt + Wn) * Lt;
  const double s_tip = sqrt(Lt * Lt + 0.25 * (wt - Wn) * (wt - Wn));
  const double s_bt = sqrt((Ln - Lt) * (Ln - Lt) + 0.25 * (W - wt) * (W - wt));
  tool->volume = T * (a_rect + a_bt + a_tip - 2 * a_hole);
  tool->carbide_volume = T * a_tip;
  tool->carbide_x = xt;
  tool->feature_gap = fmin(fmin(T, W / 2 - r), fmin(Lt, Ln - Lt));
  tool->area[CH_TIP] = 2 * a_tip + T * (Wn + 2 * s_tip);
  tool->area[CH_BODY] = 2 * (a_rect + a_bt - 2 * a_hole) + T * (W + 2 * xn + 2 * s_bt);
  tool->area[CH_MOUNT] = 2 * N * 2 * r * sin(PI / N) * T;
  return REMESH_OK;
oom:
  plan_free(&P);
  out_free(&o);
  snprintf(msg, len, "out of memory building the chisel");
  return REMESH_ERR_MEMORY;
}

/* ---- the sweep ----------------------------------------------------------------------------- */
enum { SW_WING = 0, SW_EDGE = 1, SW_SHANK = 2, SW_RIB = 3 };

/* Clip convex polygon (x, y pairs, n points) by s . (p) <= c; returns the new count. */
static int clip_half(const double *in, int n, const double s[2], double cval, double *out) {
  int m = 0;
  for (int k = 0; k < n; k++) {
    const double *a = in + 2 * k, *b = in + 2 * ((k + 1) % n);
    double fa = s[0] * a[0] + s[1] * a[1] - cval, fb = s[0] * b[0] + s[1] * b[1] - cval;
    if (fa <= 0) {
      out[2 * m] = a[0];
      out[2 * m + 1] = a[1];
      m++;
    }
    if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
      double u = fa / (fa - fb);
      out[2 * m] = a[0] + u * (b[0] - a[0]);
      out[2 * m + 1] = a[1] + u * (b[1] - a[1]);
      m++;
    }
  }
  return m;
}

static double poly_area(const double *p, int n) {
  double a = 0;
  for (int k = 0; k < n; k++) {
    const double *u = p + 2 * k, *v = p + 2 * ((k + 1) % n);
    a += u[0] * v[1] - u[1] * v[0];
  }
  return 0.5 * a;
}

/* The convex polygon (CCW) moved inward by m: each edge's line offset, consecutive lines
 * intersected. */
static void inset(const double *p, int n, double m, double *out) {
  for (int k = 0; k < n; k++) {
    const double *a = p + 2 * ((k + n - 1) % n), *b = p + 2 * k, *c = p + 2 * ((k + 1) % n);
    double d1[2] = {b[0] - a[0], b[1] - a[1]}, d2[2] = {c[0] - b[0], c[1] - b[1]};
    double l1 = hypot(d1[0], d1[1]), l2 = hypot(d2[0], d2[1]);
    double n1[2] = {-d1[1] / l1, d1[0] / l1}, n2[2] = {-d2[1] / l2, d2[0] / l2}; /* inward */
    /* point on line 1: a + m n1, direction d1; on line 2: b + m n2, direction d2 */
    double p1[2] = {a[0] + m * n1[0], a[1] + m * n1[1]}, p2[2] = {b[0] + m * n2[0], b[1] + m * n2[1]};
    double den = d1[0] * d2[1] - d1[1] * d2[0];
    double t = ((p2[0] - p1[0]) * d2[1] - (p2[1] - p1[1]) * d2[0]) / den;
    out[2 * k] = p1[0] + t * d1[0];
    out[2 * k + 1] = p1[1] + t * d1[1];
  }
}

/* Ribs on one wing: strips of width phi at angle theta to the direction of travel, pitch
 * phi + lam, centred on the wing, clipped to the wing inset by margin. */
static int wing_ribs(const double *wing, int nw, double side, const GeoSweepDims *d,
                     double z0, double z1, Out *ribs, double *area_sum, double *perim_sum,
                     int *count) {
  double in[2 * 8];
  inset(wing, nw, d->margin, in);
  const double th = d->theta_deg * PI / 180;
  /* normal of the rib axis u = (cos th, side sin th) */
  const double v[2] = {-side * sin(th), cos(th)};
  double smin = INFINITY, smax = -INFINITY;
  for (int k = 0; k < nw; k++) {
    double s = v[0] * in[2 * k] + v[1] * in[2 * k + 1];
    smin = fmin(smin, s);
    smax = fmax(smax, s);
  }
  const double pitch = d->phi + d->lam, mid = 0.5 * (smin + smax);
  const int kmax = (int)ceil((smax - smin) / pitch) + 1;
  const double merge = 0.25 * d->phi, min_area = 0.5 * d->phi * d->phi;
  for (int k = -kmax; k <= kmax; k++) {
    double sc = mid + k * pitch;
    double a[2 * 16], b[2 * 16], q[2 * 16];
    const double vn[2] = {-v[0], -v[1]};
    int n = clip_half(in, nw, v, sc + d->phi / 2, a);
    n = clip_half(a, n, vn, -(sc - d->phi / 2), b);
    if (n < 3)
      continue;
    /* drop vertices closer than merge to the last kept one (short edges where a strip passes
     * near a corner): the hull of a subset stays convex and inside the wing */
    int m = 0;
    for (int i = 0; i < n; i++) {
      if (m > 0 && hypot(b[2 * i] - q[2 * m - 2], b[2 * i + 1] - q[2 * m - 1]) < merge)
        continue;
      q[2 * m] = b[2 * i];
      q[2 * m + 1] = b[2 * i + 1];
      m++;
    }
    while (m > 2 && hypot(q[0] - q[2 * m - 2], q[1] - q[2 * m - 1]) < merge)
      m--;
    if (m < 3)
      continue;
    double area = poly_area(q, m);
    if (area < min_area)
      continue; /* a sliver at a corner of the wing */
    double per = 0;
    for (int i = 0; i < m; i++)
      per += hypot(q[2 * ((i + 1) % m)] - q[2 * i], q[2 * ((i + 1) % m) + 1] - q[2 * i + 1]);
    Plan P;
    memset(&P, 0, sizeof P);
    Cell *c = plan_cell(&P, SW_RIB);
    if (!c)
      return -1;
    for (int i = 0; i < m; i++) {
      int id = plan_point(&P, q[2 * i], q[2 * i + 1]);
      if (id < 0) {
        plan_free(&P);
        return -1;
      }
      cell_add(c, id, SW_RIB);
    }
    int rc = extrude(&P, z0, z1, ribs);
    plan_free(&P);
    if (rc)
      return -1;
    *area_sum += area;
    *perim_sum += per;
    (*count)++;
  }
  return 0;
}

int geo_build_sweep(const GeoSweepDims *d, GeoTool *tool, RemeshSurf *ribsurf, char *msg,
                    size_t len) {
  memset(tool, 0, sizeof *tool);
  memset(ribsurf, 0, sizeof *ribsurf);
  const double B = d->span, al = d->wing_angle_deg * PI / 180, c = d->chord, T = d->thickness,
               n = d->neck_length;
  const double Lx = 0.5 * B / tan(al), k = tan(al);
  if (!(n < Lx - 0.02 * B)) {
    snprintf(msg, len, "neck_length = %g m must be shorter than the wings' reach behind the "
             "nose, span / 2 / tan(wing_angle) = %g m, by 2 %% of the span", n, Lx);
    return REMESH_ERR_RANGE;
  }
  if (d->ribbed && !(d->h < T)) {
    snprintf(msg, len, "h = %g m: a rib must be lower than the sweep is thick (thickness = %g "
             "m)", d->h, T);
    return REMESH_ERR_RANGE;
  }
  Plan P;
  memset(&P, 0, sizeof P);
  Out o, ro;
  memset(&o, 0, sizeof o);
  memset(&ro, 0, sizeof ro);
  /* nose A, concave rear vertex D on the centre line; right wing tip Bt (leading) and Ct
   * (trailing) at y = -B/2; the neck is the triangle D, N_L, N_R behind D */
  int A = plan_point(&P, 0, 0), D = plan_point(&P, -c, 0);
  int BR = plan_point(&P, -Lx, -B / 2), CR = plan_point(&P, -Lx - c, -B / 2);
  int BL = plan_point(&P, -Lx, B / 2), CL = plan_point(&P, -Lx - c, B / 2);
  int NR = plan_point(&P, -c - n, -n * k), NL = plan_point(&P, -c - n, n * k);
  Cell *cl;
  if (NL < 0 || !(cl = plan_cell(&P, SW_WING)))
    goto oom;
  /* right wing, CCW: A, D, N_R, C_R, B_R (leading edge B_R -> A) */
  cell_add(cl, A, SW_WING);
  cell_add(cl, D, SW_WING);
  cell_add(cl, NR, SW_WING);
  cell_add(cl, CR, SW_WING);
  cell_add(cl, BR, SW_EDGE);
  if (!(cl = plan_cell(&P, SW_WING)))
    goto oom;
  /* left wing, CCW: A, B_L, C_L, N_L, D (leading edge A -> B_L) */
  cell_add(cl, A, SW_EDGE);
  cell_add(cl, BL, SW_WING);
  cell_add(cl, CL, SW_WING);
  cell_add(cl, NL, SW_WING);
  cell_add(cl, D, SW_WING);
  if (!(cl = plan_cell(&P, SW_SHANK)))
    goto oom;
  cell_add(cl, D, SW_SHANK);
  cell_add(cl, NL, SW_SHANK);
  cell_add(cl, NR, SW_SHANK);
  if (extrude(&P, 0, T, &o))
    goto oom;
  double rib_area = 0, rib_perim = 0;
  int nribs = 0;
  if (d->ribbed) {
    /* the wing parallelograms (CCW) the ribs are clipped to */
    const double right[8] = {0, 0, -c, 0, -Lx - c, -B / 2, -Lx, -B / 2};
    const double left[8] = {0, 0, -Lx, B / 2, -Lx - c, B / 2, -c, 0};
    /* embedded by h/2 so that the union cuts the rib walls transversally (no coplanar faces) */
    const double z0 = T - d->h / 2, z1 = T + d->h;
    if (wing_ribs(right, 4, 1, d, z0, z1, &ro, &rib_area, &rib_perim, &nribs) ||
        wing_ribs(left, 4, -1, d, z0, z1, &ro, &rib_area, &rib_perim, &nribs))
      goto oom;
    if (nribs == 0) {
      snprintf(msg, len, "no rib fits on the wings (phi = %g m, margin = %g m): the ribs "
               "would be slivers", d->phi, d->margin);
      plan_free(&P);
      out_free(&o);
      return REMESH_ERR_RANGE;
    }
  }
  plan_free(&P);
  out_to_tool(&o, tool);
  ribsurf->nv = ro.nv;
  ribsurf->nt = ro.nt;
  ribsurf->xyz = ro.xyz;
  ribsurf->tris = ro.tris;
  ribsurf->region = ro.reg;
  memset(&ro, 0, sizeof ro);
  static const char *const names[] = {"wing", "edge", "shank", "rib"};
  set_names(tool, names, d->ribbed ? 4 : 3);
  tool->nribs = nribs;
  tool->feature_gap = d->ribbed ? fmin(T, fmin(d->h, fmin(d->lam, d->margin))) : T;
  const double a_neck = n * n * k, edge_len = hypot(Lx, B / 2);
  const double trail = hypot(Lx - n, B / 2 - n * k);
  tool->volume = T * (c * B + a_neck) + d->h * rib_area;
  tool->carbide_volume = 0;
  tool->carbide_x = INFINITY;
  tool->area[SW_EDGE] = 2 * T * edge_len;
  tool->area[SW_SHANK] = 2 * a_neck + T * 2 * n * k;
  tool->area[SW_WING] = 2 * c * B + 2 * c * T + 2 * T * trail - rib_area;
  tool->area[SW_RIB] = rib_area + d->h * rib_perim;
  return REMESH_OK;
oom:
  plan_free(&P);
  out_free(&o);
  out_free(&ro);
  snprintf(msg, len, "out of memory building the sweep");
  return REMESH_ERR_MEMORY;
}
