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
#include <malloc.h>
#include <time.h>

#include "wear/wear.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *bench_ordering = "metis";
/* Material zones of the elastic effect (its `zones` key), set for the chisel runs only (the
 * carbide tip of --chisel-zones); NULL: steel everywhere. */
static const char *bench_zones = NULL;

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

/* Radial grading of the LE10/LE1 meshes: s -> s^grade puts smaller cells at the inner ellipse,
 * where D lies (1: uniform). */
static double le10_grade = 1;

/* LE10: between the ellipses (2, 1) and (3.25, 2.75) m. */
static void map_le10(const double p[3], double x[3]) {
  double s = pow(p[0], le10_grade), c = cos(p[1]), sn = sin(p[1]);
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

/* Peak resident memory of one run: the kernel's high-water mark is reset before the run
 * (clear_refs, Linux 4.0+; where that fails the figure is the process's peak so far). */
static void reset_peak(void) {
  malloc_trim(0); /* give freed heap back first, so the floor is what is still in use */
  FILE *f = fopen("/proc/self/clear_refs", "w");
  if (f) {
    fputs("5", f);
    fclose(f);
  }
}

static long peak_kB(void) {
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  long kb = -1;
  while (f && fgets(line, sizeof line, f))
    if (!strncmp(line, "VmHWM:", 6))
      kb = atol(line + 6);
  if (f)
    fclose(f);
  return kb;
}

typedef struct Run {
  int64_t nodes, dofs, nnz_L;
  long maxrss_kB;
  int k;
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
  if (bench_zones)
    wear_effect_set_string(e, "zones", bench_zones);
  reset_peak();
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
  r->maxrss_kB = peak_kB();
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
  if (dir && order == 2 && le10_grade == 1 && !strcmp(bench_ordering, "metis")) {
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
  r->maxrss_kB = peak_kB();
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
  r->maxrss_kB = peak_kB();
  wear_scene_destroy(&s);
  return 0;
}

static void row(const char *name, int order, int k, const Run *r) {
  printf("%s,%d,%d,%lld,%lld,%lld,%.4f,%.4f,%.4f,%.5f,%.5f,%.6e,%.6e,%.6e,%ld\n", name, order,
         k, (long long)r->nodes, (long long)r->dofs, (long long)r->nnz_L, r->first_s,
         r->analyse_s, r->factor_s, r->solve_s, r->resolve_s, r->value, r->err1, r->err2,
         r->maxrss_kB);
  fflush(stdout);
}

/* Timings are medians of bench_reps runs (ELASTIC_REPS, default 3; a run whose first step takes
 * over 5 s is not repeated): the load of a shared machine moves single timings by tens of per
 * cent.  Errors, sizes and memory are the same in every run. */
static int bench_reps = 3;

static double median3(double *v, int n) {
  for (int i = 1; i < n; i++) /* insertion sort of at most a few values */
    for (int j = i; j > 0 && v[j] < v[j - 1]; j--) {
      double t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void median_runs(const Run *tries, int n, Run *out) {
  double v[8];
  *out = tries[n - 1];
#define MEDIAN_OF(field)                                                                          \
  do {                                                                                            \
    for (int i = 0; i < n; i++)                                                                   \
      v[i] = tries[i].field;                                                                      \
    out->field = median3(v, n);                                                                   \
  } while (0)
  MEDIAN_OF(first_s);
  MEDIAN_OF(analyse_s);
  MEDIAN_OF(factor_s);
  MEDIAN_OF(solve_s);
  MEDIAN_OF(resolve_s);
#undef MEDIAN_OF
}

#define MEASURE(rc, call)                                                                         \
  do {                                                                                            \
    Run tries_[8];                                                                                \
    int n_ = 0;                                                                                   \
    for (;;) {                                                                                    \
      (rc) = (call);                                                                              \
      if (rc)                                                                                     \
        break;                                                                                    \
      tries_[n_++] = r;                                                                           \
      if (n_ >= bench_reps || r.first_s > 5)                                                      \
        break;                                                                                    \
    }                                                                                             \
    if (!(rc))                                                                                    \
      median_runs(tries_, n_, &r);                                                                \
  } while (0)

/* ---- the chisel study ------------------------------------------------------------------------
 * A chisel-sized part, fixed at its bolt holes and loaded on the tip.  Without a mesh file it is
 * a 250 x 50 x 20 mm plate (the size of a chisel's shank and tip) from the core's box generator:
 * two 20 x 30 mm bolt patches on the bottom face (x in [20, 40] and [60, 80] mm, y in [10, 40]
 * mm) held in all components, a traction on the end face x = 250 mm; meshes of 5, 10, 15, ...
 * cells across the 50 mm width keep both patches on cell boundaries.  With --chisel-text (a mesh
 * converted from any meshio format by bench/elastic_mesh_text.py) the file's mesh is used and
 * refined by splitting every tet into 8.
 * Measured: the mean displacement along the load over the loaded face (the compliance divided by
 * the load: a global quantity, exact quadrature for each order: corners for P1, midsides for
 * P2) and the von Mises stress at a probe point (plate: (160, 20, 20) mm on the top face, away
 * from the patches' edge singularities).  Reference: Richardson extrapolation of the three finest
 * P2 results with the observed order (the finest P2 result when the order is not positive). */
typedef struct ChiselCfg {
  const char *text;     /* mesh file (text dump) or NULL: the plate */
  const char *fixed, *traction;
  double probe[3];
  int have_probe;
  long max_dofs;
  const char *zones; /* elastic `zones` (e.g. the carbide tip) or NULL */
  int levels[2];     /* mesh file: refinement levels for P1 and P2 */
} ChiselCfg;

/* Text mesh: "nn nt nf npt", nodes, tets, boundary triangles "a b c region". */
static WearMesh *read_text(WearCtx *ctx, const char *path) {
  FILE *f = fopen(path, "r");
  if (!f)
    return NULL;
  long long nn, nt, nf;
  int npt;
  WearMesh *m = NULL;
  double *x = NULL;
  int64_t *t = NULL, *tr = NULL;
  int32_t *reg = NULL;
  if (fscanf(f, "%lld %lld %lld %d", &nn, &nt, &nf, &npt) != 4 || (npt != 4 && npt != 10))
    goto out;
  x = malloc((size_t)nn * 3 * sizeof *x);
  t = malloc((size_t)nt * npt * sizeof *t);
  tr = malloc((size_t)(nf ? nf : 1) * 3 * sizeof *tr);
  reg = malloc((size_t)(nf ? nf : 1) * sizeof *reg);
  if (!x || !t || !tr || !reg || wear_mesh_create(ctx, &m))
    goto out;
  for (long long i = 0; i < 3 * nn; i++)
    if (fscanf(f, "%lf", &x[i]) != 1)
      goto fail;
  for (long long i = 0; i < nt * npt; i++) {
    long long v;
    if (fscanf(f, "%lld", &v) != 1)
      goto fail;
    t[i] = v;
  }
  for (long long i = 0; i < nf; i++) {
    long long a, b, c;
    char name[128];
    if (fscanf(f, "%lld %lld %lld %127s", &a, &b, &c, name) != 4)
      goto fail;
    tr[3 * i] = a;
    tr[3 * i + 1] = b;
    tr[3 * i + 2] = c;
    if (wear_mesh_region_id(m, name, &reg[i]) && wear_mesh_add_region(m, name, &reg[i]))
      goto fail;
  }
  if (wear_mesh_set_nodes(m, nn, x) || wear_mesh_set_tets(m, nt, npt, t) ||
      (nf ? wear_mesh_set_boundary(m, nf, tr, reg) : wear_mesh_extract_boundary(m)))
    goto fail;
  goto out;
fail:
  wear_mesh_destroy(&m);
out:
  fclose(f);
  free(x); free(t); free(tr); free(reg);
  return m;
}

typedef struct Edge {
  int64_t a, b, mid;
} Edge;

static int cmp_edge(const void *p, const void *q) {
  const Edge *x = p, *y = q;
  if (x->a != y->a)
    return x->a < y->a ? -1 : 1;
  return (x->b > y->b) - (x->b < y->b);
}

static int64_t mid_of(const Edge *e, size_t n, int64_t a, int64_t b) {
  Edge key = {a < b ? a : b, a < b ? b : a, 0};
  const Edge *hit = bsearch(&key, e, n, sizeof *e, cmp_edge);
  return hit ? hit->mid : -1;
}

static double tet_volume6(const double *x, const int64_t *t) {
  const double *a = x + 3 * t[0], *b = x + 3 * t[1], *c = x + 3 * t[2], *d = x + 3 * t[3];
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; k++) {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
    w[k] = d[k] - a[k];
  }
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/* Uniform refinement of the mesh's corner tets: every tet into 8 (4 corners and the inner
 * octahedron cut along one diagonal), every boundary triangle into 4 in its region; 4-node. */
static WearMesh *refine(WearCtx *ctx, WearMesh *in) {
  const int npt = wear_mesh_nodes_per_tet(in);
  const int64_t nt = wear_mesh_tet_count(in), nf = wear_mesh_tri_count(in);
  int64_t *corners = malloc((size_t)nt * 4 * sizeof *corners);
  WearMesh *q = NULL, *out = NULL;
  for (int64_t e = 0; e < nt; e++)
    for (int k = 0; k < 4; k++)
      corners[4 * e + k] = wear_mesh_tets(in)[npt * e + k];
  if (wear_mesh_create(ctx, &q) ||
      wear_mesh_set_nodes(q, wear_mesh_node_count(in), wear_mesh_nodes(in)) ||
      wear_mesh_set_tets(q, nt, 4, corners) || wear_mesh_make_quadratic(q)) {
    free(corners);
    wear_mesh_destroy(&q);
    return NULL;
  }
  free(corners);
  static const int ed[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  const int64_t *t10 = wear_mesh_tets(q);
  const double *x = wear_mesh_nodes(q);
  size_t ne = (size_t)nt * 6;
  Edge *edges = malloc(ne * sizeof *edges);
  for (size_t k = 0; k < ne; k++) {
    int64_t a = t10[10 * (k / 6) + ed[k % 6][0]], b = t10[10 * (k / 6) + ed[k % 6][1]];
    edges[k] = (Edge){a < b ? a : b, a < b ? b : a, t10[10 * (k / 6) + 4 + k % 6]};
  }
  qsort(edges, ne, sizeof *edges, cmp_edge);
  int64_t *t4 = malloc((size_t)nt * 32 * sizeof *t4);
  for (int64_t e = 0; e < nt; e++) {
    const int64_t *n = t10 + 10 * e; /* corners 0-3, mids 01 12 20 03 13 23 */
    const int64_t c0 = n[0], c1 = n[1], c2 = n[2], c3 = n[3], m01 = n[4], m12 = n[5],
                  m02 = n[6], m03 = n[7], m13 = n[8], m23 = n[9];
    const int64_t kids[8][4] = {{c0, m01, m02, m03}, {m01, c1, m12, m13}, {m02, m12, c2, m23},
                                {m03, m13, m23, c3}, {m01, m02, m03, m13}, {m01, m02, m12, m13},
                                {m02, m03, m13, m23}, {m02, m12, m13, m23}};
    for (int k = 0; k < 8; k++) {
      int64_t *d = t4 + 32 * e + 4 * k;
      memcpy(d, kids[k], 4 * sizeof *d);
      if (tet_volume6(x, d) < 0) { /* inner tets: orient */
        int64_t tmp = d[0];
        d[0] = d[1];
        d[1] = tmp;
      }
    }
  }
  int64_t *tr = malloc((size_t)(nf ? nf : 1) * 12 * sizeof *tr);
  int32_t *reg = malloc((size_t)(nf ? nf : 1) * 4 * sizeof *reg);
  for (int64_t f = 0; f < nf; f++) {
    const int64_t *c = wear_mesh_tris(in) + 3 * f;
    int64_t mab = mid_of(edges, ne, c[0], c[1]), mbc = mid_of(edges, ne, c[1], c[2]),
            mca = mid_of(edges, ne, c[2], c[0]);
    const int64_t kids[4][3] = {{c[0], mab, mca}, {mab, c[1], mbc}, {mca, mbc, c[2]},
                                {mab, mbc, mca}};
    memcpy(tr + 12 * f, kids, sizeof kids);
    for (int k = 0; k < 4; k++)
      reg[4 * f + k] = wear_mesh_tri_regions(in)[f];
  }
  int ok = !wear_mesh_create(ctx, &out);
  for (int r = 0; ok && r < wear_mesh_region_count(in); r++) {
    int32_t id;
    ok = !wear_mesh_add_region(out, wear_mesh_region_name(in, r), &id) && id == r;
  }
  ok = ok && !wear_mesh_set_nodes(out, wear_mesh_node_count(q), x) &&
       !wear_mesh_set_tets(out, nt * 8, 4, t4) && !wear_mesh_set_boundary(out, nf * 4, tr, reg);
  if (!ok)
    wear_mesh_destroy(&out);
  free(edges); free(t4); free(tr); free(reg);
  wear_mesh_destroy(&q);
  return out;
}

/* The plate with ny cells across its width, order 1 or 2 nodes; regions mount and tip. */
static WearMesh *plate(WearCtx *ctx, int ny, int order) {
  double lo[3] = {0, 0, 0}, hi[3] = {0.25, 0.05, 0.02};
  int n[3] = {5 * ny, ny, 2 * ny / 5};
  WearMesh *m = NULL;
  if (wear_mesh_box(ctx, lo, hi, n, order, &m))
    return NULL;
  int32_t zmin, xmax, mount, tip;
  if (wear_mesh_region_id(m, "zmin", &zmin) || wear_mesh_region_id(m, "xmax", &xmax) ||
      wear_mesh_add_region(m, "mount", &mount) || wear_mesh_add_region(m, "tip", &tip)) {
    wear_mesh_destroy(&m);
    return NULL;
  }
  const int64_t nf = wear_mesh_tri_count(m), *tr = wear_mesh_tris(m);
  const double *x = wear_mesh_nodes(m);
  int32_t *reg = malloc((size_t)nf * sizeof *reg);
  memcpy(reg, wear_mesh_tri_regions(m), (size_t)nf * sizeof *reg);
  for (int64_t f = 0; f < nf; f++) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++)
        c[d] += x[3 * tr[3 * f + k] + d] / 3;
    int in_patch = c[1] > 0.010 && c[1] < 0.040 &&
                   ((c[0] > 0.020 && c[0] < 0.040) || (c[0] > 0.060 && c[0] < 0.080));
    if (reg[f] == zmin && in_patch)
      reg[f] = mount;
    else if (reg[f] == xmax)
      reg[f] = tip;
  }
  int64_t *copy = malloc((size_t)nf * 3 * sizeof *copy);
  memcpy(copy, tr, (size_t)nf * 3 * sizeof *copy);
  int rc = wear_mesh_set_boundary(m, nf, copy, reg);
  free(copy);
  free(reg);
  if (rc)
    wear_mesh_destroy(&m);
  return m;
}

/* Mean displacement along the load over the loaded region (exact quadrature for the order) and
 * von Mises at the probe. */
static int chisel_run(WearCtx *ctx, WearMesh *m, int order, const ChiselCfg *cfg, Run *r,
                      double *vm_probe) {
  char disp[256], region[128];
  double t[3];
  if (sscanf(cfg->traction, " %127[^:]: %lf , %lf , %lf", region, &t[0], &t[1], &t[2]) != 4) {
    fprintf(stderr, "elastic_accuracy: --chisel-traction '%s' is not 'region: tx, ty, tz'\n",
            cfg->traction);
    wear_mesh_destroy(&m);
    return 1;
  }
  { /* fixed = "a, b" -> "a: x=0, y=0, z=0; b: x=0, y=0, z=0" */
    char buf[256];
    snprintf(buf, sizeof buf, "%s", cfg->fixed);
    disp[0] = 0;
    for (char *save = NULL, *tok = strtok_r(buf, ", ", &save); tok;
         tok = strtok_r(NULL, ", ", &save)) {
      size_t used = strlen(disp);
      snprintf(disp + used, sizeof disp - used, "%s%s: x=0, y=0, z=0", used ? "; " : "", tok);
    }
  }
  double tn = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  bench_zones = cfg->zones;
  WearScene *s = run_scene(ctx, m, order, 0.3, disp, cfg->traction, r);
  bench_zones = NULL;
  if (!s)
    return 1;
  WearMesh *sm = wear_scene_mesh(s);
  WearField *fu, *fv;
  wear_scene_field(s, "displacement", &fu);
  wear_scene_field(s, "von_mises", &fv);
  const double *u = wear_field_data(fu), *x = wear_mesh_nodes(sm);
  int32_t rid;
  if (wear_mesh_region_id(sm, region, &rid)) {
    fprintf(stderr, "elastic_accuracy: no region '%s'\n", region);
    wear_scene_destroy(&s);
    return 1;
  }
  /* P1: the corner rule (exact for linear u on a flat face); P2: the midside rule (exact for
   * quadratics); midsides from the 10-node tets' edges */
  const int npt = wear_mesh_nodes_per_tet(sm);
  size_t ne = (size_t)wear_mesh_tet_count(sm) * 6;
  Edge *edges = NULL;
  if (npt == 10) {
    static const int ed[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    const int64_t *tt = wear_mesh_tets(sm);
    edges = malloc(ne * sizeof *edges);
    for (size_t k = 0; k < ne; k++) {
      int64_t a = tt[10 * (k / 6) + ed[k % 6][0]], b = tt[10 * (k / 6) + ed[k % 6][1]];
      edges[k] = (Edge){a < b ? a : b, a < b ? b : a, tt[10 * (k / 6) + 4 + k % 6]};
    }
    qsort(edges, ne, sizeof *edges, cmp_edge);
  }
  double area = 0, sum = 0;
  for (int64_t f = 0; f < wear_mesh_tri_count(sm); f++) {
    if (wear_mesh_tri_regions(sm)[f] != rid)
      continue;
    const int64_t *c = wear_mesh_tris(sm) + 3 * f;
    const double *a = x + 3 * c[0], *b = x + 3 * c[1], *cc = x + 3 * c[2];
    double p[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double q[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
    double A = 0.5 * sqrt(pow(p[1] * q[2] - p[2] * q[1], 2) + pow(p[2] * q[0] - p[0] * q[2], 2) +
                          pow(p[0] * q[1] - p[1] * q[0], 2));
    double mean = 0;
    for (int k = 0; k < 3; k++) {
      int64_t v = edges ? mid_of(edges, ne, c[k], c[(k + 1) % 3]) : c[k];
      mean += (u[3 * v] * t[0] + u[3 * v + 1] * t[1] + u[3 * v + 2] * t[2]) / tn / 3;
    }
    area += A;
    sum += A * mean;
  }
  free(edges);
  r->value = sum / area;
  r->maxrss_kB = peak_kB();
  *vm_probe = cfg->have_probe ? wear_field_data(fv)[nearest(sm, cfg->probe)] : NAN;
  wear_scene_destroy(&s);
  return 0;
}

/* Observed order p of q(h) = q* + C h^p from three meshes (h1 > h2 > h3) and the extrapolated
 * q*; returns 0 when no positive order fits (q* is then the finest value). */
static int richardson(const double h[3], const double q[3], double *qstar, double *p) {
  double ratio = (q[0] - q[1]) / (q[1] - q[2]);
  *qstar = q[2];
  *p = NAN;
  if (!(ratio > 0) || !isfinite(ratio))
    return 0;
  /* g(p) = (h1^p - h2^p) / (h2^p - h3^p) grows with p: bisection on [0.05, 10] */
  double lo = 0.05, hi = 10;
  for (int it = 0; it < 200; it++) {
    double mid = 0.5 * (lo + hi);
    double g = (pow(h[0], mid) - pow(h[1], mid)) / (pow(h[1], mid) - pow(h[2], mid));
    if (g < ratio)
      lo = mid;
    else
      hi = mid;
  }
  *p = 0.5 * (lo + hi);
  if (*p <= 0.06 || *p >= 9.9)
    return 0;
  *qstar = q[2] + (q[2] - q[1]) / (pow(h[1] / h[2], *p) - 1);
  return 1;
}

/* A copy of a 4- or 10-node mesh of the given order: its corners as 4-node tets for P1, made
 * 10-node for P2; the regions and boundary kept. */
static WearMesh *order_copy(WearCtx *ctx, WearMesh *src, int order) {
  const int npt = wear_mesh_nodes_per_tet(src);
  int64_t nt = wear_mesh_tet_count(src);
  int64_t *c = malloc((size_t)nt * 4 * sizeof *c);
  WearMesh *m = NULL;
  if (!c || wear_mesh_create(ctx, &m)) {
    free(c);
    return NULL;
  }
  for (int64_t e = 0; e < nt; e++)
    for (int k = 0; k < 4; k++)
      c[4 * e + k] = wear_mesh_tets(src)[npt * e + k];
  int32_t id;
  for (int r = 0; r < wear_mesh_region_count(src); r++)
    wear_mesh_add_region(m, wear_mesh_region_name(src, r), &id);
  wear_mesh_set_nodes(m, wear_mesh_node_count(src), wear_mesh_nodes(src));
  wear_mesh_set_tets(m, nt, 4, c);
  wear_mesh_set_boundary(m, wear_mesh_tri_count(src), wear_mesh_tris(src),
                         wear_mesh_tri_regions(src));
  free(c);
  if (order == 2)
    wear_mesh_make_quadratic(m);
  return m;
}

static void chisel(WearCtx *ctx, const ChiselCfg *cfg, int quick) {
  /* plate: cells across the width; file: refinement levels */
  const int ny1[] = {5, 10, 15, 20, 30}, ny2[] = {5, 10, 15};
  const int n1 = quick ? 3 : 5, n2 = quick ? 2 : 3;
  WearMesh *base = NULL;
  if (cfg->text && !(base = read_text(ctx, cfg->text))) {
    fprintf(stderr, "elastic_accuracy: cannot read the chisel mesh '%s'\n", cfg->text);
    return;
  }
  Run runs[2][8];
  double vm[2][8], hs[2][8];
  int nrun[2] = {0, 0};
  for (int order = 1; order <= 2; order++) {
    const int nlev = cfg->text ? cfg->levels[order - 1] : (order == 1 ? n1 : n2);
    WearMesh *level = NULL; /* file: the current refinement (4-node) */
    for (int i = 0; i < nlev; i++) {
      WearMesh *m = NULL, *src = NULL;
      double h;
      if (cfg->text) {
        WearMesh *next = i == 0 ? NULL : refine(ctx, level ? level : base);
        if (i > 0) {
          wear_mesh_destroy(&level);
          level = next;
          if (!level)
            break;
        }
        src = level ? level : base;
        h = pow(0.5, i);
        m = order_copy(ctx, src, order);
      } else {
        m = plate(ctx, order == 1 ? ny1[i] : ny2[i], order);
        h = 0.05 / (order == 1 ? ny1[i] : ny2[i]);
      }
      if (!m)
        break;
      long est = 3L * (long)wear_mesh_node_count(m);
      if (est > cfg->max_dofs) {
        fprintf(stderr, "elastic_accuracy: chisel P%d level %d skipped: about %ld unknowns, "
                "above ELASTIC_MAX_DOFS = %ld\n", order, i, est, cfg->max_dofs);
        wear_mesh_destroy(&m);
        break;
      }
      /* timings: medians of bench_reps runs (one when the first step takes over 5 s); each run
       * takes a copy of the mesh */
      Run *r = &runs[order - 1][nrun[order - 1]], tries[8];
      int ntry = 0, failed = 0;
      for (;;) {
        WearMesh *copy = ntry == 0 ? m
                         : src      ? order_copy(ctx, src, order)
                                    : plate(ctx, order == 1 ? ny1[i] : ny2[i], order);
        if (!copy ||
            chisel_run(ctx, copy, order, cfg, &tries[ntry], &vm[order - 1][nrun[order - 1]])) {
          failed = 1;
          break;
        }
        if (++ntry >= bench_reps || tries[ntry - 1].first_s > 5)
          break;
      }
      if (failed)
        break;
      median_runs(tries, ntry, r);
      r->k = cfg->text ? i : (order == 1 ? ny1[i] : ny2[i]);
      hs[order - 1][nrun[order - 1]] = h;
      nrun[order - 1]++;
    }
    wear_mesh_destroy(&level);
  }
  wear_mesh_destroy(&base);
  /* references from the P2 runs */
  double ref1 = NAN, ref2 = NAN, p1 = NAN, p2 = NAN;
  const int n = nrun[1];
  if (n >= 3) {
    double q[3], v[3], hh[3] = {hs[1][n - 3], hs[1][n - 2], hs[1][n - 1]};
    for (int k = 0; k < 3; k++) {
      q[k] = runs[1][n - 3 + k].value;
      v[k] = vm[1][n - 3 + k];
    }
    richardson(hh, q, &ref1, &p1);
    richardson(hh, v, &ref2, &p2);
  } else if (n > 0) {
    ref1 = runs[1][n - 1].value;
    ref2 = vm[1][n - 1];
  }
  if (n < 3 && nrun[0] >= 3) { /* an independent estimate: the three finest P1 levels */
    const int m1 = nrun[0];
    double q[3], v[3], hh[3] = {hs[0][m1 - 3], hs[0][m1 - 2], hs[0][m1 - 1]}, e1, e2, o1, o2;
    for (int k = 0; k < 3; k++) {
      q[k] = runs[0][m1 - 3 + k].value;
      v[k] = vm[0][m1 - 3 + k];
    }
    richardson(hh, q, &e1, &o1);
    richardson(hh, v, &e2, &o2);
    fprintf(stderr, "chisel P1 extrapolation (three finest P1): tip displacement %.9e m "
            "(observed order %.2f), von Mises at the probe %.9e Pa (observed order %.2f)\n",
            e1, o1, e2, o2);
  }
  fprintf(stderr, "chisel reference (%s): mean tip displacement along the load %.9e m "
          "(observed P2 order %.2f), von Mises at the probe %.9e Pa (observed order %.2f); "
          "finest P2: %.9e m, %.9e Pa\n", cfg->text ? cfg->text : "plate 250x50x20 mm", ref1,
          p1, ref2, p2, n ? runs[1][n - 1].value : NAN, n ? vm[1][n - 1] : NAN);
  for (int o = 0; o < 2; o++)
    for (int i = 0; i < nrun[o]; i++) {
      Run *r = &runs[o][i];
      r->err1 = r->value / ref1 - 1;
      r->err2 = vm[o][i] / ref2 - 1;
      row(cfg->text ? "chisel_file" : "chisel", o + 1, r->k, r);
    }
}

/* Cost of mapping a surface force field (surface_load.c) against a node field of the same
 * total, on the plate with its whole boundary as the surface: the re-solve (second step, factor
 * reused) with each, medians of three; the difference is the mapping.  To stderr (the log). */
static double resolve_time(WearCtx *ctx, int ny, int surface, int64_t *ntri) {
  WearMesh *m = plate(ctx, ny, 1);
  WearScene *s = NULL;
  WearEffect *e;
  WearField *f;
  if (!m || wear_scene_create(ctx, &s))
    return NAN;
  wear_scene_set_mesh(s, &m);
  if (surface) {
    WearSurface *sf;
    wear_scene_surface_from_mesh(s, "tool", NULL, &sf);
    wear_scene_add_field(s, "load", "N", WEAR_LOC_SURFACE, 3, "tool", &f);
    *ntri = wear_surface_tri_count(sf);
  } else {
    wear_scene_add_field(s, "load", "N", WEAR_LOC_NODE, 3, NULL, &f);
  }
  double *F = wear_field_data(f);
  for (int64_t i = 0; i < wear_field_count(f); i++)
    F[3 * i + 2] = -1.0;
  wear_scene_add_effect(s, "elastic", "elastic", &e);
  wear_effect_set_int(e, "order", 1);
  wear_effect_set_string(e, "fixed", "mount");
  wear_effect_set_string(e, "force_field", "load");
  double t[3];
  if (wear_scene_setup(s) || wear_scene_step(s)) {
    fprintf(stderr, "elastic_accuracy: %s\n", wear_ctx_last_error(ctx));
    wear_scene_destroy(&s);
    return NAN;
  }
  for (int r = 0; r < 3; r++) {
    F[2] *= 1.5; /* a new load: the factor is reused */
    double t0 = now();
    wear_scene_step(s);
    t[r] = now() - t0;
  }
  wear_scene_destroy(&s);
  return median3(t, 3);
}

static void surface_map(WearCtx *ctx, int quick) {
  const int ny[] = {5, 10, 20, 30};
  for (int i = 0; i < (quick ? 2 : 4); i++) {
    int64_t ntri = 0;
    double ts = resolve_time(ctx, ny[i], 1, &ntri), tn = resolve_time(ctx, ny[i], 0, &ntri);
    fprintf(stderr, "surface map: plate ny = %d, %lld surface triangles on as many boundary "
            "faces: re-solve with the surface field %.4f s, with a node field %.4f s, mapping "
            "%.4f s (%.2f us per triangle)\n", ny[i], (long long)ntri, ts, tn, ts - tn,
            1e6 * (ts - tn) / (double)ntri);
  }
}

int main(int argc, char **argv) {
  int quick = 0, only_chisel = 0, le10_once = 0, probe_given = 0;
  ChiselCfg cc = {NULL, "mount", "tip: -2e6, 0, -5e6", {0.160, 0.020, 0.020}, 1, 400000, NULL,
                  {3, 2}};
  const char *reps = getenv("ELASTIC_REPS");
  if (reps && atoi(reps) >= 1 && atoi(reps) <= 8)
    bench_reps = atoi(reps);
  const char *md = getenv("ELASTIC_MAX_DOFS");
  if (md)
    cc.max_dofs = atol(md);
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--quick")) {
      quick = 1;
    } else if (!strcmp(a, "--only-chisel")) {
      only_chisel = 1;
    } else if (v && !strcmp(a, "--le10-once")) { /* one LE10 P2 run (the peer's timing) */
      le10_once = atoi(v);
      i++;
    } else if (v && !strcmp(a, "--chisel-text")) {
      cc.text = v;
      i++;
    } else if (v && !strcmp(a, "--chisel-fixed")) {
      cc.fixed = v;
      i++;
    } else if (v && !strcmp(a, "--chisel-traction")) {
      cc.traction = v;
      i++;
    } else if (v && !strcmp(a, "--chisel-zones")) {
      cc.zones = v;
      i++;
    } else if (v && !strcmp(a, "--chisel-levels")) { /* "P1,P2" refinement levels of a file */
      if (sscanf(v, "%d , %d", &cc.levels[0], &cc.levels[1]) != 2 || cc.levels[0] < 0 ||
          cc.levels[0] > 6 || cc.levels[1] < 0 || cc.levels[1] > 6) {
        fprintf(stderr, "elastic_accuracy: --chisel-levels '%s' is not 'P1,P2' with 0..6 "
                "refinement levels each\n", v);
        return 2;
      }
      i++;
    } else if (v && !strcmp(a, "--chisel-probe")) {
      probe_given = 1;
      cc.have_probe = sscanf(v, "%lf , %lf , %lf", &cc.probe[0], &cc.probe[1], &cc.probe[2]) == 3;
      i++;
    } else {
      fprintf(stderr, "usage: %s [--quick] [--only-chisel] [--le10-once K] [--chisel-text FILE] "
              "[--chisel-fixed REGIONS] [--chisel-traction 'region: tx, ty, tz'] "
              "[--chisel-probe x,y,z] [--chisel-zones ZONES] [--chisel-levels P1,P2]\n", argv[0]);
      return 2;
    }
  }
  if (cc.text && !probe_given) /* the plate's probe point means nothing on another part */
    cc.have_probe = 0;
  WearCtx *ctx;
  if (wear_ctx_create(&ctx))
    return 1;
  printf("case,order,k,nodes,dofs,nnz_L,first_step_s,analyse_s,factor_s,solve_s,resolve_s,"
         "value,err1,err2,maxrss_kB\n");
  if (le10_once > 0) {
    Run r1;
    if (!le10(ctx, 2, le10_once, &r1))
      row("le10", 2, le10_once, &r1);
    wear_ctx_destroy(&ctx);
    return 0;
  }
  if (only_chisel) {
    chisel(ctx, &cc, quick);
    if (!cc.text)
      surface_map(ctx, quick);
    wear_ctx_destroy(&ctx);
    return 0;
  }
  /* mesh parameter k: LE10 2k x 3k x 2k cells, Lamé k x 2k x 1; P1 goes further for the same
   * cost. */
  const int kp2[] = {1, 2, 3, 4, 6}, kp1[] = {1, 2, 3, 4, 6, 8, 11};
  const int np2 = quick ? 3 : 5, np1 = quick ? 4 : 7;
  Run r;
  int rc;
  for (int i = 0; i < np1; i++) {
    MEASURE(rc, le10(ctx, 1, kp1[i], &r));
    if (!rc)
      row("le10", 1, kp1[i], &r);
  }
  for (int i = 0; i < np2; i++) {
    MEASURE(rc, le10(ctx, 2, kp2[i], &r));
    if (!rc)
      row("le10", 2, kp2[i], &r);
  }
  /* the same LE10 meshes ordered by AMD instead of METIS */
  bench_ordering = "amd";
  for (int i = 0; i < np2 - 1; i++) {
    MEASURE(rc, le10(ctx, 2, kp2[i], &r));
    if (!rc)
      row("le10_amd", 2, kp2[i], &r);
  }
  bench_ordering = "metis";
  /* graded towards the inner ellipse (s^1.5) */
  le10_grade = 1.5;
  const int kg2[] = {1, 2, 3, 4, 6}, kg1[] = {2, 3, 4, 6, 8, 11};
  for (int i = 0; i < (quick ? 3 : 6); i++) {
    MEASURE(rc, le10(ctx, 1, kg1[i], &r));
    if (!rc)
      row("le10_graded", 1, kg1[i], &r);
  }
  for (int i = 0; i < (quick ? 3 : 5); i++) {
    MEASURE(rc, le10(ctx, 2, kg2[i], &r));
    if (!rc)
      row("le10_graded", 2, kg2[i], &r);
  }
  le10_grade = 1;
  const int k1[] = {1, 2, 4, 8, 16};
  for (int order = 1; order <= 2; order++)
    for (int i = 0; i < (quick ? 3 : 5); i++) {
      MEASURE(rc, le1(ctx, order, k1[i], &r));
      if (!rc)
        row("le1", order, k1[i], &r);
    }
  const int kl[] = {2, 4, 8, 16, 32};
  for (int nuk = 0; nuk < 2; nuk++) {
    double nu = nuk ? 0.4999 : 0.3;
    const char *name = nuk ? "lame_nu0.4999" : "lame_nu0.3";
    for (int order = 1; order <= 2; order++)
      for (int i = 0; i < (quick ? 3 : 5); i++) {
        MEASURE(rc, lame(ctx, order, kl[i], nu, &r));
        if (!rc)
          row(name, order, kl[i], &r);
      }
  }
  chisel(ctx, &cc, quick);
  surface_map(ctx, quick);
  wear_ctx_destroy(&ctx);
  return 0;
}
