/* Tests of the archard plugin through the public scene API: the contact fields a DEM window
 * would leave on the tool (contact_force_slip, normal_impulse per surface triangle) are
 * prescribed, the 'archard' effect wears the tool, and the worn shape is compared with the
 * closed forms of PHYSICS.md section 2.  One case per argument; deterministic. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "wear/wear.h"

#define HV 9.80665e6

static char log_text[16384];

static void log_fn(void *user, int level, const char *message) {
  (void)user;
  size_t used = strlen(log_text);
  if (level >= WEAR_LOG_INFO && used + strlen(message) + 2 < sizeof log_text)
    snprintf(log_text + used, sizeof log_text - used, "%s\n", message);
  if (getenv("ARCHARD_TEST_VERBOSE"))
    fprintf(stderr, "[log %d] %s\n", level, message);
}

typedef struct Case {
  WearCtx *ctx;
  WearScene *scene;
  WearSurface *surf;
  WearEffect *e;
  double lo[3], hi[3];
} Case;

/* A box tool [0,10]x[0,10]x[0,h] mm, n cells; the surface is the boundary of the scene's mesh
 * (from_mesh) or a free surface with the same triangles. */
static void make_case_clock(Case *c, double h, const int n[3], int from_mesh, double dt);
static void make_case(Case *c, double h, const int n[3], int from_mesh) {
  make_case_clock(c, h, n, from_mesh, 0);
}

/* dt > 0: a 'decay' effect before the wear effect advances the time clock by dt per step, as
 * a DEM window would. */
static void make_case_clock(Case *c, double h, const int n[3], int from_mesh, double dt) {
  memset(c, 0, sizeof *c);
  log_text[0] = '\0';
  CHECK_OK(NULL, wear_ctx_create(&c->ctx));
  wear_ctx_set_log(c->ctx, log_fn, NULL, WEAR_LOG_DEBUG);
  CHECK_OK(c->ctx, wear_scene_create(c->ctx, &c->scene));
  double lo[3] = {0, 0, 0}, hi[3] = {0.01, 0.01, h};
  memcpy(c->lo, lo, sizeof lo);
  memcpy(c->hi, hi, sizeof hi);
  WearMesh *m = NULL;
  CHECK_OK(c->ctx, wear_mesh_box(c->ctx, lo, hi, n, 1, &m));
  if (from_mesh) {
    CHECK_OK(c->ctx, wear_scene_set_mesh(c->scene, &m));
    CHECK_OK(c->ctx, wear_scene_surface_from_mesh(c->scene, "tool", NULL, &c->surf));
  } else {
    CHECK_OK(c->ctx, wear_scene_add_surface(c->scene, "tool", wear_mesh_node_count(m),
                                             wear_mesh_nodes(m), wear_mesh_tri_count(m),
                                             wear_mesh_tris(m), wear_mesh_tri_regions(m),
                                             &c->surf));
    wear_mesh_destroy(&m);
  }
  if (dt > 0) {
    WearField *tf;
    WearEffect *dec;
    CHECK_OK(c->ctx, wear_scene_add_field(c->scene, "temperature", "K", WEAR_LOC_PARTICLE, 1,
                                          NULL, &tf));
    CHECK_OK(c->ctx, wear_scene_add_effect(c->scene, "clock", "decay", &dec));
    CHECK_OK(c->ctx, wear_effect_set_real(dec, "dt", dt));
  }
  CHECK_OK(c->ctx, wear_scene_add_effect(c->scene, "archard", "archard", &c->e));
}

static void free_case(Case *c) {
  wear_scene_destroy(&c->scene);
  wear_ctx_destroy(&c->ctx);
}

