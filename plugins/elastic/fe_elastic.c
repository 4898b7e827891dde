/* Finite-element kernels of isotropic linear elasticity on 4-node (P1) and 10-node (P2)
 * tetrahedra, isoparametric.  Node order: corners 0-3, then the midsides of edges 01 12 20 03
 * 13 23 (VTK/Gmsh).  Reference coordinates xi = (L1, L2, L3), L0 = 1 - L1 - L2 - L3. */
#include <math.h>
#include <string.h>

#include "elastic.h"

static const int tet_edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

/* 4-point rule, degree 2 (Keast): exact for the P2 stiffness of a straight-sided element. */
#define QA 0.5854101966249685
#define QB 0.1381966011250105
static const double q4[4][3] = {{QB, QB, QB}, {QA, QB, QB}, {QB, QA, QB}, {QB, QB, QA}};

void el_lame(double E, double nu, double *lambda, double *mu) {
  *lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  *mu = E / (2 * (1 + nu));
}

/* Shape functions and their reference derivatives at xi. */
static void shape(int npe, const double xi[3], double *N, double (*dN)[3]) {
  const double L[4] = {1 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]};
  static const double dL[4][3] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (npe == 4) {
    for (int i = 0; i < 4; i++) {
      N[i] = L[i];
      memcpy(dN[i], dL[i], sizeof dN[i]);
    }
    return;
  }
  for (int i = 0; i < 4; i++) {
    N[i] = L[i] * (2 * L[i] - 1);
    for (int d = 0; d < 3; d++)
      dN[i][d] = (4 * L[i] - 1) * dL[i][d];
  }
  for (int k = 0; k < 6; k++) {
    int a = tet_edges[k][0], b = tet_edges[k][1];
    N[4 + k] = 4 * L[a] * L[b];
    for (int d = 0; d < 3; d++)
      dN[4 + k][d] = 4 * (L[b] * dL[a][d] + L[a] * dL[b][d]);
  }
}

/* Physical gradients g (npe x 3) at xi; returns det J (<= 0: inverted or degenerate). */
static double gradients(int npe, const double *x, const double xi[3], double *N,
                        double (*g)[3]) {
  double dN[10][3], J[3][3] = {{0}};
  shape(npe, xi, N, dN);
  for (int n = 0; n < npe; n++)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        J[a][b] += x[3 * n + a] * dN[n][b];
  double c[3][3];
  c[0][0] = J[1][1] * J[2][2] - J[1][2] * J[2][1];
  c[0][1] = J[1][2] * J[2][0] - J[1][0] * J[2][2];
  c[0][2] = J[1][0] * J[2][1] - J[1][1] * J[2][0];
  c[1][0] = J[0][2] * J[2][1] - J[0][1] * J[2][2];
  c[1][1] = J[0][0] * J[2][2] - J[0][2] * J[2][0];
  c[1][2] = J[0][1] * J[2][0] - J[0][0] * J[2][1];
  c[2][0] = J[0][1] * J[1][2] - J[0][2] * J[1][1];
  c[2][1] = J[0][2] * J[1][0] - J[0][0] * J[1][2];
  c[2][2] = J[0][0] * J[1][1] - J[0][1] * J[1][0];
  double det = J[0][0] * c[0][0] + J[0][1] * c[0][1] + J[0][2] * c[0][2];
  if (!(det > 0))
    return det;
  /* inv(J)[b][a] = c[a][b] / det; dN/dx_a = sum_b dN/dxi_b inv(J)[b][a]. */
  for (int n = 0; n < npe; n++)
    for (int a = 0; a < 3; a++)
      g[n][a] = (dN[n][0] * c[a][0] + dN[n][1] * c[a][1] + dN[n][2] * c[a][2]) / det;
  return det;
}

static int rule(int npe, const double (**pts)[3], double *w) {
  static const double centroid[1][3] = {{0.25, 0.25, 0.25}};
  if (npe == 4) {
    *pts = centroid;
    *w = 1.0 / 6;
    return 1;
  }
  *pts = q4;
  *w = 1.0 / 24;
  return 4;
}

int el_stiffness(int npe, const double *x, double lambda, double mu, double *K) {
  const int n3 = 3 * npe;
  memset(K, 0, sizeof *K * (size_t)n3 * (size_t)n3);
  const double (*pts)[3];
  double w;
  int nq = rule(npe, &pts, &w);
  for (int q = 0; q < nq; q++) {
    double N[10], g[10][3];
    double det = gradients(npe, x, pts[q], N, g);
    if (!(det > 0))
      return -1;
    double s = w * det;
    for (int i = 0; i < npe; i++)
      for (int j = 0; j < npe; j++) {
        double gg = g[i][0] * g[j][0] + g[i][1] * g[j][1] + g[i][2] * g[j][2];
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++)
            K[(3 * i + a) * n3 + 3 * j + b] +=
                s * (lambda * g[i][a] * g[j][b] + mu * (g[i][b] * g[j][a] + (a == b ? gg : 0)));
      }
  }
  return 0;
}

