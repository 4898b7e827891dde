/* Element geometry: signed volumes, shape measures, validity checks, volume and area.  A
 * 10-node tet is measured by its 4 corners: its edges are straight. */
#include <math.h>

#include "internal.h"
#include "mesh_private.h"

double wear_tet_signed_volume(const double *a, const double *b, const double *c,
                              const double *d) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; k++) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
}

static void cross(const double *u, const double *v, double *out) {
  out[0] = u[1] * v[2] - u[2] * v[1];
  out[1] = u[2] * v[0] - u[0] * v[2];
  out[2] = u[0] * v[1] - u[1] * v[0];
}

static double dot(const double *u, const double *v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

/* Faces of a tet, face k opposite corner k: in this order the right-hand normals all point out
 * of a positive tet (all into an inverted one, which gives the same angles).  The dihedral angle
 * at the edge shared by faces k and l is pi minus the angle between their normals. */
static const int face_nodes[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

typedef struct TetShape {
  double volume;
  double longest;                 /* longest edge */
  double dihedral_min, dihedral_max; /* radians */
  double aspect;                  /* longest / (2 sqrt(6) inradius) */
  int degenerate;                 /* |volume| <= 1e-12 longest^3 */
} TetShape;

static void tet_shape(const WearMesh *mesh, const int64_t *tet, TetShape *s) {
  const double *p[4];
  for (int k = 0; k < 4; k++)
    p[k] = mesh->xyz + 3 * tet[k];
  s->volume = wear_tet_signed_volume(p[0], p[1], p[2], p[3]);
  double l2 = 0;
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) {
      double e[3] = {p[j][0] - p[i][0], p[j][1] - p[i][1], p[j][2] - p[i][2]};
      if (dot(e, e) > l2)
        l2 = dot(e, e);
    }
  s->longest = sqrt(l2);
  s->degenerate = fabs(s->volume) <= 1e-12 * l2 * s->longest;
  double n[4][3], area2 = 0;
  for (int f = 0; f < 4; f++) {
    const double *q0 = p[face_nodes[f][0]], *q1 = p[face_nodes[f][1]], *q2 = p[face_nodes[f][2]];
    double u[3] = {q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]};
    double v[3] = {q2[0] - q0[0], q2[1] - q0[1], q2[2] - q0[2]};
    cross(u, v, n[f]);
    area2 += sqrt(dot(n[f], n[f]));
  }
  /* inradius = 3 |V| / (sum of face areas); the areas are area2 / 2. */
  s->aspect = s->degenerate ? 0 : s->longest * area2 / (12 * sqrt(6.0) * fabs(s->volume));
  s->dihedral_min = INFINITY;
  s->dihedral_max = -INFINITY;
  for (int k = 0; k < 4; k++)
    for (int l = k + 1; l < 4; l++) {
      double c[3];
      cross(n[k], n[l], c);
      /* atan2 keeps full precision near 0 and pi, where acos of the cosine does not. */
      double angle = M_PI - atan2(sqrt(dot(c, c)), dot(n[k], n[l]));
      if (angle < s->dihedral_min)
        s->dihedral_min = angle;
      if (angle > s->dihedral_max)
        s->dihedral_max = angle;
    }
}

/* Degenerate tets count as degenerate only (not also as inverted) and are left out of the angle
 * and aspect statistics, where their values would be meaningless or infinite. */
