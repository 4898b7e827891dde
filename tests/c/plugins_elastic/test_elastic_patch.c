/* Patch tests (MacNeal & Harder 1985 style) through the scene API: on a box whose interior
 * nodes are moved off the grid, a linear displacement field prescribed on the whole boundary
 * must be reproduced at every node to round-off, and the recovered stress must be the constant
 * stress of that field; P1 and P2, native and internally upgraded 10-node meshes.  A second
 * test drives a constant normal-stress state by tractions (P1 and P2 faces) against symmetry
 * constraints. */
#include "elastic_test.h"

static const double L[3] = {0.2, 0.1, 0.1};
static const double A[3] = {1e-5, -2e-5, 3e-5};
static const double B[3][3] = {{1e-3, 2e-4, -3e-4}, {-1e-4, -5e-4, 4e-4}, {2.5e-4, 1e-4, 7e-4}};
static const double E = 210e9, NU = 0.3;

/* A 3x3x3 box whose interior nodes are shifted by up to 0.2 of a cell, deterministically. */
static WearMesh *distorted_box(WearCtx *ctx, int order) {
  double lo[3] = {0, 0, 0};
  int n[3] = {3, 3, 3};
  WearMesh *m = NULL;
  if (wear_mesh_box(ctx, lo, L, n, 1, &m))
    return NULL;
  double *x = wear_mesh_nodes(m);
  for (int64_t v = 0; v < wear_mesh_node_count(m); v++) {
    int interior = 1;
    for (int c = 0; c < 3; c++)
      interior &= x[3 * v + c] > 1e-12 && x[3 * v + c] < L[c] - 1e-12;
    if (!interior)
      continue;
    for (int c = 0; c < 3; c++)
      x[3 * v + c] += 0.2 * (L[c] / 3) * sin(1.7 * (double)v + 2.1 * c);
  }
  if (order == 2)
    wear_mesh_make_quadratic(m);
  return m;
}

static void exact_stress(double s[6]) {
  double lam = E * NU / ((1 + NU) * (1 - 2 * NU)), mu = E / (2 * (1 + NU));
  double tr = B[0][0] + B[1][1] + B[2][2];
  s[0] = lam * tr + 2 * mu * B[0][0];
  s[1] = lam * tr + 2 * mu * B[1][1];
  s[2] = lam * tr + 2 * mu * B[2][2];
  s[3] = mu * (B[0][1] + B[1][0]);
  s[4] = mu * (B[1][2] + B[2][1]);
  s[5] = mu * (B[2][0] + B[0][2]);
}

static void dirichlet_patch(WearCtx *ctx, int mesh_order, int order) {
  WearMesh *m = distorted_box(ctx, mesh_order);
  CHECK(m != NULL);
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  WearMesh *sm = wear_scene_mesh(s);
  WearField *f;
  CHECK_OK(ctx, wear_scene_add_field(s, "u_exact", "m", WEAR_LOC_NODE, 3, NULL, &f));
  double *ue = wear_field_data(f);
  const double *x = wear_mesh_nodes(sm);
  int64_t nn = wear_mesh_node_count(sm);
  for (int64_t v = 0; v < nn; v++)
    for (int a = 0; a < 3; a++)
      ue[3 * v + a] = A[a] + B[a][0] * x[3 * v] + B[a][1] * x[3 * v + 1] + B[a][2] * x[3 * v + 2];
  wear_effect_set_int(e, "order", order);
  wear_effect_set_real(e, "E", E);
  wear_effect_set_real(e, "nu", NU);
  wear_effect_set_string(e, "displacement_field", "u_exact");
  wear_effect_set_string(e, "displacement",
                         "xmin: x=field, y=field, z=field; xmax: x=field, y=field, z=field; "
                         "ymin: x=field, y=field, z=field; ymax: x=field, y=field, z=field; "
                         "zmin: x=field, y=field, z=field; zmax: x=field, y=field, z=field");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  const double *u = test_field(s, "displacement"), *sig = test_field(s, "stress");
  double sx[6];
  exact_stress(sx);
  double umax = 0, uerr = 0, serr = 0, smax = 0;
  for (int64_t v = 0; v < nn; v++) {
    for (int a = 0; a < 3; a++) {
      umax = fmax(umax, fabs(ue[3 * v + a]));
      uerr = fmax(uerr, fabs(u[3 * v + a] - ue[3 * v + a]));
    }
    for (int c = 0; c < 6; c++) {
      smax = fmax(smax, fabs(sx[c]));
      serr = fmax(serr, fabs(sig[6 * v + c] - sx[c]));
    }
  }
  printf("patch (Dirichlet) mesh P%d order %d: max |u - u_exact| / max|u| = %.2e, "
         "max |sigma - sigma_exact| / max|sigma| = %.2e\n",
         mesh_order, order, uerr / umax, serr / smax);
  /* Round-off: condition number ~1e4 times 1e-16, so 1e-10 leaves two digits of margin. */
  CHECK(uerr / umax < 1e-10);
  CHECK(serr / smax < 1e-9);
  wear_scene_destroy(&s);
}

/* Constant stress sxx, syy, szz by tractions on the max faces; symmetry on the min faces. */
static void traction_patch(WearCtx *ctx, int mesh_order, int order) {
  WearMesh *m = distorted_box(ctx, mesh_order);
  WearEffect *e;
  WearScene *s = test_scene(ctx, &m, &e);
  const double sxx = 50e6, syy = -20e6, szz = 10e6;
  char trac[256];
  snprintf(trac, sizeof trac, "xmax: %.17g, 0, 0; ymax: 0, %.17g, 0; zmax: p=%.17g", sxx, syy,
           -szz);
  wear_effect_set_int(e, "order", order);
  wear_effect_set_string(e, "displacement", "xmin: x=0; ymin: y=0; zmin: z=0");
  wear_effect_set_string(e, "traction", trac);
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  WearMesh *sm = wear_scene_mesh(s);
  const double *x = wear_mesh_nodes(sm), *u = test_field(s, "displacement");
  const double *sig = test_field(s, "stress");
  double ex = (sxx - NU * (syy + szz)) / E, ey = (syy - NU * (sxx + szz)) / E,
         ez = (szz - NU * (sxx + syy)) / E;
  double uerr = 0, umax = 0, serr = 0;
  for (int64_t v = 0; v < wear_mesh_node_count(sm); v++) {
    double uex[3] = {ex * x[3 * v], ey * x[3 * v + 1], ez * x[3 * v + 2]};
    double sex[6] = {sxx, syy, szz, 0, 0, 0};
    for (int a = 0; a < 3; a++) {
      uerr = fmax(uerr, fabs(u[3 * v + a] - uex[a]));
      umax = fmax(umax, fabs(uex[a]));
    }
    for (int c = 0; c < 6; c++)
      serr = fmax(serr, fabs(sig[6 * v + c] - sex[c]));
  }
  printf("patch (traction) mesh P%d order %d: displacement error %.2e, stress error %.2e "
         "(relative)\n", mesh_order, order, uerr / umax, serr / sxx);
  CHECK(uerr / umax < 1e-10);
  CHECK(serr / sxx < 1e-9);
  wear_scene_destroy(&s);
}

int main(void) {
  WearCtx *ctx = test_ctx();
  CHECK(ctx != NULL);
  dirichlet_patch(ctx, 1, 1);
  dirichlet_patch(ctx, 1, 2);
  dirichlet_patch(ctx, 2, 2);
  dirichlet_patch(ctx, 2, 1);
  traction_patch(ctx, 1, 1);
  traction_patch(ctx, 1, 2);
  traction_patch(ctx, 2, 2);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
