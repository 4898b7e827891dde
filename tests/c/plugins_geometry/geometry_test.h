/* Helpers of the geometry plugin's tests: a context whose log is captured, a scene with one
 * 'geometry' effect, the effect's series row, region areas.  Everything through the public
 * API. */
#ifndef WEAR_GEOMETRY_TEST_H
#define WEAR_GEOMETRY_TEST_H
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "../test_ctx.h"
#include "wear/wear.h"

#define PI 3.14159265358979323846

static inline WearCtx *test_ctx(void) { return test_ctx_logging("GEOMETRY_TEST_VERBOSE", INT_MAX); }

/* A scene with one effect 'geo' of plugin geometry; *eff receives it. */
static inline WearScene *test_scene(WearCtx *ctx, const char *shape, WearEffect **eff) {
  WearScene *s = NULL;
  if (wear_scene_create(ctx, &s) != WEAR_OK)
    return NULL;
  WearEffect *e = NULL;
  wear_scene_add_effect(s, "geo", "geometry", &e);
  wear_effect_set_string(e, "shape", shape);
  if (eff)
    *eff = e;
  return s;
}

/* Column col of the last row of the series 'geometry' (NAN when absent). */
static inline double test_series(WearScene *s, const char *col) {
  int64_t nrows = 0;
  int ncols = 0;
  const char *columns = NULL;
  const double *data = NULL;
  if (wear_scene_series(s, "geometry", &nrows, &ncols, &data, &columns) != WEAR_OK || nrows < 1)
    return NAN;
  /* columns: "name[unit],name[unit],..." */
  const char *p = columns;
  for (int c = 0; c < ncols && p; c++) {
    size_t n = strlen(col);
    if (strncmp(p, col, n) == 0 && p[n] == '[')
      return data[(nrows - 1) * ncols + c];
    p = strchr(p, ',');
    if (p)
      p++;
  }
  return NAN;
}

static inline double test_region_area(const WearMesh *m, const char *name) {
  int32_t id;
  double a = -1;
  if (wear_mesh_region_id(m, name, &id) == WEAR_OK)
    wear_mesh_area(m, id, &a);
  return a;
}

/* Area of the triangles of region id `region` of a scene surface, and its enclosed volume. */
static inline double test_surface_area(WearSurface *sf, int32_t region) {
  const double *x = wear_surface_nodes(sf);
  const int64_t *t = wear_surface_tris(sf);
  const int32_t *r = wear_surface_tri_regions(sf);
  double a = 0;
  for (int64_t i = 0; i < wear_surface_tri_count(sf); i++) {
    if (r[i] != region)
      continue;
    const double *p = x + 3 * t[3 * i], *q = x + 3 * t[3 * i + 1], *w = x + 3 * t[3 * i + 2];
    double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, v[3] = {w[0] - p[0], w[1] - p[1], w[2] - p[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    a += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  return a;
}

static inline double test_surface_volume(WearSurface *sf) {
  const double *x = wear_surface_nodes(sf);
  const int64_t *t = wear_surface_tris(sf);
  double v = 0;
  for (int64_t i = 0; i < wear_surface_tri_count(sf); i++) {
    const double *a = x + 3 * t[3 * i], *b = x + 3 * t[3 * i + 1], *c = x + 3 * t[3 * i + 2];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}
#endif
