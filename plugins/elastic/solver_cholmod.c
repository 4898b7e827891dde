/* Sparse Cholesky through CHOLMOD's long interface (cholmod_l_*): supernodal, METIS ordering
 * (AMD when METIS is not available or fails, with a logged note).  The symbolic analysis is
 * kept while the pattern is unchanged, the numeric factor while the values are unchanged, so a
 * new load case costs one forward/back substitution.
 *
 * A matrix that is not positive definite shows in common->status == CHOLMOD_NOT_POSDEF (not in
 * the return value) with L->minor the first failing column; a singular matrix can also factor
 * with round-off pivots of either sign, so every pivot is compared with its diagonal entry as
 * well (a ratio below 1e-12 means the column is numerically dependent on the earlier ones). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <suitesparse/cholmod.h>

#include "elastic.h"

#define PIVOT_RATIO_MIN 1e-12
#define RESIDUAL_MAX 1e-8

struct ElSolver {
  WearEffect *e;
  cholmod_common c;
  int started;
  int metis;               /* 1: METIS asked for */
  cholmod_sparse *A;       /* upper triangle, stype 1 */
  cholmod_factor *L;
  int64_t n;
  int factored;
  ElTimes t;
};

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *status_text(int status) {
  switch (status) {
  case CHOLMOD_OK: return "ok";
  case CHOLMOD_NOT_INSTALLED: return "method not installed";
  case CHOLMOD_OUT_OF_MEMORY: return "out of memory";
  case CHOLMOD_TOO_LARGE: return "problem too large";
  case CHOLMOD_INVALID: return "invalid input";
  case CHOLMOD_GPU_PROBLEM: return "GPU problem";
  case CHOLMOD_NOT_POSDEF: return "matrix not positive definite";
  case CHOLMOD_DSMALL: return "tiny diagonal entry";
  default: return "unknown status";
  }
}

static void set_ordering(ElSolver *s, int metis) {
  s->c.nmethods = 1;
  s->c.method[0].ordering = metis ? CHOLMOD_METIS : CHOLMOD_AMD;
  s->c.postorder = 1;
}

int el_solver_create(WearEffect *e, const char *ordering, ElSolver **out) {
  ElSolver *s = calloc(1, sizeof *s);
  *out = NULL;
  if (!s)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the CHOLMOD solver");
  s->e = e;
  if (!cholmod_l_start(&s->c)) {
    free(s);
    return wear_effect_error(e, WEAR_ERR_SOLVER, "cholmod_l_start failed");
  }
  s->started = 1;
  s->c.print = 0;            /* the library never prints */
  s->c.error_handler = NULL;
  s->c.supernodal = CHOLMOD_SUPERNODAL;
  s->c.final_ll = 1;
  s->metis = strcmp(ordering, "amd") != 0;
  set_ordering(s, s->metis);
  *out = s;
  return WEAR_OK;
}

static void free_factor(ElSolver *s) {
  if (s->L)
    cholmod_l_free_factor(&s->L, &s->c);
  if (s->A)
    cholmod_l_free_sparse(&s->A, &s->c);
  s->factored = 0;
}

void el_solver_destroy(ElSolver **sp) {
  if (!sp || !*sp)
    return;
  ElSolver *s = *sp;
  if (s->started) {
    free_factor(s);
    cholmod_l_finish(&s->c);
  }
  free(s);
  *sp = NULL;
}

