/* Helpers of the remesh plugin's tests: a context whose log is captured, a scene with a box
 * mesh and one 'remesh' effect, region areas and feature-edge length of a mesh boundary.
 * Everything goes through the public API. */
#ifndef WEAR_REMESH_TEST_H
#define WEAR_REMESH_TEST_H
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../test_ctx.h"
#include "wear/wear.h"

/* The remesh tests' context: its log shown with REMESH_TEST_VERBOSE set. */
static inline WearCtx *test_ctx(void) { return test_ctx_logging("REMESH_TEST_VERBOSE", INT_MAX); }

/* A scene owning mesh (taken) with an effect 'remesh' of the given target edge length. */
static inline WearScene *test_scene(WearCtx *ctx, WearMesh **mesh, double target, WearEffect **eff) {
  WearScene *s = NULL;
  if (wear_scene_create(ctx, &s) != WEAR_OK)
    return NULL;
  wear_scene_set_mesh(s, mesh);
  WearEffect *e = NULL;
  wear_scene_add_effect(s, "remesh", "remesh", &e);
  wear_effect_set_real(e, "target_edge", target);
  if (eff)
    *eff = e;
  return s;
}

static inline WearMesh *test_box(WearCtx *ctx, double lx, double ly, double lz, int nx, int ny, int nz) {
  const double lo[3] = {0, 0, 0}, hi[3] = {lx, ly, lz};
  const int n[3] = {nx, ny, nz};
  WearMesh *m = NULL;
  wear_mesh_box(ctx, lo, hi, n, 1, &m);
  return m;
}

static inline double test_region_area(const WearMesh *m, const char *name) {
  int32_t id;
  double a = -1;
  if (wear_mesh_region_id(m, name, &id) == WEAR_OK)
    wear_mesh_area(m, id, &a);
  return a;
}

typedef struct TestEdge {
  int64_t a, b;
  int32_t region;
} TestEdge;

static inline int test_edge_cmp(const void *x, const void *y) {
  const TestEdge *p = x, *q = y;
  if (p->a != q->a)
    return p->a < q->a ? -1 : 1;
  if (p->b != q->b)
    return p->b < q->b ? -1 : 1;
  return 0;
}

/* Total length of the boundary edges whose two triangles lie in different regions. */
static inline double test_region_edge_length(WearMesh *m) {
  int64_t nt = wear_mesh_tri_count(m);
  const int64_t *t = wear_mesh_tris(m);
  const int32_t *r = wear_mesh_tri_regions(m);
  const double *x = wear_mesh_nodes(m);
  TestEdge *e = malloc(sizeof *e * 3 * (size_t)nt);
  for (int64_t i = 0; i < nt; i++)
    for (int k = 0; k < 3; k++) {
      int64_t a = t[3 * i + k], b = t[3 * i + (k + 1) % 3];
      e[3 * i + k] = (TestEdge){a < b ? a : b, a < b ? b : a, r[i]};
    }
  qsort(e, 3 * (size_t)nt, sizeof *e, test_edge_cmp);
  double len = 0;
  for (int64_t i = 0; i + 1 < 3 * nt; i++)
    if (e[i].a == e[i + 1].a && e[i].b == e[i + 1].b) {
      if (e[i].region != e[i + 1].region) {
        const double *p = x + 3 * e[i].a, *q = x + 3 * e[i].b;
        len += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                    (p[2] - q[2]) * (p[2] - q[2]));
      }
      i++;
    }
  free(e);
  return len;
}

/* A node field filled with f(x, y, z). */
static inline void test_node_field(WearScene *s, const char *name, double (*f)(const double *)) {
  WearField *fld = NULL;
  wear_scene_add_field(s, name, "1", WEAR_LOC_NODE, 1, NULL, &fld);
  WearMesh *m = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(m);
  double *d = wear_field_data(fld);
  for (int64_t i = 0; i < wear_field_count(fld); i++)
    d[i] = f(x + 3 * i);
}

/* Largest |field - f| over the nodes. */
static inline double test_node_error(WearScene *s, const char *name, double (*f)(const double *)) {
  WearField *fld = NULL;
  if (wear_scene_field(s, name, &fld) != WEAR_OK)
    return INFINITY;
  WearMesh *m = wear_scene_mesh(s);
  if (wear_field_count(fld) != wear_mesh_node_count(m))
    return INFINITY;
  const double *x = wear_mesh_nodes(m), *d = wear_field_data(fld);
  double err = 0;
  for (int64_t i = 0; i < wear_field_count(fld); i++)
    err = fmax(err, fabs(d[i] - f(x + 3 * i)));
  return err;
}
#endif
