/* Accuracy against cost of the archard effect's step controls, on a problem with a known
 * worn profile at 5 km: a ball (R = 10 mm, 10 N) worn against a rigid flat through a stiff
 * Winkler layer (tests/c/plugins_archard/scar_model.h: the contact model writes the
 * per-triangle contact fields each window, as a DEM window would, and the effect extrapolates
 * them).  The answer: a flat scar, the cap of volume (K/H) F s cut off the sphere.  The pressure
 * depends on the worn shape (stiffness kw), so the window length matters: explicit steps are
 * stable for (K/H) ds kw < 2 (PHYSICS.md section 2), here ds < 25 m.
 *
 * Knobs: max_step (the distance one window is extrapolated over; the number of windows follows,
 * since the effect halves the step when the rates change by more than stats_tolerance),
 * recession_fraction, stats_tolerance, and the mesh (rings).  Per run: windows, sub-steps,
 * median wall time of REPEATS runs, the scar diameter's error against the law and the worn
 * profile's largest error (node heights against the exact flat cut, over the cap's depth).
 * CSV on stdout.  Build and run: bench/wear_accuracy.sh. */
#include <stdio.h>

#include "scar_model.h"
#include "test_ctx.h" /* tests/c: test_now */

#define HV 9.80665e6

static const double R = 0.01, F = 10, K = 2.8e-5, H_HV = 360, S_TOTAL = 5000, KW = 1e13;
static const double R_MAX = 2.4e-3; /* the scar at 5 km is 3.0 mm across */
enum { REPEATS = 3 };

static void quiet(void *user, int level, const char *message) {
  (void)user;
  if (level >= WEAR_LOG_ERROR)
    fprintf(stderr, "[log %d] %s\n", level, message);
}

typedef struct Run {
  double wall, d_err, prof_err;
  int windows;
  int64_t substeps;
  int ok;
} Run;

