/* Status codes: every code has a name and a message; errors carry file:line:function; the
 * context survives a failing call and clears on request. */
#include <string.h>

#include "check.h"
#include "internal.h"
#include "wear/wear.h"

int main(void) {
  for (int s = 0; s < WEAR_STATUS_COUNT; s++) {
    CHECK(strncmp(wear_status_name(s), "WEAR_", 5) == 0);
    CHECK(strcmp(wear_status_name(s), "WEAR_ERR_UNKNOWN") != 0);
    CHECK(strcmp(wear_status_message(s), "unknown status") != 0);
  }
  CHECK(strcmp(wear_status_name(WEAR_STATUS_COUNT), "WEAR_ERR_UNKNOWN") == 0);
  CHECK(strcmp(wear_status_name(-1), "WEAR_ERR_UNKNOWN") == 0);
  CHECK(wear_version_number() ==
        10000 * WEAR_VERSION_MAJOR + 100 * WEAR_VERSION_MINOR + WEAR_VERSION_PATCH);
  char v[32];
  snprintf(v, sizeof v, "%d.%d.%d", WEAR_VERSION_MAJOR, WEAR_VERSION_MINOR, WEAR_VERSION_PATCH);
  CHECK(strcmp(wear_version_string(), v) == 0);

  WearCtx *ctx = NULL;
  CHECK(wear_ctx_create(&ctx) == WEAR_OK && ctx);
  CHECK(wear_ctx_last_status(ctx) == WEAR_OK);
  CHECK(strcmp(wear_ctx_last_error(ctx), "") == 0);
  /* the origin of the message is the function that detected the error */
  CHECK_FAILS(ctx, wear_ctx_find_data(ctx, "no/such/file.toml", v, sizeof v), WEAR_ERR_IO,
              "no/such/file.toml");
  CHECK(strstr(wear_ctx_last_error(ctx), "ctx.c:") != NULL);
  CHECK(strstr(wear_ctx_last_error(ctx), "wear_ctx_find_data") != NULL);
  CHECK(wear_ctx_last_status(ctx) == WEAR_ERR_IO);
  wear_ctx_clear_error(ctx);
  CHECK(wear_ctx_last_status(ctx) == WEAR_OK);

  /* edit distance, used for every "did you mean" hint */
  CHECK(wear_edit_distance("tau", "tau") == 0);
  CHECK(wear_edit_distance("taux", "tau") == 1);
  CHECK(wear_edit_distance("kitten", "sitting") == 3);
  CHECK(wear_edit_distance("", "abc") == 3);

  /* destroy is NULL-safe and clears the pointer */
  wear_ctx_destroy(&ctx);
  CHECK(ctx == NULL);
  wear_ctx_destroy(&ctx);
  wear_ctx_destroy(NULL);
  CHECK_DONE();
}
