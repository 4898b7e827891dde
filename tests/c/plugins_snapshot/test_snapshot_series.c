/* The snapshot effect through the public scene API: how many snapshots, at which steps and
 * times; every value in the last file equal bit for bit to the scene's arrays; an earlier
 * snapshot's field against the closed-form decay; the XDMF index listing each file; and bad
 * parameters refused with key, value, range and unit. */
#include "snapshot_test.h"

/* Snapshots every 0.25 s of scene time while decay advances 0.1 s per outer step: the first
 * step at or past each multiple is 3 (t = 0.30000000000000004), 5, 8 and 10 (t =
 * 0.9999999999999999, a hair under 1.0: the relative slack of 1e-9 takes it), plus the initial
 * state at step 0. */
static const int64_t expect_steps[] = {0, 3, 5, 8, 10};
#define NEXPECT 5

static double clock_after(int64_t steps) {
  double t = 0.0; /* the core adds each step's advance to the clock, in this order */
  for (int64_t k = 0; k < steps; k++)
    t += DT;
  return t;
}

static void check_same_doubles(const char *path, const char *dset, const double *want,
                               int64_t n) {
  int64_t got_n;
  double *got = snap_read(path, dset, H5T_NATIVE_DOUBLE, sizeof *got, &got_n);
  CHECK(got_n == n);
  if (got_n == n && n > 0) {
    int same = memcmp(got, want, (size_t)n * sizeof *got) == 0;
    if (!same)
      fprintf(stderr, "%s:%s differs from the scene\n", path, dset);
    CHECK(same); /* bit for bit: the file holds the doubles themselves */
  }
  free(got);
}

