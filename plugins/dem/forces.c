/* The force loop: gravity, particle pairs from the neighbour list, plane walls and surface
 * triangles, with the tool's accumulators (draft force, contact count, per-triangle normal
 * force x slip, slip distance, normal impulse, contacts begun).
 *
 * Geometry of a contact: n points from body j (or the wall) into particle i, the overlap is
 * delta, the contact point sits a_i = R_i - delta/2 from the centre of i (and a_j from j); the
 * relative velocity at the contact point is v_i + w_i x (-a_i n) - v_j - w_j x (a_j n).  A wall
 * or surface is body j with infinite mass and radius (R* = R_i, m* = m_i) and its rigid-motion
 * velocity at the contact point. */
#include <math.h>
#include <string.h>

#include "dem.h"

#define DEM_MAX_HITS 16

static void add3(double *a, const double b[3], double s) {
  a[0] += s * b[0];
  a[1] += s * b[1];
  a[2] += s * b[2];
}

int dem_surfaces_update(DemState *s, double t) {
  for (int k = 0; k < s->nsurf; k++)
    if (wear_surface_positions(s->surfs[k].s, t, s->surfs[k].x) != WEAR_OK)
      return WEAR_ERR_ARGUMENT;
  return WEAR_OK;
}

/* Contact of particle i with a wall-like body at point q (velocity vq, spin wq).  wall_key
 * and tri identify the history; returns the normal force for the accumulators. */
static int wall_contact(DemState *s, const DemArrays *a, int64_t i, const double q[3],
                        double dist, const double vq[3], const double wq[3], int64_t wall_key,
                        int64_t tri, double dt_hist, DemContactOut *out, int *fresh) {
  const double *p = a->x + 3 * i;
  const double R = a->r[i];
  double n[3] = {(p[0] - q[0]) / dist, (p[1] - q[1]) / dist, (p[2] - q[2]) / dist};
  double delta = R - dist, ai = R - 0.5 * delta;
  const double *wi = a->w + 3 * i;
  double rc[3], wxr[3];
  for (int k = 0; k < 3; k++)
    rc[k] = -ai * n[k];
  dem_cross(wi, rc, wxr);
  double vc[3];
  for (int k = 0; k < 3; k++)
    vc[k] = a->v[3 * i + k] + wxr[k] - vq[k];
  double ht[3] = {0, 0, 0};
  const int64_t id = a->id[i];
  int64_t h = dem_hist_find(&s->hist_w, id, wall_key, tri);
  *fresh = h < 0;
  if (h < 0 && tri >= 0)
    h = dem_hist_find2(&s->hist_w, id, wall_key); /* carried across faces of one surface */
  if (h >= 0)
    memcpy(ht, s->hist_w.h[h].ht, sizeof ht);
  double hr[3] = {0, 0, 0};
  if (h >= 0)
    memcpy(hr, s->hist_w.h[h].hr, sizeof hr);
  const DemPair *pp = &s->pair[a->mat[i] * (s->nmat + 1) + s->nmat];
  dem_hertz(&s->model, pp, delta, R, a->m[i], n, vc, dt_hist, ht, out);
  if (s->model.rolling == DEM_ROLL_EPSD) /* wall: R* = R_i, I_r = I_i + m_i R_i^2 */
    dem_rolling_epsd(&s->model, pp->mur, out->fn_el, out->st, R, 1.4 * a->m[i] * R * R, n, wi,
                     wq, dt_hist, hr, a->t + 3 * i, NULL);
  if (dem_hist_push_r(&s->hist_wn, id, wall_key, tri, ht, hr))
    return WEAR_ERR_MEMORY;
  double F[3];
  for (int k = 0; k < 3; k++)
    F[k] = out->fn * n[k] + out->ft[k];
  add3(a->f + 3 * i, F, 1.0);
  double tq[3];
  dem_cross(rc, out->ft, tq);
  add3(a->t + 3 * i, tq, 1.0);
  if (s->model.rolling == DEM_ROLL_STANDARD || s->model.rolling == DEM_ROLL_RVD)
    dem_rolling(s->model.rolling, pp->mur, out->fn_el, ai, 0, R, wi, wq, a->t + 3 * i, NULL);
  return WEAR_OK;
}

