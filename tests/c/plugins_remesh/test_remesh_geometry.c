/* Geometry kept by a remesh without wear: for a box (planar faces, as most of a chisel) the
 * volume and every region's area to 0.1 % and the sharp edges to 0.5 % in total length; for a
 * faceted cylinder the same bounds: rims kept node by node (corner_angle), the volume the new
 * facets lose across the old ridges of the curved side restored by the per-region normal
 * offset (conserve_volume), whose size is bounded by the chord sag; element quality after
 * remeshing with the floor the plugin holds. */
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
  CHECK(nrows == 1 && ncols == 18);
  if (nrows < 1 || ncols != 18)
    return;
  printf("%s quality: %lld tets, min dihedral %.2f deg, max dihedral %.2f deg, max radius-edge "
         "%.3f, max aspect %.2f, mean aspect %.3f, inverted %lld, degenerate %lld; boundary "
         "nodes snapped onto the surface %.0f, snaps undone %.0f\n",
         what, (long long)q.ntets, q.min_dihedral_deg, q.max_dihedral_deg, row[5],
         q.max_aspect_ratio, q.mean_aspect_ratio, (long long)q.ninverted,
         (long long)q.ndegenerate, row[16], row[17]);
  /* the snap's counts are counts (the undo itself: remesh_snap, with hand-made slivers) */
  CHECK(row[16] >= 0 && row[17] >= 0 && row[16] == floor(row[16]) && row[17] == floor(row[17]));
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
    WearEffect *eff = NULL;
    WearScene *s = test_scene(ctx, &m, 0.003, &eff); /* rim segments 2.6 mm */
    if (getenv("REMESH_FACET_DISTANCE")) /* for the study in docs/remesh.md */
      wear_effect_set_real(eff, "facet_distance", atof(getenv("REMESH_FACET_DISTANCE")));
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    WearMesh *nm = wear_scene_mesh(s);
    double v1, e1 = test_region_edge_length(nm);
    CHECK_OK(ctx, wear_mesh_volume(nm, &v1));
    printf("cylinder: volume %.9g -> %.9g (rel %.2e); rim length %.9g -> %.9g (rel %.2e)\n", v0,
           v1, v1 / v0 - 1, e0, e1, e1 / e0 - 1);
    /* without the correction, the chords across the 24 side ridges (15 deg each) at a 3 mm
     * target on a 10 mm radius lose ~2 % of the volume (sag c^2 / (8 R) ~ 1 % of the radius);
     * the per-region normal offset restores it: 0.1 % is the bound, the Newton solve
     * reaches round-off */
    CHECK_CLOSE(v1 / v0, 1, 1e-3, "volume kept to 0.1 % (conserve_volume)");
    CHECK_CLOSE(e1 / e0, 1, 5e-3, "rims kept to 0.5 % in length");
    const double *row = NULL;
    const char *cols = NULL;
    int64_t nrows = 0;
    int ncols = 0;
    CHECK_OK(ctx, wear_scene_series(s, "remesh", &nrows, &ncols, &row, &cols));
    if (nrows == 1 && ncols == 18) {
      double sag = 0.003 * 0.003 / (8 * 0.01);
      printf("  meshed volume rel %.2e, offset %.3g m (sag of a 3 mm chord %.3g m)\n",
             row[13] / v0 - 1, row[14], sag);
      /* the offset is the mean chord deficit, never more than the sag of a target-long chord
       * (the shape changes by less than the faceting error it corrects) */
      CHECK(row[14] > 0 && row[14] < sag);
      CHECK(row[13] < v0); /* before the correction the chords had lost volume */
    }
    for (int r = 0; r < 3; r++) {
      double a1 = test_region_area(nm, names[r]);
      printf("  area %s %.9g -> %.9g (rel %.2e)\n", names[r], a0[r], a1, a1 / a0[r] - 1);
      CHECK_CLOSE(a1 / a0[r], 1, 1e-3, "region area kept to 0.1 %");
    }
    check_quality(ctx, s, "cylinder");
    wear_scene_destroy(&s);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
