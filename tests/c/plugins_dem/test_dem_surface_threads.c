/* Threaded surfaces: the walls pass (plane walls and the particle-triangle contacts of a moving
 * tool with its per-triangle accumulators) run by 2 and 3 threads gives the serial result bit
 * for bit, through the public API.
 *
 * Scene: 360 spheres (R = 1.5 mm +- 5 %) on a jittered lattice, 10 x 6 x 6, touching, inside
 * three plane walls, no gravity, EPSD rolling friction; a closed box tool of 2 mm triangles
 * (the peer's make_tool_stl.py geometry scaled to 12 x 6 x 10 mm, 252 triangles) that starts
 * 1 mm inside the top layer and is pushed down at 1 m/s, 2 outer steps of 150 steps.
 *   - positions, velocities, spins, forces and torques of threads 2 and 3 equal threads 1 bit
 *     for bit (pairs: each particle's sum in pair order, a pair's torque terms added in one
 *     piece in both paths; walls and surfaces: per particle as the serial loop, the threads'
 *     history buffers joined in particle order);
 *   - the tool's fields (contact_force_slip, slip_distance, normal_impulse, contact_count,
 *     contact_force) and the draft series equal the serial ones bit for bit (the threads
 *     record the tool's contacts, which are added to the accumulators in particle order);
 *   - the scene exercises what it claims: the particles on the tool are spread over the
 *     particle array (x slowest; so the contacts fall into different threads' ranges),
 *     every accumulator is positive, and the force on the tool points up (it is pushed down
 *     into the particles). */
#include <stdint.h>
#include <stdlib.h>

#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3;
static const int NX = 10, NY = 6, NZ = 6;

static uint64_t lcg;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

/* The faces of the box [x0, x0 + lx] x [y0, y0 + ly] x [z0, z0 + lz] split into squares of side
 * h, two triangles each, normals out (make_tool_stl.py's construction). */
typedef struct Mesh {
  int64_t nn, nt;
  double x[3 * 4096];
  int64_t t[3 * 4096];
} Mesh;

static void quad_grid(Mesh *m, const double p0[3], const double u[3], const double v[3], int nu,
                      int nv, int flip) {
  for (int i = 0; i < nu; i++)
    for (int j = 0; j < nv; j++) {
      int64_t c[4];
      const double fi[4] = {i, i + 1, i + 1, i}, fj[4] = {j, j, j + 1, j + 1};
      for (int q = 0; q < 4; q++) {
        for (int k = 0; k < 3; k++)
          m->x[3 * m->nn + k] = p0[k] + u[k] * fi[q] / nu + v[k] * fj[q] / nv;
        c[q] = m->nn++;
      }
      const int64_t tri[2][3] = {{c[0], c[1], c[2]}, {c[0], c[2], c[3]}};
      for (int a = 0; a < 2; a++) {
        m->t[3 * m->nt] = tri[a][0];
        m->t[3 * m->nt + 1] = flip ? tri[a][2] : tri[a][1];
        m->t[3 * m->nt + 2] = flip ? tri[a][1] : tri[a][2];
        m->nt++;
      }
    }
}

static void box_tool(Mesh *m, double x0, double y0, double z0, double lx, double ly, double lz,
                     double h) {
  m->nn = m->nt = 0;
  const int nx = (int)lround(lx / h), ny = (int)lround(ly / h), nz = (int)lround(lz / h);
  const double X[3] = {lx, 0, 0}, Y[3] = {0, ly, 0}, Z[3] = {0, 0, lz};
  const double p0[3] = {x0, y0, z0}, pz[3] = {x0, y0, z0 + lz}, py[3] = {x0, y0 + ly, z0},
               px[3] = {x0 + lx, y0, z0};
  quad_grid(m, p0, X, Y, nx, ny, 1); /* bottom, normal -z */
  quad_grid(m, pz, X, Y, nx, ny, 0); /* top */
  quad_grid(m, p0, X, Z, nx, nz, 0); /* y- */
  quad_grid(m, py, X, Z, nx, nz, 1); /* y+ */
  quad_grid(m, p0, Y, Z, ny, nz, 1); /* x- */
  quad_grid(m, px, Y, Z, ny, nz, 0); /* x+ */
}