int dem_forces(DemState *s, const DemArrays *a, double dt_hist, int accumulate, double dt_acc) {
  const int64_t n = a->n;
  for (int64_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      a->f[3 * i + k] = a->m[i] * s->g[k];
      a->t[3 * i + k] = 0;
    }
  /* particle pairs */
  const int nm1 = s->nmat + 1;
  DemPairs *P = &s->pairs;
  for (int64_t k = 0; k < P->n; k++) {
    const int32_t i = P->i[k], j = P->j[k];
    const double *xi = a->x + 3 * i, *xj = a->x + 3 * j;
    double d[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
    const double ri = a->r[i], rj = a->r[j], sum = ri + rj;
    double d2 = dem_dot(d, d);
    if (d2 >= sum * sum) {
      if (P->touch[k]) {
        P->touch[k] = 0;
        P->ht[3 * k] = P->ht[3 * k + 1] = P->ht[3 * k + 2] = 0;
        P->hr[3 * k] = P->hr[3 * k + 1] = P->hr[3 * k + 2] = 0;
      }
      continue;
    }
    P->touch[k] = 1;
    double dist = sqrt(d2);
    double nv[3] = {d[0] / dist, d[1] / dist, d[2] / dist};
    double delta = sum - dist;
    double ai = ri - 0.5 * delta, aj = rj - 0.5 * delta;
    const double *wi = a->w + 3 * i, *wj = a->w + 3 * j;
    double rci[3] = {-ai * nv[0], -ai * nv[1], -ai * nv[2]};
    double rcj[3] = {aj * nv[0], aj * nv[1], aj * nv[2]};
    double ui[3], uj[3];
    dem_cross(wi, rci, ui);
    dem_cross(wj, rcj, uj);
    double vc[3];
    for (int c = 0; c < 3; c++)
      vc[c] = a->v[3 * i + c] + ui[c] - a->v[3 * j + c] - uj[c];
    const double rstar = ri * rj / sum;
    const double mstar = a->m[i] * a->m[j] / (a->m[i] + a->m[j]);
    const DemPair *pp = &s->pair[a->mat[i] * nm1 + a->mat[j]];
    DemContactOut o;
    dem_hertz(&s->model, pp, delta, rstar, mstar, nv, vc, dt_hist, P->ht + 3 * k, &o);
    double F[3];
    for (int c = 0; c < 3; c++)
      F[c] = o.fn * nv[c] + o.ft[c];
    add3(a->f + 3 * i, F, 1.0);
    add3(a->f + 3 * j, F, -1.0);
    /* torques: r_ci x F_t on i, r_cj x (-F_t) on j; both are -a n x F_t */
    double nxf[3];
    dem_cross(nv, o.ft, nxf);
    add3(a->t + 3 * i, nxf, -ai);
    add3(a->t + 3 * j, nxf, -aj);
    if (s->model.rolling == DEM_ROLL_EPSD) {
      double ir = 0;
      if (s->model.roll_damping > 0) { /* I_i + m_i R_i^2 = 7/5 m_i R_i^2 per body, in series */
        double ki = 1.4 * a->m[i] * ri * ri, kj = 1.4 * a->m[j] * rj * rj;
        ir = ki * kj / (ki + kj);
      }
      dem_rolling_epsd(&s->model, pp->mur, o.fn_el, o.st, rstar, ir, nv, wi, wj, dt_hist,
                       P->hr + 3 * k, a->t + 3 * i, a->t + 3 * j);
    } else if (s->model.rolling != DEM_ROLL_NONE)
      dem_rolling(s->model.rolling, pp->mur, o.fn_el, ai, aj, rstar, wi, wj, a->t + 3 * i,
                  a->t + 3 * j);
  }
  /* walls and surfaces */
  s->hist_wn.n = 0;
  int64_t tool_contacts = 0;
  double tool_force[3] = {0, 0, 0};
  static const double zero[3] = {0, 0, 0};
  for (int64_t i = 0; i < n; i++) {
    const double *p = a->x + 3 * i;
    const double R = a->r[i];
    for (int w = 0; w < s->nplanes; w++) {
      const DemPlane *pl = &s->planes[w];
      double d[3] = {p[0] - pl->p[0], p[1] - pl->p[1], p[2] - pl->p[2]};
      double h = dem_dot(d, pl->n);
      if (fabs(h) >= R || h == 0)
        continue;
      double q[3] = {p[0] - h * pl->n[0], p[1] - h * pl->n[1], p[2] - h * pl->n[2]};
      DemContactOut o;
      int fresh;
      if (wall_contact(s, a, i, q, fabs(h), zero, zero, -1 - (int64_t)w, -1, dt_hist, &o,
                       &fresh))
        return WEAR_ERR_MEMORY;
    }
    if (s->nsurf == 0 || s->mc.start[i] == s->mc.start[i + 1])
      continue;
    DemMeshHit hits[DEM_MAX_HITS];
    int nh = dem_mesh_hits(s->surfs, &s->mc, i, p, R, hits, DEM_MAX_HITS);
    for (int k = 0; k < nh; k++) {
      const DemSurface *S = &s->surfs[hits[k].surf];
      double c[3], rq[3], vq[3];
      for (int m = 0; m < 3; m++)
        c[m] = S->origin[m] + S->v[m] * s->time;
      for (int m = 0; m < 3; m++)
        rq[m] = hits[k].q[m] - c[m];
      dem_cross(S->w, rq, vq);
      add3(vq, S->v, 1.0);
      DemContactOut o;
      int fresh;
      double f_before[3] = {a->f[3 * i], a->f[3 * i + 1], a->f[3 * i + 2]};
      if (wall_contact(s, a, i, hits[k].q, hits[k].dist, vq, S->w, hits[k].surf,
                       hits[k].tri, dt_hist, &o, &fresh))
        return WEAR_ERR_MEMORY;
      if (accumulate && hits[k].surf == s->tool) {
        tool_contacts++;
        for (int m = 0; m < 3; m++)
          tool_force[m] -= a->f[3 * i + m] - f_before[m];
        if (s->accum_on) {
          int32_t t = hits[k].tri;
          double fn = o.fn > 0 ? o.fn : 0;
          s->acc.slip_force[t] += fn * o.vt_mag * dt_acc;
          s->acc.slip[t] += o.vt_mag * dt_acc;
          s->acc.impulse[t] += fn * dt_acc;
          if (fresh)
            s->acc.count[t] += 1;
        }
      }
    }
  }
  /* this step's wall contacts become the history of the next */
  DemHistSet tmp = s->hist_w;
  s->hist_w = s->hist_wn;
  s->hist_wn = tmp;
  dem_hist_sort(&s->hist_w);
  if (accumulate) {
    add3(s->acc.force, tool_force, 1.0);
    s->acc.contacts += (double)tool_contacts;
    s->acc.ncontacts_now = tool_contacts;
    memcpy(s->acc.tool_force_now, tool_force, sizeof tool_force);
  }
  return WEAR_OK;
}
