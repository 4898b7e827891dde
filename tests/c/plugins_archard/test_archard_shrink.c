/* A step that would invert a triangle, collapse a tet under the surface or make the surface
 * intersect itself is shrunk (halved) and not taken; when no step is short enough the run stops
 * with a message and the last valid shape.  Hand-made shapes where the recession limit (a
 * fraction of the shortest edge) allows a step the mesh cannot follow:
 *   corner: a 90 degree edge between two worn faces, with an obtuse triangle at each edge node
 *           (the edge moves along its bisector, by sqrt(2) times the faces' recession, past
 *           the next row of nodes);
 *   tet:    a cube meshed as a star of tets about one interior node just under the worn top
 *           (the top recedes past it while its edges are long);
 *   plate:  a 1 mm plate worn on both faces (each face sees 1 mm of material ahead, but the
 *           two together would pass through each other);
 *   tangle: two boxes crossing each other in one surface (no step is short enough);
 *   remeshed: a box with a cavity under its worn top, the top closing in on the cavity until no
 *           step is short enough; the surface replaced by the same shape (a remesh that cannot
 *           remove the cause) and not one sub-step on it: the run stops for good, nothing
 *           computed is lost.
 * The effect reads prescribed contact fields (sum F_n d_t per triangle), as from a DEM
 * window. */
#include <stdio.h>

#include "../check.h"
#include "../test_ctx.h"
#include "../test_scratch.h"
#include "../test_series.h"
#include "wear/wear.h"

#define MM 1e-3

static const double W = 1e-12, P = 1e5; /* depth rate W p = 1e-7 m per metre of travel */

/* The tests' context: errors always shown, everything with ARCHARD_TEST_VERBOSE set. */
static WearCtx *shrink_ctx(void) {
  WearCtx *ctx = test_ctx_logging("ARCHARD_TEST_VERBOSE", WEAR_LOG_ERROR);
  CHECK(ctx != NULL);
  return ctx;
}

static double tri_normal(const double *x, const int64_t *v, double n[3]) {
  const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = u[1] * w[2] - u[2] * w[1];
  n[1] = u[2] * w[0] - u[0] * w[2];
  n[2] = u[0] * w[1] - u[1] * w[0];
  return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

/* Column col of series 'archard', row r; its rows. */
static double series_at(WearScene *s, const char *col, int64_t r) {
  return test_series_at(s, "archard", col, r);
}

static int64_t series_rows(WearScene *s) { return test_series_rows(s, "archard"); }

/* The 8 corners and 12 triangles of the box [lo, hi] (m): nodes node0.., each face two
 * triangles with region region0 + face (zmin, zmax, ymin, ymax, xmin, xmax), outward by the
 * right-hand rule, or inward (a cavity's walls, facing into it) when inward is set. */
static void box_surface(const double *lo, const double *hi, int inward, int64_t node0,
                        int32_t region0, double *xyz, int64_t *tris, int32_t *region) {
  static const int64_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                      {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int k = 0; k < 8; k++) {
    xyz[3 * k] = (k & 1) ? hi[0] : lo[0];
    xyz[3 * k + 1] = (k & 2) ? hi[1] : lo[1];
    xyz[3 * k + 2] = (k & 4) ? hi[2] : lo[2];
  }
  for (int f = 0; f < 6; f++) {
    const int64_t *q = quads[f];
    int64_t t[6] = {q[0], q[1], q[2], q[0], q[2], q[3]};
    for (int k = 0; k < 6; k++)
      tris[6 * f + k] = node0 + t[inward ? (k / 3) * 3 + (3 - k % 3) % 3 : k];
    if (region)
      region[2 * f] = region[2 * f + 1] = region0 + f;
  }
}

/* The worn triangles get sum F_n d_t = p A L over a window of L = 1 m. */
static void prescribe(WearCtx *ctx, WearScene *s, WearSurface *surf, const unsigned char *worn) {
  WearField *fs, *imp;
  CHECK_OK(ctx, wear_scene_add_field(s, "contact_force_slip", "N m", WEAR_LOC_SURFACE, 1,
                                     wear_surface_name(surf), &fs));
  CHECK_OK(ctx, wear_scene_add_field(s, "normal_impulse", "N s", WEAR_LOC_SURFACE, 1,
                                     wear_surface_name(surf), &imp));
  const double *x = wear_surface_nodes(surf);
  const int64_t *t = wear_surface_tris(surf);
  for (int64_t k = 0; k < wear_surface_tri_count(surf); k++) {
    double n[3];
    const double A = tri_normal(x, t + 3 * k, n);
    wear_field_data(fs)[k] = worn[k] ? P * A * 1.0 : 0;
    wear_field_data(imp)[k] = worn[k] ? P * A * 1e-3 : 0;
  }
}

static void set_effect(WearCtx *ctx, WearEffect *e, double frac, double outer) {
  CHECK_OK(ctx, wear_effect_set_real(e, "W", W));
  CHECK_OK(ctx, wear_effect_set_real(e, "window_distance", 1.0));
  CHECK_OK(ctx, wear_effect_set_real(e, "recession_fraction", frac));
  CHECK_OK(ctx, wear_effect_set_real(e, "target_distance", 1e6));
  CHECK_OK(ctx, wear_effect_set_real(e, "max_step", outer));
  CHECK_OK(ctx, wear_effect_set_real(e, "min_step", outer));
}

/* Every triangle keeps its orientation: the smallest of n_new . n_old / (|n_old|^2), i.e.
 * area ratio times cos(turn). */
static double min_orientation(const double *x_old, const double *x_new, const int64_t *tris,
                              int64_t nt) {
  double worst = INFINITY;
  for (int64_t k = 0; k < nt; k++) {
    double n0[3], n1[3];
    tri_normal(x_old, tris + 3 * k, n0);
    tri_normal(x_new, tris + 3 * k, n1);
    worst = fmin(worst, (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2]) /
                            (n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]));
  }
  return worst;
}

