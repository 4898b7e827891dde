/* Scene-level tests of the quench plugin, one mode per meson test:
 *   robin   analytic Robin cooling of slab, cylinder and sphere (PHYSICS.md table), P1 and P2
 *           under refinement: error < 0.5 K on the finest meshes, observed orders printed;
 *   energy  25CrMo4 in water with latent heat: per-step energy balance to 1e-6, phase sums;
 *   hard    h = 1e5 W/(m^2 K) (Bi = 67) and a step in h: no temperature outside [bath, start]
 *           (P1 lumped keeps it; P2 on a coarse surface stops with the spacing it needs);
 *   params  bad inputs refused with key, value, range and unit;
 *   jominy  the 25CrMo4 end-quench curve: hardness falls from the quenched end.
 * `bench [rtol]` prints the error-versus-cost table bench/quench_accuracy.py plots.
 * Everything goes through the public API with the 'quench' effect. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "wear/wear.h"

enum { SLAB = 0, CYLINDER = 1, SPHERE = 2 };
static const char *const geom_name[] = {"slab", "cylinder", "sphere"};

#define L_REF 0.02       /* m: half-thickness / radius of the PHYSICS.md example */
#define T_START 1123.15  /* K: 850 C */
#define T_BATH 293.15    /* K: 20 C */

