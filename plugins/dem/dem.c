/* dem: discrete element method for spheres (Hertz-Mindlin no slip with rolling friction, as
 * EDEM documents it), with plane walls and rigid triangle surfaces (tools, bins) moving as
 * the core's surfaces prescribe.  Clock: time.  Each outer step advances 'duration' seconds in
 * equal steps no longer than the chosen time step.  docs/dem.md is the user guide.
 *
 * Particles are the scene's (wear_scene_particles): their material id indexes the
 * comma-separated 'materials' list.  Surfaces are all the scene's surfaces; the one named by
 * 'tool' (default: the first) gets per-triangle accumulators and the draft force series. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"
#include "phase_timers.h"
#ifdef _OPENMP
#include <omp.h>
#endif

static const WearParamSpec params[] = {
  {"time_step_fraction", WEAR_PARAM_REAL, "1", 0.15, NULL, 0, 100, 1, 0, NULL,
   "time step as a fraction of the Rayleigh step of the smallest particle (EDEM advises "
   "0.1-0.4; the seed uses 0.15); above 1 is refused with the limit"},
  {"time_step", WEAR_PARAM_REAL, "s", 0, NULL, 0, 1, 0, 0, NULL,
   "time step in seconds; 0: use time_step_fraction.  Above the Rayleigh step is refused"},
  {"duration", WEAR_PARAM_REAL, "s", 1e-3, NULL, 0, 1e6, 1, 0, NULL,
   "simulated time per outer step (split into equal steps no longer than the time step)"},
  {"gravity_x", WEAR_PARAM_REAL, "m/s^2", 0, NULL, -1e4, 1e4, 0, 0, NULL, "gravity, x"},
  {"gravity_y", WEAR_PARAM_REAL, "m/s^2", 0, NULL, -1e4, 1e4, 0, 0, NULL, "gravity, y"},
  {"gravity_z", WEAR_PARAM_REAL, "m/s^2", -9.81, NULL, -1e4, 1e4, 0, 0, NULL, "gravity, z"},
  {"rolling", WEAR_PARAM_STRING, "", 0, "standard", 0, 0, 0, 0, "standard|rvd|epsd|none",
   "rolling friction: EDEM standard (type A, torque -mu_r F_n R_i w_i/|w_i|), rvd (EDEM "
   "relative velocity dependent = LIGGGHTS cdt, -mu_r F_n R* w_rel/|w_rel|), epsd (EDEM type "
   "C = LIGGGHTS epsd2: spring k_r = S_t R*^2 capped at mu_r F_n R*, dashpot rolling_damping) "
   "or none"},
  {"rolling_damping", WEAR_PARAM_REAL, "1", 0, NULL, 0, 10, 0, 0, NULL,
   "epsd only: rolling viscous damping ratio eta_r, torque -2 eta_r sqrt(I_r k_r) w_t while "
   "the spring is below its cap (0: none, as LIGGGHTS epsd2)"},
  {"coulomb", WEAR_PARAM_STRING, "", 0, "total", 0, 0, 0, 0, "spring|total",
   "Coulomb test on spring + damping (total, LAMMPS / Chrono: |F_t| <= mu F_n always) or on "
   "the spring only, damping dropped while sliding (spring, LIGGGHTS: the first step of a "
   "contact may exceed mu F_n by c_t v_t)"},
  {"clamp_attractive", WEAR_PARAM_BOOL, "", 0, NULL, 0, 1, 0, 0, NULL,
   "clamp the damped normal force at >= 0 (off: LIGGGHTS' default, the force may turn "
   "attractive at the end of a contact; on: restitution out exceeds e, 0.6 -> ~0.63)"},
  {"restitution_map", WEAR_PARAM_STRING, "", 0, "edem", 0, 0, 0, 0, "edem|exact",
   "damping ratio from e: edem, beta = ln e / sqrt(ln^2 e + pi^2) (EDEM's formula); exact, "
   "the beta with which the Hertz spring with this damping rebounds with e (clamped or not)"},
  {"materials", WEAR_PARAM_STRING, "", 0, "seed001_soil", 0, 0, 0, 0, NULL,
   "comma-separated material names; a particle's material id indexes this list"},
  {"wall_material", WEAR_PARAM_STRING, "", 0, "65Mn", 0, 0, 0, 0, NULL,
   "material of the plane walls and surfaces"},
  {"walls", WEAR_PARAM_STRING, "", 0, "", 0, 0, 0, 0, NULL,
   "plane walls 'px, py, pz, nx, ny, nz; ...' (m, 1): a point and the normal into the domain"},
  {"tool", WEAR_PARAM_STRING, "", 0, "", 0, 0, 0, 0, NULL,
   "surface receiving the accumulators and the draft force (empty: the first surface)"},
  {"accumulate", WEAR_PARAM_BOOL, "", 0, NULL, 0, 1, 0, 0, NULL,
   "keep the per-triangle accumulators over the whole run (off: each outer step starts them "
   "at zero, so they hold the latest window of 'duration' seconds)"},
  {"skin", WEAR_PARAM_REAL, "1", 0.35, NULL, 0, 4, 1, 0, NULL,
   "neighbour-list skin as a fraction of the smallest radius"},
  {"domain", WEAR_PARAM_STRING, "m", 0, "", 0, 0, 0, 0, NULL,
   "'xlo, ylo, zlo, xhi, yhi, zhi': particles leaving it are removed after the outer step, "
   "counted and warned about (empty: no limit)"},
  {"threads", WEAR_PARAM_INT, "1", 1, NULL, 1, 256, 0, 0, NULL,
   "OpenMP threads of the force loop (pairs, plane walls and surfaces with the tool's "
   "accumulators).  Every thread count gives the same results bit for bit (a scene run "
   "with 1 or 2 threads is bit-identical)"},
  {"series", WEAR_PARAM_STRING, "", 0, "dem", 0, 0, 0, 0, NULL,
   "time series: draft force, contacts on the tool, kinetic energy, ... per outer step"},
  {"sleep_distance", WEAR_PARAM_REAL, "m", 0, NULL, 0, 1e3, 0, 0, NULL,
   "particles farther than this from the box the tool sweeps in the outer step that came to "
   "rest sleep (frozen, their contacts not evaluated) for that outer step; 0: no sleeping"},
  {"sleep_speed", WEAR_PARAM_REAL, "m/s", 5e-3, NULL, 0, 100, 1, 0, NULL,
   "a particle has come to rest when its speed and its spin times its radius are below this; "
   "a sleeper touched by a particle faster than this wakes (unless wake_speed is set)"},
  {"hold_distance", WEAR_PARAM_REAL, "m", 0, NULL, 0, 1e3, 0, 0, NULL,
   "with a tool and sleep_distance > 0: particles farther than this from the box the tool "
   "sweeps in the outer step are held in place (asleep whatever their motion; a touch does "
   "not wake them): the edge of a scene that stands for soil going on beyond it, e.g. a moving "
   "window's front face; 0: none"},
  {"history_field", WEAR_PARAM_STRING, "", 0, "", 0, 0, 0, 0, NULL,
   "particle field holding the contact histories (particle pairs and plane walls) at the end "
   "of each outer step, so that scene.save keeps them; rows the caller writes for particles "
   "it adds give them their springs (layout in docs/dem.md); empty: none (pywear.dem's "
   "soil_bin and tool_pass use 'contact_history')"},
  {"wake_speed", WEAR_PARAM_REAL, "m/s", 0, NULL, 0, 100, 0, 0, NULL,
   "a sleeper touched by a particle faster than this wakes at the next outer step; 0: "
   "sleep_speed.  Above the speeds of soil re-settling it keeps a wake from spreading"},
};

static const char *const provides[] = {"contact_force_slip", "slip_distance", "normal_impulse",
                                       "contact_count", "contact_force", NULL};

static const char *const field_names[4] = {"contact_force_slip", "slip_distance",
                                           "normal_impulse", "contact_count"};
static const char *const field_units[4] = {"N m", "m", "N s", "1"};

static void state_free(void *p) {
  DemState *s = p;
  if (!s)
    return;
  DEM_PT_REPORT();
  free(s->pair);
  free(s->planes);
  free(s->acc.tri_impulse);
  dem_sleep_free(&s->sleep);
  for (int k = 0; k < s->nsurf; k++) {
    free(s->surfs[k].x);
    free(s->surfs[k].x_ref);
    free(s->surfs[k].x_next);
  }
  free(s->surfs);
  dem_forces_free(s);
  dem_cells_free(&s->cells);
  dem_pairs_free(&s->pairs);
  free(s->keep_start);
  for (int t = 0; t < s->npart; t++)
    dem_pairs_free(&s->pair_part[t]);
  free(s->pair_part);
  free(s->pair_cut);
  dem_mesh_candidates_free(&s->mc);
  free(s->x_ref);
  dem_hist_free(&s->hist_pp);
  dem_hist_free(&s->hist_w);
  dem_hist_free(&s->hist_wn);
  free(s);
}

static int dem_create(WearEffect *e, void **state) {
  DemState *s = calloc(1, sizeof *s);
  if (!s)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the DEM state");
  s->tool = -1;
  *state = s;
  return WEAR_OK;
}

static void arrays(WearScene *scene, DemArrays *a) {
  WearParticles *p = wear_scene_particles(scene);
  a->n = wear_particles_count(p);
  a->x = wear_particles_array(p, WEAR_P_POSITION);
  a->v = wear_particles_array(p, WEAR_P_VELOCITY);
  a->w = wear_particles_array(p, WEAR_P_OMEGA);
  a->f = wear_particles_array(p, WEAR_P_FORCE);
  a->t = wear_particles_array(p, WEAR_P_TORQUE);
  a->r = wear_particles_array(p, WEAR_P_RADIUS);
  a->m = wear_particles_array(p, WEAR_P_MASS);
  a->mat = wear_particles_material(p);
  a->id = wear_particles_ids(p);
}

/* Check materials, compute the Rayleigh limit and (first time) the step. */
static int check_particles(WearEffect *e, DemState *s, const DemArrays *a) {
  if (a->n > INT32_MAX)
    return wear_effect_error(e, WEAR_ERR_RANGE, "%lld particles: at most %d",
                             (long long)a->n, INT32_MAX);
  double limit = INFINITY, rmin = INFINITY;
  int64_t imin = -1;
  for (int64_t i = 0; i < a->n; i++) {
    int32_t m = a->mat[i];
    if (m < 0 || m >= s->nmat)
      return wear_effect_error(e, WEAR_ERR_RANGE,
                               "particle %lld (id %lld): material id %d: must be in [0, %d] "
                               "(an index into materials = '%s')",
                               (long long)i, (long long)a->id[i], m, s->nmat - 1,
                               wear_effect_string(e, "materials"));
    double rho = a->m[i] / (4.0 / 3.0 * M_PI * a->r[i] * a->r[i] * a->r[i]);
    double tr = dem_rayleigh_step(a->r[i], rho, s->mat[m].G, s->mat[m].nu);
    if (tr < limit) {
      limit = tr;
      imin = i;
    }
    rmin = fmin(rmin, a->r[i]);
  }
  if (a->n == 0)
    return WEAR_OK;
  s->dt_limit = limit;
  if (s->dt == 0) {
    double dt = wear_effect_real(e, "time_step");
    if (dt == 0)
      dt = wear_effect_real(e, "time_step_fraction") * limit;
    s->dt = dt;
    s->skin = s->skin_ratio * rmin;
  }
  if (s->dt > limit)
    return wear_effect_error(
        e, WEAR_ERR_RANGE,
        "time step %.6g s is above the stable limit %.6g s (the Rayleigh step of particle %lld: "
        "R = %g m, material '%s'); time_step_fraction must be in (0, 1], time_step in (0, %.6g] "
        "s",
        s->dt, limit, (long long)imin, a->r[imin], s->mat[a->mat[imin]].name, limit);
  return WEAR_OK;
}

