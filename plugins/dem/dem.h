/* Shared types of the DEM plugin: material pair properties, contact kernels, neighbour lists,
 * contact histories, walls and meshes.  Each concern lives in its own file:
 *
 *   props.c            material properties, pair table, restitution -> damping ratio
 *   timestep.c         Rayleigh time step and the stable limit
 *   contact_hertz.c    Hertz-Mindlin (no slip) normal and tangential force, Coulomb limit
 *   rolling.c          rolling friction: EDEM standard (type A) and RVD
 *   neighbour_cells.c  linked cells, half neighbour list with a skin, rebuild criterion
 *   contact_history.c  tangential displacement per pair keyed by particle ids
 *   walls.c            plane walls
 *   mesh_contact.c     particle-triangle contact (face / edge / vertex, no double push)
 *   integrate.c        velocity Verlet for translation and rotation
 *   sleep.c            sleeping of particles far from the tool that came to rest
 *   history_io.c       contact histories in a particle field (saved with the scene)
 *   dem.c              the descriptor, parameters, setup, step, checkpoint
 */
#ifndef WEAR_DEM_H
#define WEAR_DEM_H

#include <stddef.h>
#include <stdint.h>

#include "wear/plugin.h"

#define DEM_MAX_MATERIALS 16

/* ---- material properties ------------------------------------------------------------------ */
typedef struct DemMaterial {
  char name[WEAR_NAME_MAX];
  char kind[WEAR_NAME_MAX];
  double E, G, nu; /* Pa, Pa, 1 */
} DemMaterial;

/* Contact of material a with material b (symmetric). */
typedef struct DemPair {
  double estar;  /* Pa: 1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b */
  double gstar;  /* Pa: 1/G* = (2 - nu_a)/G_a + (2 - nu_b)/G_b */
  double e;      /* coefficient of restitution */
  double beta;   /* damping ratio, >= 0 (|ln e| / sqrt(ln^2 e + pi^2) for the EDEM map) */
  double mu;     /* static friction */
  double mur;    /* rolling friction */
  double ct_cn;  /* sqrt(4 G* / E*): tangential over normal damping coefficient */
} DemPair;

typedef enum DemRolling {
  DEM_ROLL_NONE = 0,
  DEM_ROLL_STANDARD = 1,
  DEM_ROLL_RVD = 2,
  DEM_ROLL_EPSD = 3 /* elastic-plastic spring-dashpot (EDEM type C, LIGGGHTS epsd2 + damping) */
} DemRolling;
typedef enum DemCoulomb { DEM_COULOMB_SPRING = 0, DEM_COULOMB_TOTAL = 1 } DemCoulomb;
typedef enum DemRestMap { DEM_REST_EDEM = 0, DEM_REST_EXACT = 1 } DemRestMap;

/* Options of the contact model that a scene chooses. */
typedef struct DemModel {
  int rolling;  /* DemRolling */
  int coulomb;  /* DemCoulomb: damping outside (spring) or inside (total) the Coulomb test */
  int clamp;    /* 1: normal force clamped at >= 0 (no attraction at the end of a contact) */
  double roll_damping; /* EPSD: rolling viscous damping ratio eta_r (0: LIGGGHTS epsd2) */
} DemModel;

/* props.c */
int dem_material_read(WearEffect *e, WearScene *scene, const char *name, DemMaterial *out);
int dem_pair_make(WearEffect *e, WearScene *scene, const DemMaterial *a, const DemMaterial *b,
                  int restmap, int clamp, DemPair *out);
/* Damping ratio beta for restitution e: EDEM's map, or the one that gives e exactly for the
 * Hertz spring with this damping (clamped or not). */
double dem_beta_edem(double e);
double dem_beta_exact(double e, int clamp);
/* Restitution that the Hertz spring with EDEM's damping and ratio beta gives (integrated in
 * dimensionless form; independent of the impact speed). */
double dem_restitution_of_beta(double beta, int clamp);

/* timestep.c */
double dem_rayleigh_step(double radius, double density, double shear_modulus, double poisson);

/* ---- contact kernels ---------------------------------------------------------------------- */
/* Result of one contact evaluation. */
typedef struct DemContactOut {
  double fn;      /* N: normal force along n (elastic + damping, clamped when asked) */
  double fn_el;   /* N: elastic Hertz part, >= 0 */
  double ft[3];   /* N: tangential force on body i */
  double vt_mag;  /* m/s: tangential speed at the contact point */
  double st;      /* N/m: tangential stiffness S_t = 8 G* sqrt(R* delta) (EPSD rolling) */
} DemContactOut;

