/* The sweep: the conventional sweep (CS) is the exact polyhedron; the ribbed sweep (BRS) is the
 * CS united with its ribs by CGAL corefinement, checked closed, manifold and free of
 * self-intersection by the plugin, for every run of seed 001's Box-Behnken design (4 factors,
 * 3 levels: 24 edge points + the centre, whose 5 replicates are one geometry) and the 16
 * corners of the factor box; its volume is the CS's plus the ribs' (footprint x height).  The
 * seed's optimum is tetrahedralised at a coarse size. */
#include "geometry_test.h"

/* seed 001, section 2.3: phi 5-15 mm, h 0.5-2 mm, lambda 1-10 mm, theta 0-90 deg */
static const double LO[4] = {0.005, 0.0005, 0.001, 0}, HI[4] = {0.015, 0.002, 0.01, 90};

static double level(int f, int code) { return 0.5 * (LO[f] + HI[f]) + 0.5 * code * (HI[f] - LO[f]); }

/* The sweep's closed form (defaults of the plugin, docs/geometry.md) without ribs. */
static double cs_volume(void) {
  const double B = 0.25, al = 35 * PI / 180, c = 0.08, T = 0.006, n = 0.06;
  return T * (c * B + n * n * tan(al));
}

/* Build one sweep surface (no tets); returns the scene (NULL on failure, after a CHECK). */
static WearScene *sweep(WearCtx *ctx, int ribbed, const double x[4], int tets, double target) {
  WearEffect *e = NULL;
  WearScene *s = test_scene(ctx, "sweep", &e);
  wear_effect_set_bool(e, "ribbed", ribbed);
  if (x) {
    wear_effect_set_real(e, "phi", x[0]);
    wear_effect_set_real(e, "h", x[1]);
    wear_effect_set_real(e, "lam", x[2]);
    wear_effect_set_real(e, "theta", x[3]);
  }
  wear_effect_set_bool(e, "tetrahedralise", tets);
  wear_effect_set_real(e, "target_edge", target);
  int rc = wear_scene_setup(s);
  CHECK_OK(ctx, rc);
  if (rc) {
    fprintf(stderr, "  at phi %g h %g lam %g theta %g\n", x ? x[0] : 0, x ? x[1] : 0,
            x ? x[2] : 0, x ? x[3] : 0);
    wear_scene_destroy(&s);
  }
  return s;
}

/* Union volume against CS + ribs: the ribs' part above the plate is footprint x h, the
 * footprints are the builder's (series 'ribs' counts them); we check the volume the plugin
 * reports as exact against the surface's own divergence-theorem volume, and the exact one is
 * the CS's plus a positive rib part of at most (wing area) x h. */
static int check_union(WearScene *s, const double x[4]) {
  WearSurface *sf = NULL;
  if (wear_scene_surface(s, "tool", &sf) != WEAR_OK)
    return 1;
  const double v = test_surface_volume(sf), exact = test_series(s, "volume_exact");
  int bad = 0;
  /* corefinement rounds the new intersection points to doubles: 1e-9 relative is ~1e3
   * times their round-off, far below any rib (>= 1e-3 of the volume) */
  if (!(fabs(v - exact) <= 1e-9 * exact)) {
    fprintf(stderr, "union volume %.12g vs CS + ribs %.12g at phi %g h %g lam %g theta %g\n",
            v, exact, x[0], x[1], x[2], x[3]);
    bad = 1;
  }
  const double ribs = exact - cs_volume();
  if (!(ribs > 0 && ribs < 2 * 0.08 * 0.125 * x[1] && test_series(s, "ribs") >= 2)) {
    fprintf(stderr, "rib volume %g m^3 (%g ribs) outside (0, wing area x h)\n", ribs,
            test_series(s, "ribs"));
    bad = 1;
  }
  /* region areas through the union: rib = footprints + walls above the plate, wing = the
   * CS's less the footprints (same round-off bound as the volume) */
  const char *cols[2] = {"area_wing", "area_rib"};
  const int ids[2] = {0, 3};
  for (int k = 0; k < 2; k++) {
    double a = test_surface_area(sf, ids[k]), ea = test_series(s, cols[k]);
    if (!(fabs(a - ea) <= 1e-9 * ea)) {
      fprintf(stderr, "%s %.12g vs closed form %.12g at phi %g h %g lam %g theta %g\n",
              cols[k], a, ea, x[0], x[1], x[2], x[3]);
      bad = 1;
    }
  }
  return bad;
}

