/* The wear loop through remeshes: archard wears the top of a block (surface 'tool', the mesh's
 * boundary, moving the mesh nodes with it), remesh re-tetrahedralises and rebuilds 'tool' from
 * the new boundary, three cycles.  Checked: each remesh carries the surface (same handle, name
 * and motion, new generation), conserves the mesh volume and the extensive contact totals,
 * keeps wear_depth within the old values; the mass balance over the three cycles closes
 * (initial volume - final volume = archard's law volume, to archard's own accuracy); a
 * checkpoint after the loop loads back.  Skipped (77) when the archard plugin is not built. */
#include "../test_scratch.h"
#include "../test_series.h"
#include "wear_block.h"

/* Sum (max 0) or largest value (max 1) of a field over its entries. */
static double field_reduce(WearScene *s, const char *name, int max) {
  WearField *f;
  if (wear_scene_field(s, name, &f))
    return NAN;
  double r = 0;
  for (int64_t i = 0; i < wear_field_count(f); i++)
    r = max ? fmax(r, wear_field_data(f)[i]) : r + wear_field_data(f)[i];
  return r;
}

static double series_col(WearScene *s, const char *name, int64_t row, const char *col) {
  return test_series_at(s, name, col, row);
}

int main(void) {
  WearCtx *ctx = test_ctx();
  WearPluginInfo info;
  if (wear_ctx_plugin_by_name(ctx, "archard", &info) != WEAR_OK || !info.built) {
    printf("archard plugin not built: skipped\n");
    wear_ctx_destroy(&ctx);
    return 77;
  }
  WearSurface *tool = NULL;
  WearScene *s = wear_block_scene(ctx, &tool); /* one DEM window on the top face */
  const double vel[3] = {2, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(tool, vel, NULL, NULL));
  wear_block_effects(ctx, s, 1000, 1, NULL); /* archard 1000 m, then remesh */
  CHECK_OK(ctx, wear_scene_setup(s));
  double v0;
  CHECK_OK(ctx, wear_mesh_volume(wear_scene_mesh(s), &v0));
  const double total_fs = field_reduce(s, "contact_force_slip", 0);
  uint64_t gen = wear_surface_generation(tool);
  double depth_max_prev = 0;
  for (int cycle = 0; cycle < 3; cycle++) {
    CHECK_OK(ctx, wear_scene_step(s)); /* archard 1000 m, then remesh */
    WearSurface *now = NULL;
    CHECK_OK(ctx, wear_scene_surface(s, "tool", &now));
    CHECK(now == tool && wear_surface_generation(tool) != gen);
    gen = wear_surface_generation(tool);
    double v[3];
    CHECK_OK(ctx, wear_surface_get_motion(tool, v, NULL, NULL));
    CHECK(v[0] == 2 && v[1] == 0 && v[2] == 0);
    CHECK(wear_surface_tri_count(tool) == wear_mesh_tri_count(wear_scene_mesh(s)));
    double vb = series_col(s, "remesh", cycle, "volume_before"),
           va = series_col(s, "remesh", cycle, "volume_after");
    double carried = series_col(s, "remesh", cycle, "surfaces_carried");
    double fsum = field_reduce(s, "contact_force_slip", 0), dmax = field_reduce(s, "wear_depth", 1);
    printf("cycle %d: %lld tets, volume %.9g -> %.9g (rel %.2e), offset %.3g m, contact total "
           "rel %.2e, max wear_depth %.4g mm, min dihedral %.1f deg\n",
           cycle, (long long)wear_mesh_tet_count(wear_scene_mesh(s)), vb, va, va / vb - 1,
           series_col(s, "remesh", cycle, "volume_offset"), fsum / total_fs - 1, 1e3 * dmax,
           series_col(s, "remesh", cycle, "min_dihedral"));
    CHECK(carried == 1);
    CHECK_CLOSE(va / vb, 1, 1e-9, "the remesh conserves the volume (Newton to round-off)");
    /* extensive: the region totals are rescaled to the old ones (round-off of the sums) */
    CHECK_CLOSE(fsum / total_fs, 1, 1e-12, "contact totals carried over");
    /* intensive: nearest old triangle's value, so never above the old maximum; archard adds
     * depth each cycle, so it grows */
    CHECK(dmax > depth_max_prev && dmax < 3 * 0.4e-3 * 1.05);
    depth_max_prev = dmax;
    CHECK(series_col(s, "remesh", cycle, "min_dihedral") > 5.0);
    CHECK(series_col(s, "remesh", cycle, "max_radius_edge") < 3.0);
  }
  double v3;
  CHECK_OK(ctx, wear_mesh_volume(wear_scene_mesh(s), &v3));
  double vlaw = series_col(s, "archard", -1, "volume_law");
  /* exact: W sum(F_n d_t) over 3000 m = W * 3000 * p0 * 1.5 * 1e-4 m^2 (mean of 1 + x/10 mm
   * over the top) */
  const double exact = W * 3000 * P0 * 1.5 * 1e-4;
  printf("mass balance: V0 - V3 = %.9g m^3, archard law %.9g, exact %.9g\n", v0 - v3, vlaw,
         exact);
  CHECK_CLOSE(vlaw / exact, 1, 1e-9, "law volume: the carried contact totals are the prescribed");
  /* archard's own accuracy of the volume between the shapes is 1 % (its issue); the remeshes
   * add round-off only */
  CHECK_CLOSE((v0 - v3) / vlaw, 1, 0.01, "mass balance over three wear/remesh cycles");
  CHECK_OK(ctx, wear_mesh_check(wear_scene_mesh(s)));

  /* a checkpoint after the loop loads back with the carried surface and its fields */
  TestScratch tmp;
  CHECK(test_scratch_make(&tmp, "remesh_loop") == 0);
  CHECK_OK(ctx, wear_scene_checkpoint(s, tmp.h5));
  WearScene *b = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, tmp.h5, &b));
  WearSurface *bt = NULL;
  if (b)
    CHECK_OK(ctx, wear_scene_surface(b, "tool", &bt));
  if (bt) {
    CHECK(wear_surface_tri_count(bt) == wear_surface_tri_count(tool));
    CHECK_CLOSE(field_reduce(b, "contact_force_slip", 0) / total_fs, 1, 1e-12,
                "checkpointed field");
  }
  wear_scene_destroy(&b);
  test_scratch_remove(&tmp);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
