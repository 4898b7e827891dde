/* The DEM drives the load through the scene path: a small steel tool body (a box mesh, its
 * boundary made the DEM's tool surface) is driven at 1 m/s through a settled bed of seed-001
 * spheres; every outer step the DEM writes its per-triangle contact_force on the surface and the
 * elastic effect maps it onto the mesh.  Checked, every step with contact:
 *   - the resultant of the nodal loads equals the DEM's force on the tool (its series) and the
 *     sum of contact_force, to round-off;
 *   - their moment equals that of the triangle forces at the triangles' reference centroids;
 *   - the draft points against the motion, and the clamped tool deflects the way it is pushed.
 * Skipped (exit 77) where the DEM plugin is not built or does not provide contact_force. */
#include <stdint.h>

#include "elastic_test.h"
#include "wear/plugin.h"

static uint64_t lcg;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

static const double BX = 0.04, BY = 0.024, R = 1.5e-3;

static double series_last(WearScene *s, const char *series, const char *col) {
  int64_t nrows;
  int ncols;
  const double *data;
  const char *cols;
  if (wear_scene_series(s, series, &nrows, &ncols, &data, &cols) != WEAR_OK || nrows == 0)
    return NAN;
  char want[64];
  snprintf(want, sizeof want, "%s[", col);
  int k = 0;
  for (const char *c = cols; c && *c; k++) {
    if (!strncmp(c, want, strlen(want)))
      return data[(nrows - 1) * ncols + k];
    c = strchr(c, ',');
    if (!c)
      break;
    c++;
  }
  return NAN;
}

/* 1 when the comma-separated list holds the name exactly. */
static int has_token(const char *list, const char *name) {
  size_t n = strlen(name);
  for (const char *c = list; c && *c;) {
    while (*c == ' ' || *c == ',')
      c++;
    const char *end = strchr(c, ',');
    size_t len = end ? (size_t)(end - c) : strlen(c);
    if (len == n && !strncmp(c, name, n))
      return 1;
    c = end;
  }
  return 0;
}

