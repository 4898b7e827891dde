/* Forces from a field on a WearSurface (the DEM's per-triangle contact forces on the tool),
 * through the scene API:
 *  - P1: a force of traction x area on every triangle of a surface made from the mesh's end
 *    face gives the traction's answer to round-off (the 3-node shape functions at the centroid
 *    are 1/3 each, the consistent loads of a uniform traction);
 *  - P2: one triangle's force goes to its 6-node face as -F/9 on the corners and 4F/9 on the
 *    midsides (the 6-node shape functions at the centroid), compared with that node field;
 *  - the resultant force and moment of the nodal loads equal those of the triangle forces at
 *    their centroids to round-off, on the curved 10-node faces of a ring (where the chord's
 *    centroid is off the face) and for a surface lying 0.05 mm off the boundary;
 *  - a translating surface maps like a still one, a rotating one after turning its forces back
 *    by the rotation at the scene's time (kept by the decay effect);
 *  - a triangle farther than surface_tolerance from the boundary, and a non-finite force, are
 *    refused with the triangle, the distance and the tolerance. */
#include "elastic_test.h"

static WearScene *bar(WearCtx *ctx, int mesh_order, WearEffect **e) {
  double lo[3] = {0, 0, 0}, hi[3] = {1.0, 0.1, 0.1};
  int n[3] = {6, 2, 2};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, mesh_order, &m));
  return test_scene(ctx, &m, e);
}

static void centroid(WearSurface *sf, int64_t t, double c[3]) {
  const double *X = wear_surface_nodes(sf);
  const int64_t *tri = wear_surface_tris(sf);
  for (int d = 0; d < 3; d++)
    c[d] = (X[3 * tri[3 * t] + d] + X[3 * tri[3 * t + 1] + d] + X[3 * tri[3 * t + 2] + d]) / 3;
}

static double tri_area(WearSurface *sf, int64_t t) {
  const double *X = wear_surface_nodes(sf);
  const int64_t *tri = wear_surface_tris(sf);
  const double *a = X + 3 * tri[3 * t], *b = X + 3 * tri[3 * t + 1], *c = X + 3 * tri[3 * t + 2];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1],
                                                                  c[2] - a[2]};
  return 0.5 * sqrt(pow(u[1] * w[2] - u[2] * w[1], 2) + pow(u[2] * w[0] - u[0] * w[2], 2) +
                    pow(u[0] * w[1] - u[1] * w[0], 2));
}

static double max_diff(const double *a, const double *b, int64_t n, double *scale) {
  double d = 0, s = 0;
  for (int64_t i = 0; i < n; i++) {
    d = fmax(d, fabs(a[i] - b[i]));
    s = fmax(s, fabs(b[i]));
  }
  *scale = s;
  return d;
}

/* P1: surface forces t x area on the end face against the traction t there. */
static void p1_equals_traction(WearCtx *ctx) {
  const double t[3] = {1e5, 2e5, -1e6}; /* Pa */
  double *u[2] = {NULL, NULL};
  int64_t nn = 0;
  for (int pass = 0; pass < 2; pass++) {
    WearEffect *e;
    WearScene *s = bar(ctx, 1, &e);
    wear_effect_set_int(e, "order", 1);
    wear_effect_set_string(e, "fixed", "xmin");
    if (pass == 0) {
      wear_effect_set_string(e, "traction", "xmax: 1e5, 2e5, -1e6");
    } else {
      WearSurface *sf;
      WearField *f;
      CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", "xmax", &sf));
      CHECK_OK(ctx, wear_scene_add_field(s, "contact_force", "N", WEAR_LOC_SURFACE, 3, "tool",
                                         &f));
      for (int64_t k = 0; k < wear_surface_tri_count(sf); k++)
        for (int d = 0; d < 3; d++)
          wear_field_data(f)[3 * k + d] = t[d] * tri_area(sf, k);
      wear_effect_set_string(e, "force_field", "contact_force");
      /* a surface made from the mesh lies on its boundary: accepted with no tolerance at all */
      wear_effect_set_real(e, "surface_tolerance", 0);
    }
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    nn = wear_mesh_node_count(wear_scene_mesh(s));
    u[pass] = malloc((size_t)nn * 3 * sizeof(double));
    memcpy(u[pass], test_field(s, "displacement"), (size_t)nn * 3 * sizeof(double));
    wear_scene_destroy(&s);
  }
  double scale, d = max_diff(u[1], u[0], 3 * nn, &scale);
  printf("P1 surface forces = traction x area: max displacement difference %.2e (relative)\n",
         d / scale);
  /* the same nodal loads summed in another order: round-off */
  CHECK(d <= 1e-12 * scale);
  free(u[0]);
  free(u[1]);
}

