/* snapshot: every 'interval' seconds of scene time, or every 'every' outer steps, write the
 * particles and the surfaces (at their current, moved positions) with their fields to a new
 * file <output>_<k>.h5 and rewrite the XDMF index <output>.xdmf, a Temporal collection that
 * ParaView opens as one time series.  The first snapshot is the state at setup (time 0) unless
 * 'initial' is false.  A restart from a checkpoint continues the numbering and the index from
 * the checkpoint's state: snapshots a crashed run wrote after that checkpoint are overwritten,
 * never listed twice.  docs/snapshot.md is the user guide. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "snapshot.h"

/* Upper bounds of the ranges: far beyond any run, small enough to keep k * interval exact. */
#define MAX_INTERVAL 1e12
#define MAX_EVERY 1000000000

static const WearParamSpec params[] = {
  {"output", WEAR_PARAM_STRING, "", 0, "snapshot", 0, 0, 0, 0, NULL,
   "path prefix: the index <output>.xdmf and one file <output>_<k>.h5 per snapshot (k = "
   "000000, 000001, ...); its directory must exist"},
  {"interval", WEAR_PARAM_REAL, "s", 0, NULL, 0, MAX_INTERVAL, 0, 0, NULL,
   "scene time between snapshots (a snapshot at the end of the first outer step at or past "
   "each multiple); 0: count outer steps with 'every' instead"},
  {"every", WEAR_PARAM_INT, "steps", 0, NULL, 0, MAX_EVERY, 0, 0, NULL,
   "outer steps between snapshots; 0: use 'interval'.  Set exactly one of the two"},
  {"initial", WEAR_PARAM_BOOL, "", 1, NULL, 0, 1, 0, 0, NULL,
   "also write the state at setup (time 0) as the first snapshot"},
};

/* Relative slack when comparing the scene time with k * interval: the time is a sum of outer
 * steps, whose round-off after 10^6 steps is about 10^6 * 1.1e-16 = 1e-10 relative. */
#define TIME_SLACK 1e-9

#define STATE_MAGIC 0x736e6170u /* "snap", version 1 of the checkpoint layout */

typedef struct SnapState {
  int64_t count;  /* snapshots written (and listed in the index) */
  int64_t next_k; /* interval mode: the next multiple of interval to reach */
  char **grids;   /* XDMF text of each snapshot, in order */
  int64_t cap;
  int warned_skip; /* outer steps longer than interval: said once */
} SnapState;

static int snap_create(WearEffect *e, void **state) {
  double interval = wear_effect_real(e, "interval");
  int64_t every = wear_effect_int(e, "every");
  if ((interval > 0) == (every > 0))
    return wear_effect_error(
        e, WEAR_ERR_RANGE,
        "interval = %g s and every = %" PRId64 " steps: set exactly one of them, interval in "
        "(0, %g] s or every in [1, %d] steps (the other 0)",
        interval, every, MAX_INTERVAL, MAX_EVERY);
  SnapState *s = calloc(1, sizeof *s);
  if (!s)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "no memory for the snapshot state");
  s->next_k = 1;
  *state = s;
  return WEAR_OK;
}

static void snap_destroy(void *state) {
  SnapState *s = state;
  if (!s)
    return;
  for (int64_t i = 0; i < s->count; i++)
    free(s->grids[i]);
  free(s->grids);
  free(s);
}

/* The scene's time: the largest clock of the time effects (what the DEM has simulated); in a
 * scene without any, the outer steps completed, so the index's times still increase. */
static double scene_time(WearScene *scene, int64_t steps) {
  double t;
  return wear_scene_clock(scene, WEAR_CLOCK_TIME, &t) ? t : (double)steps;
}

static int has_time_effect(WearScene *scene) {
  return wear_scene_clock(scene, WEAR_CLOCK_TIME, NULL);
}

/* "<output>_<index>.h5" (full) and its basename (as the index references it). */
static int h5_name(WearEffect *e, int64_t index, char *path, size_t size, const char **base) {
  const char *out = wear_effect_string(e, "output");
  int n = snprintf(path, size, "%s_%06" PRId64 ".h5", out, index);
  if (n < 0 || (size_t)n >= size)
    return wear_effect_error(e, WEAR_ERR_RANGE, "output = '%s' is too long: at most %zu "
                             "characters", out, size - 24);
  const char *slash = strrchr(path, '/');
  *base = slash ? slash + 1 : path;
  return WEAR_OK;
}

