/* Property tables of the quench plugin: linear interpolation against temperature (clamped at
 * the ends), the volumetric heat capacity and its exact enthalpy inverse, and the boundary
 * flux.  See heat.h. */
#include <math.h>
#include <stdlib.h>

#include "heat.h"

#define Q_SIGMA 5.670374419e-8 /* Stefan-Boltzmann, W/(m^2 K^4) */
#define Q_CAP_TMAX 3000.0      /* K: the capacity grid spans [0, 3000] K */
#define Q_CAP_DT 1.0           /* K */

static int table_cell(const QTable *tb, double T) {
  int lo = 0, hi = tb->n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (tb->t[mid] <= T)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

double q_table_eval(const QTable *tb, double T) {
  if (tb->n == 1 || T <= tb->t[0])
    return tb->v[0];
  if (T >= tb->t[tb->n - 1])
    return tb->v[tb->n - 1];
  int i = table_cell(tb, T);
  double s = (T - tb->t[i]) / (tb->t[i + 1] - tb->t[i]);
  return tb->v[i] + s * (tb->v[i + 1] - tb->v[i]);
}

double q_table_slope(const QTable *tb, double T) {
  if (tb->n == 1 || T <= tb->t[0] || T >= tb->t[tb->n - 1])
    return 0;
  int i = table_cell(tb, T);
  return (tb->v[i + 1] - tb->v[i]) / (tb->t[i + 1] - tb->t[i]);
}

double q_table_max(const QTable *tb) {
  double m = tb->v[0];
  for (int i = 1; i < tb->n; i++)
    m = tb->v[i] > m ? tb->v[i] : m;
  return m;
}

double q_table_min(const QTable *tb) {
  double m = tb->v[0];
  for (int i = 1; i < tb->n; i++)
    m = tb->v[i] < m ? tb->v[i] : m;
  return m;
}

void q_table_free(QTable *tb) {
  free(tb->t);
  free(tb->v);
  tb->t = tb->v = NULL;
  tb->n = 0;
}

int q_capacity_build(QCapacity *cap, const QTable *rho, const QTable *cp) {
  cap->dt = Q_CAP_DT;
  cap->t0 = 0;
  cap->n = (int)(Q_CAP_TMAX / Q_CAP_DT) + 1;
  cap->c = malloc((size_t)cap->n * sizeof *cap->c);
  cap->h = malloc((size_t)cap->n * sizeof *cap->h);
  if (!cap->c || !cap->h) {
    q_capacity_free(cap);
    return -1;
  }
  for (int i = 0; i < cap->n; i++) {
    double T = cap->t0 + i * cap->dt;
    cap->c[i] = q_table_eval(rho, T) * q_table_eval(cp, T);
  }
  cap->h[0] = 0;
  for (int i = 1; i < cap->n; i++) /* exact for C linear on each cell */
    cap->h[i] = cap->h[i - 1] + 0.5 * cap->dt * (cap->c[i - 1] + cap->c[i]);
  return 0;
}

void q_capacity_free(QCapacity *cap) {
  free(cap->c);
  free(cap->h);
  cap->c = cap->h = NULL;
}

double q_capacity_c(const QCapacity *cap, double T) {
  double u = (T - cap->t0) / cap->dt;
  if (u <= 0)
    return cap->c[0];
  if (u >= cap->n - 1)
    return cap->c[cap->n - 1];
  int i = (int)u;
  return cap->c[i] + (u - i) * (cap->c[i + 1] - cap->c[i]);
}

double q_capacity_h(const QCapacity *cap, double T) {
  double u = (T - cap->t0) / cap->dt;
  if (u <= 0)
    return cap->c[0] * (T - cap->t0);
  if (u >= cap->n - 1)
    return cap->h[cap->n - 1] + cap->c[cap->n - 1] * (T - (cap->t0 + (cap->n - 1) * cap->dt));
  int i = (int)u;
  double s = (u - i) * cap->dt, a = (cap->c[i + 1] - cap->c[i]) / cap->dt;
  return cap->h[i] + cap->c[i] * s + 0.5 * a * s * s;
}

double q_capacity_t(const QCapacity *cap, double H) {
  if (H <= 0)
    return cap->t0 + H / cap->c[0];
  if (H >= cap->h[cap->n - 1])
    return cap->t0 + (cap->n - 1) * cap->dt + (H - cap->h[cap->n - 1]) / cap->c[cap->n - 1];
  int lo = 0, hi = cap->n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (cap->h[mid] <= H)
      lo = mid;
    else
      hi = mid;
  }
  double dh = H - cap->h[lo], c0 = cap->c[lo], a = (cap->c[lo + 1] - c0) / cap->dt;
  /* a/2 s^2 + c0 s = dh, the root in [0, dt] in its cancellation-free form */
  double s = 2.0 * dh / (c0 + sqrt(c0 * c0 + 2.0 * a * dh));
  return cap->t0 + lo * cap->dt + s;
}

/* Mixtures: every capacity of a set shares the grid of q_capacity_build, so the mixture
 * sum f_p C_p is again piecewise linear on it and sum f_p H_p its exact integral. */
double q_capmix_c(const QCapacity *caps, int np, const double *f, double T) {
  double c = 0;
  for (int p = 0; p < np; p++)
    c += f[p] * q_capacity_c(&caps[p], T);
  return c;
}

double q_capmix_h(const QCapacity *caps, int np, const double *f, double T) {
  double h = 0;
  for (int p = 0; p < np; p++)
    h += f[p] * q_capacity_h(&caps[p], T);
  return h;
}

static double mix_at(const QCapacity *caps, int np, const double *f, int k, int what) {
  double v = 0;
  for (int p = 0; p < np; p++)
    v += f[p] * (what ? caps[p].h[k] : caps[p].c[k]);
  return v;
}

double q_capmix_t(const QCapacity *caps, int np, const double *f, double H) {
  const QCapacity *g = &caps[0];
  const int n = g->n;
  if (H <= 0)
    return g->t0 + H / mix_at(caps, np, f, 0, 0);
  double htop = mix_at(caps, np, f, n - 1, 1);
  if (H >= htop)
    return g->t0 + (n - 1) * g->dt + (H - htop) / mix_at(caps, np, f, n - 1, 0);
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (mix_at(caps, np, f, mid, 1) <= H)
      lo = mid;
    else
      hi = mid;
  }
  double dh = H - mix_at(caps, np, f, lo, 1), c0 = mix_at(caps, np, f, lo, 0);
  double a = (mix_at(caps, np, f, lo + 1, 0) - c0) / g->dt;
  double s = 2.0 * dh / (c0 + sqrt(c0 * c0 + 2.0 * a * dh));
  return g->t0 + lo * g->dt + s;
}

double q_boundary_g(const QBoundary *b, double T, double *dgdT) {
  double h = b->h_scale * q_table_eval(&b->h, T);
  double dh = b->h_scale * q_table_slope(&b->h, T);
  double g = h * (b->t_bath - T), dg = dh * (b->t_bath - T) - h;
  if (b->emissivity > 0) {
    double T2 = T * T, Tb2 = b->t_bath * b->t_bath;
    g += b->emissivity * Q_SIGMA * (Tb2 * Tb2 - T2 * T2);
    dg -= 4.0 * b->emissivity * Q_SIGMA * T2 * T;
  }
  if (dgdT)
    *dgdT = dg;
  return g;
}
