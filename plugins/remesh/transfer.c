/* Field transfer support: an AABB tree (bounding-volume hierarchy) over the old tetrahedra,
 * point location with barycentric coordinates, and snapping of points that fall just outside
 * the old mesh onto its nearest tet.  Plain C: it needs no CGAL and compiles in a second. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "remesh.h"
#include "wear/plugin.h"

typedef struct Node {
  double lo[3], hi[3];
  int64_t first, count; /* leaf: range in perm; inner: count = 0, children first, first+1 */
  int64_t left, right;
} Node;

struct RemeshLocator {
  const double *xyz;
  const int64_t *tets;
  int npt;
  int64_t ntets;
  int64_t *perm;
  double *box; /* ntets x 6 */
  Node *nodes;
  int64_t nnodes_tree, cap;
};

enum { LEAF = 8 };

static double coord_of(const RemeshLocator *L, int64_t t, int axis) {
  return 0.5 * (L->box[6 * t + axis] + L->box[6 * t + 3 + axis]);
}

/* Median split by nth_element-free partial sorting: a quickselect on the centroid. */
static void select_nth(RemeshLocator *L, int64_t *a, int64_t n, int64_t k, int axis) {
  int64_t lo = 0, hi = n - 1;
  while (lo < hi) {
    double pivot = coord_of(L, a[(lo + hi) / 2], axis);
    int64_t i = lo, j = hi;
    while (i <= j) {
      while (coord_of(L, a[i], axis) < pivot)
        i++;
      while (coord_of(L, a[j], axis) > pivot)
        j--;
      if (i <= j) {
        int64_t t = a[i];
        a[i] = a[j];
        a[j] = t;
        i++;
        j--;
      }
    }
    if (k <= j)
      hi = j;
    else if (k >= i)
      lo = i;
    else
      return;
  }
}

static int64_t build(RemeshLocator *L, int64_t first, int64_t count) {
  int64_t id = L->nnodes_tree++;
  Node *nd = &L->nodes[id];
  for (int d = 0; d < 3; d++) {
    nd->lo[d] = DBL_MAX;
    nd->hi[d] = -DBL_MAX;
  }
  double clo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, chi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
  for (int64_t i = first; i < first + count; i++) {
    int64_t t = L->perm[i];
    for (int d = 0; d < 3; d++) {
      if (L->box[6 * t + d] < nd->lo[d])
        nd->lo[d] = L->box[6 * t + d];
      if (L->box[6 * t + 3 + d] > nd->hi[d])
        nd->hi[d] = L->box[6 * t + 3 + d];
      double c = coord_of(L, t, d);
      if (c < clo[d])
        clo[d] = c;
      if (c > chi[d])
        chi[d] = c;
    }
  }
  nd->first = first;
  nd->count = count;
  nd->left = nd->right = -1;
  if (count <= LEAF)
    return id;
  int axis = 0;
  for (int d = 1; d < 3; d++)
    if (chi[d] - clo[d] > chi[axis] - clo[axis])
      axis = d;
  int64_t half = count / 2;
  select_nth(L, L->perm + first, count, half, axis);
  int64_t l = build(L, first, half);
  int64_t r = build(L, first + half, count - half);
  L->nodes[id].left = l;
  L->nodes[id].right = r;
  L->nodes[id].count = 0;
  return id;
}

int remesh_locator_create(int64_t nnodes, const double *xyz, int64_t ntets, int nodes_per_tet,
                          const int64_t *tets, RemeshLocator **out) {
  (void)nnodes;
  *out = NULL;
  if (ntets <= 0 || (nodes_per_tet != 4 && nodes_per_tet != 10))
    return WEAR_ERR_ARGUMENT;
  RemeshLocator *L = calloc(1, sizeof *L);
  if (!L)
    return WEAR_ERR_MEMORY;
  L->xyz = xyz;
  L->tets = tets;
  L->npt = nodes_per_tet;
  L->ntets = ntets;
  L->perm = malloc(sizeof *L->perm * (size_t)ntets);
  L->box = malloc(sizeof *L->box * 6 * (size_t)ntets);
  L->cap = 2 * ntets + 1;
  L->nodes = malloc(sizeof *L->nodes * (size_t)L->cap);
  if (!L->perm || !L->box || !L->nodes) {
    remesh_locator_destroy(&L);
    return WEAR_ERR_MEMORY;
  }
  for (int64_t t = 0; t < ntets; t++) {
    L->perm[t] = t;
    double *b = L->box + 6 * t;
    for (int d = 0; d < 3; d++) {
      b[d] = DBL_MAX;
      b[3 + d] = -DBL_MAX;
    }
    for (int k = 0; k < 4; k++) {
      const double *p = xyz + 3 * tets[(int64_t)nodes_per_tet * t + k];
      for (int d = 0; d < 3; d++) {
        if (p[d] < b[d])
          b[d] = p[d];
        if (p[d] > b[3 + d])
          b[3 + d] = p[d];
      }
    }
  }
  build(L, 0, ntets);
  *out = L;
  return WEAR_OK;
}

void remesh_locator_destroy(RemeshLocator **loc) {
  if (!loc || !*loc)
    return;
  free((*loc)->perm);
  free((*loc)->box);
  free((*loc)->nodes);
  free(*loc);
  *loc = NULL;
}

