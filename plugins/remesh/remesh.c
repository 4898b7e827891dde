/* remesh: once per outer step, check the scene mesh's boundary (closed, no self-intersection,
 * no degenerate triangle), remesh it isotropically with sharp edges and region boundaries kept,
 * re-tetrahedralise it (CGAL Mesh_3, sequential, seeded) and transfer every mesh field to the
 * new mesh.  See docs/remesh.md.  CGAL lives in cgal_surface.cpp and cgal_volume.cpp behind
 * extern "C"; this file and transfer.c are plain C. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "remesh.h"
#include "surface_transfer.h"
#include "wear/plugin.h"

static const WearParamSpec params[] = {
  {"target_edge", WEAR_PARAM_REAL, "m", 0, NULL, 0, 1e3, 0, 0, NULL,
   "target edge length of the surface remesh and of the tets; 0: the mean boundary edge length "
   "of the current mesh"},
  {"feature_angle", WEAR_PARAM_REAL, "deg", 30, NULL, 0, 180, 1, 0, NULL,
   "an edge whose two faces' normals differ by more than this is sharp and kept"},
  {"corner_angle", WEAR_PARAM_REAL, "deg", 5, NULL, 0, 180, 0, 0, NULL,
   "a sharp edge or region boundary that turns by more than this at a node keeps that node "
   "exactly in the tet mesh (else Mesh_3 resamples the curve and its chords cut the corner)"},
  {"iterations", WEAR_PARAM_INT, "1", 3, NULL, 0, 100, 0, 0, NULL,
   "isotropic remeshing iterations (0: the surface is not remeshed before Mesh_3)"},
  {"protect", WEAR_PARAM_BOOL, "", 1, NULL, 0, 1, 0, 0, NULL,
   "split sharp edges and region boundaries to the target and keep them fixed (else they may "
   "be collapsed along themselves)"},
  {"tetrahedralise", WEAR_PARAM_BOOL, "", 1, NULL, 0, 1, 0, 0, NULL,
   "re-tetrahedralise and replace the scene mesh (else only check and remesh the surface and "
   "publish it as the scene surface named by 'surface')"},
  {"surface", WEAR_PARAM_STRING, "", 0, "remeshed", 0, 0, 0, 0, NULL,
   "name of the surface published when tetrahedralise = false"},
  {"facet_size", WEAR_PARAM_REAL, "m", 0, NULL, 0, 1e3, 0, 0, NULL,
   "Mesh_3 upper bound on boundary facet circumradius; 0: target_edge"},
  {"facet_distance", WEAR_PARAM_REAL, "m", 0, NULL, 0, 1e3, 0, 0, NULL,
   "Mesh_3 bound on the distance of facet centres to the surface; 0: target_edge / 20 (the "
   "region areas of a curved surface are kept to 0.1 % from about target / 20: see "
   "docs/remesh.md)"},
  {"facet_angle", WEAR_PARAM_REAL, "deg", 25, NULL, 0, 30, 0, 0, NULL,
   "Mesh_3 lower bound on boundary facet angles (at most 30 to terminate)"},
  {"cell_size", WEAR_PARAM_REAL, "m", 0, NULL, 0, 1e3, 0, 0, NULL,
   "Mesh_3 upper bound on tet circumradius; 0: target_edge"},
  {"radius_edge", WEAR_PARAM_REAL, "1", 3, NULL, 2, 100, 0, 0, NULL,
   "Mesh_3 upper bound on tet circumradius / shortest edge (>= 2 to terminate)"},
  {"perturb", WEAR_PARAM_BOOL, "", 1, NULL, 0, 1, 0, 0, NULL, "Mesh_3 sliver perturbation"},
  {"exude", WEAR_PARAM_BOOL, "", 1, NULL, 0, 1, 0, 0, NULL, "Mesh_3 sliver exudation"},
  {"seed", WEAR_PARAM_INT, "1", 0, NULL, 0, 4294967295.0, 0, 0, NULL,
   "seed of the mesher's random generator (same input and seed: same mesh)"},
  {"snap", WEAR_PARAM_REAL, "m", 0, NULL, 0, 1e3, 0, 0, NULL,
   "new nodes up to this far outside the old mesh are snapped onto it for the field transfer; "
   "0: target_edge / 2"},
  {"conserve_volume", WEAR_PARAM_BOOL, "", 1, NULL, 0, 1, 0, 0, NULL,
   "move the free surface nodes of each region along their normals by one offset so that the "
   "region encloses the volume it did before the remesh (chords across a curved surface's "
   "facet ridges lose volume); feature curves do not move"},
  {"extensive_fields", WEAR_PARAM_STRING, "", 0,
   "contact_force_slip, slip_distance, normal_impulse, contact_count", 0, 0, 0, 0, NULL,
   "per-triangle fields of a carried surface that are sums over the triangle (their per-region "
   "totals are conserved by the transfer); other surface fields take the nearest old "
   "triangle's value.  Names set here must be per-triangle surface fields of the scene (the "
   "default's missing DEM sums are skipped)"},
  {"series", WEAR_PARAM_STRING, "", 0, "remesh", 0, 0, 0, 0, NULL,
   "time series receiving one row per remesh (sizes, quality, volume, feature length)"},
};

_Static_assert((int)REMESH_OK == (int)WEAR_OK &&
                   (int)REMESH_ERR_ARGUMENT == (int)WEAR_ERR_ARGUMENT &&
                   (int)REMESH_ERR_RANGE == (int)WEAR_ERR_RANGE &&
                   (int)REMESH_ERR_MEMORY == (int)WEAR_ERR_MEMORY &&
                   (int)REMESH_ERR_MESH == (int)WEAR_ERR_MESH,
               "remesh.h status codes must match wear.h");

#define MSG 512

typedef struct FieldCopy {
  char name[WEAR_NAME_MAX];
  int loc, ncomp;
  int64_t n;
  double *data;
} FieldCopy;

/* The scene mesh's boundary as a compact surface (only the nodes it uses). */
static int boundary_surface(WearEffect *e, WearMesh *mesh, RemeshSurf *s) {
  memset(s, 0, sizeof *s);
  int64_t nn = wear_mesh_node_count(mesh), nt = wear_mesh_tri_count(mesh);
  if (nt == 0)
    return wear_effect_error(e, WEAR_ERR_MESH, "the mesh has no boundary triangles");
  const double *xyz = wear_mesh_nodes(mesh);
  const int64_t *tris = wear_mesh_tris(mesh);
  int64_t *map = malloc(sizeof *map * (size_t)nn);
  s->tris = malloc(sizeof *s->tris * 3 * (size_t)nt);
  s->region = malloc(sizeof *s->region * (size_t)nt);
  if (!map || !s->tris || !s->region) {
    free(map);
    remesh_surf_free(s);
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the boundary");
  }
  for (int64_t i = 0; i < nn; i++)
    map[i] = -1;
  int64_t nv = 0;
  for (int64_t k = 0; k < 3 * nt; k++)
    if (map[tris[k]] < 0)
      map[tris[k]] = nv++;
  s->xyz = malloc(sizeof *s->xyz * 3 * (size_t)(nv ? nv : 1));
  if (!s->xyz) {
    free(map);
    remesh_surf_free(s);
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the boundary");
  }
  for (int64_t i = 0; i < nn; i++)
    if (map[i] >= 0)
      memcpy(s->xyz + 3 * map[i], xyz + 3 * i, 3 * sizeof(double));
  for (int64_t k = 0; k < 3 * nt; k++)
    s->tris[k] = map[tris[k]];
  memcpy(s->region, wear_mesh_tri_regions(mesh), sizeof *s->region * (size_t)nt);
  s->nv = nv;
  s->nt = nt;
  free(map);
  return WEAR_OK;
}

