/* Conservation in a box of colliding spheres without walls or gravity, through the public API:
 *   - linear momentum to round-off (pair forces are equal and opposite), with friction and
 *     with EDEM's standard rolling friction;
 *   - angular momentum (orbital + spin) to round-off with friction and no rolling friction
 *     (the tangential force acts at the contact point, a_i + a_j = |x_i - x_j|);
 *   - with e = 1 and mu = 0 the total energy (kinetic + Hertz elastic (8/15) E* sqrt(R*)
 *     delta^{5/2}, with R* = R at the walls) in a closed box over 10^5 steps to the stated tolerance. */
#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3;

static uint64_t lcg = 12345;
static double urand(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg >> 11) / 9007199254740992.0;
}

/* n^3 particles on a jittered lattice with random velocities and spins. */
static WearScene *box(WearCtx *ctx, int n, double e, double mu, double mur, const char *roll,
                      WearEffect **eff) {
  WearScene *s = dem_scene(ctx, G, NU, e, mu, mur, eff);
  wear_effect_set_real(*eff, "gravity_z", 0);
  wear_effect_set_string(*eff, "rolling", roll);
  const double h = 2.2 * R;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      for (int k = 0; k < n; k++) {
        double r = R * (0.9 + 0.2 * urand());
        dem_add(s, i * h + 0.1 * R * urand(), j * h + 0.1 * R * urand(),
                k * h + 0.1 * R * urand(), r, RHO, urand() - 0.5, urand() - 0.5, urand() - 0.5);
        double *w = dem_arr(s, WEAR_P_OMEGA);
        int64_t q = wear_particles_count(wear_scene_particles(s)) - 1;
        for (int c = 0; c < 3; c++)
          w[3 * q + c] = 200 * (urand() - 0.5);
      }
  return s;
}

static void momenta(WearScene *s, double P[3], double L[3], double *pscale, double *lscale) {
  WearParticles *p = wear_scene_particles(s);
  int64_t n = wear_particles_count(p);
  const double *x = dem_arr(s, WEAR_P_POSITION), *v = dem_arr(s, WEAR_P_VELOCITY);
  const double *w = dem_arr(s, WEAR_P_OMEGA), *m = dem_arr(s, WEAR_P_MASS);
  const double *r = dem_arr(s, WEAR_P_RADIUS);
  memset(P, 0, 3 * sizeof *P);
  memset(L, 0, 3 * sizeof *L);
  *pscale = *lscale = 0;
  for (int64_t i = 0; i < n; i++) {
    const double *xi = x + 3 * i, *vi = v + 3 * i, *wi = w + 3 * i;
    double I = 0.4 * m[i] * r[i] * r[i];
    double xv[3] = {xi[1] * vi[2] - xi[2] * vi[1], xi[2] * vi[0] - xi[0] * vi[2],
                    xi[0] * vi[1] - xi[1] * vi[0]};
    for (int c = 0; c < 3; c++) {
      P[c] += m[i] * vi[c];
      L[c] += m[i] * xv[c] + I * wi[c];
      *pscale += fabs(m[i] * vi[c]);
      *lscale += fabs(m[i] * xv[c]) + fabs(I * wi[c]);
    }
  }
}

static void conservation(const char *roll, int check_l) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = box(ctx, 7, 0.5, 0.5, 0.3, roll, &eff);
  wear_effect_set_real(eff, "duration", 2e-3);
  CHECK_OK(ctx, wear_scene_setup(s));
  double P0[3], L0[3], ps, ls, P1[3], L1[3], ps1, ls1;
  momenta(s, P0, L0, &ps, &ls);
  CHECK_OK(ctx, wear_scene_run(s, 5));
  momenta(s, P1, L1, &ps1, &ls1);
  double dp = 0, dl = 0;
  for (int c = 0; c < 3; c++) {
    dp = fmax(dp, fabs(P1[c] - P0[c]) / ps);
    dl = fmax(dl, fabs(L1[c] - L0[c]) / ls);
  }
  printf("%s rolling, 343 spheres, %.0f steps, %.0f rebuilds: |dP|/sum|p| = %.2e, |dL|/sum|l| "
         "= %.2e, momentum magnitude fell to %.3f of its start\n",
         roll, 0.01 / dem_series_last(s, "substep"), dem_series_last(s, "rebuilds"), dp, dl,
         ps1 / ps);
  CHECK(dp < 1e-12);
  if (check_l)
    CHECK(dl < 1e-12);
  CHECK(ps1 < 0.9 * ps); /* collisions happened and dissipated */
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static const double WLO = -1.6 * R, WHI = 3 * 2.2 * R + 1.6 * R; /* walls of the energy box */