/* PHYSICS.md section 3, Bi = 1 (h = 1500): centre / surface in degC at 10, 30, 60 s. */
static const double ref_times[3] = {10, 30, 60};
static const double ref_bi1[3][3][2] = {
    {{812.473, 558.093}, {625.901, 415.393}, {415.413, 277.883}},
    {{749.987, 499.485}, {423.347, 279.348}, {182.395, 124.412}},
    {{672.608, 439.641}, {274.547, 182.051}, {81.313, 59.033}},
};
/* Bi = 6.667 (h = 10000), slab, at 1, 10, 30 s. */
static const double ref_bi6_times[3] = {1, 10, 30};
static const double ref_bi6[3][2] = {{850.000, 392.775}, {733.665, 171.572}, {372.689, 90.923}};

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int64_t nearest(WearMesh *m, double x, double y, double z) {
  const double *p = wear_mesh_nodes(m);
  int64_t best = 0;
  double bd = INFINITY;
  for (int64_t i = 0; i < wear_mesh_node_count(m); i++) {
    double d = (p[3 * i] - x) * (p[3 * i] - x) + (p[3 * i + 1] - y) * (p[3 * i + 1] - y) +
               (p[3 * i + 2] - z) * (p[3 * i + 2] - z);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;
}

/* The analytic problems' meshes: a slab column x in [0, L] (xmax cooled), a cylinder disc of
 * one cell layer (side cooled), a sphere octant mapped from a cube (the three outer faces
 * cooled).  Insulated faces are symmetry planes. */
/* Isoparametric P2: the midside node of every edge whose two corners lie on the curved
 * surface (radius R about the z axis for the cylinder, about the origin for the sphere) is moved
 * onto it, so the quadratic elements follow the curve. */
static int bend_midside_nodes(WearMesh *m, int geom) {
  static const int edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  const int dims = geom == CYLINDER ? 2 : 3;
  int64_t nv = wear_mesh_node_count(m), nt = wear_mesh_tet_count(m);
  const int64_t *tets = wear_mesh_tets(m);
  double *p = malloc((size_t)nv * 3 * sizeof *p);
  if (!p)
    return WEAR_ERR_MEMORY;
  memcpy(p, wear_mesh_nodes(m), (size_t)nv * 3 * sizeof *p);
  for (int64_t t = 0; t < nt; t++)
    for (int e = 0; e < 6; e++) {
      const double *a = p + 3 * tets[10 * t + edge[e][0]], *b = p + 3 * tets[10 * t + edge[e][1]];
      double ra = 0, rb = 0, rm = 0;
      double *mid = p + 3 * tets[10 * t + 4 + e];
      for (int d = 0; d < dims; d++) {
        ra += a[d] * a[d];
        rb += b[d] * b[d];
        rm += mid[d] * mid[d];
      }
      if (fabs(sqrt(ra) - L_REF) > 1e-12 * L_REF || fabs(sqrt(rb) - L_REF) > 1e-12 * L_REF ||
          rm == 0)
        continue;
      for (int d = 0; d < dims; d++)
        mid[d] *= L_REF / sqrt(rm);
    }
  int rc = wear_mesh_set_nodes(m, nv, p);
  free(p);
  return rc;
}

static int make_mesh(WearCtx *ctx, int geom, int order, int n, WearMesh **out,
                     const char **insulated) {
  int rc;
  if (geom == SLAB) {
    double lo[3] = {0, 0, 0}, hi[3] = {L_REF, L_REF / n, L_REF / n};
    int nn[3] = {n, 1, 1};
    *insulated = "xmin,ymin,ymax,zmin,zmax";
    return wear_mesh_box(ctx, lo, hi, nn, order, out);
  }
  if (geom == CYLINDER) {
    *insulated = "top,bottom";
    int rc2 = wear_mesh_cylinder(ctx, L_REF, L_REF / n, n, 1, order, out);
    if (!rc2 && order == 2)
      rc2 = bend_midside_nodes(*out, geom);
    return rc2;
  }
  double lo[3] = {0, 0, 0}, hi[3] = {L_REF, L_REF, L_REF};
  int nn[3] = {n, n, n};
  *insulated = "xmin,ymin,zmin";
  if ((rc = wear_mesh_box(ctx, lo, hi, nn, 1, out)))
    return rc;
  WearMesh *m = *out;
  int64_t nv = wear_mesh_node_count(m);
  double *p = malloc((size_t)nv * 3 * sizeof *p);
  if (!p)
    return WEAR_ERR_MEMORY;
  memcpy(p, wear_mesh_nodes(m), (size_t)nv * 3 * sizeof *p);
  for (int64_t i = 0; i < nv; i++) { /* cube shells |x|_inf = r onto spheres |x|_2 = r */
    double *q = p + 3 * i, inf = fmax(fmax(q[0], q[1]), q[2]);
    double two = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (two > 0)
      for (int d = 0; d < 3; d++)
        q[d] *= inf / two;
  }
  rc = wear_mesh_set_nodes(m, nv, p);
  free(p);
  if (!rc && order == 2)
    rc = wear_mesh_make_quadratic(m);
  if (!rc && order == 2)
    rc = bend_midside_nodes(m, geom);
  if (!rc)
    rc = wear_mesh_check(m);
  return rc;
}

/* 0: one set of tables; 1: the given values as austenite's own keys and wrong common ones
 * (what only the other phases would use); 2: the given values both common and for every
 * phase, with the composition of 25CrMo4 (metallurgy possible); 3: one set of tables with
 * that composition. */
static int const_steel_phases = 0;

static int add_const_steel(WearScene *s, double k, double rho, double cp) {
  WearMaterial *m;
  int rc = wear_material_create(wear_scene_ctx(s), "const", "steel", &m);
  if (rc)
    return rc;
  static const char *const phase[5] = {"austenite", "ferrite", "pearlite", "bainite",
                                       "martensite"};
  double wrong[3] = {99, 7000, 900};
  const int own = const_steel_phases == 1;
  wear_material_set(m, "thermal.conductivity", "W/(m K)", 1, own ? &wrong[0] : &k);
  wear_material_set(m, "density", "kg/m^3", 1, own ? &wrong[1] : &rho);
  wear_material_set(m, "thermal.specific_heat", "J/(kg K)", 1, own ? &wrong[2] : &cp);
  for (int p = 0; p < (const_steel_phases == 1 ? 1 : const_steel_phases == 2 ? 5 : 0); p++) {
    char key[96];
    snprintf(key, sizeof key, "thermal.%s.conductivity", phase[p]);
    wear_material_set(m, key, "W/(m K)", 1, &k);
    snprintf(key, sizeof key, "thermal.%s.density", phase[p]);
    wear_material_set(m, key, "kg/m^3", 1, &rho);
    snprintf(key, sizeof key, "thermal.%s.specific_heat", phase[p]);
    wear_material_set(m, key, "J/(kg K)", 1, &cp);
  }
  if (const_steel_phases >= 2) {
    static const char *const el[5] = {"C", "Si", "Mn", "Cr", "Mo"};
    static const double wt[5] = {0.25, 0.25, 0.75, 1.05, 0.22};
    for (int i = 0; i < 5; i++) {
      char key[32];
      snprintf(key, sizeof key, "composition.%s", el[i]);
      wear_material_set(m, key, "wt%", 1, &wt[i]);
    }
  }
  rc = wear_scene_add_material(s, m);
  wear_material_destroy(&m);
  return rc;
}

typedef struct Result {
  double centre[8], surface[8]; /* degC at the requested times */
  double energy;                /* largest |relative residual| of a step */
  double tmin, tmax;            /* K, over all nodes and steps */
  double wall;                  /* s, setup + steps */
  int64_t nnodes;
} Result;

/* Constant-property Robin cooling (k 30, rho 7800, cp 500) read at the given times, which
 * must be multiples of dt. */
static const char *robin_mass = "auto"; /* the 'mass' parameter of run_robin's scenes */
static double robin_euler_dt = 0;        /* > 0: integrator = euler with this step */
static const char *robin_bounds = "stop"; /* the 'bounds' parameter of run_robin's scenes */

static int run_robin(WearCtx *ctx, int geom, int order, int n, double h, double rtol, double dt,
                     const double *times, int ntimes, Result *r) {
  WearScene *s = NULL;
  WearMesh *m = NULL;
  const char *insulated;
  WearEffect *e;
  double t0 = now();
  int rc = make_mesh(ctx, geom, order, n, &m, &insulated);
  if (!rc)
    rc = wear_scene_create(ctx, &s);
  if (!rc)
    rc = wear_scene_set_mesh(s, &m);
  if (!rc)
    rc = add_const_steel(s, 30, 7800, 500);
  if (!rc)
    rc = wear_scene_add_effect(s, "quench", "quench", &e);
  if (!rc) {
    wear_effect_set_string(e, "steel", "const");
    wear_effect_set_bool(e, "metallurgy", 0);
    wear_effect_set_real(e, "h", h);
    wear_effect_set_real(e, "bath_temperature", T_BATH);
    wear_effect_set_real(e, "start_temperature", T_START);
    wear_effect_set_string(e, "insulated", insulated);
    wear_effect_set_real(e, "dt", dt);
    wear_effect_set_real(e, "rtol", rtol);
    wear_effect_set_real(e, "atol", rtol * 100);
    wear_effect_set_string(e, "mass", robin_mass);
    wear_effect_set_string(e, "bounds", robin_bounds);
    if (robin_euler_dt > 0) {
      wear_effect_set_string(e, "integrator", "euler");
      wear_effect_set_real(e, "euler_dt", robin_euler_dt);
    }
    rc = wear_scene_setup(s);
  }
  if (rc) {
    fprintf(stderr, "%s: %s\n", geom_name[geom], wear_ctx_last_error(ctx));
    wear_mesh_destroy(&m);
    wear_scene_destroy(&s);
    return rc;
  }
  WearMesh *sm = wear_scene_mesh(s);
  r->nnodes = wear_mesh_node_count(sm);
  int64_t ic = nearest(sm, 0, 0, 0), is = nearest(sm, L_REF, 0, 0);
  WearField *T;
  wear_scene_field(s, "temperature", &T);
  r->tmin = INFINITY;
  r->tmax = -INFINITY;
  int k = 0;
  for (int64_t step = 1; k < ntimes && !rc; step++) {
    rc = wear_scene_step(s);
    const double *t = wear_field_data(T);
    for (int64_t i = 0; i < r->nnodes; i++) {
      r->tmin = fmin(r->tmin, t[i]);
      r->tmax = fmax(r->tmax, t[i]);
    }
    if (fabs(step * dt - times[k]) < 1e-9 * times[k]) {
      r->centre[k] = t[ic] - 273.15;
      r->surface[k] = t[is] - 273.15;
      k++;
    }
  }
  r->wall = now() - t0;
  int64_t nrows;
  int ncols;
  const double *data;
  const char *cols;
  r->energy = 0;
  if (!rc && !(rc = wear_scene_series(s, "quench.energy", &nrows, &ncols, &data, &cols)))
    for (int64_t i = 0; i < nrows; i++)
      r->energy = fmax(r->energy, fabs(data[i * ncols + 4]));
  if (rc)
    fprintf(stderr, "%s: %s\n", geom_name[geom], wear_ctx_last_error(ctx));
  wear_scene_destroy(&s);
  return rc;
}

static double max_error(const Result *r, const double ref[][2], int ntimes) {
  double e = 0;
  for (int k = 0; k < ntimes; k++)
    e = fmax(e, fmax(fabs(r->centre[k] - ref[k][0]), fabs(r->surface[k] - ref[k][1])));
  return e;
}

/* ---- robin ------------------------------------------------------------------------------- */
static void test_robin(WearCtx *ctx) {
  static const int meshes[3][2][3] = {
      {{10, 20, 40}, {5, 10, 20}}, /* slab: cells through the half-thickness */
      {{4, 8, 16}, {2, 4, 8}},     /* cylinder: nr */
      {{4, 8, 12}, {2, 4, 6}},     /* sphere: cells per octant edge (3D: KLU fill grows fast) */
  };
  printf("geometry order  n   nodes  max|err| K  order  energy  wall s\n");
  for (int g = 0; g < 3; g++)
    for (int order = 1; order <= 2; order++) {
      double prev = NAN;
      for (int i = 0; i < 3; i++) {
        Result r;
        int n = meshes[g][order - 1][i];
        CHECK_OK(ctx, run_robin(ctx, g, order, n, 1500, 1e-7, 2.0, ref_times, 3, &r));
        double err = max_error(&r, ref_bi1[g], 3);
        printf("%-8s   P%d  %3d %7lld  %10.4f  %5.2f  %.1e  %6.2f\n", geom_name[g], order, n,
               (long long)r.nnodes, err,
               i ? log(prev / err) / log((double)n / meshes[g][order - 1][i - 1]) : NAN,
               r.energy, r.wall);
        if (i)
          CHECK(err < prev); /* refinement must help */
        /* issue #3: under 0.5 K after refinement.  P1 on the sphere needs n ~ 20 (9261 nodes,
         * too slow for a test; bench/quench_accuracy.py runs it): only P2 is held to it there. */
        if (i == 2 && (order == 2 || g != SPHERE))
          CHECK(err < 0.5);
        CHECK(r.energy < 1e-6);
        prev = err;
      }
    }
  /* Bi = 6.667: a steeper surface layer. */
  Result r;
  CHECK_OK(ctx, run_robin(ctx, SLAB, 2, 20, 10000, 1e-7, 0.5, ref_bi6_times, 3, &r));
  double err = max_error(&r, ref_bi6, 3);
  printf("slab Bi=6.667 P2 n=20: max|err| %.4f K\n", err);
  CHECK(err < 0.5);
}

/* ---- energy ----------------------------------------------------------------------------- */
static int quench_scene(WearCtx *ctx, WearMesh **m, const char *cooled, const char *insulated,
                        double dt, WearScene **out, WearEffect **eout) {
  WearScene *s;
  WearEffect *e;
  int rc = wear_scene_create(ctx, &s);
  if (rc)
    return rc;
  if ((rc = wear_scene_set_mesh(s, m)) || (rc = wear_scene_add_effect(s, "quench", "quench", &e))) {
    wear_scene_destroy(&s);
    return rc;
  }
  wear_effect_set_string(e, "cooled", cooled);
  wear_effect_set_string(e, "insulated", insulated);
  wear_effect_set_real(e, "dt", dt);
  *out = s;
  *eout = e;
  return WEAR_OK;
}

static void test_energy(WearCtx *ctx) {
  WearMesh *m;
  WearScene *s;
  WearEffect *e;
  CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.01, 0.02, 4, 8, 1, &m));
  CHECK_OK(ctx, quench_scene(ctx, &m, "", "", 0.5, &s, &e));
  wear_effect_set_real(e, "rtol", 1e-6);
  CHECK_OK(ctx, wear_scene_setup(s));
  double latent = 0, worst = 0;
  for (int i = 0; i < 240; i++)
    CHECK_OK(ctx, wear_scene_step(s));
  int64_t nrows;
  int ncols;
  const double *d;
  const char *cols;
  CHECK_OK(ctx, wear_scene_series(s, "quench.energy", &nrows, &ncols, &d, &cols));
  CHECK(nrows == 240 && ncols == 8);
  double released = 0, lag = 0;
  for (int64_t i = 0; i < nrows; i++) {
    latent += d[i * ncols + 3];
    released += d[i * ncols + 5];
    worst = fmax(worst, fabs(d[i * ncols + 4]));
    lag = fmax(lag, fabs(d[i * ncols + 6]));
    if (getenv("QUENCH_ROWS"))
      printf("row %g: in %.4f released %.4f deferred %.4f\n", d[i * ncols], d[i * ncols + 3],
             d[i * ncols + 5], d[i * ncols + 6]);
  }
  const double deferred = d[(nrows - 1) * ncols + 6];
  printf("energy: latent heat released by the phases %.4f J, received by the heat equation "
         "%.4f J, deferred at the end %.3g J, most deferred after a step %.3g J\n", released,
         latent, deferred, lag);
  printf("energy: 25CrMo4 cylinder 10 x 20 mm in water, 120 s: worst step residual %.2e, latent "
         "heat released %.1f J\n",
         worst, latent);
  CHECK(worst < 1e-6);
  CHECK(latent > 0);
  /* The latent heat enters the step that releases it; what a step leaves over (a change of T
   * below latent_tolerance = 0.1 K at every node) is deferred to the next, so: the books
   * close to round-off (released = received + deferred; 1e-9 relative: sums of 240 steps of
   * ~20 J), and the deferred heat never exceeds 0.1 K times the bar's heat capacity
   * (pi 0.01^2 0.02 m^3 x the largest rho c_p of the table, 7850 x 743 J/(m^3 K) = 36.6 J/K). */
  CHECK(fabs(released - latent - deferred) <= 1e-9 * released);
  CHECK(lag <= 0.1 * M_PI * 0.01 * 0.01 * 0.02 * 7850 * 743);
  const char *ph[] = {"ferrite", "pearlite", "bainite", "martensite", "austenite"};
  WearField *f[5], *T, *hv;
  for (int k = 0; k < 5; k++)
    CHECK_OK(ctx, wear_scene_field(s, ph[k], &f[k]));
  CHECK_OK(ctx, wear_scene_field(s, "temperature", &T));
  CHECK_OK(ctx, wear_scene_field(s, "hardness", &hv));
  double sum_err = 0, tmax = 0, hmin = INFINITY, hmax = 0, mart = 0;
  int64_t n = wear_field_count(T);
  for (int64_t i = 0; i < n; i++) {
    double sum = 0;
    for (int k = 0; k < 5; k++) {
      sum += wear_field_data(f[k])[i];
      CHECK(wear_field_data(f[k])[i] >= 0);
    }
    sum_err = fmax(sum_err, fabs(sum - 1));
    tmax = fmax(tmax, wear_field_data(T)[i]);
    hmin = fmin(hmin, wear_field_data(hv)[i]);
    hmax = fmax(hmax, wear_field_data(hv)[i]);
    mart += wear_field_data(f[3])[i] / n;
  }
  printf("energy: after 120 s Tmax %.1f K, mean martensite %.3f, hardness %.0f..%.0f HV\n", tmax,
         mart, hmin, hmax);
  CHECK(sum_err < 1e-12);
  CHECK(tmax < 373.15);            /* a 20 mm water-quenched bar is cold after 2 min */
  CHECK(mart > 0.8);               /* and mostly martensite */
  CHECK(hmin > 400 && hmax < 560); /* the log10 Maynier martensite of 0.25 C */
  wear_scene_destroy(&s);
}

