/* Status codes: names and messages, and the context's last-error record. */
#include "internal.h"
#include "wear_config.h"

/* Indexed by WearStatus; tests/c/test_error.c checks that no code is missing. */
static const char *const status_names[WEAR_STATUS_COUNT] = {
  [WEAR_OK] = "WEAR_OK",
  [WEAR_ERR_ARGUMENT] = "WEAR_ERR_ARGUMENT",
  [WEAR_ERR_RANGE] = "WEAR_ERR_RANGE",
  [WEAR_ERR_KEY] = "WEAR_ERR_KEY",
  [WEAR_ERR_MEMORY] = "WEAR_ERR_MEMORY",
  [WEAR_ERR_IO] = "WEAR_ERR_IO",
  [WEAR_ERR_FORMAT] = "WEAR_ERR_FORMAT",
  [WEAR_ERR_PLUGIN] = "WEAR_ERR_PLUGIN",
  [WEAR_ERR_NOT_BUILT] = "WEAR_ERR_NOT_BUILT",
  [WEAR_ERR_STATE] = "WEAR_ERR_STATE",
  [WEAR_ERR_MESH] = "WEAR_ERR_MESH",
  [WEAR_ERR_SOLVER] = "WEAR_ERR_SOLVER",
  [WEAR_ERR_DEPENDENCY] = "WEAR_ERR_DEPENDENCY",
  [WEAR_ERR_CANCELLED] = "WEAR_ERR_CANCELLED",
  [WEAR_ERR_STALE] = "WEAR_ERR_STALE",
  [WEAR_ERR_VERSION] = "WEAR_ERR_VERSION",
};

static const char *const status_messages[WEAR_STATUS_COUNT] = {
  [WEAR_OK] = "success",
  [WEAR_ERR_ARGUMENT] = "invalid argument",
  [WEAR_ERR_RANGE] = "value out of range",
  [WEAR_ERR_KEY] = "unknown name",
  [WEAR_ERR_MEMORY] = "out of memory",
  [WEAR_ERR_IO] = "input/output error",
  [WEAR_ERR_FORMAT] = "malformed input",
  [WEAR_ERR_PLUGIN] = "plugin error",
  [WEAR_ERR_NOT_BUILT] = "plugin not built",
  [WEAR_ERR_STATE] = "call in the wrong state",
  [WEAR_ERR_MESH] = "invalid mesh",
  [WEAR_ERR_SOLVER] = "solver failure",
  [WEAR_ERR_DEPENDENCY] = "effect dependency error",
  [WEAR_ERR_CANCELLED] = "cancelled by the observer",
  [WEAR_ERR_STALE] = "stale handle",
  [WEAR_ERR_VERSION] = "version mismatch",
};

const char *wear_status_name(int status) {
  if (status < 0 || status >= WEAR_STATUS_COUNT || !status_names[status])
    return "WEAR_ERR_UNKNOWN";
  return status_names[status];
}

const char *wear_status_message(int status) {
  if (status < 0 || status >= WEAR_STATUS_COUNT || !status_messages[status])
    return "unknown status";
  return status_messages[status];
}

const char *wear_version_string(void) { return WEAR_VERSION; }

int wear_version_number(void) {
  return 10000 * WEAR_VERSION_MAJOR + 100 * WEAR_VERSION_MINOR + WEAR_VERSION_PATCH;
}

int wear_error_set(WearCtx *ctx, int status, const char *file, int line, const char *func,
                   const char *fmt, ...) {
  if (!ctx)
    return status;
  char text[1536];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  const char *base = strrchr(file, '/');
  base = base ? base + 1 : file;
  ctx->status = status;
  snprintf(ctx->message, sizeof ctx->message, "%s (%s:%d:%s)", text, base, line, func);
  wear_log(ctx, WEAR_LOG_DEBUG, "error %s: %s", wear_status_name(status), ctx->message);
  return status;
}

void wear_ctx_ok(WearCtx *ctx) {
  if (ctx) {
    ctx->status = WEAR_OK;
    ctx->message[0] = '\0';
  }
}

int wear_ctx_last_status(const WearCtx *ctx) { return ctx ? ctx->status : WEAR_ERR_ARGUMENT; }

const char *wear_ctx_last_error(const WearCtx *ctx) {
  return ctx ? ctx->message : "no context";
}

void wear_ctx_clear_error(WearCtx *ctx) { wear_ctx_ok(ctx); }

void wear_logv(WearCtx *ctx, int level, const char *fmt, va_list ap) {
  if (!ctx || !ctx->log_fn || level < ctx->log_level)
    return;
  char text[2048];
  vsnprintf(text, sizeof text, fmt, ap);
  ctx->log_fn(ctx->log_user, level, text);
}

void wear_log(WearCtx *ctx, int level, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  wear_logv(ctx, level, fmt, ap);
  va_end(ap);
}