static double vol6(const double *a, const double *b, const double *c, const double *d) {
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

static void corners(const RemeshLocator *L, int64_t t, const double *p[4]) {
  for (int k = 0; k < 4; k++)
    p[k] = L->xyz + 3 * L->tets[(int64_t)L->npt * t + k];
}

static void barycentric(const double *c[4], const double x[3], double bary[4]) {
  double v = vol6(c[0], c[1], c[2], c[3]);
  bary[0] = vol6(x, c[1], c[2], c[3]) / v;
  bary[1] = vol6(c[0], x, c[2], c[3]) / v;
  bary[2] = vol6(c[0], c[1], x, c[3]) / v;
  bary[3] = 1.0 - bary[0] - bary[1] - bary[2];
}

/* Closest point to p on triangle abc (Ericson, Real-Time Collision Detection 5.1.5). */
static double box_dist2(const double lo[3], const double hi[3], const double p[3]) {
  double s = 0;
  for (int d = 0; d < 3; d++) {
    double e = p[d] < lo[d] ? lo[d] - p[d] : (p[d] > hi[d] ? p[d] - hi[d] : 0);
    s += e * e;
  }
  return s;
}

/* Inside test with a relative tolerance: a point on a shared face belongs to either tet. */
#define INSIDE_TOL 1e-12

int remesh_locate(const RemeshLocator *L, const double p[3], double snap, int64_t *tet,
                  double bary[4], double *dist) {
  /* 1. containing tet: the one whose smallest coordinate is largest (deterministic) */
  int64_t stack[128];
  int sp = 0;
  stack[sp++] = 0;
  int64_t best = -1;
  double best_min = -DBL_MAX, best_bary[4] = {0, 0, 0, 0};
  while (sp > 0) {
    const Node *nd = &L->nodes[stack[--sp]];
    if (box_dist2(nd->lo, nd->hi, p) > 0)
      continue;
    if (nd->count == 0) {
      stack[sp++] = nd->left;
      stack[sp++] = nd->right;
      continue;
    }
    for (int64_t i = nd->first; i < nd->first + nd->count; i++) {
      int64_t t = L->perm[i];
      const double *c[4];
      corners(L, t, c);
      double b[4];
      barycentric(c, p, b);
      double m = fmin(fmin(b[0], b[1]), fmin(b[2], b[3]));
      if (m > best_min || (m == best_min && t < best)) {
        best_min = m;
        best = t;
        memcpy(best_bary, b, sizeof best_bary);
      }
    }
  }
  if (best >= 0 && best_min >= -INSIDE_TOL) {
    *tet = best;
    memcpy(bary, best_bary, sizeof best_bary);
    *dist = 0;
    return 0;
  }
  /* 2. outside: the nearest point of the nearest tet within snap */
  static const int fn[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  double best_d2 = snap * snap;
  double best_q[3] = {0, 0, 0};
  best = -1;
  sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node *nd = &L->nodes[stack[--sp]];
    if (box_dist2(nd->lo, nd->hi, p) > best_d2)
      continue;
    if (nd->count == 0) {
      stack[sp++] = nd->left;
      stack[sp++] = nd->right;
      continue;
    }
    for (int64_t i = nd->first; i < nd->first + nd->count; i++) {
      int64_t t = L->perm[i];
      const double *b = L->box + 6 * t;
      if (box_dist2(b, b + 3, p) > best_d2)
        continue;
      const double *c[4];
      corners(L, t, c);
      for (int f = 0; f < 4; f++) {
        double q[3];
        int feature, ea, eb;
        wear_closest_point_triangle(p, c[fn[f][0]], c[fn[f][1]], c[fn[f][2]], q, &feature, &ea,
                                    &eb);
        double d2 = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) +
                    (q[2] - p[2]) * (q[2] - p[2]);
        if (d2 < best_d2 || (d2 == best_d2 && best >= 0 && t < best)) {
          best_d2 = d2;
          best = t;
          memcpy(best_q, q, sizeof best_q);
        }
      }
    }
  }
  if (best < 0)
    return 1;
  const double *c[4];
  corners(L, best, c);
  barycentric(c, best_q, bary);
  double s = 0;
  for (int k = 0; k < 4; k++) {
    if (bary[k] < 0)
      bary[k] = 0;
    s += bary[k];
  }
  for (int k = 0; k < 4; k++)
    bary[k] /= s;
  *tet = best;
  *dist = sqrt(best_d2);
  return 0;
}

void remesh_interpolate(const RemeshLocator *L, int64_t tet, const double bary[4],
                        const double *field, int ncomp, double *out) {
  const int64_t *n = L->tets + (int64_t)L->npt * tet;
  double w[10];
  int nw;
  if (L->npt == 4) {
    memcpy(w, bary, 4 * sizeof(double));
    nw = 4;
  } else {
    /* quadratic shape functions; edges 01 12 20 03 13 23 (VTK/Gmsh order) */
    static const int e[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    for (int k = 0; k < 4; k++)
      w[k] = bary[k] * (2 * bary[k] - 1);
    for (int k = 0; k < 6; k++)
      w[4 + k] = 4 * bary[e[k][0]] * bary[e[k][1]];
    nw = 10;
  }
  for (int c = 0; c < ncomp; c++) {
    double s = 0;
    for (int k = 0; k < nw; k++)
      s += w[k] * field[n[k] * ncomp + c];
    out[c] = s;
  }
}