int el_solver_analyse(ElSolver *s, int64_t n, const int64_t *colptr, const int64_t *rows) {
  free_factor(s);
  s->n = n;
  size_t nnz = (size_t)colptr[n];
  s->A = cholmod_l_allocate_sparse((size_t)n, (size_t)n, nnz, 1, 1, 1, CHOLMOD_REAL, &s->c);
  if (!s->A)
    return wear_effect_error(s->e, WEAR_ERR_MEMORY,
                             "CHOLMOD could not allocate a %lld x %lld matrix with %zu entries "
                             "(%s)",
                             (long long)n, (long long)n, nnz, status_text(s->c.status));
  memcpy(s->A->p, colptr, (size_t)(n + 1) * sizeof(SuiteSparse_long));
  memcpy(s->A->i, rows, nnz * sizeof(SuiteSparse_long));
  memset(s->A->x, 0, nnz * sizeof(double));
  double t0 = now();
  set_ordering(s, s->metis);
  s->L = cholmod_l_analyze(s->A, &s->c);
  if (!s->L && s->metis) {
    wear_effect_log(s->e, WEAR_LOG_INFO,
                    "CHOLMOD METIS ordering unavailable (%s): using AMD instead",
                    status_text(s->c.status));
    set_ordering(s, 0);
    s->c.status = CHOLMOD_OK;
    s->L = cholmod_l_analyze(s->A, &s->c);
  }
  s->t.analyse_s = now() - t0;
  if (!s->L)
    return wear_effect_error(s->e, s->c.status == CHOLMOD_OUT_OF_MEMORY ? WEAR_ERR_MEMORY
                                                                        : WEAR_ERR_SOLVER,
                             "CHOLMOD symbolic analysis of %lld equations failed: %s",
                             (long long)n, status_text(s->c.status));
  int ord = s->c.method[s->c.selected].ordering;
  s->t.ordering = ord == CHOLMOD_METIS ? 2 : ord == CHOLMOD_AMD ? 1 : 0;
  if (s->metis && ord != CHOLMOD_METIS)
    wear_effect_log(s->e, WEAR_LOG_INFO, "CHOLMOD ordering: AMD (METIS not used)");
  return WEAR_OK;
}

/* Diagonal entry of column k of the factor (the pivot as L_kk^2, or D_kk for LDL'). */
static double pivot(const cholmod_factor *L, int64_t k) {
  const double *x = L->x;
  if (L->is_super) {
    const SuiteSparse_long *super = L->super, *pi = L->pi, *px = L->px;
    /* Supernodes are few; a binary search finds the one holding column k. */
    int64_t lo = 0, hi = (int64_t)L->nsuper - 1;
    while (lo < hi) {
      int64_t mid = (lo + hi + 1) / 2;
      if (super[mid] <= k)
        lo = mid;
      else
        hi = mid - 1;
    }
    int64_t nsrow = pi[lo + 1] - pi[lo], j = k - super[lo];
    double d = x[px[lo] + j + j * nsrow];
    return d * d;
  }
  const SuiteSparse_long *p = L->p;
  double d = x[p[k]];
  return L->is_ll ? d * d : d;
}

static int fail_at(ElSolver *s, int64_t col, const int64_t *col_node, const int *col_comp,
                   const char *why) {
  const SuiteSparse_long *perm = s->L->Perm;
  int64_t j = perm ? perm[col] : col;
  static const char xyz[3] = {'x', 'y', 'z'};
  return wear_effect_error(s->e, WEAR_ERR_SOLVER,
                           "stiffness matrix not positive definite (%s) at equation %lld: node "
                           "%lld, %c displacement; the body or a part of it can move without "
                           "resistance (missing constraint, a detached part, E = 0) or an "
                           "element is degenerate",
                           why, (long long)j, (long long)col_node[j], xyz[col_comp[j] % 3]);
}

