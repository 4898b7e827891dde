/* The sphere scar law through the 'archard' effect: a ball of radius R pressed with F on a
 * rigid flat and slid over s wears a flat scar of diameter d = (64 R K F s / (pi H))^(1/4)
 * (the removed cap holds (K/H) F s; scar_model.h gives the argument and the contact model).
 * Per window the test writes the contact fields a DEM window would leave on the ball's
 * triangles (sum F_n d_t, sum F_n dt) from the contact with the flat, and the effect wears the
 * ball; on three meshes the scar converges to the law. */
#include <stdio.h>

#include "../check.h"
#include "../test_ctx.h"
#include "scar_model.h"

#define HV 9.80665e6

static const double R = 0.01, F = 10, K = 2.8e-3, H_HV = 360, S_TOTAL = 10, KW = 1e13;
static const double R_MAX = 1.5e-3; /* the final scar radius is about 1 mm */

typedef struct ScarResult {
  double d, h, h_facet, cv, flat, p_ratio, rim, wall, windows, substeps;
  int npress;
} ScarResult;

static void log_quiet(void *user, int level, const char *message) {
  (void)user;
  if (level >= WEAR_LOG_WARNING || getenv("ARCHARD_TEST_VERBOSE"))
    fprintf(stderr, "[log %d] %s\n", level, message);
}

static void run_scar(int nr, double window, ScarResult *res) {
  ScarBall b;
  CHECK(scar_ball_make(&b, R, R_MAX, nr) == 0);
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  WearSurface *surf = NULL;
  WearEffect *e = NULL;
  WearField *fs, *imp;
  CHECK_OK(NULL, wear_ctx_create(&ctx));
  wear_ctx_set_log(ctx, log_quiet, NULL, WEAR_LOG_DEBUG);
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_surface(s, "ball", b.nn, b.xyz, b.nt, b.tris, NULL, &surf));
  CHECK_OK(ctx, wear_scene_add_field(s, "contact_force_slip", "N m", WEAR_LOC_SURFACE, 1, "ball", &fs));
  CHECK_OK(ctx, wear_scene_add_field(s, "normal_impulse", "N s", WEAR_LOC_SURFACE, 1, "ball", &imp));
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  CHECK_OK(ctx, wear_effect_set_string(e, "law", "archard_hardness"));
  CHECK_OK(ctx, wear_effect_set_real(e, "K", K));
  CHECK_OK(ctx, wear_effect_set_real(e, "hardness", H_HV));
  CHECK_OK(ctx, wear_effect_set_real(e, "window_distance", window));
  CHECK_OK(ctx, wear_effect_set_real(e, "window_time", window)); /* sliding at 1 m/s */
  CHECK_OK(ctx, wear_effect_set_real(e, "target_distance", S_TOTAL));
  CHECK_OK(ctx, wear_effect_set_real(e, "max_step", window));
  CHECK_OK(ctx, wear_effect_set_real(e, "min_step", window / 64));
  CHECK_OK(ctx, wear_scene_setup(s));
  const int64_t nt = wear_surface_tri_count(surf);
  const int64_t *tris = wear_surface_tris(surf);
  double *force = calloc((size_t)nt, sizeof *force);
  double t0 = test_now(), zp = 0;
  int windows = 0;
  while (wear_effect_clock(e) < S_TOTAL * (1 - 1e-12) && windows < 100000) {
    /* the window: contact with the flat on the current shape */
    zp = scar_contact(nt, tris, wear_surface_nodes(surf), KW, F, force);
    for (int64_t t = 0; t < nt; t++) {
      wear_field_data(fs)[t] = force[t] * window;
      wear_field_data(imp)[t] = force[t] * window;
    }
    int rc = wear_scene_run(s, 1);
    CHECK_OK(ctx, rc);
    windows++;
    if (rc)
      break;
  }
  res->wall = test_now() - t0;
  res->windows = windows;
  int64_t nrows = 0;
  int ncols;
  const double *rows;
  const char *cols;
  CHECK_OK(ctx, wear_scene_series(s, "archard", &nrows, &ncols, &rows, &cols));
  res->substeps = (double)nrows;
  CHECK_CLOSE(wear_effect_clock(e), S_TOTAL, 1e-9, "the target distance is reached");
  /* the scar: the flat cut at the depth of the lowest point (the centre node, on the axis by
   * symmetry) */
  const double *x = wear_surface_nodes(surf);
  res->h = x[2];
  res->d = scar_diameter_for_depth(R, res->h);
  /* the last window's pressure as each node feels it (its rate is (K/H) times the mean
   * pressure over its triangles), over the nodes whose triangles are all fully in contact:
   * uniform in the wear-steady state; and those nodes lie on one plane, to within the layer's
   * penetration (the star means are uniform, the nodal values need not be exactly) */
  zp = scar_contact(nt, tris, x, KW, F, force);
  res->rim = 0;
  const int64_t nn = wear_surface_node_count(surf);
  double *pf = calloc((size_t)nn, sizeof *pf), *pa = calloc((size_t)nn, sizeof *pa);
  unsigned char *partial = calloc((size_t)nn, 1);
  for (int64_t t = 0; t < nt; t++) {
    const int64_t *v = tris + 3 * t;
    double A, nz;
    scar_tri_penetration(x + 3 * v[0], x + 3 * v[1], x + 3 * v[2], zp, &A, &nz);
    const int full = x[3 * v[0] + 2] < zp && x[3 * v[1] + 2] < zp && x[3 * v[2] + 2] < zp;
    for (int k = 0; k < 3; k++) {
      pf[v[k]] += force[t] / 3;
      pa[v[k]] += A / 3;
      if (!full)
        partial[v[k]] = 1;
    }
  }
  double sum = 0, sum2 = 0, n = 0, zlo = INFINITY, zhi = -INFINITY;
  for (int64_t i = 0; i < nn; i++) {
    if (partial[i] || !(pa[i] > 0))
      continue;
    res->rim = fmax(res->rim, hypot(x[3 * i], x[3 * i + 1]));
    if (hypot(x[3 * i], x[3 * i + 1]) > 0.8 * 0.5 * res->d)
      continue; /* the outer ring of elements is still catching up with the growing scar */
    const double p = pf[i] / pa[i];
    sum += p;
    sum2 += p * p;
    n++;
    zlo = fmin(zlo, x[3 * i + 2]);
    zhi = fmax(zhi, x[3 * i + 2]);
  }
  const double mean = n > 0 ? sum / n : 0;
  res->npress = (int)n;
  res->cv = n > 1 ? sqrt(fmax(sum2 / n - mean * mean, 0)) / mean : INFINITY;
  res->flat = (zhi - zlo) / (mean / KW); /* in layer penetrations */
  res->p_ratio = mean / (F / (M_PI * 0.25 * res->d * res->d));
  /* the faceted ball's own cap: the depth whose flat cut of the unworn mesh holds (K/H) F s */
  {
    double lo = 0, hi = 4 * res->h, V = K / (H_HV * HV) * F * S_TOTAL;
    for (int it = 0; it < 80; it++) {
      const double mid = 0.5 * (lo + hi);
      double vol = 0;
      for (int64_t t = 0; t < nt; t++) {
        double A, nz;
        const int64_t *v = b.tris + 3 * t;
        const double pen =
            scar_tri_penetration(b.xyz + 3 * v[0], b.xyz + 3 * v[1], b.xyz + 3 * v[2], mid, &A, &nz);
        vol += nz * pen; /* over the projected area */
      }
      if (vol > V)
        hi = mid;
      else
        lo = mid;
    }
    res->h_facet = 0.5 * (lo + hi);
  }
  free(pf);
  free(pa);
  free(partial);
  free(force);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  scar_ball_free(&b);
}

