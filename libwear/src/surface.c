/* Rigid triangle surfaces (tools, walls): reference geometry plus a rigid motion
 * x(t) = origin + R(omega t)(X - origin) + velocity t. */
#include <math.h>
#include <stdint.h>

#include "surface_private.h"

/* Below this |cross| / longest-edge^2 a triangle has no usable normal (round-off level). */
#define WEAR_SURFACE_DEGENERATE 1e-14

void wear_surface_free(WearSurface *s) {
  if (!s)
    return;
  free(s->xyz);
  free(s->tris);
  free(s->tri_region);
  memset(s, 0, sizeof *s);
}

static void sub3(const double *a, const double *b, double *out) {
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}

static void cross3(const double *a, const double *b, double *out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot3(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

int wear_surface_init(WearSurface *s, const char *name, int64_t nnodes, const double *xyz,
                      int64_t ntris, const int64_t *tris, const int32_t *region,
                      WearCtx *ctx) {
  WEAR_CHECK(ctx, s, WEAR_ERR_ARGUMENT, "surface: NULL storage");
  memset(s, 0, sizeof *s);
  WEAR_CHECK(ctx, name && name[0], WEAR_ERR_ARGUMENT, "surface: name must not be empty");
  WEAR_CHECK(ctx, strlen(name) < WEAR_NAME_MAX, WEAR_ERR_ARGUMENT,
             "surface '%.40s...': name longer than %d characters", name, WEAR_NAME_MAX - 1);
  WEAR_CHECK(ctx, nnodes >= 0 && ntris >= 0, WEAR_ERR_ARGUMENT,
             "surface '%s': nnodes = %lld, ntris = %lld: must be >= 0", name,
             (long long)nnodes, (long long)ntris);
  WEAR_CHECK(ctx, (nnodes == 0 || xyz) && (ntris == 0 || tris), WEAR_ERR_ARGUMENT,
             "surface '%s': NULL node or triangle array", name);
  WEAR_CHECK(ctx, (uint64_t)nnodes <= SIZE_MAX / (3 * sizeof(double)) &&
                      (uint64_t)ntris <= SIZE_MAX / (3 * sizeof(int64_t)),
             WEAR_ERR_MEMORY, "surface '%s': too many nodes or triangles", name);

  /* Validate before allocating, so a refusal needs no cleanup. */
  for (int64_t i = 0; i < 3 * nnodes; i++)
    WEAR_CHECK(ctx, isfinite(xyz[i]), WEAR_ERR_RANGE,
               "surface '%s': node %lld coordinate %d = %g m: must be finite", name,
               (long long)(i / 3), (int)(i % 3), xyz[i]);
  for (int64_t t = 0; t < ntris; t++) {
    const int64_t *tri = tris + 3 * t;
    for (int k = 0; k < 3; k++)
      WEAR_CHECK(ctx, tri[k] >= 0 && tri[k] < nnodes, WEAR_ERR_MESH,
                 "surface '%s': triangle %lld node %d = %lld: out of range [0, %lld)", name,
                 (long long)t, k, (long long)tri[k], (long long)nnodes);
    const double *a = xyz + 3 * tri[0], *b = xyz + 3 * tri[1], *c = xyz + 3 * tri[2];
    double ab[3], ac[3], bc[3], n[3];
    sub3(b, a, ab);
    sub3(c, a, ac);
    sub3(c, b, bc);
    cross3(ab, ac, n);
    double l2 = fmax(dot3(ab, ab), fmax(dot3(ac, ac), dot3(bc, bc)));
    double twice_area = sqrt(dot3(n, n));
    WEAR_CHECK(ctx, twice_area > WEAR_SURFACE_DEGENERATE * l2, WEAR_ERR_MESH,
               "surface '%s': triangle %lld (nodes %lld %lld %lld) is degenerate: area %g m^2",
               name, (long long)t, (long long)tri[0], (long long)tri[1], (long long)tri[2],
               0.5 * twice_area);
  }

  s->xyz = wear_calloc((size_t)nnodes * 3, sizeof(double));
  s->tris = wear_calloc((size_t)ntris * 3, sizeof(int64_t));
  s->tri_region = wear_calloc((size_t)ntris, sizeof(int32_t));
  if (!s->xyz || !s->tris || !s->tri_region) {
    wear_surface_free(s);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "surface '%s': cannot allocate %lld nodes, %lld "
                      "triangles", name, (long long)nnodes, (long long)ntris);
  }
  if (nnodes)
    memcpy(s->xyz, xyz, (size_t)nnodes * 3 * sizeof(double));
  if (ntris) {
    memcpy(s->tris, tris, (size_t)ntris * 3 * sizeof(int64_t));
    if (region)
      memcpy(s->tri_region, region, (size_t)ntris * sizeof(int32_t));
  }
  wear_strlcpy(s->name, name, sizeof s->name);
  s->nnodes = nnodes;
  s->ntris = ntris;
  s->generation = wear_next_generation();
  s->ctx = ctx;
  return WEAR_OK;
}

/* The mesh's region names as "a, b, c" for error messages. */
static void region_list(const WearMesh *mesh, char *out, size_t n) {
  size_t len = 0;
  out[0] = '\0';
  for (int r = 0; r < mesh->nregions && len + 1 < n; r++) {
    int w = snprintf(out + len, n - len, "%s%s", r ? ", " : "", mesh->region_names[r]);
    if (w < 0)
      break;
    len += (size_t)w;
  }
  if (mesh->nregions == 0)
    wear_strlcpy(out, "none", n);
}

/* Mark the regions named in csv; WEAR_ERR_KEY for a name the mesh lacks. */
static int select_regions(const char *name, const WearMesh *mesh, const char *csv,
                          unsigned char *selected, WearCtx *ctx) {
  const char *p = csv;
  int any = 0;
  while (*p) {
    while (*p == ' ' || *p == '\t' || *p == ',')
      p++;
    if (!*p)
      break;
    const char *start = p;
    while (*p && *p != ',')
      p++;
    const char *end = p;
    while (end > start && (end[-1] == ' ' || end[-1] == '\t'))
      end--;
    char token[WEAR_NAME_MAX];
    size_t len = (size_t)(end - start);
    int found = -1;
    if (len < sizeof token) {
      memcpy(token, start, len);
      token[len] = '\0';
      for (int r = 0; r < mesh->nregions; r++)
        if (strcmp(mesh->region_names[r], token) == 0) {
          found = r;
          break;
        }
    } else {
      wear_strlcpy(token, start, sizeof token);
    }
    if (found < 0) {
      char list[1024];
      region_list(mesh, list, sizeof list);
      int best = -1, best_d = 3; /* suggest only close names */
      for (int r = 0; r < mesh->nregions; r++) {
        int d = wear_edit_distance(token, mesh->region_names[r]);
        if (d < best_d) {
          best_d = d;
          best = r;
        }
      }
      if (best >= 0)
        return WEAR_ERROR(ctx, WEAR_ERR_KEY,
                          "surface '%s': no region '%s' in the mesh (did you mean '%s'? "
                          "regions: %s)", name, token, mesh->region_names[best], list);
      return WEAR_ERROR(ctx, WEAR_ERR_KEY,
                        "surface '%s': no region '%s' in the mesh (regions: %s)", name, token,
                        list);
    }
    selected[found] = 1;
    any = 1;
  }
  WEAR_CHECK(ctx, any, WEAR_ERR_ARGUMENT,
             "surface '%s': region list '%s' names no region (NULL selects all)", name, csv);
  return WEAR_OK;
}

int wear_surface_from_mesh_regions(WearSurface *s, const char *name, const WearMesh *mesh,
                                   const char *regions_csv, WearCtx *ctx) {
  WEAR_CHECK(ctx, s && mesh, WEAR_ERR_ARGUMENT, "surface: NULL storage or mesh");
  memset(s, 0, sizeof *s);
  WEAR_CHECK(ctx, name && name[0], WEAR_ERR_ARGUMENT, "surface: name must not be empty");

  unsigned char *selected = wear_calloc((size_t)(mesh->nregions > 0 ? mesh->nregions : 1), 1);
  int64_t *map = wear_calloc((size_t)(mesh->nnodes > 0 ? mesh->nnodes : 1), sizeof(int64_t));
  int64_t *tris = wear_calloc((size_t)(mesh->ntris > 0 ? mesh->ntris : 1) * 3, sizeof *tris);
  int32_t *region = wear_calloc((size_t)(mesh->ntris > 0 ? mesh->ntris : 1), sizeof *region);
  double *xyz = NULL;
  int rc = WEAR_OK;
  if (!selected || !map || !tris || !region) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "surface '%s': out of memory", name);
    goto done;
  }
  if (regions_csv) {
    rc = select_regions(name, mesh, regions_csv, selected, ctx);
    if (rc != WEAR_OK)
      goto done;
  }

  for (int64_t i = 0; i < mesh->nnodes; i++)
    map[i] = -1;
  int64_t nt = 0, nn = 0;
  for (int64_t t = 0; t < mesh->ntris; t++) {
    int32_t r = mesh->tri_region ? mesh->tri_region[t] : -1;
    if (regions_csv && !(r >= 0 && r < mesh->nregions && selected[r]))
      continue;
    for (int k = 0; k < 3; k++) {
      int64_t v = mesh->tris[3 * t + k];
      if (v < 0 || v >= mesh->nnodes) {
        rc = WEAR_ERROR(ctx, WEAR_ERR_MESH,
                        "surface '%s': mesh boundary triangle %lld node %d = %lld: out of "
                        "range [0, %lld)", name, (long long)t, k, (long long)v,
                        (long long)mesh->nnodes);
        goto done;
      }
      if (map[v] < 0)
        map[v] = nn++;
      tris[3 * nt + k] = map[v];
    }
    region[nt] = r;
    nt++;
  }
  if (nt == 0) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_MESH, "surface '%s': the mesh has no boundary triangles in "
                    "regions '%s'", name, regions_csv ? regions_csv : "(all)");
    goto done;
  }
  xyz = wear_calloc((size_t)nn * 3, sizeof *xyz);
  if (!xyz) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "surface '%s': out of memory", name);
    goto done;
  }
  for (int64_t i = 0; i < mesh->nnodes; i++)
    if (map[i] >= 0)
      memcpy(xyz + 3 * map[i], mesh->xyz + 3 * i, 3 * sizeof(double));
  rc = wear_surface_init(s, name, nn, xyz, nt, tris, region, ctx);