static int parse_domain(WearEffect *e, DemState *s) {
  const char *d = wear_effect_string(e, "domain");
  if (!d || !*d)
    return WEAR_OK;
  const char *c = d;
  for (int k = 0; k < 6; k++) {
    while (*c == ' ' || *c == ',')
      c++;
    char *end;
    s->domain[k] = strtod(c, &end);
    if (end == c || !isfinite(s->domain[k]))
      return wear_effect_error(e, WEAR_ERR_FORMAT,
                               "domain = '%s': needs 6 numbers 'xlo, ylo, zlo, xhi, yhi, zhi' "
                               "(m)",
                               d);
    c = end;
  }
  for (int k = 0; k < 3; k++)
    if (!(s->domain[k] < s->domain[k + 3]))
      return wear_effect_error(e, WEAR_ERR_RANGE, "domain = '%s': lower corner not below upper",
                               d);
  s->has_domain = 1;
  return WEAR_OK;
}

static int dem_setup(WearEffect *e, void *state, WearScene *scene) {
  DemState *s = state;
  const char *roll = wear_effect_string(e, "rolling");
  s->model.rolling = !strcmp(roll, "standard") ? DEM_ROLL_STANDARD
                     : !strcmp(roll, "rvd")    ? DEM_ROLL_RVD
                     : !strcmp(roll, "epsd")   ? DEM_ROLL_EPSD
                                               : DEM_ROLL_NONE;
  s->model.roll_damping = wear_effect_real(e, "rolling_damping");
  s->threads = (int)wear_effect_int(e, "threads");
  s->model.coulomb =
      !strcmp(wear_effect_string(e, "coulomb"), "total") ? DEM_COULOMB_TOTAL : DEM_COULOMB_SPRING;
  s->model.clamp = wear_effect_bool(e, "clamp_attractive");
  int restmap = !strcmp(wear_effect_string(e, "restitution_map"), "exact") ? DEM_REST_EXACT
                                                                           : DEM_REST_EDEM;
  s->g[0] = wear_effect_real(e, "gravity_x");
  s->g[1] = wear_effect_real(e, "gravity_y");
  s->g[2] = wear_effect_real(e, "gravity_z");
  s->skin_ratio = wear_effect_real(e, "skin");
  s->sleep.distance = wear_effect_real(e, "sleep_distance");
  s->sleep.speed = wear_effect_real(e, "sleep_speed");
  int rc = parse_domain(e, s);
  if (rc)
    return rc;
  /* materials */
  char names[1024];
  snprintf(names, sizeof names, "%s", wear_effect_string(e, "materials"));
  s->nmat = 0;
  char *save = NULL;
  for (char *tok = strtok_r(names, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
    if (s->nmat == DEM_MAX_MATERIALS)
      return wear_effect_error(e, WEAR_ERR_RANGE, "materials: at most %d", DEM_MAX_MATERIALS);
    rc = dem_material_read(e, scene, tok, &s->mat[s->nmat]);
    if (rc)
      return rc;
    s->nmat++;
  }
  if (s->nmat == 0)
    return wear_effect_error(e, WEAR_ERR_ARGUMENT, "materials = '': give at least one name");
  rc = dem_material_read(e, scene, wear_effect_string(e, "wall_material"), &s->mat[s->nmat]);
  if (rc)
    return rc;
  const int nm1 = s->nmat + 1;
  free(s->pair);
  s->pair = calloc((size_t)nm1 * nm1, sizeof *s->pair);
  if (!s->pair)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the pair table");
  for (int a = 0; a < nm1; a++)
    for (int b = a; b < nm1; b++) {
      if (a == s->nmat && b == s->nmat) /* wall-wall: never used */
        continue;
      rc = dem_pair_make(e, scene, &s->mat[a], &s->mat[b], restmap, s->model.clamp,
                         &s->pair[a * nm1 + b]);
      if (rc)
        return rc;
      s->pair[b * nm1 + a] = s->pair[a * nm1 + b];
    }
  free(s->planes);
  s->planes = NULL;
  rc = dem_walls_parse(e, wear_effect_string(e, "walls"), &s->planes, &s->nplanes);
  if (rc)
    return rc;
  /* surfaces */
  int ns = wear_scene_surface_count(scene);
  s->surfs = calloc(ns > 0 ? (size_t)ns : 1, sizeof *s->surfs);
  if (!s->surfs)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for surfaces");
  const char *tool = wear_effect_string(e, "tool");
  s->tool = -1;
  for (int k = 0; k < ns; k++) {
    DemSurface *S = &s->surfs[k];
    S->s = wear_scene_surface_at(scene, k);
    S->nnodes = wear_surface_node_count(S->s);
    S->ntris = wear_surface_tri_count(S->s);
    S->tris = wear_surface_tris(S->s);
    S->x = malloc((size_t)(S->nnodes ? S->nnodes : 1) * 3 * sizeof *S->x);
    S->x_ref = malloc((size_t)(S->nnodes ? S->nnodes : 1) * 3 * sizeof *S->x_ref);
    S->x_next = malloc((size_t)(S->nnodes ? S->nnodes : 1) * 3 * sizeof *S->x_next);
    s->nsurf = k + 1;
    if (!S->x || !S->x_ref || !S->x_next)
      return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for surface '%s'",
                               wear_surface_name(S->s));
    if (S->ntris > INT32_MAX)
      return wear_effect_error(e, WEAR_ERR_RANGE, "surface '%s': %lld triangles, at most %d",
                               wear_surface_name(S->s), (long long)S->ntris, INT32_MAX);
    wear_surface_get_motion(S->s, S->v, S->w, S->origin);
    if ((!*tool && s->tool < 0) || (*tool && !strcmp(tool, wear_surface_name(S->s))))
      s->tool = k;
  }
  if (*tool && s->tool < 0)
    return wear_effect_error(e, WEAR_ERR_KEY, "tool = '%s': no such surface (%d surfaces)", tool,
                             ns);
  if (s->tool >= 0) {
    DemSurface *T = &s->surfs[s->tool];
    T->accum = 1;
    double *slot[4];
    for (int f = 0; f < 4; f++) {
      WearField *fld;
      rc = wear_scene_add_field(scene, field_names[f], field_units[f], WEAR_LOC_SURFACE, 1,
                                wear_surface_name(T->s), &fld);
      if (rc)
        return rc;
      slot[f] = wear_field_data(fld);
    }
    s->acc.slip_force = slot[0];
    s->acc.slip = slot[1];
    s->acc.impulse = slot[2];
    s->acc.count = slot[3];
    /* the mean force of the particles on each triangle over the outer step (N, 3 components),
     * the load the elastic plugin puts on the tool */
    WearField *ff;
    rc = wear_scene_add_field(scene, "contact_force", "N", WEAR_LOC_SURFACE, 3,
                              wear_surface_name(T->s), &ff);
    if (rc)
      return rc;
    s->acc.tri_force = wear_field_data(ff);
    free(s->acc.tri_impulse);
    s->acc.tri_impulse = calloc((size_t)(T->ntris ? T->ntris : 1) * 3, sizeof(double));
    if (!s->acc.tri_impulse)
      return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for contact_force");
    s->accum_on = 1;
  }
  DemArrays a;
  arrays(scene, &a);
  rc = check_particles(e, s, &a);
  if (rc)
    return rc;
  if (s->dt > 0)
    wear_effect_log(e, WEAR_LOG_INFO,
                    "time step %.6g s = %.4g of the Rayleigh step %.6g s; %d materials, %d "
                    "walls, %d surfaces",
                    s->dt, s->dt / s->dt_limit, s->dt_limit, s->nmat, s->nplanes, s->nsurf);
  return WEAR_OK;
}

