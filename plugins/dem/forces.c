/* The force loop: gravity, particle pairs from the neighbour list, plane walls and surface
 * triangles, with the tool's accumulators (draft force, contact count, per-triangle normal
 * force x slip, slip distance, normal impulse, contacts begun).
 *
 * Geometry of a contact: n points from body j (or the wall) into particle i, the overlap is
 * delta, the contact point sits a_i = R_i - delta/2 from the centre of i (and a_j from j); the
 * relative velocity at the contact point is v_i + w_i x (-a_i n) - v_j - w_j x (a_j n).  A wall
 * or surface is body j with infinite mass and radius (R* = R_i, m* = m_i) and its rigid-motion
 * velocity at the contact point.
 *
 * Speed (docs/dem_performance.md).  At every neighbour-list build the particles are put in
 * cell order (an internal permutation: the core's arrays and indices are left as the caller
 * has them) and the pair list is translated to that order, so that the pair pass reads and
 * writes memory that is close together whatever order the caller's particles are in.  Each
 * evaluation gathers positions and velocities into that order and scatters forces and
 * torques back, unless the caller's order is about as local already (then it works in
 * place).
 *   threads = 1: each pair adds to both particles at once, in pair order (its two torque
 *     terms summed first, then added).
 *   threads > 1 (OpenMP): the particles (cell order, always the buffers) are cut into one
 *     block per thread, each owning the pairs whose lower particle it holds; the few pairs
 *     that reach into a later block are evaluated first and stored, then every block runs its
 *     pairs in pair order on its own (see blocks_build): the serial sums, so forces and
 *     torques equal the serial ones bit for bit, for every thread count.
 *   Walls pass (plane walls and surfaces, per particle in the caller's order): threads take
 *     contiguous ranges of equal work, each with its own history buffer and a record of its
 *     tool contacts; the buffers joined in thread order are the serial push order and the
 *     records, added to the per-triangle accumulators and the draft force in that order, give
 *     the serial sums.  So the whole step is bit-identical for every thread count.  In place
 *     with one block per thread the ranges are the blocks (cut at equal pair + walls + kick
 *     work), so a thread goes from its block to its walls without a barrier.
 *   dem.c's sub-step loop holds one parallel region for a whole outer step and calls the
 *     parts (dem_forces_prepare / _team / _join, dem.h); dem_forces makes a region of its own
 *     for an evaluation outside that loop.
 *
 * Sleeping (sleep.c): the sleep flags and touched marks are indexed in the caller's order, so
 * the cell-ordered pair pass looks them up through perm.  A pair of two sleepers is skipped
 * (its contact history kept as is); a sleeper touched by a moving particle is marked (an
 * atomic write under OpenMP, see dem_sleep_touch); sleepers skip walls and surfaces. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "contact_hertz.h" /* includes dem.h */
#include "phase_timers.h"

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

/* Key order of the wall histories: (particle id, wall key, triangle). */
static inline int key_less(const DemHist *h, int64_t a, int64_t b, int64_t c) {
  return h->a != a ? h->a < a : h->b != b ? h->b < b : h->c < c;
}

/* First entry of the sorted wall histories with key >= (a, b, c).  The particles are visited
 * in the caller's order, which is nearly always increasing id, so the search gallops forward
 * from the last answer (O(1) per lookup) and starts over only when a key goes back. */
static int64_t hist_seek(const DemHistSet *H, int64_t *cursor, int64_t a, int64_t b, int64_t c) {
  int64_t lo = *cursor;
  if (lo > H->n || (lo > 0 && !key_less(&H->h[lo - 1], a, b, c)))
    lo = 0;
  int64_t hi = lo, step = 1;
  while (hi < H->n && key_less(&H->h[hi], a, b, c)) {
    lo = hi + 1;
    hi += step;
    step *= 2;
  }
  if (hi > H->n)
    hi = H->n;
  while (lo < hi) { /* first not less in [lo, hi) */
    int64_t mid = lo + (hi - lo) / 2;
    if (key_less(&H->h[mid], a, b, c))
      lo = mid + 1;
    else
      hi = mid;
  }
  *cursor = lo;
  return lo;
}

static int hist_cmp(const void *x, const void *y) {
  const DemHist *p = x, *q = y;
  return key_less(p, q->a, q->b, q->c) ? -1 : key_less(q, p->a, p->b, p->c) ? 1 : 0;
}

/* Sort this step's wall histories.  They are pushed in particle order, so they are sorted
 * already or nearly (a particle against two walls pushes keys -1 then -2): insertion sort,
 * O(n) here, with qsort as the fallback once it moves more than 4 entries per entry. */
static void hist_sort(DemHistSet *H) {
  int64_t moves = 0;
  for (int64_t k = 1; k < H->n; k++) {
    if (!key_less(&H->h[k], H->h[k - 1].a, H->h[k - 1].b, H->h[k - 1].c))
      continue;
    DemHist t = H->h[k];
    int64_t m = k;
    while (m > 0 && key_less(&t, H->h[m - 1].a, H->h[m - 1].b, H->h[m - 1].c)) {
      H->h[m] = H->h[m - 1];
      m--;
      moves++;
    }
    H->h[m] = t;
    if (moves > 4 * H->n) {
      qsort(H->h, (size_t)H->n, sizeof *H->h, hist_cmp);
      return;
    }
  }
}

/* Contact of particle i with a wall-like body at point q (velocity vq, spin wq).  wall_key
 * and tri identify the history; returns the normal force for the accumulators. */
