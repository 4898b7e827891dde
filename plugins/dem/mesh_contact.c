/* Particle-triangle contact for surfaces (tools, bins), moving rigidly.
 *
 * Candidates: at each neighbour rebuild every triangle's bounding box, grown by r_max + skin,
 * is swept over the particle cells; a particle closer than r + skin to the triangle becomes a
 * candidate (grouped by particle).  Each step the closest point of every candidate triangle is
 * found (Ericson's region test: face, edge or vertex) and those closer than the radius are
 * hits.
 *
 * No double push: the hits of one particle are taken closest first and a hit is dropped when
 * its closest point q_k lies behind the tangent plane of a hit already taken,
 *     (p - q_j) . (q_k - q_j) <= sin(0.5 deg) |p - q_j| |q_k - q_j|.
 * On a convex part of a surface the closest point is the only one kept (projection onto a
 * convex set); a shared edge or vertex reported by several triangles gives one contact; a
 * particle on a face next to a coplanar or convex neighbour gets no extra edge contact from
 * it; in a concave corner (two faces really touching, more than 0.5 deg apart) both stay.  The
 * rule needs no topology, so triangle soups with duplicated nodes work as well. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

#define DEM_SHADOW_SIN 8.726535498373935e-3 /* sin(0.5 deg) */

void dem_mesh_candidates_free(DemMeshCand *mc) {
  free(mc->tri);
  free(mc->surf);
  free(mc->start);
  memset(mc, 0, sizeof *mc);
}

static double dist2_to_tri(const DemSurface *s, int64_t t, const double p[3]) {
  const int64_t *tri = s->tris + 3 * t;
  double q[3];
  int f, a, b;
  wear_closest_point_triangle(p, s->x + 3 * tri[0], s->x + 3 * tri[1], s->x + 3 * tri[2], q, &f, &a,
                          &b);
  double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
  return dem_dot(d, d);
}

/* Candidates are collected as (particle, surface, triangle) triples, then grouped by particle
 * with a counting sort (stable: surface then triangle order within a particle). */
int dem_mesh_candidates(DemMeshCand *mc, DemSurface *surfs, int nsurf, const DemCells *cells,
                        int64_t n, const double *x, const double *r, double skin) {
  double rmax = 0;
  for (int64_t i = 0; i < n; i++)
    rmax = fmax(rmax, r[i]);
  int64_t cnt = 0, cap = 0;
  int32_t *pi = NULL, *ps = NULL, *pt = NULL;
  int rc = WEAR_OK;
  for (int s = 0; s < nsurf && rc == WEAR_OK; s++) {
    const DemSurface *S = &surfs[s];
    for (int64_t t = 0; t < S->ntris && rc == WEAR_OK; t++) {
      const int64_t *tri = S->tris + 3 * t;
      int64_t lo[3], hi[3];
      int empty = 0;
      for (int k = 0; k < 3; k++) {
        double bmin = INFINITY, bmax = -INFINITY;
        for (int v = 0; v < 3; v++) {
          bmin = fmin(bmin, S->x[3 * tri[v] + k]);
          bmax = fmax(bmax, S->x[3 * tri[v] + k]);
        }
        bmin -= rmax + skin;
        bmax += rmax + skin;
        double l = floor((bmin - cells->lo[k]) / cells->h);
        double h = floor((bmax - cells->lo[k]) / cells->h);
        if (!(h >= 0) || !(l < (double)cells->nc[k])) {
          empty = 1;
          break;
        }
        lo[k] = l < 0 ? 0 : (int64_t)l;
        hi[k] = h >= (double)cells->nc[k] ? cells->nc[k] - 1 : (int64_t)h;
      }
      if (empty || n == 0)
        continue;
      for (int64_t cz = lo[2]; cz <= hi[2]; cz++)
        for (int64_t cy = lo[1]; cy <= hi[1]; cy++)
          for (int64_t cx = lo[0]; cx <= hi[0]; cx++) {
            int64_t cell = (cz * cells->nc[1] + cy) * cells->nc[0] + cx;
            for (int32_t i = cells->head[cell]; i >= 0; i = cells->next[i]) {
              double cut = r[i] + skin;
              if (dist2_to_tri(S, t, x + 3 * i) >= cut * cut)
                continue;
              if (cnt == cap) {
                int64_t nc = cap ? 2 * cap : 1024;
                int32_t *a = realloc(pi, (size_t)nc * sizeof *a);
                if (a)
                  pi = a;
                int32_t *b = a ? realloc(ps, (size_t)nc * sizeof *b) : NULL;
                if (b)
                  ps = b;
                int32_t *c = b ? realloc(pt, (size_t)nc * sizeof *c) : NULL;
                if (!c) {
                  rc = WEAR_ERR_MEMORY;
                  goto done;
                }
                pt = c;
                cap = nc;
              }
              pi[cnt] = i;
              ps[cnt] = s;
              pt[cnt] = (int32_t)t;
              cnt++;
            }
          }
    }
  }
  if (n + 1 > mc->cap_start) {
    int64_t *g = realloc(mc->start, (size_t)(n + 1) * sizeof *g);
    if (!g) {
      rc = WEAR_ERR_MEMORY;
      goto done;
    }
    mc->start = g;
    mc->cap_start = n + 1;
  }
  if (cnt > mc->cap) {
    int32_t *a = realloc(mc->tri, (size_t)cnt * sizeof *a);
    if (a)
      mc->tri = a;
    int32_t *b = a ? realloc(mc->surf, (size_t)cnt * sizeof *b) : NULL;
    if (!b) {
      rc = WEAR_ERR_MEMORY;
      goto done;
    }
    mc->surf = b;
    mc->cap = cnt;
  }
  memset(mc->start, 0, (size_t)(n + 1) * sizeof *mc->start);
  for (int64_t k = 0; k < cnt; k++)
    mc->start[pi[k] + 1]++;
  for (int64_t i = 0; i < n; i++)
    mc->start[i + 1] += mc->start[i];
  for (int64_t k = 0; k < cnt; k++) { /* fill using start[i] as a cursor, then shift back */
    int64_t at = mc->start[pi[k]]++;
    mc->tri[at] = pt[k];
    mc->surf[at] = ps[k];
  }
  for (int64_t i = n; i > 0; i--)
    mc->start[i] = mc->start[i - 1];
  mc->start[0] = 0;
  mc->n = cnt;
done:
  free(pi);
  free(ps);
  free(pt);
  return rc;
}