int main(void) {
  WearCtx *ctx = test_ctx();
  /* 1. CS: the exact polyhedron, by region */
  {
    WearScene *s = sweep(ctx, 0, NULL, 0, 0.004);
    WearSurface *sf = NULL;
    if (s && wear_scene_surface(s, "tool", &sf) == WEAR_OK) {
      const double B = 0.25, al = 35 * PI / 180, c = 0.08, T = 0.006, n = 0.06;
      const double Lx = 0.5 * B / tan(al), k = tan(al);
      CHECK_CLOSE(test_surface_volume(sf), cs_volume(), 1e-12 * cs_volume(), "round-off");
      const double a_edge = 2 * T * hypot(Lx, B / 2);
      const double a_shank = 2 * n * n * k + 2 * n * k * T;
      const double a_wing = 2 * c * B + 2 * c * T + 2 * T * hypot(Lx - n, B / 2 - n * k);
      CHECK_CLOSE(test_surface_area(sf, 0), a_wing, 1e-12 * a_wing, "wing, closed form");
      CHECK_CLOSE(test_surface_area(sf, 1), a_edge, 1e-12 * a_edge, "cutting edges");
      CHECK_CLOSE(test_surface_area(sf, 2), a_shank, 1e-12 * a_shank, "shank neck");
    }
    wear_scene_destroy(&s);
  }
  /* 2. the Box-Behnken design and the corners: every union valid, volume = CS + ribs */
  {
    double t0 = test_now();
    int runs = 0, failed = 0;
    for (int a = 0; a < 4; a++)
      for (int b = a + 1; b < 4; b++)
        for (int ca = -1; ca <= 1; ca += 2)
          for (int cb = -1; cb <= 1; cb += 2) {
            double x[4];
            for (int f = 0; f < 4; f++)
              x[f] = level(f, f == a ? ca : f == b ? cb : 0);
            WearScene *s = sweep(ctx, 1, x, 0, 0.004);
            failed += !s || check_union(s, x);
            wear_scene_destroy(&s);
            runs++;
          }
    {
      double x[4] = {level(0, 0), level(1, 0), level(2, 0), level(3, 0)};
      WearScene *s = sweep(ctx, 1, x, 0, 0.004);
      failed += !s || check_union(s, x);
      wear_scene_destroy(&s);
      runs++;
    }
    double t_bb = test_now() - t0;
    for (int corner = 0; corner < 16; corner++) {
      double x[4];
      for (int f = 0; f < 4; f++)
        x[f] = level(f, (corner >> f) & 1 ? 1 : -1);
      WearScene *s = sweep(ctx, 1, x, 0, 0.004);
      failed += !s || check_union(s, x);
      wear_scene_destroy(&s);
      runs++;
    }
    printf("Box-Behnken (25 distinct runs) %.1f s, with the 16 corners %d runs %.1f s, %d "
           "failed\n", t_bb, runs, test_now() - t0, failed);
    CHECK(runs == 41 && failed == 0);
  }
  /* 3. the seed's optimum tetrahedralised at a coarse size */
  {
    double x[4] = {0.00888, 0.00105, 0.00301, 34.46};
    double t0 = test_now();
    WearScene *s = sweep(ctx, 1, x, 1, 0.005);
    if (s) {
      WearMesh *m = wear_scene_mesh(s);
      double v = 0;
      CHECK_OK(ctx, wear_mesh_volume(m, &v));
      double exact = test_series(s, "volume_exact");
      double area = 0;
      for (int r = 0; r < 4; r++)
        area += test_region_area(m, wear_mesh_region_name(m, r));
      /* every face is flat and every edge protected: the mesh's volume is the polyhedron's up
       * to the facet-distance bound (target / 10 x area) */
      CHECK_CLOSE(v, exact, 0.0005 * area, "facet_distance x boundary area");
      CHECK(test_region_area(m, "rib") > 0 && test_region_area(m, "edge") > 0);
      WearMeshQuality q;
      CHECK_OK(ctx, wear_mesh_quality(m, &q));
      CHECK(q.ninverted == 0 && q.min_dihedral_deg > 2);
      printf("BRS optimum at 5 mm: %lld nodes, %lld tets, %g ribs, volume %.9g (exact %.9g, "
             "rel %.2e), min dihedral %.2f deg, %.1f s\n",
             (long long)wear_mesh_node_count(m), (long long)wear_mesh_tet_count(m),
             test_series(s, "ribs"), v, exact, (v - exact) / exact, q.min_dihedral_deg,
             test_now() - t0);
    }
    wear_scene_destroy(&s);
  }
  /* 4. a rib taller than the plate is thick is refused by name */
  {
    WearEffect *e = NULL;
    WearScene *s = test_scene(ctx, "sweep", &e);
    wear_effect_set_bool(e, "ribbed", 1);
    wear_effect_set_real(e, "sweep_thickness", 0.002);
    wear_effect_set_real(e, "h", 0.002);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "h = 0.002 m");
    wear_scene_destroy(&s);
    s = test_scene(ctx, "sweep", &e);
    wear_effect_set_real(e, "phi", 0.02); /* outside seed 001's 5-15 mm */
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "phi");
    wear_scene_destroy(&s);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
