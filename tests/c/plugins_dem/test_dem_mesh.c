/* Particle-triangle contact without double push, through the public API.  The same sphere on
 * the plane z = 0 given as
 *   - a plane wall,
 *   - one large triangle,
 *   - a square of 2 triangles, the sphere on the shared diagonal,
 *   - a 10 x 10 grid of 200 triangles, the sphere on an edge and on a vertex shared by six,
 * (a) resting under gravity: the same overlap, and the force on the surface (series force_z)
 *     is -m g, not twice that;
 * (b) dropped at 0.5 m/s: the same rebound speed;
 * and a sphere in a 90-degree concave corner of a 2-face surface touches both faces. */
#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3, L = 0.01;

typedef struct Result {
  double z_rest, fz_rest, v_out;
} Result;

/* kind: 0 plane wall, 1 one triangle, 2 two triangles, 3 grid; (px, py) sphere position */
static void add_surface(WearScene *s, int kind) {
  WearCtx *ctx = wear_scene_ctx(s);
  WearSurface *surf;
  if (kind == 1) {
    double xyz[9] = {-L, -L, 0, 3 * L, -L, 0, -L, 3 * L, 0};
    int64_t tri[3] = {0, 1, 2};
    CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 3, xyz, 1, tri, NULL, &surf));
  } else if (kind == 2) {
    double xyz[12] = {-L, -L, 0, L, -L, 0, L, L, 0, -L, L, 0};
    int64_t tri[6] = {0, 1, 2, 0, 2, 3}; /* shared edge 0-2: the diagonal y = x */
    CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 4, xyz, 2, tri, NULL, &surf));
  } else if (kind == 3) {
    enum { N = 10 };
    double xyz[(N + 1) * (N + 1) * 3];
    int64_t tri[2 * N * N * 3];
    for (int j = 0; j <= N; j++)
      for (int i = 0; i <= N; i++) {
        double *p = xyz + 3 * (j * (N + 1) + i);
        p[0] = -L + 2 * L * i / N;
        p[1] = -L + 2 * L * j / N;
        p[2] = 0;
      }
    int t = 0;
    for (int j = 0; j < N; j++)
      for (int i = 0; i < N; i++) {
        int64_t a = j * (N + 1) + i, b = a + 1, c = a + N + 2, d = a + N + 1;
        int64_t q[6] = {a, b, c, a, c, d};
        memcpy(tri + 6 * t++, q, sizeof q);
      }
    CHECK_OK(ctx, wear_scene_add_surface(s, "tool", (N + 1) * (N + 1), xyz, 2 * N * N, tri, NULL,
                                         &surf));
  }
}

static Result run(int kind, double px, double py) {
  Result res = {0, 0, 0};
  for (int drop = 0; drop < 2; drop++) {
    WearCtx *ctx = dem_ctx();
    WearEffect *eff;
    WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.5, 0.0, &eff);
    wear_effect_set_string(eff, "rolling", "none");
    if (kind == 0)
      wear_effect_set_string(eff, "walls", "0,0,0, 0,0,1");
    add_surface(s, kind);
    if (drop) {
      wear_effect_set_real(eff, "gravity_z", 0);
      wear_effect_set_real(eff, "duration", 2e-4);
      dem_add(s, px, py, R + 1e-5, R, RHO, 0, 0, -0.5);
    } else {
      wear_effect_set_real(eff, "duration", 0.02);
      dem_add(s, px, py, R, R, RHO, 0, 0, 0);
    }
    CHECK_OK(ctx, wear_scene_setup(s));
    CHECK_OK(ctx, wear_scene_run(s, 5));
    if (drop) {
      res.v_out = dem_arr(s, WEAR_P_VELOCITY)[2];
    } else {
      res.z_rest = dem_arr(s, WEAR_P_POSITION)[2];
      /* force on the surface; for the wall: minus the contact part of the particle's force */
      res.fz_rest = kind ? dem_series_last(s, "force_end_z")
                         : -(dem_arr(s, WEAR_P_FORCE)[2] + dem_arr(s, WEAR_P_MASS)[0] * 9.81);
      if (kind)
        CHECK(dem_series_last(s, "contacts_end") == 1);
    }
    wear_scene_destroy(&s);
    wear_ctx_destroy(&ctx);
  }
  return res;
}

static void corner(void) {
  /* floor z = 0 (x in [0, L]) and wall x = 0 (z in [0, L]) as one surface, sphere in the
   * corner touching both: both contacts stay (a concave corner is not a double push) */
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.0, 0.0, &eff);
  wear_effect_set_real(eff, "gravity_z", 0);
  wear_effect_set_real(eff, "duration", 1e-5);
  double xyz[18] = {0, -L, 0, L, -L, 0, L, L, 0, 0, L, 0, 0, -L, L, 0, L, L};
  int64_t tri[12] = {0, 1, 2, 0, 2, 3, 0, 3, 5, 0, 5, 4};
  WearSurface *surf;
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 6, xyz, 4, tri, NULL, &surf));
  dem_add(s, 0.999 * R, 0, 0.999 * R, R, RHO, 0, 0, 0);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  const double *f = dem_arr(s, WEAR_P_FORCE);
  printf("concave corner: contacts %.0f, force on the sphere (%.4e, %.4e, %.4e) N\n",
         dem_series_last(s, "contacts_end"), f[0], f[1], f[2]);
  CHECK(dem_series_last(s, "contacts_end") == 2);
  CHECK(f[0] > 0 && f[2] > 0);
  CHECK_CLOSE(f[0] / f[2], 1, 1e-9, "symmetric corner");
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

int main(void) {
  const double mg = dem_sphere_mass(R, RHO) * 9.81;
  Result ref = run(0, 0.1 * L, 0.3 * L);
  printf("plane wall: z_rest %.9e m, F %.6e N (m g %.6e), rebound %.9f m/s\n", ref.z_rest,
         ref.fz_rest, mg, ref.v_out);
  CHECK_CLOSE(-ref.fz_rest / mg, 1, 1e-6, "at rest the wall carries m g");
  struct {
    int kind;
    double x, y;
    const char *what;
  } cases[] = {
      {1, 0.1 * L, 0.3 * L, "1 triangle"},
      {2, 0.3 * L, 0.3 * L, "2 triangles, on the shared edge"},
      {2, -0.5 * L, 0.5 * L, "2 triangles, inside one"},
      {3, 0.1 * L, 0.1 * L, "200 triangles, on the diagonal edge"},
      {3, 0.0, 0.0, "200 triangles, on a vertex shared by 6"},
      {3, 0.0, 0.05 * L, "200 triangles, on a grid edge"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    Result r = run(cases[k].kind, cases[k].x, cases[k].y);
    printf("%-40s z_rest %.9e m (%+.2e), F on surface %.6e N (%+.2e of m g), rebound %.9f m/s "
           "(%+.2e)\n",
           cases[k].what, r.z_rest, r.z_rest - ref.z_rest, r.fz_rest, -r.fz_rest / mg - 1,
           r.v_out, r.v_out / ref.v_out - 1);
    CHECK_CLOSE(r.z_rest, ref.z_rest, 1e-12, "same overlap as on a plane wall");
    CHECK_CLOSE(-r.fz_rest / mg, 1, 1e-6, "one push: the surface carries m g, not 2 m g");
    CHECK_CLOSE(r.v_out / ref.v_out, 1, 1e-9, "same rebound as on a plane wall");
  }
  corner();
  CHECK_DONE();
}
