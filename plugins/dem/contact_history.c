/* Contact histories keyed by particle ids, so that they survive neighbour-list rebuilds,
 * particle removal (indices shift, ids do not) and checkpoints.
 *
 * A DemHistSet is a sorted array of (a, b, c, delta_t): (id_i, id_j, 0) with id_i < id_j for
 * particle pairs (delta_t of i relative to j), (particle id, wall key, triangle) for walls and
 * surface triangles.  Lookups are binary searches. */
#include <stdlib.h>
#include <string.h>

#include "dem.h"

int dem_hist_reserve(DemHistSet *s, int64_t cap) {
  if (cap <= s->cap)
    return WEAR_OK;
  int64_t grown = s->cap ? s->cap : 256;
  while (grown < cap)
    grown *= 2;
  DemHist *h = realloc(s->h, (size_t)grown * sizeof *h);
  if (!h)
    return WEAR_ERR_MEMORY;
  s->h = h;
  s->cap = grown;
  return WEAR_OK;
}

int dem_hist_push_r(DemHistSet *s, int64_t a, int64_t b, int64_t c, const double ht[3],
                    const double hr[3]) {
  if (s->n == s->cap && dem_hist_reserve(s, s->n + 1))
    return WEAR_ERR_MEMORY;
  DemHist *h = &s->h[s->n++];
  h->a = a;
  h->b = b;
  h->c = c;
  memcpy(h->ht, ht, sizeof h->ht);
  if (hr)
    memcpy(h->hr, hr, sizeof h->hr);
  else
    h->hr[0] = h->hr[1] = h->hr[2] = 0;
  return WEAR_OK;
}

int dem_hist_push(DemHistSet *s, int64_t a, int64_t b, int64_t c, const double ht[3]) {
  return dem_hist_push_r(s, a, b, c, ht, NULL);
}

static int cmp3(int64_t a, int64_t b, int64_t c, const DemHist *y) {
  if (a != y->a)
    return a < y->a ? -1 : 1;
  if (b != y->b)
    return b < y->b ? -1 : 1;
  if (c != y->c)
    return c < y->c ? -1 : 1;
  return 0;
}

static int cmp_hist(const void *x, const void *y) {
  const DemHist *p = x;
  return cmp3(p->a, p->b, p->c, y);
}

void dem_hist_sort(DemHistSet *s) {
  if (s->n > 1)
    qsort(s->h, (size_t)s->n, sizeof *s->h, cmp_hist);
}

int64_t dem_hist_find(const DemHistSet *s, int64_t a, int64_t b, int64_t c) {
  int64_t lo = 0, hi = s->n;
  while (lo < hi) {
    int64_t mid = lo + (hi - lo) / 2;
    int r = cmp3(a, b, c, &s->h[mid]);
    if (r == 0)
      return mid;
    if (r < 0)
      hi = mid;
    else
      lo = mid + 1;
  }
  return -1;
}

int64_t dem_hist_find2(const DemHistSet *s, int64_t a, int64_t b) {
  int64_t lo = 0, hi = s->n;
  while (lo < hi) { /* first entry >= (a, b, INT64_MIN) */
    int64_t mid = lo + (hi - lo) / 2;
    if (cmp3(a, b, INT64_MIN, &s->h[mid]) <= 0)
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo < s->n && s->h[lo].a == a && s->h[lo].b == b ? lo : -1;
}

void dem_hist_free(DemHistSet *s) {
  free(s->h);
  memset(s, 0, sizeof *s);
}

int dem_hist_from_pairs(DemHistSet *s, const DemPairs *p, const int64_t *ids) {
  s->n = 0;
  for (int64_t k = 0; k < p->n; k++)
    if (p->touch[k] &&
        dem_hist_push_r(s, ids[p->i[k]], ids[p->j[k]], 0, p->ht + 3 * k, p->hr + 3 * k))
      return WEAR_ERR_MEMORY;
  dem_hist_sort(s);
  return WEAR_OK;
}

void dem_hist_to_pairs(const DemHistSet *s, DemPairs *p, const int64_t *ids) {
  if (s->n == 0)
    return;
  for (int64_t k = 0; k < p->n; k++) {
    int64_t f = dem_hist_find(s, ids[p->i[k]], ids[p->j[k]], 0);
    if (f >= 0) {
      memcpy(p->ht + 3 * k, s->h[f].ht, 3 * sizeof(double));
      memcpy(p->hr + 3 * k, s->h[f].hr, 3 * sizeof(double));
      p->touch[k] = 1;
    }
  }
}

int dem_pairs_keep(DemHistSet *keep, int32_t **start, int64_t *cap_start, const DemPairs *old,
                   int64_t n) {
  if (n + 1 > *cap_start) {
    int32_t *g = realloc(*start, (size_t)(n + 1) * sizeof *g);
    if (!g)
      return WEAR_ERR_MEMORY;
    *start = g;
    *cap_start = n + 1;
  }
  int32_t *st = *start;
  memset(st, 0, (size_t)(n + 1) * sizeof *st);
  for (int64_t k = 0; k < old->n; k++) /* counting sort of the touching pairs by i */
    if (old->touch[k])
      st[old->i[k] + 1]++;
  for (int64_t i = 0; i < n; i++)
    st[i + 1] += st[i];
  if (dem_hist_reserve(keep, st[n]))
    return WEAR_ERR_MEMORY;
  keep->n = st[n];
  for (int64_t k = 0; k < old->n; k++)
    if (old->touch[k]) {
      DemHist *h = &keep->h[st[old->i[k]]++];
      h->a = old->i[k];
      h->b = old->j[k];
      h->c = 0;
      memcpy(h->ht, old->ht + 3 * k, sizeof h->ht);
      memcpy(h->hr, old->hr + 3 * k, sizeof h->hr);
    }
  for (int64_t i = n; i > 0; i--) /* the cursors back to the starts */
    st[i] = st[i - 1];
  st[0] = 0;
  return WEAR_OK;
}

void dem_pairs_carry(DemPairs *p, const DemHistSet *keep, const int32_t *start, int64_t k0,
                     int64_t k1) {
  for (int64_t k = k0; k < k1; k++) {
    const int32_t i = p->i[k], j = p->j[k];
    for (int32_t e = start[i]; e < start[i + 1]; e++) {
      const DemHist *h = &keep->h[e];
      if (h->b != j)
        continue;
      memcpy(p->ht + 3 * k, h->ht, 3 * sizeof(double));
      memcpy(p->hr + 3 * k, h->hr, 3 * sizeof(double));
      p->touch[k] = 1;
      break;
    }
  }
}
