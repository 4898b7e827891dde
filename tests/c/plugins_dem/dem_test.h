/* Helpers of the DEM plugin's tests: materials made in code, a scene with one 'dem' effect,
 * particles placed through the public API, series access.  Everything goes through the public
 * scene API (wear.h); nothing reaches into the plugin. */
#ifndef WEAR_DEM_TEST_H
#define WEAR_DEM_TEST_H
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"
#include "wear/wear.h"

static char dem_log[8192];

static void dem_log_fn(void *user, int level, const char *message) {
  (void)user;
  size_t used = strlen(dem_log);
  if (level >= WEAR_LOG_WARNING && used + strlen(message) + 2 < sizeof dem_log)
    snprintf(dem_log + used, sizeof dem_log - used, "%s\n", message);
  if (getenv("DEM_TEST_VERBOSE"))
    fprintf(stderr, "[log %d] %s\n", level, message);
}

static WearCtx *dem_ctx(void) {
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx) != WEAR_OK)
    return NULL;
  wear_ctx_set_log(ctx, dem_log_fn, NULL, WEAR_LOG_DEBUG);
  return ctx;
}

/* A material 'name' with G, nu and its contact coefficients against materials named
 * 'other'. */
static inline void dem_material(WearScene *s, const char *name, double G, double nu, const char *other,
                         double e, double mu, double mur) {
  WearMaterial *m = NULL;
  WearCtx *ctx = wear_scene_ctx(s);
  CHECK_OK(ctx, wear_material_create(ctx, name, "soil", &m));
  CHECK_OK(ctx, wear_material_set(m, "elastic.shear_modulus", "Pa", 1, &G));
  CHECK_OK(ctx, wear_material_set(m, "elastic.poisson_ratio", "1", 1, &nu));
  char key[128];
  snprintf(key, sizeof key, "contact.%s.restitution", other);
  CHECK_OK(ctx, wear_material_set(m, key, "1", 1, &e));
  snprintf(key, sizeof key, "contact.%s.static_friction", other);
  CHECK_OK(ctx, wear_material_set(m, key, "1", 1, &mu));
  snprintf(key, sizeof key, "contact.%s.rolling_friction", other);
  CHECK_OK(ctx, wear_material_set(m, key, "1", 1, &mur));
  CHECK_OK(ctx, wear_scene_add_material(s, m));
  wear_material_destroy(&m);
}

/* Scene with materials 'ball' (particles) and 'plate' (walls): G, nu for both, the given
 * coefficients for ball-ball and ball-plate. */
static inline WearScene *dem_scene(WearCtx *ctx, double G, double nu, double e, double mu, double mur,
                            WearEffect **eff) {
  WearScene *s = NULL;
  if (wear_scene_create(ctx, &s) != WEAR_OK)
    return NULL;
  dem_material(s, "ball", G, nu, "ball", e, mu, mur);
  dem_material(s, "plate", G, nu, "ball", e, mu, mur);
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", eff));
  CHECK_OK(ctx, wear_effect_set_string(*eff, "materials", "ball"));
  CHECK_OK(ctx, wear_effect_set_string(*eff, "wall_material", "plate"));
  return s;
}

static inline void dem_add(WearScene *s, double x, double y, double z, double r, double rho, double vx,
                    double vy, double vz) {
  WearParticles *p = wear_scene_particles(s);
  double xyz[3] = {x, y, z};
  int32_t mat = 0;
  CHECK_OK(wear_scene_ctx(s), wear_particles_add(p, 1, xyz, &r, &mat, rho));
  int64_t i = wear_particles_count(p) - 1;
  double *v = wear_particles_array(p, WEAR_P_VELOCITY);
  v[3 * i] = vx;
  v[3 * i + 1] = vy;
  v[3 * i + 2] = vz;
}

static inline double *dem_arr(WearScene *s, int which) {
  return wear_particles_array(wear_scene_particles(s), which);
}

/* n^3 spheres of radius R x U(0.95, 1.05) and density rho on a lattice of spacing 1.95 R (so
 * neighbours overlap) jittered by 0.05 R, velocities U(-0.5, 0.5) m/s and spins
 * U(-100, 100) rad/s, drawn from the 64-bit LCG *lcg (the same scene for the same seed). */
static inline double dem_urand(uint64_t *lcg) {
  *lcg = *lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*lcg >> 11) / 9007199254740992.0;
}
static inline void dem_jittered_lattice(WearScene *s, int n, double R, double rho,
                                        uint64_t *lcg) {
  const double h = 1.95 * R;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      for (int k = 0; k < n; k++) {
        double r = R * (0.95 + 0.1 * dem_urand(lcg));
        double x = i * h + 0.05 * R * dem_urand(lcg), y = j * h + 0.05 * R * dem_urand(lcg);
        double z = k * h + 0.05 * R * dem_urand(lcg);
        double vx = dem_urand(lcg) - 0.5, vy = dem_urand(lcg) - 0.5;
        dem_add(s, x, y, z, r, rho, vx, vy, dem_urand(lcg) - 0.5);
        double *om = dem_arr(s, WEAR_P_OMEGA);
        int64_t q = wear_particles_count(wear_scene_particles(s)) - 1;
        for (int c = 0; c < 3; c++)
          om[3 * q + c] = 200 * (dem_urand(lcg) - 0.5);
      }
}

/* Last row's value of column 'col' (prefix match on "name[") of series 'dem'. */
/* Three plane walls x, y, z = -0.97 R, normals into the first octant: on a lattice starting at
 * the origin they touch the first layer of each direction (~3 % overlap). */
static inline void dem_corner_walls(WearCtx *ctx, WearEffect *eff, double R) {
  char spec[256];
  const double w = -0.97 * R;
  snprintf(spec, sizeof spec, "%g,0,0, 1,0,0; 0,%g,0, 0,1,0; 0,0,%g, 0,0,1", w, w, w);
  CHECK_OK(ctx, wear_effect_set_string(eff, "walls", spec));
}

static inline double dem_series_last(WearScene *s, const char *col) {
  int64_t nrows;
  int ncols;
  const double *data;
  const char *cols;
  if (wear_scene_series(s, "dem", &nrows, &ncols, &data, &cols) != WEAR_OK || nrows == 0)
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

static inline double dem_sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * M_PI * r * r * r;
}
#endif
