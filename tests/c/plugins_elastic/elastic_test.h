/* Helpers of the elasticity plugin's tests: a context whose log is captured, scenes with one
 * 'elastic' effect on a given mesh, field access.  Everything goes through the public API. */
#ifndef WEAR_ELASTIC_TEST_H
#define WEAR_ELASTIC_TEST_H
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "wear/wear.h"

static char test_log[8192];
static int test_log_warnings;

static void test_log_fn(void *user, int level, const char *message) {
  (void)user;
  if (level >= WEAR_LOG_WARNING)
    test_log_warnings++;
  size_t used = strlen(test_log);
  if (used + strlen(message) + 2 < sizeof test_log)
    snprintf(test_log + used, sizeof test_log - used, "%s\n", message);
  if (getenv("ELASTIC_TEST_VERBOSE"))
    fprintf(stderr, "[log %d] %s\n", level, message);
}

static inline void test_log_clear(void) {
  test_log[0] = 0;
  test_log_warnings = 0;
}

static WearCtx *test_ctx(void) {
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx) != WEAR_OK)
    return NULL;
  wear_ctx_set_log(ctx, test_log_fn, NULL, WEAR_LOG_DEBUG);
  return ctx;
}

/* A scene owning mesh (taken) with an effect 'elastic'; *eff receives the effect. */
static WearScene *test_scene(WearCtx *ctx, WearMesh **mesh, WearEffect **eff) {
  WearScene *s = NULL;
  if (wear_scene_create(ctx, &s) != WEAR_OK)
    return NULL;
  wear_scene_set_mesh(s, mesh);
  wear_scene_add_effect(s, "elastic", "elastic", eff);
  return s;
}

static inline double *test_field(WearScene *s, const char *name) {
  WearField *f = NULL;
  if (wear_scene_field(s, name, &f) != WEAR_OK)
    return NULL;
  return wear_field_data(f);
}

static inline double test_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Node nearest to p. */
static inline int64_t test_nearest(WearMesh *m, const double p[3]) {
  const double *x = wear_mesh_nodes(m);
  int64_t best = -1;
  double bd = INFINITY;
  for (int64_t v = 0; v < wear_mesh_node_count(m); v++) {
    double d = 0;
    for (int c = 0; c < 3; c++)
      d += (x[3 * v + c] - p[c]) * (x[3 * v + c] - p[c]);
    if (d < bd) {
      bd = d;
      best = v;
    }
  }
  return best;
}
#endif
