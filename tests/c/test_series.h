/* Reading the scene's time series in the C tests: a column by name ("name[unit]" in the
 * series' column list) at a row. */
#ifndef WEAR_TEST_SERIES_H
#define WEAR_TEST_SERIES_H
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "wear/wear.h"

/* Rows of series `name`; 0 when there is none. */
static inline int64_t test_series_rows(WearScene *s, const char *name) {
  int64_t nrows = 0;
  int ncols;
  const double *d;
  const char *cols;
  if (wear_scene_series(s, name, &nrows, &ncols, &d, &cols) != WEAR_OK)
    return 0;
  return nrows;
}

/* Column col of series `name` at row (row < 0: the last); NaN when either is missing. */
static inline double test_series_at(WearScene *s, const char *name, const char *col, int64_t row) {
  int64_t nrows;
  int ncols;
  const double *d;
  const char *cols;
  if (wear_scene_series(s, name, &nrows, &ncols, &d, &cols) != WEAR_OK || row >= nrows)
    return NAN;
  if (row < 0)
    row = nrows - 1;
  const size_t n = strlen(col);
  int k = 0;
  for (const char *p = cols; p && *p; k++) {
    if (!strncmp(p, col, n) && p[n] == '[')
      return d[row * ncols + k];
    p = strchr(p, ',');
    if (!p)
      break;
    p++;
  }
  return NAN;
}
#endif
