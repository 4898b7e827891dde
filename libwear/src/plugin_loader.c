/* The plugin loader: finds wear-<name>.so on the search path, checks its descriptor, keeps it
 * resident.  Search order: directories added to the context, WEAR_PLUGIN_PATH, the install
 * directory.  The first match wins, like PATH; a later file of the same name is "shadowed". */
#define _GNU_SOURCE
#include <dirent.h>
#include <dlfcn.h>
#include <limits.h>
#include <math.h>
#include <unistd.h>

#include "internal.h"
#include "wear_config.h"

typedef struct SearchPath {
  char *dirs[64];
  int n;
  char *buf;
} SearchPath;

static void search_path_free(SearchPath *sp) {
  for (int i = 0; i < sp->n; i++)
    free(sp->dirs[i]);
  free(sp->buf);
  sp->n = 0;
}

static void search_path_add(SearchPath *sp, const char *dir) {
  if (!dir || !*dir || sp->n >= 64)
    return;
  for (int i = 0; i < sp->n; i++)
    if (!strcmp(sp->dirs[i], dir))
      return;
  char *d = wear_strdup(dir);
  if (d)
    sp->dirs[sp->n++] = d;
}

static void search_path_build(WearCtx *ctx, SearchPath *sp) {
  memset(sp, 0, sizeof *sp);
  for (int i = 0; i < ctx->nplugin_dirs; i++)
    search_path_add(sp, ctx->plugin_dirs[i]);
  const char *env = getenv("WEAR_PLUGIN_PATH");
  if (env && *env) {
    char *copy = wear_strdup(env);
    if (copy) {
      for (char *save = NULL, *d = strtok_r(copy, ":", &save); d; d = strtok_r(NULL, ":", &save))
        search_path_add(sp, d);
      free(copy);
    }
  }
  char inst[PATH_MAX];
  if (wear_install_dir(WEAR_PLUGIN_DIR, inst, sizeof inst))
    search_path_add(sp, inst);
}

static void search_path_text(const SearchPath *sp, char *out, size_t n) {
  out[0] = '\0';
  for (int i = 0; i < sp->n; i++) {
    size_t used = strlen(out);
    snprintf(out + used, n - used, "%s%s", i ? ":" : "", sp->dirs[i]);
  }
}

static void split_unbuilt(WearCtx *ctx) {
  if (ctx->unbuilt_buf || !WEAR_KNOWN_UNBUILT[0])
    return;
  ctx->unbuilt_buf = wear_strdup(WEAR_KNOWN_UNBUILT);
  if (!ctx->unbuilt_buf)
    return;
  for (char *save = NULL, *item = strtok_r(ctx->unbuilt_buf, ";", &save);
       item && ctx->nunbuilt < 32; item = strtok_r(NULL, ";", &save)) {
    char *eq = strchr(item, '=');
    if (!eq)
      continue;
    *eq = '\0';
    ctx->unbuilt_name[ctx->nunbuilt] = item;
    ctx->unbuilt_why[ctx->nunbuilt] = eq + 1;
    ctx->nunbuilt++;
  }
}

int wear_plugin_known_unbuilt(WearCtx *ctx, const char *name, const char **why) {
  split_unbuilt(ctx);
  for (int i = 0; i < ctx->nunbuilt; i++)
    if (!strcmp(ctx->unbuilt_name[i], name)) {
      if (why)
        *why = ctx->unbuilt_why[i];
      return 1;
    }
  return 0;
}

