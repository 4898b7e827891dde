/* The scene machinery end to end with the built-in plugins: only named plugins load, effects
 * are ordered from requires/provides, parameters are validated with clear messages, clocks
 * advance, the observer can stop a run, and a checkpoint resumes bit-exactly. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "wear/wear.h"

static WearScene *demo_scene(WearCtx *ctx, int reversed) {
  WearScene *s;
  wear_scene_create(ctx, &s);
  WearMesh *m;
  double lo[3] = {0, 0, 0}, hi[3] = {0.1, 0.02, 0.01};
  int n[3] = {4, 2, 2};
  if (wear_mesh_box(ctx, lo, hi, n, 1, &m) != WEAR_OK)
    return s;
  wear_scene_set_mesh(s, &m);
  WearEffect *fill, *decay, *probe;
  /* listed in reverse dependency order on purpose when reversed */
  if (reversed) {
    wear_scene_add_effect(s, "probe", "probe", &probe);
    wear_scene_add_effect(s, "cool", "decay", &decay);
    wear_scene_add_effect(s, "init", "fill", &fill);
  } else {
    wear_scene_add_effect(s, "init", "fill", &fill);
    wear_scene_add_effect(s, "cool", "decay", &decay);
    wear_scene_add_effect(s, "probe", "probe", &probe);
  }
  wear_effect_set_string(fill, "field", "temperature");
  wear_effect_set_string(fill, "unit", "K");
  wear_effect_set_real(fill, "value", 1123.15);
  wear_effect_set_real(decay, "tau", 20.0);
  wear_effect_set_real(decay, "target", 293.15);
  wear_effect_set_real(decay, "dt", 0.5);
  wear_effect_set_string(probe, "fields", "temperature");
  return s;
}

static int stop_after = 3;
static int observer(void *user, WearScene *scene, int64_t step) {
  (void)scene;
  (*(int *)user)++;
  return step >= stop_after;
}