/* Hertz-Mindlin no-slip contact.  n: unit normal pointing from body j into body i; delta > 0
 * overlap; vc: velocity of i relative to j at the contact point; ht: tangential displacement
 * (in/out, updated and rotated onto the tangent plane); dt_hist: time over which vc acts on ht
 * (0 for a force evaluation that must not advance the history). */
void dem_hertz(const DemModel *m, const DemPair *pp, double delta, double rstar, double mstar,
               const double n[3], const double vc[3], double dt_hist, double ht[3],
               DemContactOut *out);

/* rolling.c: torque on body i (ti) and body j (tj, may be NULL for a wall) */
void dem_rolling(int model, double mur, double fn_el, double ai, double aj, double rstar,
                 const double wi[3], const double wj[3], double ti[3], double tj[3]);
/* rolling.c, EPSD: elastic-plastic spring-dashpot rolling torque with the history hr (in/out,
 * the spring torque on j's side, kept in the tangent plane).  st: the contact's tangential
 * stiffness S_t (k_r = S_t R*^2); ir: the rolling inertia (1/(I_i + m_i R_i^2) +
 * 1/(I_j + m_j R_j^2))^-1, used only with damping; wj may be NULL (a fixed wall). */
void dem_rolling_epsd(const DemModel *m, double mur, double fn_el, double st, double rstar,
                      double ir, const double n[3], const double wi[3], const double wj[3],
                      double dt_hist, double hr[3], double ti[3], double tj[3]);

/* ---- neighbour lists (neighbour_cells.c) -------------------------------------------------- */
typedef struct DemCells {
  double lo[3], h;
  int64_t nc[3], ncells;
  int32_t *head;  /* ncells: first particle of each cell (index into order), -1 empty */
  int32_t *next;  /* n: next particle in the same cell, -1 */
  int64_t cap_cells, cap_n;
} DemCells;

typedef struct DemPairs {
  int64_t n, cap;
  uint64_t version; /* incremented by every build (the force loop's copies follow it) */
  int32_t *i, *j;  /* particle indices, ids[i] < ids[j] */
  double *ht;      /* 3 per pair: tangential displacement of i relative to j */
  double *hr;      /* 3 per pair: EPSD rolling spring torque (zero for the other models) */
  uint8_t *touch;  /* 1 while in contact */
} DemPairs;

int dem_cells_build(DemCells *c, int64_t n, const double *x, double h);
void dem_cells_free(DemCells *c);
int dem_pairs_build(DemPairs *p, const DemCells *c, int64_t n, const double *x,
                    const double *r, const int64_t *ids, double skin);
void dem_pairs_free(DemPairs *p);
/* The pair build in parts (threads > 1, dem.c): dem_cells_split cuts the cells (linear order)
 * into nt ranges of about equal particle counts (cut: nt + 1 cells); dem_pairs_build_cells
 * appends the pairs of the cells [cell0, cell1) to p, in the order dem_pairs_build makes them,
 * so that the parts of the ranges in order are its list; dem_pairs_append copies a part into
 * p at pair `at` (p reserved for it by dem_pairs_reserve). */
int dem_cells_split(const DemCells *c, int64_t n, int nt, int64_t *cut);
int dem_pairs_build_cells(DemPairs *p, const DemCells *c, int64_t cell0, int64_t cell1,
                          const double *x, const double *r, const int64_t *ids, double skin);
int dem_pairs_reserve(DemPairs *p, int64_t want);
void dem_pairs_append(DemPairs *p, int64_t at, const DemPairs *part);

/* ---- contact history (contact_history.c) -------------------------------------------------- */
/* A stored tangential displacement: key (a, b, c) = (id_i, id_j, 0) for particle pairs,
 * (particle id, wall key, triangle) for walls and meshes. */
typedef struct DemHist {
  int64_t a, b, c;
  double ht[3];
  double hr[3]; /* EPSD rolling spring torque */
} DemHist;

typedef struct DemHistSet {
  int64_t n, cap;
  DemHist *h; /* sorted by (a, b, c) */
} DemHistSet;

int dem_hist_reserve(DemHistSet *s, int64_t cap);
int dem_hist_push(DemHistSet *s, int64_t a, int64_t b, int64_t c, const double ht[3]);
/* The same with the rolling history (hr NULL: zero). */
int dem_hist_push_r(DemHistSet *s, int64_t a, int64_t b, int64_t c, const double ht[3],
                    const double hr[3]);