static double mean_edge(const RemeshSurf *s) {
  double sum = 0;
  for (int64_t t = 0; t < s->nt; t++)
    for (int k = 0; k < 3; k++) {
      const double *a = s->xyz + 3 * s->tris[3 * t + k];
      const double *b = s->xyz + 3 * s->tris[3 * t + (k + 1) % 3];
      sum += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                  (a[2] - b[2]) * (a[2] - b[2]));
    }
  return sum / (3.0 * (double)s->nt);
}

/* Largest circumradius / shortest edge over the tets (1 / sqrt(8/3) ~ 0.612 regular). */
static double max_radius_edge(const double *xyz, int64_t ntets, int npt, const int64_t *tets) {
  double worst = 0;
  for (int64_t t = 0; t < ntets; t++) {
    const double *p0 = xyz + 3 * tets[npt * t];
    double a[3][3];
    double lmin2 = INFINITY;
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++)
        a[k][d] = xyz[3 * tets[npt * t + k + 1] + d] - p0[d];
    const double *q[4];
    for (int k = 0; k < 4; k++)
      q[k] = xyz + 3 * tets[npt * t + k];
    for (int i = 0; i < 4; i++)
      for (int j = i + 1; j < 4; j++) {
        double l2 = 0;
        for (int d = 0; d < 3; d++)
          l2 += (q[i][d] - q[j][d]) * (q[i][d] - q[j][d]);
        if (l2 < lmin2)
          lmin2 = l2;
      }
    double bc[3] = {a[1][1] * a[2][2] - a[1][2] * a[2][1], a[1][2] * a[2][0] - a[1][0] * a[2][2],
                    a[1][0] * a[2][1] - a[1][1] * a[2][0]};
    double ca[3] = {a[2][1] * a[0][2] - a[2][2] * a[0][1], a[2][2] * a[0][0] - a[2][0] * a[0][2],
                    a[2][0] * a[0][1] - a[2][1] * a[0][0]};
    double ab[3] = {a[0][1] * a[1][2] - a[0][2] * a[1][1], a[0][2] * a[1][0] - a[0][0] * a[1][2],
                    a[0][0] * a[1][1] - a[0][1] * a[1][0]};
    double det = a[0][0] * bc[0] + a[0][1] * bc[1] + a[0][2] * bc[2];
    double n0 = a[0][0] * a[0][0] + a[0][1] * a[0][1] + a[0][2] * a[0][2];
    double n1 = a[1][0] * a[1][0] + a[1][1] * a[1][1] + a[1][2] * a[1][2];
    double n2 = a[2][0] * a[2][0] + a[2][1] * a[2][1] + a[2][2] * a[2][2];
    double c[3];
    for (int d = 0; d < 3; d++)
      c[d] = (n0 * bc[d] + n1 * ca[d] + n2 * ab[d]) / (2 * det);
    double r = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double re = det != 0 && lmin2 > 0 ? r / sqrt(lmin2) : INFINITY;
    if (re > worst)
      worst = re;
  }
  return worst;
}