static void test_interval_series(void) {
  char dir[PATH_MAX], prefix[PATH_MAX + 16], path[PATH_MAX + 64];
  snap_tmpdir(dir, sizeof dir, "snap-series");
  snprintf(prefix, sizeof prefix, "%s/run", dir);
  WearCtx *ctx = NULL;
  CHECK_OK(ctx, wear_ctx_create(&ctx));
  WearEffect *snap = NULL;
  WearScene *s = snap_scene(ctx, prefix, &snap);
  CHECK_OK(ctx, wear_effect_set_real(snap, "interval", 0.25));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 10));

  for (int k = 0; k < NEXPECT; k++) {
    snprintf(path, sizeof path, "%s_%06d.h5", prefix, k);
    double t = -1;
    int64_t step = -1, index = -1;
    CHECK(snap_root_attr(path, "time", H5T_NATIVE_DOUBLE, &t) == 0);
    CHECK(snap_root_attr(path, "step", H5T_NATIVE_INT64, &step) == 0);
    CHECK(snap_root_attr(path, "index", H5T_NATIVE_INT64, &index) == 0);
    CHECK(step == expect_steps[k]);
    CHECK(index == k);
    CHECK(t == clock_after(expect_steps[k])); /* the decay's clock itself, not a recomputation */
    /* the particle field as decay left it after that many steps: T = 300 + (T0 - 300) q^n
     * with q = exp(-DT / TAU); n products of q carry n rounding errors, 1e-12 relative is
     * 100 times that for n <= 10 */
    int64_t n;
    double *temp = snap_read(path, "/particles/fields/temperature", H5T_NATIVE_DOUBLE,
                             sizeof *temp, &n);
    CHECK(n == NPART);
    for (int i = 0; temp && i < NPART && n == NPART; i++)
      CHECK_CLOSE(temp[i], 300.0 + (700.0 + 10.0 * i) * exp(-expect_steps[k] * DT / TAU),
                  1e-12 * 1000.0, "n <= 10 roundings of q^n, 1e-12 relative");
    free(temp);
    /* the tool where its rigid motion puts it at that time (the same evaluation: exact) */
    WearSurface *tool = NULL;
    CHECK_OK(ctx, wear_scene_surface(s, "tool", &tool));
    double moved[12];
    CHECK_OK(ctx, wear_surface_positions(tool, t, moved));
    check_same_doubles(path, "/surfaces/tool/nodes", moved, 12);
  }
  snprintf(path, sizeof path, "%s_%06d.h5", prefix, NEXPECT);
  FILE *extra = fopen(path, "rb");
  CHECK(extra == NULL); /* exactly NEXPECT snapshots */
  if (extra)
    fclose(extra);

  /* the last snapshot is the scene's final state: every array bit for bit */
  snprintf(path, sizeof path, "%s_%06d.h5", prefix, NEXPECT - 1);
  WearParticles *p = wear_scene_particles(s);
  static const char *const arrays[] = {"position", "velocity", "omega", "force", "torque",
                                       "radius", "mass"};
  static const int ncomp[] = {3, 3, 3, 3, 3, 1, 1};
  char dset[64];
  for (int k = 0; k < WEAR_P_ARRAY_COUNT; k++) {
    snprintf(dset, sizeof dset, "/particles/%s", arrays[k]);
    check_same_doubles(path, dset, wear_particles_array(p, k), NPART * ncomp[k]);
  }
  int64_t n;
  int64_t *ids = snap_read(path, "/particles/id", H5T_NATIVE_INT64, sizeof *ids, &n);
  CHECK(n == NPART && ids && memcmp(ids, wear_particles_ids(p), NPART * sizeof *ids) == 0);
  free(ids);
  int32_t *mat = snap_read(path, "/particles/material", H5T_NATIVE_INT32, sizeof *mat, &n);
  CHECK(n == NPART && mat && memcmp(mat, wear_particles_material(p), NPART * sizeof *mat) == 0);
  free(mat);
  WearField *f = NULL;
  CHECK_OK(ctx, wear_scene_field(s, "temperature", &f));
  check_same_doubles(path, "/particles/fields/temperature", wear_field_data(f), NPART);
  CHECK_OK(ctx, wear_scene_field(s, "wear_depth", &f));
  check_same_doubles(path, "/surfaces/tool/fields/wear_depth", wear_field_data(f), 4);
  WearSurface *tool = NULL;
  CHECK_OK(ctx, wear_scene_surface(s, "tool", &tool));
  int64_t *tris = snap_read(path, "/surfaces/tool/tris", H5T_NATIVE_INT64, sizeof *tris, &n);
  CHECK(n == 6 && tris && memcmp(tris, wear_surface_tris(tool), 6 * sizeof *tris) == 0);
  free(tris);

  /* the index: one Temporal collection, one member per file, in order */
  snprintf(path, sizeof path, "%s.xdmf", prefix);
  char *xdmf = snap_slurp(path);
  CHECK(xdmf != NULL);
  CHECK(snap_count(xdmf, "CollectionType=\"Temporal\"") == 1);
  CHECK(snap_count(xdmf, "<Time Value=") == NEXPECT);
  CHECK(snap_count(xdmf, "TopologyType=\"Polyvertex\"") == NEXPECT);
  CHECK(snap_count(xdmf, "TopologyType=\"Triangle\"") == NEXPECT);
  char *last = xdmf ? strstr(xdmf, "run_000004.h5:/particles/position") : NULL;
  CHECK(last != NULL);
  CHECK(xdmf && strstr(xdmf, "</Xdmf>\n") != NULL);
  free(xdmf);
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  snap_rmdir(dir);
}

/* every = 4 outer steps without the initial state: steps 4 and 8 of 10. */
static void test_every_steps(void) {
  char dir[PATH_MAX], prefix[PATH_MAX + 16], path[PATH_MAX + 64];
  snap_tmpdir(dir, sizeof dir, "snap-every");
  snprintf(prefix, sizeof prefix, "%s/run", dir);
  WearCtx *ctx = NULL;
  CHECK_OK(ctx, wear_ctx_create(&ctx));
  WearEffect *snap = NULL;
  WearScene *s = snap_scene(ctx, prefix, &snap);
  CHECK_OK(ctx, wear_effect_set_int(snap, "every", 4));
  CHECK_OK(ctx, wear_effect_set_bool(snap, "initial", 0));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 10));
  for (int k = 0; k < 3; k++) {
    int64_t step = -1;
    snprintf(path, sizeof path, "%s_%06d.h5", prefix, k);
    int found = snap_root_attr(path, "step", H5T_NATIVE_INT64, &step) == 0;
    CHECK(found == (k < 2));
    if (k < 2)
      CHECK(step == 4 * (k + 1));
  }
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  snap_rmdir(dir);
}

