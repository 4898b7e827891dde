/* Stress recovery to the nodes, von Mises and principal stresses.
 *
 * Superconvergent patch recovery (Zienkiewicz & Zhu 1992): around every vertex, a polynomial
 * per stress component (linear; see the note at the fit) is fitted by least squares to the stresses at the sample
 * points (the Gauss points of the elements of the patch: 1 per P1 element, 4 per P2 element)
 * and evaluated at the vertex; a midside node takes the mean of its two vertices' polynomials
 * evaluated at its position.  A constant or linear stress field is reproduced exactly (the patch
 * test holds for the recovered field too).  Where the samples of a patch do not span a linear
 * fit (a corner with one or two elements), the vertex takes the mean of the element stresses
 * extrapolated to it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "elastic.h"

static const int tet_edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

double el_von_mises(const double s[6]) {
  double a = s[0] - s[1], b = s[1] - s[2], c = s[2] - s[0];
  return sqrt(0.5 * (a * a + b * b + c * c) + 3 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
}

/* Eigenvalues of the symmetric tensor (Smith 1961, trigonometric form), descending. */
void el_principal(const double s[6], double p[3]) {
  double xx = s[0], yy = s[1], zz = s[2], xy = s[3], yz = s[4], zx = s[5];
  double p1 = xy * xy + yz * yz + zx * zx;
  double q = (xx + yy + zz) / 3;
  if (p1 <= 1e-30 * (xx * xx + yy * yy + zz * zz)) {
    p[0] = xx; p[1] = yy; p[2] = zz;
  } else {
    double p2 = (xx - q) * (xx - q) + (yy - q) * (yy - q) + (zz - q) * (zz - q) + 2 * p1;
    double pp = sqrt(p2 / 6);
    double b[6] = {(xx - q) / pp, (yy - q) / pp, (zz - q) / pp, xy / pp, yz / pp, zx / pp};
    double detb = b[0] * (b[1] * b[2] - b[4] * b[4]) - b[3] * (b[3] * b[2] - b[4] * b[5]) +
                  b[5] * (b[3] * b[4] - b[1] * b[5]);
    double r = detb / 2;
    double phi = r <= -1 ? M_PI / 3 : r >= 1 ? 0 : acos(r) / 3;
    p[0] = q + 2 * pp * cos(phi);
    p[2] = q + 2 * pp * cos(phi + 2 * M_PI / 3);
    p[1] = 3 * q - p[0] - p[2];
  }
  for (int i = 0; i < 3; i++) /* sort descending */
    for (int j = i + 1; j < 3; j++)
      if (p[j] > p[i]) {
        double t = p[i]; p[i] = p[j]; p[j] = t;
      }
}

/* Solve the nb x nb system M a = R (6 right-hand sides) by Gaussian elimination with partial
 * pivoting; returns 0 when a pivot is below rel * the largest diagonal (rank deficient). */
#define NB_MAX 10
static int solve_n(int nb, double M[NB_MAX][NB_MAX], double R[NB_MAX][6], double rel) {
  double dmax = 0;
  for (int i = 0; i < nb; i++)
    dmax = fmax(dmax, fabs(M[i][i]));
  for (int k = 0; k < nb; k++) {
    int piv = k;
    for (int i = k + 1; i < nb; i++)
      if (fabs(M[i][k]) > fabs(M[piv][k]))
        piv = i;
    if (!(fabs(M[piv][k]) > rel * dmax))
      return 0;
    if (piv != k) {
      for (int j = 0; j < nb; j++) { double t = M[k][j]; M[k][j] = M[piv][j]; M[piv][j] = t; }
      for (int j = 0; j < 6; j++) { double t = R[k][j]; R[k][j] = R[piv][j]; R[piv][j] = t; }
    }
    for (int i = k + 1; i < nb; i++) {
      double f = M[i][k] / M[k][k];
      for (int j = k; j < nb; j++)
        M[i][j] -= f * M[k][j];
      for (int j = 0; j < 6; j++)
        R[i][j] -= f * R[k][j];
    }
  }
  for (int k = nb - 1; k >= 0; k--)
    for (int j = 0; j < 6; j++) {
      double v = R[k][j];
      for (int i = k + 1; i < nb; i++)
        v -= M[k][i] * R[i][j];
      R[k][j] = v / M[k][k];
    }
  return 1;
}

