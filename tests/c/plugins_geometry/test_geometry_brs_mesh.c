/* The ribbed sweep (BRS) with the graded size field: the same input gives the same mesh bit
 * for bit, and bad grading input is refused by name.  Every design point and corner meshed and
 * checked as a valid closed solid: test_geometry_brs_design.c. */
#include "brs_design.h"

int main(void) {
  WearCtx *ctx = test_ctx();
  /* 1. determinism: one point twice at the suite's settings, bit for bit (the corner phi 15,
   * h 2, lambda 10 mm, theta 90 deg: the cheapest of the 41) */
  {
    const double x[4] = {brs_level(0, 1), brs_level(1, 1), brs_level(2, 1), brs_level(3, 1)};
    WearScene *a = brs_scene(ctx, x, &BRS_SUITE, 1), *b = brs_scene(ctx, x, &BRS_SUITE, 1);
    WearMesh *ma = a ? wear_scene_mesh(a) : NULL, *mb = b ? wear_scene_mesh(b) : NULL;
    CHECK(ma && mb);
    if (ma && mb) {
      const int64_t n = wear_mesh_node_count(ma), t = wear_mesh_tet_count(ma);
      const int64_t nb = wear_mesh_tri_count(ma);
      CHECK(n == wear_mesh_node_count(mb) && t == wear_mesh_tet_count(mb) &&
            nb == wear_mesh_tri_count(mb));
      if (n == wear_mesh_node_count(mb) && t == wear_mesh_tet_count(mb) &&
          nb == wear_mesh_tri_count(mb)) {
        CHECK(memcmp(wear_mesh_nodes(ma), wear_mesh_nodes(mb), sizeof(double) * 3 * n) == 0);
        CHECK(memcmp(wear_mesh_tets(ma), wear_mesh_tets(mb), sizeof(int64_t) * 4 * t) == 0);
        CHECK(memcmp(wear_mesh_tris(ma), wear_mesh_tris(mb), sizeof(int64_t) * 3 * nb) == 0);
      }
      printf("determinism: %lld nodes, %lld tets, twice the same\n", (long long)n,
             (long long)t);
    }
    wear_scene_destroy(&a);
    wear_scene_destroy(&b);
  }
  /* 2. bad input: a feature size without grading, a grading out of range, grading with
   * exudation */
  {
    WearEffect *e = NULL;
    WearScene *s = test_scene(ctx, "sweep", &e);
    wear_effect_set_real(e, "feature_size", 0.001);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_ARGUMENT, "feature_size = 0.001 m needs grading");
    wear_scene_destroy(&s);
    s = test_scene(ctx, "sweep", &e);
    wear_effect_set_real(e, "grading", 20);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "grading");
    wear_scene_destroy(&s);
    s = test_scene(ctx, "sweep", &e); /* exude defaults to true */
    wear_effect_set_real(e, "grading", 0.5);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_ARGUMENT, "set exude = false");
    wear_scene_destroy(&s);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
