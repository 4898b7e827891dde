/* The boundary-node snap after Mesh_3 (plugins/remesh/cgal_volume.cpp): a boundary node off the
 * input surface by less than tol goes onto it, unless a tet at it would turn over.  Mesh_3 put
 * no such node next to a sliver in any mesh we ran (the BRS design: one node 27 nm off, its
 * snap kept), so the undo is driven here with hand-made tets at the top face z = 1 of the unit
 * cube, through the function the mesher calls (remesh_snap_boundary_nodes; internal, remesh.h):
 *   kept:    a node 2e-7 off in a well-shaped tet goes onto z = 1;
 *   sliver:  a node 1e-7 under the face in a flat tet whose other three nodes lie 0.5e-7 under
 *            it: the snap would take it through their plane, so it is undone;
 *   cascade: a sliver whose two off-surface nodes go opposite ways stays positive only if both
 *            move or neither; a second tet turns over if one of them moves.  Undoing that one
 *            turns the sliver over with the other still moved: the other must be undone too
 *            (the single pass before this test left the sliver inverted);
 *   bad input: tol <= 0 and a node out of range are refused with the value.
 * Every tet is checked positive afterwards with an independent determinant. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "mesh3_test.h"


/* Orders each tet positive at the given positions (as Mesh_3's output is). */
static void orient(const double *x, int64_t *tets, int n) {
  for (int t = 0; t < n; t++)
    if (det6(x, tets + 4 * t) < 0) {
      int64_t s = tets[4 * t + 2];
      tets[4 * t + 2] = tets[4 * t + 3];
      tets[4 * t + 3] = s;
    }
}

static int all_positive(const double *x, const int64_t *tets, int n) {
  for (int t = 0; t < n; t++)
    if (!(det6(x, tets + 4 * t) > 0))
      return 0;
  return 1;
}

static const double TOL = 1e-5; /* 1e-5 of a facet size of 1 m, as cgal_tetrahedralise uses */

/* kept + sliver in one mesh: node 0 is kept-snapped, node 4 is undone. */
static void test_kept_and_sliver(void) {
  RemeshSurf s = cube();
  double x[] = {
      0.5, 0.5, 1 + 2e-7, /* 0: 2e-7 above the top face: snapped */
      0.3, 0.3, 1 - 5e-8, /* 1-3: interior nodes 0.5e-7 under the face */
      0.7, 0.3, 1 - 5e-8, 0.5, 0.7, 1 - 5e-8,
      0.5, 0.45, 1 - 1e-7, /* 4: 1e-7 under the face, inside triangle 1-2-3 */
      0.5, 0.5, 0.5,       /* 5: interior */
  };
  double x0[sizeof x / sizeof x[0]];
  memcpy(x0, x, sizeof x);
  int64_t tets[] = {0, 1, 2, 5, /* well shaped: node 0 over the interior node */
                    1, 2, 3, 4}; /* flat: node 4 0.5e-7 under the triangle 1-2-3 */
  orient(x, tets, 2);
  int64_t btris[] = {0, 4, 0}; /* the boundary nodes: 0 and 4 */
  /* the construction: node 4 moved onto z = 1 passes the plane of 1-2-3 */
  {
    double y[sizeof x / sizeof x[0]];
    memcpy(y, x, sizeof x);
    y[14] = 1;
    CHECK(!(det6(y, tets + 4) > 0));
  }
  RemeshVolReport rep;
  char msg[256];
  CHECK(remesh_snap_boundary_nodes(&s, 1, btris, 6, 2, tets, x, TOL, &rep, msg, sizeof msg) ==
        REMESH_OK);
  printf("kept+sliver: snapped %lld (max %.3g m), undone %lld; node 4 at z - 1 = %.3g, node 0 at "
         "z - 1 = %.3g\n",
         (long long)rep.nsnapped, rep.max_snap, (long long)rep.nundone, x[14] - 1, x[2] - 1);
  CHECK(rep.nsnapped == 1);
  CHECK(rep.nundone == 1);
  /* node 0 lies on the face: its closest point is (0.5, 0.5, 1); the projection onto a
   * triangle in the plane z = 1 is computed in floating point, hence round-off of 1 */
  CHECK_CLOSE(x[2], 1, 1e-15, "snapped onto the plane z = 1");
  CHECK_CLOSE(rep.max_snap, 2e-7, 1e-15, "moved by its distance to the face");
  /* node 4 left where it was, bit for bit, and the interior nodes untouched */
  CHECK(!memcmp(x + 12, x0 + 12, 3 * sizeof(double)));
  CHECK(!memcmp(x + 3, x0 + 3, 9 * sizeof(double)));
  CHECK(all_positive(x, tets, 2));
}