static double energy(WearScene *s) {
  WearParticles *p = wear_scene_particles(s);
  int64_t n = wear_particles_count(p);
  const double *x = dem_arr(s, WEAR_P_POSITION), *v = dem_arr(s, WEAR_P_VELOCITY);
  const double *w = dem_arr(s, WEAR_P_OMEGA), *m = dem_arr(s, WEAR_P_MASS);
  const double *r = dem_arr(s, WEAR_P_RADIUS);
  const double E = 2 * G * (1 + NU), estar = 1 / (2 * (1 - NU * NU) / E);
  double sum = 0;
  for (int64_t i = 0; i < n; i++) {
    const double *vi = v + 3 * i, *wi = w + 3 * i;
    sum += 0.5 * m[i] * (vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2]);
    sum += 0.2 * m[i] * r[i] * r[i] * (wi[0] * wi[0] + wi[1] * wi[1] + wi[2] * wi[2]);
    for (int c = 0; c < 3; c++) /* the six walls: R* = R_i */
      for (int side = 0; side < 2; side++) {
        double delta = r[i] - fabs(x[3 * i + c] - (side ? WHI : WLO));
        if (delta > 0)
          sum += 8.0 / 15.0 * estar * sqrt(r[i]) * pow(delta, 2.5);
      }
    for (int64_t j = i + 1; j < n; j++) {
      double d[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
      double delta = r[i] + r[j] - sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (delta > 0)
        sum += 8.0 / 15.0 * estar * sqrt(r[i] * r[j] / (r[i] + r[j])) * pow(delta, 2.5);
    }
  }
  return sum;
}

static void energy_case(double frac, double tol) {
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = box(ctx, 4, 1.0, 0.0, 0.0, "none", &eff);
  wear_effect_set_real(eff, "time_step_fraction", frac);
  char walls[256];
  snprintf(walls, sizeof walls, "%g,0,0, 1,0,0; %g,0,0, -1,0,0; 0,%g,0, 0,1,0; 0,%g,0, 0,-1,0; "
           "0,0,%g, 0,0,1; 0,0,%g, 0,0,-1", WLO, WHI, WLO, WHI, WLO, WHI);
  wear_effect_set_string(eff, "walls", walls);
  wear_effect_set_real(eff, "duration", 1e-2);
  CHECK_OK(ctx, wear_scene_setup(s));
  double e0 = energy(s), emax = 0;
  int64_t steps = 0;
  for (int k = 0; k < 40 && steps < 100000; k++) {
    CHECK_OK(ctx, wear_scene_step(s));
    steps += (int64_t)llround(1e-2 / dem_series_last(s, "substep"));
    emax = fmax(emax, fabs(energy(s) / e0 - 1));
    if (getenv("DEM_TEST_VERBOSE"))
      printf("  step %lld E/E0 - 1 = %.3e\n", (long long)steps, energy(s) / e0 - 1);
  }
  printf("e = 1, mu = 0, 64 spheres in a box of 6 walls: %lld steps of %.0f %% Rayleigh, max "
         "|E/E0 - 1| = %.2e (sampled every outer step)\n",
         (long long)steps, 100 * frac, emax);
  CHECK(steps >= 100000);
  /* velocity Verlet loses energy at a rate ~ dt^2 through the Hertz force's singular second
   * derivative at contact onset: measured 1.5e-3 at 15 % and 7.7e-5 at 5 % over 1e5 steps */
  CHECK(emax < tol);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

int main(void) {
  conservation("none", 1);
  conservation("standard", 0);
  energy_case(0.15, 2.5e-3);
  energy_case(0.05, 1.5e-4);
  CHECK_DONE();
}
