/* Geometry kept by a remesh without wear: for a box (planar faces, as most of a chisel) the
 * volume and every region's area to 0.1 % and the sharp edges to 0.5 % in total length; for a
 * faceted cylinder the rims (kept node by node: corner_angle) and the flat ends to the same
 * bounds, while the curved side loses volume where the new facets cut across the old ridges (a
 * documented limit, bounded here); element quality after remeshing with the floor the plugin
 * holds. */
#include "remesh_test.h"

static const char *box_regions[6] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};

/* Quality floor held by Mesh_3 with radius-edge 3, perturbation and exudation (measured
 * values are printed; the floors leave a margin for other inputs of this size). */
#define MIN_DIHEDRAL_FLOOR 5.0
#define MAX_RADIUS_EDGE_CEIL 3.0

static void check_quality(WearCtx *ctx, WearScene *s, const char *what) {
  WearMeshQuality q;
  CHECK_OK(ctx, wear_mesh_quality(wear_scene_mesh(s), &q));
  int64_t nrows = 0;
  int ncols = 0;
  const double *row = NULL;
  const char *cols = NULL;
  CHECK_OK(ctx, wear_scene_series(s, "remesh", &nrows, &ncols, &row, &cols));
  CHECK(nrows == 1 && ncols == 13);
  if (nrows < 1 || ncols != 13)
    return;
  printf("%s quality: %lld tets, min dihedral %.2f deg, max dihedral %.2f deg, max radius-edge "
         "%.3f, max aspect %.2f, mean aspect %.3f, inverted %lld, degenerate %lld\n",
         what, (long long)q.ntets, q.min_dihedral_deg, q.max_dihedral_deg, row[5],
         q.max_aspect_ratio, q.mean_aspect_ratio, (long long)q.ninverted,
         (long long)q.ndegenerate);
  CHECK(q.ninverted == 0 && q.ndegenerate == 0);
  CHECK_OK(ctx, wear_mesh_check(wear_scene_mesh(s)));
  CHECK(q.min_dihedral_deg > MIN_DIHEDRAL_FLOOR);
  CHECK(row[5] < MAX_RADIUS_EDGE_CEIL);
  CHECK_CLOSE(row[4], q.min_dihedral_deg, 1e-9, "the series reports the core's quality");
}

int main(void) {
  WearCtx *ctx = test_ctx();
  /* 1. a box: planar faces, 12 sharp edges that are also region boundaries */
  {
    const double L[3] = {0.04, 0.02, 0.01};
    WearMesh *m = test_box(ctx, L[0], L[1], L[2], 8, 4, 2);
    double v0, a0[6];
    wear_mesh_volume(m, &v0);
    for (int r = 0; r < 6; r++)
      a0[r] = test_region_area(m, box_regions[r]);
    double e0 = test_region_edge_length(m);
    WearScene *s = test_scene(ctx, &m, 0.0025, NULL);
    CHECK_OK(ctx, wear_scene_setup(s));
    double t0 = test_now();
    CHECK_OK(ctx, wear_scene_step(s));
    double dt = test_now() - t0;
    WearMesh *nm = wear_scene_mesh(s);
    double v1;
    CHECK_OK(ctx, wear_mesh_volume(nm, &v1));
    printf("box: volume %.9g -> %.9g (rel %.2e), remesh %.2f s\n", v0, v1, v1 / v0 - 1, dt);
    CHECK_CLOSE(v1 / v0, 1, 1e-3, "volume kept to 0.1 %");
    for (int r = 0; r < 6; r++) {
      double a1 = test_region_area(nm, box_regions[r]);
      printf("  area %s %.9g -> %.9g (rel %.2e)\n", box_regions[r], a0[r], a1, a1 / a0[r] - 1);
      CHECK_CLOSE(a1 / a0[r], 1, 1e-3, "region area kept to 0.1 %");
    }
    double e1 = test_region_edge_length(nm);
    printf("  sharp/region edge length %.9g -> %.9g (rel %.2e), exact %.9g\n", e0, e1,
           e1 / e0 - 1, 4 * (L[0] + L[1] + L[2]));
    CHECK_CLOSE(e1 / e0, 1, 5e-3, "sharp edges kept to 0.5 % in length");
    check_quality(ctx, s, "box");
    wear_scene_destroy(&s);
  }
  /* 2. a cylinder: a curved (faceted) side, two sharp rims */
  {
    WearMesh *m = NULL;
    CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.01, 0.02, 3, 4, 1, &m));
    double v0, e0 = test_region_edge_length(m);
    wear_mesh_volume(m, &v0);
    double a0[3];
    const char *names[3] = {"side", "bottom", "top"};
    for (int r = 0; r < 3; r++)
      a0[r] = test_region_area(m, names[r]);
    WearScene *s = test_scene(ctx, &m, 0.003, NULL); /* rim segments 2.6 mm */
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    WearMesh *nm = wear_scene_mesh(s);
    double v1, e1 = test_region_edge_length(nm);
    CHECK_OK(ctx, wear_mesh_volume(nm, &v1));
    printf("cylinder: volume %.9g -> %.9g (rel %.2e); rim length %.9g -> %.9g (rel %.2e)\n", v0,
           v1, v1 / v0 - 1, e0, e1, e1 / e0 - 1);
    /* chords across the 24 side ridges (15 deg each) at a 3 mm target on a 10 mm radius: the
     * sag c^2 / (8 R) is ~1 % of the radius, ~2 % of the volume */
    CHECK(v1 < v0 * (1 + 1e-9) && v1 > 0.975 * v0);
    CHECK_CLOSE(e1 / e0, 1, 5e-3, "rims kept to 0.5 % in length");
    for (int r = 0; r < 3; r++) {
      double a1 = test_region_area(nm, names[r]);
      printf("  area %s %.9g -> %.9g (rel %.2e)\n", names[r], a0[r], a1, a1 / a0[r] - 1);
      if (r > 0)
        CHECK_CLOSE(a1 / a0[r], 1, 1e-3, "flat ends inside exact rims kept to 0.1 %");
      else
        CHECK(a1 < a0[r] * (1 + 1e-9) && a1 > 0.98 * a0[r]); /* chords of the side */
    }
    check_quality(ctx, s, "cylinder");
    wear_scene_destroy(&s);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
