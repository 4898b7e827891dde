/* Accuracy against closed forms, through the scene API:
 *  - cantilever (Timoshenko beam, shear included), clamped at x = 0, shear traction on x = L:
 *    quadratic tets within 2 %, linear tets reported stiff (below 90 % of the deflection);
 *  - Lamé thick cylinder under internal pressure (plane strain, a quarter with symmetry), with
 *    the 10-node geometry on the true arcs: quadratic tets within 1 % in radial displacement at
 *    nu = 0.3 and at nu = 0.4999 (hoop stress at the bore within 1 % and 2.5 %), where linear
 *    tets lock (a warning, and far below the answer);
 *  - NAFEMS LE10 and LE1 with quadratic tets (sigma_yy at D). */
#include "elastic_test.h"

static const double E = 210e9;

/* Tip deflection of the cantilever (mean uz on x = L) with the effect's order. */
static double cantilever(WearCtx *ctx, int order, const int n[3], double *expected) {
  const double Lb = 1.0, h = 0.1, b = 0.1, nu = 0.3, tau = -1e6; /* Pa, shear on the end */
  double lo[3] = {0, 0, 0}, hi[3] = {Lb, b, h};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  char trac[64];
  snprintf(trac, sizeof trac, "xmax: 0, 0, %g", tau);
  wear_effect_set_real(e, "E", E);
  wear_effect_set_real(e, "nu", nu);
  wear_effect_set_int(e, "order", order);
  wear_effect_set_string(e, "fixed", "xmin");
  wear_effect_set_string(e, "traction", trac);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  WearMesh *sm = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(sm), *u = test_field(s, "displacement");
  double sum = 0;
  int cnt = 0;
  for (int64_t v = 0; v < wear_mesh_node_count(sm); v++)
    if (fabs(x[3 * v] - Lb) < 1e-12) {
      sum += u[3 * v + 2];
      cnt++;
    }
  const double P = tau * b * h, I = b * h * h * h / 12, G = E / (2 * (1 + nu));
  const double kappa = 10 * (1 + nu) / (12 + 11 * nu);
  *expected = P * Lb * Lb * Lb / (3 * E * I) + P * Lb / (kappa * G * b * h);
  wear_scene_destroy(&s);
  return sum / cnt;
}

/* Quarter of a thick cylinder a <= r <= b, plane strain, pressure p inside. */
static WearMesh *quarter_ring(WearCtx *ctx, double a, double b, double t, int nr, int nth,
                              int order) {
  double lo[3] = {a, 0, 0}, hi[3] = {b, M_PI / 2, t};
  int n[3] = {nr, nth, 1};
  WearMesh *m = NULL;
  if (wear_mesh_box(ctx, lo, hi, n, order, &m))
    return NULL;
  double *x = wear_mesh_nodes(m);
  for (int64_t v = 0; v < wear_mesh_node_count(m); v++) {
    double r = x[3 * v], th = x[3 * v + 1];
    x[3 * v] = r * cos(th);
    x[3 * v + 1] = r * sin(th);
  }
  /* node coordinates were edited in place: replace them so the generation moves */
  double *copy = malloc((size_t)wear_mesh_node_count(m) * 3 * sizeof *copy);
  memcpy(copy, x, (size_t)wear_mesh_node_count(m) * 3 * sizeof *copy);
  wear_mesh_set_nodes(m, wear_mesh_node_count(m), copy);
  free(copy);
  return m;
}

typedef struct LameResult {
  double ur_in, ur_out, hoop_in, radial_in; /* relative errors */
} LameResult;

