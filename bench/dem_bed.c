/* The LIGGGHTS peer's settled bed (../shared/peers/liggghts, in.bench) run by libwear's dem:
 * the same spheres (positions, radii, density, velocities and spins from the peer's bed.data),
 * material (G = 1e8 Pa, nu = 0.3, e = 0.6, mu = 0.54, mu_r = 0.3, walls of the same material),
 * five plane walls (floor z = 0, sides x, y = +-0.06 m), 15 % of the Rayleigh step of the
 * smallest sphere, skin 0.35 R_min (= the peer's 0.5 mm).  It times NSTEPS steps after NWARM
 * warm-up steps and prints one line:
 *   libwear <rolling> threads <t> atoms <n> Z <z> ke <J> loop <s> cpu <s> <rate> particle-steps/s
 *   mem <bytes>/particle
 * Usage: bench_dem_bed BED.data ROLLING NSTEPS [THREADS [NWARM [tool]]]  (rolling: epsd, rvd,
 * none...).  THREADS a list ("1,2"): the counts run side by side in one process, their outer
 * steps taking turns (paired, below).
 * Z is the mean number of particle-particle contacts per sphere at the end (as the peer's
 * compute contact/atom), ke the kinetic energy: both show whether the bed stays settled.
 * 'tool' adds the peer's in.bench_tool variant: the closed box of make_tool_stl.py (x 40 mm,
 * y 10 mm, z 30 mm, faces split into 2 mm squares of two triangles: 1900 triangles, bottom at
 * z = 60 mm, centred on x = y = 0) pushed down at 1 m/s from the start of the warm-up, with the
 * per-triangle wear accumulators on (the dem's tool); the line then ends with the tool's
 * contacts and vertical force, mean over the timed steps and at the last step.
 * DEM_BED_DUMP=file: the particles' positions, velocities, spins, forces and torques at the end
 * written to file (raw doubles), so that two builds or thread counts can be compared byte for
 * byte (cmp). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "wear/wear.h"

/* The 1-minute load average (NaN where /proc/loadavg cannot be read): printed with each run,
 * since on a shared machine it says what the wall times mean. */
static double load1(void) {
  double load = NAN;
  FILE *la = fopen("/proc/loadavg", "r");
  if (la) {
    if (fscanf(la, "%lf", &load) != 1)
      load = NAN;
    fclose(la);
  }
  return load;
}