static int index_path(WearEffect *e, char *path, size_t size) {
  const char *out = wear_effect_string(e, "output");
  int n = snprintf(path, size, "%s.xdmf", out);
  if (n < 0 || (size_t)n >= size)
    return wear_effect_error(e, WEAR_ERR_RANGE, "output = '%s' is too long: at most %zu "
                             "characters", out, size - 24);
  return WEAR_OK;
}

static int write_index(WearEffect *e, SnapState *s) {
  char path[4096];
  int rc = index_path(e, path, sizeof path);
  return rc ? rc : snapshot_write_index(e, path, s->count, s->grids);
}

/* Write snapshot number s->count, then list it in the index. */
static int take(WearEffect *e, SnapState *s, WearScene *scene, double t, int64_t step) {
  char path[4096];
  const char *base = NULL;
  int rc = h5_name(e, s->count, path, sizeof path, &base);
  if (rc)
    return rc;
  if (s->count == s->cap) {
    int64_t cap = s->cap ? 2 * s->cap : 16;
    char **grown = realloc(s->grids, (size_t)cap * sizeof *grown);
    if (!grown)
      return wear_effect_error(e, WEAR_ERR_MEMORY, "no memory for %" PRId64 " snapshots", cap);
    s->grids = grown;
    s->cap = cap;
  }
  if ((rc = snapshot_write_h5(e, scene, path, s->count, t, step)) != WEAR_OK)
    return rc;
  char *grid = snapshot_xdmf_grid(scene, base, s->count, t);
  if (!grid)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "no memory for the XDMF of snapshot %" PRId64,
                             s->count);
  s->grids[s->count++] = grid;
  rc = write_index(e, s);
  if (rc == WEAR_OK)
    wear_effect_log(e, WEAR_LOG_DEBUG, "snapshot %" PRId64 " at t = %.9g s (step %" PRId64
                    ") in '%s'", s->count - 1, t, step, path);
  return rc;
}

static int snap_setup(WearEffect *e, void *state, WearScene *scene) {
  SnapState *s = state;
  if (wear_effect_real(e, "interval") > 0 && !has_time_effect(scene))
    return wear_effect_error(e, WEAR_ERR_STATE,
                             "interval = %g s counts scene time, but no effect of this scene "
                             "advances time (clock 'time'); use every (outer steps) instead",
                             wear_effect_real(e, "interval"));
  /* a missing directory is said now, naming the key, rather than at the first snapshot */
  char dir[4096];
  const char *out = wear_effect_string(e, "output");
  const char *slash = strrchr(out, '/');
  if (!out[0] || (slash && slash[1] == '\0'))
    return wear_effect_error(e, WEAR_ERR_ARGUMENT, "output = '%s': must name a file prefix, "
                             "not a directory", out);
  /* XDMF names a dataset "<file>:<path>": a colon in the file's name would split it there */
  if (strchr(slash ? slash + 1 : out, ':'))
    return wear_effect_error(e, WEAR_ERR_ARGUMENT, "output = '%s': the file name part must not "
                             "contain ':' (XDMF separates file and dataset with it)", out);
  if (slash) {
    size_t n = slash == out ? 1 : (size_t)(slash - out);
    if (n >= sizeof dir)
      return wear_effect_error(e, WEAR_ERR_RANGE, "output = '%s' is too long", out);
    memcpy(dir, out, n);
    dir[n] = '\0';
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
      return wear_effect_error(e, WEAR_ERR_IO, "output = '%s': directory '%s' %s", out, dir,
                               errno == ENOENT ? "does not exist" : "is not usable");
  }
  /* a restart carries its snapshots in the checkpoint state (restore follows) */
  if (wear_effect_restarting(e) || !wear_effect_bool(e, "initial"))
    return WEAR_OK;
  int64_t steps = wear_scene_step_count(scene);
  return take(e, s, scene, scene_time(scene, steps), steps);
}

static int snap_step(WearEffect *e, void *state, WearScene *scene, double *advance) {
  (void)advance;
  SnapState *s = state;
  int64_t step = wear_scene_step_count(scene) + 1; /* the step being completed */
  double t = scene_time(scene, step);
  int64_t every = wear_effect_int(e, "every");
  if (every > 0)
    return step % every == 0 ? take(e, s, scene, t, step) : WEAR_OK;
  double interval = wear_effect_real(e, "interval");
  if (t < (double)s->next_k * interval * (1.0 - TIME_SLACK))
    return WEAR_OK;
  /* the multiples of interval this step reached: one snapshot for all of them */
  int64_t reached = (int64_t)floor(t / interval * (1.0 + TIME_SLACK));
  if (reached > s->next_k && !s->warned_skip) {
    wear_effect_log(e, WEAR_LOG_WARNING,
                    "an outer step passed %" PRId64 " multiples of interval = %g s (t = %g s): "
                    "one snapshot per outer step at most; shorten the outer step for more",
                    reached - s->next_k + 1, interval, t);
    s->warned_skip = 1;
  }
  s->next_k = reached + 1;
  return take(e, s, scene, t, step);
}

