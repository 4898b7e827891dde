/* A checkpoint killed mid-write never leaves a torn file: a child process rewrites a large
 * checkpoint in a loop and is SIGKILLed at five different moments (after a different number of
 * rewrites, and 0 to 30 ms into writing a temporary); each time the file at the
 * path must load and be one complete checkpoint (every value of its big field equal to the
 * stamp it was written with).  Temporaries the killed child left behind ("<path>.tmp-<pid>")
 * may exist; they must not be taken for the checkpoint, and loading one must not crash. */
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "internal.h"
#include "wear/wear.h"

/* 40 x 40 x 40 cells, 6 tets each: 384000 tets x 6 components = 2.3e6 values (18 MB) */
#define CELLS 40
#define NCOMP 6

static char tmpdir[PATH_MAX];

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void sleep_s(double s) {
  struct timespec t = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
  while (nanosleep(&t, &t) != 0 && errno == EINTR) {
  }
}

static WearScene *big_scene(WearCtx *ctx) {
  WearScene *s = NULL;
  WearMesh *mesh = NULL;
  WearField *f = NULL;
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const int n[3] = {CELLS, CELLS, CELLS};
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &mesh));
  if (!s || !mesh) {
    wear_mesh_destroy(&mesh);
    wear_scene_destroy(&s);
    return NULL;
  }
  CHECK_OK(ctx, wear_scene_set_mesh(s, &mesh));
  CHECK_OK(ctx, wear_scene_add_field(s, "stamp", "1", WEAR_LOC_ELEMENT, NCOMP, NULL, &f));
  CHECK_OK(ctx, wear_scene_add_effect(s, "probe", "probe", NULL));
  if (!f)
    wear_scene_destroy(&s);
  return s;
}

/* Mark the whole scene with k: the big field, the step count and an effect state. */
static void stamp(WearScene *s, int64_t k) {
  WearField *f = NULL;
  wear_scene_field(s, "stamp", &f);
  double *d = wear_field_data(f);
  int64_t n = wear_field_count(f) * wear_field_ncomp(f);
  for (int64_t i = 0; i < n; i++)
    d[i] = (double)k;
  wear_scene_set_step_count(s, k);
  WearEffect *e = wear_scene_effect_at(s, 0);
  e->clock = (double)k;
  e->calls = k;
  for (int i = 0; i < s->npending; i++)
    wear_blob_free(&s->pending_state[i]);
  s->npending = 0;
  wear_scene_add_pending_state(s, "probe", (double)k, k, &k, sizeof k);
}

/* Load path; 1 and *k when it is one complete checkpoint, 0 when it fails to load, -1 when it
 * loads but is inconsistent (a torn file that passed as whole: the worst outcome). */
static int check_file(WearCtx *ctx, const char *path, int64_t expect_values, int64_t *k) {
  WearScene *s = NULL;
  if (wear_scene_load(ctx, path, &s) != WEAR_OK)
    return 0;
  int ok = 1;
  WearField *f = NULL;
  *k = wear_scene_step_count(s);
  if (wear_scene_field(s, "stamp", &f) != WEAR_OK ||
      wear_field_count(f) * wear_field_ncomp(f) != expect_values)
    ok = -1;
  for (int64_t i = 0; ok == 1 && i < expect_values; i++)
    if (wear_field_data(f)[i] != (double)*k)
      ok = -1;
  if (ok == 1 && (s->npending != 1 || s->pending_calls[0] != *k ||
                  s->pending_clock[0] != (double)*k || s->pending_state[0].n != 8 ||
                  memcmp(s->pending_state[0].data, k, 8) != 0))
    ok = -1;
  wear_scene_destroy(&s);
  return ok;
}

/* Names in tmpdir that start with prefix, into out (up to max). */
static int list_prefixed(const char *prefix, char out[][PATH_MAX + 260], int max) {
  DIR *d = opendir(tmpdir);
  int n = 0;
  struct dirent *e;
  while (d && (e = readdir(d)))
    if (!strncmp(e->d_name, prefix, strlen(prefix)) && n < max)
      snprintf(out[n++], PATH_MAX + 260, "%s/%s", tmpdir, e->d_name);
  if (d)
    closedir(d);
  return n;
}