static void free_copies(FieldCopy *fc, int n) {
  for (int i = 0; i < n; i++)
    free(fc[i].data);
  free(fc);
}

/* Node, element and face fields of the old mesh evaluated on the new one. */
static int transfer_fields(WearEffect *e, WearScene *scene, WearMesh *old, WearMesh *nm,
                           double snap, FieldCopy **out, int *nout, int64_t *nsnapped,
                           double *max_snap) {
  *out = NULL;
  *nout = 0;
  *nsnapped = 0;
  *max_snap = 0;
  int nf = wear_scene_field_count(scene);
  FieldCopy *fc = calloc((size_t)(nf ? nf : 1), sizeof *fc);
  if (!fc)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the field transfer");
  int nc = 0;
  for (int i = 0; i < nf; i++) {
    WearField *f = wear_scene_field_at(scene, i);
    int loc = wear_field_location(f);
    if (loc == WEAR_LOC_NODE || loc == WEAR_LOC_ELEMENT || loc == WEAR_LOC_FACE) {
      snprintf(fc[nc].name, sizeof fc[nc].name, "%s", wear_field_name(f));
      fc[nc].loc = loc;
      fc[nc].ncomp = wear_field_ncomp(f);
      nc++;
    }
  }
  if (nc == 0) {
    *out = fc;
    return WEAR_OK;
  }
  const int npt_old = wear_mesh_nodes_per_tet(old), npt_new = wear_mesh_nodes_per_tet(nm);
  RemeshLocator *L = NULL;
  int rc = remesh_locator_create(wear_mesh_node_count(old), wear_mesh_nodes(old),
                                 wear_mesh_tet_count(old), npt_old, wear_mesh_tets(old), &L);
  if (rc) {
    free(fc);
    return wear_effect_error(e, rc, "could not build the AABB tree over the old tets");
  }
  const int64_t nn = wear_mesh_node_count(nm), nt = wear_mesh_tet_count(nm),
                nb = wear_mesh_tri_count(nm);
  const double *x = wear_mesh_nodes(nm);
  const int64_t *tets = wear_mesh_tets(nm), *tris = wear_mesh_tris(nm);
  /* locate every new node and tet centroid once */
  int64_t *node_tet = malloc(sizeof *node_tet * (size_t)(nn + nt));
  double *node_bary = malloc(sizeof *node_bary * 4 * (size_t)(nn + nt));
  if (!node_tet || !node_bary) {
    rc = wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the field transfer");
    goto done;
  }
  for (int64_t i = 0; i < nn + nt; i++) {
    double p[3], d;
    if (i < nn) {
      memcpy(p, x + 3 * i, sizeof p);
    } else {
      const int64_t *c = tets + npt_new * (i - nn);
      for (int k = 0; k < 3; k++)
        p[k] = 0.25 * (x[3 * c[0] + k] + x[3 * c[1] + k] + x[3 * c[2] + k] + x[3 * c[3] + k]);
    }
    if (remesh_locate(L, p, snap, &node_tet[i], node_bary + 4 * i, &d)) {
      rc = wear_effect_error(e, WEAR_ERR_MESH,
                             "new %s %lld at (%g, %g, %g) m lies more than snap = %g m outside "
                             "the old mesh: the field transfer cannot reach it",
                             i < nn ? "node" : "tet centroid", (long long)(i < nn ? i : i - nn),
                             p[0], p[1], p[2], snap);
      goto done;
    }
    if (d > 0) {
      (*nsnapped)++;
      if (d > *max_snap)
        *max_snap = d;
    }
  }
  const int64_t *otris = wear_mesh_tris(old);
  const int32_t *oreg = wear_mesh_tri_regions(old), *nreg = wear_mesh_tri_regions(nm);
  const double *ox = wear_mesh_nodes(old);
  const int64_t onb = wear_mesh_tri_count(old);
  int64_t *face_src = NULL;
  for (int i = 0; i < nc; i++) {
    WearField *f;
    wear_scene_field(scene, fc[i].name, &f);
    const double *src = wear_field_data(f);
    const int m = fc[i].ncomp;
    fc[i].n = fc[i].loc == WEAR_LOC_NODE ? nn : fc[i].loc == WEAR_LOC_ELEMENT ? nt : nb;
    fc[i].data = malloc(sizeof(double) * (size_t)m * (size_t)(fc[i].n ? fc[i].n : 1));
    if (!fc[i].data) {
      rc = wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for field '%s'", fc[i].name);
      goto done;
    }
    if (fc[i].loc == WEAR_LOC_NODE) {
      for (int64_t j = 0; j < nn; j++)
        remesh_interpolate(L, node_tet[j], node_bary + 4 * j, src, m, fc[i].data + m * j);
    } else if (fc[i].loc == WEAR_LOC_ELEMENT) {
      /* piecewise constant: the old tet holding the new tet's centroid */
      for (int64_t j = 0; j < nt; j++)
        memcpy(fc[i].data + m * j, src + m * node_tet[nn + j], sizeof(double) * (size_t)m);
    } else {
      /* face values: the nearest old face of the same region (by centroid) */
      if (!face_src) {
        face_src = malloc(sizeof *face_src * (size_t)(nb ? nb : 1));
        if (!face_src) {
          rc = wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the face transfer");
          goto done;
        }
        for (int64_t j = 0; j < nb; j++) {
          double c[3] = {0, 0, 0};
          for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++)
              c[d] += x[3 * tris[3 * j + k] + d] / 3;
          double best = INFINITY;
          face_src[j] = 0;
          for (int pass = 0; pass < 2 && best == INFINITY; pass++)
            for (int64_t o = 0; o < onb; o++) {
              if (pass == 0 && oreg[o] != nreg[j])
                continue;
              double d2 = 0;
              for (int d = 0; d < 3; d++) {
                double oc = (ox[3 * otris[3 * o] + d] + ox[3 * otris[3 * o + 1] + d] +
                             ox[3 * otris[3 * o + 2] + d]) / 3;
                d2 += (oc - c[d]) * (oc - c[d]);
              }
              if (d2 < best) {
                best = d2;
                face_src[j] = o;
              }
            }
        }
      }
      for (int64_t j = 0; j < nb; j++)
        memcpy(fc[i].data + m * j, src + m * face_src[j], sizeof(double) * (size_t)m);
    }
  }
  free(face_src);
  rc = WEAR_OK;