static double wall_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double cpu_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static long rss_kib(void) {
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

static int die(WearCtx *ctx, const char *what) {
  fprintf(stderr, "bench_dem_bed: %s: %s\n", what, ctx ? wear_ctx_last_error(ctx) : "");
  exit(1);
}

typedef struct Bed {
  int64_t n, cap;
  double *x, *d, *rho, *v, *w;
  int64_t *id;
} Bed;

/* LIGGGHTS data file, atom_style granular: 'Atoms' lines "id type diameter density x y z ...",
 * 'Velocities' lines "id vx vy vz wx wy wz". */
static void read_bed(const char *path, Bed *b) {
  FILE *f = fopen(path, "r");
  if (!f) {
    perror(path);
    exit(1);
  }
  char line[512];
  int section = 0; /* 1 atoms, 2 velocities */
  memset(b, 0, sizeof *b);
  while (fgets(line, sizeof line, f)) {
    char word[32] = "";
    if (sscanf(line, "%31s", word) != 1)
      continue;
    if (!strcmp(word, "Atoms")) {
      section = 1;
      continue;
    }
    if (!strcmp(word, "Velocities")) {
      section = 2;
      continue;
    }
    if (word[0] < '0' || word[0] > '9') {
      if (section)
        section = 0;
      continue;
    }
    if (section == 1) {
      if (b->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 4096;
        b->x = realloc(b->x, (size_t)b->cap * 3 * sizeof *b->x);
        b->v = realloc(b->v, (size_t)b->cap * 3 * sizeof *b->v);
        b->w = realloc(b->w, (size_t)b->cap * 3 * sizeof *b->w);
        b->d = realloc(b->d, (size_t)b->cap * sizeof *b->d);
        b->rho = realloc(b->rho, (size_t)b->cap * sizeof *b->rho);
        b->id = realloc(b->id, (size_t)b->cap * sizeof *b->id);
        if (!b->x || !b->v || !b->w || !b->d || !b->rho || !b->id) {
          fprintf(stderr, "out of memory\n");
          exit(1);
        }
      }
      long long id;
      int type;
      double *x = b->x + 3 * b->n;
      if (sscanf(line, "%lld %d %lf %lf %lf %lf %lf", &id, &type, &b->d[b->n], &b->rho[b->n],
                 &x[0], &x[1], &x[2]) != 7) {
        fprintf(stderr, "%s: bad Atoms line: %s", path, line);
        exit(1);
      }
      b->id[b->n] = id;
      memset(b->v + 3 * b->n, 0, 3 * sizeof(double));
      memset(b->w + 3 * b->n, 0, 3 * sizeof(double));
      b->n++;
    } else if (section == 2) {
      long long id;
      double u[6];
      if (sscanf(line, "%lld %lf %lf %lf %lf %lf %lf", &id, &u[0], &u[1], &u[2], &u[3], &u[4],
                 &u[5]) != 7)
        continue;
      /* the velocities follow the atoms in the same order; fall back to a search */
      int64_t k = -1;
      for (int64_t g = 0; g < b->n; g++)
        if (b->id[g] == id) {
          k = g;
          break;
        }
      if (k >= 0) {
        memcpy(b->v + 3 * k, u, 3 * sizeof(double));
        memcpy(b->w + 3 * k, u + 3, 3 * sizeof(double));
      }
    }
  }
  fclose(f);
}

static void material(WearScene *s, const char *name) {
  WearCtx *ctx = wear_scene_ctx(s);
  WearMaterial *m = NULL;
  const double G = 1e8, nu = 0.3, e = 0.6, mu = 0.54, mur = 0.3;
  char key[128];
  if (wear_material_create(ctx, name, "soil", &m) ||
      wear_material_set(m, "elastic.shear_modulus", "Pa", 1, &G) ||
      wear_material_set(m, "elastic.poisson_ratio", "1", 1, &nu))
    die(ctx, "material");
  snprintf(key, sizeof key, "contact.%s.restitution", name);
  if (wear_material_set(m, key, "1", 1, &e))
    die(ctx, key);
  snprintf(key, sizeof key, "contact.%s.static_friction", name);
  if (wear_material_set(m, key, "1", 1, &mu))
    die(ctx, key);
  snprintf(key, sizeof key, "contact.%s.rolling_friction", name);
  if (wear_material_set(m, key, "1", 1, &mur))
    die(ctx, key);
  if (wear_scene_add_material(s, m))
    die(ctx, "add material");
  wear_material_destroy(&m);
}

/* The faces of a box split into squares of side ~h, two triangles each, outward normals (the
 * construction of the peer's make_tool_stl.py, written again here). */
typedef struct Mesh {
  int64_t nn, nt, cap;
  double *x;
  int64_t *t;
} Mesh;

static void quad_grid(Mesh *m, const double p0[3], const double u[3], const double v[3], int nu,
                      int nv, int flip) {
  for (int i = 0; i < nu; i++)
    for (int j = 0; j < nv; j++) {
      if (m->nt + 2 > m->cap) {
        m->cap = m->cap ? 2 * m->cap : 1024;
        m->x = realloc(m->x, (size_t)m->cap * 2 * 3 * sizeof *m->x);
        m->t = realloc(m->t, (size_t)m->cap * 3 * sizeof *m->t);
        if (!m->x || !m->t) {
          fprintf(stderr, "out of memory\n");
          exit(1);
        }
      }
      const double fi[4] = {i, i + 1, i + 1, i}, fj[4] = {j, j, j + 1, j + 1};
      int64_t c[4];
      for (int q = 0; q < 4; q++) {
        for (int k = 0; k < 3; k++)
          m->x[3 * m->nn + k] = p0[k] + u[k] * fi[q] / nu + v[k] * fj[q] / nv;
        c[q] = m->nn++;
      }
      const int64_t tri[2][3] = {{c[0], c[1], c[2]}, {c[0], c[2], c[3]}};
      for (int a = 0; a < 2; a++, m->nt++) {
        m->t[3 * m->nt] = tri[a][0];
        m->t[3 * m->nt + 1] = flip ? tri[a][2] : tri[a][1];
        m->t[3 * m->nt + 2] = flip ? tri[a][1] : tri[a][2];
      }
    }
}

static void peer_tool(Mesh *m) {
  const double lx = 0.040, ly = 0.010, lz = 0.030, z0 = 0.060, h = 0.002;
  const double x0 = -lx / 2, y0 = -ly / 2;
  const int nx = (int)lround(lx / h), ny = (int)lround(ly / h), nz = (int)lround(lz / h);
  const double X[3] = {lx, 0, 0}, Y[3] = {0, ly, 0}, Z[3] = {0, 0, lz};
  const double p0[3] = {x0, y0, z0}, pz[3] = {x0, y0, z0 + lz}, py[3] = {x0, y0 + ly, z0},
               px[3] = {x0 + lx, y0, z0};
  memset(m, 0, sizeof *m);
  quad_grid(m, p0, X, Y, nx, ny, 1); /* bottom, normal -z */
  quad_grid(m, pz, X, Y, nx, ny, 0); /* top */
  quad_grid(m, p0, X, Z, nx, nz, 0); /* y- */
  quad_grid(m, py, X, Z, nx, nz, 1); /* y+ */
  quad_grid(m, p0, Y, Z, ny, nz, 1); /* x- */
  quad_grid(m, px, Y, Z, ny, nz, 0); /* x+ */
}

/* Column 'name[' of the dem series: its mean over rows [r0, nrows) and its last value. */
static void series_col(WearScene *s, const char *name, int64_t r0, double *mean, double *last) {
  int64_t nrows;
  int ncols;
  const double *data;
  const char *cols;
  *mean = *last = NAN;
  if (wear_scene_series(s, "dem", &nrows, &ncols, &data, &cols) || nrows <= r0)
    return;
  char want[64];
  snprintf(want, sizeof want, "%s[", name);
  int k = 0;
  for (const char *c = cols; c && *c; k++) {
    if (!strncmp(c, want, strlen(want)))
      break;
    c = strchr(c, ',');
    c = c ? c + 1 : NULL;
    if (!c)
      return;
  }
  double sum = 0;
  for (int64_t r = r0; r < nrows; r++)
    sum += data[r * ncols + k];
  *mean = sum / (double)(nrows - r0);
  *last = data[(nrows - 1) * ncols + k];
}

/* Mean particle-particle contacts per sphere (each contact counted for both spheres), by a
 * sort of the spheres into cells of side 2 r_max. */
static double coordination(int64_t n, const double *x, const double *r) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double rmax = 0;
  for (int64_t i = 0; i < n; i++) {
    rmax = fmax(rmax, r[i]);
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(lo[k], x[3 * i + k]);
      hi[k] = fmax(hi[k], x[3 * i + k]);
    }
  }
  const double h = 2 * rmax;
  int64_t nc[3];
  for (int k = 0; k < 3; k++)
    nc[k] = (int64_t)((hi[k] - lo[k]) / h) + 1;
  int64_t ncell = nc[0] * nc[1] * nc[2];
  int64_t *head = malloc((size_t)ncell * sizeof *head), *next = malloc((size_t)n * sizeof *next);
  int64_t *cell = malloc((size_t)n * 3 * sizeof *cell);
  for (int64_t c = 0; c < ncell; c++)
    head[c] = -1;
  for (int64_t i = 0; i < n; i++) {
    for (int k = 0; k < 3; k++)
      cell[3 * i + k] = (int64_t)((x[3 * i + k] - lo[k]) / h);
    int64_t c = (cell[3 * i + 2] * nc[1] + cell[3 * i + 1]) * nc[0] + cell[3 * i];
    next[i] = head[c];
    head[c] = i;
  }
  int64_t contacts = 0;
  for (int64_t i = 0; i < n; i++)
    for (int dz = -1; dz <= 1; dz++)
      for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
          int64_t q[3] = {cell[3 * i] + dx, cell[3 * i + 1] + dy, cell[3 * i + 2] + dz};
          if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= nc[0] || q[1] >= nc[1] ||
              q[2] >= nc[2])
            continue;
          for (int64_t j = head[(q[2] * nc[1] + q[1]) * nc[0] + q[0]]; j >= 0; j = next[j]) {
            if (j == i)
              continue;
            double d2 = 0;
            for (int k = 0; k < 3; k++)
              d2 += (x[3 * i + k] - x[3 * j + k]) * (x[3 * i + k] - x[3 * j + k]);
            if (d2 < (r[i] + r[j]) * (r[i] + r[j]))
              contacts++;
          }
        }
  free(head);
  free(next);
  free(cell);
  return n ? (double)contacts / (double)n : 0;
}

