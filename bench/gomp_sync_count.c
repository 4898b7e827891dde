/* Counts the OpenMP synchronisation points a program meets, for bench/dem_threads.sh
 * (COUNT_SYNC=1): preloaded (LD_PRELOAD) in front of GCC's libgomp, it passes every call on
 * and counts, on the team's thread 0 (which meets every barrier of its team):
 *   regions   GOMP_parallel: a wake-up of the team at the start and a join at the end;
 *   barriers  GOMP_barrier: the implicit barrier of a worksharing loop or a single without
 *             nowait, and every explicit barrier;
 *   singles   GOMP_single_start (informational: a single costs a barrier only without nowait).
 * At exit it prints one line to stderr:
 *   gomp_sync_count regions R barriers B singles S sync_points 2R+B
 * Build: cc -O2 -shared -fPIC -fopenmp bench/gomp_sync_count.c -ldl -o gomp_sync_count.so
 * (linked to libgomp itself, so that RTLD_NEXT finds libgomp even when the program loads it
 * only through a plugin opened with RTLD_LOCAL).  GCC's libgomp only. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <omp.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

static atomic_long regions, barriers, singles;

static void (*real_parallel)(void (*)(void *), void *, unsigned, unsigned);
static void (*real_barrier)(void);
static _Bool (*real_single)(void);

static void *next(const char *name) {
  void *f = dlsym(RTLD_NEXT, name);
  if (!f) {
    fprintf(stderr, "gomp_sync_count: %s not found after the preload\n", name);
    abort();
  }
  return f;
}

/* resolved once before main, so that no thread races to set them */
__attribute__((constructor)) static void resolve(void) {
  real_parallel = (void (*)(void (*)(void *), void *, unsigned, unsigned))next("GOMP_parallel");
  real_barrier = (void (*)(void))next("GOMP_barrier");
  real_single = (_Bool (*)(void))next("GOMP_single_start");
}

void GOMP_parallel(void (*fn)(void *), void *data, unsigned num_threads, unsigned flags) {
  atomic_fetch_add(&regions, 1);
  real_parallel(fn, data, num_threads, flags);
}

void GOMP_barrier(void) {
  if (omp_get_thread_num() == 0)
    atomic_fetch_add(&barriers, 1);
  real_barrier();
}

_Bool GOMP_single_start(void) {
  if (omp_get_thread_num() == 0)
    atomic_fetch_add(&singles, 1);
  return real_single();
}

__attribute__((destructor)) static void report(void) {
  long r = atomic_load(&regions), b = atomic_load(&barriers), s = atomic_load(&singles);
  fprintf(stderr, "gomp_sync_count regions %ld barriers %ld singles %ld sync_points %ld\n", r, b,
          s, 2 * r + b);
}