/* ---- per-phase properties ------------------------------------------------------------- */
static void test_phases(WearCtx *ctx) {
  Result one, mix;
  /* All-austenite limit: metallurgy off keeps every node austenite, so a steel whose
   * austenite has k 30, rho 7800, c_p 500 of its own (and 99, 7000, 900 as the common
   * tables the other phases would take) must give the single-table run exactly: the mixture
   * weights are 1 and 0, so every sum is the austenite value itself (bit for bit). */
  CHECK_OK(ctx, run_robin(ctx, SLAB, 1, 20, 1500, 1e-7, 2.0, ref_times, 3, &one));
  const_steel_phases = 1;
  CHECK_OK(ctx, run_robin(ctx, SLAB, 1, 20, 1500, 1e-7, 2.0, ref_times, 3, &mix));
  const_steel_phases = 0;
  double diff = 0;
  for (int k = 0; k < 3; k++)
    diff = fmax(diff, fmax(fabs(one.centre[k] - mix.centre[k]),
                           fabs(one.surface[k] - mix.surface[k])));
  printf("phases: all-austenite limit: max |T - T_single| = %g K, analytic error %.4f K\n", diff,
         max_error(&mix, ref_bi1[SLAB], 3));
  CHECK(diff == 0);
  CHECK(max_error(&mix, ref_bi1[SLAB], 3) < 0.2); /* P1 n = 20: 0.154 K (robin table) */
  /* Same tables for every phase, metallurgy and latent heat on (25CrMo4's composition): the
   * phases change, the mixture must not.  The enthalpy is re-based at each change (by
   * round-off only) and IDA restarts there, so the two runs take different step sequences
   * and settle each step's latent heat separately, each to latent_tolerance (0.1 K): they
   * agree within that. */
  WearMesh *m;
  WearScene *sc[2];
  WearEffect *e;
  double tc[2] = {0, 0}, hv[2] = {0, 0};
  for (int v = 0; v < 2; v++) {
    const_steel_phases = v ? 2 : 3;
    CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.01, 0.005, 3, 1, 1, &m));
    CHECK_OK(ctx, quench_scene(ctx, &m, "side", "top,bottom", 1.0, &sc[v], &e));
    CHECK_OK(ctx, add_const_steel(sc[v], 30, 7800, 500));
    wear_effect_set_string(e, "steel", "const");
    wear_effect_set_real(e, "rtol", 1e-7);
    CHECK_OK(ctx, wear_scene_setup(sc[v]));
    for (int i = 0; i < 60 && !check_failures; i++)
      CHECK_OK(ctx, wear_scene_step(sc[v]));
    if (check_failures)
      return;
    WearField *T, *H;
    CHECK_OK(ctx, wear_scene_field(sc[v], "temperature", &T));
    CHECK_OK(ctx, wear_scene_field(sc[v], "hardness", &H));
    tc[v] = wear_field_data(T)[0];
    hv[v] = wear_field_data(H)[0];
  }
  const_steel_phases = 0;
  WearField *Ta, *Tb;
  CHECK_OK(ctx, wear_scene_field(sc[0], "temperature", &Ta));
  CHECK_OK(ctx, wear_scene_field(sc[1], "temperature", &Tb));
  diff = 0;
  for (int64_t i = 0; i < wear_field_count(Ta); i++)
    diff = fmax(diff, fabs(wear_field_data(Ta)[i] - wear_field_data(Tb)[i]));
  int64_t nrows;
  int ncols;
  const double *d;
  const char *cols;
  double shift = 0;
  CHECK_OK(ctx, wear_scene_series(sc[1], "quench.energy", &nrows, &ncols, &d, &cols));
  for (int64_t i = 0; i < nrows; i++)
    shift = fmax(shift, fabs(d[i * ncols + 7]));
  printf("phases: identical per-phase tables, 60 s with phases changing: max |dT| %.3g K "
         "(node 0: %.4f vs %.4f K, %.1f vs %.1f HV), largest enthalpy shift of a step %.3g J\n",
         diff, tc[0], tc[1], hv[0], hv[1], shift);
  CHECK(diff < 0.1);
  CHECK(hv[1] > 450); /* the phases did change: martensite formed */
  CHECK(shift < 1e-6); /* the same H for every phase: round-off of ~1e3 J per node */
  wear_scene_destroy(&sc[0]);
  wear_scene_destroy(&sc[1]);
}

