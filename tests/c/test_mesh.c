/* Mesh: lifecycle, validation, structured box and cylinder, boundary extraction, quadratic
 * upgrade and quality, every number against its analytic value. */
#include <stdint.h>

#include "check.h"
#include "wear/wear.h"

#define PI 3.14159265358979323846

static WearCtx *ctx;

/* ---- helpers (public API only) ------------------------------------------------------------ */
typedef struct Pair {
  int64_t a, b;
} Pair;

static int cmp_pair(const void *pa, const void *pb) {
  const Pair *x = pa, *y = pb;
  if (x->a != y->a)
    return x->a < y->a ? -1 : 1;
  return (x->b > y->b) - (x->b < y->b);
}

static int cmp_i64(const void *pa, const void *pb) {
  int64_t x = *(const int64_t *)pa, y = *(const int64_t *)pb;
  return (x > y) - (x < y);
}

static int64_t count_unique_i64(int64_t *v, int64_t n) {
  qsort(v, (size_t)n, sizeof *v, cmp_i64);
  int64_t u = 0;
  for (int64_t i = 0; i < n; i++)
    u += i == 0 || v[i] != v[i - 1];
  return u;
}

/* The boundary is closed and consistently oriented when every directed edge occurs exactly once
 * and its reverse occurs too (each edge shared by exactly 2 triangles).  Returns 1 then and sets
 * the Euler characteristic V - E + F. */
static int boundary_closed(WearMesh *m, int64_t *euler) {
  int64_t nt = wear_mesh_tri_count(m);
  const int64_t *tris = wear_mesh_tris(m);
  Pair *e = calloc((size_t)(3 * nt + 1), sizeof *e);
  int64_t *v = calloc((size_t)(3 * nt + 1), sizeof *v);
  if (!e || !v) {
    free(e);
    free(v);
    return 0;
  }
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      e[3 * t + k].a = tris[3 * t + k];
      e[3 * t + k].b = tris[3 * t + (k + 1) % 3];
      v[3 * t + k] = tris[3 * t + k];
    }
  qsort(e, (size_t)(3 * nt), sizeof *e, cmp_pair);
  int ok = 1;
  for (int64_t i = 0; i < 3 * nt; i++) {
    if (i > 0 && cmp_pair(&e[i], &e[i - 1]) == 0)
      ok = 0; /* the same directed edge twice: a fold or a flipped neighbour */
    Pair r = {e[i].b, e[i].a};
    if (!bsearch(&r, e, (size_t)(3 * nt), sizeof *e, cmp_pair))
      ok = 0; /* an edge with one triangle: a hole */
  }
  *euler = count_unique_i64(v, 3 * nt) - 3 * nt / 2 + nt;
  free(e);
  free(v);
  return ok;
}

/* Volume enclosed by the boundary (divergence theorem: sum of origin-apex tets): equals the tet
 * volume only if every triangle faces outward. */