/* A neighbour-list build from the positions xb at time tb, in three parts (rebuild; the
 * threaded loop runs the middle one on every thread): the histories set aside and the cells
 * (rebuild_start), the pair list with its histories, the surfaces' candidates (rebuild_end).
 * keep_hist: the histories by id are in hist_pp already (the particles changed, or a
 * restart); else the particles are those of the current list and its histories are carried
 * by index (*by_index). */
static int rebuild_start(DemState *s, const DemArrays *a, const double *xb, double tb,
                         int keep_hist, int *by_index_out) {
  DEM_PT(DEM_PT_RB_HIST);
  const int by_index = !keep_hist && s->n_ref == a->n;
  *by_index_out = by_index;
  if (by_index) {
    if (dem_pairs_keep(&s->hist_pp, &s->keep_start, &s->cap_keep_start, &s->pairs, a->n))
      return WEAR_ERR_MEMORY;
  } else if (!keep_hist && dem_hist_from_pairs(&s->hist_pp, &s->pairs, a->id))
    return WEAR_ERR_MEMORY;
  if (a->n > s->cap_ref) {
    double *g = realloc(s->x_ref, (size_t)a->n * 3 * sizeof *g);
    if (!g)
      return WEAR_ERR_MEMORY;
    s->x_ref = g;
    s->cap_ref = a->n;
  }
  if (a->n)
    memmove(s->x_ref, xb, (size_t)a->n * 3 * sizeof *xb);
  s->n_ref = a->n;
  s->t_ref = tb;
  DEM_PT(DEM_PT_RB_CELLS);
  double rmax = 0;
  for (int64_t i = 0; i < a->n; i++)
    rmax = fmax(rmax, a->r[i]);
  if (dem_cells_build(&s->cells, a->n, s->x_ref, 2 * rmax + s->skin))
    return WEAR_ERR_MEMORY;
  return WEAR_OK;
}