/* Setup must fail with this status and a message naming all of the texts. */
static void refused(const char *what, const char *key, double real, int64_t integer,
                    const char *output, int with_time, int status, const char *t1,
                    const char *t2) {
  char dir[PATH_MAX], prefix[PATH_MAX + 16];
  snap_tmpdir(dir, sizeof dir, "snap-bad");
  snprintf(prefix, sizeof prefix, "%s/run", dir);
  WearCtx *ctx = NULL;
  CHECK_OK(ctx, wear_ctx_create(&ctx));
  WearEffect *snap = NULL;
  WearScene *s = NULL;
  if (with_time) {
    s = snap_scene(ctx, output ? output : prefix, &snap);
  } else {
    CHECK_OK(ctx, wear_scene_create(ctx, &s));
    CHECK_OK(ctx, wear_scene_add_effect(s, "snap", "snapshot", &snap));
    CHECK_OK(ctx, wear_effect_set_string(snap, "output", prefix));
  }
  if (!strcmp(key, "both")) {
    CHECK_OK(ctx, wear_effect_set_real(snap, "interval", real));
    CHECK_OK(ctx, wear_effect_set_int(snap, "every", integer));
  } else if (!strcmp(key, "interval")) {
    CHECK_OK(ctx, wear_effect_set_real(snap, "interval", real));
  } else if (!strcmp(key, "every")) {
    CHECK_OK(ctx, wear_effect_set_int(snap, "every", integer));
  }
  int rc = wear_scene_setup(s);
  const char *msg = wear_ctx_last_error(ctx);
  if (rc != status || !strstr(msg, t1) || (t2 && !strstr(msg, t2))) {
    fprintf(stderr, "%s: status %d (expected %d), message '%s' should name '%s' and '%s'\n",
            what, rc, status, msg, t1, t2 ? t2 : "");
    check_failures++;
  }
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  snap_rmdir(dir);
}

static void test_refusals(void) {
  /* the core's table check: key, value, unit and the allowed range */
  refused("negative interval", "interval", -0.5, 0, NULL, 1, WEAR_ERR_RANGE,
          "interval = -0.5 s is out of range", "allowed [0, 1e+12] s");
  refused("NaN interval", "interval", NAN, 0, NULL, 1, WEAR_ERR_RANGE, "interval = nan s",
          "out of range");
  refused("huge interval", "interval", 1e13, 0, NULL, 1, WEAR_ERR_RANGE, "interval = 1e+13 s",
          "allowed [0, 1e+12] s");
  refused("negative every", "every", 0, -3, NULL, 1, WEAR_ERR_RANGE, "every = -3 steps",
          "out of range");
  /* the plugin's own checks */
  refused("neither set", "none", 0, 0, NULL, 1, WEAR_ERR_RANGE,
          "interval = 0 s and every = 0 steps: set exactly one", "(0, 1e+12] s or every in [1, "
          "1000000000] steps");
  refused("both set", "both", 0.5, 2, NULL, 1, WEAR_ERR_RANGE,
          "interval = 0.5 s and every = 2 steps: set exactly one", NULL);
  refused("interval without a time effect", "interval", 0.5, 0, NULL, 0, WEAR_ERR_STATE,
          "interval = 0.5 s counts scene time", "use every");
  refused("colon in the file name", "every", 0, 1, "a:b", 1, WEAR_ERR_ARGUMENT,
          "output = 'a:b': the file name part must not contain ':'", NULL);
  refused("missing directory", "every", 0, 1, "no-such-dir-for-snapshots/run", 1, WEAR_ERR_IO,
          "output = 'no-such-dir-for-snapshots/run'", "does not exist");
}

int main(void) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* a missing file is a CHECK, not HDF5's printout */
  test_interval_series();
  test_every_steps();
  test_refusals();
  CHECK_DONE();
}