static double enclosed_volume(WearMesh *m) {
  const double *x = wear_mesh_nodes(m);
  const int64_t *tris = wear_mesh_tris(m);
  double sum = 0;
  for (int64_t t = 0; t < wear_mesh_tri_count(m); t++) {
    const double *a = x + 3 * tris[3 * t], *b = x + 3 * tris[3 * t + 1];
    const double *c = x + 3 * tris[3 * t + 2];
    sum += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
            a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  return sum;
}

static double region_area(WearMesh *m, const char *name) {
  int32_t id = -1;
  double a = -1;
  CHECK_OK(ctx, wear_mesh_region_id(m, name, &id));
  CHECK_OK(ctx, wear_mesh_area(m, id, &a));
  return a;
}

/* ---- lifecycle and validation -------------------------------------------------------------- */
static void test_lifecycle(void) {
  WearMesh *m = NULL, *m2 = NULL;
  CHECK_OK(ctx, wear_mesh_create(ctx, &m));
  CHECK_OK(ctx, wear_mesh_create(ctx, &m2));
  CHECK(m && m2);
  if (!m || !m2)
    return;
  CHECK(wear_mesh_node_count(m) == 0 && wear_mesh_tet_count(m) == 0);
  CHECK(wear_mesh_tri_count(m) == 0 && wear_mesh_nodes_per_tet(m) == 4);
  CHECK(wear_mesh_generation(m) != 0 && wear_mesh_generation(m) != wear_mesh_generation(m2));

  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const int64_t tet[] = {0, 1, 2, 3};
  uint64_t g0 = wear_mesh_generation(m);
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 4, xyz));
  uint64_t g1 = wear_mesh_generation(m);
  CHECK(g1 != g0);
  CHECK_OK(ctx, wear_mesh_set_tets(m, 1, 4, tet));
  CHECK(wear_mesh_generation(m) != g1);
  CHECK(wear_mesh_nodes(m) != xyz && wear_mesh_nodes(m)[3] == 1); /* copied */
  double vol = 0;
  CHECK_OK(ctx, wear_mesh_volume(m, &vol));
  CHECK_CLOSE(vol, 1.0 / 6, 1e-16, "unit corner tet, round-off only");

  int32_t a = -1, b = -1, c = -1;
  CHECK_OK(ctx, wear_mesh_add_region(m, "tip", &a));
  CHECK_OK(ctx, wear_mesh_add_region(m, "body", &b));
  CHECK_OK(ctx, wear_mesh_add_region(m, "tip", &c));
  CHECK(a == 0 && b == 1 && c == 0 && wear_mesh_region_count(m) == 2);
  CHECK(strcmp(wear_mesh_region_name(m, 1), "body") == 0);
  CHECK(wear_mesh_region_name(m, 2) == NULL && wear_mesh_region_name(m, -1) == NULL);
  CHECK_OK(ctx, wear_mesh_region_id(m, "body", &c));
  CHECK(c == 1);
  CHECK_FAILS(ctx, wear_mesh_region_id(m, "bdy", &c), WEAR_ERR_KEY, "did you mean 'body'");
  char longname[WEAR_NAME_MAX + 1];
  memset(longname, 'a', WEAR_NAME_MAX);
  longname[WEAR_NAME_MAX] = 0;
  CHECK_FAILS(ctx, wear_mesh_add_region(m, longname, &c), WEAR_ERR_ARGUMENT, "at most 63");
  longname[WEAR_NAME_MAX - 1] = 0; /* 63 characters: the longest allowed */
  CHECK_OK(ctx, wear_mesh_add_region(m, longname, &c));
  CHECK(c == 2 && strcmp(wear_mesh_region_name(m, 2), longname) == 0);

  const int64_t tris[] = {1, 2, 3, 0, 2, 1};
  const int32_t reg[] = {0, 1};
  uint64_t g2 = wear_mesh_generation(m);
  CHECK_OK(ctx, wear_mesh_set_boundary(m, 2, tris, reg));
  CHECK(wear_mesh_tri_count(m) == 2 && wear_mesh_tri_regions(m)[1] == 1);
  CHECK(wear_mesh_generation(m) != g2);
  double area = 0;
  CHECK_OK(ctx, wear_mesh_area(m, 1, &area));
  CHECK_CLOSE(area, 0.5, 1e-16, "unit right triangle in z = 0, round-off only");
  CHECK_OK(ctx, wear_mesh_area(m, -1, &area));
  CHECK_CLOSE(area, 0.5 + sqrt(3.0) / 2, 1e-15, "plus the equilateral face of side sqrt 2");
  CHECK_FAILS(ctx, wear_mesh_area(m, 3, &area), WEAR_ERR_KEY, "region id 3");

  wear_mesh_destroy(&m);
  CHECK(m == NULL);
  wear_mesh_destroy(&m); /* NULL-safe */
  wear_mesh_destroy(NULL);
  wear_mesh_destroy(&m2);

  /* The mesh holds a counted reference: destroying the context first is allowed. */
  WearCtx *c2 = NULL;
  CHECK(wear_ctx_create(&c2) == WEAR_OK);
  CHECK_OK(c2, wear_mesh_create(c2, &m));
  wear_ctx_destroy(&c2);
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 4, xyz));
  wear_mesh_destroy(&m);
}