int main(void) {
  WearCtx *ctx = test_ctx();
  CHECK(ctx != NULL);
  (void)test_scene; /* the scene is built here with two effects */
  WearPluginInfo info;
  if (wear_ctx_plugin_by_name(ctx, "dem", &info) != WEAR_OK || !info.built ||
      !has_token(info.provides, "contact_force")) {
    printf("skipped: the DEM plugin (with a contact_force field) is not in this build\n");
    wear_ctx_destroy(&ctx);
    return 77;
  }
  /* the tool: 2 mm thick in x, y 4..20 mm, z 3..39 mm, made 25 mm before the bed so that at
   * 1 m/s it enters it (x = 0) at t = 0.023 s */
  double lo[3] = {-0.022, 0.004, 0.003}, hi[3] = {-0.020, 0.020, 0.039};
  int n[3] = {1, 4, 6};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_set_mesh(s, &m));
  WearEffect *dem, *el;
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", &dem));
  char walls[256];
  snprintf(walls, sizeof walls, "0,0,0, 0,0,1; 0,0,0, 1,0,0; %g,0,0, -1,0,0; 0,0,0, 0,1,0; "
           "0,%g,0, 0,-1,0", BX, BY);
  CHECK_OK(ctx, wear_effect_set_string(dem, "walls", walls));
  CHECK_OK(ctx, wear_effect_set_real(dem, "duration", 0.005));
  lcg = 77;
  WearParticles *p = wear_scene_particles(s);
  const double h = 2.25 * R;
  for (int k = 0; k < 5; k++)
    for (int j = 0; j < (int)(BY / h); j++)
      for (int i = 0; i < (int)(BX / h); i++) {
        double xyz[3] = {(i + 0.5) * h + 0.05 * R * urand(), (j + 0.5) * h + 0.05 * R * urand(),
                         (k + 0.5) * h};
        double r = R * (0.95 + 0.1 * urand());
        int32_t mat = 0;
        CHECK_OK(ctx, wear_particles_add(p, 1, xyz, &r, &mat, 2550));
      }
  WearSurface *tool;
  CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "tool", NULL, &tool));
  double v[3] = {1.0, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(tool, v, NULL, NULL));
  CHECK_OK(ctx, wear_scene_add_effect(s, "stress", "elastic", &el));
  wear_effect_set_int(el, "order", 1);
  wear_effect_set_string(el, "fixed", "zmax"); /* held at the top, where a shank would be */
  wear_effect_set_string(el, "force_field", "contact_force");
  CHECK_OK(ctx, wear_scene_setup(s));
  WearField *cf;
  CHECK_OK(ctx, wear_scene_field(s, "contact_force", &cf));
  int touched = 0;
  for (int step = 0; step < 9; step++) {
    CHECK_OK(ctx, wear_scene_step(s));
    const double *F = wear_field_data(cf);
    double sum[6] = {0}, mag = 0, mmag = 0;
    for (int64_t t = 0; t < wear_field_count(cf); t++) {
      const double *X = wear_surface_nodes(tool);
      const int64_t *tri = wear_surface_tris(tool) + 3 * t;
      double c[3];
      for (int d = 0; d < 3; d++)
        c[d] = (X[3 * tri[0] + d] + X[3 * tri[1] + d] + X[3 * tri[2] + d]) / 3;
      const double *f = F + 3 * t;
      sum[0] += f[0];
      sum[1] += f[1];
      sum[2] += f[2];
      sum[3] += c[1] * f[2] - c[2] * f[1];
      sum[4] += c[2] * f[0] - c[0] * f[2];
      sum[5] += c[0] * f[1] - c[1] * f[0];
      double fn = fabs(f[0]) + fabs(f[1]) + fabs(f[2]);
      mag += fn;
      mmag += fn * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    }
    static const char *const axis[3] = {"x", "y", "z"};
    double ef = 0, ed = 0, em = 0;
    for (int d = 0; d < 3; d++) {
      char col[32];
      snprintf(col, sizeof col, "field_force_%s", axis[d]);
      double nodal = series_last(s, "elastic", col);
      snprintf(col, sizeof col, "force_%s", axis[d]);
      double demf = series_last(s, "dem", col);
      snprintf(col, sizeof col, "field_moment_%s", axis[d]);
      double mom = series_last(s, "elastic", col);
      ef = fmax(ef, fabs(nodal - sum[d]));
      ed = fmax(ed, fabs(nodal - demf));
      em = fmax(em, fabs(mom - sum[3 + d]));
    }
    printf("t = %.3f s: DEM force (%.5g, %.5g, %.5g) N; nodal loads - contact_force %.1e N, "
           "- DEM series %.1e N, moment %.1e N m; max displacement %.3g m\n",
           series_last(s, "dem", "time"), series_last(s, "dem", "force_x"),
           series_last(s, "dem", "force_y"), series_last(s, "dem", "force_z"), ef, ed, em,
           series_last(s, "elastic", "max_displacement"));
    /* round-off of sums of ~100 triangle forces in other orders: 1e-12 of the magnitudes */
    CHECK(ef <= 1e-12 * mag + 1e-300);
    CHECK(ed <= 1e-12 * mag + 1e-300);
    CHECK(em <= 1e-12 * mmag + 1e-300);
    if (mag > 0) {
      touched++;
      CHECK(sum[0] < 0); /* the bed pushes back against the +x motion */
      /* the tool, held at its top, bends back (-x) where the bed pushes */
      const double *u = test_field(s, "displacement");
      double umin = 0;
      for (int64_t k = 0; k < wear_mesh_node_count(wear_scene_mesh(s)); k++)
        umin = fmin(umin, u[3 * k]);
      CHECK(umin < 0);
    }
  }
  CHECK(touched >= 3); /* in the bed for the last 4 of the 9 outer steps */
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
