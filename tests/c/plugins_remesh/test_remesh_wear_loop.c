/* The wear loop through remeshes: archard wears the top of a block (surface 'tool', the mesh's
 * boundary, moving the mesh nodes with it), remesh re-tetrahedralises and rebuilds 'tool' from
 * the new boundary, three cycles.  Checked: each remesh carries the surface (same handle, name
 * and motion, new generation), conserves the mesh volume and the extensive contact totals,
 * keeps wear_depth within the old values; the mass balance over the three cycles closes
 * (initial volume - final volume = archard's law volume, to archard's own accuracy); a
 * checkpoint after the loop loads back.  Skipped (77) when the archard plugin is not built. */
#include <unistd.h>

#include "remesh_test.h"

static const double P0 = 1e5, W = 2e-12; /* Pa; m^2/N: 0.2 mm per 1000 m at p0 */

static double series_col(WearScene *s, const char *name, int64_t row, const char *col) {
  int64_t nrows;
  int ncols;
  const double *d;
  const char *cols;
  if (wear_scene_series(s, name, &nrows, &ncols, &d, &cols) != WEAR_OK || row >= nrows)
    return NAN;
  if (row < 0)
    row = nrows - 1;
  size_t n = strlen(col);
  int k = 0;
  for (const char *p = cols; *p; k++) {
    if (!strncmp(p, col, n) && p[n] == '[')
      return d[row * ncols + k];
    p = strchr(p, ',');
    if (!p)
      break;
    p++;
  }
  return NAN;
}

static double field_sum(WearScene *s, const char *name) {
  WearField *f;
  if (wear_scene_field(s, name, &f))
    return NAN;
  double sum = 0;
  for (int64_t i = 0; i < wear_field_count(f); i++)
    sum += wear_field_data(f)[i];
  return sum;
}

static double field_max(WearScene *s, const char *name) {
  WearField *f;
  if (wear_scene_field(s, name, &f))
    return NAN;
  double m = 0;
  for (int64_t i = 0; i < wear_field_count(f); i++)
    m = fmax(m, wear_field_data(f)[i]);
  return m;
}

int main(void) {
  WearCtx *ctx = test_ctx();
  WearPluginInfo info;
  if (wear_ctx_plugin_by_name(ctx, "archard", &info) != WEAR_OK || !info.built) {
    printf("archard plugin not built: skipped\n");
    wear_ctx_destroy(&ctx);
    return 77;
  }
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  WearMesh *m = test_box(ctx, 0.01, 0.01, 0.005, 8, 8, 4);
  CHECK_OK(ctx, wear_scene_set_mesh(s, &m));
  WearSurface *tool = NULL;
  CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", NULL, &tool));
  const double vel[3] = {2, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(tool, vel, NULL, NULL));
  /* one DEM window on the top face: p = p0 (1 + x / 10 mm), sliding 1 m */
  WearField *fs, *imp;
  CHECK_OK(ctx, wear_scene_add_field(s, "contact_force_slip", "N m", WEAR_LOC_SURFACE, 1, "tool",
                                     &fs));
  CHECK_OK(ctx, wear_scene_add_field(s, "normal_impulse", "N s", WEAR_LOC_SURFACE, 1, "tool",
                                     &imp));
  {
    const double *x = wear_surface_nodes(tool);
    const int64_t *t = wear_surface_tris(tool);
    for (int64_t k = 0; k < wear_surface_tri_count(tool); k++) {
      const double *a = x + 3 * t[3 * k], *b = x + 3 * t[3 * k + 1], *c = x + 3 * t[3 * k + 2];
      double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1],
                                                                      c[2] - a[2]};
      double nz = u[0] * v[1] - u[1] * v[0], area = 0.5 * fabs(nz);
      double cz = (a[2] + b[2] + c[2]) / 3, cx = (a[0] + b[0] + c[0]) / 3;
      double p = fabs(cz - 0.005) < 1e-12 ? P0 * (1 + cx / 0.01) : 0;
      wear_field_data(fs)[k] = p * area * 1.0;
      wear_field_data(imp)[k] = p * area * 1e-3;
    }
  }
  WearEffect *wear = NULL, *rem = NULL;
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &wear));
  CHECK_OK(ctx, wear_effect_set_real(wear, "W", W));
  CHECK_OK(ctx, wear_effect_set_real(wear, "window_distance", 1.0));
  CHECK_OK(ctx, wear_effect_set_real(wear, "target_distance", 3000));
  CHECK_OK(ctx, wear_effect_set_real(wear, "max_step", 1000));
  CHECK_OK(ctx, wear_scene_add_effect(s, "remesh", "remesh", &rem));
  CHECK_OK(ctx, wear_effect_set_real(rem, "target_edge", 0.00125));
  CHECK_OK(ctx, wear_scene_setup(s));
  double v0;
  CHECK_OK(ctx, wear_mesh_volume(wear_scene_mesh(s), &v0));
  const double total_fs = field_sum(s, "contact_force_slip");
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
    double fsum = field_sum(s, "contact_force_slip"), dmax = field_max(s, "wear_depth");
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
  char path[] = "/tmp/wear_test_remesh_loop_XXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0);
  close(fd);
  char h5[64], xdmf[64];
  snprintf(h5, sizeof h5, "%s.h5", path);
  snprintf(xdmf, sizeof xdmf, "%s.xdmf", path);
  CHECK_OK(ctx, wear_scene_checkpoint(s, h5));
  WearScene *b = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, h5, &b));
  WearSurface *bt = NULL;
  if (b)
    CHECK_OK(ctx, wear_scene_surface(b, "tool", &bt));
  if (bt) {
    CHECK(wear_surface_tri_count(bt) == wear_surface_tri_count(tool));
    CHECK_CLOSE(field_sum(b, "contact_force_slip") / total_fs, 1, 1e-12, "checkpointed field");
  }
  wear_scene_destroy(&b);
  unlink(h5);
  unlink(xdmf);
  unlink(path);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
