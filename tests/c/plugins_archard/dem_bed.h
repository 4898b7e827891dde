/* The DEM bed of test_archard_dem.c and bench/wear_dem_windows.c: ~230 seed-001 spheres
 * settled in a round bin (NSIDE planes R_BIN from its axis) on a disc, the tool surface, that
 * turns under them at OMEGA about the vertical axis.  The includer defines CHECK_OK(ctx, expr)
 * (the test's counts a failure, the bench's exits). */
#ifndef WEAR_ARCHARD_DEM_BED_H
#define WEAR_ARCHARD_DEM_BED_H
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "scar_model.h" /* the ring mesh of the disc */
#include "wear/wear.h"

static const double BX = 0.024, R = 1.5e-3, OMEGA = 5; /* m, m, rad/s */
static const double R_BIN = 0.012; /* the bin's inscribed radius; centred at (BX/2, BX/2) */
enum { NSIDE = 12, NRING = 2, NLAYER = 8 };
static const double T_WIN = 0.04, W_EXAG = 1e-6; /* s per DEM window; m^2/N, exaggerated */

static uint64_t dem_bed_lcg;
static double dem_bed_urand(void) {
  dem_bed_lcg = dem_bed_lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(dem_bed_lcg >> 11) / 9007199254740992.0;
}

/* The floor: a disc of NRING rings out to the bin's corners (R_BIN / cos(pi / NSIDE)) and a
 * little beyond, in the plane z = 0, centred on the bin, facing up.  0 or -1 (memory). */
static int dem_bed_disc(ScarBall *d) {
  if (scar_ball_make(d, 1.0, 1.01 * R_BIN / cos(M_PI / NSIDE), NRING))
    return -1;
  for (int64_t i = 0; i < d->nn; i++) {
    d->xyz[3 * i] += 0.5 * BX;
    d->xyz[3 * i + 1] += 0.5 * BX;
    d->xyz[3 * i + 2] = 0;
  }
  for (int64_t t = 0; t < d->nt; t++) { /* the ball's cap faced down; the floor faces up */
    int64_t sw = d->tris[3 * t + 1];
    d->tris[3 * t + 1] = d->tris[3 * t + 2];
    d->tris[3 * t + 2] = sw;
  }
  return 0;
}

/* A scene with the 'dem' effect, the bin's walls and the disc as its floor ('disc'), turning
 * at OMEGA or at rest. */
static WearScene *dem_bed_scene(WearCtx *ctx, const ScarBall *d, WearSurface **disc,
                                int turning) {
  WearScene *s = NULL;
  WearEffect *dem;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_add_effect(s, "dem", "dem", &dem));
  /* a round bin: NSIDE planes at R_BIN from the axis, normals inwards */
  char walls[2048];
  int n = 0;
  for (int k = 0; k < NSIDE; k++) {
    const double a = 2 * M_PI * k / NSIDE;
    n += snprintf(walls + n, sizeof walls - (size_t)n, "%s%.9g,%.9g,0, %.9g,%.9g,0",
                  k ? "; " : "", 0.5 * BX + R_BIN * cos(a), 0.5 * BX + R_BIN * sin(a), -cos(a),
                  -sin(a));
  }
  CHECK_OK(ctx, wear_effect_set_string(dem, "walls", walls));
  CHECK_OK(ctx, wear_effect_set_string(dem, "domain", "-0.01,-0.01,-0.01, 0.034,0.034,0.1"));
  CHECK_OK(ctx, wear_effect_set_real(dem, "duration", T_WIN));
  CHECK_OK(ctx, wear_scene_add_surface(s, "disc", d->nn, d->xyz, d->nt, d->tris, NULL, disc));
  if (turning) {
    double v0[3] = {0, 0, 0}, w[3] = {0, 0, OMEGA}, o[3] = {0.5 * BX, 0.5 * BX, 0};
    CHECK_OK(ctx, wear_surface_set_motion(*disc, v0, w, o));
  }
  return s;
}

/* The bed settled on the disc at rest (the DEM alone, two windows): a jittered lattice of
 * NLAYER layers, radii 0.95-1.05 R, as test_dem_tool.c.  The caller copies its particles into
 * the scene it wears and destroys it. */
static WearScene *dem_bed_settled(WearCtx *ctx, const ScarBall *d) {
  WearSurface *disc;
  WearScene *bed = dem_bed_scene(ctx, d, &disc, 0);
  dem_bed_lcg = 2026;
  const double h = 2.25 * R;
  for (int k = 0; k < NLAYER; k++)
    for (int j = 0; j < (int)(BX / h); j++)
      for (int i = 0; i < (int)(BX / h); i++) {
        double xyz[3] = {(i + 0.5) * h + 0.05 * R * dem_bed_urand(),
                         (j + 0.5) * h + 0.05 * R * dem_bed_urand(), (k + 0.5) * h};
        double r = R * (0.95 + 0.1 * dem_bed_urand());
        if (hypot(xyz[0] - 0.5 * BX, xyz[1] - 0.5 * BX) > R_BIN - 1.1 * R)
          continue; /* inside the bin */
        int32_t mat = 0;
        CHECK_OK(ctx, wear_particles_add(wear_scene_particles(bed), 1, xyz, &r, &mat, 2550));
      }
  CHECK_OK(ctx, wear_scene_setup(bed));
  CHECK_OK(ctx, wear_scene_run(bed, 2));
  return bed;
}
#endif
