/* The 'archard' effect driven by the real 'dem' effect (cycle jumping over DEM windows): a bed
 * of ~230 seed-001 spheres settled in a round bin (12 planes, 12 mm from the axis) whose floor
 * is a disc (the tool surface) turning under it at 5 rad/s about the vertical axis, so every
 * triangle stays under the bed and its contact statistics are steady from window to window
 * (a pin-on-disc of soil).  Each scene step is one DEM window (40 ms) followed by one archard
 * step that extrapolates the window's wear rates over an outer distance and moves the disc's
 * nodes; the next window runs on the worn disc.  Checked from outside the effect:
 *   - the statistics change the effect reports equals the L1 change of the DEM's
 *     contact_force_slip since the previous window, recomputed here;
 *   - each outer step has the length the criterion gives (halved above stats_tolerance,
 *     doubled below a quarter of it, within [min_step, max_step]);
 *   - no node recedes more per sub-step than recession_fraction of its shortest edge;
 *   - the bed rests on the worn floor in the next window (the lowest spheres follow the
 *     recession, which is far larger than the contact overlap);
 *   - the log says what each outer step did and why.
 * W is exaggerated (1e-6 m^2/N) so that a few windows wear the disc by a visible depth: the
 * coupling is the subject, not the wear rate.  Faster floors (50 rad/s) or 10 ms windows
 * stir the bed: the per-triangle statistics then change by 0.5-2 between windows and the
 * criterion halves the step every window (docs/wear.md). */
#include <stdio.h>

#include "../check.h"
#include "../test_ctx.h"
#include "dem_bed.h" /* the bin, the disc, the settled bed */

static const double TOL = 0.1, FRAC = 0.2;
static const double MAX_STEP = 40, MIN_STEP = 2.5; /* m of the reference travel */
static const int NWIN = 8;

static char log_text[65536];

static void log_fn(void *user, int level, const char *message) {
  (void)user;
  size_t used = strlen(log_text);
  if (level >= WEAR_LOG_INFO && strstr(message, "worn to s =") &&
      used + strlen(message) + 2 < sizeof log_text)
    snprintf(log_text + used, sizeof log_text - used, "%s\n", message);
  if (getenv("ARCHARD_TEST_VERBOSE") || level >= WEAR_LOG_WARNING)
    fprintf(stderr, "[log %d] %s\n", level, message);
}

/* Height of the (body-frame) disc under the point (x, y) of the body frame; NAN off the disc. */
static double floor_z(const double *X, const int64_t *tris, int64_t nt, double x, double y) {
  for (int64_t t = 0; t < nt; t++) {
    const double *a = X + 3 * tris[3 * t], *b = X + 3 * tris[3 * t + 1], *c = X + 3 * tris[3 * t + 2];
    const double d = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    const double l1 = ((b[1] - c[1]) * (x - c[0]) + (c[0] - b[0]) * (y - c[1])) / d;
    const double l2 = ((c[1] - a[1]) * (x - c[0]) + (a[0] - c[0]) * (y - c[1])) / d;
    const double l3 = 1 - l1 - l2;
    if (l1 >= -1e-12 && l2 >= -1e-12 && l3 >= -1e-12)
      return l1 * a[2] + l2 * b[2] + l3 * c[2];
  }
  return NAN;
}

/* Mean gap between the lowest spheres (within half a radius of the floor) and the worn floor
 * under them; the DEM's clock t gives the disc's angle. */
static double bed_gap(WearScene *s, const double *X, const int64_t *tris, int64_t nt, double t,
                      int *count) {
  WearParticles *p = wear_scene_particles(s);
  const double *x = wear_particles_array(p, WEAR_P_POSITION);
  const double *r = wear_particles_array(p, WEAR_P_RADIUS);
  const double c = cos(-OMEGA * t), sn = sin(-OMEGA * t), o = 0.5 * BX;
  double sum = 0;
  *count = 0;
  for (int64_t i = 0; i < wear_particles_count(p); i++) {
    /* into the disc's frame: rotate back by the angle turned */
    const double dx = x[3 * i] - o, dy = x[3 * i + 1] - o;
    const double bx = o + c * dx - sn * dy, by = o + sn * dx + c * dy;
    const double fz = floor_z(X, tris, nt, bx, by);
    const double gap = x[3 * i + 2] - r[i] - fz;
    if (isfinite(fz) && gap < 0.5 * R) {
      sum += gap;
      (*count)++;
    }
  }
  return *count ? sum / *count : NAN;
}