static void test_set_validation(void) {
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_create(ctx, &m));
  if (!m)
    return;
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 4, xyz));
  const int64_t bad[] = {0, 1, 2, 3, 0, 1, 9, 3};
  CHECK_FAILS(ctx, wear_mesh_set_tets(m, 2, 4, bad), WEAR_ERR_MESH,
              "tet 1 (position 2): node index 9 is outside [0, 4)");
  CHECK(wear_mesh_tet_count(m) == 0); /* left unchanged */
  const int64_t neg[] = {0, 1, -1, 3};
  CHECK_FAILS(ctx, wear_mesh_set_tets(m, 1, 4, neg), WEAR_ERR_MESH,
              "tet 0 (position 2): node index -1");
  CHECK_FAILS(ctx, wear_mesh_set_tets(m, 1, 5, bad), WEAR_ERR_RANGE, "nodes_per_tet = 5");
  CHECK_FAILS(ctx, wear_mesh_set_tets(m, -1, 4, bad), WEAR_ERR_RANGE, "ntets = -1");
  CHECK_FAILS(ctx, wear_mesh_set_nodes(m, -2, xyz), WEAR_ERR_RANGE, "nnodes = -2");
  const double nan_xyz[] = {0, 0, NAN};
  CHECK_FAILS(ctx, wear_mesh_set_nodes(m, 1, nan_xyz), WEAR_ERR_RANGE, "node 0 z = nan");
  CHECK(wear_mesh_node_count(m) == 4);
  const int64_t tri[] = {0, 1, 2};
  int32_t reg = 0;
  CHECK_FAILS(ctx, wear_mesh_set_boundary(m, 1, tri, &reg), WEAR_ERR_KEY, "0 regions");
  CHECK_OK(ctx, wear_mesh_add_region(m, "all", NULL));
  CHECK_OK(ctx, wear_mesh_set_boundary(m, 1, tri, &reg));
  reg = 1;
  CHECK_FAILS(ctx, wear_mesh_set_boundary(m, 1, tri, &reg), WEAR_ERR_KEY, "region = 1");
  const int64_t badtri[] = {0, 4, 2};
  CHECK_FAILS(ctx, wear_mesh_set_boundary(m, 1, badtri, NULL), WEAR_ERR_MESH,
              "boundary tri 0 (position 1): node index 4");

  /* A 10-node tet is validated on all 10 indices. */
  const int64_t q10[] = {0, 1, 2, 3, 0, 0, 0, 0, 0, 4};
  CHECK_FAILS(ctx, wear_mesh_set_tets(m, 1, 10, q10), WEAR_ERR_MESH,
              "tet 0 (position 9): node index 4");

  /* Shrinking the nodes under existing tets is caught before any reader dereferences them. */
  const int64_t tet[] = {0, 1, 2, 3};
  CHECK_OK(ctx, wear_mesh_set_tets(m, 1, 4, tet));
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 3, xyz));
  double v = 0;
  CHECK_FAILS(ctx, wear_mesh_volume(m, &v), WEAR_ERR_MESH,
              "tet 0 (position 3): node index 3 is outside [0, 3)");
  CHECK_FAILS(ctx, wear_mesh_check(m), WEAR_ERR_MESH,
              "tet 0 (position 3): node index 3 is outside [0, 3)");
  wear_mesh_destroy(&m);
}