static double tri_area(const double *x, const int64_t *v, double *centroid) {
  const double *a = x + 3 * v[0], *b = x + 3 * v[1], *cc = x + 3 * v[2];
  double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double ac[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
  double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                 ab[0] * ac[1] - ab[1] * ac[0]};
  for (int k = 0; centroid && k < 3; k++)
    centroid[k] = (a[k] + b[k] + cc[k]) / 3;
  return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* The contact fields of a DEM window of travel L and duration T on the triangles whose
 * centroid is on the top face (z = h): normal stress p(x) = p0 (1 + slope x / 10 mm),
 * sliding L: sum F_n d_t = p A L, sum F_n dt = p A T. */
static void prescribe_top(Case *c, double p0, double slope, double L, double T) {
  WearField *fs, *imp;
  CHECK_OK(c->ctx, wear_scene_add_field(c->scene, "contact_force_slip", "N m", WEAR_LOC_SURFACE,
                                        1, "tool", &fs));
  CHECK_OK(c->ctx, wear_scene_add_field(c->scene, "normal_impulse", "N s", WEAR_LOC_SURFACE, 1,
                                        "tool", &imp));
  const double *x = wear_surface_nodes(c->surf);
  const int64_t *tris = wear_surface_tris(c->surf);
  for (int64_t t = 0; t < wear_surface_tri_count(c->surf); t++) {
    double cen[3];
    double A = tri_area(x, tris + 3 * t, cen);
    int top = fabs(cen[2] - c->hi[2]) < 1e-12;
    double p = top ? p0 * (1 + slope * cen[0] / 0.01) : 0;
    wear_field_data(fs)[t] = p * A * L;
    wear_field_data(imp)[t] = p * A * T;
  }
}

static double closed_volume(WearSurface *s) {
  const double *x = wear_surface_nodes(s);
  const int64_t *t = wear_surface_tris(s);
  double v = 0;
  for (int64_t k = 0; k < wear_surface_tri_count(s); k++) {
    const double *a = x + 3 * t[3 * k], *b = x + 3 * t[3 * k + 1], *cc = x + 3 * t[3 * k + 2];
    v += (a[0] * (b[1] * cc[2] - b[2] * cc[1]) - a[1] * (b[0] * cc[2] - b[2] * cc[0]) +
          a[2] * (b[0] * cc[1] - b[1] * cc[0])) / 6.0;
  }
  return v;
}

/* Last row's value of a series column by its name (without the unit). */
static double series_last(WearScene *s, const char *name, const char *col) {
  int64_t nrows;
  int ncols;
  const double *d;
  const char *cols;
  if (wear_scene_series(s, name, &nrows, &ncols, &d, &cols) != WEAR_OK || nrows == 0)
    return NAN;
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", cols);
  int k = 0;
  char *save = NULL;
  for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save), k++) {
    char *br = strchr(tok, '[');
    if (br)
      *br = '\0';
    if (!strcmp(tok, col))
      return d[(nrows - 1) * ncols + k];
  }
  return NAN;
}

static int64_t series_rows(WearScene *s, const char *name) {
  int64_t nrows = 0;
  int ncols;
  const double *d;
  const char *cols;
  if (wear_scene_series(s, name, &nrows, &ncols, &d, &cols) != WEAR_OK)
    return -1;
  return nrows;
}

static const double K = 2.8e-3, H_HV = 360, P0 = 1e5;

/* The profile at x = 5 mm of the block worn by h, recorded at every outer step: at the end a
 * closed rectangle 10 mm wide (y) and 5 mm - h thick (z).  The plane runs through mesh nodes,
 * so in-plane edges must come once.  Perimeter and the top segments' height are exact (flat
 * faces, uniform recession): round-off tolerances. */
static void check_block_profile(WearScene *s, double h) {
  int64_t nrows, nmain = series_rows(s, "archard");
  int ncols;
  const double *d;
  const char *cols;
  CHECK_OK(NULL, wear_scene_series(s, "archard.profile", &nrows, &ncols, &d, &cols));
  CHECK(ncols == 6 && !strcmp(cols, "distance[m],segment[1],y0[m],z0[m],y1[m],z1[m]"));
  double s_end = d[(nrows - 1) * 6], per1 = 0, top_worst = 0;
  int64_t nseg1 = 0, ntop = 0, ndist = 0;
  for (int64_t r = 0; r < nrows; r++) {
    const double *row = d + 6 * r;
    if (r == 0 || row[0] != row[-6])
      ndist++;
    if (row[0] != s_end)
      continue;
    per1 += hypot(row[4] - row[2], row[5] - row[3]);
    nseg1++;
    if (row[3] > 0.004 && row[5] > 0.004) { /* a top segment */
      top_worst = fmax(top_worst, fmax(fabs(row[3] - (0.005 - h)), fabs(row[5] - (0.005 - h))));
      ntop++;
    }
  }
  printf("  profile x=0.005: %lld distances (archard rows %lld), %lld segments at s = %g m, "
         "perimeter %.9g m, top off by %.3g m\n", (long long)ndist, (long long)nmain,
         (long long)nseg1, s_end, per1, top_worst);
  CHECK(ndist == nmain && nseg1 > 0 && ntop > 0);
  CHECK_CLOSE(s_end, 5000, 1e-9, "the last profile is at the target distance");
  CHECK_CLOSE(per1, 2 * (0.01 + 0.005 - h), 1e-12, "profile perimeter after wear");
  CHECK(top_worst < 1e-12);
}

