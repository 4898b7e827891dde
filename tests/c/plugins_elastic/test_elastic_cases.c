/* Hard cases and bad inputs of the elastic effect, through the scene API: every bad parameter
 * is rejected at setup with key, value, range and unit; an unconstrained body and a detached
 * part stop with a clear error (never a garbage answer); a stiffness contrast of 1e3 between
 * zones is exact where the closed form is; elements of aspect ratio ~100 warn with the metric;
 * the factorisation is reused for new loads; body force, face and midside nodal forces give their
 * exact or equivalent answers; hardness (node or element field) gives the safety factor through
 * Pavlina & Van Tyne. */
#include "elastic_test.h"

static WearScene *bar(WearCtx *ctx, const int n[3], int order, WearEffect **e) {
  double lo[3] = {0, 0, 0}, hi[3] = {1.0, 0.1, 0.1};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, order, &m));
  return test_scene(ctx, &m, e);
}

static void bad_input(WearCtx *ctx, const char *key, const char *value, double real, int status,
                      const char *text) {
  int n[3] = {2, 1, 1};
  WearEffect *e;
  WearScene *s = bar(ctx, n, 1, &e);
  if (strcmp(key, "fixed") != 0 && strcmp(key, "displacement") != 0)
    wear_effect_set_string(e, "fixed", "xmin");
  if (value)
    wear_effect_set_string(e, key, value);
  else
    wear_effect_set_real(e, key, real);
  CHECK_FAILS(ctx, wear_scene_setup(s), status, text);
  printf("%s rejected: %s\n", key, wear_ctx_last_error(ctx));
  wear_scene_destroy(&s);
}

static void bad_inputs(WearCtx *ctx) {
  bad_input(ctx, "nu", NULL, 0.5, WEAR_ERR_RANGE, "nu = 0.5 1 is out of range: allowed (-1, 0.5)");
  bad_input(ctx, "nu", NULL, 0.7, WEAR_ERR_RANGE, "nu = 0.7 1 is out of range");
  bad_input(ctx, "nu", NULL, -1, WEAR_ERR_RANGE, "nu = -1 1 is out of range: allowed (-1, 0.5)");
  bad_input(ctx, "E", NULL, 0, WEAR_ERR_RANGE, "E = 0 Pa is out of range: allowed (0, 1e+13] Pa");
  bad_input(ctx, "E", NULL, -2e11, WEAR_ERR_RANGE, "E = -2e+11 Pa is out of range");
  bad_input(ctx, "traction", "tip: 0, 0, -1e6", 0, WEAR_ERR_KEY,
            "the mesh has no boundary region 'tip'");
  bad_input(ctx, "fixed", "mount", 0, WEAR_ERR_KEY, "no boundary region 'mount'");
  bad_input(ctx, "fixed", "", 0, WEAR_ERR_ARGUMENT, "no fixed region");
  bad_input(ctx, "traction", "xmax: 0, 0", 0, WEAR_ERR_ARGUMENT, "three finite numbers");
  bad_input(ctx, "zones", "0,0,0, 1,1,1: E=-5", 0, WEAR_ERR_RANGE,
            "zones: E = -5 Pa is out of range: allowed (0, 1e+13] Pa");
  bad_input(ctx, "zones", "0,0,0, 1,1,1: E=6e11, nu=0.5", 0, WEAR_ERR_RANGE,
            "zones: nu = 0.5 1 is out of range: allowed (-1, 0.5) 1");
  bad_input(ctx, "displacement", "xmin: w=0", 0, WEAR_ERR_ARGUMENT, "component 'w=0'");
  bad_input(ctx, "order", NULL, 3, WEAR_ERR_RANGE, "order = 3");
}

