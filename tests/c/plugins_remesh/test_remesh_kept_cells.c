/* The tet mesh's boundary from Mesh_3's kept cells (plugins/remesh/cgal_volume.cpp): every face
 * of exactly one kept cell, outward; refused when a boundary face has a node Mesh_3 put inside
 * the volume (the boundary would leave the input surface) or when the faces are not a closed
 * manifold (cells meeting along an edge only).  No surface input made Mesh_3 keep such cells in
 * any run (41 BRS design points and corners, the remesh and geometry tests): its kept cells
 * form the restricted Delaunay volume, whose faces to the outside are surface facets with
 * surface vertices once refinement ends.  So the refusals are driven here with hand-made cells
 * through the function the mesher calls (remesh_kept_cells_boundary; internal, remesh.h):
 *   block:  a 2 x 2 x 2 block of unit cubes, 6 tets each (Kuhn): 48 boundary triangles,
 *           closed (every edge in two, once each way), outward, area 24;
 *   notch:  the same without the cube [1, 2]^3, the centre node (1, 1, 1) marked as a volume
 *           node: the notch's faces at the centre are refused, naming the count and a point of
 *           the first (in the notch);
 *   edge:   two tets meeting along one edge only: refused, naming the edge's midpoint. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "mesh3_test.h"

/* The 3 x 3 x 3 grid nodes of [0, 2]^3 and the Kuhn tets of the unit cubes (all but the cube
 * at (skip, skip, skip) when skip >= 0), in Mesh_3's way: any vertex order (the function
 * orients the faces itself). */
static double grid_xyz[27 * 3];
static int grid_cells(int skip, int64_t *cells) {
  for (int k = 0; k < 27; k++) {
    grid_xyz[3 * k] = k % 3;
    grid_xyz[3 * k + 1] = (k / 3) % 3;
    grid_xyz[3 * k + 2] = k / 9;
  }
  static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int step[3] = {1, 3, 9};
  int n = 0;
  for (int cz = 0; cz < 2; cz++)
    for (int cy = 0; cy < 2; cy++)
      for (int cx = 0; cx < 2; cx++) {
        if (skip >= 0 && cx == skip && cy == skip && cz == skip)
          continue;
        for (int p = 0; p < 6; p++) {
          int64_t v = cx + 3 * cy + 9 * cz;
          cells[4 * n] = v;
          for (int k = 0; k < 3; k++)
            cells[4 * n + k + 1] = v += step[perm[p][k]];
          n++;
        }
      }
  return n;
}

static double tri_area_dot(const double *x, const int64_t *t, const double *inside) {
  const double *a = x + 3 * t[0], *b = x + 3 * t[1], *c = x + 3 * t[2];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  double g[3] = {(a[0] + b[0] + c[0]) / 3 - inside[0], (a[1] + b[1] + c[1]) / 3 - inside[1],
                 (a[2] + b[2] + c[2]) / 3 - inside[2]};
  /* the half-area, signed by whether the normal points away from the inside point */
  double area = 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return n[0] * g[0] + n[1] * g[1] + n[2] * g[2] > 0 ? area : -area;
}

/* Every directed edge of the triangles occurs once and its reverse once. */
static int closed_and_consistent(const int64_t *t, int64_t nt) {
  for (int64_t i = 0; i < nt; i++)
    for (int k = 0; k < 3; k++) {
      int64_t a = t[3 * i + k], b = t[3 * i + (k + 1) % 3];
      int same = 0, rev = 0;
      for (int64_t j = 0; j < nt; j++)
        for (int m = 0; m < 3; m++) {
          int64_t c = t[3 * j + m], d = t[3 * j + (m + 1) % 3];
          same += c == a && d == b;
          rev += c == b && d == a;
        }
      if (same != 1 || rev != 1)
        return 0;
    }
  return 1;
}