static void test_bad_elements(void) {
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_create(ctx, &m));
  if (!m)
    return;
  /* Tet 0 positive, tet 1 the same with two nodes swapped. */
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0};
  const int64_t tets[] = {0, 1, 2, 3, 0, 2, 1, 3};
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 5, xyz));
  CHECK_OK(ctx, wear_mesh_set_tets(m, 2, 4, tets));
  CHECK_FAILS(ctx, wear_mesh_check(m), WEAR_ERR_MESH, "tet 1 is inverted");
  CHECK_FAILS(ctx, wear_mesh_check(m), WEAR_ERR_MESH, "nodes 0 2 1 3");
  WearMeshQuality q;
  CHECK_OK(ctx, wear_mesh_quality(m, &q));
  CHECK(q.ntets == 2 && q.ninverted == 1 && q.ndegenerate == 0);
  CHECK_CLOSE(q.min_volume, -1.0 / 6, 1e-16, "unit corner tet, round-off only");
  CHECK_CLOSE(q.max_volume, 1.0 / 6, 1e-16, "unit corner tet, round-off only");

  /* Nodes 0 1 2 4 all lie in z = 0. */
  const int64_t flat[] = {0, 1, 2, 3, 0, 1, 4, 2};
  CHECK_OK(ctx, wear_mesh_set_tets(m, 2, 4, flat));
  CHECK_FAILS(ctx, wear_mesh_check(m), WEAR_ERR_MESH, "tet 1 is degenerate");
  CHECK_OK(ctx, wear_mesh_quality(m, &q));
  CHECK(q.ninverted == 0 && q.ndegenerate == 1);

  /* Three tets on one face: not a manifold, so no boundary can be extracted. */
  const double xyz3[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 1, 1, 1};
  const int64_t fan[] = {0, 1, 2, 3, 0, 2, 1, 4, 0, 1, 2, 5};
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 6, xyz3));
  CHECK_OK(ctx, wear_mesh_set_tets(m, 3, 4, fan));
  CHECK_FAILS(ctx, wear_mesh_extract_boundary(m), WEAR_ERR_MESH, "shared by 3 tets");
  wear_mesh_destroy(&m);
}

static void test_invalid_generators(void) {
  WearMesh *m = (WearMesh *)&m; /* must come back NULL */
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const int n[3] = {2, 2, 2}, n0[3] = {2, 0, 2};
  CHECK_FAILS(ctx, wear_mesh_cylinder(ctx, 0, 1, 2, 2, 1, &m), WEAR_ERR_RANGE,
              "cylinder radius = 0 m: must be > 0 m");
  CHECK(m == NULL);
  CHECK_FAILS(ctx, wear_mesh_cylinder(ctx, -1, 1, 2, 2, 1, &m), WEAR_ERR_RANGE,
              "cylinder radius = -1 m: must be > 0 m");
  CHECK_FAILS(ctx, wear_mesh_cylinder(ctx, 1, 0, 2, 2, 1, &m), WEAR_ERR_RANGE,
              "cylinder length = 0 m: must be > 0 m");
  CHECK_FAILS(ctx, wear_mesh_cylinder(ctx, 1, 1, 0, 2, 1, &m), WEAR_ERR_RANGE,
              "cylinder nr = 0: must be >= 1");
  CHECK_FAILS(ctx, wear_mesh_cylinder(ctx, 1, 1, 2, 0, 1, &m), WEAR_ERR_RANGE,
              "cylinder nz = 0: must be >= 1");
  CHECK_FAILS(ctx, wear_mesh_cylinder(ctx, 1, 1, 2, 2, 3, &m), WEAR_ERR_RANGE,
              "cylinder order = 3: must be 1");
  CHECK_FAILS(ctx, wear_mesh_box(ctx, lo, hi, n0, 1, &m), WEAR_ERR_RANGE,
              "box n[1] = 0: must be >= 1");
  CHECK_FAILS(ctx, wear_mesh_box(ctx, lo, hi, n, 3, &m), WEAR_ERR_RANGE,
              "box order = 3: must be 1");
  CHECK_FAILS(ctx, wear_mesh_box(ctx, lo, hi, n, 0, &m), WEAR_ERR_RANGE, "box order = 0");
  const double hi_bad[3] = {1, 1, 0};
  CHECK_FAILS(ctx, wear_mesh_box(ctx, lo, hi_bad, n, 1, &m), WEAR_ERR_RANGE,
              "box lo[2] = 0 m, hi[2] = 0 m: must have lo < hi");
  CHECK(m == NULL);
}

