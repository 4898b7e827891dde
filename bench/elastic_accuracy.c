/* Accuracy against cost of the elastic effect: linear (P1) and quadratic (P2) tetrahedra over
 * mesh size, on
 *   - NAFEMS LE10 (thick elliptic plate, 1 MPa on the top face): sigma_yy at point D
 *     (2, 0, 0.3) m against the published -5.38 MPa;
 *   - NAFEMS LE1 (elliptic membrane, 10 MPa outward): sigma_yy at D (2, 0) against 92.7 MPa;
 *   - the Lamé thick cylinder (a = 0.1, b = 0.2 m, 100 MPa inside, plane strain, quarter):
 *     radial displacement and hoop stress at the bore against the closed form, at nu = 0.3 and
 *     nu = 0.4999.
 * Each run times the first step (analysis + factorisation + solve, through the scene API) and a
 * second step with a new load (one solve, the factor reused).  CSV on stdout.
 *
 * Build and run: bench/elastic_accuracy.sh (needs the build in build/). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "wear/wear.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *bench_ordering = "metis";

typedef void (*MapFn)(const double p[3], double x[3]);

/* A box [0,1] x [0,pi/2] x [z0,z1] mapped node by node (midside nodes too: curved P2). */
static WearMesh *mapped(WearCtx *ctx, const int n[3], double z0, double z1, MapFn map) {
  double lo[3] = {0, 0, z0}, hi[3] = {1, M_PI / 2, z1};
  WearMesh *m = NULL;
  if (wear_mesh_box(ctx, lo, hi, n, 2, &m))
    return NULL;
  int64_t nn = wear_mesh_node_count(m);
  double *x = malloc((size_t)nn * 3 * sizeof *x);
  if (!x)
    return m;
  const double *p = wear_mesh_nodes(m);
  for (int64_t v = 0; v < nn; v++)
    map(p + 3 * v, x + 3 * v);
  wear_mesh_set_nodes(m, nn, x);
  free(x);
  return m;
}

/* LE10: between the ellipses (2, 1) and (3.25, 2.75) m. */
static void map_le10(const double p[3], double x[3]) {
  double s = p[0], c = cos(p[1]), sn = sin(p[1]);
  x[0] = (1 - s) * 2.0 * c + s * 3.25 * c;
  x[1] = (1 - s) * 1.0 * sn + s * 2.75 * sn;
  x[2] = p[2];
}

static void map_lame(const double p[3], double x[3]) {
  double r = 0.1 + 0.1 * p[0];
  x[0] = r * cos(p[1]);
  x[1] = r * sin(p[1]);
  x[2] = p[2];
}

typedef struct Run {
  int64_t nodes, dofs, nnz_L;
  double first_s, analyse_s, factor_s, solve_s, resolve_s;
  double err1, err2; /* case-specific relative errors */
  double value;
} Run;

static double series_col(WearScene *s, int64_t row, int col) {
  const double *data;
  int64_t nrows;
  int ncols;
  const char *cols;
  if (wear_scene_series(s, "elastic", &nrows, &ncols, &data, &cols) || row >= nrows)
    return NAN;
  return data[row * ncols + col];
}

/* Common driver: mesh taken, effect parameters set by the caller through cfg; two steps (the
 * second with a 1 N load added through a node force field). */
static WearScene *run_scene(WearCtx *ctx, WearMesh *m, int order, double nu, const char *disp,
                            const char *trac, Run *r) {
  WearScene *s = NULL;
  WearEffect *e;
  wear_scene_create(ctx, &s);
  wear_scene_set_mesh(s, &m);
  WearField *f;
  wear_scene_add_field(s, "probe_force", "N", WEAR_LOC_NODE, 3, NULL, &f);
  wear_scene_add_effect(s, "elastic", "elastic", &e);
  wear_effect_set_real(e, "E", 210e9);
  wear_effect_set_real(e, "nu", nu);
  wear_effect_set_int(e, "order", order);
  wear_effect_set_string(e, "displacement", disp);
  wear_effect_set_string(e, "traction", trac);
  wear_effect_set_string(e, "force_field", "probe_force");
  wear_effect_set_string(e, "ordering", bench_ordering);
  double t0 = now();
  if (wear_scene_setup(s) || wear_scene_step(s)) {
    fprintf(stderr, "elastic_accuracy: %s\n", wear_ctx_last_error(ctx));
    wear_scene_destroy(&s);
    return NULL;
  }
  r->first_s = now() - t0;
  r->dofs = (int64_t)series_col(s, 0, 8);
  r->analyse_s = series_col(s, 0, 9);
  r->factor_s = series_col(s, 0, 10);
  r->solve_s = series_col(s, 0, 11);
  r->nnz_L = (int64_t)series_col(s, 0, 12);
  r->nodes = wear_mesh_node_count(wear_scene_mesh(s));
  /* the second load case, kept negligible so the results below are the first case's */
  wear_field_data(f)[2] = 1e-9;
  t0 = now();
  if (wear_scene_step(s))
    fprintf(stderr, "elastic_accuracy: %s\n", wear_ctx_last_error(ctx));
  r->resolve_s = now() - t0;
  return s;
}