static Run run(int nr, double max_step, double frac, double tol) {
  Run out = {0};
  ScarBall b;
  if (scar_ball_make(&b, R, R_MAX, nr))
    return out;
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  WearSurface *surf = NULL;
  WearEffect *e = NULL;
  WearField *fs, *imp;
  wear_ctx_create(&ctx);
  wear_ctx_set_log(ctx, quiet, NULL, WEAR_LOG_WARNING);
  int rc = wear_scene_create(ctx, &s);
  rc = rc ? rc : wear_scene_add_surface(s, "ball", b.nn, b.xyz, b.nt, b.tris, NULL, &surf);
  rc = rc ? rc : wear_scene_add_field(s, "contact_force_slip", "N m", WEAR_LOC_SURFACE, 1, "ball", &fs);
  rc = rc ? rc : wear_scene_add_field(s, "normal_impulse", "N s", WEAR_LOC_SURFACE, 1, "ball", &imp);
  rc = rc ? rc : wear_scene_add_effect(s, "archard", "archard", &e);
  rc = rc ? rc : wear_effect_set_string(e, "law", "archard_hardness");
  rc = rc ? rc : wear_effect_set_real(e, "K", K);
  rc = rc ? rc : wear_effect_set_real(e, "hardness", H_HV);
  rc = rc ? rc : wear_effect_set_real(e, "window_distance", 1.0);
  rc = rc ? rc : wear_effect_set_real(e, "window_time", 1.0);
  rc = rc ? rc : wear_effect_set_real(e, "target_distance", S_TOTAL);
  rc = rc ? rc : wear_effect_set_real(e, "max_step", max_step);
  rc = rc ? rc : wear_effect_set_real(e, "min_step", fmin(max_step, 0.5));
  rc = rc ? rc : wear_effect_set_real(e, "recession_fraction", frac);
  rc = rc ? rc : wear_effect_set_real(e, "stats_tolerance", tol);
  rc = rc ? rc : wear_scene_setup(s);
  if (rc) {
    fprintf(stderr, "setup: %s\n", wear_ctx_last_error(ctx));
    goto done;
  }
  const int64_t nt = wear_surface_tri_count(surf);
  const int64_t *tris = wear_surface_tris(surf);
  double *force = calloc((size_t)nt, sizeof *force);
  const double t0 = test_now();
  while (wear_effect_clock(e) < S_TOTAL * (1 - 1e-12) && out.windows < 200000) {
    scar_contact(nt, tris, wear_surface_nodes(surf), KW, F, force);
    for (int64_t t = 0; t < nt; t++) /* a window of 1 m at 1 m/s: the rates per metre */
      wear_field_data(fs)[t] = wear_field_data(imp)[t] = force[t];
    out.windows++;
    if ((rc = wear_scene_run(s, 1))) {
      fprintf(stderr, "run: %s\n", wear_ctx_last_error(ctx));
      break;
    }
  }
  out.wall = test_now() - t0;
  free(force);
  if (rc)
    goto done;
  int64_t nrows;
  int ncols;
  const double *rows;
  const char *cols;
  wear_scene_series(s, "archard", &nrows, &ncols, &rows, &cols);
  out.substeps = nrows;
  const double d_law = pow(64 * R * K * F * S_TOTAL / (M_PI * H_HV * HV), 0.25);
  const double h = scar_depth_for_volume(R, K / (H_HV * HV) * F * S_TOTAL);
  const double *x = wear_surface_nodes(surf);
  out.d_err = scar_diameter_for_depth(R, x[2]) / d_law - 1;
  for (int64_t i = 0; i < b.nn; i++) {
    const double r2 = x[3 * i] * x[3 * i] + x[3 * i + 1] * x[3 * i + 1];
    const double z = fmax(R - sqrt(R * R - r2), h);
    out.prof_err = fmax(out.prof_err, fabs(x[3 * i + 2] - z) / h);
  }
  out.ok = 1;
done:
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  scar_ball_free(&b);
  return out;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void row(const char *knob, int nr, double max_step, double frac, double tol) {
  double walls[REPEATS];
  Run r = {0};
  for (int k = 0; k < REPEATS; k++) {
    r = run(nr, max_step, frac, tol);
    walls[k] = r.wall;
  }
  qsort(walls, REPEATS, sizeof walls[0], cmp);
  printf("%s,%d,%g,%g,%g,%d,%lld,%.4g,%s%.6g,%.6g\n", knob, nr, max_step, frac, tol, r.windows,
         (long long)r.substeps, walls[REPEATS / 2], r.ok ? "" : "nan_", r.d_err, r.prof_err);
  fflush(stdout);
}

int main(int argc, char **argv) {
  const int quick = argc > 1 && !strcmp(argv[1], "--quick");
  if (argc == 6 && !strcmp(argv[1], "one")) { /* one row: one RINGS MAX_STEP FRACTION TOL */
    row("one", atoi(argv[2]), atof(argv[3]), atof(argv[4]), atof(argv[5]));
    return 0;
  }
  printf("knob,rings,max_step_m,recession_fraction,stats_tolerance,windows,substeps,wall_s,"
         "d_error,profile_error\n");
  /* the number of windows: max_step from far above the stability limit (25 m) to below it */
  const double steps[] = {800, 400, 200, 100, 50, 25, 12.5};
  for (int k = 0; k < (quick ? 4 : 7); k++)
    row("max_step", 12, steps[k], 0.2, 0.1);
  /* the same with the rate test off (a tolerance the rates never exceed): windows = 5 km /
   * max_step.  Above the stability limit the pressure piles onto a few triangles and the
   * recession limit then takes thousands of sub-steps per window (minutes a run), so only the
   * stable side is run */
  for (int k = 5; k < 7; k++)
    row("max_step_no_stats", 12, steps[k], 0.2, 10);
  /* the recession limit per sub-step */
  const double fracs[] = {0.5, 0.2, 0.1, 0.05, 0.02};
  for (int k = 0; k < (quick ? 3 : 5); k++)
    row("recession_fraction", 12, 100, fracs[k], 0.1);
  /* the mesh, at a stable max_step (at 25 m and more the 24-ring mesh goes unstable and
   * stops with a worn-through message near 2.7-2.9 km) */
  const int rings[] = {6, 12, 24};
  for (int k = 0; k < (quick ? 2 : 3); k++)
    row("rings", rings[k], 12.5, 0.2, 0.1);
  return 0;
}