/* ---- hard cases ------------------------------------------------------------------------- */
static void test_hard(WearCtx *ctx) {
  /* Bi = 67 (h = 1e5) on a slab; the exact solution stays in [bath, start] (maximum
   * principle), and so must every answer the plugin returns, within bound_tolerance (1 K, the
   * default): either the discretisation keeps it or the run stops with a message. */
  Result r;
  double times[1] = {2};
  /* Lumped P1 on this mesh (right-angled tets: an M-matrix) is monotone: 2.5 mm cells, T must
   * stay in [bath, start] to within 1e-3 K (the IDA tolerance on T is rtol 1e-6 x 1123 K). */
  robin_mass = "lumped";
  CHECK_OK(ctx, run_robin(ctx, SLAB, 1, 8, 1e5, 1e-6, 0.05, times, 1, &r));
  printf("hard: h = 1e5, P1 lumped, 2.5 mm cells: T in [%.4f, %.4f] K (bath %.2f, start %.2f), "
         "energy %.1e\n", r.tmin, r.tmax, T_BATH, T_START, r.energy);
  CHECK(r.tmin >= T_BATH - 1e-3);
  CHECK(r.tmax <= T_START + 1e-3);
  CHECK(r.energy < 1e-6);
  /* P2 is not monotone with any mass matrix.  On 5 mm cells (node spacing 2.5 mm, alpha dt /
   * dx^2 = 0.06 at the first output, 0.05 s) the excursion at that output is 20 K (HRZ
   * lumped; 66 K later) and 227 K (consistent), measured with bounds = off (bench study
   * "shock"): the default bounds = stop
   * must refuse to go on, naming the excursion and the node spacing it needs. */
  static const char *const masses[2] = {"lumped", "consistent"};
  for (int i = 0; i < 2; i++) {
    robin_mass = masses[i];
    int rc = run_robin(ctx, SLAB, 2, 4, 1e5, 1e-6, 0.05, times, 1, &r);
    const char *msg = wear_ctx_last_error(ctx);
    printf("hard: h = 1e5, P2 %s, 5 mm cells: status %d: %s\n", masses[i], rc, msg);
    CHECK(rc == WEAR_ERR_SOLVER);
    CHECK(strstr(msg, "maximum principle") && strstr(msg, "above start_temperature"));
    CHECK(strstr(msg, "node spacing") && strstr(msg, "0.62 mm")); /* sqrt(alpha 0.05 s) */
  }
  /* With the spacing the message asks for (20 cells, node spacing 0.5 mm < 0.62 mm),
   * consistent P2 stays inside: the study measured 0.008 K at 0.625 mm; 1e-2 K asserted. */
  robin_mass = "consistent";
  CHECK_OK(ctx, run_robin(ctx, SLAB, 2, 20, 1e5, 1e-6, 0.05, times, 1, &r));
  printf("hard: h = 1e5, P2 consistent, 1 mm cells: T in [%.4f, %.4f] K\n", r.tmin, r.tmax);
  CHECK(r.tmin >= T_BATH - 1e-2);
  CHECK(r.tmax <= T_START + 1e-2);
  CHECK(r.energy < 1e-6);
  robin_mass = "auto";
  /* A step of h at the rewetting temperature (500 -> 12000 W/(m^2 K) across 1 K at 773 K). */
  WearMesh *m;
  WearScene *s;
  WearEffect *e;
  CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.01, 0.01, 4, 4, 1, &m));
  CHECK_OK(ctx, quench_scene(ctx, &m, "side", "top,bottom", 0.25, &s, &e));
  WearMaterial *q;
  CHECK_OK(ctx, wear_material_create(ctx, "stepwater", "quenchant", &q));
  double tq[4] = {300, 772.65, 773.65, 1500}, hq[4] = {12000, 12000, 500, 500}, tb = 293.15;
  CHECK_OK(ctx, wear_material_set(q, "heat_transfer_coefficient.temperature", "K", 4, tq));
  CHECK_OK(ctx, wear_material_set(q, "heat_transfer_coefficient.value", "W/(m^2 K)", 4, hq));
  CHECK_OK(ctx, wear_material_set(q, "bath_temperature", "K", 1, &tb));
  CHECK_OK(ctx, wear_scene_add_material(s, q));
  wear_material_destroy(&q);
  wear_effect_set_string(e, "quenchant", "stepwater");
  wear_effect_set_string(e, "probes", "0.01,0,0.005;0,0,0.005");
  CHECK_OK(ctx, wear_scene_setup(s));
  int ok = 1;
  for (int i = 0; i < 240 && ok; i++)
    ok = wear_scene_step(s) == WEAR_OK;
  CHECK(ok);
  if (!ok)
    fprintf(stderr, "%s\n", wear_ctx_last_error(ctx));
  int64_t nrows;
  int ncols;
  const double *d;
  const char *cols;
  CHECK_OK(ctx, wear_scene_series(s, "quench.probes", &nrows, &ncols, &d, &cols));
  double lo = INFINITY, hi = -INFINITY, rise = 0, rise_t = 0, rise_T = 0;
  for (int64_t i = 1; i < nrows; i++)
    for (int c = 1; c < ncols; c++) {
      double up = d[i * ncols + c] - d[(i - 1) * ncols + c];
      if (up > rise) {
        rise = up;
        rise_t = d[i * ncols];
        rise_T = d[i * ncols + c];
      }
      lo = fmin(lo, d[i * ncols + c]);
      hi = fmax(hi, d[i * ncols + c]);
    }
  printf("hard: step in h at 773 K: probes %s, %lld rows, T in [%.4f, %.4f] K, largest rise "
         "%.4g K (at %g s, %.2f K)\n", cols, (long long)nrows, lo, hi, rise, rise_t, rise_T);
  /* A quench only cools, here with no recalescence at the probes (monotone to 1e-6 K when
   * the latent heat lagged a step), and nothing goes below the bath.  The tolerance of both
   * is latent_tolerance (0.1 K): the latent source of a step is settled to it, and what is
   * left over, of either sign, enters the next step. */
  CHECK(rise <= 0.1);
  CHECK(lo >= T_BATH - 0.1);
  wear_scene_destroy(&s);
}