typedef struct Run {
  int64_t n, ntri;
  double *x, *v, *w, *f, *t;
  double *field[5];
  double series[4]; /* force_x, force_y, force_z, contacts of the last outer step */
  int64_t touched_lo, touched_hi; /* lowest and highest index of a particle on the tool */
} Run;

static const char *const FIELDS[5] = {"contact_force_slip", "slip_distance", "normal_impulse",
                                      "contact_count", "contact_force"};

static double *copy(const double *a, int64_t n) {
  double *c = malloc((size_t)n * sizeof *c);
  memcpy(c, a, (size_t)n * sizeof *c);
  return c;
}

static void run(int threads, Run *o) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.6, 0.54, 0.3, &eff);
  const double h = 1.95 * R;
  dem_corner_walls(ctx, eff, R);
  wear_effect_set_real(eff, "gravity_z", 0);
  wear_effect_set_string(eff, "rolling", "epsd");
  CHECK_OK(ctx, wear_effect_set_int(eff, "threads", threads));
  lcg = 777;
  for (int i = 0; i < NX; i++) /* x slowest: the tool's contacts span the index range */
    for (int j = 0; j < NY; j++)
      for (int k = 0; k < NZ; k++)
        dem_add(s, i * h + 0.05 * R * urand(), j * h + 0.05 * R * urand(),
                k * h + 0.05 * R * urand(), R * (0.95 + 0.1 * urand()), RHO, 0, 0, 0);
  /* the tool: 12 x 6 x 10 mm over the middle of the top, its bottom 1 mm below the top
   * particles' tops, so it starts inside the bed */
  static Mesh m;
  const double top = (NZ - 1) * h + R;
  box_tool(&m, 0.5 * (NX - 1) * h - 6e-3, 0.5 * (NY - 1) * h - 3e-3, top - 1e-3, 12e-3, 6e-3, 10e-3,
           2e-3);
  WearSurface *tool;
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", m.nn, m.x, m.nt, m.t, NULL, &tool));
  const double vel[3] = {0, 0, -1.0}, om[3] = {0, 0, 0}, org[3] = {0, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(tool, vel, om, org));
  CHECK_OK(ctx, wear_effect_set_real(eff, "duration", 150 * 3e-7));
  CHECK_OK(ctx, wear_effect_set_real(eff, "time_step", 3e-7));
  CHECK_OK(ctx, wear_effect_set_bool(eff, "accumulate", 1));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 2));
  WearParticles *p = wear_scene_particles(s);
  o->n = wear_particles_count(p);
  o->ntri = m.nt;
  o->x = copy(dem_arr(s, WEAR_P_POSITION), 3 * o->n);
  o->v = copy(dem_arr(s, WEAR_P_VELOCITY), 3 * o->n);
  o->w = copy(dem_arr(s, WEAR_P_OMEGA), 3 * o->n);
  o->f = copy(dem_arr(s, WEAR_P_FORCE), 3 * o->n);
  o->t = copy(dem_arr(s, WEAR_P_TORQUE), 3 * o->n);
  for (int k = 0; k < 5; k++) {
    WearField *fl = NULL;
    CHECK_OK(ctx, wear_scene_field(s, FIELDS[k], &fl));
    CHECK(fl && wear_field_count(fl) == m.nt && wear_field_ncomp(fl) == (k == 4 ? 3 : 1));
    o->field[k] = fl ? copy(wear_field_data(fl), wear_field_count(fl) * wear_field_ncomp(fl)) : NULL;
  }
  const char *cols[4] = {"force_x", "force_y", "force_z", "contacts"};
  for (int k = 0; k < 4; k++)
    o->series[k] = dem_series_last(s, cols[k]);
  /* which particles touch the tool now: closer to a tool triangle than their radius; the tool
   * is an axis-aligned box, so the distance to the box is the distance to its surface
   * outside it */
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double *nodes = malloc((size_t)m.nn * 3 * sizeof *nodes);
  CHECK_OK(ctx, wear_surface_positions(tool, 2 * 150 * 3e-7, nodes));
  for (int64_t q = 0; q < m.nn; q++)
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(lo[k], nodes[3 * q + k]);
      hi[k] = fmax(hi[k], nodes[3 * q + k]);
    }
  free(nodes);
  o->touched_lo = o->n;
  o->touched_hi = -1;
  const double *r = dem_arr(s, WEAR_P_RADIUS);
  for (int64_t i = 0; i < o->n; i++) {
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
      double c = o->x[3 * i + k], e = c < lo[k] ? lo[k] - c : c > hi[k] ? c - hi[k] : 0;
      d2 += e * e;
    }
    if (d2 < r[i] * r[i]) {
      o->touched_lo = i < o->touched_lo ? i : o->touched_lo;
      o->touched_hi = i;
    }
  }
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static void unrun(Run *o) {
  free(o->x);
  free(o->v);
  free(o->w);
  free(o->f);
  free(o->t);
  for (int k = 0; k < 5; k++)
    free(o->field[k]);
}