/* The scene: the bed's spheres, material, walls and step, the tool if asked; set up, not run. */
static WearScene *make_scene(WearCtx *ctx, const Bed *bp, const char *rolling, int threads,
                             long nwarm, int with_tool, Mesh *tm) {
  const Bed b = *bp;
  WearScene *s = NULL;
  if (wear_scene_create(ctx, &s))
    die(ctx, "scene");
  material(s, "bed_soil");
  WearEffect *e;
  if (wear_scene_add_effect(s, "dem", "dem", &e))
    die(ctx, "effect");
  wear_effect_set_string(e, "materials", "bed_soil");
  wear_effect_set_string(e, "wall_material", "bed_soil");
  wear_effect_set_string(e, "walls", "0,0,0, 0,0,1; -0.06,0,0, 1,0,0; 0.06,0,0, -1,0,0; "
                                     "0,-0.06,0, 0,1,0; 0,0.06,0, 0,-1,0");
  if (wear_effect_set_string(e, "rolling", rolling))
    die(ctx, "rolling");
  wear_effect_set_real(e, "time_step_fraction", 0.15);
  if (threads != 1 && wear_effect_set_int(e, "threads", threads))
    die(ctx, "threads");
  /* 1 outer step = the warm-up, then the timed steps in outer steps of nwarm */
  double rmin = INFINITY;
  for (int64_t i = 0; i < b.n; i++)
    rmin = fmin(rmin, 0.5 * b.d[i]);
  const double G = 1e8, nu = 0.3, rho = b.rho[0];
  const double tr = M_PI * rmin * sqrt(rho / G) / (0.1631 * nu + 0.8766), dt = 0.15 * tr;
  wear_effect_set_real(e, "duration", (double)nwarm * dt * (1 - 1e-9));
  WearParticles *p = wear_scene_particles(s);
  double *r = malloc((size_t)b.n * sizeof *r);
  int32_t *mat = calloc((size_t)b.n, sizeof *mat);
  for (int64_t i = 0; i < b.n; i++)
    r[i] = 0.5 * b.d[i];
  /* one density for all (the peer's bed has one); the mass array is what the DEM uses */
  if (wear_particles_add(p, b.n, b.x, r, mat, rho))
    die(ctx, "particles");
  free(r);
  free(mat);
  memcpy(wear_particles_array(p, WEAR_P_VELOCITY), b.v, (size_t)b.n * 3 * sizeof(double));
  memcpy(wear_particles_array(p, WEAR_P_OMEGA), b.w, (size_t)b.n * 3 * sizeof(double));
  memset(tm, 0, sizeof *tm);
  if (with_tool) {
    peer_tool(tm);
    WearSurface *tool;
    const double vel[3] = {0, 0, -1.0}, om[3] = {0, 0, 0}, org[3] = {0, 0, 0};
    if (wear_scene_add_surface(s, "tool", tm->nn, tm->x, tm->nt, tm->t, NULL, &tool) ||
        wear_surface_set_motion(tool, vel, om, org))
      die(ctx, "tool");
    /* the per-triangle accumulators over the whole run, as the peer's wear accounting */
    wear_effect_set_bool(e, "accumulate", 1);
  }
  if (wear_scene_setup(s))
    die(ctx, "setup");
  return s;
}