static int hit_before(const DemMeshHit *a, const DemMeshHit *b) {
  if (a->dist != b->dist)
    return a->dist < b->dist;
  if (a->surf != b->surf)
    return a->surf < b->surf;
  return a->tri < b->tri;
}

int dem_mesh_hits(const DemSurface *surfs, const DemMeshCand *mc, int64_t i, const double p[3],
                  double radius, DemMeshHit *hits, int cap) {
  int nh = 0;
  for (int64_t k = mc->start[i]; k < mc->start[i + 1]; k++) {
    const DemSurface *S = &surfs[mc->surf[k]];
    int32_t t = mc->tri[k];
    const int64_t *tri = S->tris + 3 * t;
    DemMeshHit h;
    int ea, eb;
    wear_closest_point_triangle(p, S->x + 3 * tri[0], S->x + 3 * tri[1], S->x + 3 * tri[2], h.q,
                            &h.feature, &ea, &eb);
    double d[3] = {p[0] - h.q[0], p[1] - h.q[1], p[2] - h.q[2]};
    double d2 = dem_dot(d, d);
    if (d2 >= radius * radius || d2 <= 1e-24 * radius * radius)
      continue;
    h.dist = sqrt(d2);
    h.surf = mc->surf[k];
    h.tri = t;
    h.fa = tri[ea] < tri[eb] ? tri[ea] : tri[eb];
    h.fb = tri[ea] < tri[eb] ? tri[eb] : tri[ea];
    /* insertion sort into place (few hits per particle) */
    if (nh == cap) {
      if (!hit_before(&h, &hits[nh - 1]))
        continue;
      nh--;
    }
    int at = nh++;
    while (at > 0 && hit_before(&h, &hits[at - 1])) {
      hits[at] = hits[at - 1];
      at--;
    }
    hits[at] = h;
  }
  int kept = 0;
  for (int k = 0; k < nh; k++) {
    int drop = 0;
    for (int j = 0; j < kept && !drop; j++) {
      if (hits[j].surf != hits[k].surf)
        continue;
      double a[3], b[3];
      for (int c = 0; c < 3; c++) {
        a[c] = p[c] - hits[j].q[c];
        b[c] = hits[k].q[c] - hits[j].q[c];
      }
      double bb = sqrt(dem_dot(b, b));
      if (dem_dot(a, b) <= DEM_SHADOW_SIN * hits[j].dist * bb)
        drop = 1;
    }
    if (!drop)
      hits[kept++] = hits[k];
  }
  return kept;
}
