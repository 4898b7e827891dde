/* Hard cases of the remesh plugin: the plugin is found with its parameter table; a surface
 * that wear made self-intersecting is refused with the location (the scene mesh untouched, so
 * the caller can shrink the step); the same input gives a bit-identical mesh twice; a second
 * remesh of a remeshed box works and keeps a linear field. */
#include "remesh_test.h"

static double linear(const double *x) { return 3 - 10 * x[0] + 7 * x[2]; }

int main(void) {
  WearCtx *ctx = test_ctx();
  /* 1. the descriptor */
  {
    WearPluginInfo info;
    memset(&info, 0, sizeof info);
    int rc = wear_ctx_plugin_by_name(ctx, "remesh", &info);
    CHECK_OK(ctx, rc);
    if (rc) {
      wear_ctx_destroy(&ctx);
      CHECK_DONE();
    }
    CHECK(info.built == 1);
    CHECK(info.clock == WEAR_CLOCK_ONCE);
    CHECK(strcmp(info.license, "GPL-3.0-or-later") == 0);
    CHECK(info.nparams >= 10);
    int found = 0;
    for (int i = 0; i < info.nparams; i++) {
      WearParamSpec p;
      CHECK_OK(ctx, wear_ctx_plugin_param(ctx, "remesh", i, &p));
      CHECK(p.doc && p.doc[0]);
      if (strcmp(p.name, "target_edge") == 0)
        found = strcmp(p.unit, "m") == 0;
    }
    CHECK(found);
  }
  /* 2. self-intersection: push one interior node of the top face (z = 0.01) down through the
   * bottom face; the remesh refuses and names a point near the dent */
  {
    WearMesh *m = test_box(ctx, 0.04, 0.02, 0.01, 8, 4, 2);
    double *x = wear_mesh_nodes(m);
    int64_t pick = -1;
    for (int64_t i = 0; i < wear_mesh_node_count(m); i++)
      if (fabs(x[3 * i] - 0.02) < 1e-9 && fabs(x[3 * i + 1] - 0.01) < 1e-9 &&
          fabs(x[3 * i + 2] - 0.01) < 1e-9)
        pick = i;
    CHECK(pick >= 0);
    if (pick >= 0)
      x[3 * pick + 2] = -0.004;
    uint64_t gen = wear_mesh_generation(m);
    WearScene *s = test_scene(ctx, &m, 0.003, NULL);
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_MESH, "intersects itself");
    const char *msg = wear_ctx_last_error(ctx);
    printf("self-intersection: %s\n", msg);
    const char *near = strstr(msg, "near (");
    double p[3] = {INFINITY, INFINITY, INFINITY};
    CHECK(near && sscanf(near, "near (%lf, %lf, %lf)", &p[0], &p[1], &p[2]) == 3);
    /* the dent spans one cell (5 mm) around (0.02, 0.01): the point is within two cells */
    CHECK(fabs(p[0] - 0.02) < 0.01 && fabs(p[1] - 0.01) < 0.01);
    CHECK(wear_mesh_generation(wear_scene_mesh(s)) == gen);
    wear_scene_destroy(&s);
  }
  /* 3. determinism: the same input twice gives bit-identical nodes, tets and regions */
  {
    WearMesh *out[2] = {NULL, NULL};
    WearScene *sc[2];
    for (int k = 0; k < 2; k++) {
      WearMesh *m = NULL;
      CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.01, 0.02, 3, 4, 1, &m));
      WearEffect *e = NULL;
      sc[k] = test_scene(ctx, &m, 0.003, &e);
      wear_effect_set_int(e, "seed", 7);
      CHECK_OK(ctx, wear_scene_setup(sc[k]));
      CHECK_OK(ctx, wear_scene_step(sc[k]));
      out[k] = wear_scene_mesh(sc[k]);
    }
    int64_t nn = wear_mesh_node_count(out[0]), nt = wear_mesh_tet_count(out[0]),
            nb = wear_mesh_tri_count(out[0]);
    CHECK(nn == wear_mesh_node_count(out[1]) && nt == wear_mesh_tet_count(out[1]) &&
          nb == wear_mesh_tri_count(out[1]));
    if (nn == wear_mesh_node_count(out[1]) && nt == wear_mesh_tet_count(out[1]) &&
        nb == wear_mesh_tri_count(out[1])) {
      CHECK(memcmp(wear_mesh_nodes(out[0]), wear_mesh_nodes(out[1]), 24 * (size_t)nn) == 0);
      CHECK(memcmp(wear_mesh_tets(out[0]), wear_mesh_tets(out[1]), 32 * (size_t)nt) == 0);
      CHECK(memcmp(wear_mesh_tris(out[0]), wear_mesh_tris(out[1]), 24 * (size_t)nb) == 0);
      CHECK(memcmp(wear_mesh_tri_regions(out[0]), wear_mesh_tri_regions(out[1]),
                   4 * (size_t)nb) == 0);
    }
    /* FNV-1a of the node coordinates: equal across processes too (compare two runs' output) */
    uint64_t h = 1469598103934665603ull;
    const unsigned char *bytes = (const unsigned char *)wear_mesh_nodes(out[0]);
    for (size_t i = 0; i < 24 * (size_t)nn; i++)
      h = (h ^ bytes[i]) * 1099511628211ull;
    printf("determinism: %lld nodes, %lld tets twice, node hash %016llx\n", (long long)nn,
           (long long)nt, (unsigned long long)h);
    for (int k = 0; k < 2; k++)
      wear_scene_destroy(&sc[k]);
  }
  /* 4. remeshing a remeshed box again: a linear field stays exact at the nodes inside the old
   * mesh; nodes that fall just outside it are snapped onto it, so their error is at most
   * |grad f| times the snap distance the series reports */
  {
    WearMesh *m = test_box(ctx, 0.04, 0.02, 0.01, 8, 4, 2);
    WearScene *s = test_scene(ctx, &m, 0.003, NULL);
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    test_node_field(s, "f", linear);
    CHECK_OK(ctx, wear_scene_step(s));
    int64_t nrows = 0;
    int ncols = 0;
    const double *rows = NULL;
    const char *cols = NULL;
    CHECK_OK(ctx, wear_scene_series(s, "remesh", &nrows, &ncols, &rows, &cols));
    CHECK(nrows == 2 && ncols == 18);
    if (nrows == 2 && ncols == 18) {
      double snapped = rows[ncols + 11], max_snap = rows[ncols + 12];
      double err = test_node_error(s, "f", linear);
      printf("second remesh: %g nodes snapped, at most %.3g m; max error %.3g\n", snapped,
             max_snap, err);
      CHECK(max_snap < 0.1 * 0.003); /* well under the target edge */
      CHECK(err <= sqrt(149.0) * max_snap * (1 + 1e-9) + 1e-12);
      CHECK_CLOSE(rows[ncols + 8] / rows[ncols + 7], 1, 1e-12, "planar faces: volume kept");
    }
    wear_scene_destroy(&s);
  }
  /* 5. a faceted cylinder remeshed twice (the second input is Mesh_3's own output, whose rims
   * carry collinear nodes: isotropic remeshing can leave a nearly flat triangle there, and the
   * plugin then tetrahedralises the surface as it was) */
  {
    WearMesh *m = NULL;
    CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.01, 0.02, 3, 4, 1, &m));
    double e0 = test_region_edge_length(m);
    WearScene *s = test_scene(ctx, &m, 0.003, NULL);
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    test_node_field(s, "f", linear);
    CHECK_OK(ctx, wear_scene_step(s));
    double e2 = test_region_edge_length(wear_scene_mesh(s));
    CHECK_CLOSE(e2 / e0, 1, 5e-3, "rims kept through two remeshes");
    WearMeshQuality q;
    CHECK_OK(ctx, wear_mesh_quality(wear_scene_mesh(s), &q));
    CHECK(q.ninverted == 0 && q.ndegenerate == 0 && q.min_dihedral_deg > 2.0);
    double err = test_node_error(s, "f", linear);
    int64_t nrows = 0;
    int ncols = 0;
    const double *rows = NULL;
    const char *cols = NULL;
    CHECK_OK(ctx, wear_scene_series(s, "remesh", &nrows, &ncols, &rows, &cols));
    double max_snap = nrows == 2 && ncols == 18 ? rows[ncols + 12] : INFINITY;
    printf("cylinder twice: rims %.3e, min dihedral %.2f deg, linear field error %.3g, max snap "
           "%.3g m\n", e2 / e0 - 1, q.min_dihedral_deg, err, max_snap);
    /* the volume-conserving offset of the first remesh put the side's nodes up to the offset
     * (< 0.12 mm) outside the second mesh's input: those are snapped, so the error is at most
     * |grad f| times the snap distance */
    CHECK(max_snap < 1.2e-4);
    CHECK(err <= sqrt(149.0) * max_snap * (1 + 1e-9) + 1e-12);
    CHECK_CLOSE(rows[ncols + 8] / rows[7], 1, 1e-9, "volume kept through two remeshes");
    wear_scene_destroy(&s);
  }
  /* 6. feature edges shorter than the target (a plate 12 x 12 x 1 mm, target 3 mm): the 4
   * edges 1 mm long are below the target and Mesh_3 protects them with smaller balls; volume
   * and edge length held to the bounds, quality floor held */
  {
    WearMesh *m = test_box(ctx, 0.012, 0.012, 0.001, 4, 4, 1);
    double v0, e0 = test_region_edge_length(m);
    wear_mesh_volume(m, &v0);
    WearScene *s = test_scene(ctx, &m, 0.003, NULL);
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_step(s));
    WearMesh *nm = wear_scene_mesh(s);
    double v1, e1 = test_region_edge_length(nm);
    WearMeshQuality q;
    CHECK_OK(ctx, wear_mesh_volume(nm, &v1));
    CHECK_OK(ctx, wear_mesh_quality(nm, &q));
    printf("plate 1 mm (target 3 mm): %lld tets, volume rel %.2e, edges rel %.2e, min dihedral "
           "%.2f deg\n", (long long)q.ntets, v1 / v0 - 1, e1 / e0 - 1, q.min_dihedral_deg);
    CHECK_CLOSE(v1 / v0, 1, 1e-3, "volume kept to 0.1 %");
    CHECK_CLOSE(e1 / e0, 1, 5e-3, "sharp edges kept to 0.5 %");
    CHECK(q.ninverted == 0 && q.ndegenerate == 0 && q.min_dihedral_deg > 5.0);
    wear_scene_destroy(&s);
  }
  /* 7. a wall worn almost through (6 x 6 x 0.3 mm, a tenth of the 3 mm target): Mesh_3 leaves
   * a degenerate tet between the close protected edges; the remesh stops with a message that
   * says what to do, and the scene mesh is left as it was */
  {
    WearMesh *m = test_box(ctx, 0.006, 0.006, 0.0003, 4, 4, 1);
    uint64_t gen = wear_mesh_generation(m);
    WearScene *s = test_scene(ctx, &m, 0.003, NULL);
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_MESH, "lower target_edge to the thinnest wall");
    printf("thin wall: %s\n", wear_ctx_last_error(ctx));
    CHECK(wear_mesh_generation(wear_scene_mesh(s)) == gen);
    wear_scene_destroy(&s);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
