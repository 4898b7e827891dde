/* libFuzzer target for the TOML subset reader (libwear/src/toml_lite.c): any input must give
 * WEAR_OK or WEAR_ERR_FORMAT, never a crash, a leak or undefined behaviour.
 *   clang -fsanitize=fuzzer,address,undefined -Ilibwear/include -Ilibwear/src -I<build>/libwear \
 *     fuzz/fuzz_toml.c libwear/src/{toml_lite,error,util,ctx}.c -ldl -o fuzz_toml
 *   ./fuzz_toml -max_total_time=180 corpus/ */
#include <stdint.h>

#include "internal.h"

static int ignore(void *user, const char *key, int n, const double *values, const char *text) {
  (void)user;
  /* touch what the callback receives, so the sanitizers check it is valid */
  volatile size_t sink = strlen(key);
  if (n < 0)
    sink += strlen(text);
  for (int i = 0; i < n; i++)
    sink += values[i] != values[i]; /* never NaN: the reader rejects nan */
  (void)sink;
  return WEAR_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static WearCtx *ctx;
  if (!ctx && wear_ctx_create(&ctx) != WEAR_OK)
    return 0;
  char *text = malloc(size + 1); /* the reader takes a NUL-terminated string */
  if (!text)
    return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  int rc = wear_toml_parse(ctx, text, "fuzz.toml", ignore, NULL);
  if (rc != WEAR_OK && rc != WEAR_ERR_FORMAT)
    __builtin_trap(); /* only these two are possible without a failing callback */
  free(text);
  return 0;
}
