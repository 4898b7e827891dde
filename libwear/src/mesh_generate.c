/* Structured meshes (box, cylinder) and the topology operations they use: boundary extraction
 * and the 4-node to 10-node upgrade. */
#include <math.h>

#include "internal.h"
#include "mesh_private.h"

/* Local faces of a positively oriented tet (a, b, c, d): the face opposite node k, ordered so
 * that its right-hand normal points out of the tet. */
static const int face_nodes[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
/* VTK/Gmsh order of the midside nodes 4..9. */
static const int edge_nodes[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
/* Kuhn split of a hexahedral cell: one tet per order in which the axes are stepped from corner
 * 000 to corner 111.  Every cell split the same way gives the same diagonal on a shared face,
 * so the mesh is conforming. */
static const int kuhn_axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                    {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

static const double *node(const WearMesh *mesh, int64_t v) {
  return mesh->xyz + 3 * v;
}

/* The 6 Kuhn tets of a cell whose corners are indexed by bits x=1, y=2, z=4; each is swapped to
 * positive orientation (mirrored or mapped cells may come out negative). */
static void kuhn_cell(const int64_t corner[8], const double *xyz, int64_t *out) {
  for (int t = 0; t < 6; t++) {
    int64_t *tet = out + 4 * t;
    int bits = 0;
    tet[0] = corner[0];
    for (int s = 0; s < 3; s++) {
      bits |= 1 << kuhn_axes[t][s];
      tet[s + 1] = corner[bits];
    }
    if (wear_tet_signed_volume(xyz + 3 * tet[0], xyz + 3 * tet[1], xyz + 3 * tet[2],
                               xyz + 3 * tet[3]) < 0) {
      int64_t tmp = tet[2];
      tet[2] = tet[3];
      tet[3] = tmp;
    }
  }
}

/* ---- boundary extraction -------------------------------------------------------------------- */
typedef struct Face {
  int64_t key[3]; /* node ids, ascending */
  int64_t owner;  /* 4 * tet + local face */
} Face;

static int cmp_face(const void *pa, const void *pb) {
  const Face *a = pa, *b = pb;
  for (int k = 0; k < 3; k++)
    if (a->key[k] != b->key[k])
      return a->key[k] < b->key[k] ? -1 : 1;
  return (a->owner > b->owner) - (a->owner < b->owner);
}

static void sort3(int64_t v[3]) {
  int64_t t;
  if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
  if (v[1] > v[2]) { t = v[1]; v[1] = v[2]; v[2] = t; }
  if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
}

/* Faces used by exactly one tet, in tet order, oriented out of their tet (an inverted tet's
 * face is flipped so it still points out).  Sorting the 4 * ntets faces by their node sets
 * pairs the interior ones: O(n log n). */
static int boundary_faces(const WearMesh *mesh, int64_t *ntris_out, int64_t **tris_out) {
  WearCtx *ctx = mesh->ctx;
  WEAR_CALL(wear_mesh_check_indices(mesh));
  size_t nf = (size_t)mesh->ntets * 4;
  Face *faces = wear_calloc(nf ? nf : 1, sizeof *faces);
  unsigned char *single = wear_calloc(nf ? nf : 1, 1);
  if (!faces || !single) {
    free(faces);
    free(single);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory for %zu tet faces", nf);
  }
  for (size_t f = 0; f < nf; f++) {
    const int64_t *tet = mesh->tets + (f / 4) * (size_t)mesh->npt;
    for (int k = 0; k < 3; k++)
      faces[f].key[k] = tet[face_nodes[f % 4][k]];
    sort3(faces[f].key);
    faces[f].owner = (int64_t)f;
  }
  qsort(faces, nf, sizeof *faces, cmp_face);
  int64_t nb = 0;
  for (size_t i = 0; i < nf;) {
    size_t j = i + 1;
    while (j < nf && memcmp(faces[j].key, faces[i].key, sizeof faces[i].key) == 0)
      j++;
    if (j - i > 2) {
      int rc = WEAR_ERROR(ctx, WEAR_ERR_MESH,
                          "face (%lld, %lld, %lld) is shared by %zu tets, first tet %lld: "
                          "the mesh is not a manifold",
                          (long long)faces[i].key[0], (long long)faces[i].key[1],
                          (long long)faces[i].key[2], j - i, (long long)(faces[i].owner / 4));
      free(faces);
      free(single);
      return rc;
    }
    if (j - i == 1) {
      single[faces[i].owner] = 1;
      nb++;
    }
    i = j;
  }
  free(faces);
  int64_t *tris = wear_calloc(nb ? (size_t)nb : 1, 3 * sizeof *tris);
  if (!tris) {
    free(single);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory for %lld boundary triangles",
                      (long long)nb);
  }
  int64_t n = 0;
  for (size_t f = 0; f < nf; f++) {
    if (!single[f])
      continue;
    const int64_t *tet = mesh->tets + (f / 4) * (size_t)mesh->npt;
    int64_t *tri = tris + 3 * n++;
    for (int k = 0; k < 3; k++)
      tri[k] = tet[face_nodes[f % 4][k]];
    if (wear_tet_signed_volume(node(mesh, tet[0]), node(mesh, tet[1]), node(mesh, tet[2]),
                               node(mesh, tet[3])) < 0) {
      int64_t tmp = tri[1];
      tri[1] = tri[2];
      tri[2] = tmp;
    }
  }
  free(single);
  *ntris_out = nb;
  *tris_out = tris;
  return WEAR_OK;
}

/* Install triangles and regions the mesh does not own yet (taken on success and on failure). */
static int install_boundary(WearMesh *mesh, int64_t ntris, int64_t *tris, int32_t *region,
                            int nregions, const char *const *names) {
  char(*rn)[WEAR_NAME_MAX] = wear_calloc((size_t)nregions, sizeof *rn);
  if (!rn) {
    free(tris);
    free(region);
    return WEAR_ERROR(mesh->ctx, WEAR_ERR_MEMORY, "out of memory for %d regions", nregions);
  }
  for (int r = 0; r < nregions; r++)
    wear_strlcpy(rn[r], names[r], sizeof rn[r]);
  free(mesh->tris);
  free(mesh->tri_region);
  free(mesh->region_names);
  mesh->tris = tris;
  mesh->tri_region = region;
  mesh->ntris = ntris;
  mesh->region_names = rn;
  mesh->nregions = nregions;
  mesh->generation = wear_next_generation();
  return WEAR_OK;
}

/* Replaces the boundary and the region list with the one region "boundary". */
int wear_mesh_extract_boundary(WearMesh *mesh) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  int64_t ntris = 0, *tris = NULL;
  WEAR_CALL(boundary_faces(mesh, &ntris, &tris));
  int32_t *region = wear_calloc(ntris ? (size_t)ntris : 1, sizeof *region);
  if (!region) {
    free(tris);
    return WEAR_ERROR(mesh->ctx, WEAR_ERR_MEMORY, "out of memory for %lld boundary triangles",
                      (long long)ntris);
  }
  static const char *const names[] = {"boundary"};
  return install_boundary(mesh, ntris, tris, region, 1, names);
}

/* ---- 4-node to 10-node ---------------------------------------------------------------------- */
typedef struct Edge {
  int64_t a, b; /* node ids, a < b */
  int64_t slot; /* 6 * tet + local edge */
} Edge;

static int cmp_edge(const void *pa, const void *pb) {
  const Edge *x = pa, *y = pb;
  if (x->a != y->a)
    return x->a < y->a ? -1 : 1;
  if (x->b != y->b)
    return x->b < y->b ? -1 : 1;
  return (x->slot > y->slot) - (x->slot < y->slot);
}

/* One midside node per unique edge, shared by every tet around it.  A 10-node mesh is left as
 * it is. */
int wear_mesh_make_quadratic(WearMesh *mesh) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  if (mesh->npt == 10)
    return WEAR_OK;
  WEAR_CALL(wear_mesh_check_indices(mesh));
  size_t ne = (size_t)mesh->ntets * 6;
  Edge *edges = wear_calloc(ne ? ne : 1, sizeof *edges);
  int64_t *tets = wear_calloc(mesh->ntets ? (size_t)mesh->ntets : 1, 10 * sizeof *tets);
  if (!edges || !tets) {
    free(edges);
    free(tets);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory for %lld quadratic tets",
                      (long long)mesh->ntets);
  }
  for (size_t e = 0; e < ne; e++) {
    const int64_t *tet = mesh->tets + 4 * (e / 6);
    int64_t a = tet[edge_nodes[e % 6][0]], b = tet[edge_nodes[e % 6][1]];
    edges[e].a = a < b ? a : b;
    edges[e].b = a < b ? b : a;
    edges[e].slot = (int64_t)e;
  }
  qsort(edges, ne, sizeof *edges, cmp_edge);
  int64_t nunique = 0;
  for (size_t e = 0; e < ne; e++)
    if (e == 0 || edges[e].a != edges[e - 1].a || edges[e].b != edges[e - 1].b)
      nunique++;
  int64_t nnodes = mesh->nnodes + nunique;
  double *xyz = wear_calloc(nnodes ? (size_t)nnodes : 1, 3 * sizeof *xyz);
  if (!xyz) {
    free(edges);
    free(tets);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory for %lld nodes", (long long)nnodes);
  }
  if (mesh->nnodes)
    memcpy(xyz, mesh->xyz, (size_t)mesh->nnodes * 3 * sizeof *xyz);
  int64_t mid = mesh->nnodes - 1;
  for (size_t e = 0; e < ne; e++) {
    if (e == 0 || edges[e].a != edges[e - 1].a || edges[e].b != edges[e - 1].b) {
      mid++;
      for (int c = 0; c < 3; c++)
        xyz[3 * mid + c] = 0.5 * (xyz[3 * edges[e].a + c] + xyz[3 * edges[e].b + c]);
    }
    tets[10 * (edges[e].slot / 6) + 4 + edges[e].slot % 6] = mid;
  }
  for (int64_t t = 0; t < mesh->ntets; t++)
    memcpy(tets + 10 * t, mesh->tets + 4 * t, 4 * sizeof *tets);
  free(edges);
  free(mesh->xyz);
  free(mesh->tets);
  mesh->xyz = xyz;
  mesh->nnodes = nnodes;
  mesh->tets = tets;
  mesh->npt = 10;
  mesh->generation = wear_next_generation();
  return WEAR_OK;
}