static int wall_contact(DemState *s, const DemArrays *a, int64_t i, const double q[3],
                        double dist, const double vq[3], const double wq[3], int64_t wall_key,
                        int64_t tri, double dt_hist, DemContactOut *out, int *fresh,
                        int64_t *cursor, DemHistSet *hist_out) {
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
  const DemHistSet *H = &s->hist_w;
  int64_t h = hist_seek(H, cursor, id, wall_key, tri);
  if (h >= H->n || H->h[h].a != id || H->h[h].b != wall_key || H->h[h].c != tri)
    h = -1;
  *fresh = h < 0;
  if (h < 0 && tri >= 0) { /* carried across faces of one surface: its first entry */
    h = hist_seek(H, cursor, id, wall_key, INT64_MIN);
    if (h >= H->n || H->h[h].a != id || H->h[h].b != wall_key)
      h = -1;
  }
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
  if (dem_hist_push_r(hist_out, id, wall_key, tri, ht, hr))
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

/* A contact with the tool as the accumulators take it: recorded by the walls pass (any
 * thread) and added to the accumulators afterwards in particle order, so that every sum is
 * made in the same order whatever the thread count. */
typedef struct DemToolHit {
  int32_t tri, fresh;
  double fn;   /* N: normal force, >= 0 */
  double vt;   /* m/s: slip speed */
  double F[3]; /* N: the force on the particle (its force after the contact less before) */
} DemToolHit;

/* What the walls pass of one range of particles writes. */
typedef struct DemWallBuf {
  DemHistSet hist; /* this step's wall and surface histories, in particle order */
  DemToolHit *hits;
  int64_t nhits, cap_hits;
  int err;         /* the range's error (out of memory), read by the join */
  /* each thread writes its buffer's counts at every contact: a cache line between two
   * buffers, so that no two threads write the same line (false sharing) */
  char pad[64];
} DemWallBuf;

/* Particles in cell order and the pair list in that order. */
typedef struct DemFast {
  uint64_t version;      /* the pair list's version this was built for */
  int64_t n, cap_n, cap_p, npairs;
  int32_t *perm;         /* internal index -> caller's index */
  int32_t *inv;          /* caller's index -> internal index */
  int in_place;          /* 1: the caller's order is as local as the cell order: no copies */
  /* the arrays the pair pass works on: the caller's (in place) or the buffers below */
  double *x, *v, *w, *f, *t; /* 3 per particle */
  const double *r, *m;
  const int32_t *mat;
  double *bx, *bv, *bw, *bf, *bt, *br, *bm; /* buffers in cell order */
  int32_t *bmat;
  int32_t *pi, *pj;      /* pairs in internal indices */
  /* threads > 1: blocks of particles in cell order, the pairs across blocks */
  int built_threads;     /* s->threads this was built for */
  int blocks;            /* 0: the pair list is not in block form (the serial pass is used) */
  int nblk;              /* the blocks (= threads) */
  int64_t *bp, *bk;      /* nblk + 1: first particle, first pair of each block */
  int64_t ncross, cap_cross;
  int64_t *cross;        /* the pairs whose upper particle lies in a later block, pair order */
  int32_t *cross_of;     /* per pair: its index in cross, or -1 */
  double *pf;            /* 9 per cross pair: force on i, torque on i, torque on j */
  uint8_t *pvalid;       /* per cross pair: 1 when it touched (its forces are in pf) */
  int32_t *cs;           /* n + 1: start of each particle's incoming cross entries */
  int32_t *ce;           /* cross index + 1, negated where the particle is the pair's j */
  int32_t *ord;          /* scratch of the pair sort (in place) */
  void *scratch;
  int64_t cap_ord;
  DemWallBuf *wb;        /* per thread (1 when serial): wall histories and tool hits */
  int nwb;
  int used;              /* the buffers the last walls pass filled (the team's size) */
  double *wcost;         /* n + 1: running sum of each particle's wall work (threads > 1) */
  uint64_t wcost_version;
  /* Measured re-balance (in place, aligned): each thread's CPU time on its own range (block
   * pairs, walls, both kicks, drift) since the blocks were cut, 8 doubles apart (a cache line
   * each), and the cut they were measured on; blocks_build cuts the next blocks at equal
   * measured cost (dem_forces_range_begin / _end, blocks_measured). */
  double *tcost;         /* 8 per thread */
  int64_t *tcost_bp;     /* nblk + 1: the blocks the times belong to */
  int tcost_nblk;        /* 0: no measurement */
  double *ccost;         /* n + 1: scratch, running estimated cost */
  int64_t cap_ccost;
} DemFast;

void dem_forces_free(DemState *s) {
  DemFast *F = s->fast;
  if (!F)
    return;
  free(F->perm);
  free(F->inv);
  free(F->bx);
  free(F->bv);
  free(F->bw);
  free(F->bf);
  free(F->bt);
  free(F->br);
  free(F->bm);
  free(F->bmat);
  free(F->pi);
  free(F->pj);
  free(F->bp);
  free(F->bk);
  free(F->cross);
  free(F->cross_of);
  free(F->pf);
  free(F->pvalid);
  free(F->cs);
  free(F->ce);
  free(F->ord);
  free(F->scratch);
  for (int t = 0; t < F->nwb; t++) {
    dem_hist_free(&F->wb[t].hist);
    free(F->wb[t].hits);
  }
  free(F->wb);
  free(F->wcost);
  free(F->tcost);
  free(F->tcost_bp);
  free(F->ccost);
  free(F);
  s->fast = NULL;
}

static int grow(void **p, int64_t count, size_t size) {
  void *g = realloc(*p, (size_t)(count > 0 ? count : 1) * size);
  if (!g)
    return WEAR_ERR_MEMORY;
  *p = g;
  return WEAR_OK;
}

/* The running estimated cost ccost (n + 1) scaled, old block by old block, by the CPU time
 * measured on it per unit of estimate (the blocks the times were measured on; the particles
 * keep their indices across a rebuild in place, so the old cut still names the same
 * particles).  The estimate gets the shape within a block right (pairs, walls), the times its
 * level: contacts against distance tests, the tool's contacts, cache effects.  A scale is
 * kept within 1/2 and 2 of the mean, so that one odd measurement cannot throw the cut far
 * off; with no measurement, or blocks of another count, nothing changes.  The cut decides
 * only which thread does what: results are the same for every cut. */
static void blocks_measured(DemFast *F, int64_t n) {
  const int nb = F->tcost_nblk;
  if (nb < 2 || !F->tcost || F->tcost_bp[nb] != n)
    return;
  double scale[256], tsum = 0, esum = 0;
  if (nb > 256)
    return;
  for (int b = 0; b < nb; b++) {
    const double e = F->ccost[F->tcost_bp[b + 1]] - F->ccost[F->tcost_bp[b]];
    const double t = F->tcost[8 * b];
    if (!(e > 0) || !(t > 0))
      return; /* an empty block or no time: keep the estimate */
    scale[b] = t / e;
    tsum += t;
    esum += e;
  }
  const double mean = tsum / esum;
  for (int b = 0; b < nb; b++)
    scale[b] = fmin(fmax(scale[b] / mean, 0.5), 2.0);
  double run = 0, last = 0;
  int b = 0;
  for (int64_t i = 0; i <= n; i++) { /* ccost[i] becomes the scaled running sum */
    while (b < nb - 1 && i > F->tcost_bp[b + 1])
      b++;
    const double c = F->ccost[i];
    run += scale[b] * (c - last);
    last = c;
    F->ccost[i] = run;
  }
}

/* threads > 1: the pairs in blocks.  In cell order a pair's lower particle is the one whose
 * cell the pair build was scanning, and the pairs come in the order of their lower particle.
 * Cut the particles into nblk ranges of about equal pair counts; block b owns the pairs whose
 * lower particle is in its range, a contiguous range of pairs.  A particle of block b takes
 * part only in pairs of blocks <= b, and those of earlier blocks come first in pair order, so
 * its serial sum is: gravity, its cross pairs from earlier blocks in pair order, then block
 * b's pairs in pair order.  The cross pairs (upper particle in a later block: a few per cent)
 * are evaluated first (any thread) and stored; then each block, on its own thread, starts its
 * particles from gravity and their incoming cross pairs and runs its pairs in order, which
 * gives the serial sums bit for bit whatever the thread count. */
static int blocks_build(DemState *s, DemFast *F) {
  const int64_t n = F->n, np = F->npairs;
  const int nb = s->threads;
  for (int64_t k = 1; k < np; k++) { /* the order this relies on (no cells: identity order) */
    int32_t a0 = F->pi[k - 1] < F->pj[k - 1] ? F->pi[k - 1] : F->pj[k - 1];
    int32_t a1 = F->pi[k] < F->pj[k] ? F->pi[k] : F->pj[k];
    if (a1 < a0)
      return WEAR_OK; /* not in block form: the serial pass */
  }
  if (grow((void **)&F->bp, nb + 1, sizeof *F->bp) || grow((void **)&F->bk, nb + 1, sizeof *F->bk) ||
      grow((void **)&F->cross_of, np, sizeof *F->cross_of))
    return WEAR_ERR_MEMORY;
  F->nblk = nb;
  F->bp[0] = 0;
  F->bk[0] = 0;
  if (F->in_place && F->wcost) {
    /* In place the blocks are also the threads' ranges of the walls pass and the kicks
     * (dem_forces_range): cut at equal work, in units of a pair-list entry (distance test and,
     * for the half that touch, the contact): a plane test or a kick and drift a quarter, a
     * surface candidate (closest point on a triangle, four plane tests by wall_cost) one;
     * then scaled per old block by the time measured on it (blocks_measured). */
    if (n + 1 > F->cap_ccost) {
      if (grow((void **)&F->ccost, n + 1, sizeof *F->ccost))
        return WEAR_ERR_MEMORY;
      F->cap_ccost = n + 1;
    }
    int64_t k = 0;
    for (int64_t i = 0; i <= n; i++) {
      while (k < np && (F->pi[k] < F->pj[k] ? F->pi[k] : F->pj[k]) < i)
        k++; /* k: the pairs whose lower particle is before i */
      F->ccost[i] = (double)k + 0.25 * (F->wcost[i] + (double)i);
    }
    blocks_measured(F, n);
    const double total = F->ccost[n];
    int b = 1;
    for (int64_t i = 0; i < n && b < nb; i++)
      while (b < nb && F->ccost[i] >= total * b / nb)
        F->bp[b++] = i;
    while (b < nb)
      F->bp[b++] = n;
    if (grow((void **)&F->tcost, 8 * (int64_t)nb, sizeof *F->tcost) ||
        grow((void **)&F->tcost_bp, nb + 1, sizeof *F->tcost_bp))
      return WEAR_ERR_MEMORY;
    memset(F->tcost, 0, (size_t)(8 * nb) * sizeof *F->tcost);
    memcpy(F->tcost_bp, F->bp, (size_t)(nb + 1) * sizeof *F->bp);
    F->tcost_nblk = nb;
  } else {
    F->tcost_nblk = 0;
    for (int b = 1; b < nb; b++) { /* boundaries at the lower particle of pair b np / nb */
      int64_t kt = np * b / nb;
      int64_t pb = np > 0 ? (F->pi[kt] < F->pj[kt] ? F->pi[kt] : F->pj[kt]) : n * b / nb;
      F->bp[b] = pb < F->bp[b - 1] ? F->bp[b - 1] : pb;
    }
  }
  F->bp[nb] = n;
  for (int b = 1; b < nb; b++) { /* bk[b]: the first pair whose lower particle is >= bp[b] */
    int64_t lo = F->bk[b - 1], hi = np;
    while (lo < hi) {
      int64_t mid = lo + (hi - lo) / 2;
      if ((F->pi[mid] < F->pj[mid] ? F->pi[mid] : F->pj[mid]) < F->bp[b])
        lo = mid + 1;
      else
        hi = mid;
    }
    F->bk[b] = lo;
  }
  F->bk[nb] = np;
  /* the cross pairs, and each particle's incoming ones (counting sort: pair order) */
  int64_t nc = 0;
  for (int b = 0; b < nb; b++)
    for (int64_t k = F->bk[b]; k < F->bk[b + 1]; k++) {
      int32_t hi = F->pi[k] > F->pj[k] ? F->pi[k] : F->pj[k];
      F->cross_of[k] = hi >= F->bp[b + 1] ? (int32_t)nc++ : -1;
    }
  if (nc > F->cap_cross) {
    if (grow((void **)&F->cross, nc, sizeof *F->cross) ||
        grow((void **)&F->pf, 9 * nc, sizeof *F->pf) ||
        grow((void **)&F->pvalid, nc, sizeof *F->pvalid) ||
        grow((void **)&F->ce, nc, sizeof *F->ce))
      return WEAR_ERR_MEMORY;
    F->cap_cross = nc;
  }
  F->ncross = nc;
  memset(F->cs, 0, (size_t)(n + 1) * sizeof *F->cs);
  for (int64_t k = 0; k < np; k++)
    if (F->cross_of[k] >= 0) {
      F->cross[F->cross_of[k]] = k;
      F->cs[(F->pi[k] > F->pj[k] ? F->pi[k] : F->pj[k]) + 1]++;
    }
  for (int64_t i = 0; i < n; i++)
    F->cs[i + 1] += F->cs[i];
  for (int64_t c = 0; c < nc; c++) {
    const int64_t k = F->cross[c];
    const int upper_is_i = F->pi[k] > F->pj[k];
    const int32_t hi = upper_is_i ? F->pi[k] : F->pj[k];
    F->ce[F->cs[hi]++] = upper_is_i ? (int32_t)(c + 1) : (int32_t)(-(c + 1));
  }
  for (int64_t i = n; i > 0; i--)
    F->cs[i] = F->cs[i - 1];
  F->cs[0] = 0;
  F->blocks = 1;
  return WEAR_OK;
}

/* In place (the caller's order): the pair list and its histories put in the order of the
 * pairs' lower particle, by a stable counting sort, which is the order the threaded blocks
 * need (in cell order the pairs come that way already).  Done for every thread count, so that
 * all of them sum in the same order.  The pair list's order is free: the histories are carried
 * across rebuilds and checkpoints by particle id. */
static int pairs_by_lower(DemFast *F, DemPairs *P, int64_t n) {
  const int64_t np = P->n;
  if (np < 2)
    return WEAR_OK;
  if (np > F->cap_ord) {
    if (grow((void **)&F->ord, np, sizeof *F->ord) || grow(&F->scratch, np, 3 * sizeof(double)))
      return WEAR_ERR_MEMORY;
    F->cap_ord = np;
  }
  int32_t *cnt = F->cs; /* n + 1, free until the blocks are built */
  memset(cnt, 0, (size_t)(n + 1) * sizeof *cnt);
  for (int64_t k = 0; k < np; k++)
    cnt[(P->i[k] < P->j[k] ? P->i[k] : P->j[k]) + 1]++;
  for (int64_t i = 0; i < n; i++)
    cnt[i + 1] += cnt[i];
  for (int64_t k = 0; k < np; k++)
    F->ord[cnt[P->i[k] < P->j[k] ? P->i[k] : P->j[k]]++] = (int32_t)k;
  int32_t *si = F->scratch;
  for (int64_t k = 0; k < np; k++)
    si[k] = P->i[F->ord[k]];
  memcpy(P->i, si, (size_t)np * sizeof *si);
  for (int64_t k = 0; k < np; k++)
    si[k] = P->j[F->ord[k]];
  memcpy(P->j, si, (size_t)np * sizeof *si);
  uint8_t *su = F->scratch;
  for (int64_t k = 0; k < np; k++)
    su[k] = P->touch[F->ord[k]];
  memcpy(P->touch, su, (size_t)np);
  double *sd = F->scratch;
  double *h[2] = {P->ht, P->hr};
  for (int q = 0; q < 2; q++) {
    for (int64_t k = 0; k < np; k++)
      memcpy(sd + 3 * k, h[q] + 3 * (int64_t)F->ord[k], 3 * sizeof(double));
    memcpy(h[q], sd, (size_t)np * 3 * sizeof(double));
  }
  return WEAR_OK;
}

static int wall_cost(DemState *s, const DemArrays *a, DemFast *F);

/* After a neighbour-list build: the cell order, the constant per-particle data in it, the
 * pair list in internal indices and (threads > 1) each particle's pair entries. */
static int fast_build(DemState *s, const DemArrays *a) {
  if (!s->fast && !(s->fast = calloc(1, sizeof *s->fast)))
    return WEAR_ERR_MEMORY;
  DemFast *F = s->fast;
  const int64_t n = a->n;
  if (n > F->cap_n) {
    if (grow((void **)&F->perm, n, sizeof *F->perm) || grow((void **)&F->inv, n, sizeof *F->inv) ||
        grow((void **)&F->bx, 3 * n, sizeof *F->bx) ||
        grow((void **)&F->bv, 3 * n, sizeof *F->bv) ||
        grow((void **)&F->bw, 3 * n, sizeof *F->bw) ||
        grow((void **)&F->bf, 3 * n, sizeof *F->bf) ||
        grow((void **)&F->bt, 3 * n, sizeof *F->bt) || grow((void **)&F->br, n, sizeof *F->br) ||
        grow((void **)&F->bm, n, sizeof *F->bm) || grow((void **)&F->bmat, n, sizeof *F->bmat) ||
        grow((void **)&F->cs, n + 1, sizeof *F->cs))
      return WEAR_ERR_MEMORY;
    F->cap_n = n;
  }
  F->n = n;
  /* cell order: the cells' lists as the pair build walked them */
  const DemCells *c = &s->cells;
  int64_t k = 0;
  if (c->head && n > 0 && c->cap_n >= n)
    for (int64_t cell = 0; cell < c->ncells; cell++)
      for (int32_t i = c->head[cell]; i >= 0; i = c->next[i])
        F->perm[k++] = i;
  if (k != n) /* no cells (no particles): identity */
    for (k = 0; k < n; k++)
      F->perm[k] = (int32_t)k;
  for (k = 0; k < n; k++)
    F->inv[F->perm[k]] = (int32_t)k;
  const DemPairs *P = &s->pairs;
  /* Locality: the mean index distance of the pairs in the caller's order against the cell
   * order.  A caller whose particles are spatially sorted already (a bed written by a code
   * that sorts, or one inserted layer by layer) is worked on in place, which saves the
   * gather and scatter; any other order goes through the buffers. */
  double far_caller = 0, far_cells = 0;
  for (k = 0; k < P->n; k++) {
    far_caller += fabs((double)P->i[k] - (double)P->j[k]);
    far_cells += fabs((double)F->inv[P->i[k]] - (double)F->inv[P->j[k]]);
  }
  F->in_place = far_caller <= 1.5 * far_cells;
  if (F->in_place) {
    for (k = 0; k < n; k++)
      F->perm[k] = F->inv[k] = (int32_t)k;
    if (pairs_by_lower(F, &s->pairs, n))
      return WEAR_ERR_MEMORY;
  }
  for (k = 0; k < n; k++) {
    const int32_t i = F->perm[k];
    F->br[k] = a->r[i];
    F->bm[k] = a->m[i];
    F->bmat[k] = a->mat[i];
  }
  if (P->n > F->cap_p) {
    if (grow((void **)&F->pi, P->n, sizeof *F->pi) || grow((void **)&F->pj, P->n, sizeof *F->pj))
      return WEAR_ERR_MEMORY;
    F->cap_p = P->n;
  }
  F->npairs = P->n;
  for (k = 0; k < P->n; k++) {
    F->pi[k] = F->inv[P->i[k]];
    F->pj[k] = F->inv[P->j[k]];
  }
  F->blocks = 0;
  if (s->threads > 1 && (wall_cost(s, a, F) || blocks_build(s, F)))
    return WEAR_ERR_MEMORY;
  F->version = P->version;
  F->built_threads = s->threads;
  return WEAR_OK;
}

/* One particle pair: the force on i (-F on j) and the torques added to ti and tj.  Returns 0
 * when the pair does not touch (its history is cleared). */
static inline int pair_force(const DemState *s, const DemFast *F, DemPairs *P, int64_t k,
                             double dt_hist, double Fo[3], double *ti, double *tj) {
  const int32_t i = F->pi[k], j = F->pj[k];
  const double *xi = F->x + 3 * i, *xj = F->x + 3 * j;
  const double d[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
  const double ri = F->r[i], rj = F->r[j], sum = ri + rj;
  const double d2 = dem_dot(d, d);
  if (d2 >= sum * sum) {
    if (P->touch[k]) {
      P->touch[k] = 0;
      P->ht[3 * k] = P->ht[3 * k + 1] = P->ht[3 * k + 2] = 0;
      P->hr[3 * k] = P->hr[3 * k + 1] = P->hr[3 * k + 2] = 0;
    }
    return 0;
  }
  P->touch[k] = 1;
  const double dist = sqrt(d2), inv = 1.0 / dist;
  const double nv[3] = {d[0] * inv, d[1] * inv, d[2] * inv};
  const double delta = sum - dist;
  const double ai = ri - 0.5 * delta, aj = rj - 0.5 * delta;
  const double *wi = F->w + 3 * i, *wj = F->w + 3 * j;
  const double rci[3] = {-ai * nv[0], -ai * nv[1], -ai * nv[2]};
  const double rcj[3] = {aj * nv[0], aj * nv[1], aj * nv[2]};
  double ui[3], uj[3];
  dem_cross(wi, rci, ui);
  dem_cross(wj, rcj, uj);
  double vc[3];
  for (int c = 0; c < 3; c++)
    vc[c] = F->v[3 * i + c] + ui[c] - F->v[3 * j + c] - uj[c];
  const double rstar = ri * rj / sum;
  const double mstar = F->m[i] * F->m[j] / (F->m[i] + F->m[j]);
  const DemPair *pp = &s->pair[F->mat[i] * (s->nmat + 1) + F->mat[j]];
  DemContactOut o;
  dem_hertz_inline(&s->model, pp, delta, rstar, mstar, nv, vc, dt_hist, P->ht + 3 * k, &o, 0);
  for (int c = 0; c < 3; c++)
    Fo[c] = o.fn * nv[c] + o.ft[c];
  /* torques: r_ci x F_t on i, r_cj x (-F_t) on j; both are -a n x F_t */
  double nxf[3];
  dem_cross(nv, o.ft, nxf);
  add3(ti, nxf, -ai);
  add3(tj, nxf, -aj);
  if (s->model.rolling == DEM_ROLL_EPSD) {
    double ir = 0;
    if (s->model.roll_damping > 0) { /* I_i + m_i R_i^2 = 7/5 m_i R_i^2 per body, in series */
      double ki = 1.4 * F->m[i] * ri * ri, kj = 1.4 * F->m[j] * rj * rj;
      ir = ki * kj / (ki + kj);
    }
    dem_rolling_epsd(&s->model, pp->mur, o.fn_el, o.st, rstar, ir, nv, wi, wj, dt_hist,
                     P->hr + 3 * k, ti, tj);
  } else if (s->model.rolling != DEM_ROLL_NONE)
    dem_rolling(s->model.rolling, pp->mur, o.fn_el, ai, aj, rstar, wi, wj, ti, tj);
  return 1;
}

/* Sleep flags of a pair (caller's order, through perm): 2 both asleep, 1 one of them
 * (marks the sleeper when the other moves fast enough and they touch), 0 none. */
static inline int pair_sleep(const uint8_t *asleep, const DemFast *F, int32_t i, int32_t j) {
  return asleep[F->perm[i]] + asleep[F->perm[j]];
}

static void pairs_serial(DemState *s, const DemArrays *a, DemFast *F, double dt_hist) {
  DemPairs *P = &s->pairs;
  const uint8_t *asleep = s->sleep.n ? s->sleep.flag : NULL;
  for (int64_t k = 0; k < F->npairs; k++) {
    const int32_t i = F->pi[k], j = F->pj[k];
    const int sl = asleep ? pair_sleep(asleep, F, i, j) : 0;
    if (sl == 2) /* two sleepers: frozen, their contact kept as is */
      continue;
    double Fo[3], t2[6] = {0, 0, 0, 0, 0, 0};
    if (!pair_force(s, F, P, k, dt_hist, Fo, t2, t2 + 3))
      continue;
    if (sl) /* a moving particle touching a sleeper wakes it */
      dem_sleep_touch(s, a, F->perm[i], F->perm[j]);
    /* a pair's torque terms summed first, then added: the sums of the threaded pass */
    add3(F->f + 3 * i, Fo, 1.0);
    add3(F->f + 3 * j, Fo, -1.0);
    add3(F->t + 3 * i, t2, 1.0);
    add3(F->t + 3 * j, t2 + 3, 1.0);
  }
}

/* Block b of the pair pass (threads > 1): its particles from gravity and their incoming
 * cross pairs, then its pairs in pair order; the sums scattered back unless in place. */
static void block_pairs(DemState *s, const DemArrays *a, DemFast *F, int b, double dt_hist) {
  DemPairs *P = &s->pairs;
  const double *pf = F->pf;
  const uint8_t *asleep = s->sleep.n ? s->sleep.flag : NULL;
  const int32_t *perm = F->perm;
  const double g[3] = {s->g[0], s->g[1], s->g[2]};
  const int64_t ng = F->in_place ? 0 : F->n;
  const int64_t p0 = F->bp[b], p1 = F->bp[b + 1];
  for (int64_t i = p0; i < p1; i++) { /* gravity, then the cross pairs from below */
    double *fi = F->f + 3 * i, *ti = F->t + 3 * i;
    for (int c = 0; c < 3; c++) {
      fi[c] = F->m[i] * g[c];
      ti[c] = 0;
    }
    for (int32_t e = F->cs[i]; e < F->cs[i + 1]; e++) {
      const int32_t c = F->ce[e];
      const int64_t q = c > 0 ? c - 1 : -c - 1;
      if (!F->pvalid[q])
        continue;
      add3(fi, pf + 9 * q, c > 0 ? 1.0 : -1.0);
      add3(ti, pf + 9 * q + (c > 0 ? 3 : 6), 1.0);
    }
  }
  for (int64_t k = F->bk[b]; k < F->bk[b + 1]; k++) { /* the block's pairs, in order */
    const int32_t i = F->pi[k], j = F->pj[k];
    const int32_t c = F->cross_of[k];
    if (c >= 0) { /* evaluated above: its lower particle's share */
      if (!F->pvalid[c])
        continue;
      const double *q = pf + 9 * (int64_t)c;
      if (i < j) {
        add3(F->f + 3 * i, q, 1.0);
        add3(F->t + 3 * i, q + 3, 1.0);
      } else {
        add3(F->f + 3 * j, q, -1.0);
        add3(F->t + 3 * j, q + 6, 1.0);
      }
      continue;
    }
    const int sl = asleep ? pair_sleep(asleep, F, i, j) : 0;
    if (sl == 2) /* two sleepers: frozen, their contact kept as is */
      continue;
    double Fo[3], t2[6] = {0, 0, 0, 0, 0, 0};
    if (!pair_force(s, F, P, k, dt_hist, Fo, t2, t2 + 3))
      continue;
    if (sl)
      dem_sleep_touch(s, a, perm[i], perm[j]);
    add3(F->f + 3 * i, Fo, 1.0);
    add3(F->f + 3 * j, Fo, -1.0);
    add3(F->t + 3 * i, t2, 1.0);
    add3(F->t + 3 * j, t2 + 3, 1.0);
  }
  for (int64_t i = p0; i < p1 && ng; i++) { /* scatter: the block's sums are complete */
    const int64_t o = 3 * (int64_t)perm[i];
    for (int c = 0; c < 3; c++) {
      a->f[o + c] = F->f[3 * i + c];
      a->t[o + c] = F->t[3 * i + c];
    }
  }
}

/* threads > 1 (blocks_build), called by every thread t of the team: the gather (unless in
 * place: a barrier), the cross pairs (a barrier), then the blocks.  Aligned (in place, one
 * block per thread): thread t runs block t and returns without a barrier, its particles' pair
 * sums complete; else the blocks are shared out and the loop ends with a barrier. */
static void pairs_team(DemState *s, const DemArrays *a, DemFast *F, double dt_hist, int aligned,
                       int t) {
  DemPairs *P = &s->pairs;
  const int64_t nc = F->ncross;
  double *pf = F->pf;
  const uint8_t *asleep = s->sleep.n ? s->sleep.flag : NULL;
  const int32_t *perm = F->perm;
  const int64_t ng = F->in_place ? 0 : F->n; /* in place: no gather, no scatter */
  if (ng) { /* the same for every thread: all or none meet the loop's barrier */
#pragma omp for schedule(static)
    for (int64_t k = 0; k < ng; k++) {
      const int32_t i = perm[k];
      for (int c = 0; c < 3; c++) {
        F->x[3 * k + c] = a->x[3 * i + c];
        F->v[3 * k + c] = a->v[3 * i + c];
        F->w[3 * k + c] = a->w[3 * i + c];
      }
    }
    DEM_PT_SYNC();
  }
  DEM_PT(DEM_PT_CROSS);
  /* Each cross pair writes only its own slots (pf, pvalid, its history), so any schedule
   * gives the same numbers.  Dynamic, in chunks: a thread that comes late (the one that did
   * the join before, dem.c) takes fewer, and cross pairs of unequal cost (touching or not)
   * are shared out; a static half each cost up to 2x on one thread (phase timers). */
#pragma omp for schedule(dynamic, 32) nowait
  for (int64_t c = 0; c < nc; c++) {
    const int64_t k = F->cross[c];
    const int sl = asleep ? pair_sleep(asleep, F, F->pi[k], F->pj[k]) : 0;
    double t2[6] = {0, 0, 0, 0, 0, 0};
    F->pvalid[c] = sl != 2 && pair_force(s, F, P, k, dt_hist, pf + 9 * c, t2, t2 + 3);
    if (F->pvalid[c]) {
      memcpy(pf + 9 * c + 3, t2, sizeof t2);
      if (sl) /* touched marks: atomic writes (dem_sleep_touch) */
        dem_sleep_touch(s, a, perm[F->pi[k]], perm[F->pj[k]]);
    }
  }
  DEM_PT(DEM_PT_WAIT2);
#pragma omp barrier
  DEM_PT_SYNC();
  DEM_PT(DEM_PT_BLOCK);
  if (aligned) {
    dem_forces_range_begin(s, t, F->nblk); /* ended after the kick (dem.c) */
    block_pairs(s, a, F, t, dt_hist);
    return;
  }
#pragma omp for schedule(static, 1)
  for (int b = 0; b < F->nblk; b++)
    block_pairs(s, a, F, b, dt_hist);
  DEM_PT_SYNC();
}

/* Plane walls of particle i (caller's index); histories into hist_out. */
static int planes_of(DemState *s, const DemArrays *a, int64_t i, double dt_hist,
                     int64_t *cursor, DemHistSet *hist_out) {
  static const double zero[3] = {0, 0, 0};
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
    if (wall_contact(s, a, i, q, fabs(h), zero, zero, -1 - (int64_t)w, -1, dt_hist, &o, &fresh,
                     cursor, hist_out))
      return WEAR_ERR_MEMORY;
  }
  return WEAR_OK;
}

/* The surfaces of particle i (caller's index): its contacts with the triangles of every
 * surface, histories into the buffer's, the tool's contacts recorded there (accumulate). */
static int surfaces_of(DemState *s, const DemArrays *a, int64_t i, double dt_hist,
                       int accumulate, int64_t *cursor, DemWallBuf *B) {
  const double *p = a->x + 3 * i;
  DemMeshHit hits[DEM_MAX_HITS];
  int nh = dem_mesh_hits(s->surfs, &s->mc, i, p, a->r[i], hits, DEM_MAX_HITS);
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
    if (wall_contact(s, a, i, hits[k].q, hits[k].dist, vq, S->w, hits[k].surf, hits[k].tri,
                     dt_hist, &o, &fresh, cursor, &B->hist))
      return WEAR_ERR_MEMORY;
    if (!accumulate || hits[k].surf != s->tool)
      continue;
    if (B->nhits == B->cap_hits) {
      int64_t cap = B->cap_hits ? 2 * B->cap_hits : 256;
      DemToolHit *g = realloc(B->hits, (size_t)cap * sizeof *g);
      if (!g)
        return WEAR_ERR_MEMORY;
      B->hits = g;
      B->cap_hits = cap;
    }
    DemToolHit *h = &B->hits[B->nhits++];
    h->tri = hits[k].tri;
    h->fresh = fresh;
    h->fn = o.fn > 0 ? o.fn : 0;
    h->vt = o.vt_mag;
    for (int m = 0; m < 3; m++)
      h->F[m] = a->f[3 * i + m] - f_before[m];
  }
  return WEAR_OK;
}