/* ---- box ------------------------------------------------------------------------------------ */
static void test_box(void) {
  const double lo[3] = {-1, 0.5, 2}, hi[3] = {2, 1.25, 3.5};
  const int n[3] = {3, 4, 5};
  const double len[3] = {3, 0.75, 1.5};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  if (!m)
    return;
  CHECK(wear_mesh_node_count(m) == 4 * 5 * 6);
  CHECK(wear_mesh_tet_count(m) == 6 * 3 * 4 * 5);
  CHECK(wear_mesh_tri_count(m) == 4 * (4 * 5 + 5 * 3 + 3 * 4));
  CHECK(wear_mesh_region_count(m) == 6);
  CHECK_OK(ctx, wear_mesh_check(m));

  double vol = 0, exact = len[0] * len[1] * len[2];
  CHECK_OK(ctx, wear_mesh_volume(m, &vol));
  CHECK_CLOSE(vol, exact, 1e-12 * exact, "box tets tile it exactly: round-off only");
  CHECK_CLOSE(enclosed_volume(m), exact, 1e-12 * exact,
              "divergence theorem on the boundary: exact only if every normal is outward");

  static const char *const names[6] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  double total_exact = 0;
  for (int r = 0; r < 6; r++) {
    int a = r / 2;
    double fa = len[(a + 1) % 3] * len[(a + 2) % 3];
    total_exact += fa;
    CHECK(strcmp(wear_mesh_region_name(m, r), names[r]) == 0);
    CHECK_CLOSE(region_area(m, names[r]), fa, 1e-12 * fa, "flat face: round-off only");
  }
  double total = 0;
  CHECK_OK(ctx, wear_mesh_area(m, -1, &total));
  CHECK_CLOSE(total, total_exact, 1e-12 * total_exact, "box surface: round-off only");

  /* Each triangle lies on its region's plane with a unit outward normal. */
  const double *x = wear_mesh_nodes(m);
  const int64_t *tris = wear_mesh_tris(m);
  const int32_t *reg = wear_mesh_tri_regions(m);
  int bad_normals = 0;
  for (int64_t t = 0; t < wear_mesh_tri_count(m); t++) {
    int a = reg[t] / 2;
    double sign = reg[t] % 2 ? 1 : -1, plane = reg[t] % 2 ? hi[a] : lo[a];
    const double *p0 = x + 3 * tris[3 * t], *p1 = x + 3 * tris[3 * t + 1];
    const double *p2 = x + 3 * tris[3 * t + 2];
    double u[3], v[3];
    for (int c = 0; c < 3; c++) {
      u[c] = p1[c] - p0[c];
      v[c] = p2[c] - p0[c];
    }
    double nrm[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                     u[0] * v[1] - u[1] * v[0]};
    double nlen = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (!(fabs(sign * nrm[a] / nlen - 1) <= 1e-12) || p0[a] != plane || p1[a] != plane ||
        p2[a] != plane)
      bad_normals++;
  }
  CHECK(bad_normals == 0);

  int64_t euler = 0;
  CHECK(boundary_closed(m, &euler));
  CHECK(euler == 2); /* a sphere */

  WearMeshQuality q;
  CHECK_OK(ctx, wear_mesh_quality(m, &q));
  CHECK(q.ntets == wear_mesh_tet_count(m) && q.ninverted == 0 && q.ndegenerate == 0);
  CHECK(q.min_volume > 0);

  /* The same boundary from the tets alone. */
  WearMesh *e = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &e));
  if (e) {
    uint64_t g = wear_mesh_generation(e);
    CHECK_OK(ctx, wear_mesh_extract_boundary(e));
    CHECK(wear_mesh_generation(e) != g);
    CHECK(wear_mesh_tri_count(e) == wear_mesh_tri_count(m));
    CHECK(wear_mesh_region_count(e) == 1 && strcmp(wear_mesh_region_name(e, 0), "boundary") == 0);
    double ea = 0;
    CHECK_OK(ctx, wear_mesh_area(e, 0, &ea));
    CHECK_CLOSE(ea, total_exact, 1e-12 * total_exact, "same triangles: round-off only");
    CHECK_CLOSE(enclosed_volume(e), exact, 1e-12 * exact, "extracted faces point outward");
    CHECK(boundary_closed(e, &euler) && euler == 2);
    wear_mesh_destroy(&e);
  }
  wear_mesh_destroy(&m);
}

/* Every Kuhn tet of a cube is the orthoscheme with edges h, h, h, h sqrt2, h sqrt2, h sqrt3:
 * dihedral angles 3 x 90, 2 x 45 and 60 degrees, volume h^3 / 6, face areas h^2 (1 + sqrt2),
 * so aspect = sqrt3 (1 + sqrt2) / sqrt6 = 1 + 1/sqrt2. */
