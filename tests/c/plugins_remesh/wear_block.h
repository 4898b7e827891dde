/* The worn block of the remesh wear-loop tests (test_remesh_wear_loop.c, test_remesh_retry.c):
 * a 10 x 10 x 5 mm block (8 x 8 x 4 cells, 1.25 mm layers), its boundary as the surface
 * 'tool', one DEM window of 1 m of sliding prescribed on its top face, p = p0 (1 + x / 10 mm)
 * (0.2 to 0.4 mm of wear per 1000 m with W), archard on 'tool' and, if asked, a remesh after
 * it. */
#ifndef WEAR_REMESH_WEAR_BLOCK_H
#define WEAR_REMESH_WEAR_BLOCK_H
#include "remesh_test.h"

static const double P0 = 1e5, W = 2e-12; /* Pa; m^2/N: 0.2 mm per 1000 m at p0 */

/* The scene with the block and 'tool' carrying the window's contact_force_slip and
 * normal_impulse (per triangle: p A L and p A 1 ms). */
static WearScene *wear_block_scene(WearCtx *ctx, WearSurface **tool) {
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  WearMesh *m = test_box(ctx, 0.01, 0.01, 0.005, 8, 8, 4);
  CHECK_OK(ctx, wear_scene_set_mesh(s, &m));
  CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", NULL, tool));
  WearField *fs, *imp;
  CHECK_OK(ctx, wear_scene_add_field(s, "contact_force_slip", "N m", WEAR_LOC_SURFACE, 1, "tool",
                                     &fs));
  CHECK_OK(ctx, wear_scene_add_field(s, "normal_impulse", "N s", WEAR_LOC_SURFACE, 1, "tool",
                                     &imp));
  const double *x = wear_surface_nodes(*tool);
  const int64_t *t = wear_surface_tris(*tool);
  for (int64_t k = 0; k < wear_surface_tri_count(*tool); k++) {
    const double *a = x + 3 * t[3 * k], *b = x + 3 * t[3 * k + 1], *c = x + 3 * t[3 * k + 2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double area = 0.5 * fabs(u[0] * v[1] - u[1] * v[0]);
    double cz = (a[2] + b[2] + c[2]) / 3, cx = (a[0] + b[0] + c[0]) / 3;
    double p = fabs(cz - 0.005) < 1e-12 ? P0 * (1 + cx / 0.01) : 0;
    wear_field_data(fs)[k] = p * area * 1.0; /* a window of 1 m of sliding */
    wear_field_data(imp)[k] = p * area * 1e-3;
  }
  return s;
}

/* archard on 'tool' to 3000 m in outer steps of up to max_step; then, with_remesh, the
 * effect 'remesh' at a 1.25 mm target (*rem, may be NULL).  Returns archard. */
static WearEffect *wear_block_effects(WearCtx *ctx, WearScene *s, double max_step,
                                      int with_remesh, WearEffect **rem) {
  WearEffect *wear = NULL, *r = NULL;
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &wear));
  CHECK_OK(ctx, wear_effect_set_real(wear, "W", W));
  CHECK_OK(ctx, wear_effect_set_real(wear, "window_distance", 1.0));
  CHECK_OK(ctx, wear_effect_set_real(wear, "target_distance", 3000));
  CHECK_OK(ctx, wear_effect_set_real(wear, "max_step", max_step));
  if (with_remesh) {
    CHECK_OK(ctx, wear_scene_add_effect(s, "remesh", "remesh", &r));
    CHECK_OK(ctx, wear_effect_set_real(r, "target_edge", 0.00125));
  }
  if (rem)
    *rem = r;
  return wear;
}
#endif
