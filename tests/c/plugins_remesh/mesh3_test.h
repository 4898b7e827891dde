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

/* The unit cube, 12 outward triangles. */
static double cube_xyz[8 * 3];
static int64_t cube_tris[12 * 3];
static inline RemeshSurf cube(void) {
  static const int64_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                      {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int k = 0; k < 8; k++) {
    cube_xyz[3 * k] = (k & 1) ? 1 : 0;
    cube_xyz[3 * k + 1] = (k & 2) ? 1 : 0;
    cube_xyz[3 * k + 2] = (k & 4) ? 1 : 0;
  }
  for (int f = 0; f < 6; f++) {
    const int64_t *q = quads[f];
    int64_t t[6] = {q[0], q[1], q[2], q[0], q[2], q[3]};
    memcpy(cube_tris + 6 * f, t, sizeof t);
  }
  RemeshSurf s = {8, 12, cube_xyz, cube_tris, NULL};
  return s;
}
#endif