void dem_hist_sort(DemHistSet *s);
/* Index of the entry with this key, or -1. */
int64_t dem_hist_find(const DemHistSet *s, int64_t a, int64_t b, int64_t c);
/* First entry with keys (a, b), or -1. */
int64_t dem_hist_find2(const DemHistSet *s, int64_t a, int64_t b);
void dem_hist_free(DemHistSet *s);
/* Particle-pair histories: save the touching pairs before a rebuild, restore after. */
int dem_hist_from_pairs(DemHistSet *s, const DemPairs *p, const int64_t *ids);
void dem_hist_to_pairs(const DemHistSet *s, DemPairs *p, const int64_t *ids);

/* The same across a rebuild that keeps the particles (same indices, so an index pair names the
 * same id pair): dem_pairs_keep puts the touching pairs of the old list into keep grouped by
 * their i (the lower id's index; keys (i, j, 0) in indices, not ids), with each particle's
 * first entry in start (n + 1); dem_pairs_carry gives each new pair of [k0, k1) its history
 * from there.  The histories are those of dem_hist_from_pairs + dem_hist_to_pairs, without
 * the sort and the binary searches; dem_pairs_carry on disjoint ranges may run on several
 * threads at once. */
int dem_pairs_keep(DemHistSet *keep, int32_t **start, int64_t *cap_start, const DemPairs *old,
                   int64_t n);
void dem_pairs_carry(DemPairs *p, const DemHistSet *keep, const int32_t *start, int64_t k0,
                     int64_t k1);

/* ---- walls and meshes --------------------------------------------------------------------- */
typedef struct DemPlane {
  double p[3], n[3]; /* a point and the unit normal pointing into the domain */
} DemPlane;

int dem_walls_parse(WearEffect *e, const char *spec, DemPlane **out, int *n);

/* One surface as the DEM sees it at the current time. */
typedef struct DemSurface {
  WearSurface *s;
  int64_t nnodes, ntris;
  const int64_t *tris;
  double *x;      /* current node positions, nnodes x 3 */
  double *x_ref;  /* node positions at the last neighbour rebuild */
  double *x_next; /* threads > 1: the next sub-step's positions, made while x is in use */
  double v[3], w[3], origin[3]; /* rigid motion */
  int accum;      /* 1: per-triangle accumulators and the draft force for this one */
} DemSurface;

/* Candidate (particle, surface, triangle) within the skin, grouped by particle (CSR). */
typedef struct DemMeshCand {
  int64_t n, cap;
  int32_t *tri, *surf;
  int64_t *start; /* nparticles + 1 */
  int64_t cap_start;
} DemMeshCand;

/* A contact of a particle with a feature of a triangle. */
typedef struct DemMeshHit {
  int surf;
  int32_t tri;
  int feature;    /* 0 face, 1 edge, 2 vertex */
  int64_t fa, fb; /* feature key: nodes of the edge (fa < fb), or the vertex (fa) */
  double q[3];    /* closest point */
  double dist;
} DemMeshHit;

int dem_mesh_candidates(DemMeshCand *mc, DemSurface *surfs, int nsurf, const DemCells *cells,
                        int64_t n, const double *x, const double *r, double skin);
void dem_mesh_candidates_free(DemMeshCand *mc);
/* The contacts of a particle with the candidate triangles, with duplicates across shared
 * edges and vertices removed: at most cap hits into hits; returns the count. */
int dem_mesh_hits(const DemSurface *surfs, const DemMeshCand *mc, int64_t i, const double p[3],
                  double radius, DemMeshHit *hits, int cap);

/* ---- integration (integrate.c) ------------------------------------------------------------ */
/* Serial (threads = 1: no OpenMP call at all). */
void dem_kick(int64_t n, double *v, double *w, const double *f, const double *t,
              const double *m, const double *r, double half_dt);
void dem_drift(int64_t n, double *x, const double *v, double dt);
/* The same on the particles [i0, i1) (a thread's range in dem.c's parallel sub-step loop):
 * kick then drift, returning the largest squared displacement from x_ref (the rebuild
 * check); and the kick, giving sleepers (asleep[i], may be NULL) zero force and torque first,
 * as dem_sleep_hold does. */