/* The cascade.  Sliver A = (u, w, p, q) in the top face: u at (0.2, 0.5) 4e-7 above it, w at
 * (0.8, 0.5) 4e-7 under it, p, q interior at (0.5, 0.8) and (0.5, 0.2), 1e-7 under it.  Segment
 * uw crosses pq over (0.5, 0.5); the sign of A is that of the height of uw there over pq:
 * before (4e-7 - 4e-7) / 2 + 1e-7 > 0, both snapped 1e-7 > 0, u alone -4e-7 / 2 + 1e-7 < 0.
 * Tet B = (w, r, s, t) with r, s, t 2e-7 under the face around w: w's snap (up by 4e-7) takes
 * it through r-s-t.  A comes first, so the single pass saw A positive (both moved), undid w for
 * B, and left A inverted with u moved. */
static void test_cascade(void) {
  RemeshSurf s = cube();
  double x[] = {
      0.2, 0.5, 1 + 4e-7, /* 0 u */
      0.8, 0.5, 1 - 4e-7, /* 1 w */
      0.5, 0.8, 1 - 1e-7, /* 2 p */
      0.5, 0.2, 1 - 1e-7, /* 3 q */
      0.7, 0.4, 1 - 2e-7, /* 4-6 r, s, t around w */
      0.9, 0.4, 1 - 2e-7, 0.8, 0.6, 1 - 2e-7,
  };
  double x0[sizeof x / sizeof x[0]];
  memcpy(x0, x, sizeof x);
  int64_t tets[] = {0, 1, 2, 3, 1, 4, 5, 6};
  orient(x, tets, 2);
  int64_t btris[] = {0, 1, 0}; /* u and w are boundary nodes; p..t are not */
  /* the construction, checked: A with u moved alone is not positive; B with w moved is not */
  {
    double y[sizeof x / sizeof x[0]];
    memcpy(y, x, sizeof x);
    y[2] = 1;
    CHECK(!(det6(y, tets) > 0));
    memcpy(y, x, sizeof x);
    y[5] = 1;
    CHECK(!(det6(y, tets + 4) > 0));
    y[2] = 1;
    CHECK(det6(y, tets) > 0); /* both moved: A positive (so one pass would not look at it again) */
  }
  RemeshVolReport rep;
  char msg[256];
  CHECK(remesh_snap_boundary_nodes(&s, 1, btris, 7, 2, tets, x, TOL, &rep, msg, sizeof msg) ==
        REMESH_OK);
  printf("cascade: snapped %lld, undone %lld; tets positive: %d\n", (long long)rep.nsnapped,
         (long long)rep.nundone, all_positive(x, tets, 2));
  CHECK(rep.nsnapped == 0);
  CHECK(rep.nundone == 2);
  CHECK(!memcmp(x, x0, sizeof x)); /* every node where Mesh_3 put it */
  CHECK(all_positive(x, tets, 2));
}

static void test_bad_input(void) {
  RemeshSurf s = cube();
  double x[] = {0.5, 0.5, 1, 0.3, 0.3, 1, 0.7, 0.3, 1, 0.5, 0.5, 0.5};
  int64_t tets[] = {0, 1, 2, 3}, btris[] = {0, 1, 2}, bad[] = {0, 1, 9};
  RemeshVolReport rep;
  char msg[256];
  CHECK(remesh_snap_boundary_nodes(&s, 1, btris, 4, 1, tets, x, 0, &rep, msg, sizeof msg) ==
        REMESH_ERR_RANGE);
  CHECK(strstr(msg, "tol = 0") != NULL && strstr(msg, "must be positive") != NULL);
  CHECK(remesh_snap_boundary_nodes(&s, 1, bad, 4, 1, tets, x, TOL, &rep, msg, sizeof msg) ==
        REMESH_ERR_RANGE);
  printf("bad input: \"%s\"\n", msg);
  CHECK(strstr(msg, "boundary triangle 0 has node 9, outside 0..3") != NULL);
}

int main(void) {
  test_kept_and_sliver();
  test_cascade();
  test_bad_input();
  CHECK_DONE();
}