/* (1) a block under uniform pressure recedes by (K/H) p s; the free surface and the mesh
 * surface (mesh nodes move too, mesh volume drops by the worn volume). */
static void test_block(int from_mesh) {
  Case c;
  int n[3] = {4, 4, 2};
  make_case(&c, 0.005, n, from_mesh);
  prescribe_top(&c, P0, 0, 1.0, 1e-3);
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "law", "archard_hardness"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "K", K));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "hardness", H_HV));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 5000));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "max_step", 1000));
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "sections", "x=0.005"));
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "profile", "x=0.005"));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  double v0 = closed_volume(c.surf), mv0 = 0, mv1 = 0;
  if (from_mesh)
    CHECK_OK(c.ctx, wear_mesh_volume(wear_scene_mesh(c.scene), &mv0));
  CHECK_OK(c.ctx, wear_scene_run(c.scene, 6)); /* the 6th has nothing left to do */
  const double h = K / (H_HV * HV) * P0 * 5000;
  CHECK_CLOSE(wear_effect_clock(c.e), 5000, 1e-9, "target distance");
  const double *x = wear_surface_nodes(c.surf);
  double worst = 0, moved_side = 0;
  for (int64_t i = 0; i < wear_surface_node_count(c.surf); i++) {
    if (fabs(x[3 * i + 2] - (0.005 - h)) < 0.5 * h)
      worst = fmax(worst, fabs((0.005 - x[3 * i + 2]) / h - 1));
    else if (x[3 * i + 2] < 0.004)
      moved_side = fmax(moved_side, fabs(x[3 * i + 2] - floor(x[3 * i + 2] / 0.0025 + 0.5) * 0.0025));
  }
  printf("block (%s): h = %.6g m expected, worst relative error %.3g, other nodes moved %.3g m\n",
         from_mesh ? "mesh" : "free", h, worst, moved_side);
  CHECK(worst < 0.01);            /* issue: within 1 %; exact here (flat face, uniform rate) */
  CHECK(worst < 1e-9);
  CHECK(moved_side < 1e-15);
  double vlaw = series_last(c.scene, "archard", "volume_law");
  double vgeom = series_last(c.scene, "archard", "volume_geometric");
  double dv = v0 - closed_volume(c.surf);
  printf("  volume: law %.6g, between shapes %.6g, enclosed change %.6g m^3 (exact %.6g)\n", vlaw,
         vgeom, dv, h * 1e-4);
  CHECK_CLOSE(vlaw / (h * 1e-4), 1, 1e-9, "Q = W F_n d_t summed");
  CHECK_CLOSE(dv / vlaw, 1, 1e-9, "flat face: the swept prism is exact");
  CHECK_CLOSE(series_last(c.scene, "archard", "x=0.005.thickness"), 0.005 - h, 1e-12,
              "section thickness");
  CHECK_CLOSE(series_last(c.scene, "archard", "x=0.005.width"), 0.01, 1e-12, "section width");
  CHECK_CLOSE(series_last(c.scene, "archard", "mass"), 7850 * vgeom, 1e-15, "mass");
  check_block_profile(c.scene, h);
  if (from_mesh) {
    CHECK_OK(c.ctx, wear_mesh_volume(wear_scene_mesh(c.scene), &mv1));
    printf("  mesh volume change %.6g m^3\n", mv0 - mv1);
    CHECK_CLOSE((mv0 - mv1) / vlaw, 1, 1e-9, "mesh nodes follow the surface");
    CHECK_OK(c.ctx, wear_mesh_check(wear_scene_mesh(c.scene)));
  }
  /* wear_depth: EDEM's accumulated Q / A on the top triangles */
  WearField *d;
  CHECK_OK(c.ctx, wear_scene_field(c.scene, "wear_depth", &d));
  double dmax = 0;
  for (int64_t t = 0; t < wear_field_count(d); t++)
    dmax = fmax(dmax, wear_field_data(d)[t]);
  CHECK_CLOSE(dmax / h, 1, 1e-9, "wear_depth = Q/A");
  CHECK(strstr(log_text, "sub-steps") != NULL);
  free_case(&c);
}