done:
  free(node_tet);
  free(node_bary);
  remesh_locator_destroy(&L);
  if (rc) {
    free_copies(fc, nc);
    return rc;
  }
  *out = fc;
  *nout = nc;
  return WEAR_OK;
}

/* The volume-conserving offset (conserve.c) on the new surface s (its triangles index xyz, nn
 * nodes), refused when it would move nodes by more than half the target edge: then the remesh
 * changed the shape itself, not by chords. */
static int conserve_volume(WearEffect *e, const RemeshSurf *old, int64_t nn, double *xyz,
                           const RemeshSurf *s, double target, double feature_angle,
                           RemeshConserveReport *cr) {
  if (remesh_conserve_volume(old, nn, xyz, s->nt, s->tris, s->region, feature_angle, cr))
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the volume correction");
  if (fabs(cr->max_offset) > 0.5 * target)
    return wear_effect_error(e, WEAR_ERR_MESH,
                             "restoring the volume of region %d needs an offset of %.3g m, more "
                             "than half the target edge (%.3g m): the remesh changed the shape "
                             "(lower target_edge)",
                             cr->worst_region, cr->max_offset, target);
  if (cr->uncorrected != 0 && fabs(cr->uncorrected) > 1e-9 * fabs(cr->volume_old))
    wear_effect_log(e, WEAR_LOG_WARNING,
                    "a region with no free node (all on feature curves) changed its volume by "
                    "%.3g m^3: not corrected",
                    cr->uncorrected);
  return WEAR_OK;
}

