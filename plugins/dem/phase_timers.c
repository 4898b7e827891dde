/* The phase timers of phase_timers.h (compiled in only with -DDEM_PHASE_TIMERS). */
#include "phase_timers.h"

#ifdef DEM_PHASE_TIMERS
#include <stdalign.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define PT_THREADS 64

static const char *const pt_names[DEM_PT_N] = {
    "kick+drift", "surfaces next", "wait barrier 1", "join (walls, tool)", "rebuild: hist by id",
    "rebuild: cells", "rebuild: pairs", "rebuild: hist to pairs", "rebuild: mesh cand.",
    "rebuild: prepare", "wait for rebuild", "cross pairs", "wait barrier 2", "block pairs",
    "walls (planes, surfaces)", "kick", "wait check barrier", "check", "other"};

/* one thread's clocks and sums, a cache line of its own and more */
typedef struct PtSlot {
  alignas(64) double last_wall, last_cpu;
  int phase, started;
  double wall[DEM_PT_N], cpu[DEM_PT_N];
  double surf; /* of the walls phase: the surfaces (monotonic clock) */
  double busy_cpu, busy_wall; /* since the last sync point */
  double *log;                /* per interval: busy cpu, busy wall, rebuild in it (0/1) */
  int64_t nlog, cap_log;
  int rebuilt;                /* this interval holds a rebuild's phases */
} PtSlot;

static PtSlot pt[PT_THREADS];
static int64_t pt_substeps, pt_rebuilds;