/* (2) volume bookkeeping on a non-uniform pattern with worn edges: the volume between the old
 * and new surface (enclosed volume change, and the tet mesh's volume change) equals the
 * integrated wear volume. */
static void test_volume(int corner) {
  Case c;
  int n[3] = {8, 8, 4};
  make_case(&c, 0.005, n, 1);
  prescribe_top(&c, P0, 1.0, 1.0, 1e-3); /* p from p0 at x = 0 to 2 p0 at x = 10 mm */
  /* and the xmax face too, so the edge between two worn faces moves along a bisector */
  WearField *fs;
  CHECK_OK(c.ctx, wear_scene_field(c.scene, "contact_force_slip", &fs));
  const double *x = wear_surface_nodes(c.surf);
  const int64_t *tris = wear_surface_tris(c.surf);
  for (int64_t t = 0; t < wear_surface_tri_count(c.surf); t++) {
    double cen[3], A = tri_area(x, tris + 3 * t, cen);
    if (corner && fabs(cen[0] - 0.01) < 1e-12)
      wear_field_data(fs)[t] = P0 * A * 1.0;
  }
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "W", 2e-12));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 2000));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "max_step", 2000));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  double v0 = closed_volume(c.surf), mv0, mv1;
  CHECK_OK(c.ctx, wear_mesh_volume(wear_scene_mesh(c.scene), &mv0));
  CHECK_OK(c.ctx, wear_scene_run(c.scene, 1));
  double vlaw = series_last(c.scene, "archard", "volume_law");
  double vgeom = series_last(c.scene, "archard", "volume_geometric");
  double dv = v0 - closed_volume(c.surf);
  CHECK_OK(c.ctx, wear_mesh_volume(wear_scene_mesh(c.scene), &mv1));
  printf("volume (%s): law %.8g, swept %.8g (%+.3g %%), enclosed %.8g (%+.3g %%), mesh %.8g m^3; "
         "%lld sub-steps, max depth %.4g mm\n", corner ? "top and xmax worn" : "top worn", vlaw, vgeom, 100 * (vgeom / vlaw - 1), dv,
         100 * (dv / vlaw - 1), mv0 - mv1, (long long)series_rows(c.scene, "archard"),
         1e3 * series_last(c.scene, "archard", "max_depth"));
  CHECK_CLOSE(dv / vlaw, 1, 0.01, "issue: volume between the shapes within 1 %");
  CHECK_CLOSE(vgeom / dv, 1, 1e-9, "swept-prism sum equals the enclosed change (closed surface)");
  CHECK_CLOSE((mv0 - mv1) / dv, 1, 1e-9, "the mesh moved with the surface");
  CHECK_OK(c.ctx, wear_mesh_check(wear_scene_mesh(c.scene)));
  free_case(&c);
}

/* (3) a soft band in a hardness field on the mesh nodes (as the quench leaves it) wears
 * faster by the ratio of the hardnesses. */
