/* Helpers of the tests that link the Mesh_3 library directly (remesh.h's internal entry points
 * driven with hand-made tets): the surface free the library leaves to its module, and an
 * independent signed tet volume. */
#ifndef WEAR_REMESH_MESH3_TEST_H
#define WEAR_REMESH_MESH3_TEST_H
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "remesh.h"

/* The Mesh_3 library leaves remesh_surf_free to the module it is linked into (the remesh plugin
 * defines it in cgal_surface.cpp, the geometry plugin in geometry.c); so does each test. */
void remesh_surf_free(RemeshSurf *s) {
  free(s->xyz);
  free(s->tris);
  free(s->region);
  memset(s, 0, sizeof *s);
}

/* 6 x the signed volume of tet v (positive: v[3] on the side of (v1-v0) x (v2-v0)). */
static double det6(const double *x, const int64_t *v) {
  const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2], *d = x + 3 * v[3];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double z[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (w[1] * z[2] - w[2] * z[1]) - u[1] * (w[0] * z[2] - w[2] * z[0]) +
         u[2] * (w[0] * z[1] - w[1] * z[0]);
}
#endif