static void test_kuhn_quality(void) {
  const double lo[3] = {0, 0, 0}, hi[3] = {0.2, 0.3, 0.4};
  const int n[3] = {2, 3, 4};
  const double h = 0.1;
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  if (!m)
    return;
  WearMeshQuality q;
  CHECK_OK(ctx, wear_mesh_quality(m, &q));
  double aspect = 1 + 1 / sqrt(2.0);
  printf("kuhn cube tets: aspect %.15g (max), %.15g (mean), dihedral %.12g..%.12g deg\n",
         q.max_aspect_ratio, q.mean_aspect_ratio, q.min_dihedral_deg, q.max_dihedral_deg);
  CHECK_CLOSE(q.min_dihedral_deg, 45, 1e-9, "orthoscheme of a cube; node round-off ~1e-15");
  CHECK_CLOSE(q.max_dihedral_deg, 90, 1e-9, "orthoscheme of a cube; node round-off ~1e-15");
  CHECK_CLOSE(q.max_aspect_ratio, aspect, 1e-12, "all 6 tets congruent: round-off only");
  CHECK_CLOSE(q.mean_aspect_ratio, aspect, 1e-12, "all 6 tets congruent: round-off only");
  CHECK_CLOSE(q.min_volume, h * h * h / 6, 1e-12 * h * h * h, "h^3/6: round-off only");
  CHECK_CLOSE(q.max_volume, h * h * h / 6, 1e-12 * h * h * h, "h^3/6: round-off only");
  wear_mesh_destroy(&m);

  /* A regular tet: aspect 1, every dihedral acos(1/3). */
  const double xyz[] = {1, 1, 1, -1, 1, -1, 1, -1, -1, -1, -1, 1};
  const int64_t tet[] = {0, 1, 2, 3};
  CHECK_OK(ctx, wear_mesh_create(ctx, &m));
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 4, xyz));
  CHECK_OK(ctx, wear_mesh_set_tets(m, 1, 4, tet));
  CHECK_OK(ctx, wear_mesh_quality(m, &q));
  double dih = acos(1.0 / 3) * 180 / PI;
  CHECK_CLOSE(q.max_aspect_ratio, 1, 1e-14, "regular tet, definition of the ratio");
  CHECK_CLOSE(q.min_dihedral_deg, dih, 1e-12, "regular tet: acos(1/3), round-off only");
  CHECK_CLOSE(q.max_dihedral_deg, dih, 1e-12, "regular tet: acos(1/3), round-off only");
  CHECK_CLOSE(q.min_volume, 8.0 / 3, 1e-14, "cube of side 2 minus 4 corners of 4/3");
  wear_mesh_destroy(&m);
}

/* ---- quadratic ------------------------------------------------------------------------------ */
/* Midside nodes sit at their edge midpoints, nothing is orphaned, and the count is corners plus
 * unique edges; returns the number of midside nodes. */
static int64_t check_midside(WearMesh *m, int64_t ncorner) {
  static const int edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  const double *x = wear_mesh_nodes(m);
  const int64_t *tets = wear_mesh_tets(m);
  int64_t nt = wear_mesh_tet_count(m), nn = wear_mesh_node_count(m);
  int64_t off_mid = 0, bad_corner = 0;
  int64_t *mid = calloc((size_t)(6 * nt + 1), sizeof *mid);
  if (!mid)
    return -1;
  for (int64_t t = 0; t < nt; t++) {
    const int64_t *c = tets + 10 * t;
    for (int k = 0; k < 4; k++)
      bad_corner += c[k] >= ncorner;
    for (int e = 0; e < 6; e++) {
      int64_t v = c[4 + e];
      mid[6 * t + e] = v;
      const double *a = x + 3 * c[edge[e][0]], *b = x + 3 * c[edge[e][1]], *p = x + 3 * v;
      for (int k = 0; k < 3; k++)
        if (!(fabs(p[k] - 0.5 * (a[k] + b[k])) <= 1e-15 * (1 + fabs(p[k]))))
          off_mid++;
      off_mid += v < ncorner;
    }
  }
  CHECK(bad_corner == 0);
  CHECK(off_mid == 0);
  int64_t used = count_unique_i64(mid, 6 * nt);
  CHECK(used == nn - ncorner); /* every midside node is used */
  free(mid);
  return used;
}