/* (1) The corner.  Two faces at +-45 degrees from the vertical meet at a ridge along y (the
 * ridge at z = 0); on each face, the ridge row R (y = 0..4 mm), a row A at delta down the face
 * (y = 0.5..3.5 mm) and a row B at 1 mm (y = 0..4 mm).  Both faces wear at the depth rate
 * w = W p.  A ridge node moves along the bisector at sqrt(2) w (the exact corner motion): in
 * each face's frame w along the face towards row A and w into it; row A moves w into the face.
 * The triangle (R_k, A_k-1, A_k), of height delta from R_k, flips once w ds >= delta.  The
 * recession limit allows w ds_full = frac sqrt(0.25 + delta^2) mm / sqrt(2) (R's shortest edge
 * R-A at rate sqrt(2) w): 0.178 mm at frac = 0.5, so the step is halved twice, to 0.0445 mm
 * < delta = 0.06 mm. */
static void test_corner(void) {
  const double delta = 0.06, frac = 0.5, c45 = sqrt(0.5);
  double xyz[2 * 14 * 3];
  int64_t tris[2 * 18 * 3];
  int nn = 0, nt = 0;
  int64_t R[5], A[2][4], B[2][5];
  for (int k = 0; k < 5; k++) {
    double *p = xyz + 3 * nn;
    p[0] = 0, p[1] = k * MM, p[2] = 0;
    R[k] = nn++;
  }
  for (int f = 0; f < 2; f++) {
    const double sx = f == 0 ? 1 : -1; /* face 0 at x > 0, face 1 at x < 0 */
    for (int k = 0; k < 4; k++) {
      double *p = xyz + 3 * nn;
      p[0] = sx * delta * c45 * MM, p[1] = (k + 0.5) * MM, p[2] = -delta * c45 * MM;
      A[f][k] = nn++;
    }
    for (int k = 0; k < 5; k++) {
      double *p = xyz + 3 * nn;
      p[0] = sx * c45 * MM, p[1] = k * MM, p[2] = -c45 * MM;
      B[f][k] = nn++;
    }
  }
  for (int f = 0; f < 2; f++) {
    int64_t list[18][3];
    int m = 0;
    for (int k = 0; k < 4; k++) { /* ridge strip */
      int64_t q[3] = {R[k], A[f][k], R[k + 1]};
      memcpy(list[m++], q, sizeof q);
    }
    for (int k = 1; k < 4; k++) { /* the obtuse triangles at the ridge nodes */
      int64_t q[3] = {R[k], A[f][k - 1], A[f][k]};
      memcpy(list[m++], q, sizeof q);
    }
    for (int k = 0; k < 4; k++) {
      int64_t q[3] = {A[f][k], B[f][k], B[f][k + 1]};
      memcpy(list[m++], q, sizeof q);
    }
    for (int k = 0; k < 3; k++) {
      int64_t q[3] = {A[f][k], B[f][k + 1], A[f][k + 1]};
      memcpy(list[m++], q, sizeof q);
    }
    int64_t e0[3] = {R[0], B[f][0], A[f][0]}, e4[3] = {R[4], A[f][3], B[f][4]};
    memcpy(list[m++], e0, sizeof e0);
    memcpy(list[m++], e4, sizeof e4);
    /* outward: +-x and up, (sx, 0, 1) / sqrt 2 */
    const double sx = f == 0 ? 1 : -1;
    for (int k = 0; k < m; k++) {
      double n[3];
      tri_normal(xyz, list[k], n);
      if (n[0] * sx + n[2] < 0) {
        int64_t s = list[k][1];
        list[k][1] = list[k][2];
        list[k][2] = s;
      }
      memcpy(tris + 3 * nt++, list[k], sizeof list[k]);
    }
  }
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  WearSurface *surf = NULL;
  WearEffect *e = NULL;
  ctx = shrink_ctx();
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", nn, xyz, nt, tris, NULL, &surf));
  unsigned char worn[2 * 18];
  memset(worn, 1, sizeof worn);
  prescribe(ctx, s, surf, worn);
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  const double w = W * P;
  const double ds_full = frac * sqrt(0.25 + delta * delta) * MM / sqrt(2.0) / w;
  set_effect(ctx, e, frac, ds_full);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  /* the first sub-step, from the series */
  const double ds0 = series_at(s, "step", 0), reason0 = series_at(s, "reason", 0);
  const double halvings = log2(ds_full / ds0), rec0 = series_at(s, "max_recession", 0);
  printf("corner: recession limit %.6g m of travel; first sub-step %.6g m (%.6g halvings, "
         "reason %.0f), largest recession %.4g mm (sqrt(2) w ds = %.4g mm); after the first "
         "outer step (%lld sub-steps, s = %.6g m) orientation kept: min n.n_setup/|n_setup|^2 "
         "= %.3g\n",
         ds_full, ds0, halvings, reason0, rec0 / MM, sqrt(2.0) * w * ds0 / MM,
         (long long)series_rows(s), wear_effect_clock(e),
         min_orientation(xyz, wear_surface_nodes(surf), tris, nt));
  CHECK(reason0 == 3); /* shrunk for a triangle */
  /* halved a whole number of times, at least the two the first-order motion needs (the
   * volume correction at the convex edge moves the ridge a little further) */
  CHECK_CLOSE(halvings, floor(halvings + 0.5), 1e-9, "the step is halved");
  CHECK(halvings >= 2 - 1e-9);
  /* the ridge node recedes at the exact corner rate sqrt(2) w (its faces are flat) */
  CHECK_CLOSE(rec0 / (sqrt(2.0) * w * ds0), 1, 1e-9, "ridge along the bisector");
  CHECK(min_orientation(xyz, wear_surface_nodes(surf), tris, nt) > 0);
  /* carried on, the obtuse triangles get flatter: the steps shrink until none is worth taking,
   * then the run stops with the message, and the shape is still valid */
  int rc = WEAR_OK;
  for (int k = 0; k < 20 && rc == WEAR_OK; k++)
    rc = wear_scene_step(s);
  printf("  carried on: stopped at s = %.6g m with \"%s\"\n", wear_effect_clock(e),
         wear_ctx_last_error(ctx));
  CHECK(rc == WEAR_ERR_MESH);
  CHECK(strstr(wear_ctx_last_error(ctx), "would fold over however short the step") != NULL);
  CHECK(strstr(wear_ctx_last_error(ctx), "the last valid shape") != NULL);
  int64_t shrunk = 0;
  for (int64_t r = 0; r < series_rows(s); r++)
    shrunk += series_at(s, "reason", r) == 3;
  CHECK(shrunk >= 2);
  CHECK(min_orientation(xyz, wear_surface_nodes(surf), tris, nt) > 0);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static double tet_volume(const double *x, const int64_t *v) {
  const double *a = x + 3 * v[0], *b = x + 3 * v[1], *c = x + 3 * v[2], *d = x + 3 * v[3];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double z[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (w[1] * z[2] - w[2] * z[1]) - u[1] * (w[0] * z[2] - w[2] * z[0]) +
          u[2] * (w[0] * z[1] - w[1] * z[0])) / 6.0;
}

/* (2) The tet.  A 10 mm cube, its 12 boundary triangles each joined to one interior node P
 * at eps = 0.5 mm under the top: the two tets under the top are 0.5 mm thin.  The top wears
 * at w; its corners slide down the unworn sides at w.  The recession limit (0.2 of the
 * shortest edge, 10 mm) allows 2 mm; a tet under the top may keep no less than 0.1 of its
 * volume, i.e. the top may come down by less than 0.45 mm: three halvings, to 0.25 mm. */
static void test_tet(void) {
  const double L = 10 * MM, eps = 0.5 * MM, frac = 0.2;
  double xyz[9 * 3];
  int64_t tris[12 * 3], tets[12 * 4];
  int32_t region[12];
  const double lo[3] = {0, 0, 0}, hi[3] = {L, L, L};
  box_surface(lo, hi, 0, 0, 0, xyz, tris, region); /* regions zmin, zmax, ... xmax */
  xyz[24] = 0.5 * L, xyz[25] = 0.5 * L, xyz[26] = L - eps;
  for (int t = 0; t < 12; t++) {
    /* P lies inside: (a, c, b, P) has positive volume for an outward (a, b, c) */
    int64_t v[4] = {tris[3 * t], tris[3 * t + 2], tris[3 * t + 1], 8};
    memcpy(tets + 4 * t, v, sizeof v);
  }
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  WearSurface *surf = NULL;
  WearEffect *e = NULL;
  WearMesh *m = NULL;
  ctx = shrink_ctx();
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_mesh_create(ctx, &m));
  static const char *names[6] = {"zmin", "zmax", "ymin", "ymax", "xmin", "xmax"};
  for (int f = 0; f < 6; f++) {
    int32_t id;
    CHECK_OK(ctx, wear_mesh_add_region(m, names[f], &id));
  }
  CHECK_OK(ctx, wear_mesh_set_nodes(m, 9, xyz));
  CHECK_OK(ctx, wear_mesh_set_tets(m, 12, 4, tets));
  CHECK_OK(ctx, wear_mesh_set_boundary(m, 12, tris, region));
  CHECK_OK(ctx, wear_mesh_check(m));
  CHECK_OK(ctx, wear_scene_set_mesh(s, &m));
  CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", NULL, &surf));
  const int64_t nt = wear_surface_tri_count(surf);
  const int32_t *reg = wear_surface_tri_regions(surf);
  unsigned char worn[12] = {0};
  for (int64_t t = 0; t < nt && t < 12; t++)
    worn[t] = reg[t] == 1; /* zmax */
  prescribe(ctx, s, surf, worn);
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  const double w = W * P, ds_full = frac * L / w;
  set_effect(ctx, e, frac, ds_full);
  CHECK_OK(ctx, wear_scene_setup(s));
  WearMesh *mesh = wear_scene_mesh(s);
  double v_ref[12];
  for (int t = 0; t < 12; t++)
    v_ref[t] = tet_volume(wear_mesh_nodes(mesh), wear_mesh_tets(mesh) + 4 * t);
  CHECK_OK(ctx, wear_scene_step(s));
  const double ds0 = series_at(s, "step", 0), reason0 = series_at(s, "reason", 0);
  double keep = INFINITY;
  for (int t = 0; t < 12; t++)
    keep = fmin(keep, tet_volume(wear_mesh_nodes(mesh), wear_mesh_tets(mesh) + 4 * t) / v_ref[t]);
  const double depth0 = series_at(s, "max_depth", 0);
  printf("tet: recession limit %.6g m of travel; first sub-step %.6g m (%.6g of it, reason %.0f): "
         "top down by %.4g mm (w ds = %.4g mm); after the first outer step (%lld sub-steps) the "
         "smallest tet keeps %.3g of its volume\n",
         ds_full, ds0, ds0 / ds_full, reason0, depth0 / MM, w * ds0 / MM,
         (long long)series_rows(s), keep);
  CHECK(reason0 == 4); /* shrunk for a tet */
  CHECK_CLOSE(ds0 / ds_full, 0.125, 1e-12, "three halvings");
  CHECK_CLOSE(depth0 / (w * ds0), 1, 1e-9, "flat top recedes by w ds");
  CHECK(keep >= 0.1);
  CHECK_OK(ctx, wear_mesh_check(mesh));
  /* carried on: the top closes in on P in ever shorter steps, then the run stops */
  int rc = WEAR_OK;
  for (int k = 0; k < 20 && rc == WEAR_OK; k++)
    rc = wear_scene_step(s);
  printf("  carried on: stopped at s = %.6g m with \"%s\"\n", wear_effect_clock(e),
         wear_ctx_last_error(ctx));
  CHECK(rc == WEAR_ERR_MESH);
  CHECK(strstr(wear_ctx_last_error(ctx), "reaches the mesh's interior") != NULL);
  keep = INFINITY;
  for (int t = 0; t < 12; t++)
    keep = fmin(keep, tet_volume(wear_mesh_nodes(mesh), wear_mesh_tets(mesh) + 4 * t) / v_ref[t]);
  CHECK(keep >= 0.1);
  CHECK_OK(ctx, wear_mesh_check(mesh));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

/* (3) The plate.  A 20 x 20 x 1 mm plate (the core's box, 5 x 5 x 1 cells: 4 mm edges in its
 * faces) worn on its top and its bottom at the depth rate w, its sides rigid (their nodes stay
 * put) and its mesh left alone (move_mesh = false: a free surface, no tets to check).  The
 * recession limit lets each face recede by frac x 4 mm = 0.8 mm in one sub-step; the
 * thickness check passes (1 mm of material ahead of each node, more than its own 0.8 mm), but
 * the two faces, 1.6 mm together, would pass through each other: the sub-step is halved once
 * (2 x 0.4 mm < 1 mm) for the self-intersection, and then the run stops as worn through
 * (0.2 mm left, a nominal recession) with the last valid shape, never a crossed one. */
static void test_plate(void) {
  const double frac = 0.2, w = W * P, t0 = 1 * MM, edge = 4 * MM;
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  WearMesh *m = NULL;
  WearSurface *surf = NULL;
  WearEffect *e = NULL;
  ctx = shrink_ctx();
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  const double lo[3] = {0, 0, 0}, hi[3] = {20 * MM, 20 * MM, t0};
  const int n[3] = {5, 5, 1};
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  CHECK_OK(ctx, wear_scene_set_mesh(s, &m));
  CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", NULL, &surf));
  const int64_t nt = wear_surface_tri_count(surf);
  const int32_t *reg = wear_surface_tri_regions(surf);
  int32_t zmin = -1, zmax = -1;
  CHECK_OK(ctx, wear_mesh_region_id(wear_scene_mesh(s), "zmin", &zmin));
  CHECK_OK(ctx, wear_mesh_region_id(wear_scene_mesh(s), "zmax", &zmax));
  unsigned char *worn = calloc((size_t)nt, 1);
  for (int64_t t = 0; t < nt; t++)
    worn[t] = reg[t] == zmin || reg[t] == zmax;
  prescribe(ctx, s, surf, worn);
  free(worn);
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  const double ds_full = frac * edge / w;
  set_effect(ctx, e, frac, ds_full);
  CHECK_OK(ctx, wear_effect_set_string(e, "rigid_regions", "xmin, xmax, ymin, ymax"));
  CHECK_OK(ctx, wear_effect_set_bool(e, "move_mesh", 0));
  CHECK_OK(ctx, wear_scene_setup(s));
  /* what the unchecked step would do: both faces 0.8 mm in, 1.6 mm > 1 mm */
  CHECK(2 * w * ds_full > t0 && w * ds_full < t0);
  const int64_t nn = wear_surface_node_count(surf);
  double *x0 = malloc(sizeof *x0 * 3 * (size_t)nn);
  memcpy(x0, wear_surface_nodes(surf), sizeof *x0 * 3 * (size_t)nn);
  CHECK_OK(ctx, wear_scene_step(s)); /* one sub-step, then worn through: the step is kept */
  const double ds0 = series_at(s, "step", 0), reason0 = series_at(s, "reason", 0);
  /* the top and bottom node over each (x, y) stay in order: the thinnest gap */
  const double *x = wear_surface_nodes(surf);
  double gap = INFINITY;
  for (int64_t i = 0; i < nn; i++)
    for (int64_t j = 0; j < nn; j++)
      if (x0[3 * i + 2] > 0.5 * t0 && x0[3 * j + 2] < 0.5 * t0 &&
          fabs(x0[3 * i] - x0[3 * j]) < 1e-12 && fabs(x0[3 * i + 1] - x0[3 * j + 1]) < 1e-12)
        gap = fmin(gap, x[3 * i + 2] - x[3 * j + 2]);
  free(x0);
  printf("plate: recession limit %.6g m of travel (faces 2 x %.3g mm in, %.3g mm thick); first "
         "sub-step %.6g m (reason %.0f), %lld rows; thinnest gap left %.4g mm\n",
         ds_full, w * ds_full / MM, t0 / MM, ds0, reason0, (long long)series_rows(s), gap / MM);
  CHECK(reason0 == 5); /* shrunk: the surface would intersect itself */
  CHECK_CLOSE(ds0 / ds_full, 0.5, 1e-12, "one halving: 2 x 0.4 mm < 1 mm");
  /* flat faces recede by w ds exactly in the middle: 1 - 0.8 mm */
  CHECK_CLOSE(gap / (t0 - 2 * w * ds0), 1, 1e-9, "the plate is thinned, not crossed");
  int rc = wear_scene_step(s);
  printf("  then: \"%s\"\n", wear_ctx_last_error(ctx));
  CHECK(rc == WEAR_ERR_MESH);
  CHECK(strstr(wear_ctx_last_error(ctx), "worn through at s = ") != NULL);
  CHECK(strstr(wear_ctx_last_error(ctx), "the last valid shape") != NULL);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

/* (4) Two boxes crossing.  A surface made of two overlapping closed boxes (10 mm cubes, the
 * second moved by 5 mm along x, y and z) already intersects itself; wearing the first box's top
 * moves triangles that cross the second box's walls, so every sub-step, however short, is
 * refused for the self-intersection: after 40 halvings the outer step ends at the shape it had
 * (nothing taken) and, with no remesh in between, the next step stops with the place, the two
 * triangles, the sub-steps tried and the remedy. */
static void test_tangle(void) {
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  ctx = shrink_ctx();
  double xyz[2 * 8 * 3];
  int64_t tris[2 * 12 * 3];
  int32_t reg[2 * 12];
  for (int b = 0; b < 2; b++) {
    const double lo[3] = {5 * MM * b, 5 * MM * b, 5 * MM * b};
    const double hi[3] = {lo[0] + 10 * MM, lo[1] + 10 * MM, lo[2] + 10 * MM};
    box_surface(lo, hi, 0, 8 * b, 6 * b, xyz + 24 * b, tris + 36 * b, reg + 12 * b);
  }
  WearSurface *surf = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 16, xyz, 24, tris, reg, &surf));
  /* outward normals: the quads above wind so; check the top of box 0 (face 1, +z) */
  {
    double n[3];
    tri_normal(xyz, tris + 3 * 2, n);
    CHECK(n[2] > 0);
  }
  unsigned char worn[24] = {0};
  worn[2] = worn[3] = 1; /* the top of the first box */
  prescribe(ctx, s, surf, worn);
  WearEffect *e = NULL;
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  set_effect(ctx, e, 0.2, 1000);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s)); /* ends the outer step at once: no step is short enough */
  const double s1 = wear_effect_clock(e);
  int rc = wear_scene_step(s);
  char msg[1200]; /* a copy: the series lookup below sets the context's last error */
  snprintf(msg, sizeof msg, "%s", wear_ctx_last_error(ctx));
  printf("tangle: first step took %g m; then \"%s\"\n", s1, msg);
  CHECK(s1 == 0);
  CHECK(series_rows(s) == 0);
  CHECK(rc == WEAR_ERR_MESH);
  CHECK(strstr(msg, "the worn surface would intersect itself near (") != NULL);
  CHECK(strstr(msg, "(surface 'tool', triangles ") != NULL);
  CHECK(strstr(msg, "however short the step (sub-steps of 1000 m down to ") != NULL);
  CHECK(strstr(msg, "(40 halvings) tried") != NULL);
  CHECK(strstr(msg, "the part is worn through there; the last valid shape is kept") != NULL);
  CHECK(strstr(msg, "no remesh replaced the surface since") != NULL);
  /* nothing moved */
  CHECK(!memcmp(wear_surface_nodes(surf), xyz, sizeof xyz));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