static int rebuild_end(DemState *s, const DemArrays *a, double tb) {
  s->hist_pp.n = 0;
  DEM_PT(DEM_PT_RB_MESH);
  if (s->nsurf) {
    if (dem_surfaces_update(s, tb))
      return WEAR_ERR_ARGUMENT;
    for (int k = 0; k < s->nsurf; k++)
      memcpy(s->surfs[k].x_ref, s->surfs[k].x, (size_t)s->surfs[k].nnodes * 3 * sizeof(double));
    if (dem_mesh_candidates(&s->mc, s->surfs, s->nsurf, &s->cells, a->n, s->x_ref, a->r,
                            s->skin))
      return WEAR_ERR_MEMORY;
    if (dem_surfaces_update(s, s->time))
      return WEAR_ERR_ARGUMENT;
  }
  s->rebuilds++;
  return WEAR_OK;
}

static int rebuild(DemState *s, const DemArrays *a, const double *xb, double tb, int keep_hist) {
  int by_index;
  if (rebuild_start(s, a, xb, tb, keep_hist, &by_index))
    return WEAR_ERR_MEMORY;
  DEM_PT(DEM_PT_RB_PAIRS);
  if (dem_pairs_build(&s->pairs, &s->cells, a->n, s->x_ref, a->r, a->id, s->skin))
    return WEAR_ERR_MEMORY;
  DEM_PT(DEM_PT_RB_HTOP);
  if (by_index)
    dem_pairs_carry(&s->pairs, &s->hist_pp, s->keep_start, 0, s->pairs.n);
  else
    dem_hist_to_pairs(&s->hist_pp, &s->pairs, a->id);
  return rebuild_end(s, a, tb);
}

/* threads > 1, in the parallel loop: the middle part of a rebuild, by every thread of the team
 * on its range of cells (rebuild_split, by one thread before): its pairs with their carried
 * histories, thread 0 straight into the list, the others into their own buffers (kept from
 * rebuild to rebuild: no allocation in the common case) that rebuild_join copies behind in
 * thread order, which is the serial list.  Returns the thread's error. */
static int rebuild_split(DemState *s, int nt) {
  if (s->npart < nt) {
    DemPairs *g = realloc(s->pair_part, (size_t)nt * sizeof *g);
    if (!g)
      return WEAR_ERR_MEMORY;
    memset(g + s->npart, 0, (size_t)(nt - s->npart) * sizeof *g);
    s->pair_part = g;
    int64_t *c = realloc(s->pair_cut, (size_t)(nt + 1) * sizeof *c);
    if (!c)
      return WEAR_ERR_MEMORY;
    s->pair_cut = c;
    s->npart = nt;
  }
  s->pairs.n = 0;
  s->pairs.version++;
  return dem_cells_split(&s->cells, s->n_ref, nt, s->pair_cut);
}

static int rebuild_part(DemState *s, const DemArrays *a, int t) {
  DemPairs *P = t == 0 ? &s->pairs : &s->pair_part[t];
  /* built in a copy on this thread's stack: the list's count changes at every pair, and in
   * the state it shares a cache line with what the other threads read (the cells), which
   * made two threads together as slow as one (false sharing) */
  DemPairs L = *P;
  if (t > 0)
    L.n = 0;
  const DemCells cells = s->cells;
  int rc = dem_pairs_build_cells(&L, &cells, s->pair_cut[t], s->pair_cut[t + 1], s->x_ref, a->r,
                                 a->id, s->skin);
  if (!rc)
    dem_pairs_carry(&L, &s->hist_pp, s->keep_start, 0, L.n);
  *P = L;
  return rc;
}

/* One thread, after every part: room for the whole list; *at: where each part goes. */
static int rebuild_join(DemState *s, int nt, int64_t *at) {
  int64_t total = s->pairs.n;
  for (int t = 1; t < nt; t++) {
    at[t] = total;
    total += s->pair_part[t].n;
  }
  if (dem_pairs_reserve(&s->pairs, total))
    return WEAR_ERR_MEMORY;
  s->pairs.n = total;
  return WEAR_OK;
}

/* Largest squared displacement of a surface node since the last rebuild. */
static double surface_shift2(const DemState *s) {
  double ds = 0;
  for (int k = 0; k < s->nsurf; k++) {
    const DemSurface *S = &s->surfs[k];
    for (int64_t v = 0; v < S->nnodes; v++) {
      double d[3] = {S->x[3 * v] - S->x_ref[3 * v], S->x[3 * v + 1] - S->x_ref[3 * v + 1],
                     S->x[3 * v + 2] - S->x_ref[3 * v + 2]};
      ds = fmax(ds, dem_dot(d, d));
    }
  }
  return ds;
}

/* The skin is used up: from the largest squared displacements of a particle and of a surface
 * node since the last rebuild (a max is exact in any order: threads change nothing). */
static int rebuild_due(const DemState *s, double dp2, double ds2) {
  const double dp = sqrt(dp2), ds = sqrt(ds2);
  return 2 * dp > s->skin || dp + ds > s->skin;
}

static int need_rebuild(const DemState *s, const DemArrays *a) {
  double dp = 0;
  for (int64_t i = 0; i < a->n; i++) {
    double d[3] = {a->x[3 * i] - s->x_ref[3 * i], a->x[3 * i + 1] - s->x_ref[3 * i + 1],
                   a->x[3 * i + 2] - s->x_ref[3 * i + 2]};
    dp = fmax(dp, dem_dot(d, d));
  }
  return rebuild_due(s, dp, surface_shift2(s));
}

