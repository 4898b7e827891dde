/* Field transfer of the remesh plugin: a linear node field is reproduced to round-off on the
 * new mesh (P1 interpolation is exact for it, and every new node of a box lies inside or on the
 * old box); a smooth field converges at second order as the old mesh is refined; element and
 * face fields come out with the new sizes and their values; a 10-node mesh stays 10-node and
 * carries a quadratic field exactly. */
#include "remesh_test.h"

static double linear(const double *x) { return 1.5 + 20 * x[0] - 30 * x[1] + 45 * x[2]; }
static double quadratic(const double *x) {
  return 2 + 30 * x[0] * x[0] - 50 * x[1] * x[2] + 10 * x[2] + 400 * x[0] * x[1];
}
static double smooth(const double *x) {
  return sin(60 * x[0]) * cos(80 * x[1]) * exp(50 * x[2]);
}

int main(void) {
  WearCtx *ctx = test_ctx();
  /* 1. linear field: exact to round-off; also element and face fields */
  {
    WearMesh *m = test_box(ctx, 0.04, 0.02, 0.01, 8, 4, 2);
    WearEffect *e;
    WearScene *s = test_scene(ctx, &m, 0.003, &e);
    test_node_field(s, "hardness", linear);
    WearField *fe = NULL, *ff = NULL;
    CHECK_OK(ctx, wear_scene_add_field(s, "phase", "1", WEAR_LOC_ELEMENT, 2, NULL, &fe));
    CHECK_OK(ctx, wear_scene_add_field(s, "wear_depth", "m", WEAR_LOC_FACE, 1, NULL, &ff));
    for (int64_t i = 0; i < wear_field_count(fe); i++) {
      wear_field_data(fe)[2 * i] = 0.25;
      wear_field_data(fe)[2 * i + 1] = 0.75;
    }
    for (int64_t i = 0; i < wear_field_count(ff); i++)
      wear_field_data(ff)[i] = 1e-4;
    int64_t nold = wear_mesh_node_count(wear_scene_mesh(s));
    CHECK_OK(ctx, wear_scene_setup(s));
    double t0 = test_now();
    CHECK_OK(ctx, wear_scene_step(s));
    double dt = test_now() - t0;
    WearMesh *nm = wear_scene_mesh(s);
    int64_t nnew = wear_mesh_node_count(nm);
    CHECK(nnew != nold);
    double err = test_node_error(s, "hardness", linear);
    /* values are O(2); round-off of barycentric coordinates ~ 1e-15 relative */
    CHECK_CLOSE(err, 0, 1e-12, "P1 interpolation reproduces a linear field");
    CHECK_OK(ctx, wear_scene_field(s, "phase", &fe));
    CHECK(wear_field_count(fe) == wear_mesh_tet_count(nm));
    double perr = 0;
    for (int64_t i = 0; i < wear_field_count(fe); i++)
      perr = fmax(perr, fabs(wear_field_data(fe)[2 * i] - 0.25) +
                            fabs(wear_field_data(fe)[2 * i + 1] - 0.75));
    CHECK_CLOSE(perr, 0, 0, "a constant element field is copied");
    CHECK_OK(ctx, wear_scene_field(s, "wear_depth", &ff));
    CHECK(wear_field_count(ff) == wear_mesh_tri_count(nm));
    double werr = 0;
    for (int64_t i = 0; i < wear_field_count(ff); i++)
      werr = fmax(werr, fabs(wear_field_data(ff)[i] - 1e-4));
    CHECK_CLOSE(werr, 0, 0, "a constant face field is copied");
    printf("linear: %lld -> %lld nodes, %lld tets, max error %.3g, remesh %.2f s\n",
           (long long)nold, (long long)nnew, (long long)wear_mesh_tet_count(nm), err, dt);
    wear_scene_destroy(&s);
  }
  /* 2. smooth field from old meshes of spacing h, h/2, h/4 onto the remeshed box: the error
   * of P1 interpolation is O(h^2), so each halving divides it by about 4 */
  {
    double errs[3];
    const int ns[3] = {4, 8, 16};
    for (int k = 0; k < 3; k++) {
      int n = ns[k];
      WearMesh *m = test_box(ctx, 0.04, 0.02, 0.01, 2 * n, n, n / 2 > 0 ? n / 2 : 1);
      WearScene *s = test_scene(ctx, &m, 0.004, NULL);
      test_node_field(s, "h", smooth);
      CHECK_OK(ctx, wear_scene_setup(s));
      CHECK_OK(ctx, wear_scene_step(s));
      errs[k] = test_node_error(s, "h", smooth);
      wear_scene_destroy(&s);
    }
    double r1 = errs[0] / errs[1], r2 = errs[1] / errs[2];
    printf("smooth: max errors %.4g %.4g %.4g, ratios %.2f %.2f (order %.2f %.2f)\n", errs[0],
           errs[1], errs[2], r1, r2, log2(r1), log2(r2));
    /* second order: ratio 4; the max norm over a changing set of points scatters, so > 3 */
    CHECK(r1 > 3.0);
    CHECK(r2 > 3.0);
  }
  /* 3. a 10-node mesh: the new mesh is made quadratic too, and a quadratic field is carried by
   * the quadratic shape functions exactly */
  {
    const double lo[3] = {0, 0, 0}, hi[3] = {0.04, 0.02, 0.01};
    const int n[3] = {4, 2, 1};
    WearMesh *m = NULL;
    CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 2, &m));
    WearScene *s = test_scene(ctx, &m, 0.004, NULL);
    test_node_field(s, "q", quadratic);
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    CHECK(wear_mesh_nodes_per_tet(wear_scene_mesh(s)) == 10);
    double err = test_node_error(s, "q", quadratic);
    printf("quadratic: %lld nodes on the new 10-node mesh, max error %.3g\n",
           (long long)wear_mesh_node_count(wear_scene_mesh(s)), err);
    CHECK_CLOSE(err, 0, 1e-12, "P2 interpolation reproduces a quadratic field");
    wear_scene_destroy(&s);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