int el_body_force(int npe, const double *x, const double b[3], double *f) {
  const double (*pts)[3];
  double w;
  int nq = rule(npe, &pts, &w);
  for (int q = 0; q < nq; q++) {
    double N[10], g[10][3];
    double det = gradients(npe, x, pts[q], N, g);
    if (!(det > 0))
      return -1;
    for (int i = 0; i < npe; i++)
      for (int a = 0; a < 3; a++)
        f[3 * i + a] += w * det * N[i] * b[a];
  }
  return 0;
}

/* 6-point triangle rule of degree 4 (Dunavant), barycentric (a, a, 1 - 2a) and permutations. */
void el_face_load(int nfn, const double *x, const double traction[3], double pressure,
                  double *f, double *area) {
  static const double A1 = 0.445948490915965, W1 = 0.223381589678011;
  static const double A2 = 0.091576213509771, W2 = 0.109951743655322;
  const double qp[6][3] = {{A1, A1, 1 - 2 * A1}, {A1, 1 - 2 * A1, A1}, {1 - 2 * A1, A1, A1},
                           {A2, A2, 1 - 2 * A2}, {A2, 1 - 2 * A2, A2}, {1 - 2 * A2, A2, A2}};
  const double qw[6] = {W1, W1, W1, W2, W2, W2};
  static const int tri_edges[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  double total = 0;
  for (int q = 0; q < 6; q++) {
    const double *L = qp[q];
    /* dL/ds = (-1, 1, 0), dL/dt = (-1, 0, 1) with L1 = s, L2 = t. */
    static const double dLs[3] = {-1, 1, 0}, dLt[3] = {-1, 0, 1};
    double N[6], Ns[6], Nt[6];
    int nn = nfn == 6 ? 6 : 3;
    if (nn == 3) {
      for (int i = 0; i < 3; i++) {
        N[i] = L[i];
        Ns[i] = dLs[i];
        Nt[i] = dLt[i];
      }
    } else {
      for (int i = 0; i < 3; i++) {
        N[i] = L[i] * (2 * L[i] - 1);
        Ns[i] = (4 * L[i] - 1) * dLs[i];
        Nt[i] = (4 * L[i] - 1) * dLt[i];
      }
      for (int k = 0; k < 3; k++) {
        int a = tri_edges[k][0], b = tri_edges[k][1];
        N[3 + k] = 4 * L[a] * L[b];
        Ns[3 + k] = 4 * (L[b] * dLs[a] + L[a] * dLs[b]);
        Nt[3 + k] = 4 * (L[b] * dLt[a] + L[a] * dLt[b]);
      }
    }
    double xs[3] = {0}, xt[3] = {0};
    for (int i = 0; i < nn; i++)
      for (int d = 0; d < 3; d++) {
        xs[d] += Ns[i] * x[3 * i + d];
        xt[d] += Nt[i] * x[3 * i + d];
      }
    double n[3] = {xs[1] * xt[2] - xs[2] * xt[1], xs[2] * xt[0] - xs[0] * xt[2],
                   xs[0] * xt[1] - xs[1] * xt[0]}; /* n dA / (ds dt) */
    double dA = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double w = 0.5 * qw[q];
    total += w * dA;
    for (int i = 0; i < nn; i++)
      for (int d = 0; d < 3; d++)
        f[3 * i + d] += w * N[i] * (traction[d] * dA - pressure * n[d]);
  }
  if (area)
    *area = total;
}

static void stress_from_grad(int npe, double (*g)[3], const double *u, double lambda,
                             double mu, double sig[6]) {
  double G[3][3] = {{0}}; /* du_a/dx_b */
  for (int n = 0; n < npe; n++)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        G[a][b] += u[3 * n + a] * g[n][b];
  double tr = G[0][0] + G[1][1] + G[2][2];
  sig[0] = lambda * tr + 2 * mu * G[0][0];
  sig[1] = lambda * tr + 2 * mu * G[1][1];
  sig[2] = lambda * tr + 2 * mu * G[2][2];
  sig[3] = mu * (G[0][1] + G[1][0]);
  sig[4] = mu * (G[1][2] + G[2][1]);
  sig[5] = mu * (G[2][0] + G[0][2]);
}

void el_stress_at(int npe, const double *x, const double *u, double lambda, double mu,
                  const double xi[3], double sig[6]) {
  double N[10], g[10][3];
  if (!(gradients(npe, x, xi, N, g) > 0)) {
    memset(sig, 0, 6 * sizeof *sig);
    return;
  }
  stress_from_grad(npe, g, u, lambda, mu, sig);
}

int el_stress_samples(int npe, const double *x, const double *u, double lambda, double mu,
                      double *pts, double *sig) {
  const double (*q)[3];
  double w;
  int nq = rule(npe, &q, &w);
  for (int k = 0; k < nq; k++) {
    double N[10], g[10][3];
    double p[3] = {0, 0, 0};
    if (!(gradients(npe, x, q[k], N, g) > 0)) {
      memset(sig + 6 * k, 0, 6 * sizeof *sig);
    } else {
      stress_from_grad(npe, g, u, lambda, mu, sig + 6 * k);
    }
    for (int n = 0; n < npe; n++)
      for (int d = 0; d < 3; d++)
        p[d] += N[n] * x[3 * n + d];
    memcpy(pts + 3 * k, p, sizeof p);
  }
  return nq;
}