/* (5) No sub-step right after a remesh.  A 10 mm cube with a cavity [3, 7] x [3, 7] x [3, 9] mm
 * (its walls facing into it), worn on the top; the top's only nodes are its corners, so no
 * thickness ray meets the cavity and the top closes in on it until the self-intersection check
 * refuses: each sub-step (0.2 x 10 mm of recession allowed) is halved until it leaves a gap,
 * halving the gap, until a sub-step would need 10 halvings (gap < 2 mm / 1024).  The outer step
 * ends there (a stall, not an error: the distance taken counts); with no remesh the next step
 * refuses to go on.  Then the surface is replaced by the same shape (what a remesh does, here
 * without removing the cause: the remesh effect itself refuses a surface that touches itself
 * and remeshes the scene mesh, which a free surface is not), its fields copied back as the
 * remesh's transfer does, and the next step cannot take one sub-step: it stops with the place,
 * the sub-steps tried and the remedy, and nothing computed before is lost (clock, series,
 * wear_depth, shape; a checkpoint after the stop loads and stops the same way). */
static void test_remeshed(void) {
  WearCtx *ctx = shrink_ctx();
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  double xyz[16 * 3];
  int64_t tris[24 * 3];
  int32_t reg[24];
  const double lo[3] = {0, 0, 0}, hi[3] = {10 * MM, 10 * MM, 10 * MM};
  const double clo[3] = {3 * MM, 3 * MM, 3 * MM}, chi[3] = {7 * MM, 7 * MM, 9 * MM};
  box_surface(lo, hi, 0, 0, 0, xyz, tris, reg);
  box_surface(clo, chi, 1, 8, 6, xyz + 24, tris + 36, reg + 12);
  WearSurface *surf = NULL;
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 16, xyz, 24, tris, reg, &surf));
  unsigned char worn[24] = {0};
  worn[2] = worn[3] = 1; /* the outer top (region zmax) */
  prescribe(ctx, s, surf, worn);
  WearEffect *e = NULL;
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  set_effect(ctx, e, 0.2, 1e5);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s)); /* worn down to the cavity, then the stall */
  const double s1 = wear_effect_clock(e);
  const int64_t rows1 = series_rows(s), nn = wear_surface_node_count(surf);
  const double top = wear_surface_nodes(surf)[3 * 7 + 2]; /* corner (10, 10, 10) mm */
  printf("remeshed: first outer step %.6g m in %lld sub-steps, top at z = %.9g mm (cavity top "
         "9 mm)\n", s1, (long long)rows1, top / MM);
  /* the top came down at w = 1e-7 m/m (its corners slide down the unworn sides) */
  CHECK_CLOSE(top, 10 * MM - 1e-7 * s1, 1e-12, "flat top receding at W p");
  /* stopped short of the cavity top by less than one sub-step's 1/1024 of 2 mm, not past it */
  CHECK(top > 9 * MM && top < 9 * MM + 2 * MM / 1024);
  CHECK(rows1 >= 5 && series_at(s, "reason", rows1 - 1) == 5);
  /* what was computed, to compare after the stop */
  WearField *depth = NULL, *fs = NULL, *imp = NULL;
  CHECK_OK(ctx, wear_scene_field(s, "wear_depth", &depth));
  CHECK_OK(ctx, wear_scene_field(s, "contact_force_slip", &fs));
  CHECK_OK(ctx, wear_scene_field(s, "normal_impulse", &imp));
  if (!depth || !fs || !imp) {
    wear_scene_destroy(&s);
    wear_ctx_destroy(&ctx);
    return;
  }
  double x1[16 * 3], d1[24], fs1[24], imp1[24];
  memcpy(x1, wear_surface_nodes(surf), sizeof x1);
  memcpy(d1, wear_field_data(depth), sizeof d1);
  memcpy(fs1, wear_field_data(fs), sizeof fs1);
  memcpy(imp1, wear_field_data(imp), sizeof imp1);
  CHECK_CLOSE(d1[2], 1e-7 * s1, 1e-12, "wear_depth of the top: W p s");
  /* no remesh: refused, nothing moves */
  CHECK(wear_scene_step(s) == WEAR_ERR_MESH);
  CHECK(strstr(wear_ctx_last_error(ctx), "no remesh replaced the surface since") != NULL);
  CHECK(wear_effect_clock(e) == s1);
  /* the "remesh": the same shape, the fields carried over */
  CHECK_OK(ctx, wear_scene_replace_surface(s, "tool", nn, x1, 24, tris, reg, NULL));
  memcpy(wear_field_data(depth), d1, sizeof d1);
  memcpy(wear_field_data(fs), fs1, sizeof fs1);
  memcpy(wear_field_data(imp), imp1, sizeof imp1);
  int rc = wear_scene_step(s);
  char msg[1200]; /* a copy: later calls set the context's last error */
  snprintf(msg, sizeof msg, "%s", wear_ctx_last_error(ctx));
  printf("  after the same-shape remesh: \"%s\"\n", msg);
  CHECK(rc == WEAR_ERR_MESH);
  CHECK(strstr(msg, "the worn surface would intersect itself near (") != NULL);
  CHECK(strstr(msg, "(surface 'tool', triangles ") != NULL);
  CHECK(strstr(msg, "however short the step (sub-steps of ") != NULL);
  CHECK(strstr(msg, "halvings) tried): the part is worn through there") != NULL);
  CHECK(strstr(msg, "even right after a remesh: lower the remesh's target_edge there, or end "
                    "the run at this distance") != NULL);
  CHECK(strstr(msg, "no remesh replaced") == NULL);
  /* the place: the two triangles are the worn top and a cavity wall, and the point is the mean
   * of their six corners (archard_surface_self_intersects' "point between them", taken at the
   * refused shape: the top lower by < 0.4 um than the kept one) */
  double at[3] = {0, 0, 0};
  long long ta = -1, tb = -1;
  const char *near = strstr(msg, "near (");
  const char *pair = strstr(msg, "triangles ");
  CHECK(near && sscanf(near, "near (%lf, %lf, %lf) m", &at[0], &at[1], &at[2]) == 3);
  CHECK(pair && sscanf(pair, "triangles %lld and %lld", &ta, &tb) == 2);
  CHECK((ta == 2 || ta == 3) && tb >= 12 && tb < 24);
  if (ta >= 0 && ta < 24 && tb >= 0 && tb < 24)
    for (int k = 0; k < 3; k++) {
      double mean = 0;
      for (int m = 0; m < 3; m++)
        mean += (x1[3 * tris[3 * ta + m] + k] + x1[3 * tris[3 * tb + m] + k]) / 6;
      CHECK_CLOSE(at[k], mean, 1e-6, "printed with 4 digits (5e-7 m at 1e-2 m) + the refused move");
    }
  /* nothing lost: the clock, the series, the shape, the fields */
  CHECK(wear_effect_clock(e) == s1);
  CHECK(series_rows(s) == rows1);
  CHECK(!memcmp(wear_surface_nodes(surf), x1, sizeof x1));
  CHECK(!memcmp(wear_field_data(depth), d1, sizeof d1));
  /* and it stays stopped; a checkpoint written now loads, has it all, and stops the same way */
  CHECK(wear_scene_step(s) == WEAR_ERR_MESH);
  CHECK(strstr(wear_ctx_last_error(ctx), "even right after a remesh") != NULL);
  TestScratch tmp;
  CHECK(test_scratch_make(&tmp, "archard_remeshed") == 0);
  CHECK_OK(ctx, wear_scene_checkpoint(s, tmp.h5));
  wear_scene_destroy(&s);
  WearScene *b = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, tmp.h5, &b));
  if (b) {
    CHECK_OK(ctx, wear_scene_setup(b));
    WearEffect *w = NULL;
    WearSurface *t = NULL;
    WearField *bd = NULL;
    CHECK_OK(ctx, wear_scene_effect(b, "archard", &w));
    CHECK_OK(ctx, wear_scene_surface(b, "tool", &t));
    CHECK_OK(ctx, wear_scene_field(b, "wear_depth", &bd));
    CHECK(w && wear_effect_clock(w) == s1);
    CHECK(series_rows(b) == rows1);
    CHECK(t && !memcmp(wear_surface_nodes(t), x1, sizeof x1));
    CHECK(bd && wear_field_count(bd) == 24 && !memcmp(wear_field_data(bd), d1, sizeof d1));
    CHECK(wear_scene_step(b) == WEAR_ERR_MESH);
    CHECK(!strcmp(wear_ctx_last_error(ctx), msg));
  }
  wear_scene_destroy(&b);
  test_scratch_remove(&tmp);
  wear_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  const char *what = argc > 1 ? argv[1] : "all";
  if (!strcmp(what, "all") || !strcmp(what, "corner"))
    test_corner();
  if (!strcmp(what, "all") || !strcmp(what, "tet"))
    test_tet();
  if (!strcmp(what, "all") || !strcmp(what, "plate"))
    test_plate();
  if (!strcmp(what, "all") || !strcmp(what, "tangle"))
    test_tangle();
  if (!strcmp(what, "all") || !strcmp(what, "remeshed"))
    test_remeshed();
  CHECK_DONE();
}