static double now(clockid_t c) {
  struct timespec t;
  clock_gettime(c, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int slot_of_thread(void) {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

static int is_wait(int p) {
  return p == DEM_PT_WAIT1 || p == DEM_PT_WAIT2 || p == DEM_PT_WAIT_RB || p == DEM_PT_WAIT3 ||
         p == DEM_PT_OTHER;
}

void dem_pt_mark(int phase) {
  const int t = slot_of_thread();
  if (t >= PT_THREADS)
    return;
  PtSlot *s = &pt[t];
  const double w = now(CLOCK_MONOTONIC), c = now(CLOCK_THREAD_CPUTIME_ID);
  if (s->started) {
    s->wall[s->phase] += w - s->last_wall;
    s->cpu[s->phase] += c - s->last_cpu;
    if (!is_wait(s->phase)) {
      s->busy_wall += w - s->last_wall;
      s->busy_cpu += c - s->last_cpu;
    }
    if (s->phase >= DEM_PT_RB_HIST && s->phase <= DEM_PT_RB_PREP)
      s->rebuilt = 1;
  }
  s->started = 1;
  s->last_wall = w;
  s->last_cpu = c;
  s->phase = phase;
}

void dem_pt_sync(void) {
  const int t = slot_of_thread();
  if (t >= PT_THREADS)
    return;
  PtSlot *s = &pt[t];
  dem_pt_mark(s->phase); /* close the running phase */
  if (s->nlog + 3 > s->cap_log) {
    int64_t cap = s->cap_log ? 2 * s->cap_log : 3 << 12;
    double *g = realloc(s->log, (size_t)cap * sizeof *g);
    if (!g)
      return;
    s->log = g;
    s->cap_log = cap;
  }
  s->log[s->nlog++] = s->busy_cpu;
  s->log[s->nlog++] = s->busy_wall;
  s->log[s->nlog++] = s->rebuilt;
  s->busy_cpu = s->busy_wall = 0;
  s->rebuilt = 0;
}

double dem_pt_now(void) { return now(CLOCK_MONOTONIC); }

void dem_pt_surf_add(double seconds) {
  const int t = slot_of_thread();
  if (t < PT_THREADS)
    pt[t].surf += seconds;
}

void dem_pt_substep(int rebuild) {
  pt_substeps++;
  pt_rebuilds += rebuild != 0;
}

void dem_pt_report(void) {
  int nt = 0;
  for (int t = 0; t < PT_THREADS; t++)
    if (pt[t].started)
      nt = t + 1;
  if (!nt || !pt_substeps)
    return;
  fprintf(stderr, "dem phase timers: %lld sub-steps, %lld rebuilds, %d threads; per sub-step "
          "[us] wall (cpu) per thread\n", (long long)pt_substeps, (long long)pt_rebuilds, nt);
  double tw[PT_THREADS] = {0}, tc[PT_THREADS] = {0};
  for (int p = 0; p < DEM_PT_N; p++) {
    int any = 0;
    for (int t = 0; t < nt; t++)
      any |= pt[t].wall[p] > 0;
    if (!any)
      continue;
    fprintf(stderr, "  %-24s", pt_names[p]);
    for (int t = 0; t < nt; t++) {
      fprintf(stderr, " %9.1f (%8.1f)", 1e6 * pt[t].wall[p] / (double)pt_substeps,
              1e6 * pt[t].cpu[p] / (double)pt_substeps);
      tw[t] += pt[t].wall[p];
      tc[t] += pt[t].cpu[p];
    }
    fprintf(stderr, "\n");
    if (p == DEM_PT_WALLS) {
      fprintf(stderr, "  %-24s", "  of which surfaces");
      for (int t = 0; t < nt; t++)
        fprintf(stderr, " %9.1f %10s", 1e6 * pt[t].surf / (double)pt_substeps, "");
      fprintf(stderr, "\n");
    }
  }
  fprintf(stderr, "  %-24s", "total");
  for (int t = 0; t < nt; t++)
    fprintf(stderr, " %9.1f (%8.1f)", 1e6 * tw[t] / (double)pt_substeps,
            1e6 * tc[t] / (double)pt_substeps);
  fprintf(stderr, "\n");
  /* interval by interval: the busiest thread (the critical path with free waits) against
   * the mean busy time; intervals with a rebuild apart */
  int64_t nint = pt[0].nlog;
  for (int t = 1; t < nt; t++)
    nint = pt[t].nlog < nint ? pt[t].nlog : nint;
  double crit[2][2] = {{0}}, mean[2][2] = {{0}};
  int64_t count[2] = {0, 0};
  for (int64_t m = 0; m + 2 < nint; m += 3) {
    int rb = 0;
    for (int t = 0; t < nt; t++)
      rb |= pt[t].log[m + 2] != 0;
    count[rb]++;
    for (int q = 0; q < 2; q++) {
      double mx = 0, sum = 0;
      for (int t = 0; t < nt; t++) {
        mx = pt[t].log[m + q] > mx ? pt[t].log[m + q] : mx;
        sum += pt[t].log[m + q];
      }
      crit[rb][q] += mx;
      mean[rb][q] += sum / nt;
    }
  }
  for (int rb = 0; rb < 2; rb++)
    if (count[rb])
      fprintf(stderr, "  intervals %s: %lld; per sub-step [us]: busiest thread cpu %.1f wall "
              "%.1f, mean cpu %.1f wall %.1f (imbalance cpu %.1f wall %.1f)\n",
              rb ? "with a rebuild" : "without", (long long)count[rb],
              1e6 * crit[rb][0] / pt_substeps, 1e6 * crit[rb][1] / pt_substeps,
              1e6 * mean[rb][0] / pt_substeps, 1e6 * mean[rb][1] / pt_substeps,
              1e6 * (crit[rb][0] - mean[rb][0]) / pt_substeps,
              1e6 * (crit[rb][1] - mean[rb][1]) / pt_substeps);
  for (int t = 0; t < PT_THREADS; t++) { /* the next run starts from zero */
    free(pt[t].log);
    PtSlot z = {0};
    pt[t] = z;
  }
  pt_substeps = pt_rebuilds = 0;
}
#else
typedef int dem_phase_timers_off; /* ISO C wants a declaration in every translation unit */
#endif
