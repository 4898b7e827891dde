/* The scene surfaces that follow a remesh (plain C, public API only).
 *
 * A wear loop's tool surface is usually the boundary of the scene mesh
 * (wear_scene_surface_from_mesh): wear moves both, and after the mesh is replaced the surface
 * must be rebuilt from the new boundary, keeping its name and motion (the core's
 * wear_scene_replace_surface_from_mesh), with its per-triangle fields carried over:
 *   - intensive values (wear_depth, a hardness...): the value of the nearest old triangle of the
 *     same region (by centroid);
 *   - extensive ones (per-triangle sums over contacts: contact_force_slip, normal_impulse...):
 *     the nearest old triangle's density (value / area) times the new area, then scaled per
 *     region so that each region's total is the old one (the sum over the tool is conserved). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "surface_transfer.h"

static void tri_centroid_area(const double *x, const int64_t *t, double c[3], double *area) {
  const double *a = x + 3 * t[0], *b = x + 3 * t[1], *d = x + 3 * t[2];
  double u[3], v[3];
  for (int k = 0; k < 3; k++) {
    c[k] = (a[k] + b[k] + d[k]) / 3;
    u[k] = b[k] - a[k];
    v[k] = d[k] - a[k];
  }
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  *area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

void remesh_snaps_free(RemeshSurfSnap *snaps, int n) {
  for (int i = 0; snaps && i < n; i++) {
    free(snaps[i].xyz);
    free(snaps[i].tris);
    free(snaps[i].region);
    for (int f = 0; f < snaps[i].nfields; f++)
      free(snaps[i].fields[f].data);
    free(snaps[i].fields);
  }
  free(snaps);
}

/* 1 when surf is exactly what wear_scene_surface_from_mesh would build from mesh for the regions
 * its triangles carry (same triangles, numbering and node positions); the region names go to
 * csv. */
static int is_mesh_boundary(WearMesh *mesh, WearSurface *surf, char *csv, size_t ncsv) {
  const int nreg = wear_mesh_region_count(mesh);
  const int64_t snt = wear_surface_tri_count(surf), snn = wear_surface_node_count(surf);
  const int64_t mnt = wear_mesh_tri_count(mesh), mnn = wear_mesh_node_count(mesh);
  const int32_t *sreg = wear_surface_tri_regions(surf), *mreg = wear_mesh_tri_regions(mesh);
  const int64_t *stri = wear_surface_tris(surf), *mtri = wear_mesh_tris(mesh);
  const double *sx = wear_surface_nodes(surf), *mx = wear_mesh_nodes(mesh);
  if (nreg <= 0 || snt <= 0 || !mreg)
    return 0;
  unsigned char *sel = calloc((size_t)nreg, 1);
  int64_t *map = malloc(sizeof *map * (size_t)(mnn > 0 ? mnn : 1));
  int ok = sel && map;
  for (int64_t t = 0; ok && t < snt; t++)
    ok = sreg[t] >= 0 && sreg[t] < nreg && (sel[sreg[t]] = 1);
  for (int64_t i = 0; ok && i < mnn; i++)
    map[i] = -1;
  int64_t nt = 0, nn = 0;
  for (int64_t t = 0; ok && t < mnt; t++) {
    if (!(mreg[t] >= 0 && mreg[t] < nreg && sel[mreg[t]]))
      continue;
    ok = nt < snt && sreg[nt] == mreg[t];
    for (int k = 0; ok && k < 3; k++) {
      int64_t v = mtri[3 * t + k];
      if (map[v] < 0) {
        map[v] = nn++;
        ok = map[v] < snn && !memcmp(mx + 3 * v, sx + 3 * map[v], 3 * sizeof(double));
      }
      ok = ok && stri[3 * nt + k] == map[v];
    }
    nt++;
  }
  ok = ok && nt == snt && nn == snn;
  if (ok) {
    size_t used = 0;
    csv[0] = 0;
    for (int r = 0; r < nreg && used < ncsv; r++)
      if (sel[r]) {
        int w = snprintf(csv + used, ncsv - used, "%s%s", used ? ", " : "",
                         wear_mesh_region_name(mesh, r));
        used += w > 0 ? (size_t)w : 0;
      }
    ok = used < ncsv;
  }
  free(sel);
  free(map);
  return ok;
}