static LameResult lame(WearCtx *ctx, double nu, int order, int nr, int nth) {
  const double a = 0.1, b = 0.2, t = 0.02, p = 100e6;
  WearMesh *m = quarter_ring(ctx, a, b, t, nr, nth, order);
  CHECK(m != NULL);
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  char trac[64];
  snprintf(trac, sizeof trac, "xmin: p=%g", p);
  wear_effect_set_real(e, "E", E);
  wear_effect_set_real(e, "nu", nu);
  wear_effect_set_int(e, "order", order);
  wear_effect_set_string(e, "displacement", "ymin: y=0; ymax: x=0; zmin: z=0; zmax: z=0");
  wear_effect_set_string(e, "traction", trac);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  WearMesh *sm = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(sm), *u = test_field(s, "displacement");
  const double *sig = test_field(s, "stress");
  const double A = p * a * a / (b * b - a * a), Bc = A * b * b;
  double ur_in = 0, ur_out = 0, hoop = 0, rad = 0;
  int nin = 0, nout = 0;
  for (int64_t v = 0; v < wear_mesh_node_count(sm); v++) {
    double X = x[3 * v], Y = x[3 * v + 1], r = hypot(X, Y), c = X / r, sn = Y / r;
    double ur = u[3 * v] * c + u[3 * v + 1] * sn;
    const double *S = sig + 6 * v;
    double srr = S[0] * c * c + S[1] * sn * sn + 2 * S[3] * c * sn;
    double stt = S[0] * sn * sn + S[1] * c * c - 2 * S[3] * c * sn;
    if (fabs(r - a) < 1e-9) {
      ur_in += ur;
      hoop += stt;
      rad += srr;
      nin++;
    } else if (fabs(r - b) < 1e-9) {
      ur_out += ur;
      nout++;
    }
  }
  double k = (1 + nu) / E * A;
  double ur_a = k * ((1 - 2 * nu) * a + b * b / a), ur_b = k * ((1 - 2 * nu) * b + b * b / b);
  LameResult res = {ur_in / nin / ur_a - 1, ur_out / nout / ur_b - 1,
                    hoop / nin / (A + Bc / (a * a)) - 1, rad / nin / (A - Bc / (a * a)) - 1};
  wear_scene_destroy(&s);
  return res;
}

/* NAFEMS LE10 (le1 = 0): thick elliptic plate between the ellipses (2, 1) and (3.25, 2.75) m, 0.6 m
 * thick, 1 MPa on the top; the outer face held in x and y, its mid-plane line in z (the node
 * filter 'xmax[z=0]'); sigma_yy at D = (2, 0, 0.3) m is -5.38 MPa.  NAFEMS LE1 (le1 = 1): the
 * same plan 0.1 m thick as a membrane, 10 MPa outward on the outer edge; sigma_yy at D = (2, 0)
 * is 92.7 MPa. */
static double le10(WearCtx *ctx, int k, int le1, double grade) {
  double lo[3] = {0, 0, le1 ? -0.05 : -0.3}, hi[3] = {1, M_PI / 2, le1 ? 0.05 : 0.3};
  int n[3] = {2 * k, 3 * k, le1 ? 2 : 2 * k};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 2, &m));
  int64_t nn = wear_mesh_node_count(m);
  double *x = malloc((size_t)nn * 3 * sizeof *x);
  const double *p = wear_mesh_nodes(m);
  for (int64_t v = 0; v < nn; v++) {
    /* grade > 1: radial cells shrink towards the inner ellipse, where D lies */
    double sp = pow(p[3 * v], grade), c = cos(p[3 * v + 1]), sn = sin(p[3 * v + 1]);
    x[3 * v] = (1 - sp) * 2.0 * c + sp * 3.25 * c;
    x[3 * v + 1] = (1 - sp) * 1.0 * sn + sp * 2.75 * sn;
    x[3 * v + 2] = p[3 * v + 2];
  }
  CHECK_OK(ctx, wear_mesh_set_nodes(m, nn, x));
  free(x);
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  if (le1) { /* membrane: 10 MPa outward on the outer edge, z held on two mid-plane lines */
    wear_effect_set_string(e, "displacement",
                           "ymin: y=0; ymax: x=0; ymin[z=0]: z=0; ymax[z=0]: z=0");
    wear_effect_set_string(e, "traction", "xmax: p=-10e6");
  } else {
    wear_effect_set_string(e, "displacement",
                           "xmax: x=0, y=0; xmax[z=0]: z=0; ymin: y=0; ymax: x=0");
    wear_effect_set_string(e, "traction", "zmax: p=1e6");
  }
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  const double D[3] = {2.0, 0, le1 ? 0 : 0.3};
  double syy = test_field(s, "stress")[6 * test_nearest(wear_scene_mesh(s), D) + 1];
  wear_scene_destroy(&s);
  return syy;
}