int main(void) {
  const char *base = getenv("TMPDIR");
  snprintf(tmpdir, sizeof tmpdir, "%s/wear-kill-XXXXXX", base && *base ? base : "/tmp");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 1;
  }
  char path[PATH_MAX + 16], xdmf[PATH_MAX + 16];
  snprintf(path, sizeof path, "%s/ck.h5", tmpdir);
  snprintf(xdmf, sizeof xdmf, "%s/ck.xdmf", tmpdir);
  WearCtx *ctx = NULL;
  CHECK(wear_ctx_create(&ctx) == WEAR_OK);
  WearScene *s = ctx ? big_scene(ctx) : NULL;
  if (!s) {
    wear_ctx_destroy(&ctx);
    CHECK(0);
    CHECK_DONE();
  }
  WearField *f = NULL;
  wear_scene_field(s, "stamp", &f);
  const int64_t nvalues = wear_field_count(f) * wear_field_ncomp(f);

  /* checkpoint A (stamp 0), timed, so the kills can land before, during and after writes */
  stamp(s, 0);
  double t0 = now_s();
  CHECK_OK(ctx, wear_scene_checkpoint(s, path));
  double tw = now_s() - t0;
  struct stat st;
  CHECK(stat(path, &st) == 0);
  printf("checkpoint: %lld values, %.1f MB, written in %.1f ms\n", (long long)nvalues,
         (double)st.st_size / 1e6, 1e3 * tw);
  int64_t k = -1, last = 0;
  CHECK(check_file(ctx, path, nvalues, &k) == 1 && k == 0);

  const double factors[5] = {0.2, 0.7, 1.3, 2.2, 3.9};
  const double offsets[5] = {0.0, 0.002, 0.005, 0.010, 0.030};
  int leftovers = 0, newer = 0;
  for (int round = 0; round < 5; round++) {
    double delay = factors[round] * tw;
    if (delay < 0.005)
      delay = 0.005;
    fflush(stdout);
    fflush(stderr);
    double t_fork = now_s();
    pid_t pid = fork();
    CHECK(pid >= 0);
    if (pid == 0) {
      /* the child: rewrite the checkpoint with ever larger stamps until killed */
      for (int64_t i = 1; i < 100000; i++) {
        stamp(s, 1000 * (round + 1) + i);
        if (wear_scene_checkpoint(s, path) != WEAR_OK)
          _exit(2);
      }
      _exit(0);
    }
    if (pid < 0)
      break;
    /* let it run a while, then catch it inside a write: wait for its temporary to appear and
     * kill it a few milliseconds into writing it */
    sleep_s(delay);
    char child_tmp[PATH_MAX + 64];
    snprintf(child_tmp, sizeof child_tmp, "%s.tmp-%ld", path, (long)pid);
    double t_wait = now_s();
    while (access(child_tmp, F_OK) != 0 && now_s() - t_wait < 5.0)
      sleep_s(0.0001);
    sleep_s(offsets[round]);
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

    int r = check_file(ctx, path, nvalues, &k);
    if (r != 1)
      fprintf(stderr, "round %d: %s: %s\n", round, r == 0 ? "does not load" : "torn",
              wear_ctx_last_error(ctx));
    CHECK(r == 1);
    /* A itself, or a checkpoint of this round: never an older one, never a mixture */
    CHECK(r != 1 || k == last || (k > 1000 * (round + 1) && k < 1000 * (round + 2)));
    if (r == 1 && k != last)
      newer++;
    if (r == 1)
      last = k;

    /* the sidecar is replaced atomically too */
    FILE *x = fopen(xdmf, "rb");
    char tail[16] = "";
    CHECK(x != NULL);
    if (x) {
      fseek(x, -8, SEEK_END);
      size_t got = fread(tail, 1, 8, x);
      tail[got] = '\0';
      fclose(x);
    }
    CHECK(strcmp(tail, "</Xdmf>\n") == 0);

    printf("round %d: killed %.1f ms after its temporary appeared (%.1f ms after the fork): "
           "the file holds stamp %lld (%s)\n",
           round, 1e3 * offsets[round], 1e3 * (now_s() - t_fork), (long long)k,
           k == 0 ? "checkpoint A" : "a newer checkpoint");
    /* leftovers of the killed child: never the checkpoint; loading one must not crash */
    char left[8][PATH_MAX + 260];
    int nleft = list_prefixed("ck.", left, 8);
    int ntmp = 0;
    for (int i = 0; i < nleft; i++) {
      if (!strstr(left[i], ".tmp-"))
        continue;
      ntmp++;
      int64_t kt = -1;
      struct stat ts;
      off_t size = stat(left[i], &ts) == 0 ? ts.st_size : -1;
      int rt = check_file(ctx, left[i], nvalues, &kt);
      CHECK(rt != -1); /* a torn temporary is refused, a complete one is consistent */
      printf("  temporary left behind: %s, %lld bytes: %s\n", strrchr(left[i], '/') + 1, (long long)size,
             rt == 0 ? "refused on load" : "complete (killed before its rename)");
      unlink(left[i]);
    }
    leftovers += ntmp;
  }
  printf("%d of 5 kills found a newer complete checkpoint; %d temporaries left in total\n",
         newer, leftovers);

  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  char all[16][PATH_MAX + 260];
  int n = list_prefixed("", all, 16);
  for (int i = 0; i < n; i++)
    unlink(all[i]);
  rmdir(tmpdir);
  CHECK_DONE();
}