static int64_t node_at(WearMesh *m, const double p[3]) {
  int64_t v = test_nearest(m, p);
  const double *x = wear_mesh_nodes(m) + 3 * v;
  CHECK(fabs(x[0] - p[0]) + fabs(x[1] - p[1]) + fabs(x[2] - p[2]) < 1e-12);
  return v;
}

/* P2 (native 10-node mesh): one surface triangle's force against the node field of the 6-node
 * shape functions at the centroid. */
static void p2_shape_functions(WearCtx *ctx) {
  const double F[3] = {300, -200, -1000}; /* N */
  const int64_t pick = 3;                 /* a triangle of the end face */
  double *u[2] = {NULL, NULL};
  int64_t nn = 0;
  for (int pass = 0; pass < 2; pass++) {
    WearEffect *e;
    WearScene *s = bar(ctx, 2, &e);
    WearMesh *m = wear_scene_mesh(s);
    WearSurface *sf;
    WearField *f;
    CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", "xmax", &sf));
    if (pass == 0) {
      CHECK_OK(ctx, wear_scene_add_field(s, "contact_force", "N", WEAR_LOC_SURFACE, 3, "tool",
                                         &f));
      memcpy(wear_field_data(f) + 3 * pick, F, sizeof F);
    } else {
      CHECK_OK(ctx, wear_scene_add_field(s, "contact_force", "N", WEAR_LOC_NODE, 3, NULL, &f));
      const double *X = wear_surface_nodes(sf);
      const int64_t *tri = wear_surface_tris(sf) + 3 * pick;
      for (int k = 0; k < 3; k++) {
        const double *a = X + 3 * tri[k], *b = X + 3 * tri[(k + 1) % 3];
        double mid[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
        int64_t vc = node_at(m, a), vm = node_at(m, mid);
        for (int d = 0; d < 3; d++) {
          wear_field_data(f)[3 * vc + d] += -F[d] / 9; /* L (2L - 1) at L = 1/3 */
          wear_field_data(f)[3 * vm + d] += 4 * F[d] / 9; /* 4 L L' */
        }
      }
    }
    wear_effect_set_string(e, "fixed", "xmin");
    wear_effect_set_string(e, "force_field", "contact_force");
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    nn = wear_mesh_node_count(wear_scene_mesh(s));
    u[pass] = malloc((size_t)nn * 3 * sizeof(double));
    memcpy(u[pass], test_field(s, "displacement"), (size_t)nn * 3 * sizeof(double));
    wear_scene_destroy(&s);
  }
  double scale, d = max_diff(u[0], u[1], 3 * nn, &scale);
  printf("P2 surface force = 6-node shape functions at the centroid: max displacement "
         "difference %.2e (relative)\n", d / scale);
  CHECK(d <= 1e-12 * scale); /* the same nodal loads: round-off */
  free(u[0]);
  free(u[1]);
}

/* Quarter ring a <= r <= b (10-node, midside nodes on the true arcs), nr x nth x 1 cells. */
static WearMesh *ring(WearCtx *ctx, int nr, int nth) {
  double lo[3] = {0.1, 0, 0}, hi[3] = {0.2, M_PI / 2, 0.02};
  int n[3] = {nr, nth, 1};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 2, &m));
  int64_t nn = wear_mesh_node_count(m);
  double *x = malloc((size_t)nn * 3 * sizeof *x);
  const double *p = wear_mesh_nodes(m);
  for (int64_t v = 0; v < nn; v++) {
    x[3 * v] = p[3 * v] * cos(p[3 * v + 1]);
    x[3 * v + 1] = p[3 * v] * sin(p[3 * v + 1]);
    x[3 * v + 2] = p[3 * v + 2];
  }
  CHECK_OK(ctx, wear_mesh_set_nodes(m, nn, x));
  free(x);
  return m;
}