static void test_quadratic(void) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 3};
  const int n[3] = {2, 3, 4};
  int64_t nx = n[0], ny = n[1], nz = n[2];
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 2, &m));
  if (!m)
    return;
  int64_t v = (nx + 1) * (ny + 1) * (nz + 1);
  /* Edges of a Kuhn grid: the axis edges, one diagonal per grid face, one per cell. */
  int64_t axis = nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1) + (nx + 1) * (ny + 1) * nz;
  int64_t faces = nx * ny * (nz + 1) + nx * (ny + 1) * nz + (nx + 1) * ny * nz;
  int64_t edges = axis + faces + nx * ny * nz;
  CHECK(wear_mesh_nodes_per_tet(m) == 10);
  CHECK(wear_mesh_node_count(m) == v + edges);
  CHECK(check_midside(m, v) == edges);
  /* Euler characteristic of the tet complex of a ball: V - E + F - T = 1. */
  int64_t t = wear_mesh_tet_count(m), f = (4 * t + wear_mesh_tri_count(m)) / 2;
  CHECK(v - edges + f - t == 1);
  const int64_t *tris = wear_mesh_tris(m);
  int64_t corner_only = 1;
  for (int64_t i = 0; i < 3 * wear_mesh_tri_count(m); i++)
    corner_only &= tris[i] < v;
  CHECK(corner_only);
  double vol = 0;
  CHECK_OK(ctx, wear_mesh_volume(m, &vol));
  CHECK_CLOSE(vol, 6, 6e-12, "straight-edged 10-node tets: corner volume is exact");
  CHECK_OK(ctx, wear_mesh_check(m));
  uint64_t g = wear_mesh_generation(m);
  CHECK_OK(ctx, wear_mesh_make_quadratic(m)); /* already quadratic: no change */
  CHECK(wear_mesh_node_count(m) == v + edges && wear_mesh_generation(m) == g);
  WearMesh *e = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 2, &e));
  if (e) {
    CHECK_OK(ctx, wear_mesh_extract_boundary(e)); /* from the corners of 10-node tets */
    CHECK(wear_mesh_tri_count(e) == wear_mesh_tri_count(m));
    wear_mesh_destroy(&e);
  }
  wear_mesh_destroy(&m);

  /* The quadratic cylinder: same Euler bookkeeping, edges counted from V - E + F - T = 1. */
  CHECK_OK(ctx, wear_mesh_cylinder(ctx, 1, 2, 3, 2, 1, &m));
  if (!m)
    return;
  v = wear_mesh_node_count(m);
  t = wear_mesh_tet_count(m);
  f = (4 * t + wear_mesh_tri_count(m)) / 2;
  edges = v + f - t - 1;
  wear_mesh_destroy(&m);
  CHECK_OK(ctx, wear_mesh_cylinder(ctx, 1, 2, 3, 2, 2, &m));
  if (!m)
    return;
  CHECK(wear_mesh_nodes_per_tet(m) == 10 && wear_mesh_node_count(m) == v + edges);
  CHECK(check_midside(m, v) == edges);
  wear_mesh_destroy(&m);
}

/* ---- cylinder ------------------------------------------------------------------------------- */
/* The mesh is a prism over a polygon inscribed in the circle: 8 nr sides of equal angle (the
 * rings of the square grid are spread evenly over the circle), so its volume and side area are
 * those of the regular polygon, and they approach pi R^2 L and 2 pi R L from below as h^2. */