/* ---- box -------------------------------------------------------------------------------- */
static int64_t box_node(const int n[3], const int64_t idx[3]) {
  return idx[0] + ((int64_t)n[0] + 1) * (idx[1] + ((int64_t)n[1] + 1) * idx[2]);
}

static double box_coord(const double lo[3], const double hi[3], const int n[3], int a,
                        int64_t i) {
  return i == n[a] ? hi[a] : lo[a] + (hi[a] - lo[a]) * (double)i / n[a];
}

/* Each box face is split into quads along the same diagonal as the Kuhn tets next to it (low
 * corner to high corner), ordered so the normal points out. */
static int box_boundary(WearMesh *mesh, const int n[3]) {
  static const char *const names[] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  int64_t ntris = 0;
  for (int a = 0; a < 3; a++)
    ntris += 4 * (int64_t)n[(a + 1) % 3] * n[(a + 2) % 3];
  int64_t *tris = wear_calloc((size_t)ntris, 3 * sizeof *tris);
  int32_t *region = wear_calloc((size_t)ntris, sizeof *region);
  if (!tris || !region) {
    free(tris);
    free(region);
    return WEAR_ERROR(mesh->ctx, WEAR_ERR_MEMORY, "out of memory for %lld boundary triangles",
                      (long long)ntris);
  }
  int64_t t = 0;
  for (int a = 0; a < 3; a++) {
    int u = (a + 1) % 3, v = (a + 2) % 3; /* e_u x e_v = e_a */
    for (int side = 0; side < 2; side++)
      for (int64_t iu = 0; iu < n[u]; iu++)
        for (int64_t iv = 0; iv < n[v]; iv++) {
          int64_t q[4], idx[3];
          idx[a] = side ? n[a] : 0;
          for (int c = 0; c < 4; c++) { /* 00 10 11 01: counter-clockwise about +e_a */
            idx[u] = iu + (c == 1 || c == 2);
            idx[v] = iv + (c >= 2);
            q[c] = box_node(n, idx);
          }
          int64_t tri[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
          for (int k = 0; k < 2; k++) {
            if (!side) { /* the min face looks along -e_a */
              int64_t tmp = tri[k][1];
              tri[k][1] = tri[k][2];
              tri[k][2] = tmp;
            }
            memcpy(tris + 3 * t, tri[k], sizeof tri[k]);
            region[t++] = 2 * a + side;
          }
        }
  }
  return install_boundary(mesh, ntris, tris, region, 6, names);
}

static int check_order(WearCtx *ctx, const char *what, int order) {
  WEAR_CHECK(ctx, order == 1 || order == 2, WEAR_ERR_RANGE,
             "%s order = %d: must be 1 (4-node tets) or 2 (10-node tets)", what, order);
  return WEAR_OK;
}

/* Builds into a fresh mesh; on failure the mesh is destroyed and *out stays NULL. */
static int box_build(WearMesh *mesh, const double lo[3], const double hi[3], const int n[3],
                     int order) {
  WearCtx *ctx = mesh->ctx;
  int64_t nn = ((int64_t)n[0] + 1) * ((int64_t)n[1] + 1) * ((int64_t)n[2] + 1);
  int64_t ncells = (int64_t)n[0] * n[1] * n[2];
  mesh->xyz = wear_calloc((size_t)nn, 3 * sizeof *mesh->xyz);
  mesh->tets = wear_calloc((size_t)ncells, 24 * sizeof *mesh->tets);
  WEAR_CHECK(ctx, mesh->xyz && mesh->tets, WEAR_ERR_MEMORY,
             "out of memory for a box of %lld cells", (long long)ncells);
  mesh->nnodes = nn;
  mesh->ntets = 6 * ncells;
  mesh->npt = 4;
  int64_t idx[3];
  for (idx[2] = 0; idx[2] <= n[2]; idx[2]++)
    for (idx[1] = 0; idx[1] <= n[1]; idx[1]++)
      for (idx[0] = 0; idx[0] <= n[0]; idx[0]++) {
        double *p = mesh->xyz + 3 * box_node(n, idx);
        for (int a = 0; a < 3; a++)
          p[a] = box_coord(lo, hi, n, a, idx[a]);
      }
  int64_t cell = 0;
  for (idx[2] = 0; idx[2] < n[2]; idx[2]++)
    for (idx[1] = 0; idx[1] < n[1]; idx[1]++)
      for (idx[0] = 0; idx[0] < n[0]; idx[0]++) {
        int64_t corner[8];
        for (int b = 0; b < 8; b++) {
          int64_t c[3] = {idx[0] + (b & 1), idx[1] + ((b >> 1) & 1), idx[2] + ((b >> 2) & 1)};
          corner[b] = box_node(n, c);
        }
        kuhn_cell(corner, mesh->xyz, mesh->tets + 24 * cell++);
      }
  WEAR_CALL(box_boundary(mesh, n));
  if (order == 2)
    WEAR_CALL(wear_mesh_make_quadratic(mesh));
  mesh->generation = wear_next_generation();
  return WEAR_OK;
}

int wear_mesh_box(WearCtx *ctx, const double lo[3], const double hi[3], const int n[3],
                  int order, WearMesh **out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "out is NULL");
  *out = NULL;
  WEAR_CHECK(ctx, lo && hi && n, WEAR_ERR_ARGUMENT, "lo, hi or n is NULL");
  double cells = 1;
  for (int a = 0; a < 3; a++) {
    WEAR_CHECK(ctx, isfinite(lo[a]) && isfinite(hi[a]), WEAR_ERR_RANGE,
               "box lo[%d] = %g m, hi[%d] = %g m: must be finite", a, lo[a], a, hi[a]);
    WEAR_CHECK(ctx, lo[a] < hi[a], WEAR_ERR_RANGE,
               "box lo[%d] = %g m, hi[%d] = %g m: must have lo < hi", a, lo[a], a, hi[a]);
    WEAR_CHECK(ctx, n[a] >= 1, WEAR_ERR_RANGE,
               "box n[%d] = %d: must be >= 1 (cells along %c)", a, n[a], "xyz"[a]);
    cells *= n[a];
  }
  /* Node and tet ids must fit in int64 and in size_t byte counts. */
  WEAR_CHECK(ctx, cells <= 1e15, WEAR_ERR_RANGE,
             "box n = %d x %d x %d = %.3g cells: must be <= 1e15", n[0], n[1], n[2], cells);
  WEAR_CALL(check_order(ctx, "box", order));
  WearMesh *mesh = NULL;
  WEAR_CALL(wear_mesh_create(ctx, &mesh));
  int rc = box_build(mesh, lo, hi, n, order);
  if (rc != WEAR_OK) {
    wear_mesh_destroy(&mesh);
    return rc;
  }
  *out = mesh;
  return WEAR_OK;
}

