/* Linked cells and the half neighbour list with a skin.
 *
 * The grid spans the particles' bounding box at the rebuild with cells of side h >= 2 r_max +
 * skin, so every pair closer than r_i + r_j + skin lies in the same or adjacent cells.  A
 * particle's list is ordered by index (inserted back to front), the cells are visited in
 * linear order and each pair of distinct cells once (the neighbour with the larger linear
 * index), so the pair list is deterministic.  Cells are capped at 8 n + 64 (a few particles
 * far away only coarsen the grid).  The rebuild criterion lives in dem.c: a rebuild is due
 * once 2 max|dx_particle| + ... exceeds the skin (docs/dem.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

void dem_cells_free(DemCells *c) {
  free(c->head);
  free(c->next);
  memset(c, 0, sizeof *c);
}

int dem_cells_build(DemCells *c, int64_t n, const double *x, double h) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int64_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(lo[k], x[3 * i + k]);
      hi[k] = fmax(hi[k], x[3 * i + k]);
    }
  if (n == 0)
    for (int k = 0; k < 3; k++)
      lo[k] = hi[k] = 0;
  const double limit = 8.0 * (double)n + 64.0;
  for (;;) {
    double total = 1;
    for (int k = 0; k < 3; k++)
      total *= floor((hi[k] - lo[k]) / h) + 1;
    if (total <= limit)
      break;
    h *= 1.25;
  }
  c->h = h;
  c->ncells = 1;
  for (int k = 0; k < 3; k++) {
    c->lo[k] = lo[k];
    c->nc[k] = (int64_t)floor((hi[k] - lo[k]) / h) + 1;
    c->ncells *= c->nc[k];
  }
  if (c->ncells > c->cap_cells) {
    int32_t *g = realloc(c->head, (size_t)c->ncells * sizeof *g);
    if (!g)
      return WEAR_ERR_MEMORY;
    c->head = g;
    c->cap_cells = c->ncells;
  }
  if (n > c->cap_n) {
    int32_t *g = realloc(c->next, (size_t)n * sizeof *g);
    if (!g)
      return WEAR_ERR_MEMORY;
    c->next = g;
    c->cap_n = n;
  }
  for (int64_t k = 0; k < c->ncells; k++)
    c->head[k] = -1;
  for (int64_t i = n - 1; i >= 0; i--) {
    int64_t cell = 0;
    for (int k = 2; k >= 0; k--) {
      double qd = floor((x[3 * i + k] - c->lo[k]) / c->h);
      int64_t q = !(qd >= 0) ? 0 : qd >= (double)c->nc[k] ? c->nc[k] - 1 : (int64_t)qd;
      cell = cell * c->nc[k] + q;
    }
    c->next[i] = c->head[cell];
    c->head[cell] = (int32_t)i;
  }
  return WEAR_OK;
}

void dem_pairs_free(DemPairs *p) {
  free(p->i);
  free(p->j);
  free(p->ht);
  free(p->hr);
  free(p->touch);
  memset(p, 0, sizeof *p);
}

int dem_pairs_reserve(DemPairs *p, int64_t want) {
  if (want <= p->cap)
    return WEAR_OK;
  int64_t cap = p->cap ? p->cap : 1024;
  while (cap < want)
    cap *= 2;
  {
    int32_t *a = realloc(p->i, (size_t)cap * sizeof *a);
    if (!a)
      return WEAR_ERR_MEMORY;
    p->i = a;
    int32_t *b = realloc(p->j, (size_t)cap * sizeof *b);
    if (!b)
      return WEAR_ERR_MEMORY;
    p->j = b;
    double *h = realloc(p->ht, (size_t)cap * 3 * sizeof *h);
    if (!h)
      return WEAR_ERR_MEMORY;
    p->ht = h;
    double *hr = realloc(p->hr, (size_t)cap * 3 * sizeof *hr);
    if (!hr)
      return WEAR_ERR_MEMORY;
    p->hr = hr;
    uint8_t *t = realloc(p->touch, (size_t)cap);
    if (!t)
      return WEAR_ERR_MEMORY;
    p->touch = t;
    p->cap = cap;
  }
  return WEAR_OK;
}

static int pairs_push(DemPairs *p, int32_t i, int32_t j) {
  if (p->n == p->cap && dem_pairs_reserve(p, p->n + 1))
    return WEAR_ERR_MEMORY;
  p->i[p->n] = i;
  p->j[p->n] = j;
  p->ht[3 * p->n] = p->ht[3 * p->n + 1] = p->ht[3 * p->n + 2] = 0;
  p->hr[3 * p->n] = p->hr[3 * p->n + 1] = p->hr[3 * p->n + 2] = 0;
  p->touch[p->n] = 0;
  p->n++;
  return WEAR_OK;
}

static int maybe_pair(DemPairs *p, int32_t i, int32_t j, const double *x, const double *r,
                      const int64_t *ids, double skin) {
  double d[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
  double cut = r[i] + r[j] + skin;
  if (dem_dot(d, d) >= cut * cut)
    return WEAR_OK;
  return ids[i] < ids[j] ? pairs_push(p, i, j) : pairs_push(p, j, i);
}

int dem_pairs_build(DemPairs *p, const DemCells *c, int64_t n, const double *x,
                    const double *r, const int64_t *ids, double skin) {
  (void)n;
  p->n = 0;
  p->version++;
  return dem_pairs_build_cells(p, c, 0, c->ncells, x, r, ids, skin);
}

int dem_pairs_build_cells(DemPairs *p, const DemCells *c, int64_t cell0, int64_t cell1,
                          const double *x, const double *r, const int64_t *ids, double skin) {
  const int64_t nx = c->nc[0], ny = c->nc[1], nz = c->nc[2];
  for (int64_t cell = cell0; cell < cell1; cell++) { /* linear order: z, then y, then x */
    const int64_t cx = cell % nx, cy = (cell / nx) % ny, cz = cell / (nx * ny);
    for (int32_t i = c->head[cell]; i >= 0; i = c->next[i]) {
      for (int32_t j = c->next[i]; j >= 0; j = c->next[j])
        if (maybe_pair(p, i, j, x, r, ids, skin))
          return WEAR_ERR_MEMORY;
      for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
          for (int dx = -1; dx <= 1; dx++) {
            int64_t qx = cx + dx, qy = cy + dy, qz = cz + dz;
            if (qx < 0 || qy < 0 || qz < 0 || qx >= nx || qy >= ny || qz >= nz)
              continue;
            int64_t other = (qz * ny + qy) * nx + qx;
            if (other <= cell)
              continue;
            for (int32_t j = c->head[other]; j >= 0; j = c->next[j])
              if (maybe_pair(p, i, j, x, r, ids, skin))
                return WEAR_ERR_MEMORY;
          }
    }
  }
  return WEAR_OK;
}

int dem_cells_split(const DemCells *c, int64_t n, int nt, int64_t *cut) {
  cut[0] = 0;
  int t = 1;
  int64_t before = 0; /* particles in the cells before this one */
  for (int64_t cell = 0; cell < c->ncells && t < nt; cell++) {
    while (t < nt && before * nt >= n * t)
      cut[t++] = cell;
    for (int32_t i = c->head[cell]; i >= 0; i = c->next[i])
      before++;
  }
  while (t < nt)
    cut[t++] = c->ncells;
  cut[nt] = c->ncells;
  return WEAR_OK;
}

void dem_pairs_append(DemPairs *p, int64_t at, const DemPairs *part) {
  const size_t m = (size_t)part->n;
  if (!m)
    return;
  memcpy(p->i + at, part->i, m * sizeof *p->i);
  memcpy(p->j + at, part->j, m * sizeof *p->j);
  memcpy(p->ht + 3 * at, part->ht, 3 * m * sizeof *p->ht);
  memcpy(p->hr + 3 * at, part->hr, 3 * m * sizeof *p->hr);
  memcpy(p->touch + at, part->touch, m);
}
