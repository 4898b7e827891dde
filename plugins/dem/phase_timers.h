/* Per-thread phase timers of the threaded sub-step loop, for finding where two threads lose
 * their time (docs/dem_performance.md, "Where the two-thread time goes").  Off unless the
 * plugin is compiled with -DDEM_PHASE_TIMERS (then every mark reads the monotonic clock and
 * the thread's CPU clock); in the normal build every macro is empty, so the hot loop pays
 * nothing.
 *
 * A thread calls DEM_PT(phase) when it enters a phase: the time since its last mark goes to
 * the phase it was in.  Waits are phases of their own (a barrier's wait is the time from the
 * mark before it to the mark after it), so each thread's wall time splits into work and
 * waiting.  The thread CPU clock tells descheduling (wall without CPU) from spinning (both).
 * The totals are printed to stderr when the state is freed (one table per run). */
#ifndef WEAR_DEM_PHASE_TIMERS_H
#define WEAR_DEM_PHASE_TIMERS_H

enum {
  DEM_PT_KICKDRIFT, /* first kick, drift, own displacement maximum */
  DEM_PT_SURF_NEXT, /* one thread: the surfaces' next positions */
  DEM_PT_WAIT1,     /* barrier 1 (after the drift) */
  DEM_PT_JOIN,      /* one thread: the last evaluation's wall histories and tool records */
  DEM_PT_RB_HIST,   /* rebuild: the pair histories by id (dem_hist_from_pairs) */
  DEM_PT_RB_CELLS,  /* rebuild: cells */
  DEM_PT_RB_PAIRS,  /* rebuild: the pair list */
  DEM_PT_RB_HTOP,   /* rebuild: the histories back onto the new pairs */
  DEM_PT_RB_MESH,   /* rebuild: surface candidates */
  DEM_PT_RB_PREP,   /* rebuild: dem_forces_prepare (cell order, pair sort, blocks) */
  DEM_PT_WAIT_RB,   /* waiting for the rebuild */
  DEM_PT_CROSS,     /* the cross pairs */
  DEM_PT_WAIT2,     /* barrier 2 (after the cross pairs) */
  DEM_PT_BLOCK,     /* the thread's block of pairs */
  DEM_PT_WALLS,     /* walls pass: plane walls and surfaces */
  DEM_PT_KICK,      /* second kick */
  DEM_PT_WAIT3,     /* the barrier before the non-finite check (every 64 sub-steps) */
  DEM_PT_CHECK,     /* one thread: join and non-finite check */
  DEM_PT_OTHER,     /* outside the loop's phases */
  DEM_PT_N
};

#ifdef DEM_PHASE_TIMERS
void dem_pt_mark(int phase);
void dem_pt_substep(int rebuild); /* one sub-step done (thread 0 counts); rebuild: it rebuilt */
void dem_pt_report(void);
/* Called by every thread right after each synchronisation point (barrier, end of a single):
 * the thread's busy time (its phases other than waits) since the last one is logged, so that
 * the report can add up, interval by interval, the busiest thread's time (what the step takes
 * with free waits) against the mean (the load imbalance), with or without a loaded machine
 * (CPU clock). */
void dem_pt_sync(void);
/* The part of the walls pass spent on surfaces: only the monotonic clock (cheap enough for
 * every particle with surface candidates), reported as a share of the walls phase. */
double dem_pt_now(void);
void dem_pt_surf_add(double seconds);
#define DEM_PT(p) dem_pt_mark(p)
#define DEM_PT_SYNC() dem_pt_sync()
#define DEM_PT_NOW() dem_pt_now()
#define DEM_PT_SURF_ADD(s) dem_pt_surf_add(s)
#define DEM_PT_SUBSTEP(rb) dem_pt_substep(rb)
#define DEM_PT_REPORT() dem_pt_report()
#else
#define DEM_PT(p) ((void)0)
#define DEM_PT_SYNC() ((void)0)
#define DEM_PT_NOW() 0.0
#define DEM_PT_SURF_ADD(s) ((void)(s))
#define DEM_PT_SUBSTEP(rb) ((void)0)
#define DEM_PT_REPORT() ((void)0)
#endif

#endif /* WEAR_DEM_PHASE_TIMERS_H */