/* ---- cylinder ------------------------------------------------------------------------------ */
/* The cross-section is a square grid of 2nr x 2nr cells, integer coordinates (a, b) in
 * [-nr, nr], mapped onto the disc by sending the square ring max(|a|, |b|) = m to the circle of
 * radius R m / nr, at angles spaced evenly along each ring.  The nodes of the outer ring land on
 * the circle itself.  (The elliptical square-to-disc map, by contrast, has a singular Jacobian
 * at the square's corners and makes slivers there.)  The map is smooth inside each of the 8
 * sectors between the axes and the diagonals; the cells are split so that those lines are mesh
 * edges. */
static void disc_point(int64_t a, int64_t b, int nr, double radius, double *p) {
  int64_t m = llabs(a) > llabs(b) ? llabs(a) : llabs(b);
  if (m == 0) {
    p[0] = p[1] = 0;
    return;
  }
  /* Position along the ring as an angle, a quarter turn per side; each branch owns one corner
   * so that a node is placed by one formula. */
  const double q = atan(1.0); /* pi / 4 */
  double mm = (double)m, theta;
  if (a == m && b > -m) /* right side and corner (m, m) */
    theta = q * ((double)b / mm);
  else if (b == m) /* top side and corner (-m, m) */
    theta = 2 * q - q * ((double)a / mm);
  else if (a == -m) /* left side and corner (-m, -m) */
    theta = 4 * q - q * ((double)b / mm);
  else /* bottom side and corner (m, -m) */
    theta = 6 * q + q * ((double)a / mm);
  double r = m == nr ? radius : radius * mm / nr;
  p[0] = r * cos(theta);
  p[1] = r * sin(theta);
}