static void test_band(void) {
  Case c;
  int n[3] = {10, 4, 2};
  make_case(&c, 0.005, n, 1);
  prescribe_top(&c, P0, 0, 1.0, 1e-3);
  WearField *hf;
  CHECK_OK(c.ctx, wear_scene_add_field(c.scene, "hardness", "HV", WEAR_LOC_NODE, 1, NULL, &hf));
  WearMesh *m = wear_scene_mesh(c.scene);
  const double *mx = wear_mesh_nodes(m);
  for (int64_t i = 0; i < wear_mesh_node_count(m); i++)
    wear_field_data(hf)[i] = mx[3 * i] > 0.003 - 1e-9 && mx[3 * i] < 0.007 + 1e-9 ? 250 : 500;
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "law", "archard_hardness"));
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "hardness_field", "hardness"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "K", K));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 5000));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "max_step", 5000));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  const double *x = wear_surface_nodes(c.surf);
  int64_t isoft = -1, ihard = -1; /* top nodes at y = 5 mm: x = 5 mm (band centre), x = 0 */
  for (int64_t i = 0; i < wear_surface_node_count(c.surf); i++)
    if (fabs(x[3 * i + 1] - 0.005) < 1e-9 && fabs(x[3 * i + 2] - 0.005) < 1e-9) {
      if (fabs(x[3 * i] - 0.005) < 1e-9)
        isoft = i;
      if (fabs(x[3 * i]) < 1e-9)
        ihard = i;
    }
  CHECK(isoft >= 0 && ihard >= 0);
  CHECK_OK(c.ctx, wear_scene_run(c.scene, 1));
  double soft = 0.005 - x[3 * isoft + 2], hard = 0.005 - x[3 * ihard + 2];
  const double h_hard = K / (500 * HV) * P0 * 5000;
  printf("band: soft %.6g m, hard %.6g m (Archard %.6g), ratio %.6f (law 2)\n", soft, hard,
         h_hard, soft / hard);
  /* not exact: after the first sub-step the band's flanks tilt the normals of their
   * neighbours (measured -0.1 %) */
  CHECK_CLOSE(soft / hard, 2.0, 0.02, "issue: the ratio the law predicts, within 1 %");
  CHECK_CLOSE(hard / h_hard, 1, 0.01, "hard part: (K/H) p s within 1 %");
  CHECK_CLOSE(soft / (2 * h_hard), 1, 0.01, "soft band: (K/H) p s within 1 %");
  free_case(&c);
}

/* (4a) worn through: a 1 mm plate worn from the top stops with the message and keeps the last
 * valid shape. */
static void test_through(void) {
  Case c;
  int n[3] = {4, 4, 1};
  make_case(&c, 0.001, n, 1);
  prescribe_top(&c, P0, 0, 1.0, 1e-3);
  /* W p = 2e-7 m per metre: 1 mm is gone at s = 5 km */
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "W", 2e-12));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 15000));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "max_step", 1000));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  CHECK_FAILS(c.ctx, wear_scene_run(c.scene, 30), WEAR_ERR_MESH,
              "worn through at s = 5 km at region 'zmax'");
  printf("through: %s\n", wear_ctx_last_error(c.ctx));
  double s = wear_effect_clock(c.e);
  const double *x = wear_surface_nodes(c.surf);
  double ztop = 1;
  for (int64_t i = 0; i < wear_surface_node_count(c.surf); i++)
    if (x[3 * i + 2] > 1e-9)
      ztop = fmin(ztop, x[3 * i + 2]);
  printf("  stopped at s = %.6g m, top at z = %.6g m (expected %.6g)\n", s, ztop,
         0.001 - 2e-7 * s);
  CHECK(s < 5000 && s >= 4000);
  CHECK_CLOSE(ztop, 0.001 - 2e-7 * s, 1e-12, "the last valid shape is kept");
  CHECK(ztop > 0);
  CHECK_OK(c.ctx, wear_mesh_check(wear_scene_mesh(c.scene)));
  /* stays stopped */
  CHECK_FAILS(c.ctx, wear_scene_step(c.scene), WEAR_ERR_MESH, "worn through");
  free_case(&c);
}