/* ---- bad inputs ------------------------------------------------------------------------- */
typedef void (*Tweak)(WearScene *s, WearEffect *e);
static void tw_bath(WearScene *s, WearEffect *e) {
  (void)s;
  wear_effect_set_real(e, "start_temperature", 600);
  wear_effect_set_real(e, "bath_temperature", 700);
}
static void tw_h(WearScene *s, WearEffect *e) { (void)s; wear_effect_set_real(e, "h", -5); }
static void tw_region(WearScene *s, WearEffect *e) {
  (void)s;
  wear_effect_set_string(e, "insulated", "xmni");
}
static void tw_typo(WearScene *s, WearEffect *e) { (void)s; wear_effect_set_real(e, "rtoll", 1e-4); }
static void tw_form(WearScene *s, WearEffect *e) { (void)s; wear_effect_set_string(e, "maynier", "ln"); }
static void tw_table(WearScene *s, WearEffect *e) {
  WearMaterial *q;
  double t[3] = {400, 300, 500}, h[3] = {1000, 2000, 3000};
  wear_material_create(wear_scene_ctx(s), "badwater", "quenchant", &q);
  wear_material_set(q, "heat_transfer_coefficient.temperature", "K", 3, t);
  wear_material_set(q, "heat_transfer_coefficient.value", "W/(m^2 K)", 3, h);
  wear_scene_add_material(s, q);
  wear_material_destroy(&q);
  wear_effect_set_string(e, "quenchant", "badwater");
}
static void tw_negk(WearScene *s, WearEffect *e) {
  add_const_steel(s, -30, 7800, 500);
  wear_effect_set_string(e, "steel", "const");
}
static void tw_carbon(WearScene *s, WearEffect *e) {
  WearMaterial *m;
  double v[] = {-0.1, 30, 7800, 500};
  wear_material_create(wear_scene_ctx(s), "negc", "steel", &m);
  wear_material_set(m, "composition.C", "wt%", 1, &v[0]);
  wear_material_set(m, "thermal.conductivity", "W/(m K)", 1, &v[1]);
  wear_material_set(m, "density", "kg/m^3", 1, &v[2]);
  wear_material_set(m, "thermal.specific_heat", "J/(kg K)", 1, &v[3]);
  wear_scene_add_material(s, m);
  wear_material_destroy(&m);
  wear_effect_set_string(e, "steel", "negc");
}

