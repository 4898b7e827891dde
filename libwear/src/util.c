/* Small helpers shared by the core: checked allocation, strings, edit distance. */
#include <stdint.h>

#include "internal.h"

void *wear_calloc(size_t n, size_t size) {
  if (n == 0 || size == 0)
    n = size = 1; /* a valid, freeable pointer for empty arrays */
  return calloc(n, size);
}

void *wear_realloc_array(void *p, size_t n, size_t size) {
  if (n == 0 || size == 0)
    n = size = 1;
  if (n > SIZE_MAX / size)
    return NULL;
  return realloc(p, n * size);
}

char *wear_strdup(const char *s) {
  if (!s)
    s = "";
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d)
    memcpy(d, s, n);
  return d;
}

void wear_strlcpy(char *dst, const char *src, size_t n) {
  if (!n)
    return;
  if (!src)
    src = "";
  size_t len = strlen(src);
  if (len >= n)
    len = n - 1;
  memcpy(dst, src, len);
  dst[len] = '\0';
}

int wear_edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > 255 || lb > 255)
    return (int)(la > lb ? la : lb);
  int row[256];
  for (size_t j = 0; j <= lb; j++)
    row[j] = (int)j;
  for (size_t i = 1; i <= la; i++) {
    int diag = row[0];
    row[0] = (int)i;
    for (size_t j = 1; j <= lb; j++) {
      int up = row[j];
      int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      int best = diag + cost;
      if (row[j] + 1 < best)
        best = row[j] + 1;
      if (row[j - 1] + 1 < best)
        best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}