/* (4b) zero or negative hardness refused, with key, value, range and unit. */
static void test_hardness_refused(void) {
  Case c;
  int n[3] = {2, 2, 1};
  make_case(&c, 0.005, n, 0);
  prescribe_top(&c, P0, 0, 1.0, 1e-3);
  WearField *hf;
  CHECK_OK(c.ctx, wear_scene_add_field(c.scene, "hardness", "HV", WEAR_LOC_SURFACE, 1, "tool",
                                       &hf));
  for (int64_t t = 0; t < wear_field_count(hf); t++)
    wear_field_data(hf)[t] = t == 3 ? 0 : 400;
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "law", "archard_hardness"));
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "hardness_field", "hardness"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  CHECK_FAILS(c.ctx, wear_scene_step(c.scene), WEAR_ERR_RANGE,
              "hardness_field 'hardness' = 0 HV at triangle 3");
  printf("zero hardness: %s\n", wear_ctx_last_error(c.ctx));
  wear_field_data(hf)[3] = -20;
  CHECK_FAILS(c.ctx, wear_scene_step(c.scene), WEAR_ERR_RANGE, "must be in (0, inf) HV");
  free_case(&c);

  make_case(&c, 0.005, n, 0);
  prescribe_top(&c, P0, 0, 1.0, 1e-3);
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "law", "archard_hardness"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "hardness", -5));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_FAILS(c.ctx, wear_scene_setup(c.scene), WEAR_ERR_RANGE, "hardness");
  printf("negative hardness parameter: %s\n", wear_ctx_last_error(c.ctx));
  CHECK(strstr(wear_ctx_last_error(c.ctx), "HV") != NULL);
  free_case(&c);

  /* a hardness law without any hardness is refused at setup */
  make_case(&c, 0.005, n, 0);
  prescribe_top(&c, P0, 0, 1.0, 1e-3);
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "law", "archard_hardness"));
  CHECK_FAILS(c.ctx, wear_scene_setup(c.scene), WEAR_ERR_ARGUMENT, "needs the steel hardness");
  free_case(&c);

  /* a profile that is not one 'axis=value' plane is refused at setup, naming it and the unit */
  make_case(&c, 0.005, n, 0);
  prescribe_top(&c, P0, 0, 1.0, 1e-3);
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "profile", "x=0.005, y=0.002"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_FAILS(c.ctx, wear_scene_setup(c.scene), WEAR_ERR_FORMAT, "profile: 'x=0.005, y=0.002'");
  printf("two profile planes: %s\n", wear_ctx_last_error(c.ctx));
  CHECK(strstr(wear_ctx_last_error(c.ctx), "m)") != NULL);
  free_case(&c);
}

/* (4c) a 1-step and a 20-step path to 5 km agree. */
static void run_path(double max_step, double frac, double *out, int64_t nn, int64_t *rows) {
  Case c;
  int n[3] = {8, 8, 4};
  make_case(&c, 0.005, n, 1);
  prescribe_top(&c, P0, 2.0, 1.0, 1e-3);
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "W", 5e-13));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 5000));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "max_step", max_step));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "min_step", fmin(1, max_step)));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "recession_fraction", frac));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  CHECK_OK(c.ctx, wear_scene_run(c.scene, (int64_t)(5000 / max_step + 0.5)));
  CHECK_CLOSE(wear_effect_clock(c.e), 5000, 1e-6, "target reached");
  CHECK(wear_surface_node_count(c.surf) == nn);
  memcpy(out, wear_surface_nodes(c.surf), (size_t)nn * 3 * sizeof(double));
  *rows = series_rows(c.scene, "archard");
  free_case(&c);
}

static void test_steps(void) {
  const int64_t nn = 9 * 9 * 2 + 2 * 9 * 3 + 2 * 7 * 3; /* boundary nodes of 8x8x4 */
  double *a = malloc(nn * 3 * sizeof *a), *b = malloc(nn * 3 * sizeof *b);
  double *x0 = malloc(nn * 3 * sizeof *x0);
  if (!a || !b || !x0) {
    CHECK(0);
    return;
  }
  int64_t ra, rb, r0;
  run_path(5000, 0.5, a, nn, &ra);
  run_path(250, 0.5, b, nn, &rb);
  run_path(5000, 0.5, x0, nn, &r0); /* deterministic: the same path twice is bit-identical */
  /* the shape: height difference at each node; the nodes also slide along the tilting surface
   * (tangential drift), which moves no material */
  double diff = 0, drift = 0, depth = 0;
  for (int64_t i = 0; i < nn; i++) {
    if (a[3 * i + 2] > 0.004)
      depth = fmax(depth, 0.005 - a[3 * i + 2]);
    diff = fmax(diff, fabs(a[3 * i + 2] - b[3 * i + 2]));
    drift = fmax(drift, fmax(fabs(a[3 * i] - b[3 * i]), fabs(a[3 * i + 1] - b[3 * i + 1])));
  }
  printf("steps: 1 outer step (%lld sub-steps) vs 20 (%lld): max height difference %.3g m = "
         "%.3g of the max depth %.4g mm; tangential drift %.3g m\n", (long long)ra,
         (long long)rb, diff, diff / depth, depth * 1e3, drift);
  CHECK(ra < rb);
  CHECK(diff <= 0.01 * depth); /* stated tolerance: 1 % of the largest recession */
  CHECK(memcmp(a, x0, nn * 3 * sizeof *a) == 0);
  free(a);
  free(b);
  free(x0);
}

