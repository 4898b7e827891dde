/* The context: error state, log sink, plugin and data search directories.  No global state:
 * every object holds a counted reference to its context. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <unistd.h>

#include "internal.h"
#include "wear_config.h"

int wear_ctx_create(WearCtx **out) {
  if (!out)
    return WEAR_ERR_ARGUMENT;
  *out = NULL;
  WearCtx *ctx = wear_calloc(1, sizeof *ctx);
  if (!ctx)
    return WEAR_ERR_MEMORY;
  ctx->refcount = 1;
  ctx->log_level = WEAR_LOG_INFO;
  *out = ctx;
  return WEAR_OK;
}

void wear_ctx_ref(WearCtx *ctx) {
  if (ctx)
    ctx->refcount++;
}

static void free_list(char **list, int n) {
  for (int i = 0; i < n; i++)
    free(list[i]);
  free(list);
}

void wear_ctx_unref(WearCtx *ctx) {
  if (!ctx || --ctx->refcount > 0)
    return;
  /* Modules stay mapped (RTLD_NODELETE); only our bookkeeping goes. */
  for (int i = 0; i < ctx->nmodules; i++)
    free(ctx->modules[i]);
  free(ctx->modules);
  free(ctx->scan);
  free(ctx->unbuilt_buf);
  free_list(ctx->plugin_dirs, ctx->nplugin_dirs);
  free_list(ctx->data_dirs, ctx->ndata_dirs);
  free(ctx);
}

void wear_ctx_destroy(WearCtx **ctx) {
  if (!ctx || !*ctx)
    return;
  wear_ctx_unref(*ctx);
  *ctx = NULL;
}

int wear_ctx_set_log(WearCtx *ctx, WearLogFn fn, void *user, int min_level) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  ctx->log_fn = fn;
  ctx->log_user = user;
  ctx->log_level = min_level;
  return WEAR_OK;
}

static int add_dir(WearCtx *ctx, char ***list, int *n, const char *dir, const char *what) {
  WEAR_CHECK(ctx, dir && *dir, WEAR_ERR_ARGUMENT, "%s directory: empty path", what);
  for (int i = 0; i < *n; i++)
    if (!strcmp((*list)[i], dir))
      return WEAR_OK;
  char **grown = wear_realloc_array(*list, (size_t)*n + 1, sizeof *grown);
  WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "out of memory adding %s directory", what);
  *list = grown;
  grown[*n] = wear_strdup(dir);
  WEAR_CHECK(ctx, grown[*n], WEAR_ERR_MEMORY, "out of memory adding %s directory", what);
  (*n)++;
  return WEAR_OK;
}

int wear_ctx_add_plugin_dir(WearCtx *ctx, const char *dir) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  return add_dir(ctx, &ctx->plugin_dirs, &ctx->nplugin_dirs, dir, "plugin");
}

int wear_ctx_add_data_dir(WearCtx *ctx, const char *dir) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  return add_dir(ctx, &ctx->data_dirs, &ctx->ndata_dirs, dir, "data");
}

/* The install directory: absolute, or relative to the directory that holds libwear.so (a
 * wheel keeps library, plugins and data together inside the Python package). */
int wear_install_dir(const char *which, char *out, size_t outlen) {
#if WEAR_DIRS_RELATIVE
  Dl_info info;
  if (!dladdr((void *)&wear_install_dir, &info) || !info.dli_fname)
    return 0;
  char lib[PATH_MAX];
  wear_strlcpy(lib, info.dli_fname, sizeof lib);
  char *slash = strrchr(lib, '/');
  if (!slash)
    return 0;
  *slash = '\0';
  snprintf(out, outlen, "%s/%s", lib, which);
#else
  wear_strlcpy(out, which, outlen);
#endif
  return 1;
}

int wear_ctx_find_data(WearCtx *ctx, const char *relpath, char *out, size_t outlen) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, relpath && *relpath && out && outlen, WEAR_ERR_ARGUMENT,
             "find_data: empty path or no output buffer");
  char tried[1024] = "";
  char candidate[PATH_MAX];
  /* Order: directories added in code, then WEAR_DATA_PATH, then the install directory. */
  for (int i = 0; i < ctx->ndata_dirs; i++) {
    snprintf(candidate, sizeof candidate, "%s/%s", ctx->data_dirs[i], relpath);
    if (access(candidate, R_OK) == 0) {
      wear_strlcpy(out, candidate, outlen);
      return WEAR_OK;
    }
    size_t used = strlen(tried);
    snprintf(tried + used, sizeof tried - used, "%s%s", used ? ", " : "", ctx->data_dirs[i]);
  }
  const char *env = getenv("WEAR_DATA_PATH");
  if (env && *env) {
    char *copy = wear_strdup(env);
    WEAR_CHECK(ctx, copy, WEAR_ERR_MEMORY, "out of memory");
    for (char *save = NULL, *d = strtok_r(copy, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
      snprintf(candidate, sizeof candidate, "%s/%s", d, relpath);
      if (access(candidate, R_OK) == 0) {
        wear_strlcpy(out, candidate, outlen);
        free(copy);
        return WEAR_OK;
      }
      size_t used = strlen(tried);
      snprintf(tried + used, sizeof tried - used, "%s%s", used ? ", " : "", d);
    }
    free(copy);
  }
  char inst[PATH_MAX];
  if (wear_install_dir(WEAR_DATA_DIR, inst, sizeof inst)) {
    snprintf(candidate, sizeof candidate, "%s/%s", inst, relpath);
    if (access(candidate, R_OK) == 0) {
      wear_strlcpy(out, candidate, outlen);
      return WEAR_OK;
    }
    size_t used = strlen(tried);
    snprintf(tried + used, sizeof tried - used, "%s%s", used ? ", " : "", inst);
  }
  return WEAR_ERROR(ctx, WEAR_ERR_IO, "data file '%s' not found (looked in: %s)", relpath,
                    tried[0] ? tried : "no data directory");
}
