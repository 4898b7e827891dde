/* The fold check after the isotropic surface remesh (remesh_count_flipped, plugins/remesh/
 * cgal_volume.cpp; internal, remesh.h).  The worn chisel at 4 mm came out of CGAL's isotropic
 * remeshing with one triangle folded over its neighbour on a plane face; the 180 degree edge
 * between them became a feature curve crossing another one, and Mesh_3's edge protection
 * failed.  Driven here with hand-made triangles against the unit cube (12 outward triangles):
 *   unfolded: the cube plus two triangles lying on its top face, both facing +z: 0 flipped;
 *   folded:   the second one's free node moved across the shared edge (the chisel's
 *             configuration): 1 flipped, found at its centroid;
 *   reversed: a cube triangle listed the other way round: flipped, wherever it is;
 *   flat:     a reversed triangle 1e-9 m high on a 0.6 m edge has no normal: not
 *             counted (the remesh counts it as degenerate);
 *   bad input: a node out of range is refused with the value. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"
#include "mesh3_test.h"


/* The cube's 8 nodes and 12 triangles, then a = (0.2, 0.2, 1), b = (0.8, 0.2, 1),
 * c = (0.5, 0.8, 1), x (given) and the triangles (a, b, c), (c, b, x) on the top face, and
 * the extra triangle extra[] (or none). */
static double sx[13 * 3];
static int64_t st[15 * 3];
static RemeshSurf surface(const double x[3], const int64_t *extra) {
  RemeshSurf c = cube();
  memcpy(sx, c.xyz, sizeof cube_xyz);
  const double abc[9] = {0.2, 0.2, 1, 0.8, 0.2, 1, 0.5, 0.8, 1};
  memcpy(sx + 24, abc, sizeof abc);
  memcpy(sx + 33, x, 3 * sizeof(double));
  sx[36] = 0.5, sx[37] = 0.2 + 1e-9, sx[38] = 1; /* 12: 1e-9 off the middle of edge a-b */
  memcpy(st, c.tris, sizeof cube_tris);
  const int64_t two[6] = {8, 9, 10, 10, 9, 11};
  memcpy(st + 36, two, sizeof two);
  RemeshSurf s = {13, 14, sx, st, NULL};
  if (extra) {
    memcpy(st + 42, extra, 3 * sizeof(int64_t));
    s.nt = 15;
  }
  return s;
}

int main(void) {
  (void)det6; /* mesh3_test.h's tet determinant: no tets here */
  RemeshSurf ref = cube();
  int64_t n = -1;
  double at[3];
  char msg[256];
  const double free_node[3] = {0.9, 0.8, 1};   /* beyond edge b-c from a: both face +z */
  const double folded_node[3] = {0.4, 0.4, 1}; /* on a's side of b-c: (c, b, x) faces -z */
  {
    RemeshSurf s = surface(free_node, NULL);
    CHECK(remesh_count_flipped(&ref, &s, &n, at, msg, sizeof msg) == REMESH_OK);
    printf("unfolded: %lld flipped\n", (long long)n);
    CHECK(n == 0);
  }
  {
    RemeshSurf s = surface(folded_node, NULL);
    CHECK(remesh_count_flipped(&ref, &s, &n, at, msg, sizeof msg) == REMESH_OK);
    printf("folded: %lld flipped, near (%g, %g, %g)\n", (long long)n, at[0], at[1], at[2]);
    CHECK(n == 1);
    /* the centroid of c, b, x: (1.7, 1.4, 3) / 3, to round-off (1e-15 of the unit size) */
    CHECK_CLOSE(at[0], 1.7 / 3, 1e-15, "centroid x");
    CHECK_CLOSE(at[1], 1.4 / 3, 1e-15, "centroid y");
    CHECK_CLOSE(at[2], 1, 1e-15, "centroid z");
  }
  {
    const int64_t reversed[3] = {0, 3, 2}; /* the bottom's (0, 2, 3) the other way round */
    RemeshSurf s = surface(free_node, reversed);
    CHECK(remesh_count_flipped(&ref, &s, &n, at, msg, sizeof msg) == REMESH_OK);
    printf("reversed bottom triangle: %lld flipped, near (%g, %g, %g)\n", (long long)n, at[0],
           at[1], at[2]);
    CHECK(n == 1);
    CHECK_CLOSE(at[2], 0, 1e-15, "on the bottom face");
  }
  {
    const int64_t flat[3] = {9, 8, 12}; /* height 1e-9 under its longest edge 0.6: no normal */
    RemeshSurf s = surface(free_node, flat);
    CHECK(remesh_count_flipped(&ref, &s, &n, at, msg, sizeof msg) == REMESH_OK);
    printf("nearly flat reversed triangle: %lld flipped\n", (long long)n);
    CHECK(n == 0);
  }
  {
    const int64_t bad[3] = {0, 1, 13};
    RemeshSurf s = surface(free_node, bad);
    CHECK(remesh_count_flipped(&ref, &s, &n, at, msg, sizeof msg) == REMESH_ERR_RANGE);
    printf("bad input: \"%s\"\n", msg);
    CHECK(strstr(msg, "triangle 14 has node 13, outside 0..12") != NULL);
  }
  CHECK_DONE();
}