/* Plane walls and surfaces of the particles [i0, i1) (caller's order) into buffer B. */
static int walls_range(DemState *s, const DemArrays *a, int64_t i0, int64_t i1, double dt_hist,
                       int accumulate, DemWallBuf *B) {
  const uint8_t *asleep = s->sleep.n ? s->sleep.flag : NULL;
  int64_t cursor = 0;
  for (int64_t i = i0; i < i1; i++) {
    if (asleep && asleep[i]) /* a sleeper feels nothing (it is held in place) */
      continue;
    if (s->nplanes && planes_of(s, a, i, dt_hist, &cursor, &B->hist))
      return WEAR_ERR_MEMORY;
    if (s->nsurf && s->mc.start[i] != s->mc.start[i + 1]) {
      const double t_surf = DEM_PT_NOW();
      if (surfaces_of(s, a, i, dt_hist, accumulate, &cursor, B))
        return WEAR_ERR_MEMORY;
      DEM_PT_SURF_ADD(DEM_PT_NOW() - t_surf);
    }
  }
  return WEAR_OK;
}

static int wall_bufs(DemFast *F, int T) {
  if (F->nwb >= T)
    return WEAR_OK;
  DemWallBuf *g = realloc(F->wb, (size_t)T * sizeof *g);
  if (!g)
    return WEAR_ERR_MEMORY;
  memset(g + F->nwb, 0, (size_t)(T - F->nwb) * sizeof *g);
  F->wb = g;
  F->nwb = T;
  return WEAR_OK;
}