int main(void) {
  const double W = K / (H_HV * HV);
  const double d_law = pow(64 * R * K * F * S_TOTAL / (M_PI * H_HV * HV), 0.25);
  /* the exact cap of the same volume: the small-scar law is within h/(6R) ~ 1e-3 of it */
  const double h_cap = scar_depth_for_volume(R, W * F * S_TOTAL);
  printf("scar law: d = %.6g mm (exact cap of volume (K/H) F s: d = %.6g mm, h = %.5g um)\n",
         1e3 * d_law, 1e3 * scar_diameter_for_depth(R, h_cap), 1e6 * h_cap);
  const int nrs[3] = {6, 12, 24};
  double err[3], err_facet[3], err_cap[3];
  const double d_cap = scar_diameter_for_depth(R, h_cap);
  for (int k = 0; k < 3; k++) {
    ScarResult r;
    run_scar(nrs[k], 0.05, &r);
    err[k] = r.d / d_law - 1;
    err_facet[k] = r.h / r.h_facet - 1;
    err_cap[k] = r.d / d_cap - 1;
    printf("  %2d rings (%5lld triangles, edge %.3g mm): d = %.6g mm (%+.3f %% off the law, "
           "%+.3f %% off the exact cap), h = %.5g um (the faceted ball's own cap: %.5g um, "
           "%+.3f %%); last window, "
           "%d nodes inside 0.8 a: pressure %.4f of F / (pi d^2 / 4), coefficient of variation "
           "%.3g, flat to %.2f layer penetrations; %.0f windows, %.0f sub-steps, %.2f s\n",
           nrs[k], (long long)(6 * nrs[k] * nrs[k]), 1e3 * R_MAX / nrs[k], 1e3 * r.d,
           100 * err[k], 100 * err_cap[k], 1e6 * r.h, 1e6 * r.h_facet, 100 * err_facet[k],
           r.npress, r.p_ratio, r.cv, r.flat, r.windows, r.substeps, r.wall);
    /* issue: the scar within 1 % of the law after refinement (12 and 24 rings; measured
     * +0.03 and -0.06 %); the coarsest mesh, 4 triangles across the scar's radius, within 2 %
     * (measured +0.94 %) */
    CHECK(fabs(err[k]) < (k == 0 ? 0.02 : 0.01));
    /* the wear-steady pressure is uniform over the scar, F / (pi a^2): after ~80 relaxation
     * lengths 1/((K/H) kw) of the layer the transient is gone; 2 % allows the rim, where the
     * scar still grows */
    if (r.npress >= 3) { /* the 6-ring mesh has no node inside 0.8 a with a full star */
      CHECK(r.cv < 0.02);
      /* the ring of elements at the rim, where the scar grows, carries a little more or
       * less than the interior: measured 1.03 and 1.007 of F / (pi a^2) */
      CHECK(fabs(r.p_ratio - 1) < 0.05);
      CHECK(r.flat < 3); /* flat to the layer's penetration F / (pi a^2 kw) */
    }
  }
  /* convergence with refinement, against the exact cap (the small-scar law itself is 0.08 %
   * off it here, as large as the finest meshes' error): the error shrinks with the edge,
   * measured +1.03, +0.12, +0.02 %; the edge 4 times finer must at least quarter it */
  CHECK(fabs(err_cap[1]) < fabs(err_cap[0]) && fabs(err_cap[2]) < fabs(err_cap[1]));
  CHECK(fabs(err_cap[2]) < 0.25 * fabs(err_cap[0]));
  CHECK_DONE();
}
