/* Temporaries "<file>.tmp-<pid>" left by a writer killed mid-save are removed by the next save
 * of the same file when their process is gone, and only then: a live process's temporary (it
 * may be writing), another file's, and names that merely look alike stay.  The same for the
 * XDMF sidecar, and for the snapshot plugin's files and index. */
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "snapshot_test.h"

static void touch(const char *path) {
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (f) {
    fputs("partial", f);
    fclose(f);
  }
}

static int exists(const char *path) {
  struct stat st;
  return lstat(path, &st) == 0;
}

/* The pid of a process that has exited and been reaped: no process has it now (unless the
 * kernel hands it out again within microseconds, which needs a full pid wrap-around). */
static long dead_pid(void) {
  pid_t pid = fork();
  if (pid == 0)
    _exit(0);
  waitpid(pid, NULL, 0);
  return (long)pid;
}

static void test_save_cleans(void) {
  char dir[PATH_MAX], path[PATH_MAX + 32], name[PATH_MAX + 96];
  snap_tmpdir(dir, sizeof dir, "stale");
  snprintf(path, sizeof path, "%s/out.h5", dir);
  long dead = dead_pid(), dead2 = dead_pid();
  /* a live process: a child that waits until it is told to stop */
  pid_t live = fork();
  if (live == 0) {
    pause();
    _exit(0);
  }
  const char *removed_fmt[] = {"%s/out.h5.tmp-%ld", "%s/out.xdmf.tmp-%ld"};
  for (int i = 0; i < 2; i++) {
    snprintf(name, sizeof name, removed_fmt[i], dir, i ? dead2 : dead);
    touch(name);
  }
  snprintf(name, sizeof name, "%s/out.h5.tmp-%ld", dir, (long)live);
  touch(name);
  snprintf(name, sizeof name, "%s/other.h5.tmp-%ld", dir, dead);
  touch(name);
  snprintf(name, sizeof name, "%s/out.h5.tmp-%ldx", dir, dead);
  touch(name);
  snprintf(name, sizeof name, "%s/out.h5.tmp-0%ld", dir, dead);
  touch(name);

  WearCtx *ctx = NULL;
  CHECK_OK(ctx, wear_ctx_create(&ctx));
  int removed = -1;
  /* before any save: the call itself, on a file of nothing */
  snprintf(name, sizeof name, "%s/none.h5", dir);
  CHECK_OK(ctx, wear_file_remove_stale_temporaries(ctx, name, &removed));
  CHECK(removed == 0);
  CHECK_FAILS(ctx, wear_file_remove_stale_temporaries(ctx, "", &removed), WEAR_ERR_ARGUMENT,
              "empty");

  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_scene_save(s, path));
  for (int i = 0; i < 2; i++) {
    snprintf(name, sizeof name, removed_fmt[i], dir, i ? dead2 : dead);
    CHECK(!exists(name)); /* the dead writer's temporaries of this file and its sidecar */
  }
  snprintf(name, sizeof name, "%s/out.h5.tmp-%ld", dir, (long)live);
  CHECK(exists(name)); /* a live process may be writing it */
  snprintf(name, sizeof name, "%s/other.h5.tmp-%ld", dir, dead);
  CHECK(exists(name)); /* another file's: its own next save will judge */
  snprintf(name, sizeof name, "%s/out.h5.tmp-%ldx", dir, dead);
  CHECK(exists(name)); /* not "<file>.tmp-<pid>" */
  snprintf(name, sizeof name, "%s/out.h5.tmp-0%ld", dir, dead);
  CHECK(exists(name)); /* no pid is written with a leading zero */
  CHECK(exists(path));
  kill(live, SIGKILL);
  waitpid(live, NULL, 0);
  /* now that process is gone too: the next save removes its temporary */
  CHECK_OK(ctx, wear_file_remove_stale_temporaries(ctx, path, &removed));
  CHECK(removed == 1);
  snprintf(name, sizeof name, "%s/out.h5.tmp-%ld", dir, (long)live);
  CHECK(!exists(name));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  snap_rmdir(dir);
}

static void test_snapshot_cleans(void) {
  char dir[PATH_MAX], prefix[PATH_MAX + 16], name[PATH_MAX + 96];
  snap_tmpdir(dir, sizeof dir, "stale-snap");
  snprintf(prefix, sizeof prefix, "%s/run", dir);
  long dead = dead_pid();
  snprintf(name, sizeof name, "%s_000000.h5.tmp-%ld", prefix, dead);
  touch(name);
  snprintf(name, sizeof name, "%s.xdmf.tmp-%ld", prefix, dead);
  touch(name);
  WearCtx *ctx = NULL;
  CHECK_OK(ctx, wear_ctx_create(&ctx));
  WearEffect *snap = NULL;
  WearScene *s = snap_scene(ctx, prefix, &snap);
  CHECK_OK(ctx, wear_effect_set_int(snap, "every", 1));
  CHECK_OK(ctx, wear_scene_setup(s)); /* writes snapshot 0 and the index */
  snprintf(name, sizeof name, "%s_000000.h5.tmp-%ld", prefix, dead);
  CHECK(!exists(name));
  snprintf(name, sizeof name, "%s.xdmf.tmp-%ld", prefix, dead);
  CHECK(!exists(name));
  snprintf(name, sizeof name, "%s_000000.h5", prefix);
  CHECK(exists(name));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  snap_rmdir(dir);
}

int main(void) {
  test_save_cleans();
  test_snapshot_cleans();
  CHECK_DONE();
}