/* Constraints that leave rigid-body motions free. */
static void unconstrained(WearCtx *ctx) {
  int n[3] = {4, 1, 1};
  WearEffect *e;
  WearScene *s = bar(ctx, n, 1, &e);
  wear_effect_set_string(e, "displacement", "zmin: z=0");
  wear_effect_set_string(e, "traction", "xmax: 0, 0, -1e6");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_SOLVER, "3 rigid-body motions free");
  printf("unconstrained: %s\n", wear_ctx_last_error(ctx));
  CHECK(strstr(wear_ctx_last_error(ctx), "translation x") != NULL);
  CHECK(strstr(wear_ctx_last_error(ctx), "rotation about z") != NULL);
  wear_scene_destroy(&s);
}

/* Two boxes that do not touch; only the first is clamped: globally held, but the second part
 * floats, which only the factorisation can see.  The error names a node of the second box. */
static void detached(WearCtx *ctx, int order) {
  double lo1[3] = {0, 0, 0}, hi1[3] = {1, 0.1, 0.1}, lo2[3] = {2, 0, 0}, hi2[3] = {3, 0.1, 0.1};
  int n[3] = {4, 1, 1};
  WearMesh *a = NULL, *b = NULL, *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo1, hi1, n, order, &a));
  CHECK_OK(ctx, wear_mesh_box(ctx, lo2, hi2, n, order, &b));
  int64_t na = wear_mesh_node_count(a), nb = wear_mesh_node_count(b);
  int64_t ta = wear_mesh_tet_count(a), tb = wear_mesh_tet_count(b);
  int64_t fa = wear_mesh_tri_count(a), fb = wear_mesh_tri_count(b);
  int npt = wear_mesh_nodes_per_tet(a);
  double *xyz = malloc((size_t)(na + nb) * 3 * sizeof *xyz);
  int64_t *tets = malloc((size_t)(ta + tb) * npt * sizeof *tets);
  int64_t *tris = malloc((size_t)(fa + fb) * 3 * sizeof *tris);
  int32_t *reg = malloc((size_t)(fa + fb) * sizeof *reg);
  memcpy(xyz, wear_mesh_nodes(a), (size_t)na * 3 * sizeof *xyz);
  memcpy(xyz + 3 * na, wear_mesh_nodes(b), (size_t)nb * 3 * sizeof *xyz);
  for (int64_t k = 0; k < ta * npt; k++)
    tets[k] = wear_mesh_tets(a)[k];
  for (int64_t k = 0; k < tb * npt; k++)
    tets[ta * npt + k] = wear_mesh_tets(b)[k] + na;
  int32_t xmin_a;
  CHECK_OK(ctx, wear_mesh_region_id(a, "xmin", &xmin_a));
  for (int64_t f = 0; f < fa; f++) {
    for (int c = 0; c < 3; c++)
      tris[3 * f + c] = wear_mesh_tris(a)[3 * f + c];
    reg[f] = wear_mesh_tri_regions(a)[f] == xmin_a ? 0 : 1;
  }
  for (int64_t f = 0; f < fb; f++) {
    for (int c = 0; c < 3; c++)
      tris[3 * (fa + f) + c] = wear_mesh_tris(b)[3 * f + c] + na;
    reg[fa + f] = 1;
  }
  int32_t id;
  CHECK_OK(ctx, wear_mesh_create(ctx, &m));
  CHECK_OK(ctx, wear_mesh_add_region(m, "clamp", &id));
  CHECK_OK(ctx, wear_mesh_add_region(m, "free", &id));
  CHECK_OK(ctx, wear_mesh_set_nodes(m, na + nb, xyz));
  CHECK_OK(ctx, wear_mesh_set_tets(m, ta + tb, npt, tets));
  CHECK_OK(ctx, wear_mesh_set_boundary(m, fa + fb, tris, reg));
  free(xyz); free(tets); free(tris); free(reg);
  wear_mesh_destroy(&a);
  wear_mesh_destroy(&b);
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  wear_effect_set_int(e, "order", order);
  wear_effect_set_string(e, "fixed", "clamp");
  wear_effect_set_string(e, "body_force", "0, 0, -77000");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_SOLVER, "not positive definite");
  const char *msg = wear_ctx_last_error(ctx), *at = strstr(msg, "node ");
  long long node = at ? atoll(at + 5) : -1;
  printf("detached part (P%d): %s\n", order, msg);
  CHECK(node >= na && node < na + nb); /* a node of the floating box */
  const double *u = test_field(s, "displacement");
  CHECK(u != NULL);
  wear_scene_destroy(&s);
}