/* THREADS given as a list ("1,2"): one scene per count, run in one process, their outer steps
 * taking turns (in the order a b, then b a, ...), each timed alone.  The counts then see the
 * same machine within a second or so of each other, where separate runs, minutes apart on a
 * shared machine, see it at different speeds (docs/dem_performance.md, "Two threads").  One
 * line per count as in the single mode (no Z or memory), then the ratios of the first
 * count's wall time to each other's. */
static int paired(const Bed *b, const char *rolling, long nsteps, const char *list, long nwarm,
                  int with_tool) {
  int th[4], nth = 0;
  for (const char *c = list; *c && nth < 4; c++) {
    th[nth++] = atoi(c);
    c = strchr(c, ',');
    if (!c)
      break;
  }
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx))
    return 1;
  WearScene *s[4];
  Mesh tm[4];
  for (int q = 0; q < nth; q++) {
    s[q] = make_scene(ctx, b, rolling, th[q], nwarm, with_tool, &tm[q]);
    if (wear_scene_run(s[q], 1))
      die(ctx, "warm-up");
  }
  const long nouter = (nsteps + nwarm - 1) / nwarm;
  double wall[4] = {0}, cpu[4] = {0};
  for (long k = 0; k < nouter; k++)
    for (int m = 0; m < nth; m++) {
      const int q = k % 2 ? nth - 1 - m : m;
      double t0 = wall_now(), c0 = cpu_now();
      if (wear_scene_run(s[q], 1))
        die(ctx, "run");
      wall[q] += wall_now() - t0;
      cpu[q] += cpu_now() - c0;
    }
  const double load = load1();
  const double steps = (double)(nouter * nwarm);
  for (int q = 0; q < nth; q++) {
    printf("libwear %-5s threads %d atoms %lld  paired  loop %.2f s  cpu %.2f s  %.3e "
           "particle-steps/s  load1 %.2f  speedup %.3f\n",
           rolling, th[q], (long long)b->n, wall[q], cpu[q], (double)b->n * steps / wall[q], load,
           wall[0] / wall[q]);
    wear_scene_destroy(&s[q]);
    free(tm[q].x);
    free(tm[q].t);
  }
  wear_ctx_destroy(&ctx);
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: %s BED.data ROLLING NSTEPS [THREADS [NWARM [tool]]]\n", argv[0]);
    return 2;
  }
  const char *rolling = argv[2];
  const long nsteps = atol(argv[3]);
  const int threads = argc > 4 ? atoi(argv[4]) : 1;
  const long nwarm = argc > 5 ? atol(argv[5]) : 200;
  const int with_tool = argc > 6 && !strcmp(argv[6], "tool");
  Bed b;
  read_bed(argv[1], &b);
  if (b.n == 0) {
    fprintf(stderr, "%s: no atoms\n", argv[1]);
    return 1;
  }
  if (argc > 4 && strchr(argv[4], ','))
    return paired(&b, rolling, nsteps, argv[4], nwarm, with_tool);
  long rss0 = rss_kib();
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx))
    return 1;
  Mesh tm;
  WearScene *s = make_scene(ctx, &b, rolling, threads, nwarm, with_tool, &tm);
  WearParticles *p = wear_scene_particles(s);
  if (wear_scene_run(s, 1))
    die(ctx, "warm-up");
  const long nouter = (nsteps + nwarm - 1) / nwarm;
  double t0 = wall_now(), c0 = cpu_now();
  if (wear_scene_run(s, nouter))
    die(ctx, "run");
  double loop = wall_now() - t0, cpu = cpu_now() - c0;
  long rss1 = rss_kib();
  int64_t nrows;
  int ncols;
  const double *data;
  const char *cols;
  double ke = NAN;
  if (!wear_scene_series(s, "dem", &nrows, &ncols, &data, &cols) && nrows > 0)
    ke = data[(nrows - 1) * ncols + 9]; /* kinetic_energy[J], the 10th column */
  const double *x = wear_particles_array(p, WEAR_P_POSITION);
  const char *dump = getenv("DEM_BED_DUMP");
  if (dump && *dump) {
    FILE *df = fopen(dump, "wb");
    const int what[5] = {WEAR_P_POSITION, WEAR_P_VELOCITY, WEAR_P_OMEGA, WEAR_P_FORCE,
                         WEAR_P_TORQUE};
    for (int q = 0; df && q < 5; q++)
      if (fwrite(wear_particles_array(p, what[q]), sizeof(double), (size_t)b.n * 3, df) !=
          (size_t)b.n * 3)
        die(ctx, "DEM_BED_DUMP: write");
    if (!df || fclose(df))
      die(ctx, "DEM_BED_DUMP: open/close");
  }
  double z = coordination(b.n, x, wear_particles_array(p, WEAR_P_RADIUS));
  const double load = load1();
  const double steps = (double)(nouter * nwarm);
  printf("libwear %-5s threads %d atoms %lld  Z %.2f  ke %.3e J  loop %.2f s  cpu %.2f s  "
         "%.3e particle-steps/s  mem %.0f B/particle  load1 %.2f",
         rolling, threads, (long long)b.n, z, ke, loop, cpu, (double)b.n * steps / loop,
         1024.0 * (double)(rss1 - rss0) / (double)b.n, load);
  if (with_tool) { /* the warm-up is row 0 */
    double cm, cl, fm, fl;
    series_col(s, "contacts", 1, &cm, &cl);
    series_col(s, "force_z", 1, &fm, &fl);
    series_col(s, "contacts_end", 1, &cl, &cl);
    series_col(s, "force_end_z", 1, &fl, &fl);
    printf("  tool %lld triangles contacts %.1f fz %.3f N end contacts %.0f fz %.3f N",
           (long long)tm.nt, cm, fm, cl, fl);
    free(tm.x);
    free(tm.t);
  }
  printf("\n");
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  return 0;
}
