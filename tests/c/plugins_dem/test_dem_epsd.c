/* EPSD rolling friction (rolling = epsd: EDEM type C, LIGGGHTS epsd2) against rigid-body
 * closed forms, through the public API.  One sphere (R = 1.5 mm, G = 1e8 Pa) on a plane wall:
 *   rolling: set rolling without slip at v0, the spring torque saturates at mu_r R F_n and the
 *            sphere decelerates at (5/7) mu_r g, stops at v0^2 / (2 a) and stays stopped;
 *   cap:     at every sample the rolling torque, recovered from the public force and torque
 *            arrays (t - r_c x F_t), is at most mu_r R F_n_el;
 *   slope:   gravity tilted by theta.  Below the rolling-friction angle atan(mu_r) the sphere,
 *            put down at rest, stays put (the spring holds it without a spin; the standard
 *            model, which needs a spin to act, creeps on the same slope); above it, it rolls
 *            down with a = (5/7) g (sin theta - mu_r cos theta).
 * With rolling_damping 0 (LIGGGHTS epsd2) and 0.3 (Ai et al.'s dashpot). */
#include "dem_test.h"

static const double G = 1e8, NU = 0.3, RHO = 2550, R = 1.5e-3, GRAV = 9.81;

static double estar(void) {
  const double E = 2 * G * (1 + NU);
  return 1 / (2 * (1 - NU * NU) / E);
}

/* Equilibrium overlap under a normal load m g_n on a wall of the same material. */
static double rest_overlap(double gn) {
  double m = dem_sphere_mass(R, RHO);
  return pow(m * gn / (4.0 / 3.0 * estar() * sqrt(R)), 2.0 / 3.0);
}

/* The rolling torque of a sphere touching the wall z = 0 alone (n = +z): the torque array
 * minus the tangential force's moment r_c x F_t, r_c = -(R - delta/2) n; F_t is the force
 * array's tangential part less gravity's. */
static double rolling_torque(WearScene *s, const double g[3], double *limit, double mur) {
  const double *x = dem_arr(s, WEAR_P_POSITION), *f = dem_arr(s, WEAR_P_FORCE);
  const double *t = dem_arr(s, WEAR_P_TORQUE);
  const double m = dem_sphere_mass(R, RHO);
  double delta = R - x[2];
  double ft[2] = {f[0] - m * g[0], f[1] - m * g[1]};
  double a = R - 0.5 * delta;
  /* r_c x F_t with r_c = (0, 0, -a), F_t = (ftx, fty, 0): (a fty, -a ftx, 0) */
  double mr[3] = {t[0] - a * ft[1], t[1] + a * ft[0], t[2]};
  *limit = delta > 0 ? mur * R * 4.0 / 3.0 * estar() * sqrt(R) * pow(delta, 1.5) : 0;
  return sqrt(mr[0] * mr[0] + mr[1] * mr[1] + mr[2] * mr[2]);
}

static void rolling_stops(double damping) {
  const double mur = 0.1, v0 = 0.1, a_th = 5.0 / 7.0 * mur * GRAV, tstop = v0 / a_th;
  const double g[3] = {0, 0, -GRAV};
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.5, mur, &eff);
  wear_effect_set_string(eff, "walls", "0,0,0, 0,0,1");
  wear_effect_set_string(eff, "rolling", "epsd");
  wear_effect_set_real(eff, "rolling_damping", damping);
  wear_effect_set_real(eff, "duration", tstop / 100);
  double d0 = rest_overlap(GRAV);
  dem_add(s, 0, 0, R - d0, R, RHO, v0, 0, 0);
  dem_arr(s, WEAR_P_OMEGA)[1] = v0 / (R - 0.5 * d0);
  CHECK_OK(ctx, wear_scene_setup(s));
  double worst = 0, peak = 0, v_half = NAN;
  for (int k = 0; k < 100; k++) {
    CHECK_OK(ctx, wear_scene_run(s, 1));
    double lim, mr = rolling_torque(s, g, &lim, mur);
    worst = fmax(worst, mr / lim);
    if (k < 90) /* while rolling the spring sits on its cap */
      peak = fmax(peak, mr / lim);
    if (k == 49)
      v_half = dem_arr(s, WEAR_P_VELOCITY)[0];
  }
  double x_stop = dem_arr(s, WEAR_P_POSITION)[0];
  CHECK_OK(ctx, wear_scene_run(s, 100)); /* another t_stop at rest */
  double x_end = dem_arr(s, WEAR_P_POSITION)[0], v_end = dem_arr(s, WEAR_P_VELOCITY)[0];
  double w_end = dem_arr(s, WEAR_P_OMEGA)[1];
  double a = (v0 - v_half) / (tstop / 2), x_th = v0 * v0 / (2 * a_th);
  printf("epsd rolling (eta_r %g): deceleration %.5f m/s^2 ((5/7) mu_r g = %.5f, %+.3f %%), "
         "stop at %.6f m (closed form %.6f, %+.3f %%), after another t_stop x %.6f m, v %.2e m/s, "
         "w %.2e rad/s; rolling torque / (mu_r R F_n): max %.15f\n",
         damping, a, a_th, 100 * (a / a_th - 1), x_stop, x_th, 100 * (x_stop / x_th - 1), x_end,
         v_end, w_end, worst);
  /* 1e-3: the lever is R - delta/2 for the tangential force and R for the cap (delta/2R ~
   * 5e-5), and the elastic unwinding of the spring at the stop (~1e-5 of the path) */
  CHECK_CLOSE(a / a_th, 1, 1e-3, "saturated EPSD torque mu_r F_n R, I = 2/5 m R^2");
  CHECK_CLOSE(x_stop / x_th, 1, 1e-3, "stopping distance v0^2 / (2 a)");
  /* stopped: what is left is the elastic rebound of the spring, |x_end - x_stop| < 1e-3 of the
   * path and the speed below 1e-3 v0 (a standard-model sphere would also stop, but it is the
   * spring here that holds it) */
  CHECK(fabs(x_end - x_stop) < 1e-3 * x_th);
  CHECK(fabs(v_end) < 1e-3 * v0);
  /* the cap holds to round-off; and it is reached while rolling (so the check can fail) */
  CHECK(worst <= 1 + 1e-12);
  CHECK(peak > 0.999);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