int main(void) {
  WearCtx *ctx = test_ctx();
  CHECK(ctx != NULL);
  int n[3] = {20, 2, 2};
  double exp2, exp1;
  double d2 = cantilever(ctx, 2, n, &exp2);
  double d1 = cantilever(ctx, 1, n, &exp1);
  printf("cantilever 20x2x2 cells: Timoshenko %.6e m, P2 %.6e m (%.2f %%), P1 %.6e m "
         "(%.2f %%)\n", exp2, d2, 100 * d2 / exp2, d1, 100 * d1 / exp1);
  /* 2 %: the tolerance of the issue; a 3D clamp differs from the beam's by well under 1 %. */
  CHECK(fabs(d2 / exp2 - 1) < 0.02);
  CHECK(d1 / exp1 < 0.9); /* linear tets are stiff in bending: reported, not hidden */

  for (int k = 0; k < 2; k++) {
    double nu = k ? 0.4999 : 0.3;
    test_log_clear();
    LameResult q = lame(ctx, nu, 2, 8, 16);
    printf("Lame nu = %g P2 8x16: u_r(a) %+.3f %%, u_r(b) %+.3f %%, hoop(a) %+.3f %%, "
           "radial(a) %+.3f %%\n", nu, 100 * q.ur_in, 100 * q.ur_out, 100 * q.hoop_in,
           100 * q.radial_in);
    CHECK(fabs(q.ur_in) < 0.01 && fabs(q.ur_out) < 0.01);
    /* Stress at the bore, recovered by a linear patch fit: 0.64 % at nu = 0.3, 1.7 % at
     * nu = 0.4999 (the pressure of nearly incompressible P2 is noisier; it converges, 0.9 % on
     * 16 x 32 cells). */
    CHECK(fabs(q.hoop_in) < (k ? 0.025 : 0.01));
    test_log_clear();
    LameResult l = lame(ctx, nu, 1, 8, 16);
    printf("Lame nu = %g P1 8x16: u_r(a) %+.3f %%, u_r(b) %+.3f %%, hoop(a) %+.3f %%; "
           "warnings %d\n", nu, 100 * l.ur_in, 100 * l.ur_out, 100 * l.hoop_in,
           test_log_warnings);
    if (k) { /* locking: reported by a warning and visibly wrong */
      CHECK(strstr(test_log, "lock") != NULL);
      CHECK(l.ur_in < -0.2);
    }
  }
  double s1 = le10(ctx, 8, 1, 1);
  printf("NAFEMS LE1 P2 16x24x2 cells: sigma_yy(D) = %.4g MPa (%.2f %% from 92.7)\n", s1 / 1e6,
         100 * (s1 / 92.7e6 - 1));
  /* 2 %: the tolerance (-1.0 % here; -3.9 % on 8x12x2 cells) */
  CHECK(fabs(s1 / 92.7e6 - 1) < 0.02);
  double syy = le10(ctx, 4, 0, 1);
  printf("NAFEMS LE10 P2 8x12x8 cells: sigma_yy(D) = %.4g MPa (%.2f %% from -5.38)\n",
         syy / 1e6, 100 * (syy / -5.38e6 - 1));
  /* uniform cells approach from below, slowly: 3 % on this mesh (20k dofs, about 2 s), 1.3 % on
   * 12x18x12 in the bench; CalculiX C3D10 on the same meshes gives -3.5 % and -2.3 %. */
  CHECK(fabs(syy / -5.38e6 - 1) < 0.03);
  /* Radially graded (s^1.5: the first of n radial cells (1/n)^1.5 wide instead of 1/n, the last
   * up to 1.5 times wider): within the 2 % from the coarsest mesh on, the
   * sequence 4x6x4, 6x9x6, 8x12x8, 10x15x10, 12x18x12 gives +0.33, +0.83, +1.08, +1.10,
   * +1.04 % (bench/elastic_accuracy.sh, rows le10_graded): it settles about 1 % above the
   * NAFEMS value, which is given to three digits.  Both coarse meshes are checked, so a lucky
   * single mesh cannot pass. */
  for (int k = 2; k <= 3; k++) {
    double g = le10(ctx, k, 0, 1.5);
    printf("NAFEMS LE10 P2 graded %dx%dx%d cells: sigma_yy(D) = %.4g MPa (%.2f %% from -5.38)\n",
           2 * k, 3 * k, 2 * k, g / 1e6, 100 * (g / -5.38e6 - 1));
    CHECK(fabs(g / -5.38e6 - 1) < 0.02);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