static void test_cylinder(void) {
  const double R = 0.05, L = 0.1; /* nz = 2 nr: cells about as tall as wide */
  const int nrs[3] = {4, 8, 16};
  double err_v[3], err_s[3];
  for (int i = 0; i < 3; i++) {
    int nr = nrs[i];
    WearMesh *m = NULL;
    CHECK_OK(ctx, wear_mesh_cylinder(ctx, R, L, nr, 2 * nr, 1, &m));
    if (!m)
      return;
    int64_t ns = 2 * nr + 1, nsides = 8 * nr;
    CHECK(wear_mesh_node_count(m) == ns * ns * (2 * nr + 1));
    CHECK(wear_mesh_tet_count(m) == 6 * 4 * nr * nr * 2 * nr);
    CHECK_OK(ctx, wear_mesh_check(m));
    double polygon = 0.5 * nsides * R * R * sin(2 * PI / nsides);
    double perimeter = nsides * 2 * R * sin(PI / nsides);
    double vol = 0;
    CHECK_OK(ctx, wear_mesh_volume(m, &vol));
    CHECK_CLOSE(vol, polygon * L, 1e-12 * polygon * L, "prism over the polygon: round-off");
    CHECK_CLOSE(enclosed_volume(m), vol, 1e-12 * vol, "outward normals (divergence theorem)");
    double side = region_area(m, "side");
    CHECK_CLOSE(side, perimeter * L, 1e-12 * perimeter * L, "polygon prism side: round-off");
    CHECK_CLOSE(region_area(m, "bottom"), polygon, 1e-12 * polygon, "the polygon: round-off");
    CHECK_CLOSE(region_area(m, "top"), polygon, 1e-12 * polygon, "the polygon: round-off");
    err_v[i] = PI * R * R * L - vol;
    err_s[i] = 2 * PI * R * L - side;
    CHECK(err_v[i] > 0 && err_s[i] > 0); /* inscribed: from below */

    /* Side nodes on the circle to the last bit or two of cos, sin and the radius product. */
    const double *x = wear_mesh_nodes(m);
    const int64_t *tris = wear_mesh_tris(m);
    const int32_t *reg = wear_mesh_tri_regions(m);
    double worst = 0;
    for (int64_t t = 0; t < wear_mesh_tri_count(m); t++)
      for (int k = 0; reg[t] == 0 && k < 3; k++) {
        const double *p = x + 3 * tris[3 * t + k];
        double d = fabs(hypot(p[0], p[1]) - R);
        worst = d > worst ? d : worst;
      }
    CHECK_CLOSE(worst, 0, 4e-16 * R, "side nodes on the circle: a few ulp of R");

    int64_t euler = 0;
    CHECK(boundary_closed(m, &euler));
    CHECK(euler == 2);
    WearMeshQuality q;
    CHECK_OK(ctx, wear_mesh_quality(m, &q));
    CHECK(q.ninverted == 0 && q.ndegenerate == 0 && q.min_volume > 0);
    printf("cylinder nr = %2d, nz = 2 nr: volume error %.4e, side area error %.4e, dihedral "
           "%.1f..%.1f deg, aspect max %.3f mean %.3f\n",
           nr, err_v[i] / (PI * R * R * L), err_s[i] / (2 * PI * R * L), q.min_dihedral_deg,
           q.max_dihedral_deg, q.max_aspect_ratio, q.mean_aspect_ratio);
    /* Bounds, not analytic values: the map is the same at every scale, so refining must not
     * degrade the shapes (measured 32..121 degrees, aspect < 1.94 for nr 4..16, against
     * 45..90 and 1.71 for the Kuhn cube). */
    CHECK(q.min_dihedral_deg > 30 && q.max_dihedral_deg < 125 && q.max_aspect_ratio < 2.2);
    wear_mesh_destroy(&m);
  }
  for (int i = 0; i < 2; i++) {
    double pv = log2(err_v[i] / err_v[i + 1]), ps = log2(err_s[i] / err_s[i + 1]);
    printf("observed order nr %d -> %d: volume %.4f, side area %.4f\n", nrs[i], nrs[i + 1], pv,
           ps);
    CHECK(pv > 1.8 && pv < 2.2);
    CHECK(ps > 1.8 && ps < 2.2);
  }
}

int main(void) {
  CHECK(wear_ctx_create(&ctx) == WEAR_OK && ctx);
  if (!ctx)
    CHECK_DONE();
  test_lifecycle();
  test_set_validation();
  test_bad_elements();
  test_invalid_generators();
  test_box();
  test_kuhn_quality();
  test_quadratic();
  test_cylinder();
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