static int nonfinite(WearEffect *e, DemState *s, const DemArrays *a) {
  for (int64_t i = 0; i < a->n; i++)
    for (int k = 0; k < 3; k++)
      if (!isfinite(a->v[3 * i + k]) || !isfinite(a->x[3 * i + k]) ||
          !isfinite(a->w[3 * i + k])) {
        int fbad = !isfinite(a->f[3 * i]) || !isfinite(a->f[3 * i + 1]) ||
                   !isfinite(a->f[3 * i + 2]);
        return wear_effect_error(
            e, WEAR_ERR_SOLVER,
            "non-finite state found at step %lld (t = %.9g s; checked every 64 steps): particle "
            "%lld (id %lld), position (%g, %g, %g) m, velocity (%g, %g, %g) m/s, force (%g, %g, "
            "%g) N; cause: %s (time step %.6g s, stable limit %.6g s)",
            (long long)s->steps, s->time, (long long)i, (long long)a->id[i], a->x[3 * i],
            a->x[3 * i + 1], a->x[3 * i + 2], a->v[3 * i], a->v[3 * i + 1], a->v[3 * i + 2],
            a->f[3 * i], a->f[3 * i + 1], a->f[3 * i + 2],
            fbad ? "a non-finite contact force (an overlap too deep or a step too long)"
                 : "a non-finite velocity, spin or position while the forces are finite "
                   "(set by the caller, or carried from an earlier step)",
            s->dt, s->dt_limit);
      }
  return WEAR_OK;
}

static int remove_escaped(WearEffect *e, DemState *s, WearScene *scene) {
  DemArrays a;
  arrays(scene, &a);
  int64_t out = 0;
  for (int64_t i = 0; i < a.n; i++)
    for (int k = 0; k < 3; k++)
      if (a.x[3 * i + k] < s->domain[k] || a.x[3 * i + k] > s->domain[k + 3]) {
        out++;
        break;
      }
  if (!out)
    return WEAR_OK;
  uint8_t *flag = calloc((size_t)a.n, 1);
  if (!flag)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory removing particles");
  for (int64_t i = 0; i < a.n; i++)
    for (int k = 0; k < 3; k++)
      if (a.x[3 * i + k] < s->domain[k] || a.x[3 * i + k] > s->domain[k + 3])
        flag[i] = 1;
  int rc = wear_particles_remove(wear_scene_particles(scene), flag);
  free(flag);
  if (rc)
    return rc;
  s->escaped += out;
  wear_effect_log(e, WEAR_LOG_WARNING, "%lld particles left the domain at t = %.6g s: removed "
                  "(%lld so far)", (long long)out, s->time, (long long)s->escaped);
  return WEAR_OK;
}

static int history_error(WearEffect *e, int rc, const char *what) {
  const char *name = wear_effect_string(e, "history_field");
  if (rc == WEAR_ERR_MEMORY)
    return wear_effect_error(e, rc, "out of memory for the contact histories (history_field = "
                             "'%s')", name);
  return wear_effect_error(e, rc,
                           "history_field = '%s': could not %s it: it must be a particle field "
                           "of 2 + 7 k components (own id, slots used, then per slot partner "
                           "id or -1 - wall, ht (m, 3), hr (N m, 3)), at most k slots used and "
                           "no particle its own partner; give another name or '' for none",
                           name, what);
}

/* Shift of the surfaces' next positions (x_next) since the last rebuild, as surface_shift2. */
static double surface_shift2_next(const DemState *s) {
  double ds = 0;
  for (int k = 0; k < s->nsurf; k++) {
    const DemSurface *S = &s->surfs[k];
    for (int64_t v = 0; v < S->nnodes; v++) {
      double d[3] = {S->x_next[3 * v] - S->x_ref[3 * v], S->x_next[3 * v + 1] - S->x_ref[3 * v + 1],
                     S->x_next[3 * v + 2] - S->x_ref[3 * v + 2]};
      ds = fmax(ds, dem_dot(d, d));
    }
  }
  return ds;
}

/* The clock and the surfaces to the next sub-step: x_next becomes x. */
static void advance_to(DemState *s, double t) {
  s->time = t;
  for (int k = 0; k < s->nsurf; k++) {
    double *x = s->surfs[k].x;
    s->surfs[k].x = s->surfs[k].x_next;
    s->surfs[k].x_next = x;
  }
}

/* The sub-steps of an outer step with threads > 1, all in one parallel region, so that the
 * threads are woken once per outer step instead of once per phase (a thread that waits
 * without spinning, OMP_WAIT_POLICY=passive, sleeps at every join; docs/dem_performance.md).
 * The serial loop's phases in the same order; each thread owns a range of particles
 * (dem_forces_range: in place, its block of the pair pass) for its walls pass, its kicks, its
 * drift and its share of the rebuild check, so that these need no barrier between them.  Per
 * sub-step:
 *   1. one thread computes the surfaces at the new time into x_next (and their shift since
 *      the last rebuild) while every thread kicks and drifts its range, keeping its largest
 *      displacement; barrier 1 (the rebuild check needs every particle);
 *   2. every thread takes the max over the threads (the same answer on each); one thread sets
 *      the clock, swaps x_next in (nobody reads the surfaces until barrier 2) and joins the
 *      last evaluation's wall histories and tool contacts; on a rebuild (every ~70 sub-steps
 *      with the peer's tool) it sets the histories aside and builds the cells, then every
 *      thread builds the pairs of its range of cells (rebuild_part; two barriers and a join),
 *      and one thread the surfaces' candidates and the cell order while the others wait;
 *   3. dem_forces_team: the cross pairs (barrier 2), then each thread its block and the walls
 *      of its range (plus a barrier for the gather when the caller's order is not local, and
 *      one after the blocks when they are not the ranges);
 *   4. every thread kicks its range.  Every 64 sub-steps and at the last: a barrier, the join
 *      and the non-finite check by one thread (two more).
 * Two per sub-step then, against sixteen with one parallel region per phase (measured:
 * bench/dem_threads.sh with COUNT_SYNC=1).  Every number goes through the serial loop's
 * expressions in the serial order, so the result is bit-identical to threads = 1.  An error
 * is noted by the thread that meets it and acted on by all after the next barrier. */