static int cylinder_build(WearMesh *mesh, double radius, double length, int nr, int nz,
                          int order) {
  WearCtx *ctx = mesh->ctx;
  int64_t ns = 2 * (int64_t)nr + 1; /* nodes per row of the square */
  int64_t nn = ns * ns * ((int64_t)nz + 1);
  int64_t ncells = (ns - 1) * (ns - 1) * nz;
  mesh->xyz = wear_calloc((size_t)nn, 3 * sizeof *mesh->xyz);
  mesh->tets = wear_calloc((size_t)ncells, 24 * sizeof *mesh->tets);
  WEAR_CHECK(ctx, mesh->xyz && mesh->tets, WEAR_ERR_MEMORY,
             "out of memory for a cylinder of %lld cells", (long long)ncells);
  mesh->nnodes = nn;
  mesh->ntets = 6 * ncells;
  mesh->npt = 4;
  for (int64_t k = 0; k <= nz; k++)
    for (int64_t j = 0; j < ns; j++)
      for (int64_t i = 0; i < ns; i++) {
        double *p = mesh->xyz + 3 * (i + ns * (j + ns * k));
        disc_point(i - nr, j - nr, nr, radius, p);
        p[2] = k == nz ? length : length * (double)k / nz; /* top exactly at z = length */
      }
  int64_t cell = 0;
  for (int64_t k = 0; k < nz; k++)
    for (int64_t j = 0; j < ns - 1; j++)
      for (int64_t i = 0; i < ns - 1; i++) {
        /* Each quadrant is the mirror image of the first, so every cell's Kuhn diagonal runs
         * away from the axis: it then passes through the square's corners (no flat triangle
         * there) and lies along the diagonals, where the map bends. */
        int64_t ix[2] = {i >= nr ? i : i + 1, i >= nr ? i + 1 : i};
        int64_t jy[2] = {j >= nr ? j : j + 1, j >= nr ? j + 1 : j};
        int64_t corner[8];
        for (int b = 0; b < 8; b++)
          corner[b] = ix[b & 1] + ns * (jy[(b >> 1) & 1] + ns * (k + ((b >> 2) & 1)));
        kuhn_cell(corner, mesh->xyz, mesh->tets + 24 * cell++);
      }
  int64_t ntris = 0, *tris = NULL;
  WEAR_CALL(boundary_faces(mesh, &ntris, &tris));
  int32_t *region = wear_calloc(ntris ? (size_t)ntris : 1, sizeof *region);
  if (!region) {
    free(tris);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory for %lld boundary triangles",
                      (long long)ntris);
  }
  for (int64_t t = 0; t < ntris; t++) {
    double z[3];
    for (int c = 0; c < 3; c++)
      z[c] = mesh->xyz[3 * tris[3 * t + c] + 2];
    if (z[0] == 0 && z[1] == 0 && z[2] == 0)
      region[t] = 1;
    else if (z[0] == length && z[1] == length && z[2] == length)
      region[t] = 2;
    else
      region[t] = 0;
  }
  static const char *const names[] = {"side", "bottom", "top"};
  WEAR_CALL(install_boundary(mesh, ntris, tris, region, 3, names));
  if (order == 2)
    WEAR_CALL(wear_mesh_make_quadratic(mesh));
  mesh->generation = wear_next_generation();
  return WEAR_OK;
}