static int same(const double *a, const double *b, int64_t n) {
  return a && b && !memcmp(a, b, (size_t)n * sizeof *a);
}

static double sum(const double *a, int64_t n) {
  double s = 0;
  for (int64_t i = 0; i < n; i++)
    s += a[i];
  return s;
}

int main(void) {
  /* threads that wait for work sleep: spinning ones on a loaded machine cost more than the
   * test (read by the OpenMP runtime when the plugin loads it) */
  setenv("OMP_WAIT_POLICY", "passive", 0);
  Run r1, r2, r3;
  run(1, &r1);
  run(2, &r2);
  run(3, &r3);
  const int64_t m = 3 * r1.n, nt = r1.ntri;
  CHECK(r2.n == r1.n && r3.n == r1.n);
  const Run *rs[2] = {&r2, &r3};
  for (int q = 0; q < 2; q++) {
    const Run *o = rs[q];
    int state = same(o->x, r1.x, m) && same(o->v, r1.v, m) && same(o->w, r1.w, m);
    int ft = same(o->f, r1.f, m) && same(o->t, r1.t, m);
    int fields = 1;
    for (int k = 0; k < 5; k++)
      fields &= same(o->field[k], r1.field[k], k == 4 ? 3 * nt : nt);
    int series = !memcmp(o->series, r1.series, sizeof o->series);
    printf("threads %d vs 1 after 300 steps: x, v, w %s; forces and torques %s; tool fields %s; "
           "draft series %s\n",
           q + 2, state ? "bit-identical" : "DIFFER", ft ? "bit-identical" : "DIFFER",
           fields ? "bit-identical" : "DIFFER", series ? "bit-identical" : "DIFFER");
    CHECK(state && ft && fields && series);
  }
  const double fs = sum(r1.field[0], nt), sd = sum(r1.field[1], nt), ni = sum(r1.field[2], nt);
  const double cc = sum(r1.field[3], nt);
  printf("tool: %.0f contacts (mean of the last outer step), F_z %.4f N; sums over %lld "
         "triangles: F_n x slip %.4e N m, slip %.4e m, normal impulse %.4e N s, contacts begun "
         "%.0f; particles on the tool: indices %lld to %lld of %lld\n",
         r1.series[3], r1.series[2], (long long)nt, fs, sd, ni, cc, (long long)r1.touched_lo,
         (long long)r1.touched_hi, (long long)r1.n);
  /* the scene is not trivial: the tool pushes many particles, spread over the array (the
   * threads' ranges split the walls' work, most of which is the tool's candidates, so each
   * range holds tool contacts) */
  CHECK(r1.series[3] > 10);
  CHECK(fs > 0 && sd > 0 && ni > 0 && cc >= 1);
  CHECK(r1.touched_hi - r1.touched_lo > r1.n / 4);
  /* the particles resist the tool pushed down into them: the force on it points up (a sign
   * slip in the replayed accumulators, which the identities above cannot see, shows here) */
  CHECK(r1.series[2] > 0);
  unrun(&r1);
  unrun(&r2);
  unrun(&r3);
  CHECK_DONE();
}