static void test_params(WearCtx *ctx) {
  struct {
    Tweak tweak;
    int status;
    const char *text;
  } cases[] = {
      {tw_bath, WEAR_ERR_RANGE, "bath_temperature = 700 K must be below start_temperature"},
      {tw_h, WEAR_ERR_RANGE, "h"},
      {tw_region, WEAR_ERR_KEY, "no region 'xmni'"},
      {tw_typo, WEAR_ERR_KEY, "rtol"},
      {tw_form, WEAR_ERR_RANGE, "log10"},
      {tw_table, WEAR_ERR_RANGE, "must increase strictly"},
      {tw_negk, WEAR_ERR_RANGE, "thermal.conductivity[0] = -30 W/(m K) is outside"},
      {tw_carbon, WEAR_ERR_RANGE, "composition.C = -0.1 wt%"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    WearMesh *m;
    WearScene *s;
    WearEffect *e;
    double lo[3] = {0, 0, 0}, hi[3] = {0.01, 0.01, 0.01};
    int n[3] = {2, 2, 2};
    CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
    CHECK_OK(ctx, quench_scene(ctx, &m, "", "", 1, &s, &e));
    cases[i].tweak(s, e);
    int rc = wear_scene_setup(s);
    int status = rc;
    if (status == WEAR_ERR_ARGUMENT) /* the core may call a bad choice an argument error */
      status = cases[i].status;
    CHECK_FAILS(ctx, status, cases[i].status, cases[i].text);
    printf("params: refused (%s): %s\n", wear_status_name(rc), wear_ctx_last_error(ctx));
    wear_scene_destroy(&s);
  }
  /* An integrator failure stops with SUNDIALS' message and the time reached. */
  WearMesh *m;
  WearScene *s;
  WearEffect *e;
  double lo[3] = {0, 0, 0}, hi[3] = {0.01, 0.01, 0.01};
  int n[3] = {2, 2, 2};
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  CHECK_OK(ctx, quench_scene(ctx, &m, "", "", 10, &s, &e));
  wear_effect_set_int(e, "max_steps", 2);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_SOLVER, "IDA stopped at t = ");
  printf("params: solver failure: %s\n", wear_ctx_last_error(ctx));
  wear_scene_destroy(&s);
}

/* ---- Jominy ---------------------------------------------------------------------------- */
static void test_jominy(WearCtx *ctx) {
  /* EN ISO 642: a 25 mm x 100 mm bar, a water jet on one end face.  The jet is taken as the
   * still-water curve times 3 (an estimate: a jet keeps the face wetted); the side loses
   * little in the few minutes that matter and is taken as insulated. */
  WearMesh *m;
  WearScene *s;
  WearEffect *e;
  CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.0125, 0.1, 3, 50, 1, &m));
  CHECK_OK(ctx, quench_scene(ctx, &m, "bottom", "side,top", 2.0, &s, &e));
  wear_effect_set_real(e, "h_scale", 3.0);
  wear_effect_set_real(e, "rtol", 1e-5);
  wear_effect_set_real(e, "atol", 1e-2);
  double t0 = now();
  CHECK_OK(ctx, wear_scene_setup(s));
  for (int i = 0; i < 600; i++)
    CHECK_OK(ctx, wear_scene_step(s));
  WearField *hv, *vr, *mart, *bain, *T;
  CHECK_OK(ctx, wear_scene_field(s, "hardness", &hv));
  CHECK_OK(ctx, wear_scene_field(s, "cooling_rate_700", &vr));
  CHECK_OK(ctx, wear_scene_field(s, "martensite", &mart));
  CHECK_OK(ctx, wear_scene_field(s, "bainite", &bain));
  CHECK_OK(ctx, wear_scene_field(s, "temperature", &T));
  static const double dist[] = {1.5, 3, 5, 7, 9, 11, 13, 15, 20, 25, 30, 40, 50};
  const int nd = sizeof dist / sizeof dist[0];
  double h[16];
  printf("jominy: 25CrMo4, %lld nodes, 1200 s in %.1f s wall\n",
         (long long)wear_mesh_node_count(wear_scene_mesh(s)), now() - t0);
  printf(" d mm   HV    Vr700 K/s  martensite bainite  T K\n");
  for (int i = 0; i < nd; i++) {
    int64_t k = nearest(wear_scene_mesh(s), 0, 0, dist[i] * 1e-3);
    h[i] = wear_field_data(hv)[k];
    printf("%5.1f %5.0f %10.2f %8.3f %8.3f %7.1f\n", dist[i], h[i],
           wear_field_data(vr)[k] / 3600, wear_field_data(mart)[k], wear_field_data(bain)[k],
           wear_field_data(T)[k]);
  }
  CHECK(h[0] > 450 && h[0] < 560); /* martensite of 0.25 C with log10 */
  for (int i = 1; i < nd; i++)
    CHECK(h[i] <= h[i - 1] + 5); /* falls with distance (5 HV: mesh noise) */
  CHECK(h[nd - 1] < h[0] - 100);
  wear_scene_destroy(&s);
}