static int substeps_team(WearEffect *e, DemState *s, DemArrays *a, int64_t nsub, double dt,
                         double t0) {
  const int T = s->threads, accumulate = s->tool >= 0;
  const uint8_t *asleep = s->sleep.n ? s->sleep.flag : NULL;
  double *part = calloc((size_t)T * 8, sizeof *part); /* per thread, a cache line apart */
  /* a threaded rebuild: where each thread's part of the pair list goes, then its error */
  int64_t *part_at = calloc((size_t)T * 2, sizeof *part_at);
  if (!part || !part_at || dem_forces_prepare(s, a)) {
    free(part);
    free(part_at);
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory in the force loop");
  }
  int rb_team = 0; /* the rebuild's pair list is made by the team (set by one thread) */
  int rc_surf = 0, rc_rebuild = 0, rc_check = 0;
  /* the join's error, by the parity of the sub-step that joins: the join after barrier 1 of
   * sub-step k writes rc_join[k & 1] while the others may still be reading rc_join[(k - 1) &
   * 1] there, so no thread can see an error that another has not (and wait for it alone) */
  int rc_join[2] = {0, 0};
  /* written by step k + 1's first single only after barrier 2 of step k, which follows every
   * read of step k's values */
  double ds2 = 0, t_next = t0;
#pragma omp parallel num_threads(T)
  {
    int t = 0, nt = 1, pending = 0; /* pending: the last evaluation is not joined yet */
#ifdef _OPENMP
    t = omp_get_thread_num();
    nt = omp_get_num_threads();
#endif
    for (int64_t k = 0; k < nsub; k++) {
      int64_t i0, i1;
      dem_forces_range(s, t, nt, a->n, &i0, &i1);
#pragma omp single nowait
      {
        DEM_PT(DEM_PT_SURF_NEXT);
        t_next = t0 + (double)(k + 1) * dt;
        for (int q = 0; q < s->nsurf; q++)
          if (wear_surface_positions(s->surfs[q].s, t_next, s->surfs[q].x_next) != WEAR_OK)
            rc_surf = 1;
        ds2 = surface_shift2_next(s);
      }
      DEM_PT(DEM_PT_KICKDRIFT);
      dem_forces_range_begin(s, t, nt);
      part[8 * t] = dem_kick_drift_range(i0, i1, a->x, a->v, a->w, a->f, a->t, a->m, a->r,
                                         0.5 * dt, dt, s->x_ref);
      dem_forces_range_end(s, t, nt);
      DEM_PT(DEM_PT_WAIT1);
#pragma omp barrier
      DEM_PT_SYNC();
      DEM_PT(DEM_PT_OTHER);
      if (rc_surf || rc_join[(k - 1) & 1]) /* the same on every thread: all leave together */
        break;
      double dp2 = 0;
      for (int q = 0; q < nt; q++)
        dp2 = fmax(dp2, part[8 * q]);
      if (rebuild_due(s, dp2, ds2)) {
        DEM_PT(DEM_PT_WAIT_RB);
#pragma omp single
        {
          DEM_PT(DEM_PT_JOIN);
          DEM_PT_SUBSTEP(1);
          advance_to(s, t_next);
          if (pending)
            rc_join[k & 1] = dem_forces_join(s, accumulate, dt);
          if (!rc_join[k & 1] && pending && s->sleep.n)
            rc_join[k & 1] = dem_sleep_keep_walls(s);
          rb_team = 0;
          if (!rc_join[k & 1]) {
            int by_index;
            rc_rebuild = rebuild_start(s, a, a->x, s->time, 0, &by_index);
            if (!rc_rebuild && by_index) {
              rc_rebuild = rebuild_split(s, nt);
              rb_team = !rc_rebuild;
            } else if (!rc_rebuild) { /* not met in this loop: by id, on this thread */
              DEM_PT(DEM_PT_RB_PAIRS);
              if (dem_pairs_build(&s->pairs, &s->cells, a->n, s->x_ref, a->r, a->id, s->skin))
                rc_rebuild = WEAR_ERR_MEMORY;
              else
                dem_hist_to_pairs(&s->hist_pp, &s->pairs, a->id);
            }
          }
          DEM_PT(DEM_PT_WAIT_RB);
        }
        DEM_PT_SYNC();
        if (rb_team) { /* the pair list by all (rebuild_part), joined in thread order */
          DEM_PT(DEM_PT_RB_PAIRS);
          part_at[T + t] = rebuild_part(s, a, t);
          DEM_PT(DEM_PT_WAIT_RB);
#pragma omp barrier
          DEM_PT_SYNC();
#pragma omp single
          {
            DEM_PT(DEM_PT_RB_PAIRS);
            for (int q = 0; q < nt; q++)
              if (part_at[T + q])
                rc_rebuild = WEAR_ERR_MEMORY;
            if (!rc_rebuild)
              rc_rebuild = rebuild_join(s, nt, part_at);
            DEM_PT(DEM_PT_WAIT_RB);
          }
          DEM_PT_SYNC();
          DEM_PT(DEM_PT_RB_PAIRS);
          if (!rc_rebuild && t > 0)
            dem_pairs_append(&s->pairs, part_at[t], &s->pair_part[t]);
          DEM_PT(DEM_PT_WAIT_RB);
#pragma omp barrier
          DEM_PT_SYNC();
        }
#pragma omp single
        {
          if (!rc_join[k & 1] && !rc_rebuild)
            rc_rebuild = rebuild_end(s, a, s->time);
          DEM_PT(DEM_PT_RB_PREP);
          if (!rc_join[k & 1] && !rc_rebuild)
            rc_rebuild = dem_forces_prepare(s, a);
          s->steps++; /* counted as the serial loop does, before this step's check */
          DEM_PT(DEM_PT_WAIT_RB);
        }
        DEM_PT_SYNC();
        DEM_PT(DEM_PT_OTHER);
        if (rc_rebuild || rc_join[k & 1])
          break;
      } else {
#pragma omp single nowait
        {
          DEM_PT(DEM_PT_JOIN);
          DEM_PT_SUBSTEP(0);
          advance_to(s, t_next);
          if (pending)
            rc_join[k & 1] = dem_forces_join(s, accumulate, dt);
          if (!rc_join[k & 1] && pending && s->sleep.n)
            rc_join[k & 1] = dem_sleep_keep_walls(s);
          s->steps++;
        }
      }
      dem_forces_team(s, a, dt, accumulate);
      DEM_PT(DEM_PT_KICK);
      dem_forces_range(s, t, nt, a->n, &i0, &i1); /* a rebuild may have moved it */
      dem_kick_range(i0, i1, a->v, a->w, a->f, a->t, a->m, a->r, 0.5 * dt, asleep);
      dem_forces_range_end(s, t, nt); /* begun by dem_forces_team */
      pending = 1;
      if ((k & 63) == 63 || k == nsub - 1) {
        DEM_PT(DEM_PT_WAIT3);
#pragma omp barrier
        DEM_PT_SYNC();
#pragma omp single
        {
          DEM_PT(DEM_PT_CHECK);
          if (!rc_join[k & 1]) /* keep an error of the join after barrier 1 */
            rc_join[k & 1] = dem_forces_join(s, accumulate, dt);
          if (!rc_join[k & 1] && s->sleep.n)
            rc_join[k & 1] = dem_sleep_keep_walls(s);
          if (!rc_join[k & 1])
            rc_check = nonfinite(e, s, a);
          DEM_PT(DEM_PT_WAIT3);
        }
        DEM_PT_SYNC();
        DEM_PT(DEM_PT_OTHER);
        pending = 0;
        if (rc_check || rc_join[k & 1])
          break;
      }
    }
    DEM_PT(DEM_PT_OTHER);
  }
  free(part);
  free(part_at);
  if (rc_surf)
    return wear_effect_error(e, WEAR_ERR_ARGUMENT, "surface positions failed");
  if (rc_rebuild)
    return wear_effect_error(e, rc_rebuild, "out of memory rebuilding the neighbour lists");
  if (rc_join[0] || rc_join[1])
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory in the force loop");
  return rc_check;
}

