/* Seed 001's ribbed sweep (BRS) at the points of its Box-Behnken design and the corners of its
 * factor box, tetrahedralised at the suite's coarse settings, each checked to be a valid
 * closed solid bounded by its input surface.  Shared by test_geometry_brs_design.c (the
 * design: the suite's parts and the rest) and test_geometry_brs_mesh.c (determinism). */
#ifndef WEAR_BRS_DESIGN_H
#define WEAR_BRS_DESIGN_H
#include "geometry_test.h"
#include "solid_check.h"

/* seed 001, section 2.3: phi 5-15 mm, h 0.5-2 mm, lambda 1-10 mm, theta 0-90 deg */
static const double BRS_LO[4] = {0.005, 0.0005, 0.001, 0}, BRS_HI[4] = {0.015, 0.002, 0.01, 90};
static const char *const BRS_REGIONS[4] = {"wing", "edge", "shank", "rib"};

/* the coded level -1, 0, +1 of factor f (phi, h, lambda, theta); the ends exactly */
static inline double brs_level(int f, int code) {
  return code < 0 ? BRS_LO[f] : code > 0 ? BRS_HI[f] : 0.5 * (BRS_LO[f] + BRS_HI[f]);
}

/* Every distinct point, in bench/geometry_mesh_size.py --brs's order: for each pair of factors
 * (phi, h, theta, lambda) the four (+-1, +-1) combinations with the other two at their centre
 * (24), the centre, then the 16 corners (bit i of the corner number: factor i high).  x[k] is
 * (phi, h, lambda, theta) in m, m, m, deg; returns the count, 41. */
enum { BRS_NPOINTS = 41 };
static inline int brs_design_points(double x[BRS_NPOINTS][4]) {
  static const int bench_to_ours[4] = {0, 1, 3, 2}; /* bench order phi, h, theta, lam */
  int n = 0;
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++)
      for (int ci = -1; ci <= 1; ci += 2)
        for (int cj = -1; cj <= 1; cj += 2, n++)
          for (int k = 0; k < 4; k++)
            x[n][bench_to_ours[k]] = brs_level(bench_to_ours[k], k == i ? ci : k == j ? cj : 0);
  for (int k = 0; k < 4; k++)
    x[n][k] = brs_level(k, 0);
  n++;
  for (int corner = 0; corner < 16; corner++, n++)
    for (int k = 0; k < 4; k++)
      x[n][bench_to_ours[k]] = brs_level(bench_to_ours[k], (corner >> k) & 1 ? 1 : -1);
  return n;
}

static inline double brs_cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Mesh settings of one run: the plate's target size and the grading of the size field from
 * the feature curves (from the protecting balls' size on them), sliver perturbation, and the
 * sweep's planform (span, chord, neck, the ribs' margin from the wing edges). */
typedef struct BrsSettings {
  double target, grading, span, chord, neck, margin;
  int perturb;
} BrsSettings;

/* The suite's coarse settings (docs/geometry.md, "The whole design in the test suite"): the
 * size field of bench/geometry_mesh_size.py --brs (12 mm in the plate, graded 0.5 m/m from the
 * balls' size on the curves, sliver perturbation) on the smallest plate that holds one rib on
 * each wing at all 41 points (span 0.06 m: the 15 mm ribs at 45 deg need it; chord 0.05 m:
 * the 15 mm ribs across the travel need it).  The cost is the length of the protected curves
 * over the balls' size, which the design fixes (half the rib height or interval): the plate's
 * size is the knob, not the field's. */
static const BrsSettings BRS_SUITE = {0.012, 0.5, 0.06, 0.05, 0.02, 0.003, 1};

/* A BRS scene set up at x with settings st: tetrahedralised (tets = 1) or its checked
 * surface only; NULL (after a failed CHECK naming the point) when the setup fails. */
static inline WearScene *brs_scene(WearCtx *ctx, const double x[4], const BrsSettings *st,
                                   int tets) {
  WearEffect *e = NULL;
  WearScene *s = test_scene(ctx, "sweep", &e);
  wear_effect_set_bool(e, "ribbed", 1);
  wear_effect_set_real(e, "phi", x[0]);
  wear_effect_set_real(e, "h", x[1]);
  wear_effect_set_real(e, "lam", x[2]);
  wear_effect_set_real(e, "theta", x[3]);
  wear_effect_set_bool(e, "tetrahedralise", tets);
  wear_effect_set_real(e, "target_edge", st->target);
  wear_effect_set_real(e, "grading", st->grading);
  wear_effect_set_bool(e, "perturb", st->perturb);
  wear_effect_set_bool(e, "exude", 0); /* refused with a graded field (docs/geometry.md) */
  wear_effect_set_real(e, "span", st->span);
  wear_effect_set_real(e, "chord", st->chord);
  wear_effect_set_real(e, "neck_length", st->neck);
  wear_effect_set_real(e, "rib_margin", st->margin);
  int rc = wear_scene_setup(s);
  CHECK_OK(ctx, rc);
  if (rc) {
    fprintf(stderr, "  at phi %g h %g lam %g theta %g\n", x[0], x[1], x[2], x[3]);
    wear_scene_destroy(&s);
  }
  return s;
}