/* Polynomial basis at the scaled offset d: 1, x, y, z (nb 4) and x^2 y^2 z^2 xy yz zx (nb 10). */
static void basis(int nb, const double d[3], double *P) {
  P[0] = 1;
  P[1] = d[0];
  P[2] = d[1];
  P[3] = d[2];
  if (nb == 10) {
    P[4] = d[0] * d[0];
    P[5] = d[1] * d[1];
    P[6] = d[2] * d[2];
    P[7] = d[0] * d[1];
    P[8] = d[1] * d[2];
    P[9] = d[2] * d[0];
  }
}

static void elem_data(const ElMesh *m, int64_t t, const double *u, double *x, double *ue) {
  const int64_t *tet = m->tets + t * m->npe;
  for (int k = 0; k < m->npe; k++)
    for (int d = 0; d < 3; d++) {
      x[3 * k + d] = m->xyz[3 * tet[k] + d];
      ue[3 * k + d] = u[3 * tet[k] + d];
    }
}

int el_recover(const ElMesh *m, const double *u, const double *lambda, const double *mu,
               int mode, double *out) {
  const int64_t nn = m->nnodes, nt = m->ntets;
  const int npe = m->npe;
  int64_t *start = calloc((size_t)nn + 1, sizeof *start);
  int64_t *adj = malloc((size_t)(nt ? nt : 1) * 4 * sizeof *adj);
  double *poly = calloc((size_t)nn * NB_MAX * 6, sizeof *poly); /* vertex coefficients */
  double *h = calloc((size_t)nn, sizeof *h);              /* vertex: patch scale */
  double *samp = malloc((size_t)(nt ? nt : 1) * 4 * 9 * sizeof *samp); /* pts + stress */
  int *nsamp = malloc((size_t)(nt ? nt : 1) * sizeof *nsamp);
  if (!start || !adj || !poly || !h || !samp || !nsamp) {
    free(start); free(adj); free(poly); free(h); free(samp); free(nsamp);
    return WEAR_ERR_MEMORY;
  }
  /* Vertex -> tets. */
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 4; k++)
      start[m->tets[t * npe + k] + 1]++;
  for (int64_t v = 0; v < nn; v++)
    start[v + 1] += start[v];
  int64_t *fill = calloc((size_t)nn + 1, sizeof *fill);
  if (!fill) {
    free(start); free(adj); free(poly); free(h); free(samp); free(nsamp);
    return WEAR_ERR_MEMORY;
  }
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < 4; k++) {
      int64_t v = m->tets[t * npe + k];
      adj[start[v] + fill[v]++] = t;
    }
  free(fill);
  /* Samples of every element. */
  for (int64_t t = 0; t < nt; t++) {
    double x[30], ue[30], pts[12], sig[24];
    elem_data(m, t, u, x, ue);
    int ns = el_stress_samples(npe, x, ue, lambda[t], mu[t], pts, sig);
    nsamp[t] = ns;
    for (int s = 0; s < ns; s++) {
      memcpy(samp + (t * 4 + s) * 9, pts + 3 * s, 3 * sizeof *pts);
      memcpy(samp + (t * 4 + s) * 9 + 3, sig + 6 * s, 6 * sizeof *sig);
    }
  }
  /* Vertex patches. */
  static const double corner_xi[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int64_t v = 0; v < nn; v++) {
    if (start[v + 1] == start[v])
      continue;
    const double *xv = m->xyz + 3 * v;
    double hv = 0;
    for (int64_t a = start[v]; a < start[v + 1]; a++) {
      int64_t t = adj[a];
      for (int s = 0; s < nsamp[t]; s++)
        for (int d = 0; d < 3; d++)
          hv = fmax(hv, fabs(samp[(t * 4 + s) * 9 + d] - xv[d]));
    }
    if (!(hv > 0))
      hv = 1;
    h[v] = hv;
    double *pv = poly + NB_MAX * 6 * v;
    int ok = 0;
    /* A linear fit for P1 and P2.  A quadratic fit for P2 (nb = 10) was measured on the Lame
     * cylinder: better at nu = 0.3 (hoop stress error at the bore 0.54 % against 2.3 % on 4 x 8
     * cells) but it amplifies the pressure noise of near-incompressible P2 at the boundary
     * (25 % against 1.9 % at nu = 0.4999), so it stays off. */
    for (int nb = mode == 2 && npe == 10 ? 10 : 4; mode > 0 && nb >= 4 && !ok; nb -= 6) {
      double M[NB_MAX][NB_MAX] = {{0}}, R[NB_MAX][6] = {{0}};
      int64_t count = 0;
      for (int64_t a = start[v]; a < start[v + 1]; a++) {
        int64_t t = adj[a];
        for (int sidx = 0; sidx < nsamp[t]; sidx++) {
          const double *p = samp + (t * 4 + sidx) * 9;
          double d[3] = {(p[0] - xv[0]) / hv, (p[1] - xv[1]) / hv, (p[2] - xv[2]) / hv}, P[NB_MAX];
          basis(nb, d, P);
          for (int i = 0; i < nb; i++) {
            for (int j = 0; j < nb; j++)
              M[i][j] += P[i] * P[j];
            for (int c = 0; c < 6; c++)
              R[i][c] += P[i] * p[3 + c];
          }
          count++;
        }
      }
      if (count < 2 * nb && nb == 10)
        continue; /* too few samples for a stable quadratic fit */
      if (solve_n(nb, M, R, nb == 10 ? 1e-8 : 1e-6)) {
        memset(pv, 0, NB_MAX * 6 * sizeof *pv);
        for (int i = 0; i < nb; i++)
          memcpy(pv + 6 * i, R[i], 6 * sizeof(double));
        ok = 1;
      }
    }
    if (ok) {
    } else { /* mean of the element stresses extrapolated to the vertex */
      int64_t cnt = 0;
      for (int64_t a = start[v]; a < start[v + 1]; a++) {
        int64_t t = adj[a];
        const int64_t *tet = m->tets + t * npe;
        int k = 0;
        while (k < 4 && tet[k] != v)
          k++;
        double x[30], ue[30], sig[6];
        elem_data(m, t, u, x, ue);
        el_stress_at(npe, x, ue, lambda[t], mu[t], corner_xi[k], sig);
        for (int c = 0; c < 6; c++)
          pv[c] += sig[c];
        cnt++;
      }
      for (int c = 0; c < 6; c++)
        pv[c] /= (double)cnt;
    }
    memcpy(out + 6 * v, pv, 6 * sizeof(double));
  }
  /* Midside nodes: mean of the two vertex polynomials at the node. */
  if (npe == 10)
    for (int64_t t = 0; t < nt; t++) {
      const int64_t *tet = m->tets + t * npe;
      for (int k = 0; k < 6; k++) {
        int64_t mid = tet[4 + k];
        const double *xm = m->xyz + 3 * mid;
        double s[6] = {0};
        for (int e = 0; e < 2; e++) {
          int64_t v = tet[tet_edges[k][e]];
          const double *xv = m->xyz + 3 * v, *pv = poly + NB_MAX * 6 * v;
          double d[3] = {(xm[0] - xv[0]) / h[v], (xm[1] - xv[1]) / h[v], (xm[2] - xv[2]) / h[v]};
          double P[NB_MAX];
          basis(10, d, P);
          for (int c = 0; c < 6; c++)
            for (int i = 0; i < NB_MAX; i++)
              s[c] += 0.5 * P[i] * pv[6 * i + c];
        }
        memcpy(out + 6 * mid, s, sizeof s);
      }
    }
  free(start); free(adj); free(poly); free(h); free(samp); free(nsamp);
  return WEAR_OK;
}