int main(void) {
  WearCtx *ctx;
  CHECK(wear_ctx_create(&ctx) == WEAR_OK);

  /* ---- ordering, plugins opened, analytic decay ---- */
  WearScene *s = demo_scene(ctx, 1);
  CHECK_FAILS(ctx, wear_scene_step(s), WEAR_ERR_STATE, "before wear_scene_setup");
  CHECK_OK(ctx, wear_scene_setup(s));
  /* the provider moves first; probe and cool keep the order the scene gave them */
  CHECK(strcmp(wear_effect_name(wear_scene_effect_at(s, 0)), "init") == 0);
  CHECK(strcmp(wear_effect_name(wear_scene_effect_at(s, 1)), "probe") == 0);
  CHECK(strcmp(wear_effect_name(wear_scene_effect_at(s, 2)), "cool") == 0);
  /* only what the scene names: no dem, quench, elastic ... and none of the test modules */
  CHECK(strcmp(wear_scene_plugins(s), "probe,decay,fill") == 0);
  CHECK(wear_ctx_loaded_count(ctx) == 3);
  CHECK_OK(ctx, wear_scene_run(s, 40));
  CHECK(wear_scene_step_count(s) == 40);
  WearField *T;
  CHECK_OK(ctx, wear_scene_field(s, "temperature", &T));
  CHECK(strcmp(wear_field_unit(T), "K") == 0);
  /* T(t) = 293.15 + 830 exp(-t/20) at t = 40 * 0.5 s; the update is the exact propagator, so
   * only round-off separates them: 40 multiplications, a few ulp of 1e3 */
  double exact = 293.15 + 830.0 * exp(-20.0 / 20.0);
  const double *t = wear_field_data(T);
  for (int64_t i = 0; i < wear_field_count(T); i++)
    CHECK_CLOSE(t[i], exact, 1e-10, "exact propagator: round-off only");
  CHECK_CLOSE(wear_effect_clock(wear_scene_effect_at(s, 2)), 20.0, 1e-12, "40 x 0.5 s");
  /* the scene's clocks: decay is its only time effect, nothing measures distance */
  double scene_t = -1, scene_s = -1;
  CHECK(wear_scene_clock(s, WEAR_CLOCK_TIME, &scene_t) == 1);
  CHECK_CLOSE(scene_t, 20.0, 1e-12, "the scene's time is the decay clock");
  CHECK(wear_scene_clock(s, WEAR_CLOCK_DISTANCE, &scene_s) == 0 && scene_s == 0);
  CHECK(wear_scene_clock(s, WEAR_CLOCK_TIME, NULL) == 1);
  int64_t nrows;
  int ncols;
  const double *rows;
  const char *cols;
  CHECK_OK(ctx, wear_scene_series(s, "probe", &nrows, &ncols, &rows, &cols));
  CHECK(nrows == 40 && ncols == 6);
  CHECK(strcmp(cols, "step,time[s],distance[m],temperature.min[K],temperature.max[K],"
                     "temperature.mean[K]") == 0);
  if (nrows == 40 && ncols == 6) {
    /* probe runs before cool in each step here, so row k sees k-1 cooling steps */
    CHECK(rows[0] == 1.0 && rows[39 * 6] == 40.0);
    CHECK_CLOSE(rows[1], 0.0, 0, "probe ran before the first cooling step");
    CHECK_CLOSE(rows[39 * 6 + 1], 19.5, 1e-12, "39 x 0.5 s");
    CHECK_CLOSE(rows[39 * 6 + 5], 293.15 + 830.0 * exp(-19.5 / 20.0), 1e-10,
                "mean of a uniform field, exact propagator");
  }
  /* parameters are frozen after setup */
  WearEffect *cool;
  CHECK_OK(ctx, wear_scene_effect(s, "cool", &cool));
  CHECK_FAILS(ctx, wear_effect_set_real(cool, "tau", 1.0), WEAR_ERR_STATE, "after setup");

  /* ---- checkpoint after 20 steps, resume to 40: same bits as the straight run ---- */
  char path[] = "/tmp/wear_test_scene_XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  char h5[64];
  snprintf(h5, sizeof h5, "%s.h5", path);
  WearScene *a = demo_scene(ctx, 0);
  CHECK_OK(ctx, wear_scene_setup(a));
  CHECK_OK(ctx, wear_scene_run(a, 20));
  CHECK_OK(ctx, wear_scene_checkpoint(a, h5));
  WearScene *b = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, h5, &b));
  if (b) {
    CHECK(wear_scene_step_count(b) == 20);
    CHECK_OK(ctx, wear_scene_setup(b));
    WearEffect *bc;
    CHECK_OK(ctx, wear_scene_effect(b, "cool", &bc));
    CHECK_CLOSE(wear_effect_clock(bc), 10.0, 0, "clock restored exactly");
    CHECK_OK(ctx, wear_scene_run(b, 20));
    WearField *Tb;
    CHECK_OK(ctx, wear_scene_field(b, "temperature", &Tb));
    CHECK(memcmp(wear_field_data(Tb), wear_field_data(T),
                 sizeof(double) * (size_t)wear_field_count(T)) == 0);
    CHECK_OK(ctx, wear_scene_series(b, "probe", &nrows, &ncols, &rows, &cols));
    CHECK(nrows == 40);
  }
  wear_scene_destroy(&b);
  wear_scene_destroy(&a);
  unlink(h5);
  unlink(path);
  char xdmf[80];
  snprintf(xdmf, sizeof xdmf, "%s.xdmf", path);
  unlink(xdmf);

  /* ---- observer stops the run; steps taken are kept ---- */
  WearScene *o = demo_scene(ctx, 0);
  int calls = 0;
  wear_scene_set_observer(o, observer, &calls);
  CHECK_OK(ctx, wear_scene_setup(o));
  CHECK_FAILS(ctx, wear_scene_run(o, 10), WEAR_ERR_CANCELLED, "after step 3");
  CHECK(calls == 3 && wear_scene_step_count(o) == 3);
  wear_scene_destroy(&o);
  wear_scene_destroy(&s);

  /* ---- parameter validation ---- */
  WearEffect *e;
  s = demo_scene(ctx, 0);
  CHECK_OK(ctx, wear_scene_effect(s, "cool", &e));
  wear_effect_set_real(e, "taux", 3.0);
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_KEY, "did you mean 'tau'");
  wear_scene_destroy(&s);

  s = demo_scene(ctx, 0);
  wear_scene_effect(s, "cool", &e);
  wear_effect_set_real(e, "tau", -1.0);
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "tau = -1 s is out of range");
  CHECK(strstr(wear_ctx_last_error(ctx), "(0, 1e+12] s") != NULL);
  wear_scene_destroy(&s);

  s = demo_scene(ctx, 0);
  wear_scene_effect(s, "cool", &e);
  wear_effect_set_real(e, "dt", NAN);
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "dt = nan s");
  wear_scene_destroy(&s);

  s = demo_scene(ctx, 0);
  wear_scene_effect(s, "cool", &e);
  wear_effect_set_string(e, "tau", "fast");
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_ARGUMENT, "tau must be a real number");
  wear_scene_destroy(&s);

  s = demo_scene(ctx, 0);
  wear_scene_effect(s, "init", &e);
  wear_effect_set_string(e, "location", "nodes");
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "did you mean 'node'");
  wear_scene_destroy(&s);

  /* a required parameter missing */
  wear_scene_create(ctx, &s);
  wear_scene_add_effect(s, "probe", "probe", &e);
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_KEY, "'fields' is required");
  wear_scene_destroy(&s);

  /* a field nobody provides */
  wear_scene_create(ctx, &s);
  wear_scene_add_effect(s, "probe", "probe", &e);
  wear_effect_set_string(e, "fields", "hardness");
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_DEPENDENCY,
              "requires field 'hardness', which no effect");
  wear_scene_destroy(&s);

  /* duplicate instance names */
  wear_scene_create(ctx, &s);
  CHECK_OK(ctx, wear_scene_add_effect(s, "p", "probe", &e));
  CHECK_FAILS(ctx, wear_scene_add_effect(s, "p", "probe", &e), WEAR_ERR_ARGUMENT,
              "already has an effect named 'p'");
  wear_scene_destroy(&s);

  /* unknown plugin, and a plugin left out of this build */
  wear_scene_create(ctx, &s);
  wear_scene_add_effect(s, "x", "probee", &e);
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_KEY, "did you mean 'probe'");
  CHECK(strstr(wear_ctx_last_error(ctx), "effect 'x'") != NULL);
  wear_scene_destroy(&s);
  WearPluginInfo info;
  if (wear_ctx_plugin_by_name(ctx, "dem", &info) == WEAR_ERR_NOT_BUILT) {
    wear_scene_create(ctx, &s);
    wear_scene_add_effect(s, "soil", "dem", &e);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_NOT_BUILT, "plugin 'dem' not built");
    wear_scene_destroy(&s);
  }

  /* a cycle between two test modules (on the path through WEAR_TEST_PLUGINS) */
  wear_scene_create(ctx, &s);
  wear_scene_add_effect(s, "a", "cyclea", &e);
  wear_scene_add_effect(s, "b", "cycleb", &e);
  CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_DEPENDENCY, "cycle");
  CHECK(strstr(wear_ctx_last_error(ctx), "a -> b") != NULL);
  wear_scene_destroy(&s);

  /* a field added in code satisfies a requirement without a provider */
  WearMesh *m;
  double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  int nn[3] = {1, 1, 1};
  wear_scene_create(ctx, &s);
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, nn, 1, &m));
  wear_scene_set_mesh(s, &m);
  WearField *hard;
  CHECK_OK(ctx, wear_scene_add_field(s, "hardness", "HV", WEAR_LOC_NODE, 1, NULL, &hard));
  wear_scene_add_effect(s, "probe", "probe", &e);
  wear_effect_set_string(e, "fields", "hardness");
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_step(s));
  /* the quiet lookup for optional inputs records nothing */
  wear_ctx_clear_error(ctx);
  CHECK(wear_scene_has_field(s, "hardness") == 1 && wear_scene_has_field(s, "nothing") == 0);
  CHECK(wear_ctx_last_status(ctx) == WEAR_OK);
  wear_scene_destroy(&s);

  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