static int dem_step(WearEffect *e, void *state, WearScene *scene, double *advance) {
  DemState *s = state;
  DemArrays a;
  arrays(scene, &a);
  int rc;
  WearParticles *wp = wear_scene_particles(scene);
  uint64_t gen = wear_particles_generation(wp);
  const double duration = wear_effect_real(e, "duration");
  rc = nonfinite(e, s, &a); /* a caller's NaN is reported before it reaches the cells */
  if (rc)
    return rc;
  if (gen != s->gen || s->dt == 0) {
    rc = check_particles(e, s, &a);
    if (rc)
      return rc;
  }
  if (s->dt == 0) { /* no particles yet: just advance the clock (surfaces move) */
    s->time += duration;
    *advance = duration;
    return WEAR_OK;
  }
  if (s->restored && gen != s->gen && s->n_ref == a.n) {
    /* first step after a restart: rebuild exactly the lists the run had */
    rc = rebuild(s, &a, s->x_ref, s->t_ref, 1);
    s->rebuilds--;
    if (rc)
      return wear_effect_error(e, rc, "out of memory rebuilding the neighbour lists");
    s->gen = gen;
  }
  s->restored = 0;
  if (gen != s->gen) { /* particles added or removed: the pair list's indices are stale, the
                        * histories saved by id at the end of the last outer step are not */
    int64_t imported;
    rc = dem_history_import(s, scene, &a, wear_effect_string(e, "history_field"), &imported);
    if (rc)
      return history_error(e, rc, "read");
    rc = rebuild(s, &a, a.x, s->time, 1);
    if (rc)
      return wear_effect_error(e, rc, "out of memory rebuilding the neighbour lists");
    s->gen = gen;
    if (!s->forces_valid) {
      if (dem_surfaces_update(s, s->time))
        return wear_effect_error(e, WEAR_ERR_ARGUMENT, "surface positions failed");
      rc = dem_forces(s, &a, 0.0, 0, 0.0);
      if (rc)
        return wear_effect_error(e, rc, "out of memory in the force loop");
      s->forces_valid = 1;
    }
  }
  int64_t nsub = (int64_t)ceil(duration / s->dt * (1 - 1e-12));
  if (nsub < 1)
    nsub = 1;
  const double dt = duration / (double)nsub;
  if (s->accum_on && !wear_effect_bool(e, "accumulate")) {
    int64_t nt = s->surfs[s->tool].ntris;
    memset(s->acc.slip_force, 0, (size_t)nt * sizeof(double));
    memset(s->acc.slip, 0, (size_t)nt * sizeof(double));
    memset(s->acc.impulse, 0, (size_t)nt * sizeof(double));
    memset(s->acc.count, 0, (size_t)nt * sizeof(double));
  }
  if (s->acc.tri_impulse) /* contact_force is always the mean over this outer step */
    memset(s->acc.tri_impulse, 0, (size_t)s->surfs[s->tool].ntris * 3 * sizeof(double));
  memset(s->acc.force, 0, sizeof s->acc.force);
  s->acc.contacts = 0;
  for (int k = 0; k < s->nsurf; k++) /* the motion may be changed between outer steps */
    wear_surface_get_motion(s->surfs[k].s, s->surfs[k].v, s->surfs[k].w, s->surfs[k].origin);
  /* the sleep settings cannot change after setup (the core refuses a parameter set then);
   * read here, next to their use, as the step reads its other parameters */
  s->sleep.distance = wear_effect_real(e, "sleep_distance");
  s->sleep.speed = wear_effect_real(e, "sleep_speed");
  s->sleep.wake = wear_effect_real(e, "wake_speed");
  s->sleep.hold = wear_effect_real(e, "hold_distance");
  if (s->sleep.wake <= 0)
    s->sleep.wake = s->sleep.speed;
  s->sleep.n = 0;
  if (s->sleep.distance > 0) {
    if (s->nsurf && dem_surfaces_update(s, s->time))
      return wear_effect_error(e, WEAR_ERR_ARGUMENT, "surface positions failed");
    if (dem_sleep_update(s, &a, duration, gen))
      return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for the sleep flags");
    dem_sleep_hold(s, &a);
  }
  const double t0 = s->time;
  if (s->threads > 1) {
    rc = substeps_team(e, s, &a, nsub, dt, t0);
    if (rc)
      return rc;
  }
  for (int64_t k = 0; k < nsub && s->threads == 1; k++) { /* serial: no OpenMP call */
    DEM_PT(DEM_PT_KICKDRIFT);
    dem_kick(a.n, a.v, a.w, a.f, a.t, a.m, a.r, 0.5 * dt);
    dem_drift(a.n, a.x, a.v, dt);
    s->time = t0 + (double)(k + 1) * dt;
    DEM_PT(DEM_PT_SURF_NEXT);
    if (s->nsurf && dem_surfaces_update(s, s->time))
      return wear_effect_error(e, WEAR_ERR_ARGUMENT, "surface positions failed");
    DEM_PT(DEM_PT_CHECK);
    const int due = need_rebuild(s, &a);
    DEM_PT_SUBSTEP(due);
    if (due) {
      rc = rebuild(s, &a, a.x, s->time, 0);
      if (rc)
        return wear_effect_error(e, rc, "out of memory rebuilding the neighbour lists");
      DEM_PT(DEM_PT_RB_PREP);
    }
    rc = dem_forces(s, &a, dt, s->tool >= 0, dt);
    if (rc)
      return wear_effect_error(e, rc, "out of memory in the force loop");
    DEM_PT(DEM_PT_KICK);
    if (s->sleep.n) {
      dem_sleep_hold(s, &a);
      if (dem_sleep_keep_walls(s))
        return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory keeping the sleepers' "
                                 "wall contacts");
    }
    dem_kick(a.n, a.v, a.w, a.f, a.t, a.m, a.r, 0.5 * dt);
    s->steps++;
    if ((k & 63) == 63 || k == nsub - 1) {
      DEM_PT(DEM_PT_CHECK);
      rc = nonfinite(e, s, &a);
      if (rc)
        return rc;
    }
  }
  DEM_PT(DEM_PT_OTHER);
  s->time = t0 + duration;
  *advance = duration;
  if (dem_sleep_keep_touches(&s->sleep, &a))
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory keeping the sleepers' touches");
  if (s->acc.tri_impulse)
    for (int64_t k = 0; k < 3 * s->surfs[s->tool].ntris; k++)
      s->acc.tri_force[k] = s->acc.tri_impulse[k] / duration;
  /* series */
  double ke = 0;
  for (int64_t i = 0; i < a.n; i++) {
    const double *v = a.v + 3 * i, *w = a.w + 3 * i;
    ke += 0.5 * a.m[i] * dem_dot(v, v) + 0.2 * a.m[i] * a.r[i] * a.r[i] * dem_dot(w, w);
  }
  /* the pair histories by particle id, for a checkpoint and for a change of the particles
   * (removal shifts indices) before the next outer step */
  if (dem_hist_from_pairs(&s->hist_pp, &s->pairs, a.id))
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory saving contact histories");
  if (s->has_domain) {
    rc = remove_escaped(e, s, scene);
    if (rc)
      return rc;
  }
  arrays(scene, &a); /* escaped particles may have gone */
  rc = dem_history_export(s, scene, &a, wear_effect_string(e, "history_field"));
  if (rc)
    return history_error(e, rc, "write");
  double row[16] = {s->time,
                    s->acc.force[0] / (double)nsub,
                    s->acc.force[1] / (double)nsub,
                    s->acc.force[2] / (double)nsub,
                    s->acc.contacts / (double)nsub,
                    (double)s->acc.ncontacts_now,
                    s->acc.tool_force_now[0],
                    s->acc.tool_force_now[1],
                    s->acc.tool_force_now[2],
                    ke,
                    (double)wear_particles_count(wp),
                    s->dt,
                    dt,
                    s->dt_limit,
                    (double)s->rebuilds,
                    (double)s->sleep.n};
  return wear_scene_series_append(
      scene, wear_effect_string(e, "series"),
      "time[s],force_x[N],force_y[N],force_z[N],contacts[1],contacts_end[1],force_end_x[N],"
      "force_end_y[N],force_end_z[N],kinetic_energy[J],particles[1],time_step[s],"
      "substep[s],rayleigh_step[s],rebuilds[1],sleeping[1]",
      16, row);
}