/* Put a sphere at rest on the wall with gravity tilted by theta (about y: downhill is +x);
 * returns the x travelled in t_run and the final x speed. */
/* Put a sphere at rest on the wall with gravity tilted by theta (about y: downhill is +x);
 * x and x speed after t_run / 2 and t_run. */
static void on_slope(const char *model, double mur, double theta, double t_run, double x[2],
                     double v[2]) {
  const double g[3] = {GRAV * sin(theta), 0, -GRAV * cos(theta)};
  WearCtx *ctx = dem_ctx();
  WearEffect *eff;
  WearScene *s = dem_scene(ctx, G, NU, 0.5, 0.9, mur, &eff);
  wear_effect_set_string(eff, "walls", "0,0,0, 0,0,1");
  wear_effect_set_string(eff, "rolling", model);
  wear_effect_set_real(eff, "gravity_x", g[0]);
  wear_effect_set_real(eff, "gravity_z", g[2]);
  wear_effect_set_real(eff, "duration", t_run / 10);
  dem_add(s, 0, 0, R - rest_overlap(GRAV * cos(theta)), R, RHO, 0, 0, 0);
  CHECK_OK(ctx, wear_scene_setup(s));
  double worst = 0;
  for (int k = 0; k < 10; k++) {
    CHECK_OK(ctx, wear_scene_run(s, 1));
    double lim, mr = rolling_torque(s, g, &lim, mur);
    worst = fmax(worst, mr / lim);
    if (getenv("DEM_TEST_VERBOSE"))
      printf("  %s t %.3f x %.6e v %.6e w %.6e  M/lim %.6f\n", model, (k + 1) * t_run / 10,
             dem_arr(s, WEAR_P_POSITION)[0], dem_arr(s, WEAR_P_VELOCITY)[0],
             dem_arr(s, WEAR_P_OMEGA)[1], mr / lim);
    if (k == 4 || k == 9) {
      x[k / 5] = dem_arr(s, WEAR_P_POSITION)[0];
      v[k / 5] = dem_arr(s, WEAR_P_VELOCITY)[0];
    }
  }
  if (!strcmp(model, "epsd"))
    CHECK(worst <= 1 + 1e-12);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
}

static void slope(void) {
  const double mur = 0.2, angle = atan(mur), t_run = 0.05;
  double x[2], v[2], xs[2], vs[2];
  on_slope("epsd", mur, 0.8 * angle, t_run, x, v);
  on_slope("standard", mur, 0.8 * angle, t_run, xs, vs);
  printf("slope at 0.8 atan(mu_r) = %.3f deg for %.2f s: epsd moved %.3e m (v %.2e m/s), "
         "standard moved %.3e m (v %.2e m/s)\n",
         0.8 * angle * 180 / M_PI, t_run, x[1], v[1], xs[1], vs[1]);
  /* held: the static elastic deflection (tangential spring F_t / S_t plus R M / k_r, each
   * ~1.7e-8 m here) and the overshoot of putting it down are 8e-8 m; 1e-4 R = 1.5e-7 m bounds
   * them, while a sphere free to roll would go (5/14) g sin(theta) t^2 = 1.4 mm */
  CHECK(fabs(x[1]) < 1e-4 * R);
  CHECK(fabs(x[1] - x[0]) < 1e-6 * R); /* and does not creep */
  CHECK(fabs(v[1]) < 1e-9);
  /* the standard model, a torque only against a spin, chatters and creeps at ~1e-5 m/s on
   * the same slope (what epsd fixes) */
  CHECK(fabs(vs[1]) > 1e-6 && xs[1] - xs[0] > 100 * fabs(x[1] - x[0]));

  const double theta = 1.5 * angle;
  on_slope("epsd", mur, theta, t_run, x, v);
  double a_th = 5.0 / 7.0 * GRAV * (sin(theta) - mur * cos(theta));
  double a = (v[1] - v[0]) / (t_run / 2);
  printf("slope at 1.5 atan(mu_r): epsd rolls down, a = %.5f m/s^2 over the second half "
         "(closed form (5/7) g (sin - mu_r cos) = %.5f, %+.3f %%)\n",
         a, a_th, 100 * (a / a_th - 1));
  /* 0.1 %: the levers R (cap) vs R - delta/2 (friction) differ by delta/2R ~ 5e-5; the first
   * half holds the start, where the spring winds up from zero with the sphere free (5 % more
   * speed in the first 5 ms) */
  CHECK_CLOSE(a / a_th, 1, 1e-3, "rolling down against the saturated EPSD torque");
}

int main(void) {
  rolling_stops(0.0);
  rolling_stops(0.3);
  slope();
  CHECK_DONE();
}
