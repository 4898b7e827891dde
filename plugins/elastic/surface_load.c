/* Nodal loads of a per-triangle force field on a WearSurface (the DEM's contact forces on the
 * tool): each surface triangle's force acts at its centroid c; c is projected onto the nearest
 * boundary face of the finite-element mesh (a bucket grid over the faces, so the search is not
 * O(n^2)), and the force is spread over that face's nodes with the face's own shape functions
 * (3-node or 6-node triangle) at the projection.  Shape functions sum to one, so the resultant
 * is kept exactly; the moment is kept exactly by adding the smallest self-equilibrated nodal
 * set that carries the moment of the offset between c and the point the shape functions load
 * (zero when c lies on a flat face, small for a curved P2 face or a surface within the
 * tolerance).  Everything happens in the reference configuration: the surface's reference
 * nodes, and forces rotated back by the surface's rigid rotation at the scene's time. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "elastic.h"

typedef struct Grid {
  double lo[3], h;
  int64_t n[3];
  int64_t *start, *items; /* CSR: faces per cell */
} Grid;

static int64_t cell_index(const Grid *g, const double p[3], int64_t ijk[3]) {
  for (int d = 0; d < 3; d++) {
    double q = floor((p[d] - g->lo[d]) / g->h);
    ijk[d] = q < 0 ? 0 : q >= (double)g->n[d] ? g->n[d] - 1 : (int64_t)q;
  }
  return (ijk[2] * g->n[1] + ijk[1]) * g->n[0] + ijk[0];
}

static void face_box(const ElFaces *fc, int64_t f, double tol, double lo[3], double hi[3]) {
  for (int d = 0; d < 3; d++) {
    lo[d] = INFINITY;
    hi[d] = -INFINITY;
  }
  for (int k = 0; k < fc->nfn; k++) {
    const double *x = fc->xyz + 3 * fc->face[6 * f + k];
    for (int d = 0; d < 3; d++) {
      lo[d] = fmin(lo[d], x[d] - tol);
      hi[d] = fmax(hi[d], x[d] + tol);
    }
  }
}

/* Every face registered in each cell its box, grown by tol, overlaps: a face within tol of a
 * point is then among the faces of the point's cell. */
static int grid_build(const ElFaces *fc, double tol, Grid *g) {
  memset(g, 0, sizeof *g);
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double edge = 0;
  for (int64_t f = 0; f < fc->nfaces; f++) {
    double a[3], b[3];
    face_box(fc, f, 0, a, b);
    for (int d = 0; d < 3; d++) {
      lo[d] = fmin(lo[d], a[d]);
      hi[d] = fmax(hi[d], b[d]);
      edge = fmax(edge, b[d] - a[d]);
    }
  }
  double ext = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
  /* cells about the largest face: a face overlaps at most a few cells, and the cell count
   * stays within a small multiple of the face count */
  g->h = fmax(fmax(edge, tol), 1e-9 * fmax(ext, 1e-300));
  for (;;) {
    double cells = 1;
    for (int d = 0; d < 3; d++)
      cells *= floor((hi[d] - lo[d]) / g->h) + 1;
    if (cells <= 8.0 * (double)fc->nfaces + 64)
      break;
    g->h *= 1.5;
  }
  for (int d = 0; d < 3; d++) {
    g->lo[d] = lo[d];
    g->n[d] = (int64_t)floor((hi[d] - lo[d]) / g->h) + 1;
  }
  int64_t ncell = g->n[0] * g->n[1] * g->n[2];
  g->start = calloc((size_t)ncell + 1, sizeof *g->start);
  if (!g->start)
    return -1;
  for (int pass = 0; pass < 2; pass++) {
    for (int64_t f = 0; f < fc->nfaces; f++) {
      double a[3], b[3];
      int64_t i0[3], i1[3];
      face_box(fc, f, tol, a, b);
      cell_index(g, a, i0);
      cell_index(g, b, i1);
      for (int64_t k = i0[2]; k <= i1[2]; k++)
        for (int64_t j = i0[1]; j <= i1[1]; j++)
          for (int64_t i = i0[0]; i <= i1[0]; i++) {
            int64_t c = (k * g->n[1] + j) * g->n[0] + i;
            if (pass)
              g->items[g->start[c]++] = f;
            else
              g->start[c + 1]++;
          }
    }
    if (!pass) {
      for (int64_t c = 0; c < ncell; c++)
        g->start[c + 1] += g->start[c];
      g->items = malloc((size_t)(g->start[ncell] ? g->start[ncell] : 1) * sizeof *g->items);
      if (!g->items)
        return -1;
    } else { /* the fill advanced start[c] to the next cell's start: shift back */
      for (int64_t c = ncell; c > 0; c--)
        g->start[c] = g->start[c - 1];
      g->start[0] = 0;
    }
  }
  return 0;
}

/* Closest point of the face's corner triangle to p: distance, and barycentrics L (L0 at
 * corner 0). */