/* A bar of two zones, E and 1e3 E, in tension with nu = 0: the closed form is piecewise linear,
 * which the elements reproduce exactly when the interface is a mesh plane. */
static void contrast(WearCtx *ctx, int order) {
  int n[3] = {8, 2, 2};
  WearEffect *e;
  WearScene *s = bar(ctx, n, 1, &e);
  const double E1 = 210e6, E2 = 210e9, sx = 1e6;
  wear_effect_set_real(e, "E", E1);
  wear_effect_set_real(e, "nu", 0);
  wear_effect_set_int(e, "order", order);
  wear_effect_set_string(e, "zones", "0.5,-1,-1, 2,1,1: E=210e9, nu=0");
  wear_effect_set_string(e, "displacement", "xmin: x=0; ymin: y=0; zmin: z=0");
  wear_effect_set_string(e, "traction", "xmax: 1e6, 0, 0");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  WearMesh *m = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(m), *u = test_field(s, "displacement");
  const double *sig = test_field(s, "stress");
  double err = 0, serr = 0;
  for (int64_t v = 0; v < wear_mesh_node_count(m); v++) {
    double X = x[3 * v];
    double ex = X <= 0.5 ? sx * X / E1 : sx * 0.5 / E1 + sx * (X - 0.5) / E2;
    err = fmax(err, fabs(u[3 * v] - ex) / (sx * 0.5 / E1));
    serr = fmax(serr, fabs(sig[6 * v] - sx) / sx);
  }
  printf("contrast 1e3 (P%d): max displacement error %.2e, max stress error %.2e (relative)\n",
         order, err, serr);
  CHECK(err < 1e-9);
  CHECK(serr < 1e-8);
  wear_scene_destroy(&s);
}

static void aspect(WearCtx *ctx) {
  double lo[3] = {0, 0, 0}, hi[3] = {1.0, 0.008, 0.008}; /* aspect ratio about 100 */
  int n[3] = {1, 1, 1};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 2, &m));
  WearMeshQuality q;
  CHECK_OK(ctx, wear_mesh_quality(m, &q));
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  wear_effect_set_string(e, "fixed", "xmin");
  wear_effect_set_string(e, "traction", "xmax: 1e6, 0, 0");
  test_log_clear();
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  printf("aspect ratio %.1f: warnings %d: %s", q.max_aspect_ratio, test_log_warnings, test_log);
  CHECK(q.max_aspect_ratio > 95);
  CHECK(test_log_warnings == 1 && strstr(test_log, "max aspect ratio") != NULL);
  wear_scene_destroy(&s);
}

/* New loads reuse the factor: two steps with a changed force field, one factorisation; the
 * answer is linear in the load. */