/* Resultant and moment of the nodal loads (series columns 13..18) against those of the
 * triangle forces at their reference centroids.  offset: the surface's nodes moved outward
 * along the radius (m); order: the effect's element order. */
static void conservation(WearCtx *ctx, int order, double offset) {
  WearMesh *m = ring(ctx, 2, 8);
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  WearSurface *sf;
  CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "bore", "xmin", &sf));
  if (offset != 0) { /* a copy of the bore surface off the boundary */
    int64_t n = wear_surface_node_count(sf), nt = wear_surface_tri_count(sf);
    double *X = malloc((size_t)n * 3 * sizeof *X);
    memcpy(X, wear_surface_nodes(sf), (size_t)n * 3 * sizeof *X);
    for (int64_t v = 0; v < n; v++) {
      double r = hypot(X[3 * v], X[3 * v + 1]);
      X[3 * v] *= 1 - offset / r; /* the bore is the inside: outward is towards the axis */
      X[3 * v + 1] *= 1 - offset / r;
    }
    CHECK_OK(ctx, wear_scene_add_surface(s, "near", n, X, nt, wear_surface_tris(sf), NULL, &sf));
    free(X);
  }
  WearField *f;
  CHECK_OK(ctx, wear_scene_add_field(s, "contact_force", "N", WEAR_LOC_SURFACE, 3,
                                     wear_surface_name(sf), &f));
  double want[6] = {0}, fsum = 0, msum = 0;
  for (int64_t k = 0; k < wear_surface_tri_count(sf); k++) {
    double *F = wear_field_data(f) + 3 * k, c[3];
    F[0] = 1e3 * sin(1.0 + k);
    F[1] = 1e3 * cos(2.0 * k);
    F[2] = 300.0 * (k % 3) - 250;
    centroid(sf, k, c);
    want[0] += F[0];
    want[1] += F[1];
    want[2] += F[2];
    want[3] += c[1] * F[2] - c[2] * F[1];
    want[4] += c[2] * F[0] - c[0] * F[2];
    want[5] += c[0] * F[1] - c[1] * F[0];
    double fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    fsum += fn;
    msum += fn * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
  wear_effect_set_int(e, "order", order);
  wear_effect_set_string(e, "fixed", "ymin");
  wear_effect_set_string(e, "force_field", "contact_force");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  const double *data;
  int64_t nrows;
  int ncols;
  const char *cols;
  CHECK_OK(ctx, wear_scene_series(s, "elastic", &nrows, &ncols, &data, &cols));
  CHECK(ncols == 19 && strstr(cols, "field_moment_z[N m]") != NULL);
  double ef = 0, em = 0;
  for (int d = 0; d < 3; d++) {
    ef = fmax(ef, fabs(data[13 + d] - want[d]));
    em = fmax(em, fabs(data[16 + d] - want[3 + d]));
  }
  printf("P%d ring bore, surface %g m off: resultant error %.2e, moment error %.2e (relative "
         "to sum |F|, sum |c||F|)\n", order, offset, ef / fsum, em / msum);
  /* exact by construction: round-off of sums over ~50 triangles and ~200 nodes */
  CHECK(ef <= 1e-13 * fsum);
  CHECK(em <= 1e-13 * msum);
  wear_scene_destroy(&s);
}

/* The same world-frame forces on a translating surface, and on a surface turned 90 degrees
 * about z at the scene's time (1 s of the decay effect at omega = pi/2 rad/s), against the
 * still surface with the reference-frame forces. */