double dem_kick_drift_range(int64_t i0, int64_t i1, double *x, double *v, double *w,
                            const double *f, const double *t, const double *m, const double *r,
                            double half_dt, double dt, const double *x_ref);
void dem_kick_range(int64_t i0, int64_t i1, double *v, double *w, double *f, double *t,
                    const double *m, const double *r, double half_dt, const uint8_t *asleep);

/* small vector helpers */
static inline double dem_dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void dem_cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* ---- the effect's state (dem.c) and the force loop (forces.c) ----------------------------- */
typedef struct DemAccum {
  double *slip_force; /* N m: sum of F_n |v_t| dt per triangle of the tool */
  double *slip;       /* m: sum of |v_t| dt */
  double *impulse;    /* N s: sum of F_n dt */
  double *count;      /* 1: contacts begun */
  double *tri_impulse; /* N s, 3 per triangle: sum of F dt of the particles on each triangle in
                        * this outer step (scratch; contact_force = tri_impulse / duration) */
  double *tri_force;  /* N, 3 per triangle: the contact_force field */
  double force[3];    /* N: sum over steps of the force of the particles on the tool */
  double contacts;    /* sum over steps of the number of particle contacts on the tool */
  int64_t ncontacts_now;
  double tool_force_now[3];
} DemAccum;

/* sleep.c: particles far from the tool that came to rest (flags set each outer step) */
typedef struct DemSleep {
  double distance;   /* m: from the tool's bounding box; <= 0: sleeping off */
  double speed;      /* m/s: below it (and |w| r below it) a particle has come to rest */
  double wake;       /* m/s: a touch by a particle faster than this wakes a sleeper */
  double hold;       /* m: farther than this from the tool's swept box a particle is held
                      * (asleep whatever its motion and touches); <= 0: none */
  uint8_t *flag;     /* per particle index: 1 asleep in this outer step */
  int32_t *list;     /* the sleepers' indices */
  uint8_t *touched;  /* per particle index: touched by a moving particle in this outer step */
  int64_t *ids;      /* ids of the sleepers touched in the last outer step, sorted */
  int64_t nids, cap_ids;
  int64_t n, cap;
  DemHistSet walls;  /* the sleepers' wall and surface histories, frozen through the step */
  DemHistSet merged; /* scratch: this evaluation's wall histories with the sleepers' */
} DemSleep;

typedef struct DemState {
  DemModel model;
  int nmat;                 /* particle materials; index nmat is the wall material */
  DemMaterial mat[DEM_MAX_MATERIALS + 1];
  DemPair *pair;            /* (nmat + 1)^2 */
  DemPlane *planes;
  int nplanes;
  double g[3];
  double dt;                /* s: the step used */
  double dt_limit;          /* s: Rayleigh step of the smallest particle */
  double skin_ratio, skin;  /* skin = skin_ratio * smallest radius */
  DemSurface *surfs;
  int nsurf, tool;          /* tool: index into surfs or -1 */
  double domain[6];
  int has_domain;

  double time;              /* s */
  int64_t steps, rebuilds, escaped;
  DemCells cells;
  DemPairs pairs;
  int32_t *keep_start;      /* scratch of a rebuild: hist_pp's entries by particle index */
  int64_t cap_keep_start;
  DemPairs *pair_part;      /* threads > 1: thread t's part of a rebuild's pair list (t > 0;
                             * thread 0 builds into pairs), kept from rebuild to rebuild */
  int64_t *pair_cut;        /* threads + 1: the cells of each thread's part */
  int npart;
  DemMeshCand mc;
  double *x_ref;            /* positions at the last rebuild */
  double t_ref;             /* time of the last rebuild */
  int64_t n_ref, cap_ref;
  uint64_t gen;             /* particle generation the lists were built for */
  int forces_valid, restored;
  DemHistSet hist_pp;       /* pair histories by id at the end of an outer step and across a
                             * change of the particles or a restore; scratch of a rebuild
                             * (by index: dem_pairs_keep) */
  DemHistSet hist_w, hist_wn; /* wall and mesh contacts of the last step, and this step's */
  DemAccum acc;
  int accum_on;
  DemSleep sleep;
  int threads;              /* OpenMP threads of the force loop (1: serial, bit-identical) */
  struct DemFast *fast;     /* forces.c: particles in cell order, the threaded pair pass */
} DemState;

typedef struct DemArrays {
  int64_t n;
  double *x, *v, *w, *f, *t;
  const double *r, *m;
  const int32_t *mat;
  const int64_t *id;
} DemArrays;