static double face_project(const ElFaces *fc, int64_t f, const double p[3], double L[3]) {
  const double *a = fc->xyz + 3 * fc->face[6 * f], *b = fc->xyz + 3 * fc->face[6 * f + 1],
               *c = fc->xyz + 3 * fc->face[6 * f + 2];
  double q[3];
  int feature, ea, eb;
  wear_closest_point_triangle(p, a, b, c, q, &feature, &ea, &eb);
  /* barycentrics of q from the normal equations of q - a = s (b - a) + t (c - a) */
  double u[3], v[3], w[3];
  for (int d = 0; d < 3; d++) {
    u[d] = b[d] - a[d];
    v[d] = c[d] - a[d];
    w[d] = q[d] - a[d];
  }
  double uu = 0, uv = 0, vv = 0, wu = 0, wv = 0, dist = 0;
  for (int d = 0; d < 3; d++) {
    uu += u[d] * u[d];
    uv += u[d] * v[d];
    vv += v[d] * v[d];
    wu += w[d] * u[d];
    wv += w[d] * v[d];
    dist += (p[d] - q[d]) * (p[d] - q[d]);
  }
  double det = uu * vv - uv * uv;
  double s = det > 0 ? (vv * wu - uv * wv) / det : 0, t = det > 0 ? (uu * wv - uv * wu) / det : 0;
  s = fmin(fmax(s, 0), 1);
  t = fmin(fmax(t, 0), 1 - s);
  L[0] = 1 - s - t;
  L[1] = s;
  L[2] = t;
  return sqrt(dist);
}

/* Shape functions of the 3-node or 6-node triangle (corners, midsides 01 12 20). */
static void face_shape(int nfn, const double L[3], double *N) {
  if (nfn == 3) {
    N[0] = L[0];
    N[1] = L[1];
    N[2] = L[2];
    return;
  }
  for (int k = 0; k < 3; k++) {
    N[k] = L[k] * (2 * L[k] - 1);
    N[3 + k] = 4 * L[k] * L[(k + 1) % 3];
  }
}

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Solve the symmetric 3x3 system J x = m (Cramer; J is positive definite for the nodes of a
 * non-degenerate triangle).  Returns -1 when singular. */
static int solve3(const double J[3][3], const double m[3], double x[3]) {
  double c0[3] = {J[1][1] * J[2][2] - J[1][2] * J[2][1], J[1][2] * J[2][0] - J[1][0] * J[2][2],
                  J[1][0] * J[2][1] - J[1][1] * J[2][0]};
  double det = J[0][0] * c0[0] + J[0][1] * c0[1] + J[0][2] * c0[2];
  double scale = fabs(J[0][0]) + fabs(J[1][1]) + fabs(J[2][2]);
  if (!(fabs(det) > 1e-14 * scale * scale * scale))
    return -1;
  for (int i = 0; i < 3; i++) {
    double A[3][3];
    memcpy(A, J, sizeof A);
    for (int r = 0; r < 3; r++)
      A[r][i] = m[r];
    x[i] = (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
            A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
            A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0])) / det;
  }
  return 0;
}

/* Force F at point c onto face f's nodes: shape functions at the projection L, plus the
 * self-equilibrated correction g_k = theta x r_k (r_k from the nodes' mean) whose moment
 * J theta equals (c - x(L)) x F.  fn: 3 per FE node. */
static int spread(const ElFaces *fc, int64_t f, const double c[3], const double L[3],
                  const double F[3], double *fn) {
  const int nfn = fc->nfn;
  double N[6], xL[3] = {0, 0, 0}, mean[3] = {0, 0, 0}, r[6][3];
  face_shape(nfn, L, N);
  for (int k = 0; k < nfn; k++) {
    const double *x = fc->xyz + 3 * fc->face[6 * f + k];
    for (int d = 0; d < 3; d++) {
      xL[d] += N[k] * x[d];
      mean[d] += x[d] / nfn;
    }
  }
  double off[3] = {c[0] - xL[0], c[1] - xL[1], c[2] - xL[2]}, M[3], theta[3] = {0, 0, 0};
  cross(off, F, M);
  if (M[0] != 0 || M[1] != 0 || M[2] != 0) {
    double J[3][3] = {{0}};
    for (int k = 0; k < nfn; k++) {
      const double *x = fc->xyz + 3 * fc->face[6 * f + k];
      double rr = 0;
      for (int d = 0; d < 3; d++) {
        r[k][d] = x[d] - mean[d];
        rr += r[k][d] * r[k][d];
      }
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
          J[i][j] += (i == j ? rr : 0) - r[k][i] * r[k][j];
    }
    if (solve3(J, M, theta))
      return -1;
  }
  for (int k = 0; k < nfn; k++) {
    int64_t v = fc->face[6 * f + k];
    double g[3] = {0, 0, 0};
    if (theta[0] != 0 || theta[1] != 0 || theta[2] != 0)
      cross(theta, r[k], g);
    for (int d = 0; d < 3; d++)
      fn[3 * v + d] += N[k] * F[d] + g[d];
  }
  return 0;
}