/* ---- checkpoint: header, x_ref, pair and wall histories ----------------------------------- */
typedef struct DemCkHeader {
  uint64_t magic, version;
  double time, dt, dt_limit, skin, t_ref;
  int64_t steps, rebuilds, escaped, n_ref, npp, nw;
  int64_t forces_valid;
} DemCkHeader;

#define DEM_CK_MAGIC 0x57454152444d3031ull /* "WEARDM01" */

static int dem_checkpoint(WearEffect *e, void *state, WearBlob *out) {
  (void)e;
  DemState *s = state;
  /* the pair histories by particle id, as saved at the end of the last outer step */
  const DemHistSet *pp = &s->hist_pp;
  DemCkHeader h = {DEM_CK_MAGIC, 2, s->time, s->dt, s->dt_limit, s->skin, s->t_ref,
                   s->steps, s->rebuilds, s->escaped, s->n_ref, pp->n, s->hist_w.n,
                   s->forces_valid};
  int rc = wear_blob_append(out, &h, sizeof h);
  if (!rc && s->n_ref)
    rc = wear_blob_append(out, s->x_ref, (size_t)s->n_ref * 3 * sizeof(double));
  if (!rc && pp->n)
    rc = wear_blob_append(out, pp->h, (size_t)pp->n * sizeof *pp->h);
  if (!rc && s->hist_w.n)
    rc = wear_blob_append(out, s->hist_w.h, (size_t)s->hist_w.n * sizeof *s->hist_w.h);
  if (!rc) /* optional tail: the sleepers touched in the last outer step (particle ids) */
    rc = dem_sleep_checkpoint(&s->sleep, out);
  return rc;
}

static int dem_restore(WearEffect *e, void *state, const void *data, size_t n) {
  DemState *s = state;
  DemCkHeader h;
  if (n < sizeof h)
    return wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state is %zu bytes, expected at "
                             "least %zu", n, sizeof h);
  memcpy(&h, data, sizeof h);
  size_t want = sizeof h + (size_t)h.n_ref * 3 * sizeof(double) +
                (size_t)(h.npp + h.nw) * sizeof(DemHist);
  /* version 2 (rolling histories in DemHist), then the optional sleep tail */
  size_t tail = n > want ? n - want : 0;
  if (h.magic != DEM_CK_MAGIC || h.version != 2 || h.n_ref < 0 || h.npp < 0 || h.nw < 0 ||
      n < want)
    return wear_effect_error(e, WEAR_ERR_FORMAT,
                             "checkpoint state: %zu bytes, not a DEM state of version 2", n);
  const char *p = (const char *)data + sizeof h;
  s->time = h.time;
  s->dt = h.dt;
  s->dt_limit = h.dt_limit;
  s->skin = h.skin;
  s->t_ref = h.t_ref;
  s->steps = h.steps;
  s->rebuilds = h.rebuilds;
  s->escaped = h.escaped;
  s->forces_valid = (int)h.forces_valid;
  if (h.n_ref > s->cap_ref) {
    double *g = realloc(s->x_ref, (size_t)h.n_ref * 3 * sizeof *g);
    if (!g)
      return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory restoring the DEM");
    s->x_ref = g;
    s->cap_ref = h.n_ref;
  }
  if (h.n_ref)
    memcpy(s->x_ref, p, (size_t)h.n_ref * 3 * sizeof(double));
  p += (size_t)h.n_ref * 3 * sizeof(double);
  s->n_ref = h.n_ref;
  if (dem_hist_reserve(&s->hist_pp, h.npp) || dem_hist_reserve(&s->hist_w, h.nw))
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory restoring the DEM");
  /* empty sets may have no buffer (all asleep: no wall contacts); memcpy wants non-null */
  if (h.npp)
    memcpy(s->hist_pp.h, p, (size_t)h.npp * sizeof(DemHist));
  s->hist_pp.n = h.npp;
  p += (size_t)h.npp * sizeof(DemHist);
  if (h.nw)
    memcpy(s->hist_w.h, p, (size_t)h.nw * sizeof(DemHist));
  s->hist_w.n = h.nw;
  p += (size_t)h.nw * sizeof(DemHist);
  if (dem_sleep_restore(&s->sleep, p, tail))
    return wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state: the sleep block (%zu bytes) "
                             "is not a list of touched particles", tail);
  s->restored = 1;
  s->gen = 0;
  return WEAR_OK;
}

static const WearPluginDescriptor descriptor = {
  .abi_version = WEAR_PLUGIN_ABI,
  .name = "dem",
  .version = "0.1.0",
  .license = "MIT",
  .summary = "DEM of spheres: Hertz-Mindlin (no slip, EDEM) with rolling friction, plane walls "
             "and moving triangle surfaces, per-triangle contact accumulators",
  .provides = provides,
  .clock = WEAR_CLOCK_TIME,
  .params = params,
  .nparams = sizeof params / sizeof params[0],
  .create = dem_create,
  .setup = dem_setup,
  .step = dem_step,
  .checkpoint = dem_checkpoint,
  .restore = dem_restore,
  .destroy = state_free,
};

const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
