/* The C tests' context and clock: a context whose log goes to stderr when an environment
 * variable is set (or, from a chosen level up, always), and a monotonic clock for the timings
 * the tests print.  The benches include it too. */
#ifndef WEAR_TEST_CTX_H
#define WEAR_TEST_CTX_H
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wear/wear.h"

/* What test_log_fn shows: every message when getenv(verbose_env) is set, else those at
 * show_from and above.  One per test program (the tests use one context at a time). */
static const char *test_log_verbose_env = "WEAR_TEST_VERBOSE";
static int test_log_show_from = INT_MAX;

static inline void test_log_fn(void *user, int level, const char *message) {
  (void)user;
  if (level >= test_log_show_from || (test_log_verbose_env && getenv(test_log_verbose_env)))
    fprintf(stderr, "[log %d] %s\n", level, message);
}

/* A context logging at debug level through test_log_fn; NULL when it cannot be made. */
static inline WearCtx *test_ctx_logging(const char *verbose_env, int show_from) {
  test_log_verbose_env = verbose_env;
  test_log_show_from = show_from;
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx) != WEAR_OK)
    return NULL;
  wear_ctx_set_log(ctx, test_log_fn, NULL, WEAR_LOG_DEBUG);
  return ctx;
}

/* Seconds on the monotonic clock. */
static inline double test_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#endif