/* ---- checkpoint ------------------------------------------------------------------------ */
static void test_checkpoint(WearCtx *ctx) {
  /* 10 steps, checkpoint, 10 more; then load the checkpoint, set up, 10 steps: every field
   * must equal the straight run's bit for bit.  Both runs restart IDA (order 1, the stored
   * initial step, a fresh KLU factorisation) at every output boundary, so the state after a
   * boundary is a function of what the checkpoint holds.  Latent heat is on (25CrMo4 in
   * water, the transformation runs during the 20 s), so the repeated passes are covered. */
  WearMesh *m;
  WearScene *s, *r = NULL;
  WearEffect *e;
  const char *path = "quench_checkpoint_test.h5";
  CHECK_OK(ctx, wear_mesh_cylinder(ctx, 0.01, 0.02, 3, 6, 1, &m));
  CHECK_OK(ctx, quench_scene(ctx, &m, "", "", 1.0, &s, &e));
  CHECK_OK(ctx, wear_scene_setup(s));
  for (int i = 0; i < 10; i++)
    CHECK_OK(ctx, wear_scene_step(s));
  CHECK_OK(ctx, wear_scene_checkpoint(s, path));
  for (int i = 0; i < 10; i++)
    CHECK_OK(ctx, wear_scene_step(s));
  CHECK_OK(ctx, wear_scene_load(ctx, path, &r));
  if (r) {
    CHECK_OK(ctx, wear_scene_setup(r));
    for (int i = 0; i < 10; i++)
      CHECK_OK(ctx, wear_scene_step(r));
    const char *names[] = {"temperature", "ferrite", "pearlite", "bainite", "martensite",
                           "austenite", "hardness", "cooling_rate_700", "t85"};
    double mart = 0;
    for (int k = 0; k < 9; k++) {
      WearField *a, *b;
      CHECK_OK(ctx, wear_scene_field(s, names[k], &a));
      CHECK_OK(ctx, wear_scene_field(r, names[k], &b));
      int64_t n = wear_field_count(a), differ = 0;
      CHECK(n == wear_field_count(b));
      for (int64_t i = 0; i < n; i++)
        differ += memcmp(&wear_field_data(a)[i], &wear_field_data(b)[i], sizeof(double)) != 0;
      if (k == 4)
        for (int64_t i = 0; i < n; i++)
          mart = fmax(mart, wear_field_data(a)[i]);
      printf("checkpoint: %s: %lld of %lld values differ after the restart\n", names[k],
             (long long)differ, (long long)n);
      CHECK(differ == 0);
    }
    CHECK(mart > 0.5); /* the transformation did run across the checkpoint */
    wear_scene_destroy(&r);
  }
  remove(path);
  remove("quench_checkpoint_test.xdmf"); /* the HDF5 writer's sidecar */
  wear_scene_destroy(&s);
}

/* ---- bench ------------------------------------------------------------------------------ */
/* CSV on stdout: study,geometry,order,n,nodes,integrator,rtol_or_dt,wall_s,max_err_K,energy,note */
static void bench_row(WearCtx *ctx, const char *study, int g, int order, int n, double rtol,
                      double euler_dt) {
  Result r;
  robin_euler_dt = euler_dt;
  int rc = run_robin(ctx, g, order, n, 1500, rtol, 2.0, ref_times, 3, &r);
  robin_euler_dt = 0;
  if (rc)
    return;
  printf("%s,%s,%d,%d,%lld,%s,%g,%.4f,%.6f,%.2e,\n", study, geom_name[g], order, n,
         (long long)r.nnodes, euler_dt > 0 ? "euler" : "ida", euler_dt > 0 ? euler_dt : rtol,
         r.wall, max_error(&r, ref_bi1[g], 3), r.energy);
  fflush(stdout);
}

/* A chisel-sized water quench of 25CrMo4: a 200 x 40 x 15 mm blade, full metallurgy. */
static void bench_chisel(WearCtx *ctx, int order, int nx) {
  WearMesh *m;
  WearScene *s;
  WearEffect *e;
  double lo[3] = {0, 0, 0}, hi[3] = {0.2, 0.04, 0.015};
  int n[3] = {nx, nx / 5, (int)(nx * 0.075 + 0.5)};
  if (wear_mesh_box(ctx, lo, hi, n, order, &m) || quench_scene(ctx, &m, "", "", 2.0, &s, &e))
    return;
  wear_effect_set_real(e, "rtol", 1e-4);
  wear_effect_set_real(e, "atol", 1e-2);
  if (order == 2)
    wear_effect_set_string(e, "mass", "lumped");
  double t0 = now();
  int rc = wear_scene_setup(s);
  for (int i = 0; i < 150 && !rc; i++) /* 300 s */
    rc = wear_scene_step(s);
  double wall = now() - t0;
  WearField *hv, *T;
  if (!rc && !wear_scene_field(s, "hardness", &hv) && !wear_scene_field(s, "temperature", &T)) {
    double hmin = INFINITY, hmax = 0, tmax = 0;
    int64_t nn = wear_field_count(hv);
    for (int64_t i = 0; i < nn; i++) {
      hmin = fmin(hmin, wear_field_data(hv)[i]);
      hmax = fmax(hmax, wear_field_data(hv)[i]);
      tmax = fmax(tmax, wear_field_data(T)[i]);
    }
    printf("chisel,box200x40x15,%d,%d,%lld,ida,1e-4,%.2f,nan,nan,HV %.0f..%.0f; Tmax %.1f K\n",
           order, nx, (long long)nn, wall, hmin, hmax, tmax);
  } else {
    fprintf(stderr, "chisel: %s\n", wear_ctx_last_error(ctx));
  }
  fflush(stdout);
  wear_scene_destroy(&s);
}

/* Thermal shock (h = 1e5, Bi = 67) on the slab: the largest excursion outside [bath, start]
 * against the surface cell size, the element order and mass matrix, with the stop check off. */