/* Seed 000's regression: the bare formula, the block through the scene, the fitted domain. */
static void test_choteborsky(void) {
  Case c;
  int n[3] = {4, 4, 2};
  const double p = 100 / 2.64e-4; /* 100 N on 2.64 cm^2 */
  const double W = 9e-5 * 100 / 2.64 + 1.03e-3 * 1100 / 500 + 7e-5 * 100 * 1100 / (2.64 * 500);
  printf("choteborsky: W(100 N, 2.64 cm^2, 1100 HV, 500 HV) = %.6g mm^3/m\n", W);
  make_case(&c, 0.005, n, 0);
  prescribe_top(&c, p, 0, 1.0, 1e-3);
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "law", "choteborsky"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "hardness", 500));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_time", 1e-3));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 1000));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  CHECK_OK(c.ctx, wear_scene_run(c.scene, 1));
  const double h = W * 1e-9 / 2.64e-4 * 1000;
  const double *x = wear_surface_nodes(c.surf);
  double worst = 0;
  for (int64_t i = 0; i < wear_surface_node_count(c.surf); i++)
    if (x[3 * i + 2] < 0.005 && x[3 * i + 2] > 0.004)
      worst = fmax(worst, fabs((0.005 - x[3 * i + 2]) / h - 1));
  printf("  block at 378.8 kPa, 1 km: h = %.6g m expected, worst relative error %.3g\n", h,
         worst);
  CHECK(worst < 1e-9);
  CHECK_CLOSE(series_last(c.scene, "archard", "out_of_domain"), 0, 0, "inside the domain");
  free_case(&c);

  /* ten times the stress: outside, flagged by default, refused on request */
  for (int refuse = 0; refuse < 2; refuse++) {
    make_case(&c, 0.005, n, 0);
    prescribe_top(&c, 10 * p, 0, 1.0, 1e-3);
    CHECK_OK(c.ctx, wear_effect_set_string(c.e, "law", "choteborsky"));
    CHECK_OK(c.ctx, wear_effect_set_real(c.e, "hardness", 500));
    CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
    CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_time", 1e-3));
    CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 100));
    if (refuse)
      CHECK_OK(c.ctx, wear_effect_set_string(c.e, "domain", "refuse"));
    CHECK_OK(c.ctx, wear_scene_setup(c.scene));
    if (refuse) {
      CHECK_FAILS(c.ctx, wear_scene_step(c.scene), WEAR_ERR_RANGE, "outside its fitted domain");
      printf("  refused: %s\n", wear_ctx_last_error(c.ctx));
    } else {
      CHECK_OK(c.ctx, wear_scene_step(c.scene));
      CHECK_CLOSE(series_last(c.scene, "archard", "out_of_domain"), 32, 0,
                  "the 32 top triangles flagged");
      CHECK(strstr(log_text, "outside the fitted domain") != NULL);
    }
    free_case(&c);
  }
}

/* Non-wearing region and the window derived from a time effect: the xmax face is rigid, the
 * decay effect advances the time clock by 0.01 s per step and the tool moves at 2 m/s, so each
 * window covers 0.02 m. */
static void test_rigid_window(void) {
  Case c;
  int n[3] = {4, 4, 2};
  make_case_clock(&c, 0.005, n, 1, 0.01);
  prescribe_top(&c, P0, 0, 0.02, 0.01);
  double v[3] = {2, 0, 0}, w[3] = {0, 0, 0}, o[3] = {0, 0, 0};
  CHECK_OK(c.ctx, wear_surface_set_motion(c.surf, v, w, o));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "W", 2e-12));
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "rigid_regions", "xmax"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 2000));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  CHECK_OK(c.ctx, wear_scene_run(c.scene, 2));
  const double *x = wear_surface_nodes(c.surf);
  double h = 2e-12 * P0 * 2000, mid = 0, edge = -1;
  for (int64_t i = 0; i < wear_surface_node_count(c.surf); i++) {
    if (fabs(x[3 * i] - 0.005) < 1e-9 && fabs(x[3 * i + 1] - 0.005) < 1e-9 && x[3 * i + 2] > 0.004)
      mid = 0.005 - x[3 * i + 2];
    if (fabs(x[3 * i] - 0.01) < 1e-9 && x[3 * i + 2] > 0.004)
      edge = fmax(edge, 0.005 - x[3 * i + 2]);
  }
  printf("rigid/window: mid %.6g m (expected %.6g), rigid edge %.3g m\n", mid, h, edge);
  /* 2 outer steps: in the second the faces next to the held edge are tilted, and the volume
   * correction of their second-order overlap reaches the middle (measured -0.04 %) */
  CHECK_CLOSE(mid / h, 1, 0.005, "window 0.02 m from 2 m/s x 0.01 s");
  CHECK_CLOSE(edge, 0, 0, "nodes of the rigid region stay");
  free_case(&c);

  make_case(&c, 0.005, n, 1);
  prescribe_top(&c, P0, 0, 1, 1);
  CHECK_OK(c.ctx, wear_effect_set_string(c.e, "rigid_regions", "xmx"));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_FAILS(c.ctx, wear_scene_setup(c.scene), WEAR_ERR_KEY, "no region 'xmx'");
  free_case(&c);
}