/* The particles' share of the walls pass, as a running sum (one per plane, four per surface
 * candidate: a closest-point test costs about four plane tests), so that the threads get
 * equal work where the tool's candidates crowd into a few particles.  Made again after each
 * neighbour-list build (the candidates change only then). */
static int wall_cost(DemState *s, const DemArrays *a, DemFast *F) {
  if (F->wcost && F->wcost_version == s->pairs.version)
    return WEAR_OK;
  if (grow((void **)&F->wcost, a->n + 1, sizeof *F->wcost))
    return WEAR_ERR_MEMORY;
  F->wcost[0] = 0;
  for (int64_t i = 0; i < a->n; i++)
    F->wcost[i + 1] = F->wcost[i] + (double)s->nplanes +
                      (s->nsurf ? 4.0 * (double)(s->mc.start[i + 1] - s->mc.start[i]) : 0.0);
  F->wcost_version = s->pairs.version;
  return WEAR_OK;
}

/* First particle of thread t's range: the ranges split the running cost in nt equal parts
 * (contiguous, in particle order, so the buffers joined in thread order are the serial
 * push order). */
static int64_t range_start(const DemFast *F, int64_t n, int t, int nt) {
  if (t <= 0)
    return 0;
  if (t >= nt)
    return n;
  const double goal = F->wcost[n] * (double)t / (double)nt;
  int64_t lo = 0, hi = n; /* first i with wcost[i] >= goal */
  while (lo < hi) {
    int64_t mid = lo + (hi - lo) / 2;
    if (F->wcost[mid] < goal)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

/* The tool's contacts of the last walls pass in particle order (the buffers of the `used`
 * ranges in thread order): the accumulators' sums of a serial loop. */
static void tool_accumulate(DemState *s, const DemFast *F, int used, double dt_acc) {
  int64_t tool_contacts = 0;
  double tool_force[3] = {0, 0, 0};
  for (int t = 0; t < used; t++)
    for (int64_t k = 0; k < F->wb[t].nhits; k++) {
      const DemToolHit *h = &F->wb[t].hits[k];
      tool_contacts++;
      for (int m = 0; m < 3; m++)
        tool_force[m] -= h->F[m];
      if (!s->accum_on)
        continue;
      const int32_t tri = h->tri;
      s->acc.slip_force[tri] += h->fn * h->vt * dt_acc;
      s->acc.slip[tri] += h->vt * dt_acc;
      s->acc.impulse[tri] += h->fn * dt_acc;
      if (h->fresh)
        s->acc.count[tri] += 1;
      if (s->acc.tri_impulse) /* contact_force: the force on the triangle, x dt */
        for (int m = 0; m < 3; m++)
          s->acc.tri_impulse[3 * tri + m] -= h->F[m] * dt_acc;
    }
  add3(s->acc.force, tool_force, 1.0);
  s->acc.contacts += (double)tool_contacts;
  s->acc.ncontacts_now = tool_contacts;
  memcpy(s->acc.tool_force_now, tool_force, sizeof tool_force);
}

/* This step's wall contacts (hist_wn) become the history of the next, sorted. */
static void walls_swap(DemState *s) {
  DemHistSet tmp = s->hist_w;
  s->hist_w = s->hist_wn;
  s->hist_wn = tmp;
  hist_sort(&s->hist_w);
}

/* The walls pass with one thread: straight into this step's histories. */
static int walls_serial(DemState *s, const DemArrays *a, double dt_hist, int accumulate) {
  DemFast *F = s->fast;
  DemHistSet keep = F->wb[0].hist;
  F->wb[0].hist = s->hist_wn;
  F->wb[0].hist.n = 0;
  F->wb[0].nhits = 0;
  int err = walls_range(s, a, 0, a->n, dt_hist, accumulate, &F->wb[0]);
  s->hist_wn = F->wb[0].hist;
  F->wb[0].hist = keep;
  F->used = 1;
  return err;
}

/* Aligned: the blocks are the threads' ranges of every per-particle phase (the caller's
 * order is the cell order, one block per thread). */
static int team_aligned(const DemFast *F, int nt) {
  return F->blocks && F->in_place && nt == F->nblk;
}

/* The calling thread's CPU time (the work it did, whatever else the machine runs). */
static double thread_cpu(void) {
  struct timespec ts;
#ifdef CLOCK_THREAD_CPUTIME_ID
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0)
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int measuring(const DemFast *F, int nt) {
  return team_aligned(F, nt) && F->tcost_nblk == nt;
}

void dem_forces_range_begin(DemState *s, int t, int nt) {
  DemFast *F = s->fast;
  if (measuring(F, nt))
    F->tcost[8 * t + 1] = thread_cpu();
}

void dem_forces_range_end(DemState *s, int t, int nt) {
  DemFast *F = s->fast;
  if (measuring(F, nt))
    F->tcost[8 * t] += thread_cpu() - F->tcost[8 * t + 1];
}

void dem_forces_range(const DemState *s, int t, int nt, int64_t n, int64_t *i0, int64_t *i1) {
  const DemFast *F = s->fast;
  if (team_aligned(F, nt)) {
    *i0 = F->bp[t];
    *i1 = F->bp[t + 1];
  } else {
    *i0 = range_start(F, n, t, nt);
    *i1 = range_start(F, n, t + 1, nt);
  }
}

/* The walls pass by the threads of a team over contiguous ranges (dem_forces_range), each
 * with its own buffer; the buffers joined in thread order give the histories in the serial
 * push order, and the tool's contacts replayed in that order give the accumulators the
 * serial sums (dem_forces_join), so the result is the serial one bit for bit for every
 * thread count.  No barrier of its own. */
static void walls_team(DemState *s, const DemArrays *a, double dt_hist, int accumulate, int t,
                       int nt) {
  DemFast *F = s->fast;
  if (t == 0)
    F->used = nt;
  DemWallBuf *B = &F->wb[t];
  B->hist.n = 0;
  B->nhits = 0;
  int64_t i0, i1;
  dem_forces_range(s, t, nt, a->n, &i0, &i1);
  DEM_PT(DEM_PT_WALLS);
  B->err = walls_range(s, a, i0, i1, dt_hist, accumulate, B);
}

/* Gravity, the pairs in pair order and the scatter, by one thread (through the buffers
 * unless in place). */
static void pairs_whole(DemState *s, const DemArrays *a, DemFast *F, double dt_hist) {
  const int64_t n = a->n;
  if (F->in_place) {
    for (int64_t i = 0; i < n; i++)
      for (int c = 0; c < 3; c++) {
        a->f[3 * i + c] = a->m[i] * s->g[c];
        a->t[3 * i + c] = 0;
      }
  } else {
    for (int64_t k = 0; k < n; k++) {
      const int32_t i = F->perm[k];
      for (int c = 0; c < 3; c++) {
        F->x[3 * k + c] = a->x[3 * i + c];
        F->v[3 * k + c] = a->v[3 * i + c];
        F->w[3 * k + c] = a->w[3 * i + c];
        F->f[3 * k + c] = F->m[k] * s->g[c];
        F->t[3 * k + c] = 0;
      }
    }
  }
  pairs_serial(s, a, F, dt_hist);
  for (int64_t k = 0; k < n && !F->in_place; k++) { /* scatter */
    const int32_t i = F->perm[k];
    for (int c = 0; c < 3; c++) {
      a->f[3 * i + c] = F->f[3 * k + c];
      a->t[3 * i + c] = F->t[3 * k + c];
    }
  }
}

int dem_forces_prepare(DemState *s, const DemArrays *a) {
  const int64_t n = a->n;
  if (!s->fast || s->fast->version != s->pairs.version || s->fast->n != n ||
      s->fast->built_threads != s->threads) { /* a new pair list, or the thread count changed */
    if (fast_build(s, a))
      return WEAR_ERR_MEMORY;
  }
  DemFast *F = s->fast;
  /* the arrays the pair pass works on (the caller's may move between outer steps) */
  F->r = F->br;
  F->m = F->bm;
  F->mat = F->bmat;
  F->x = F->in_place ? a->x : F->bx;
  F->v = F->in_place ? a->v : F->bv;
  F->w = F->in_place ? a->w : F->bw;
  F->f = F->in_place ? a->f : F->bf;
  F->t = F->in_place ? a->t : F->bt;
  if (wall_bufs(F, s->threads > 1 ? s->threads : 1))
    return WEAR_ERR_MEMORY;
  if (s->threads > 1 && wall_cost(s, a, F))
    return WEAR_ERR_MEMORY;
  return WEAR_OK;
}

void dem_forces_team(DemState *s, const DemArrays *a, double dt_hist, int accumulate) {
  DemFast *F = s->fast;
  int t = 0, nt = 1;
#ifdef _OPENMP
  t = omp_get_thread_num();
  nt = omp_get_num_threads();
#endif
  if (F->blocks) {
    pairs_team(s, a, F, dt_hist, team_aligned(F, nt), t);
  } else { /* not in block form (no cells): the serial pair pass */
#pragma omp single
    pairs_whole(s, a, F, dt_hist);
    DEM_PT_SYNC();
  }
  walls_team(s, a, dt_hist, accumulate, t, nt);
}

int dem_forces_join(DemState *s, int accumulate, double dt_acc) {
  DemFast *F = s->fast;
  int64_t total = 0;
  for (int t = 0; t < F->used; t++) {
    if (F->wb[t].err)
      return WEAR_ERR_MEMORY;
    total += F->wb[t].hist.n;
  }
  if (dem_hist_reserve(&s->hist_wn, total))
    return WEAR_ERR_MEMORY;
  s->hist_wn.n = 0;
  for (int t = 0; t < F->used; t++) {
    const DemHistSet *H = &F->wb[t].hist;
    if (H->n == 0) /* its buffer may be NULL: memcpy wants non-null pointers */
      continue;
    memcpy(s->hist_wn.h + s->hist_wn.n, H->h, (size_t)H->n * sizeof(DemHist));
    s->hist_wn.n += H->n;
  }
  if (accumulate)
    tool_accumulate(s, F, F->used, dt_acc);
  walls_swap(s);
  return WEAR_OK;
}

int dem_forces(DemState *s, const DemArrays *a, double dt_hist, int accumulate, double dt_acc) {
  if (dem_forces_prepare(s, a))
    return WEAR_ERR_MEMORY;
  DemFast *F = s->fast;
  if (s->threads > 1) {
#pragma omp parallel num_threads(s->threads)
    dem_forces_team(s, a, dt_hist, accumulate); /* the region's end: every force complete */
    return dem_forces_join(s, accumulate, dt_acc);
  }
  DEM_PT(DEM_PT_BLOCK);
  pairs_whole(s, a, F, dt_hist);
  s->hist_wn.n = 0;
  DEM_PT(DEM_PT_WALLS);
  if (walls_serial(s, a, dt_hist, accumulate))
    return WEAR_ERR_MEMORY;
  DEM_PT(DEM_PT_JOIN);
  if (accumulate)
    tool_accumulate(s, F, 1, dt_acc);
  walls_swap(s);
  return WEAR_OK;
}
