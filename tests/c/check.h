/* Minimal assertion helpers for the C tests: each failure prints where and why, and the test
 * exits nonzero at the end (so one run shows every failure). */
#ifndef WEAR_TEST_CHECK_H
#define WEAR_TEST_CHECK_H
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check_failures = 0;

#define CHECK(cond)                                                               \
  do {                                                                            \
    if (!(cond)) {                                                                \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);    \
      check_failures++;                                                           \
    }                                                                             \
  } while (0)

/* ok(expr): the call must return WEAR_OK; prints the context message otherwise. */
#define CHECK_OK(ctx, expr)                                                       \
  do {                                                                            \
    int check_rc_ = (expr);                                                       \
    if (check_rc_ != 0) {                                                         \
      fprintf(stderr, "%s:%d: %s returned %d: %s\n", __FILE__, __LINE__, #expr,   \
              check_rc_, wear_ctx_last_error(ctx));                               \
      check_failures++;                                                           \
    }                                                                             \
  } while (0)

/* The call must fail with this status and its message must contain the text. */
#define CHECK_FAILS(ctx, expr, status, text)                                      \
  do {                                                                            \
    int check_rc_ = (expr);                                                       \
    if (check_rc_ != (status)) {                                                  \
      fprintf(stderr, "%s:%d: %s returned %d, expected %d (%s)\n", __FILE__,      \
              __LINE__, #expr, check_rc_, (int)(status), wear_ctx_last_error(ctx)); \
      check_failures++;                                                           \
    } else if (!strstr(wear_ctx_last_error(ctx), (text))) {                       \
      fprintf(stderr, "%s:%d: message '%s' lacks '%s'\n", __FILE__, __LINE__,     \
              wear_ctx_last_error(ctx), (text));                                  \
      check_failures++;                                                           \
    }                                                                             \
  } while (0)

/* |a - b| <= tol; why: the reason for the tolerance, printed on failure. */
#define CHECK_CLOSE(a, b, tol, why)                                               \
  do {                                                                            \
    double check_a_ = (a), check_b_ = (b);                                        \
    if (!(fabs(check_a_ - check_b_) <= (tol))) {                                  \
      fprintf(stderr, "%s:%d: %s = %.17g, expected %.17g +- %g (%s)\n", __FILE__,  \
              __LINE__, #a, check_a_, check_b_, (double)(tol), why);              \
      check_failures++;                                                           \
    }                                                                             \
  } while (0)

#define CHECK_DONE()                                                              \
  do {                                                                            \
    if (check_failures) {                                                         \
      fprintf(stderr, "%d check(s) failed\n", check_failures);                   \
      return 1;                                                                   \
    }                                                                             \
    return 0;                                                                     \
  } while (0)
#endif