static void reuse(WearCtx *ctx) {
  int n[3] = {6, 2, 2};
  WearEffect *e;
  WearScene *s = bar(ctx, n, 1, &e);
  WearField *f;
  CHECK_OK(ctx, wear_scene_add_field(s, "contact_force", "N", WEAR_LOC_NODE, 3, NULL, &f));
  WearMesh *m = wear_scene_mesh(s);
  double tip[3] = {1.0, 0.1, 0.1};
  int64_t vt = test_nearest(m, tip);
  wear_field_data(f)[3 * vt + 2] = -1000;
  wear_effect_set_string(e, "fixed", "xmin");
  wear_effect_set_string(e, "force_field", "contact_force");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  double u1 = test_field(s, "displacement")[3 * vt + 2];
  wear_field_data(f)[3 * vt + 2] = -3000;
  test_log_clear();
  CHECK_OK(ctx, wear_scene_step(s));
  double u2 = test_field(s, "displacement")[3 * vt + 2];
  printf("reuse: %s", test_log);
  CHECK(strstr(test_log, "analyses 1, factorisations 1, solves 2") != NULL);
  CHECK_CLOSE(u2 / u1, 3.0, 1e-12, "linear in the load");
  const double *data, *row;
  int64_t nrows;
  int ncols;
  const char *cols;
  CHECK_OK(ctx, wear_scene_series(s, "elastic", &nrows, &ncols, &data, &cols));
  CHECK(nrows == 2);
  row = data + ncols;
  printf("series %s\n  last row: factor %.3g s, solve %.3g s\n", cols, row[10], row[11]);
  wear_scene_destroy(&s);
}

/* A face force field (N per boundary triangle, e.g. contact forces) equal to traction x area
 * gives the traction's answer, P1 and P2. */