static int valid_name(const char *s) {
  if (!s || !*s || strlen(s) >= WEAR_NAME_MAX)
    return 0;
  for (; *s; s++)
    if (!((*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_'))
      return 0;
  return 1;
}

static void join_list(const char *const *list, char *out, size_t n) {
  out[0] = '\0';
  for (int i = 0; list && list[i]; i++) {
    size_t used = strlen(out);
    snprintf(out + used, n - used, "%s%s", i ? "," : "", list[i]);
  }
}

/* A descriptor is checked once, when its module is opened, so that every later use can trust
 * its table: names unique, defaults inside their ranges, types known. */
static int check_descriptor(WearCtx *ctx, const WearPluginDescriptor *d, const char *path) {
  WEAR_CHECK(ctx, d->clock >= WEAR_CLOCK_TIME && d->clock <= WEAR_CLOCK_ONCE, WEAR_ERR_PLUGIN,
             "plugin %s (%s): clock %d is not a WearClock", d->name, path, d->clock);
  WEAR_CHECK(ctx, d->nparams >= 0 && (d->nparams == 0 || d->params), WEAR_ERR_PLUGIN,
             "plugin %s (%s): parameter table missing", d->name, path);
  for (int i = 0; i < d->nparams; i++) {
    const WearParamSpec *p = &d->params[i];
    WEAR_CHECK(ctx, p->name && *p->name && strlen(p->name) < WEAR_NAME_MAX, WEAR_ERR_PLUGIN,
               "plugin %s: parameter %d has no valid name", d->name, i);
    WEAR_CHECK(ctx, p->type >= WEAR_PARAM_REAL && p->type <= WEAR_PARAM_STRING, WEAR_ERR_PLUGIN,
               "plugin %s: parameter '%s' has unknown type %d", d->name, p->name, p->type);
    for (int j = 0; j < i; j++)
      WEAR_CHECK(ctx, strcmp(d->params[j].name, p->name), WEAR_ERR_PLUGIN,
                 "plugin %s: parameter '%s' listed twice", d->name, p->name);
    if (p->type == WEAR_PARAM_REAL || p->type == WEAR_PARAM_INT) {
      int ok = p->def >= p->min && p->def <= p->max && !(p->min_open && p->def == p->min) &&
               !(p->max_open && p->def == p->max);
      WEAR_CHECK(ctx, ok, WEAR_ERR_PLUGIN,
                 "plugin %s: default of '%s' (%g) outside its own range [%g, %g]", d->name,
                 p->name, p->def, p->min, p->max);
    }
  }
  return WEAR_OK;
}

/* Open one module file and register it; *index is its slot in ctx->modules. */
static int open_module(WearCtx *ctx, const char *path, const char *expect, int *index) {
  void *handle = dlopen(path, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  WEAR_CHECK(ctx, handle, WEAR_ERR_PLUGIN, "cannot open plugin %s: %s", path, dlerror());
  WearPluginEntryFn entry;
  *(void **)&entry = dlsym(handle, "wear_plugin_descriptor");
  /* Handles are never closed: modules stay resident (RTLD_NODELETE), as their descriptors and
   * code may be referenced by any scene of this process. */
  WEAR_CHECK(ctx, entry, WEAR_ERR_PLUGIN, "plugin %s exports no wear_plugin_descriptor()", path);
  const WearPluginDescriptor *d = entry();
  WEAR_CHECK(ctx, d, WEAR_ERR_PLUGIN, "plugin %s: wear_plugin_descriptor() returned NULL", path);
  WEAR_CHECK(ctx, d->abi_version == WEAR_PLUGIN_ABI, WEAR_ERR_VERSION,
             "plugin %s was built for plugin ABI %d, this libwear %s has ABI %d: rebuild it",
             path, d->abi_version, WEAR_VERSION, WEAR_PLUGIN_ABI);
  WEAR_CHECK(ctx, valid_name(d->name), WEAR_ERR_PLUGIN,
             "plugin %s: name '%s' must be lower case letters, digits or _", path,
             d->name ? d->name : "(null)");
  WEAR_CHECK(ctx, !expect || !strcmp(expect, d->name), WEAR_ERR_PLUGIN,
             "plugin file %s calls itself '%s', expected '%s' (file wear-%s.so)", path, d->name,
             expect, d->name);
  for (int i = 0; i < ctx->nmodules; i++)
    WEAR_CHECK(ctx, strcmp(ctx->modules[i]->name, d->name), WEAR_ERR_PLUGIN,
               "duplicate plugin '%s': %s is already loaded from %s", d->name, path,
               ctx->modules[i]->path);
  WEAR_CALL(check_descriptor(ctx, d, path));
  WearPluginModule **grown =
      wear_realloc_array(ctx->modules, (size_t)ctx->nmodules + 1, sizeof *grown);
  WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "out of memory registering plugin %s", d->name);
  ctx->modules = grown;
  /* each module record has its own allocation: effects keep pointers to it */
  WearPluginModule *m = wear_calloc(1, sizeof *m);
  WEAR_CHECK(ctx, m, WEAR_ERR_MEMORY, "out of memory registering plugin %s", d->name);
  ctx->modules[ctx->nmodules] = m;
  wear_strlcpy(m->name, d->name, sizeof m->name);
  wear_strlcpy(m->path, path, sizeof m->path);
  m->desc = d;
  join_list(d->requires, m->requires, sizeof m->requires);
  join_list(d->provides, m->provides, sizeof m->provides);
  *index = ctx->nmodules++;
  wear_log(ctx, WEAR_LOG_DEBUG, "loaded plugin %s %s from %s", d->name,
           d->version ? d->version : "?", path);
  return WEAR_OK;
}

static int find_loaded(const WearCtx *ctx, const char *name) {
  for (int i = 0; i < ctx->nmodules; i++)
    if (!strcmp(ctx->modules[i]->name, name))
      return i;
  return -1;
}

/* Names of wear-*.so files on the path plus known unbuilt ones: the closest to name. */
static void closest_plugin(WearCtx *ctx, const SearchPath *sp, const char *name, char *out,
                           size_t n) {
  int best = 1 << 30;
  out[0] = '\0';
  for (int i = 0; i < sp->n; i++) {
    DIR *dir = opendir(sp->dirs[i]);
    if (!dir)
      continue;
    for (struct dirent *e; (e = readdir(dir));) {
      size_t len = strlen(e->d_name);
      if (len < 9 || strncmp(e->d_name, "wear-", 5) || strcmp(e->d_name + len - 3, ".so"))
        continue;
      char cand[WEAR_NAME_MAX];
      size_t cl = len - 8 < sizeof cand - 1 ? len - 8 : sizeof cand - 1;
      memcpy(cand, e->d_name + 5, cl);
      cand[cl] = '\0';
      int dist = wear_edit_distance(name, cand);
      if (dist < best) {
        best = dist;
        wear_strlcpy(out, cand, n);
      }
    }
    closedir(dir);
  }
  split_unbuilt(ctx);
  for (int i = 0; i < ctx->nunbuilt; i++) {
    int dist = wear_edit_distance(name, ctx->unbuilt_name[i]);
    if (dist < best) {
      best = dist;
      wear_strlcpy(out, ctx->unbuilt_name[i], n);
    }
  }
  if (best > 3)
    out[0] = '\0';
}

int wear_plugin_load(WearCtx *ctx, const char *name, const WearPluginModule **out) {
  *out = NULL;
  WEAR_CHECK(ctx, valid_name(name), WEAR_ERR_ARGUMENT,
             "plugin name '%s': lower case letters, digits and _ only", name ? name : "(null)");
  int idx = find_loaded(ctx, name);
  if (idx >= 0) {
    *out = ctx->modules[idx];
    return WEAR_OK;
  }
  SearchPath sp;
  search_path_build(ctx, &sp);
  int rc = WEAR_ERR_KEY;
  for (int i = 0; i < sp.n; i++) {
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/wear-%s.so", sp.dirs[i], name);
    if (access(path, R_OK) != 0)
      continue;
    rc = open_module(ctx, path, name, &idx);
    if (rc == WEAR_OK)
      *out = ctx->modules[idx];
    search_path_free(&sp);
    return rc;
  }
  const char *why = NULL;
  if (wear_plugin_known_unbuilt(ctx, name, &why)) {
    search_path_free(&sp);
    return WEAR_ERROR(ctx, WEAR_ERR_NOT_BUILT, "plugin '%s' %s", name, why);
  }
  char dirs[2048], hint[WEAR_NAME_MAX];
  search_path_text(&sp, dirs, sizeof dirs);
  closest_plugin(ctx, &sp, name, hint, sizeof hint);
  search_path_free(&sp);
  if (hint[0])
    return WEAR_ERROR(ctx, WEAR_ERR_KEY,
                      "unknown plugin '%s' (no wear-%s.so in %s); did you mean '%s'?", name, name,
                      dirs[0] ? dirs : "an empty search path", hint);
  return WEAR_ERROR(ctx, WEAR_ERR_KEY, "unknown plugin '%s' (no wear-%s.so in %s)", name, name,
                    dirs[0] ? dirs : "an empty search path");
}

int wear_ctx_loaded_count(const WearCtx *ctx) { return ctx ? ctx->nmodules : 0; }

static int scan_add(WearCtx *ctx, int value) {
  int *grown = wear_realloc_array(ctx->scan, (size_t)ctx->nscan + 1, sizeof *grown);
  WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "out of memory scanning plugins");
  ctx->scan = grown;
  ctx->scan[ctx->nscan++] = value;
  return WEAR_OK;
}

int wear_ctx_scan_plugins(WearCtx *ctx, int *count) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  ctx->nscan = 0;
  SearchPath sp;
  search_path_build(ctx, &sp);
  int rc = WEAR_OK;
  for (int i = 0; i < sp.n && rc == WEAR_OK; i++) {
    DIR *dir = opendir(sp.dirs[i]);
    if (!dir)
      continue;
    for (struct dirent *e; (e = readdir(dir));) {
      size_t len = strlen(e->d_name);
      if (len < 9 || len - 8 >= WEAR_NAME_MAX || strncmp(e->d_name, "wear-", 5) ||
          strcmp(e->d_name + len - 3, ".so"))
        continue;
      char name[WEAR_NAME_MAX];
      memcpy(name, e->d_name + 5, len - 8);
      name[len - 8] = '\0';
      int idx = find_loaded(ctx, name);
      if (idx < 0) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", sp.dirs[i], e->d_name);
        char keep[sizeof ctx->message];
        memcpy(keep, ctx->message, sizeof keep);
        int st = ctx->status;
        if (open_module(ctx, path, name, &idx) != WEAR_OK) {
          /* A broken module must not hide the good ones: warn and go on. */
          wear_log(ctx, WEAR_LOG_WARNING, "skipping plugin %s: %s", path, ctx->message);
          memcpy(ctx->message, keep, sizeof keep);
          ctx->status = st;
          continue;
        }
      }
      int seen = 0;
      for (int k = 0; k < ctx->nscan; k++)
        seen |= ctx->scan[k] == idx;
      if (!seen)
        rc = scan_add(ctx, idx);
    }
    closedir(dir);
  }
  search_path_free(&sp);
  split_unbuilt(ctx);
  for (int i = 0; i < ctx->nunbuilt && rc == WEAR_OK; i++)
    if (find_loaded(ctx, ctx->unbuilt_name[i]) < 0)
      rc = scan_add(ctx, -(i + 1));
  if (count)
    *count = ctx->nscan;
  return rc;
}