int el_solver_factor(ElSolver *s, const double *values, const int64_t *col_node,
                     const int *col_comp) {
  if (!s->A || !s->L)
    return wear_effect_error(s->e, WEAR_ERR_STATE, "factorisation before the analysis");
  memcpy(s->A->x, values, (size_t)((SuiteSparse_long *)s->A->p)[s->n] * sizeof(double));
  double t0 = now();
  s->c.status = CHOLMOD_OK;
  int ok = cholmod_l_factorize(s->A, s->L, &s->c);
  s->t.factor_s = now() - t0;
  s->factored = 0;
  if (s->c.status == CHOLMOD_NOT_POSDEF)
    return fail_at(s, (int64_t)s->L->minor, col_node, col_comp,
                   "CHOLMOD_NOT_POSDEF, a pivot <= 0");
  if (!ok || s->c.status < CHOLMOD_OK)
    return wear_effect_error(s->e, s->c.status == CHOLMOD_OUT_OF_MEMORY ? WEAR_ERR_MEMORY
                                                                        : WEAR_ERR_SOLVER,
                             "CHOLMOD factorisation failed: %s", status_text(s->c.status));
  /* Round-off pivots of a singular matrix may come out positive: compare each with its
   * diagonal entry. */
  const SuiteSparse_long *Ap = s->A->p, *Ai = s->A->i, *perm = s->L->Perm;
  const double *Ax = s->A->x;
  for (int64_t k = 0; k < s->n; k++) {
    int64_t j = perm ? perm[k] : k;
    double diag = 0;
    SuiteSparse_long last = Ap[j + 1] - 1;
    if (last >= Ap[j] && Ai[last] == j)
      diag = Ax[last];
    double d = pivot(s->L, k);
    if (!(diag > 0) || !(d > PIVOT_RATIO_MIN * diag) || !isfinite(d)) {
      char why[120];
      snprintf(why, sizeof why, "pivot / diagonal = %.3g, below %.0e", diag > 0 ? d / diag : 0,
               PIVOT_RATIO_MIN);
      return fail_at(s, k, col_node, col_comp, why);
    }
  }
  s->t.nnz_L = (int64_t)(s->c.lnz);
  s->factored = 1;
  return WEAR_OK;
}

int el_solver_solve(ElSolver *s, const double *b, double *x) {
  if (!s->factored)
    return wear_effect_error(s->e, WEAR_ERR_STATE, "solve before a successful factorisation");
  size_t n = (size_t)s->n;
  double t0 = now();
  cholmod_dense *B = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, &s->c);
  cholmod_dense *R = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, &s->c);
  if (!B || !R) {
    cholmod_l_free_dense(&B, &s->c);
    cholmod_l_free_dense(&R, &s->c);
    return wear_effect_error(s->e, WEAR_ERR_MEMORY, "out of memory for %zu right-hand sides",
                             n);
  }
  memcpy(B->x, b, n * sizeof(double));
  cholmod_dense *X = cholmod_l_solve(CHOLMOD_A, s->L, B, &s->c);
  if (!X) {
    cholmod_l_free_dense(&B, &s->c);
    cholmod_l_free_dense(&R, &s->c);
    return wear_effect_error(s->e, WEAR_ERR_SOLVER, "CHOLMOD solve failed: %s",
                             status_text(s->c.status));
  }
  memcpy(R->x, b, n * sizeof(double));
  double alpha[2] = {-1, 0}, beta[2] = {1, 0};
  cholmod_l_sdmult(s->A, 0, alpha, beta, X, R, &s->c);
  double rn = 0, bn = 0;
  const double *r = R->x, *xx = X->x;
  int finite = 1;
  for (size_t i = 0; i < n; i++) {
    rn += r[i] * r[i];
    bn += b[i] * b[i];
    finite &= isfinite(xx[i]);
  }
  memcpy(x, X->x, n * sizeof(double));
  cholmod_l_free_dense(&X, &s->c);
  cholmod_l_free_dense(&B, &s->c);
  cholmod_l_free_dense(&R, &s->c);
  s->t.solve_s = now() - t0;
  if (!finite)
    return wear_effect_error(s->e, WEAR_ERR_SOLVER, "the solution is not finite");
  if (bn > 0 && sqrt(rn / bn) > RESIDUAL_MAX)
    return wear_effect_error(s->e, WEAR_ERR_SOLVER,
                             "relative residual %.3g above %.0e: the stiffness matrix is nearly "
                             "singular",
                             sqrt(rn / bn), RESIDUAL_MAX);
  return WEAR_OK;
}

void el_solver_times(const ElSolver *s, ElTimes *t) { *t = s->t; }