/* Checkpoint after 2 of 5 outer steps, load, set up and go on: the same shape and series as
 * the run that was not interrupted. */
static void test_checkpoint(void) {
  Case c;
  int n[3] = {4, 4, 2};
  make_case(&c, 0.005, n, 1);
  prescribe_top(&c, P0, 1.0, 1.0, 1e-3);
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "W", 2e-12));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "window_distance", 1.0));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "target_distance", 2500));
  CHECK_OK(c.ctx, wear_effect_set_real(c.e, "max_step", 500));
  CHECK_OK(c.ctx, wear_scene_setup(c.scene));
  CHECK_OK(c.ctx, wear_scene_run(c.scene, 2));
  char path[] = "archard_checkpoint_test.h5";
  CHECK_OK(c.ctx, wear_scene_checkpoint(c.scene, path));
  CHECK_OK(c.ctx, wear_scene_run(c.scene, 3));
  const int64_t nn = wear_surface_node_count(c.surf);
  WearScene *s2 = NULL;
  CHECK_OK(c.ctx, wear_scene_load(c.ctx, path, &s2));
  if (s2) {
    CHECK_OK(c.ctx, wear_scene_setup(s2));
    CHECK_OK(c.ctx, wear_scene_run(s2, 3));
    WearSurface *t2 = NULL;
    WearEffect *e2 = NULL;
    CHECK_OK(c.ctx, wear_scene_surface(s2, "tool", &t2));
    CHECK_OK(c.ctx, wear_scene_effect(s2, "archard", &e2));
    if (t2 && e2) {
      CHECK(wear_surface_node_count(t2) == nn);
      CHECK(memcmp(wear_surface_nodes(t2), wear_surface_nodes(c.surf),
                   (size_t)nn * 3 * sizeof(double)) == 0);
      CHECK_CLOSE(wear_effect_clock(e2), wear_effect_clock(c.e), 0, "clock restored");
      CHECK_CLOSE(series_last(s2, "archard", "volume_law"),
                  series_last(c.scene, "archard", "volume_law"), 0, "totals restored");
      CHECK_CLOSE(series_last(s2, "archard", "max_depth"),
                  series_last(c.scene, "archard", "max_depth"), 0, "setup shape restored");
      printf("checkpoint: restarted run at s = %g m, max depth %.6g mm, identical\n",
             wear_effect_clock(e2), 1e3 * series_last(s2, "archard", "max_depth"));
    }
    wear_scene_destroy(&s2);
  }
  remove(path);
  remove("archard_checkpoint_test.xdmf"); /* the sidecar */
  free_case(&c);
}

int main(int argc, char **argv) {
  const char *what = argc > 1 ? argv[1] : "all";
  int all = !strcmp(what, "all");
  if (all || !strcmp(what, "block")) {
    test_block(0);
    test_block(1);
  }
  if (all || !strcmp(what, "volume")) {
    test_volume(0);
    test_volume(1);
  }
  if (all || !strcmp(what, "band"))
    test_band();
  if (all || !strcmp(what, "through"))
    test_through();
  if (all || !strcmp(what, "hardness"))
    test_hardness_refused();
  if (all || !strcmp(what, "steps"))
    test_steps();
  if (all || !strcmp(what, "choteborsky"))
    test_choteborsky();
  if (all || !strcmp(what, "rigid"))
    test_rigid_window();
  if (all || !strcmp(what, "checkpoint"))
    test_checkpoint();
  CHECK_DONE();
}