static void motion(WearCtx *ctx) {
  const double Fref[3] = {400, -700, -1000}; /* N on every triangle, reference frame */
  double *u[3] = {NULL, NULL, NULL};
  int64_t nn = 0;
  for (int pass = 0; pass < 3; pass++) {
    WearEffect *e, *clock;
    WearScene *s = NULL;
    WearMesh *m = NULL;
    double lo[3] = {0, 0, 0}, hi[3] = {1.0, 0.1, 0.1};
    int n[3] = {6, 2, 2};
    CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
    CHECK_OK(ctx, wear_scene_create(ctx, &s));
    CHECK_OK(ctx, wear_scene_set_mesh(s, &m));
    WearField *temp, *f;
    CHECK_OK(ctx, wear_scene_add_field(s, "temperature", "K", WEAR_LOC_NODE, 1, NULL, &temp));
    CHECK_OK(ctx, wear_scene_add_effect(s, "clock", "decay", &clock));
    wear_effect_set_real(clock, "dt", 1.0);
    CHECK_OK(ctx, wear_scene_add_effect(s, "elastic", "elastic", &e));
    WearSurface *sf;
    CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", "xmax,zmax", &sf));
    double F[3] = {Fref[0], Fref[1], Fref[2]};
    if (pass == 1) {
      double v[3] = {-2.0, 0, 0.1};
      CHECK_OK(ctx, wear_surface_set_motion(sf, v, NULL, NULL));
    } else if (pass == 2) {
      double w[3] = {0, 0, M_PI / 2}, o[3] = {0.5, 0.05, 0};
      CHECK_OK(ctx, wear_surface_set_motion(sf, NULL, w, o));
      F[0] = -Fref[1]; /* R(90 deg about z) Fref: the force as the DEM sees it */
      F[1] = Fref[0];
    }
    CHECK_OK(ctx, wear_scene_add_field(s, "contact_force", "N", WEAR_LOC_SURFACE, 3, "tool", &f));
    for (int64_t k = 0; k < wear_surface_tri_count(sf); k++)
      memcpy(wear_field_data(f) + 3 * k, F, sizeof F);
    wear_effect_set_string(e, "fixed", "xmin");
    wear_effect_set_string(e, "force_field", "contact_force");
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    nn = wear_mesh_node_count(wear_scene_mesh(s));
    u[pass] = malloc((size_t)nn * 3 * sizeof(double));
    memcpy(u[pass], test_field(s, "displacement"), (size_t)nn * 3 * sizeof(double));
    wear_scene_destroy(&s);
  }
  double scale, d1 = max_diff(u[1], u[0], 3 * nn, &scale), d2 = max_diff(u[2], u[0], 3 * nn,
                                                                          &scale);
  printf("moving surface: translating %.2e, rotated 90 deg %.2e (max displacement difference, "
         "relative)\n", d1 / scale, d2 / scale);
  CHECK(d1 <= 1e-14 * scale); /* the reference positions are used: identical loads */
  /* cos(pi/2) is 6e-17, not 0: round-off of the rotation */
  CHECK(d2 <= 1e-12 * scale);
  free(u[0]);
  free(u[1]);
  free(u[2]);
}

/* A triangle 1 cm off the boundary, and a NaN force. */
static void refusals(WearCtx *ctx) {
  for (int pass = 0; pass < 2; pass++) {
    WearEffect *e;
    WearScene *s = bar(ctx, 1, &e);
    WearSurface *sf;
    if (pass == 0) {
      const double X[9] = {1.01, 0.02, 0.02, 1.01, 0.08, 0.02, 1.01, 0.02, 0.08};
      const int64_t tri[3] = {0, 1, 2};
      CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 3, X, 1, tri, NULL, &sf));
    } else {
      CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", "xmax", &sf));
    }
    WearField *f;
    CHECK_OK(ctx, wear_scene_add_field(s, "contact_force", "N", WEAR_LOC_SURFACE, 3, "tool", &f));
    wear_field_data(f)[2] = pass ? NAN : -100;
    wear_effect_set_string(e, "fixed", "xmin");
    wear_effect_set_string(e, "force_field", "contact_force");
    CHECK_OK(ctx, wear_scene_setup(s));
    if (pass == 0)
      CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_MESH,
                  "triangle 0 of surface 'tool' (centroid 1.01, 0.04, 0.04 m in the reference "
                  "frame) is 0.01 m from the mesh boundary");
    else
      CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_RANGE,
                  "triangle 0 of surface 'tool' has force (0, 0, nan) N: must be finite");
    printf("refused: %s\n", wear_ctx_last_error(ctx));
    if (pass == 0)
      CHECK(strstr(wear_ctx_last_error(ctx), "surface_tolerance = 0.0001 m") != NULL);
    wear_scene_destroy(&s);
  }
}

int main(void) {
  WearCtx *ctx = test_ctx();
  CHECK(ctx != NULL);
  p1_equals_traction(ctx);
  p2_shape_functions(ctx);
  conservation(ctx, 2, 0);
  conservation(ctx, 1, 0);
  conservation(ctx, 2, 5e-5);
  motion(ctx);
  refusals(ctx);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
