/* The plugin loader: search path, ABI check, misnamed and duplicate modules, not-built
 * plugins, the scan listing and the parameter tables. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "wear/wear.h"

static int logged = 0;
static void log_sink(void *user, int level, const char *msg) {
  (void)user;
  if (level >= WEAR_LOG_WARNING && strstr(msg, "skipping plugin"))
    logged++;
  (void)msg;
}

int main(void) {
  WearCtx *ctx;
  CHECK(wear_ctx_create(&ctx) == WEAR_OK);
  wear_ctx_set_log(ctx, log_sink, NULL, WEAR_LOG_DEBUG);
  WearPluginInfo info;

  /* a built plugin, found on WEAR_PLUGIN_PATH */
  CHECK_OK(ctx, wear_ctx_plugin_by_name(ctx, "probe", &info));
  CHECK(strcmp(info.name, "probe") == 0 && info.built == 1);
  CHECK(strstr(info.path, "wear-probe.so") != NULL);
  CHECK(strcmp(info.requires, "@fields") == 0);
  CHECK(info.clock == WEAR_CLOCK_ONCE);
  int loaded = wear_ctx_loaded_count(ctx);
  CHECK(loaded == 1);
  /* loading again reuses the resident module */
  CHECK_OK(ctx, wear_ctx_plugin_by_name(ctx, "probe", &info));
  CHECK(wear_ctx_loaded_count(ctx) == 1);

  /* the parameter table is readable and carries units and ranges */
  WearParamSpec spec;
  CHECK_OK(ctx, wear_ctx_plugin_param(ctx, "decay", 1, &spec));
  CHECK(strcmp(spec.name, "tau") == 0 && strcmp(spec.unit, "s") == 0 && spec.min_open == 1);
  CHECK_FAILS(ctx, wear_ctx_plugin_param(ctx, "decay", 99, &spec), WEAR_ERR_RANGE, "index 99");

  /* ABI mismatch: both numbers in the message */
  char want[64];
  snprintf(want, sizeof want, "plugin ABI %d", WEAR_PLUGIN_ABI + 1);
  CHECK_FAILS(ctx, wear_ctx_plugin_by_name(ctx, "badabi", &info), WEAR_ERR_VERSION, want);
  /* a module whose descriptor names another plugin */
  CHECK_FAILS(ctx, wear_ctx_plugin_by_name(ctx, "misnamed", &info), WEAR_ERR_PLUGIN,
              "calls itself 'probe'");
  /* unknown plugin: the search path and the closest name */
  CHECK_FAILS(ctx, wear_ctx_plugin_by_name(ctx, "prbe", &info), WEAR_ERR_KEY,
              "did you mean 'probe'");
  CHECK(strstr(wear_ctx_last_error(ctx), "no wear-prbe.so in") != NULL);

  /* scan lists built modules once each, broken ones skipped with a warning, unbuilt ones
   * with their reason */
  int n = 0;
  CHECK_OK(ctx, wear_ctx_scan_plugins(ctx, &n));
  int seen_probe = 0, seen_fill = 0, seen_decay = 0, seen_unbuilt = 0;
  for (int i = 0; i < n; i++) {
    CHECK_OK(ctx, wear_ctx_plugin_info(ctx, i, &info));
    seen_probe += !strcmp(info.name, "probe");
    seen_fill += !strcmp(info.name, "fill");
    seen_decay += !strcmp(info.name, "decay");
    if (!info.built) {
      seen_unbuilt++;
      CHECK(strncmp(info.why, "not built", 9) == 0);
    }
    CHECK(strcmp(info.name, "badabi") != 0);
  }
  CHECK(seen_probe == 1 && seen_fill == 1 && seen_decay == 1);
  /* a known plugin this build leaves out answers with the reason (a configuration building
   * every known plugin has none to ask for: run-tests' sanitizer build leaves some out) */
  for (int i = 0; i < n; i++) {
    CHECK_OK(ctx, wear_ctx_plugin_info(ctx, i, &info));
    if (!info.built) {
      char name[WEAR_NAME_MAX];
      snprintf(name, sizeof name, "%s", info.name);
      CHECK_FAILS(ctx, wear_ctx_plugin_by_name(ctx, name, &info), WEAR_ERR_NOT_BUILT,
                  "not built");
      break;
    }
  }
  CHECK(logged >= 2); /* badabi and misnamed were skipped with a warning */
  (void)seen_unbuilt;
  CHECK_FAILS(ctx, wear_ctx_plugin_info(ctx, n, &info), WEAR_ERR_RANGE, "index");

  /* a context with its own directory first: still finds the same module (no duplicate) */
  WearCtx *ctx2;
  CHECK(wear_ctx_create(&ctx2) == WEAR_OK);
  const char *dir = getenv("WEAR_TEST_PLUGINS");
  CHECK(dir != NULL);
  if (dir)
    CHECK_OK(ctx2, wear_ctx_add_plugin_dir(ctx2, dir));
  CHECK_OK(ctx2, wear_ctx_plugin_by_name(ctx2, "cyclea", &info));
  CHECK(strstr(info.path, dir ? dir : "") != NULL);
  wear_ctx_destroy(&ctx2);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