done:
  free(selected);
  free(map);
  free(tris);
  free(region);
  free(xyz);
  return rc;
}

int64_t wear_surface_node_count(const WearSurface *s) { return s ? s->nnodes : 0; }
int64_t wear_surface_tri_count(const WearSurface *s) { return s ? s->ntris : 0; }
const char *wear_surface_name(const WearSurface *s) { return s ? s->name : NULL; }
double *wear_surface_nodes(WearSurface *s) { return s ? s->xyz : NULL; }
int64_t *wear_surface_tris(WearSurface *s) { return s ? s->tris : NULL; }
int32_t *wear_surface_tri_regions(WearSurface *s) { return s ? s->tri_region : NULL; }
uint64_t wear_surface_generation(const WearSurface *s) { return s ? s->generation : 0; }

/* WearSurface carries no context, so these errors record no message (status only). */
int wear_surface_set_motion(WearSurface *s, const double velocity[3], const double omega[3],
                            const double origin[3]) {
  WEAR_CHECK(s ? s->ctx : NULL, s, WEAR_ERR_ARGUMENT, "surface: NULL");
  static const double zero[3] = {0, 0, 0};
  const double *v[3] = {velocity ? velocity : zero, omega ? omega : zero,
                        origin ? origin : zero};
  static const char *what[3] = {"velocity", "omega", "origin"};
  static const char *unit[3] = {"m/s", "rad/s", "m"};
  /* All checked first: a refused call keeps the previous motion. */
  for (int a = 0; a < 3; a++)
    for (int c = 0; c < 3; c++)
      WEAR_CHECK(s->ctx, isfinite(v[a][c]), WEAR_ERR_RANGE,
                 "surface '%s': %s[%d] = %g %s: must be finite", s->name, what[a], c,
                 v[a][c], unit[a]);
  memcpy(s->velocity, v[0], sizeof s->velocity);
  memcpy(s->omega, v[1], sizeof s->omega);
  memcpy(s->origin, v[2], sizeof s->origin);
  return WEAR_OK;
}