static int64_t nearest(WearMesh *m, const double p[3]) {
  const double *x = wear_mesh_nodes(m);
  int64_t best = 0;
  double bd = INFINITY;
  for (int64_t v = 0; v < wear_mesh_node_count(m); v++) {
    double d = pow(x[3 * v] - p[0], 2) + pow(x[3 * v + 1] - p[1], 2) + pow(x[3 * v + 2] - p[2], 2);
    if (d < bd) {
      bd = d;
      best = v;
    }
  }
  return best;
}

/* The mesh as text for a peer solver (bench/elastic_peer_ccx.py): counts, nodes, 10-node tets,
 * boundary triangles with their region names. */
static void dump(WearMesh *m, const char *path) {
  FILE *f = fopen(path, "w");
  if (!f)
    return;
  int64_t nn = wear_mesh_node_count(m), nt = wear_mesh_tet_count(m), nf = wear_mesh_tri_count(m);
  int npt = wear_mesh_nodes_per_tet(m);
  fprintf(f, "%lld %lld %lld %d\n", (long long)nn, (long long)nt, (long long)nf, npt);
  const double *x = wear_mesh_nodes(m);
  for (int64_t v = 0; v < nn; v++)
    fprintf(f, "%.17g %.17g %.17g\n", x[3 * v], x[3 * v + 1], x[3 * v + 2]);
  const int64_t *t = wear_mesh_tets(m);
  for (int64_t e = 0; e < nt; e++)
    for (int k = 0; k < npt; k++)
      fprintf(f, "%lld%c", (long long)t[e * npt + k], k + 1 < npt ? ' ' : '\n');
  const int64_t *tr = wear_mesh_tris(m);
  const int32_t *reg = wear_mesh_tri_regions(m);
  for (int64_t e = 0; e < nf; e++)
    fprintf(f, "%lld %lld %lld %s\n", (long long)tr[3 * e], (long long)tr[3 * e + 1],
            (long long)tr[3 * e + 2], wear_mesh_region_name(m, reg[e]));
  fclose(f);
}

/* LE1: the same plan as a 0.1 m membrane, 10 MPa outward on the outer edge, z held on two
 * mid-plane lines; sigma_yy at D = (2, 0, 0) is 92.7 MPa. */
static int le1(WearCtx *ctx, int order, int k, Run *r) {
  int n[3] = {2 * k, 3 * k, 2};
  WearMesh *m = mapped(ctx, n, -0.05, 0.05, map_le10);
  if (!m)
    return 1;
  WearScene *s = run_scene(ctx, m, order, 0.3,
                           "ymin: y=0; ymax: x=0; ymin[z=0]: z=0; ymax[z=0]: z=0",
                           "xmax: p=-10e6", r);
  if (!s)
    return 1;
  const double D[3] = {2.0, 0, 0};
  WearField *sf;
  wear_scene_field(s, "stress", &sf);
  r->value = wear_field_data(sf)[6 * nearest(wear_scene_mesh(s), D) + 1];
  r->err1 = r->value / 92.7e6 - 1;
  r->err2 = NAN;
  wear_scene_destroy(&s);
  return 0;
}

static int le10(WearCtx *ctx, int order, int k, Run *r) {
  int n[3] = {2 * k, 3 * k, 2 * k};
  WearMesh *m = mapped(ctx, n, -0.3, 0.3, map_le10);
  if (!m)
    return 1;
  WearField *sf;
  WearScene *s = run_scene(ctx, m, order, 0.3,
                           "xmax: x=0, y=0; xmax[z=0]: z=0; ymin: y=0; ymax: x=0",
                           "zmax: p=1e6", r);
  if (!s)
    return 1;
  const char *dir = getenv("ELASTIC_DUMP_DIR");
  if (dir && order == 2) {
    char path[1024];
    snprintf(path, sizeof path, "%s/le10_k%d.txt", dir, k);
    dump(wear_scene_mesh(s), path);
  }
  const double D[3] = {2.0, 0, 0.3};
  int64_t v = nearest(wear_scene_mesh(s), D);
  wear_scene_field(s, "stress", &sf);
  r->value = wear_field_data(sf)[6 * v + 1];
  r->err1 = r->value / -5.38e6 - 1;
  r->err2 = NAN;
  wear_scene_destroy(&s);
  return 0;
}