static double max_depth(const double *X0, const double *X, int64_t nn) {
  double depth = 0;
  for (int64_t i = 0; i < nn; i++)
    depth = fmax(depth, X0[3 * i + 2] - X[3 * i + 2]);
  return depth;
}

int main(void) {
  WearCtx *ctx = NULL;
  CHECK_OK(NULL, wear_ctx_create(&ctx));
  wear_ctx_set_log(ctx, log_fn, NULL, WEAR_LOG_DEBUG);
  /* the floor: a disc of NRING rings covering the bin, normal up, centred on it */
  ScarBall d;
  CHECK(dem_bed_disc(&d) == 0);
  /* 1. settle the bed on the disc at rest (the DEM alone) */
  WearSurface *disc;
  double t0 = test_now();
  WearScene *bed = dem_bed_settled(ctx, &d);
  const double settle_wall = test_now() - t0;
  WearParticles *pb = wear_scene_particles(bed);
  const int64_t np = wear_particles_count(pb);
  printf("settled %lld spheres in %g s of DEM time: %.2f s\n", (long long)np, 2 * T_WIN,
         settle_wall);

  /* 2. the same bed on the turning disc, with the archard effect after the DEM */
  WearScene *s = dem_bed_scene(ctx, &d, &disc, 1);
  {
    const int32_t *mat = wear_particles_material(pb);
    const double *rad = wear_particles_array(pb, WEAR_P_RADIUS);
    CHECK_OK(ctx, wear_particles_add(wear_scene_particles(s), np,
                                     wear_particles_array(pb, WEAR_P_POSITION), rad, mat, 2550));
  }
  wear_scene_destroy(&bed);
  WearEffect *e, *dem;
  CHECK_OK(ctx, wear_scene_effect(s, "dem", &dem));
  CHECK_OK(ctx, wear_scene_add_effect(s, "archard", "archard", &e));
  /* the sliding distance of a window is taken at the radius 6 mm (any reference length does:
   * rates are per metre of it, and so are the steps) */
  const double L = OMEGA * 0.006 * T_WIN;
  CHECK_OK(ctx, wear_effect_set_real(e, "W", W_EXAG));
  CHECK_OK(ctx, wear_effect_set_real(e, "window_distance", L));
  CHECK_OK(ctx, wear_effect_set_real(e, "target_distance", 1e6));
  CHECK_OK(ctx, wear_effect_set_real(e, "max_step", MAX_STEP));
  CHECK_OK(ctx, wear_effect_set_real(e, "min_step", MIN_STEP));
  CHECK_OK(ctx, wear_effect_set_real(e, "stats_tolerance", TOL));
  CHECK_OK(ctx, wear_effect_set_real(e, "recession_fraction", FRAC));
  CHECK_OK(ctx, wear_scene_setup(s));
  const int64_t nn = wear_surface_node_count(disc), nt = wear_surface_tri_count(disc);
  double *X0 = malloc((size_t)nn * 3 * sizeof *X0), *Xprev = malloc((size_t)nn * 3 * sizeof *Xprev);
  double *edge = malloc((size_t)nn * sizeof *edge);
  memcpy(X0, wear_surface_nodes(disc), (size_t)nn * 3 * sizeof *X0);
  for (int64_t i = 0; i < nn; i++)
    edge[i] = INFINITY;
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      const int64_t a = d.tris[3 * t + k], b = d.tris[3 * t + (k + 1) % 3];
      const double l = hypot(X0[3 * a] - X0[3 * b], X0[3 * a + 1] - X0[3 * b + 1]);
      edge[a] = fmin(edge[a], l);
      edge[b] = fmin(edge[b], l);
    }
  WearField *fs;
  CHECK_OK(ctx, wear_scene_field(s, "contact_force_slip", &fs));
  const double *fsd = wear_field_data(fs);
  double *fs_prev = calloc((size_t)nt, sizeof *fs_prev);
  double jump = MAX_STEP, s_prev = 0;
  int have_prev = 0, halved = 0, doubled = 0, windows = 0;
  int64_t rows_prev = 0;
  t0 = test_now();
  for (int k = 0; k < NWIN; k++) {
    memcpy(Xprev, wear_surface_nodes(disc), (size_t)nn * 3 * sizeof *Xprev);
    CHECK_OK(ctx, wear_scene_step(s));
    windows++;
    /* the statistics change, recomputed from the DEM's field */
    double change = 0, sum = 0;
    for (int64_t t = 0; t < nt; t++) {
      change += fabs(fsd[t] - fs_prev[t]);
      sum += fsd[t];
    }
    change = have_prev && sum > 0 ? change / sum : 0;
    /* the outer step the criterion gives */
    const char *why = "kept";
    if (have_prev && change > TOL) {
      jump = fmax(MIN_STEP, 0.5 * jump);
      why = "halved";
      halved++;
    } else if (have_prev && change < 0.25 * TOL && jump < MAX_STEP) {
      jump = fmin(MAX_STEP, 2 * jump);
      why = "doubled";
      doubled++;
    }
    const double taken = wear_effect_clock(e) - s_prev;
    int64_t nrows;
    int ncols;
    const double *rows;
    const char *cols;
    CHECK_OK(ctx, wear_scene_series(s, "archard", &nrows, &ncols, &rows, &cols));
    /* columns: distance step reason node max_recession max_depth volume_law volume_geometric
     * mass stats_change (9) */
    const double reported = nrows > rows_prev ? rows[(nrows - 1) * ncols + 9] : NAN;
    double ratio = 0;
    for (int64_t i = 0; i < nn; i++) {
      const double *a = wear_surface_nodes(disc) + 3 * i, *b = Xprev + 3 * i;
      const double disp = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                               (a[2] - b[2]) * (a[2] - b[2]));
      ratio = fmax(ratio, disp / (FRAC * edge[i] * (double)(nrows - rows_prev)));
    }
    /* the window ran on the disc as worn before it (Xprev): the lowest spheres rest on that,
     * not on the unworn disc */
    int n_worn = 0, n_new = 0;
    const double t_dem = wear_effect_clock(dem);
    const double gap_worn = bed_gap(s, Xprev, d.tris, nt, t_dem, &n_worn);
    const double gap_new = bed_gap(s, X0, d.tris, nt, t_dem, &n_new);
    const double depth_prev = max_depth(X0, Xprev, nn);
    printf("  window %d: statistics changed %.4f (effect: %.4f) -> outer step %s to %g m; "
           "taken %g m in %lld sub-steps, each at most %.3f of recession_fraction x edge; the "
           "window ran on a disc worn %.4f mm deep: lowest spheres %.3g um above it (%d), %.3g "
           "um above the unworn disc\n",
           k, change, reported, why, jump, taken, (long long)(nrows - rows_prev), ratio,
           1e3 * depth_prev, 1e6 * gap_worn, n_worn, 1e6 * gap_new);
    CHECK_CLOSE(reported, change, 1e-9 * (1 + change), "the effect's statistics change");
    CHECK_CLOSE(taken, jump, 1e-9 * jump, "the outer step of the criterion");
    CHECK(ratio <= 1 + 1e-9);
    if (k > 1) {
      /* the lowest spheres rest on the worn disc (their gap is the contact overlap, a third
       * of a micrometre), not on the unworn one, which lies the wear under them (tens of
       * micrometres) higher */
      CHECK(gap_worn - gap_new > 10e-6);
      CHECK(fabs(gap_worn) < 0.1 * (gap_worn - gap_new));
    }
    memcpy(fs_prev, fsd, (size_t)nt * sizeof *fs_prev);
    have_prev = 1;
    s_prev = wear_effect_clock(e);
    rows_prev = nrows;
  }
  const double wall = test_now() - t0;
  printf("%d windows in %.2f s (settling %.2f s); outer steps halved %d, doubled %d times\n",
         windows, wall, settle_wall, halved, doubled);
  /* the log reports each outer step: how far, in how many sub-steps, why */
  int lines = 0;
  for (const char *c = log_text; (c = strstr(c, "worn to s =")); c++)
    lines++;
  CHECK(lines >= NWIN);
  CHECK(strstr(log_text, "sub-steps (outer step") != NULL);
  CHECK(strstr(log_text, "wear rates changed") != NULL);
  free(fs_prev);
  free(X0);
  free(Xprev);
  free(edge);
  scar_ball_free(&d);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