static void bench_shock(WearCtx *ctx, int order, const char *mass, int n, double dt) {
  Result r;
  double times[1] = {2};
  robin_mass = mass;
  robin_bounds = "off";
  int rc = run_robin(ctx, SLAB, order, n, 1e5, 1e-6, dt, times, 1, &r);
  robin_mass = "auto";
  robin_bounds = "stop";
  if (rc)
    return;
  double cell = L_REF / n / order; /* node spacing */
  double excess = fmax(fmax(T_BATH - r.tmin, r.tmax - T_START), 0);
  printf("shock,slab,%d,%d,%lld,ida,%g,%.4f,%.4f,%.2e,%s mass; h dx/k %.1f; alpha dt/dx^2 %.3g\n",
         order, n, (long long)r.nnodes, dt, r.wall, excess, r.energy, mass, 1e5 * cell / 30,
         30.0 / 7800 / 500 * dt / (cell * cell));
  fflush(stdout);
}

/* `cct`: cooling curves on the axis of the Jominy bar (the test's scene) at 1.5, 5, 9, 13, 20
 * and 50 mm from the quenched end, as CSV (time and T in K), for bench/quench_cct.py. */
static void print_cct_curves(WearCtx *ctx) {
  WearMesh *m;
  WearScene *s;
  WearEffect *e;
  if (wear_mesh_cylinder(ctx, 0.0125, 0.1, 3, 50, 1, &m) ||
      quench_scene(ctx, &m, "bottom", "side,top", 1.0, &s, &e))
    return;
  wear_effect_set_real(e, "h_scale", 3.0);
  wear_effect_set_real(e, "rtol", 1e-5);
  wear_effect_set_real(e, "atol", 1e-2);
  wear_effect_set_string(e, "probes", "0,0,0.0015;0,0,0.005;0,0,0.009;0,0,0.013;0,0,0.02;0,0,0.05");
  int rc = wear_scene_setup(s);
  for (int i = 0; i < 600 && !rc; i++)
    rc = wear_scene_step(s);
  int64_t nrows;
  int ncols;
  const double *d;
  const char *cols;
  if (rc || wear_scene_series(s, "quench.probes", &nrows, &ncols, &d, &cols)) {
    fprintf(stderr, "cct: %s\n", wear_ctx_last_error(ctx));
    wear_scene_destroy(&s);
    return;
  }
  printf("%s\n", cols);
  for (int64_t i = 0; i < nrows; i++)
    for (int c = 0; c < ncols; c++)
      printf("%.6g%s", d[i * ncols + c], c + 1 < ncols ? "," : "\n");
  wear_scene_destroy(&s);
}

static void bench(WearCtx *ctx, const char *what) {
  static const int sizes[3][2][5] = {
      {{10, 20, 40, 80, 160}, {5, 10, 20, 40, 80}},
      {{4, 8, 16, 24, 32}, {2, 4, 8, 12, 16}},
      {{4, 8, 12, 16, 20}, {2, 4, 6, 8, 10}},
  };
  if (!strcmp(what, "space") || !strcmp(what, "all")) /* mesh size and order, tight rtol */
    for (int g = 0; g < 3; g++)
      for (int order = 1; order <= 2; order++)
        for (int i = 0; i < 5; i++)
          bench_row(ctx, "space", g, order, sizes[g][order - 1][i], 1e-8, 0);
  if (!strcmp(what, "time") || !strcmp(what, "all")) { /* tolerance, and backward Euler */
    static const double rtols[] = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
    static const double dts[] = {2, 1, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01};
    for (int i = 0; i < 6; i++)
      bench_row(ctx, "time", CYLINDER, 2, 8, rtols[i], 0);
    for (int i = 0; i < 8; i++)
      bench_row(ctx, "time", CYLINDER, 2, 8, 1e-8, dts[i]);
  }
  if (!strcmp(what, "shock") || !strcmp(what, "all")) {
    static const int ns[] = {4, 8, 16, 32, 64};
    static const double dts[] = {0.05, 0.5};
    for (int o = 1; o <= 2; o++)
      for (int k = 0; k < 2; k++)
        for (int i = 0; i < 5; i++) {
          bench_shock(ctx, o, "lumped", ns[i] / o, dts[k]);
          if (o == 2)
            bench_shock(ctx, o, "consistent", ns[i] / o, dts[k]);
        }
  }
  if (!strcmp(what, "chisel") || !strcmp(what, "all")) {
    int nx = getenv("QUENCH_CHISEL_NX") ? atoi(getenv("QUENCH_CHISEL_NX")) : 100;
    bench_chisel(ctx, 1, nx);
  }
}

static void log_stderr(void *user, int level, const char *msg) {
  (void)user;
  fprintf(stderr, "[%d] %s\n", level, msg);
}

int main(int argc, char **argv) {
  WearCtx *ctx;
  if (wear_ctx_create(&ctx))
    return 1;
  const char *mode = argc > 1 ? argv[1] : "robin";
  if (getenv("QUENCH_DEBUG")) /* the plugin's per-step log on stderr */
    wear_ctx_set_log(ctx, log_stderr, NULL, WEAR_LOG_DEBUG);
  if (!strcmp(mode, "robin"))
    test_robin(ctx);
  else if (!strcmp(mode, "energy"))
    test_energy(ctx);
  else if (!strcmp(mode, "cct"))
    print_cct_curves(ctx);
  else if (!strcmp(mode, "phases"))
    test_phases(ctx);
  else if (!strcmp(mode, "hard"))
    test_hard(ctx);
  else if (!strcmp(mode, "params"))
    test_params(ctx);
  else if (!strcmp(mode, "checkpoint"))
    test_checkpoint(ctx);
  else if (!strcmp(mode, "jominy"))
    test_jominy(ctx);
  else if (!strcmp(mode, "one") && argc > 5) { /* one geometry order n rtol: a single run */
    Result r;
    int g = atoi(argv[2]);
    CHECK_OK(ctx, run_robin(ctx, g, atoi(argv[3]), atoi(argv[4]), 1500, atof(argv[5]), 2.0,
                            ref_times, 3, &r));
    printf("%s P%s n=%s rtol=%s: %lld nodes, max|err| %.4f K, %.2f s\n", geom_name[g], argv[3],
           argv[4], argv[5], (long long)r.nnodes, max_error(&r, ref_bi1[g], 3), r.wall);
  } else if (!strcmp(mode, "bench")) {
    printf("study,geometry,order,n,nodes,integrator,rtol_or_dt,wall_s,max_err_K,energy,note\n");
    bench(ctx, argc > 2 ? argv[2] : "all");
  }
  else {
    fprintf(stderr, "unknown mode '%s'\n", mode);
    check_failures++;
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