/* Forces and torques at the current positions; dt_hist as in dem_hertz; accumulate: add to
 * the tool's accumulators (dt_acc seconds this evaluation stands for). */
int dem_forces(DemState *s, const DemArrays *a, double dt_hist, int accumulate, double dt_acc);
void dem_forces_free(DemState *s);
/* The same in parts for a parallel region that the caller holds (threads > 1; dem.c's
 * sub-step loop; docs/dem_performance.md, "Threads"):
 *   dem_forces_prepare (one thread; before the region and after a neighbour-list build): the
 *     cell order, the blocks, the walls pass's buffers and ranges;
 *   dem_forces_range: thread t's particles [i0, i1) of a team of nt (valid until the next
 *     prepare): its share of the walls pass, and the range the caller kicks and drifts;
 *   dem_forces_team (every thread of the team): the pair pass and the walls pass; on return
 *     the forces and torques of the thread's own range are complete (no barrier at the end);
 *   dem_forces_join (one thread, after a barrier that follows every thread's dem_forces_team
 *     and before the next evaluation): this evaluation's wall histories become the next
 *     one's, the tool's contacts go into the accumulators. */
int dem_forces_prepare(DemState *s, const DemArrays *a);
void dem_forces_range(const DemState *s, int t, int nt, int64_t n, int64_t *i0, int64_t *i1);
void dem_forces_team(DemState *s, const DemArrays *a, double dt_hist, int accumulate);
int dem_forces_join(DemState *s, int accumulate, double dt_acc);
/* Thread t's CPU time on its own range (the kick and drift; the pair pass's block, which
 * dem_forces_team begins, to the end of the kick), summed until the next cut of the blocks,
 * which puts the cut at equal measured cost (forces.c, blocks_measured).  Only where the
 * ranges are the blocks; elsewhere nothing. */
void dem_forces_range_begin(DemState *s, int t, int nt);
void dem_forces_range_end(DemState *s, int t, int nt);
/* Surface node positions at time t. */
int dem_surfaces_update(DemState *s, double t);
/* sleep.c: set the sleep flags for the coming outer step of horizon seconds (zeroes the
 * sleepers' velocities);
 * hold the sleepers in place after a force evaluation (zero their force and torque). */
int dem_sleep_update(DemState *s, const DemArrays *a, double horizon, uint64_t gen);
void dem_sleep_hold(const DemState *s, const DemArrays *a);
/* After a force evaluation: the sleepers' wall and surface histories (set aside by
 * dem_sleep_update; the force loop skips a sleeper's walls) back into hist_w, so that a
 * sleeper wakes with its springs on the floor and walls as it has them with other particles. */
int dem_sleep_keep_walls(DemState *s);
void dem_sleep_free(DemSleep *z);
/* The touched marks across a checkpoint: nothing when there are none (older checkpoints
 * read the same), else a count and the particle ids. */
int dem_sleep_checkpoint(const DemSleep *z, WearBlob *out);
/* At the end of an outer step: the touched marks by particle id. */
int dem_sleep_keep_touches(DemSleep *z, const DemArrays *a);
int dem_sleep_restore(DemSleep *z, const void *data, size_t size);
/* Particles i and j (caller's indices) touch and exactly one sleeps: when the other moves
 * faster than wake_speed the sleeper is marked to wake at the next outer step (from the force
 * loop).  Threads of the pair pass may mark one sleeper at once: an atomic write. */
static inline void dem_sleep_touch(DemState *s, const DemArrays *a, int32_t i, int32_t j) {
  const int32_t sl = s->sleep.flag[i] ? i : j, aw = s->sleep.flag[i] ? j : i;
  const double *v = a->v + 3 * aw;
  if (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] >= s->sleep.wake * s->sleep.wake) {
    uint8_t *mark = s->sleep.touched + sl;
#ifdef _OPENMP
#pragma omp atomic write
#endif
    *mark = 1;
  }
}

/* history_io.c: the particle-pair and plane-wall histories into the particle field `name`
 * (created or grown as needed; rows described there), and back: rows whose own-id entry is
 * the particle's id add the histories the plugin does not hold (*imported: how many). */
int dem_history_export(DemState *s, WearScene *scene, const DemArrays *a, const char *name);
int dem_history_import(DemState *s, WearScene *scene, const DemArrays *a, const char *name,
                       int64_t *imported);

#endif /* WEAR_DEM_H */