int wear_surface_get_motion(const WearSurface *s, double velocity[3], double omega[3],
                            double origin[3]) {
  WEAR_CHECK(s ? s->ctx : NULL, s, WEAR_ERR_ARGUMENT, "surface: NULL");
  if (velocity)
    memcpy(velocity, s->velocity, sizeof s->velocity);
  if (omega)
    memcpy(omega, s->omega, sizeof s->omega);
  if (origin)
    memcpy(origin, s->origin, sizeof s->origin);
  return WEAR_OK;
}

int wear_surface_positions(const WearSurface *s, double t, double *out) {
  WEAR_CHECK(s ? s->ctx : NULL, s && (out || s->nnodes == 0), WEAR_ERR_ARGUMENT, "surface: NULL argument");
  WEAR_CHECK(s->ctx, isfinite(t), WEAR_ERR_RANGE, "surface '%s': t = %g s: must be finite",
             s->name, t);
  double shift[3] = {s->velocity[0] * t, s->velocity[1] * t, s->velocity[2] * t};
  double w = sqrt(dot3(s->omega, s->omega));
  if (w == 0.0) {
    /* Pure translation: X + v t exactly, without a round trip through the origin. */
    for (int64_t i = 0; i < s->nnodes; i++)
      for (int c = 0; c < 3; c++)
        out[3 * i + c] = s->xyz[3 * i + c] + shift[c];
    return WEAR_OK;
  }
  /* Rodrigues: R r = r cos a + (k x r) sin a + k (k . r)(1 - cos a), k = omega / |omega|. */
  double k[3] = {s->omega[0] / w, s->omega[1] / w, s->omega[2] / w};
  double angle = w * t, ca = cos(angle), sa = sin(angle);
  for (int64_t i = 0; i < s->nnodes; i++) {
    double r[3], kr[3];
    sub3(s->xyz + 3 * i, s->origin, r); /* read fully before writing: out may alias xyz */
    cross3(k, r, kr);
    double kd = dot3(k, r) * (1.0 - ca);
    for (int c = 0; c < 3; c++)
      out[3 * i + c] = s->origin[c] + r[c] * ca + kr[c] * sa + k[c] * kd + shift[c];
  }
  return WEAR_OK;
}

int wear_surface_area(const WearSurface *s, double *area) {
  WEAR_CHECK(s ? s->ctx : NULL, s && area, WEAR_ERR_ARGUMENT, "surface: NULL argument");
  double sum = 0.0;
  for (int64_t t = 0; t < s->ntris; t++) {
    const int64_t *tri = s->tris + 3 * t;
    double ab[3], ac[3], n[3];
    sub3(s->xyz + 3 * tri[1], s->xyz + 3 * tri[0], ab);
    sub3(s->xyz + 3 * tri[2], s->xyz + 3 * tri[0], ac);
    cross3(ab, ac, n);
    sum += 0.5 * sqrt(dot3(n, n));
  }
  *area = sum;
  return WEAR_OK;
}