int wear_mesh_cylinder(WearCtx *ctx, double radius, double length, int nr, int nz,
                       int order, WearMesh **out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "out is NULL");
  *out = NULL;
  WEAR_CHECK(ctx, radius > 0 && isfinite(radius), WEAR_ERR_RANGE,
             "cylinder radius = %g m: must be > 0 m and finite", radius);
  WEAR_CHECK(ctx, length > 0 && isfinite(length), WEAR_ERR_RANGE,
             "cylinder length = %g m: must be > 0 m and finite", length);
  WEAR_CHECK(ctx, nr >= 1, WEAR_ERR_RANGE,
             "cylinder nr = %d: must be >= 1 (cells from the axis to the side)", nr);
  WEAR_CHECK(ctx, nz >= 1, WEAR_ERR_RANGE, "cylinder nz = %d: must be >= 1 (cell layers)", nz);
  double cells = 4.0 * nr * nr * nz;
  WEAR_CHECK(ctx, cells <= 1e15, WEAR_ERR_RANGE,
             "cylinder nr = %d, nz = %d: 4 nr^2 nz = %.3g cells, must be <= 1e15", nr, nz,
             cells);
  WEAR_CALL(check_order(ctx, "cylinder", order));
  WearMesh *mesh = NULL;
  WEAR_CALL(wear_mesh_create(ctx, &mesh));
  int rc = cylinder_build(mesh, radius, length, nr, nz, order);
  if (rc != WEAR_OK) {
    wear_mesh_destroy(&mesh);
    return rc;
  }
  *out = mesh;
  return WEAR_OK;
}