/* State: magic, count, next_k, then each snapshot's XDMF text (length, bytes). */
static int snap_checkpoint(WearEffect *e, void *state, WearBlob *out) {
  (void)e;
  SnapState *s = state;
  uint32_t magic = STATE_MAGIC;
  int rc = wear_blob_append(out, &magic, sizeof magic);
  if (!rc)
    rc = wear_blob_append(out, &s->count, sizeof s->count);
  if (!rc)
    rc = wear_blob_append(out, &s->next_k, sizeof s->next_k);
  for (int64_t i = 0; !rc && i < s->count; i++) {
    uint64_t len = strlen(s->grids[i]);
    rc = wear_blob_append(out, &len, sizeof len);
    if (!rc)
      rc = wear_blob_append(out, s->grids[i], (size_t)len);
  }
  return rc;
}

static int snap_restore(WearEffect *e, void *state, const void *data, size_t n) {
  SnapState *s = state;
  const unsigned char *p = data, *end = p + n;
  uint32_t magic = 0;
  int64_t count = 0, next_k = 0;
  if (n < sizeof magic + 2 * sizeof count)
    return wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state is %zu bytes: too short", n);
  memcpy(&magic, p, sizeof magic);
  p += sizeof magic;
  memcpy(&count, p, sizeof count);
  p += sizeof count;
  memcpy(&next_k, p, sizeof next_k);
  p += sizeof next_k;
  if (magic != STATE_MAGIC || count < 0 || next_k < 1 || (uint64_t)count > n)
    return wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state is not a snapshot state "
                             "(magic %#x, %" PRId64 " snapshots, next %" PRId64 ")",
                             magic, count, next_k);
  char **grids = calloc(count > 0 ? (size_t)count : 1, sizeof *grids);
  if (!grids)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "no memory for %" PRId64 " snapshots", count);
  int rc = WEAR_OK;
  for (int64_t i = 0; !rc && i < count; i++) {
    uint64_t len = 0;
    if ((size_t)(end - p) < sizeof len) {
      rc = wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state ends inside snapshot %" PRId64,
                             i);
      break;
    }
    memcpy(&len, p, sizeof len);
    p += sizeof len;
    if (len > (uint64_t)(end - p) || !(grids[i] = malloc((size_t)len + 1))) {
      rc = len > (uint64_t)(end - p)
               ? wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state ends inside snapshot "
                                   "%" PRId64, i)
               : wear_effect_error(e, WEAR_ERR_MEMORY, "no memory for snapshot %" PRId64, i);
      break;
    }
    memcpy(grids[i], p, (size_t)len);
    grids[i][len] = '\0';
    p += len;
  }
  if (!rc && p != end)
    rc = wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state has %zu bytes after the last "
                           "snapshot", (size_t)(end - p));
  if (rc) {
    for (int64_t i = 0; i < count; i++)
      free(grids[i]);
    free(grids);
    return rc;
  }
  for (int64_t i = 0; i < s->count; i++)
    free(s->grids[i]);
  free(s->grids);
  s->grids = grids;
  s->count = s->cap = count;
  s->next_k = next_k;
  /* the index of a run that went on past this checkpoint lists snapshots this run will write
   * again: cut it back to the checkpoint's */
  return write_index(e, s);
}

static const WearPluginDescriptor descriptor = {
  .abi_version = WEAR_PLUGIN_ABI,
  .name = "snapshot",
  .version = "0.1.0",
  .license = "MIT",
  .summary = "particles and moved surfaces with their fields into HDF5 files and one XDMF "
             "time series for ParaView",
  .clock = WEAR_CLOCK_ONCE,
  .params = params,
  .nparams = sizeof params / sizeof params[0],
  .create = snap_create,
  .setup = snap_setup,
  .step = snap_step,
  .checkpoint = snap_checkpoint,
  .restore = snap_restore,
  .destroy = snap_destroy,
};

const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