static int lame(WearCtx *ctx, int order, int k, double nu, Run *r) {
  int n[3] = {k, 2 * k, 1};
  WearMesh *m = mapped(ctx, n, 0, 0.02, map_lame);
  if (!m)
    return 1;
  WearScene *s = run_scene(ctx, m, order, nu, "ymin: y=0; ymax: x=0; zmin: z=0; zmax: z=0",
                           "xmin: p=100e6", r);
  if (!s)
    return 1;
  WearField *fu, *fs;
  wear_scene_field(s, "displacement", &fu);
  wear_scene_field(s, "stress", &fs);
  WearMesh *sm = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(sm), *u = wear_field_data(fu), *S = wear_field_data(fs);
  const double a = 0.1, b = 0.2, p = 100e6, E = 210e9, A = p * a * a / (b * b - a * a);
  double ur = 0, hoop = 0;
  int cnt = 0;
  for (int64_t v = 0; v < wear_mesh_node_count(sm); v++) {
    double X = x[3 * v], Y = x[3 * v + 1], rr = hypot(X, Y), c = X / rr, sn = Y / rr;
    if (fabs(rr - a) > 1e-9)
      continue;
    ur += u[3 * v] * c + u[3 * v + 1] * sn;
    hoop += S[6 * v] * sn * sn + S[6 * v + 1] * c * c - 2 * S[6 * v + 3] * c * sn;
    cnt++;
  }
  double ur_a = (1 + nu) / E * A * ((1 - 2 * nu) * a + b * b / a);
  double hoop_a = A * (1 + b * b / (a * a));
  r->value = ur / cnt;
  r->err1 = ur / cnt / ur_a - 1;
  r->err2 = hoop / cnt / hoop_a - 1;
  wear_scene_destroy(&s);
  return 0;
}

static void row(const char *name, int order, int k, const Run *r) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("%s,%d,%d,%lld,%lld,%lld,%.4f,%.4f,%.4f,%.5f,%.5f,%.6e,%.6e,%.6e,%ld\n", name, order,
         k, (long long)r->nodes, (long long)r->dofs, (long long)r->nnz_L, r->first_s,
         r->analyse_s, r->factor_s, r->solve_s, r->resolve_s, r->value, r->err1, r->err2,
         ru.ru_maxrss);
  fflush(stdout);
}

int main(int argc, char **argv) {
  int quick = argc > 1 && !strcmp(argv[1], "--quick");
  WearCtx *ctx;
  if (wear_ctx_create(&ctx))
    return 1;
  printf("case,order,k,nodes,dofs,nnz_L,first_step_s,analyse_s,factor_s,solve_s,resolve_s,"
         "value,err1,err2,maxrss_kB\n");
  /* mesh parameter k: LE10 2k x 3k x 2k cells, Lamé k x 2k x 1; P1 goes further for the same
   * cost. */
  const int kp2[] = {1, 2, 3, 4, 6}, kp1[] = {1, 2, 3, 4, 6, 8, 11};
  const int np2 = quick ? 3 : 5, np1 = quick ? 4 : 7;
  Run r;
  for (int i = 0; i < np1; i++)
    if (!le10(ctx, 1, kp1[i], &r))
      row("le10", 1, kp1[i], &r);
  for (int i = 0; i < np2; i++)
    if (!le10(ctx, 2, kp2[i], &r))
      row("le10", 2, kp2[i], &r);
  /* the same LE10 meshes ordered by AMD instead of METIS */
  bench_ordering = "amd";
  for (int i = 0; i < np2 - 1; i++)
    if (!le10(ctx, 2, kp2[i], &r))
      row("le10_amd", 2, kp2[i], &r);
  bench_ordering = "metis";
  const int k1[] = {1, 2, 4, 8, 16};
  for (int order = 1; order <= 2; order++)
    for (int i = 0; i < (quick ? 3 : 5); i++)
      if (!le1(ctx, order, k1[i], &r))
        row("le1", order, k1[i], &r);
  const int kl[] = {2, 4, 8, 16, 32};
  for (int nuk = 0; nuk < 2; nuk++) {
    double nu = nuk ? 0.4999 : 0.3;
    const char *name = nuk ? "lame_nu0.4999" : "lame_nu0.3";
    for (int order = 1; order <= 2; order++)
      for (int i = 0; i < (quick ? 3 : 5); i++)
        if (!lame(ctx, order, kl[i], nu, &r))
          row(name, order, kl[i], &r);
  }
  wear_ctx_destroy(&ctx);
  return 0;
}