static int in_list(const char *name, const char *csv) {
  const size_t n = strlen(name);
  const char *tok;
  size_t len;
  for (const char *p = csv ? csv : ""; remesh_list_next(&p, &tok, &len);)
    if (len == n && !strncmp(tok, name, n))
      return 1;
  return 0;
}

static int snap_one(WearScene *scene, WearSurface *surf, const char *csv, const char *extensive,
                    RemeshSurfSnap *s) {
  memset(s, 0, sizeof *s);
  snprintf(s->name, sizeof s->name, "%s", wear_surface_name(surf));
  snprintf(s->regions, sizeof s->regions, "%s", csv ? csv : "");
  s->nv = wear_surface_node_count(surf);
  s->nt = wear_surface_tri_count(surf);
  s->xyz = malloc(sizeof(double) * 3 * (size_t)(s->nv ? s->nv : 1));
  s->tris = malloc(sizeof(int64_t) * 3 * (size_t)(s->nt ? s->nt : 1));
  s->region = malloc(sizeof(int32_t) * (size_t)(s->nt ? s->nt : 1));
  int nf = wear_scene_field_count(scene);
  s->fields = calloc((size_t)(nf ? nf : 1), sizeof *s->fields);
  if (!s->xyz || !s->tris || !s->region || !s->fields)
    return WEAR_ERR_MEMORY;
  memcpy(s->xyz, wear_surface_nodes(surf), sizeof(double) * 3 * (size_t)s->nv);
  memcpy(s->tris, wear_surface_tris(surf), sizeof(int64_t) * 3 * (size_t)s->nt);
  memcpy(s->region, wear_surface_tri_regions(surf), sizeof(int32_t) * (size_t)s->nt);
  for (int i = 0; i < nf; i++) {
    WearField *f = wear_scene_field_at(scene, i);
    if (!f || wear_field_location(f) != WEAR_LOC_SURFACE ||
        strcmp(wear_field_surface(f), s->name))
      continue;
    RemeshFieldSnap *fs = &s->fields[s->nfields];
    snprintf(fs->name, sizeof fs->name, "%s", wear_field_name(f));
    fs->ncomp = wear_field_ncomp(f);
    fs->extensive = in_list(fs->name, extensive);
    size_t len = (size_t)fs->ncomp * (size_t)wear_field_count(f);
    fs->data = malloc(sizeof(double) * (len ? len : 1));
    if (!fs->data)
      return WEAR_ERR_MEMORY;
    memcpy(fs->data, wear_field_data(f), sizeof(double) * len);
    s->nfields++;
  }
  return WEAR_OK;
}

int remesh_snap_surfaces(WearScene *scene, WearMesh *old, const char *only, const char *extensive,
                         RemeshSurfSnap **out, int *nout) {
  *out = NULL;
  *nout = 0;
  int ns = wear_scene_surface_count(scene);
  RemeshSurfSnap *snaps = calloc((size_t)(ns ? ns : 1), sizeof *snaps);
  if (!snaps)
    return WEAR_ERR_MEMORY;
  int n = 0;
  for (int i = 0; i < ns; i++) {
    WearSurface *surf = wear_scene_surface_at(scene, i);
    char csv[sizeof snaps->regions];
    int take = only ? !strcmp(wear_surface_name(surf), only)
                    : old && is_mesh_boundary(old, surf, csv, sizeof csv);
    if (!take)
      continue;
    int rc = snap_one(scene, surf, only ? NULL : csv, extensive, &snaps[n]);
    n++;
    if (rc) {
      remesh_snaps_free(snaps, n);
      return rc;
    }
  }
  *out = snaps;
  *nout = n;
  return WEAR_OK;
}