/* extensive_fields, when the user set it, must name per-triangle fields of a scene surface
 * (the sums the transfer conserves): a typo would otherwise carry a DEM sum as an intensive
 * value and lose its total silently.  The default list names the DEM's sums, which a scene
 * without the DEM does not have: missing ones are then skipped.  Checked at each step, before
 * anything changes (the fields may come from effects set up after this one). */
static int check_extensive_fields(WearEffect *e, WearScene *scene) {
  if (!wear_effect_is_set(e, "extensive_fields"))
    return WEAR_OK;
  const char *csv = wear_effect_string(e, "extensive_fields");
  char allowed[384] = "";
  size_t used = 0;
  for (int i = 0; i < wear_scene_field_count(scene); i++) {
    WearField *f = wear_scene_field_at(scene, i);
    if (wear_field_location(f) != WEAR_LOC_SURFACE || used >= sizeof allowed)
      continue;
    int w = snprintf(allowed + used, sizeof allowed - used, "%s%s", used ? ", " : "",
                     wear_field_name(f));
    used += w > 0 ? (size_t)w : 0;
  }
  const char *p = csv, *tok;
  size_t n;
  while (remesh_list_next(&p, &tok, &n)) {
    char name[WEAR_NAME_MAX];
    if (n >= sizeof name)
      return wear_effect_error(e, WEAR_ERR_KEY,
                               "extensive_fields: '%.*s' is longer than a field name (at most "
                               "%d characters): allowed are the per-triangle surface fields "
                               "of the scene (%s)", (int)n, tok, WEAR_NAME_MAX - 1,
                               allowed[0] ? allowed : "none");
    memcpy(name, tok, n);
    name[n] = 0;
    WearField *f = NULL;
    if (wear_scene_field(scene, name, &f) != WEAR_OK || !f)
      return wear_effect_error(e, WEAR_ERR_KEY,
                               "extensive_fields = '%s': '%s' is not a field of the scene; "
                               "allowed are the per-triangle surface fields (%s)", csv, name,
                               allowed[0] ? allowed : "the scene has none");
    if (wear_field_location(f) != WEAR_LOC_SURFACE)
      return wear_effect_error(e, WEAR_ERR_KEY,
                               "extensive_fields = '%s': '%s' is a field on the mesh's %s, "
                               "not on a surface's triangles; allowed are the per-triangle "
                               "surface fields (%s)", csv, name,
                               wear_field_location(f) == WEAR_LOC_NODE      ? "nodes"
                               : wear_field_location(f) == WEAR_LOC_ELEMENT ? "tets"
                               : wear_field_location(f) == WEAR_LOC_FACE    ? "boundary faces"
                                                                            : "particles",
                               allowed[0] ? allowed : "the scene has none");
  }
  return WEAR_OK;
}