static void test_block(void) {
  int64_t cells[48 * 4];
  int n = grid_cells(-1, cells);
  unsigned char vol[27] = {0};
  vol[13] = 1; /* the centre: inside the volume, on no boundary face */
  int64_t nb = 0, *bt = NULL;
  char msg[512];
  int rc = remesh_kept_cells_boundary(27, grid_xyz, vol, n, cells, 0, &nb, &bt, msg, sizeof msg);
  CHECK(rc == REMESH_OK);
  if (rc) {
    fprintf(stderr, "block: %s\n", msg);
    return;
  }
  const double centre[3] = {1, 1, 1};
  double area = 0;
  int outward = 1;
  for (int64_t i = 0; i < nb; i++) {
    double a = tri_area_dot(grid_xyz, bt + 3 * i, centre);
    outward &= a > 0;
    area += fabs(a);
  }
  printf("block: %d cells, %lld boundary triangles, area %.17g, outward %d\n", n, (long long)nb,
         area, outward);
  CHECK(nb == 48); /* 6 faces x 4 unit squares x 2 triangles */
  CHECK(outward);
  CHECK_CLOSE(area, 24, 1e-13, "six 2 x 2 faces; sums of halves of unit squares, exact");
  CHECK(closed_and_consistent(bt, nb));
  free(bt);
}

static void test_notch(void) {
  int64_t cells[48 * 4];
  int n = grid_cells(1, cells);
  unsigned char vol[27] = {0};
  vol[13] = 1; /* the centre node, now a corner of the notch */
  int64_t nb = -1, *bt = NULL;
  char msg[512];
  int rc = remesh_kept_cells_boundary(27, grid_xyz, vol, n, cells, 5, &nb, &bt, msg, sizeof msg);
  printf("notch: \"%s\"\n", msg);
  CHECK(rc == REMESH_ERR_MESH);
  CHECK(bt == NULL && nb == 0);
  /* the notch's three inner faces are unit squares with the centre at a corner: 6 triangles
   * of the Kuhn cubes, all with the centre node (every tet of a cube has the diagonal corners
   * (0,0,0) and (1,1,1) of it, so each of the 3 squares at the centre is cut through it) */
  CHECK(strstr(msg, "Mesh_3's kept tets have 6 boundary face(s) with 1 node(s) inside the "
                    "volume (5 boundary face(s) outside its surface), the first near (") != NULL);
  CHECK(strstr(msg, "the boundary would leave the input surface (try another target_edge or "
                    "seed)") != NULL);
  const char *at = strstr(msg, "near (");
  double p[3] = {-1, -1, -1};
  CHECK(at && sscanf(at, "near (%lf, %lf, %lf) m", &p[0], &p[1], &p[2]) == 3);
  /* a centroid of a triangle of the notch's faces: in the cube [1, 2]^3, on one of its three
   * faces at the centre (one coordinate exactly 1) */
  int on_face = 0;
  for (int k = 0; k < 3; k++) {
    CHECK(p[k] >= 1 - 1e-12 && p[k] <= 2);
    on_face += fabs(p[k] - 1) < 1e-6; /* printed with 6 digits */
  }
  CHECK(on_face >= 1);
  /* without the volume-node mark the notched block is a valid closed solid */
  rc = remesh_kept_cells_boundary(27, grid_xyz, NULL, n, cells, -1, &nb, &bt, msg, sizeof msg);
  CHECK(rc == REMESH_OK);
  CHECK(nb == 48); /* 3 faces lose a quarter, 3 notch squares added: 24 squares */
  if (rc == REMESH_OK)
    CHECK(closed_and_consistent(bt, nb));
  free(bt);
}

static void test_edge(void) {
  /* tets (a, b, c, d) and (a, b, e, f): they share the edge a-b only */
  double x[] = {0, 0, 0, 0, 0, 1, 1, 0, 0.5, 0.7, 0.7, 0.5, -1, 0, 0.5, -0.7, -0.7, 0.5};
  int64_t cells[] = {0, 1, 2, 3, 0, 1, 4, 5};
  int64_t nb = -1, *bt = NULL;
  char msg[512];
  CHECK(det6(x, cells) != 0 && det6(x, cells + 4) != 0);
  int rc = remesh_kept_cells_boundary(6, x, NULL, 2, cells, -1, &nb, &bt, msg, sizeof msg);
  printf("edge: \"%s\"\n", msg);
  CHECK(rc == REMESH_ERR_MESH);
  CHECK(strstr(msg, "the boundary of Mesh_3's kept tets is not a closed manifold surface: 1 "
                    "edge(s) not in exactly two boundary faces (tets meeting along an edge "
                    "only), the first at (0, 0, 0.5) m (boundary face ") != NULL);
  CHECK(bt == NULL);
  /* one tet alone is fine */
  rc = remesh_kept_cells_boundary(6, x, NULL, 1, cells, -1, &nb, &bt, msg, sizeof msg);
  CHECK(rc == REMESH_OK && nb == 4);
  free(bt);
}

int main(void) {
  test_block();
  test_notch();
  test_edge();
  CHECK_DONE();
}