/* Where the CPU time of one point went (s): the surface alone (rib polygons, corefinement,
 * the plugin's closed/manifold/self-intersection check), the tetrahedralised build (the
 * surface again, Mesh_3, perturbation, peeling), and this file's checks. */
typedef struct BrsCost {
  double surface, mesh, checks;
} BrsCost;

/* One design point: 0 when its tet mesh is a valid closed solid bounded by its surface, with
 * every region present and the ribs resolved; the smallest dihedral angle goes to *worst. */
static inline int brs_check_point(WearCtx *ctx, const double x[4], const BrsSettings *st,
                                  double min_dihedral_floor, double *worst, BrsCost *cost) {
  double c0 = brs_cpu_now();
  WearScene *ss = brs_scene(ctx, x, st, 0);
  double c1 = brs_cpu_now();
  WearScene *s = brs_scene(ctx, x, st, 1);
  double c2 = brs_cpu_now();
  WearSurface *sf = NULL;
  WearMesh *m = s ? wear_scene_mesh(s) : NULL;
  int bad = !ss || !s || !m || wear_scene_surface(ss, "tool", &sf) != WEAR_OK;
  const int printed = !bad;
  if (!bad) {
    const double vs = test_surface_volume(sf);
    double vm = 0;
    WearMeshQuality q;
    CHECK_OK(ctx, wear_mesh_volume(m, &vm));
    CHECK_OK(ctx, wear_mesh_quality(m, &q));
    const int64_t defects = solid_boundary_defects(m);
    /* Mesh_3 puts boundary nodes on the input triangles by intersecting segments with them in
     * double precision, the plugin snaps the few it leaves nanometres off (measured <= 6e-14 m
     * over the 41 points); 1e-9 m is 2e-6 of the lowest rib */
    const double off = solid_boundary_off_surface(m, wear_surface_nodes(sf),
                                                  wear_surface_tri_count(sf),
                                                  wear_surface_tris(sf), 1e-9);
    /* flat faces and every sharp edge protected, so the facets lie in the input faces except
     * at the wings' 35 degree tips, where a few facets chord the wedge (measured <= 8.8e-6 of
     * the volume over the 41 points, at 5/2/45/5.5 mm; round-off, ~1e-14, at 36 of them);
     * 2e-5 of the suite's plate is the absolute volume 1e-5 was of the bench's plate (twice as
     * big), and far below one rib (>= 1.9e-3 of the suite's plate) */
    const double rel = (vm - vs) / vs;
    /* the union's volume against the closed form (plate + rib footprints x height):
     * corefinement rounds its new points, 1e-9 as in test_geometry_sweep.c */
    const double vexact = test_series(ss, "volume_exact");
    const int vol_ok = fabs(vs - vexact) <= 1e-9 * vexact && vm > 0;
    /* regions: all four on the tet mesh's boundary; the rib region (its tops and walls: flat,
     * with protected edges) equal to its closed form, so every rib is resolved */
    int regions_ok = test_series(s, "ribs") >= 2; /* one rib on each wing at least */
    double rib_rel = NAN;
    for (int r = 0; r < 4; r++)
      regions_ok &= test_region_area(m, BRS_REGIONS[r]) > 0;
    const double rib_exact = test_series(ss, "area_rib");
    rib_rel = (test_region_area(m, "rib") - rib_exact) / rib_exact;
    /* the rib's faces are flat with protected edges, so its boundary triangles tile them
     * exactly: round-off of ~1e4 triangle areas (measured <= 3.9e-14 over the 41 points);
     * a rib wall chorded or a rib lost would be >= 1e-3 of the area */
    regions_ok &= fabs(rib_rel) <= 1e-9;
    bad = q.ninverted || q.ndegenerate || defects || !(off <= 1e-9) || !(fabs(rel) <= 2e-5) ||
          !vol_ok || !regions_ok || !(q.min_dihedral_deg > min_dihedral_floor);
    *worst = fmin(*worst, q.min_dihedral_deg);
    printf("phi %5.4g h %6.4g lam %5.4g theta %4.3g: %2.0f ribs %7lld nodes %7lld tets, volume "
           "%+.1e, rib area %+.1e, off surface %.1e m, min dihedral %5.2f deg, %lld defects, "
           "%lld inverted, %lld flat%s",
           x[0], x[1], x[2], x[3], test_series(s, "ribs"), (long long)wear_mesh_node_count(m),
           (long long)wear_mesh_tet_count(m), rel, rib_rel, off, q.min_dihedral_deg,
           (long long)defects, (long long)q.ninverted, (long long)q.ndegenerate,
           bad ? "  FAILED" : "");
  }
  wear_scene_destroy(&ss);
  wear_scene_destroy(&s);
  const double c3 = brs_cpu_now();
  cost->surface = c1 - c0;
  cost->mesh = c2 - c1;
  cost->checks = c3 - c2;
  printf("%sCPU %.2f s surface, %.2f s mesh, %.2f s checks\n", printed ? "; " : "setup failed; ",
         cost->surface, cost->mesh, cost->checks);
  return bad;
}

#endif