static void face_forces(WearCtx *ctx, int order) {
  double tip[2];
  for (int pass = 0; pass < 2; pass++) {
    int n[3] = {6, 2, 2};
    WearEffect *e;
    WearScene *s = bar(ctx, n, 1, &e);
    wear_effect_set_int(e, "order", order);
    wear_effect_set_string(e, "fixed", "xmin");
    if (pass == 0) {
      wear_effect_set_string(e, "traction", "xmax: 0, 2e5, -1e6");
    } else {
      WearField *f;
      CHECK_OK(ctx, wear_scene_add_field(s, "contact", "N", WEAR_LOC_FACE, 3, NULL, &f));
      WearMesh *m = wear_scene_mesh(s);
      int32_t xmax;
      CHECK_OK(ctx, wear_mesh_region_id(m, "xmax", &xmax));
      const int64_t *tr = wear_mesh_tris(m);
      const double *x = wear_mesh_nodes(m);
      for (int64_t t = 0; t < wear_mesh_tri_count(m); t++) {
        if (wear_mesh_tri_regions(m)[t] != xmax)
          continue;
        const double *a = x + 3 * tr[3 * t], *b = x + 3 * tr[3 * t + 1], *c = x + 3 * tr[3 * t + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double area = 0.5 * sqrt(pow(u[1] * w[2] - u[2] * w[1], 2) + pow(u[2] * w[0] - u[0] * w[2], 2) +
                                 pow(u[0] * w[1] - u[1] * w[0], 2));
        wear_field_data(f)[3 * t + 1] = 2e5 * area;
        wear_field_data(f)[3 * t + 2] = -1e6 * area;
      }
      wear_effect_set_string(e, "force_field", "contact");
    }
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    double p[3] = {1.0, 0.05, 0.05};
    tip[pass] = test_field(s, "displacement")[3 * test_nearest(wear_scene_mesh(s), p) + 2];
    wear_scene_destroy(&s);
  }
  CHECK_CLOSE(tip[1] / tip[0], 1.0, 1e-12, "same consistent nodal loads, round-off");
}

/* A column under its own weight, nu = 0, held at the bottom: u_z = -(b/E)(L z - z^2 / 2) is
 * quadratic, which P2 reproduces exactly at the nodes (consistent body-force loads). */
static void gravity(WearCtx *ctx) {
  double lo[3] = {0, 0, 0}, hi[3] = {0.1, 0.1, 1.0};
  int n[3] = {1, 1, 4};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  const double b = 7850 * 9.81, E = 210e9;
  char bf[64];
  snprintf(bf, sizeof bf, "0, 0, %.17g", -b);
  wear_effect_set_real(e, "nu", 0);
  wear_effect_set_string(e, "body_force", bf);
  wear_effect_set_string(e, "displacement", "zmin: z=0; xmin: x=0; ymin: y=0");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  WearMesh *sm = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(sm), *u = test_field(s, "displacement");
  double err = 0, ref = b / E * 0.5;
  for (int64_t v = 0; v < wear_mesh_node_count(sm); v++) {
    double z = x[3 * v + 2];
    err = fmax(err, fabs(u[3 * v + 2] + b / E * (z - 0.5 * z * z)) / ref);
  }
  printf("gravity column P2: max displacement error %.2e (relative)\n", err);
  CHECK(err < 1e-10);
  wear_scene_destroy(&s);
}

/* order 1 on a 10-node mesh: a force on a midside node acts as half on each end of its edge. */
static void midside_force(WearCtx *ctx) {
  double u[2];
  int64_t a = -1, b = -1, mid = -1;
  for (int pass = 0; pass < 2; pass++) {
    int n[3] = {4, 1, 1};
    WearEffect *e;
    WearScene *s = bar(ctx, n, 2, &e);
    WearMesh *m = wear_scene_mesh(s);
    if (pass == 0) { /* the first midside node on x = 1 */
      const int64_t *t = wear_mesh_tets(m);
      const double *x = wear_mesh_nodes(m);
      static const int ed[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
      for (int64_t k = 0; k < wear_mesh_tet_count(m) * 6 && mid < 0; k++) {
        int64_t mm = t[10 * (k / 6) + 4 + k % 6];
        if (fabs(x[3 * mm] - 1.0) < 1e-12 && fabs(x[3 * mm + 2] - 0.1) < 1e-12) {
          mid = mm;
          a = t[10 * (k / 6) + ed[k % 6][0]];
          b = t[10 * (k / 6) + ed[k % 6][1]];
        }
      }
    }
    WearField *f;
    CHECK_OK(ctx, wear_scene_add_field(s, "push", "N", WEAR_LOC_NODE, 3, NULL, &f));
    if (pass == 0) {
      wear_field_data(f)[3 * mid + 2] = -1000;
    } else {
      wear_field_data(f)[3 * a + 2] = -500;
      wear_field_data(f)[3 * b + 2] = -500;
    }
    wear_effect_set_int(e, "order", 1);
    wear_effect_set_string(e, "fixed", "xmin");
    wear_effect_set_string(e, "force_field", "push");
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    u[pass] = test_field(s, "displacement")[3 * a + 2];
    const double *data;
    int64_t nrows;
    int ncols;
    const char *cols;
    CHECK_OK(ctx, wear_scene_series(s, "elastic", &nrows, &ncols, &data, &cols));
    /* the resultant of the nodal loads (series field_force_z) is the 1 kN given, counted once */
    CHECK_CLOSE(data[15], -1000, 1e-9, "resultant of the moved midside force");
    wear_scene_destroy(&s);
  }
  CHECK(mid >= 0 && u[0] < 0);
  CHECK_CLOSE(u[0] / u[1], 1.0, 1e-12, "the same nodal loads");
}

/* Uniaxial 100 MPa with a 400 HV hardness field: yield (-90.7 + 2.876 * 400) MPa = 1059.7 MPa,
 * safety factor 10.597 everywhere; on nodes and on elements, P1 and P2. */
static void safety(WearCtx *ctx, const char *where, int order) {
  int n[3] = {4, 1, 1};
  WearEffect *e, *fill;
  WearScene *s = bar(ctx, n, order, &e);
  CHECK_OK(ctx, wear_scene_add_effect(s, "quench", "fill", &fill));
  wear_effect_set_string(fill, "location", where);
  wear_effect_set_string(fill, "field", "hardness");
  wear_effect_set_string(fill, "unit", "HV");
  wear_effect_set_real(fill, "value", 400);
  wear_effect_set_string(e, "hardness_field", "hardness");
  wear_effect_set_real(e, "nu", 0.25);
  wear_effect_set_string(e, "displacement", "xmin: x=0; ymin: y=0; zmin: z=0");
  wear_effect_set_string(e, "traction", "xmax: 100e6, 0, 0");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  const double *sf = test_field(s, "safety_factor"), *vm = test_field(s, "von_mises");
  const double *ps = test_field(s, "principal_stress");
  CHECK_CLOSE(vm[0], 100e6, 1e-6 * 100e6, "uniaxial: von Mises = sigma, round-off");
  CHECK_CLOSE(ps[0], 100e6, 1e-6 * 100e6, "largest principal stress");
  CHECK_CLOSE(ps[2], 0, 1e-6 * 100e6, "smallest principal stress");
  CHECK_CLOSE(sf[0], 1059.7 / 100, 1e-6, "Pavlina & Van Tyne at 400 HV");
  double sfmin = INFINITY, sfmax = 0;
  for (int64_t v = 0; v < wear_mesh_node_count(wear_scene_mesh(s)); v++) {
    sfmin = fmin(sfmin, sf[v]);
    sfmax = fmax(sfmax, sf[v]);
  }
  CHECK_CLOSE(sfmin, 10.597, 1e-6, "uniform state: every node");
  CHECK_CLOSE(sfmax, 10.597, 1e-6, "uniform state: every node");
  const double *data;
  int64_t nrows;
  int ncols;
  const char *cols;
  CHECK_OK(ctx, wear_scene_series(s, "elastic", &nrows, &ncols, &data, &cols));
  CHECK_CLOSE(data[0], 10.597, 1e-6, "worst point in the series");
  wear_scene_destroy(&s);
}

/* A carbide tip bonded to a steel body (E 600 against 210 GPa), the tip a material zone x >= 0.8
 * m or the same moduli as an element field, pulled by 100 MPa on its end: the bar in series.
 * With nu = 0 and free sides u(x) = sigma (min(x, 0.8) / E_steel + max(x - 0.8, 0) / E_carbide).
 * With the real Poisson ratios (0.3, 0.22) free sides would contract differently at the bond, so
 * the sides are held (confined: uniaxial strain), where the same form holds with the constrained
 * moduli M = E (1 - nu) / ((1 + nu)(1 - 2 nu)).  Both are piecewise linear, which P1 and P2
 * reproduce exactly when the bond is a mesh plane.  The zone's yield strength (3 GPa) gives the
 * tip's safety factor, the body's 700 MPa the rest, the bond nodes the weaker. */
static void carbide_tip(WearCtx *ctx, int order, int by_field, double nu_steel, double nu_tip) {
  int n[3] = {10, 2, 2};
  WearEffect *e;
  WearScene *s = bar(ctx, n, 1, &e);
  const double Es = 210e9, Ec = 600e9, sx = 100e6, L1 = 0.8;
  const int confined = nu_steel != 0 || nu_tip != 0;
  const double Ms = Es * (1 - nu_steel) / ((1 + nu_steel) * (1 - 2 * nu_steel));
  const double Mc = Ec * (1 - nu_tip) / ((1 + nu_tip) * (1 - 2 * nu_tip));
  char zones[128];
  snprintf(zones, sizeof zones, "0.8,-1,-1, 2,1,1: E=600e9, nu=%g, yield=3e9", nu_tip);
  wear_effect_set_real(e, "E", Es);
  wear_effect_set_real(e, "nu", nu_steel);
  wear_effect_set_real(e, "yield_strength", 700e6);
  wear_effect_set_int(e, "order", order);
  if (by_field) { /* the moduli per element, as a region-id field would give them */
    WearField *f;
    WearMesh *m = wear_scene_mesh(s);
    CHECK_OK(ctx, wear_scene_add_field(s, "modulus", "Pa", WEAR_LOC_ELEMENT, 1, NULL, &f));
    const double *x = wear_mesh_nodes(m);
    const int64_t *t = wear_mesh_tets(m);
    for (int64_t k = 0; k < wear_mesh_tet_count(m); k++) {
      double cx = 0;
      for (int c = 0; c < 4; c++)
        cx += 0.25 * x[3 * t[4 * k + c]];
      wear_field_data(f)[k] = cx > L1 ? Ec : Es;
    }
    wear_effect_set_string(e, "modulus_field", "modulus");
  } else {
    wear_effect_set_string(e, "zones", zones);
  }
  wear_effect_set_string(e, "displacement",
                         confined ? "xmin: x=0; ymin: y=0; ymax: y=0; zmin: z=0; zmax: z=0"
                                  : "xmin: x=0; ymin: y=0; zmin: z=0");
  wear_effect_set_string(e, "traction", "xmax: 100e6, 0, 0");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  WearMesh *m = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(m), *u = test_field(s, "displacement");
  const double *sf = test_field(s, "safety_factor");
  const double M1 = confined ? Ms : Es, M2 = confined ? Mc : Ec;
  const double utip = sx * L1 / M1 + sx * (1 - L1) / M2;
  double err = 0, sf_tip = INFINITY, sf_body = INFINITY, sf_bond = 0;
  for (int64_t v = 0; v < wear_mesh_node_count(m); v++) {
    double X = x[3 * v];
    double ex = X <= L1 ? sx * X / M1 : sx * L1 / M1 + sx * (X - L1) / M2;
    err = fmax(err, fabs(u[3 * v] - ex) / utip);
    err = fmax(err, (fabs(u[3 * v + 1]) + fabs(u[3 * v + 2])) * confined / utip);
    if (X > L1 + 1e-9 && X < 1 - 1e-9)
      sf_tip = fmin(sf_tip, sf[v]);
    else if (X < L1 - 1e-9 && X > 1e-9)
      sf_body = fmin(sf_body, sf[v]);
    else if (fabs(X - L1) < 1e-9)
      sf_bond = fmax(sf_bond, sf[v]);
  }
  printf("carbide tip (P%d, %s, nu %g/%g%s): max displacement error %.2e (relative to the tip's); "
         "safety factor tip %.4g, body %.4g, bond %.4g\n", order,
         by_field ? "modulus_field" : "zone", nu_steel, nu_tip, confined ? ", confined" : "",
         err, sf_tip, sf_body, sf_bond);
  CHECK(err < 1e-10); /* piecewise linear: exact up to round-off of the solve */
  if (!by_field && !confined) {
    /* uniaxial 100 MPa: von Mises 100 MPa; yields 3 GPa and 700 MPa (round-off of the
     * recovered stress, 1e-6 relative) */
    CHECK_CLOSE(sf_tip, 30.0, 30e-6, "carbide zone's yield 3 GPa / 100 MPa");
    CHECK_CLOSE(sf_body, 7.0, 7e-6, "body's yield_strength 700 MPa / 100 MPa");
    CHECK_CLOSE(sf_bond, 7.0, 7e-6, "a bond node takes the weaker neighbour");
  }
  wear_scene_destroy(&s);
}

int main(void) {
  WearCtx *ctx = test_ctx();
  CHECK(ctx != NULL);
  bad_inputs(ctx);
  unconstrained(ctx);
  detached(ctx, 1);
  detached(ctx, 2);
  contrast(ctx, 1);
  contrast(ctx, 2);
  carbide_tip(ctx, 1, 0, 0, 0);
  carbide_tip(ctx, 2, 0, 0, 0);
  carbide_tip(ctx, 2, 1, 0, 0);
  carbide_tip(ctx, 2, 0, 0.3, 0.22);
  carbide_tip(ctx, 1, 0, 0.3, 0.22);
  aspect(ctx);
  reuse(ctx);
  face_forces(ctx, 1);
  face_forces(ctx, 2);
  gravity(ctx);
  midside_force(ctx);
  safety(ctx, "node", 1);
  safety(ctx, "element", 1);
  safety(ctx, "element", 2);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