int remesh_transfer_surface_fields(WearScene *scene, const RemeshSurfSnap *s, char *msg,
                                   size_t msglen) {
  WearSurface *surf;
  if (wear_scene_surface(scene, s->name, &surf)) {
    snprintf(msg, msglen, "surface '%s' vanished during the remesh", s->name);
    return WEAR_ERR_STATE;
  }
  const int64_t nt = wear_surface_tri_count(surf);
  const double *x = wear_surface_nodes(surf);
  const int64_t *tris = wear_surface_tris(surf);
  const int32_t *reg = wear_surface_tri_regions(surf);
  int64_t *src = malloc(sizeof *src * (size_t)(nt ? nt : 1));
  double *ca = malloc(sizeof(double) * 4 * (size_t)(s->nt ? s->nt : 1));
  double *area = malloc(sizeof(double) * (size_t)(nt ? nt : 1));
  int nreg = 0;
  for (int64_t t = 0; t < s->nt; t++)
    nreg = s->region[t] + 1 > nreg ? s->region[t] + 1 : nreg;
  for (int64_t t = 0; t < nt; t++)
    nreg = reg[t] + 1 > nreg ? reg[t] + 1 : nreg;
  double *sum = calloc(2 * (size_t)(nreg > 0 ? nreg : 1), sizeof(double));
  int rc = WEAR_OK;
  if (!src || !ca || !area || !sum) {
    snprintf(msg, msglen, "out of memory for the surface field transfer");
    rc = WEAR_ERR_MEMORY;
    goto done;
  }
  for (int64_t o = 0; o < s->nt; o++)
    tri_centroid_area(s->xyz, s->tris + 3 * o, ca + 4 * o, ca + 4 * o + 3);
  /* nearest old triangle of the same region (of any region if the region has none) */
  for (int64_t t = 0; t < nt; t++) {
    double c[3];
    tri_centroid_area(x, tris + 3 * t, c, &area[t]);
    double best = INFINITY;
    src[t] = -1;
    for (int pass = 0; pass < 2 && src[t] < 0; pass++)
      for (int64_t o = 0; o < s->nt; o++) {
        if (pass == 0 && s->region[o] != reg[t])
          continue;
        double d2 = 0;
        for (int k = 0; k < 3; k++)
          d2 += (ca[4 * o + k] - c[k]) * (ca[4 * o + k] - c[k]);
        if (d2 < best) {
          best = d2;
          src[t] = o;
        }
      }
    if (src[t] < 0) {
      snprintf(msg, msglen, "surface '%s' had no triangle to take values from", s->name);
      rc = WEAR_ERR_MESH;
      goto done;
    }
  }
  for (int i = 0; i < s->nfields; i++) {
    const RemeshFieldSnap *fs = &s->fields[i];
    WearField *f;
    if (wear_scene_field(scene, fs->name, &f) || wear_field_count(f) != nt ||
        wear_field_ncomp(f) != fs->ncomp) {
      snprintf(msg, msglen, "field '%s' on surface '%s' does not follow the new surface",
               fs->name, s->name);
      rc = WEAR_ERR_STATE;
      goto done;
    }
    double *d = wear_field_data(f);
    const int m = fs->ncomp;
    for (int64_t t = 0; t < nt; t++)
      for (int k = 0; k < m; k++) {
        double v = fs->data[m * src[t] + k];
        double a_old = ca[4 * src[t] + 3];
        d[m * t + k] = fs->extensive ? (a_old > 0 ? v / a_old * area[t] : 0) : v;
      }
    if (!fs->extensive)
      continue;
    for (int k = 0; k < m; k++) {
      memset(sum, 0, sizeof(double) * 2 * (size_t)nreg);
      for (int64_t o = 0; o < s->nt; o++)
        if (s->region[o] >= 0)
          sum[2 * s->region[o]] += fs->data[m * o + k];
      for (int64_t t = 0; t < nt; t++)
        if (reg[t] >= 0)
          sum[2 * reg[t] + 1] += d[m * t + k];
      for (int64_t t = 0; t < nt; t++)
        if (reg[t] >= 0 && sum[2 * reg[t] + 1] != 0)
          d[m * t + k] *= sum[2 * reg[t]] / sum[2 * reg[t] + 1];
    }
  }
done:
  free(src);
  free(ca);
  free(area);
  free(sum);
  return rc;
}