int wear_mesh_quality(const WearMesh *mesh, WearMeshQuality *q) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(mesh->ctx, q, WEAR_ERR_ARGUMENT, "q is NULL");
  WEAR_CALL(wear_mesh_check_indices(mesh));
  memset(q, 0, sizeof *q);
  q->ntets = mesh->ntets;
  int64_t nshaped = 0;
  double dmin = INFINITY, dmax = -INFINITY, asum = 0;
  for (int64_t t = 0; t < mesh->ntets; t++) {
    TetShape s;
    tet_shape(mesh, mesh->tets + t * mesh->npt, &s);
    if (t == 0 || s.volume < q->min_volume)
      q->min_volume = s.volume;
    if (t == 0 || s.volume > q->max_volume)
      q->max_volume = s.volume;
    if (s.degenerate) {
      q->ndegenerate++;
      continue;
    }
    if (s.volume < 0)
      q->ninverted++;
    nshaped++;
    asum += s.aspect;
    if (s.aspect > q->max_aspect_ratio)
      q->max_aspect_ratio = s.aspect;
    if (s.dihedral_min < dmin)
      dmin = s.dihedral_min;
    if (s.dihedral_max > dmax)
      dmax = s.dihedral_max;
  }
  if (nshaped > 0) {
    q->min_dihedral_deg = dmin * 180 / M_PI;
    q->max_dihedral_deg = dmax * 180 / M_PI;
    q->mean_aspect_ratio = asum / (double)nshaped;
  }
  return WEAR_OK;
}

int wear_mesh_check(const WearMesh *mesh) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  WEAR_CALL(wear_mesh_check_indices(mesh));
  for (int64_t i = 0; i < 3 * mesh->nnodes; i++)
    WEAR_CHECK(ctx, isfinite(mesh->xyz[i]), WEAR_ERR_MESH, "node %lld %c = %g m: not finite",
               (long long)(i / 3), "xyz"[i % 3], mesh->xyz[i]);
  for (int64_t t = 0; t < mesh->ntets; t++) {
    const int64_t *tet = mesh->tets + t * mesh->npt;
    TetShape s;
    tet_shape(mesh, tet, &s);
    if (s.degenerate)
      return WEAR_ERROR(ctx, WEAR_ERR_MESH,
                        "tet %lld is degenerate: volume = %.6g m^3, at most 1e-12 * (longest "
                        "edge %.6g m)^3 (nodes %lld %lld %lld %lld)",
                        (long long)t, s.volume, s.longest, (long long)tet[0],
                        (long long)tet[1], (long long)tet[2], (long long)tet[3]);
    if (s.volume < 0)
      return WEAR_ERROR(ctx, WEAR_ERR_MESH,
                        "tet %lld is inverted: volume = %.6g m^3 < 0 (nodes %lld %lld %lld "
                        "%lld; swap two to fix)",
                        (long long)t, s.volume, (long long)tet[0], (long long)tet[1],
                        (long long)tet[2], (long long)tet[3]);
  }
  return WEAR_OK;
}

int wear_mesh_volume(const WearMesh *mesh, double *volume) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(mesh->ctx, volume, WEAR_ERR_ARGUMENT, "volume is NULL");
  WEAR_CALL(wear_mesh_check_indices(mesh));
  double sum = 0;
  for (int64_t t = 0; t < mesh->ntets; t++) {
    const int64_t *tet = mesh->tets + t * mesh->npt;
    const double *x = mesh->xyz;
    sum += wear_tet_signed_volume(x + 3 * tet[0], x + 3 * tet[1], x + 3 * tet[2], x + 3 * tet[3]);
  }
  *volume = sum;
  return WEAR_OK;
}

int wear_mesh_area(const WearMesh *mesh, int32_t region, double *area) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  WEAR_CHECK(ctx, area, WEAR_ERR_ARGUMENT, "area is NULL");
  WEAR_CHECK(ctx, region < mesh->nregions, WEAR_ERR_KEY,
             "region id %d: unknown, the mesh has %d regions (ids 0 to %d; < 0 for all)",
             (int)region, mesh->nregions, mesh->nregions - 1);
  WEAR_CALL(wear_mesh_check_indices(mesh));
  double sum = 0;
  for (int64_t t = 0; t < mesh->ntris; t++) {
    if (region >= 0 && mesh->tri_region[t] != region)
      continue;
    const double *a = mesh->xyz + 3 * mesh->tris[3 * t];
    const double *b = mesh->xyz + 3 * mesh->tris[3 * t + 1];
    const double *c = mesh->xyz + 3 * mesh->tris[3 * t + 2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3];
    cross(u, v, n);
    sum += 0.5 * sqrt(dot(n, n));
  }
  *area = sum;
  return WEAR_OK;
}
