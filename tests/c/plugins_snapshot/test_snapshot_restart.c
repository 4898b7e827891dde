/* The snapshot series across a restart and a crash.
 * Restart: a run checkpointed after 4 of 10 steps and continued is the reference; a second run
 * loaded from that checkpoint cuts the index back to the checkpoint's 2 snapshots at setup,
 * and after the remaining 6 steps its index is byte-identical to the reference's (same files,
 * same times, none twice) and its last file holds the same values bit for bit.
 * Crash: a child process writing a 4.8 MB snapshot every outer step is SIGKILLed at four
 * moments; every snapshot its index lists must then open and hold all of its particles. */
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "snapshot_test.h"

static void *read_doubles_text(const char *path, const char *dset, int64_t *n) {
  return snap_read(path, dset, H5T_NATIVE_DOUBLE, sizeof(double), n);
}

static void test_restart(void) {
  char dir[PATH_MAX], prefix[PATH_MAX + 16], ck[PATH_MAX + 16], path[PATH_MAX + 64];
  snap_tmpdir(dir, sizeof dir, "snap-restart");
  snprintf(prefix, sizeof prefix, "%s/run", dir);
  snprintf(ck, sizeof ck, "%s/ck.h5", dir);
  snprintf(path, sizeof path, "%s.xdmf", prefix);
  char last[PATH_MAX + 64];
  snprintf(last, sizeof last, "%s_%06d.h5", prefix, 4);

  WearCtx *ctx = NULL;
  CHECK_OK(ctx, wear_ctx_create(&ctx));
  WearEffect *snap = NULL;
  WearScene *s = snap_scene(ctx, prefix, &snap);
  CHECK_OK(ctx, wear_effect_set_real(snap, "interval", 0.25));
  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 4));
  CHECK_OK(ctx, wear_scene_checkpoint(s, ck));
  CHECK_OK(ctx, wear_scene_run(s, 6));
  wear_scene_destroy(&s);
  char *reference = snap_slurp(path);
  CHECK(reference && snap_count(reference, "<Time Value=") == 5);
  static const char *const dsets[] = {"/particles/position", "/particles/velocity",
                                      "/particles/fields/temperature", "/surfaces/tool/nodes",
                                      "/surfaces/tool/fields/wear_depth"};
  enum { NDSETS = sizeof dsets / sizeof dsets[0] };
  double *want[NDSETS];
  int64_t want_n[NDSETS];
  for (int k = 0; k < NDSETS; k++)
    want[k] = (double *)read_doubles_text(last, dsets[k], &want_n[k]);

  WearScene *r = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, ck, &r));
  CHECK_OK(ctx, wear_scene_setup(r));
  char *cut = snap_slurp(path);
  CHECK(cut && snap_count(cut, "<Time Value=") == 2); /* steps 0 and 3: the checkpoint's */
  free(cut);
  CHECK_OK(ctx, wear_scene_run(r, 6));
  char *resumed = snap_slurp(path);
  CHECK(reference && resumed && strcmp(reference, resumed) == 0);
  for (int k = 0; k < NDSETS; k++) {
    int64_t n;
    double *got = (double *)read_doubles_text(last, dsets[k], &n);
    CHECK(want[k] && got && n == want_n[k] && n > 0);
    if (want[k] && got && n == want_n[k])
      CHECK(memcmp(got, want[k], (size_t)n * sizeof *got) == 0);
    free(got);
    free(want[k]);
  }
  free(reference);
  free(resumed);
  wear_scene_destroy(&r);
  wear_ctx_destroy(&ctx);
  snap_rmdir(dir);
}

#define BIG 30000 /* particles: 30000 x 20 values x 8 bytes = 4.8 MB per snapshot */

static void child_run(const char *prefix) {
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  WearEffect *snap = NULL;
  if (wear_ctx_create(&ctx) || wear_scene_create(ctx, &s) ||
      wear_scene_add_effect(s, "snap", "snapshot", &snap) ||
      wear_effect_set_string(snap, "output", prefix) || wear_effect_set_int(snap, "every", 1))
    _exit(2);
  double *xyz = malloc(3 * BIG * sizeof *xyz), *r = malloc(BIG * sizeof *r);
  int32_t *mat = calloc(BIG, sizeof *mat);
  if (!xyz || !r || !mat)
    _exit(2);
  for (int i = 0; i < BIG; i++) {
    xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = 1e-3 * i;
    r[i] = 1e-3;
  }
  if (wear_particles_add(wear_scene_particles(s), BIG, xyz, r, mat, 2650.0) ||
      wear_scene_setup(s))
    _exit(2);
  wear_scene_run(s, 100000); /* killed long before the end */
  _exit(3);
}

static void sleep_ms(double ms) {
  struct timespec t = {(time_t)(ms / 1000), (long)((ms - 1000 * (time_t)(ms / 1000)) * 1e6)};
  while (nanosleep(&t, &t) != 0) {
  }
}

/* Kill the writer at a moment (ms after its index first lists 'after' snapshots); then every
 * snapshot the index lists must be whole. */
static void kill_and_check(const char *dir, int after, double ms) {
  char prefix[PATH_MAX + 16], index[PATH_MAX + 32], path[PATH_MAX + 64];
  snprintf(prefix, sizeof prefix, "%s/kill%d-%g", dir, after, ms);
  snprintf(index, sizeof index, "%s.xdmf", prefix);
  pid_t pid = fork();
  if (pid == 0)
    child_run(prefix);
  CHECK(pid > 0);
  if (pid <= 0)
    return;
  /* wait for the index to list 'after' snapshots (at most 20 s) */
  for (int i = 0; i < 20000; i++) {
    char *text = snap_slurp(index);
    int n = snap_count(text, "<Time Value=");
    free(text);
    if (n >= after)
      break;
    sleep_ms(1);
  }
  sleep_ms(ms);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status)); /* killed while writing, not finished or failed */
  char *text = snap_slurp(index);
  CHECK(text != NULL);
  int listed = snap_count(text, "<Time Value=");
  CHECK(listed >= after);
  CHECK(text && strstr(text, "</Xdmf>\n") != NULL); /* never a torn index */
  for (int k = 0; k < listed; k++) {
    snprintf(path, sizeof path, "%s_%06d.h5", prefix, k);
    int64_t n;
    double *pos = snap_read(path, "/particles/position", H5T_NATIVE_DOUBLE, sizeof *pos, &n);
    if (n != 3 * BIG)
      fprintf(stderr, "snapshot %d of %d listed is not whole (%lld values)\n", k, listed,
              (long long)n);
    CHECK(n == 3 * BIG);
    CHECK(pos && pos[3 * (BIG - 1)] == 1e-3 * (BIG - 1));
    free(pos);
  }
  free(text);
}

static void test_kill(void) {
  char dir[PATH_MAX];
  snap_tmpdir(dir, sizeof dir, "snap-kill");
  kill_and_check(dir, 1, 0.0);
  kill_and_check(dir, 2, 3.0);
  kill_and_check(dir, 2, 11.0);
  kill_and_check(dir, 3, 27.0);
  snap_rmdir(dir);
}

int main(void) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  test_restart();
  test_kill();
  CHECK_DONE();
}