static int remesh_step(WearEffect *e, void *state, WearScene *scene, double *advance) {
  (void)state;
  *advance = 1;
  char msg[MSG];
  WearMesh *old = wear_scene_mesh(scene);
  if (!old || wear_mesh_tet_count(old) == 0)
    return wear_effect_error(e, WEAR_ERR_STATE, "the scene has no tetrahedral mesh to remesh");
  int rc0 = check_extensive_fields(e, scene);
  if (rc0)
    return rc0;
  RemeshSurf surf, rs, bnd;
  memset(&rs, 0, sizeof rs);
  memset(&bnd, 0, sizeof bnd);
  int rc = boundary_surface(e, old, &surf);
  if (rc)
    return rc;
  double *nxyz = NULL;
  int64_t *ntets = NULL;
  WearMesh *nm = NULL;
  FieldCopy *fc = NULL;
  int nfc = 0;
  RemeshSurfSnap *snaps = NULL;
  int nsnaps = 0;

  RemeshCheck chk;
  rc = cgal_check_surface(&surf, &chk, msg, sizeof msg);
  if (rc) {
    rc = wear_effect_error(e, rc, "%s", msg);
    goto out;
  }
  if (chk.nself > 0 || chk.ndegenerate > 0) {
    if (chk.nself > 0)
      rc = wear_effect_error(e, WEAR_ERR_MESH,
                             "the surface intersects itself (%lld pairs of triangles; first: "
                             "boundary triangles %lld and %lld near (%.6g, %.6g, %.6g) m): "
                             "shrink the wear step",
                             (long long)chk.nself, (long long)chk.tri[0], (long long)chk.tri[1],
                             chk.where[0], chk.where[1], chk.where[2]);
    else
      rc = wear_effect_error(e, WEAR_ERR_MESH,
                             "the surface has %lld degenerate triangles (first: boundary "
                             "triangle %lld near (%.6g, %.6g, %.6g) m): shrink the wear step",
                             (long long)chk.ndegenerate, (long long)chk.tri[0], chk.where[0],
                             chk.where[1], chk.where[2]);
    goto out;
  }
  double target = wear_effect_real(e, "target_edge");
  if (target == 0)
    target = mean_edge(&surf);
  RemeshSurfOptions so = {target, wear_effect_real(e, "feature_angle"),
                          (int)wear_effect_int(e, "iterations"), wear_effect_bool(e, "protect")};
  RemeshSurfReport rep = {0, 0, 0, 0, 0};
  const RemeshSurf *tosurf = &surf;
  if (so.iterations > 0) {
    rc = cgal_remesh_surface(&surf, &so, &rs, &rep, msg, sizeof msg);
    if (rc) {
      rc = wear_effect_error(e, rc, "surface remeshing: %s", msg);
      goto out;
    }
    tosurf = &rs;
    if (rep.ndegenerate_out > 0) {
      /* Mesh_3 would trip over a zero-area triangle: give it the checked input instead (it
       * resamples the surface itself) */
      wear_effect_log(e, WEAR_LOG_WARNING,
                      "isotropic remeshing left %lld degenerate triangles; tetrahedralising "
                      "the surface as it was",
                      (long long)rep.ndegenerate_out);
      tosurf = &surf;
    } else {
      /* a triangle folded over its neighbour is no degenerate triangle but is as bad for
       * Mesh_3 (its 180 degree edge is a feature curve crossing another one: the edge
       * protection fails; remesh_count_flipped): the checked input instead, likewise */
      int64_t nflipped = 0;
      double at[3];
      if ((rc = remesh_count_flipped(&surf, &rs, &nflipped, at, msg, sizeof msg))) {
        rc = wear_effect_error(e, rc, "surface remeshing: %s", msg);
        goto out;
      }
      if (nflipped > 0) {
        wear_effect_log(e, WEAR_LOG_WARNING,
                        "isotropic remeshing folded %lld triangles over their neighbours (first "
                        "near (%.6g, %.6g, %.6g) m); tetrahedralising the surface as it was",
                        (long long)nflipped, at[0], at[1], at[2]);
        tosurf = &surf;
      }
    }
  }
  const int conserve = wear_effect_bool(e, "conserve_volume");
  RemeshConserveReport cr;
  memset(&cr, 0, sizeof cr);
  if (!wear_effect_bool(e, "tetrahedralise")) {
    if (conserve && tosurf == &rs &&
        (rc = conserve_volume(e, &surf, rs.nv, rs.xyz, &rs, target, so.feature_angle, &cr)))
      goto out;
    const char *name = wear_effect_string(e, "surface");
    {
      /* an existing surface of that name is replaced, its fields carried over */
      WearSurface *ws = NULL;
      for (int i = 0; i < wear_scene_surface_count(scene); i++)
        if (!strcmp(wear_surface_name(wear_scene_surface_at(scene, i)), name))
          ws = wear_scene_surface_at(scene, i);
      if (ws) {
        if ((rc = remesh_snap_surfaces(scene, NULL, name, wear_effect_string(e, "extensive_fields"),
                                       &snaps, &nsnaps)))
          goto out;
        if ((rc = wear_scene_replace_surface(scene, name, tosurf->nv, tosurf->xyz, tosurf->nt,
                                             tosurf->tris, tosurf->region, NULL)))
          goto out;
        if (nsnaps == 1 && (rc = remesh_transfer_surface_fields(scene, &snaps[0], msg, sizeof msg)))
          rc = wear_effect_error(e, rc, "surface '%s': %s", name, msg);
        goto out;
      }
    }
    WearSurface *ws;
    rc = wear_scene_add_surface(scene, name, tosurf->nv, tosurf->xyz, tosurf->nt, tosurf->tris,
                                tosurf->region, &ws);
    goto out;
  }
  RemeshVolOptions vo;
  vo.edge_size = target;
  vo.facet_size = wear_effect_real(e, "facet_size") > 0 ? wear_effect_real(e, "facet_size")
                                                        : target;
  vo.facet_distance = wear_effect_real(e, "facet_distance") > 0
                          ? wear_effect_real(e, "facet_distance")
                          : target / 20;
  vo.facet_angle = wear_effect_real(e, "facet_angle");
  vo.cell_size = wear_effect_real(e, "cell_size") > 0 ? wear_effect_real(e, "cell_size") : target;
  vo.radius_edge = wear_effect_real(e, "radius_edge");
  vo.feature_angle = so.feature_angle;
  vo.corner_angle = wear_effect_real(e, "corner_angle");
  vo.perturb = wear_effect_bool(e, "perturb");
  vo.exude = wear_effect_bool(e, "exude");
  vo.seed = (uint32_t)wear_effect_int(e, "seed");
  int64_t nn = 0, nt = 0;
  RemeshVolReport vr = {0, 0, 0};
  rc = cgal_tetrahedralise_report(tosurf, &vo, NULL, &nn, &nxyz, &nt, &ntets, &bnd, &vr, msg,
                                  sizeof msg);
  if (rc == WEAR_ERR_MESH && vo.corner_angle < 180) {
    /* Mesh_3 5.5's edge protection can fail when many corners lie close together (a finely
     * faceted rim with every node kept); resample the curves between true corners instead */
    wear_effect_log(e, WEAR_LOG_WARNING,
                    "Mesh_3 failed keeping every node where a feature curve turns by more than "
                    "corner_angle = %g deg (%s); retrying with corners only where curves meet",
                    vo.corner_angle, msg);
    vo.corner_angle = 180;
    rc = cgal_tetrahedralise_report(tosurf, &vo, NULL, &nn, &nxyz, &nt, &ntets, &bnd, &vr, msg,
                                    sizeof msg);
  }
  if (rc) {
    rc = wear_effect_error(e, rc, "tetrahedralisation: %s", msg);
    goto out;
  }
  if (conserve && (rc = conserve_volume(e, &surf, nn, nxyz, &bnd, target, so.feature_angle, &cr)))
    goto out;
  /* the new mesh: same region names in the same order, so region ids keep their meaning */
  WearCtx *ctx = wear_effect_ctx(e);
  if ((rc = wear_mesh_create(ctx, &nm)))
    goto out;
  for (int r = 0; r < wear_mesh_region_count(old); r++) {
    int32_t id;
    if ((rc = wear_mesh_add_region(nm, wear_mesh_region_name(old, r), &id)))
      goto out;
  }
  if ((rc = wear_mesh_set_nodes(nm, nn, nxyz)) || (rc = wear_mesh_set_tets(nm, nt, 4, ntets)) ||
      (rc = wear_mesh_set_boundary(nm, bnd.nt, bnd.tris, bnd.region)))
    goto out;
  if (wear_mesh_nodes_per_tet(old) == 10 && (rc = wear_mesh_make_quadratic(nm)))
    goto out;
  double snap = wear_effect_real(e, "snap") > 0 ? wear_effect_real(e, "snap") : target / 2;
  int64_t nsnapped;
  double max_snap;
  if ((rc = transfer_fields(e, scene, old, nm, snap, &fc, &nfc, &nsnapped, &max_snap)))
    goto out;
  double vol_old = 0, vol_new = 0;
  wear_mesh_volume(old, &vol_old);
  wear_mesh_volume(nm, &vol_new);
  WearMeshQuality q;
  if ((rc = wear_mesh_quality(nm, &q)))
    goto out;
  double re = max_radius_edge(wear_mesh_nodes(nm), wear_mesh_tet_count(nm),
                              wear_mesh_nodes_per_tet(nm), wear_mesh_tets(nm));
  if (q.ninverted > 0 || q.ndegenerate > 0) {
    rc = wear_effect_error(e, WEAR_ERR_MESH,
                           "the new mesh has %lld inverted and %lld degenerate tets (volume "
                           "offset %.3g m): lower target_edge to the thinnest wall or shortest "
                           "feature; the scene mesh is unchanged",
                           (long long)q.ninverted, (long long)q.ndegenerate, cr.max_offset);
    goto out;
  }
  /* the scene surfaces that are the old mesh's boundary follow it */
  if ((rc = remesh_snap_surfaces(scene, old, NULL, wear_effect_string(e, "extensive_fields"),
                                 &snaps, &nsnaps))) {
    rc = wear_effect_error(e, rc, "out of memory copying the scene surfaces");
    goto out;
  }
  /* replace the mesh (the core resizes the fields to zero), then copy the values in */
  if ((rc = wear_scene_set_mesh(scene, &nm)))
    goto out;
  old = NULL; /* destroyed by set_mesh */
  for (int i = 0; i < nfc; i++) {
    WearField *f;
    if ((rc = wear_scene_field(scene, fc[i].name, &f)))
      goto out;
    if (wear_field_count(f) != fc[i].n) {
      rc = wear_effect_error(e, WEAR_ERR_STATE,
                             "field '%s' has %lld entries on the new mesh, the transfer made "
                             "%lld",
                             fc[i].name, (long long)wear_field_count(f), (long long)fc[i].n);
      goto out;
    }
    memcpy(wear_field_data(f), fc[i].data, sizeof(double) * (size_t)fc[i].n * fc[i].ncomp);
  }
  for (int i = 0; i < nsnaps; i++) {
    if ((rc = wear_scene_replace_surface_from_mesh(scene, snaps[i].name, snaps[i].regions, NULL)))
      goto out;
    if ((rc = remesh_transfer_surface_fields(scene, &snaps[i], msg, sizeof msg))) {
      rc = wear_effect_error(e, rc, "surface '%s': %s", snaps[i].name, msg);
      goto out;
    }
  }
  double row[18] = {(double)wear_scene_step_count(scene), (double)nn, (double)nt, target,
                    q.min_dihedral_deg, re, q.max_aspect_ratio, vol_old, vol_new,
                    rep.feature_length_in, rep.feature_length_out, (double)nsnapped, max_snap,
                    conserve ? cr.volume_start : vol_new, cr.max_offset, (double)nsnaps,
                    (double)vr.nsnapped, (double)vr.nundone};
  rc = wear_scene_series_append(scene, wear_effect_string(e, "series"),
                                "step[1],nodes[1],tets[1],target_edge[m],min_dihedral[deg],"
                                "max_radius_edge[1],max_aspect[1],volume_before[m^3],"
                                "volume_after[m^3],feature_length_before[m],"
                                "feature_length_after[m],snapped_nodes[1],max_snap[m],"
                                "volume_meshed[m^3],volume_offset[m],surfaces_carried[1],"
                                "surface_snapped[1],surface_snaps_undone[1]",
                                18, row);
  if (vr.nsnapped > 0 || vr.nundone > 0)
    wear_effect_log(e, vr.nundone > 0 ? WEAR_LOG_INFO : WEAR_LOG_DEBUG,
                    "Mesh_3 boundary nodes off the surface by < 1e-5 of the facet size: %lld "
                    "snapped onto it (max %.3g m), %lld left where Mesh_3 put them (a tet at "
                    "the node would have turned over)",
                    (long long)vr.nsnapped, vr.max_snap, (long long)vr.nundone);
  wear_effect_log(e, WEAR_LOG_INFO,
                  "remeshed: %lld nodes, %lld tets, min dihedral %.1f deg, max radius-edge "
                  "%.2f, volume %.6g -> %.6g m^3 (meshed %.6g, offset %.3g m), %lld nodes "
                  "snapped (max %.3g m), %d surfaces carried",
                  (long long)nn, (long long)nt, q.min_dihedral_deg, re, vol_old, vol_new,
                  conserve ? cr.volume_start : vol_new, cr.max_offset, (long long)nsnapped,
                  max_snap, nsnaps);
out:
  remesh_surf_free(&surf);
  remesh_surf_free(&rs);
  remesh_surf_free(&bnd);
  free(nxyz);
  free(ntets);
  wear_mesh_destroy(&nm);
  if (fc)
    free_copies(fc, nfc);
  remesh_snaps_free(snaps, nsnaps);
  return rc;
}

static const WearPluginDescriptor descriptor = {
  .abi_version = WEAR_PLUGIN_ABI,
  .name = "remesh",
  .version = "0.1.0",
  .license = "GPL-3.0-or-later",
  .summary = "check, remesh and re-tetrahedralise the tool mesh (CGAL), transferring its fields",
  .clock = WEAR_CLOCK_ONCE,
  .params = params,
  .nparams = sizeof params / sizeof params[0],
  .step = remesh_step,
};

const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