/* R(omega t)^T F: the world-frame force in the surface's reference frame (Rodrigues with the
 * opposite angle). */
static void to_reference(const double omega[3], double t, const double F[3], double out[3]) {
  double w = sqrt(omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2]);
  if (w == 0 || t == 0) {
    memcpy(out, F, 3 * sizeof *out);
    return;
  }
  double k[3] = {omega[0] / w, omega[1] / w, omega[2] / w}, kF[3];
  double a = -w * t, ca = cos(a), sa = sin(a), kd = (k[0] * F[0] + k[1] * F[1] + k[2] * F[2]) *
                                                    (1 - ca);
  cross(k, F, kF);
  for (int d = 0; d < 3; d++)
    out[d] = F[d] * ca + kF[d] * sa + k[d] * kd;
}

int el_surface_loads(WearEffect *e, const char *field, WearSurface *surf, const double *F,
                     double time, double tol, const ElFaces *fc, double *fn) {
  const int64_t nst = wear_surface_tri_count(surf);
  const double *X = wear_surface_nodes(surf);
  const int64_t *tri = wear_surface_tris(surf);
  const char *sname = wear_surface_name(surf);
  if (nst == 0)
    return WEAR_OK;
  if (fc->nfaces == 0)
    return wear_effect_error(e, WEAR_ERR_MESH,
                             "force_field = '%s' lives on surface '%s', but the mesh has no "
                             "boundary faces to carry it",
                             field, sname);
  double omega[3], v[3], o[3];
  wear_surface_get_motion(surf, v, omega, o);
  /* a surface made from the mesh coincides with its boundary up to round-off: 1e-12 of the
   * model's size is always allowed, so tol = 0 means "on the boundary" */
  double blo[3] = {INFINITY, INFINITY, INFINITY}, bhi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int64_t f = 0; f < fc->nfaces; f++) {
    double a[3], b[3];
    face_box(fc, f, 0, a, b);
    for (int d = 0; d < 3; d++) {
      blo[d] = fmin(blo[d], a[d]);
      bhi[d] = fmax(bhi[d], b[d]);
    }
  }
  const double user_tol = tol;
  tol = fmax(tol, 1e-12 * fmax(bhi[0] - blo[0], fmax(bhi[1] - blo[1], bhi[2] - blo[2])));
  Grid g;
  if (grid_build(fc, tol, &g)) {
    free(g.start);
    free(g.items);
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the face search grid");
  }
  int rc = WEAR_OK;
  for (int64_t t = 0; t < nst && rc == WEAR_OK; t++) {
    const double *f = F + 3 * t;
    if (!isfinite(f[0]) || !isfinite(f[1]) || !isfinite(f[2])) {
      rc = wear_effect_error(e, WEAR_ERR_RANGE,
                             "force_field '%s': triangle %lld of surface '%s' has force (%g, %g, "
                             "%g) N: must be finite",
                             field, (long long)t, sname, f[0], f[1], f[2]);
      break;
    }
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++)
        c[d] += X[3 * tri[3 * t + k] + d] / 3;
    int64_t ijk[3], cell = cell_index(&g, c, ijk), best = -1;
    double bd = INFINITY, L[3] = {0}, Lb[3] = {0};
    for (int64_t a = g.start[cell]; a < g.start[cell + 1]; a++) {
      double dist = face_project(fc, g.items[a], c, L);
      if (dist < bd || (dist == bd && g.items[a] < best)) {
        bd = dist;
        best = g.items[a];
        memcpy(Lb, L, sizeof Lb);
      }
    }
    if (!(bd <= tol)) { /* the error path: the true nearest face, by brute force */
      for (int64_t ff = 0; ff < fc->nfaces; ff++) {
        double dist = face_project(fc, ff, c, L);
        if (dist < bd) {
          bd = dist;
          best = ff;
        }
      }
      rc = wear_effect_error(e, WEAR_ERR_MESH,
                             "force_field '%s': triangle %lld of surface '%s' (centroid %g, %g, "
                             "%g m in the reference frame) is %g m from the mesh boundary "
                             "(nearest boundary face %lld), more than surface_tolerance = %g m: "
                             "the surface does not lie on the analysed body",
                             field, (long long)t, sname, c[0], c[1], c[2], bd, (long long)best,
                             user_tol);
      break;
    }
    if (f[0] == 0 && f[1] == 0 && f[2] == 0)
      continue;
    double Fr[3];
    to_reference(omega, time, f, Fr);
    if (spread(fc, best, c, Lb, Fr, fn))
      rc = wear_effect_error(e, WEAR_ERR_MESH,
                             "force_field '%s': boundary face %lld, nearest to triangle %lld of "
                             "surface '%s', is degenerate (its nodes are collinear)",
                             field, (long long)best, (long long)t, sname);
  }
  free(g.start);
  free(g.items);
  return rc;
}