static void fill_info(const WearPluginModule *m, WearPluginInfo *info) {
  const WearPluginDescriptor *d = m->desc;
  info->name = m->name;
  info->version = d->version ? d->version : "";
  info->license = d->license ? d->license : "";
  info->summary = d->summary ? d->summary : "";
  info->path = m->path;
  info->built = 1;
  info->why = "";
  info->requires = m->requires;
  info->provides = m->provides;
  info->clock = d->clock;
  info->nparams = d->nparams;
}

int wear_ctx_plugin_info(WearCtx *ctx, int index, WearPluginInfo *info) {
  if (!ctx || !info)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, index >= 0 && index < ctx->nscan, WEAR_ERR_RANGE,
             "plugin index %d: must be in [0, %d) (call wear_ctx_scan_plugins first)", index,
             ctx->nscan);
  memset(info, 0, sizeof *info);
  int v = ctx->scan[index];
  if (v >= 0) {
    fill_info(ctx->modules[v], info);
  } else {
    int u = -v - 1;
    info->name = ctx->unbuilt_name[u];
    info->version = info->license = info->summary = info->path = "";
    info->requires = info->provides = "";
    info->why = ctx->unbuilt_why[u];
  }
  return WEAR_OK;
}

int wear_ctx_plugin_by_name(WearCtx *ctx, const char *name, WearPluginInfo *info) {
  if (!ctx || !info)
    return WEAR_ERR_ARGUMENT;
  const WearPluginModule *m;
  WEAR_CALL(wear_plugin_load(ctx, name, &m));
  memset(info, 0, sizeof *info);
  fill_info(m, info);
  return WEAR_OK;
}

int wear_ctx_plugin_param(WearCtx *ctx, const char *plugin, int index, WearParamSpec *spec) {
  if (!ctx || !spec)
    return WEAR_ERR_ARGUMENT;
  const WearPluginModule *m;
  WEAR_CALL(wear_plugin_load(ctx, plugin, &m));
  WEAR_CHECK(ctx, index >= 0 && index < m->desc->nparams, WEAR_ERR_RANGE,
             "plugin %s: parameter index %d must be in [0, %d)", plugin, index, m->desc->nparams);
  *spec = m->desc->params[index];
  return WEAR_OK;
}
