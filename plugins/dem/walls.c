/* Plane walls: parameter 'walls' = "px, py, pz, nx, ny, nz; ..." (m, 1): a point on each plane
 * and its normal pointing into the domain (normalised here).  A particle touches a wall when
 * its centre is closer than its radius on either side; walls do not move and take the
 * material 'wall_material'. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

#define DEM_MAX_WALLS 64

int dem_walls_parse(WearEffect *e, const char *spec, DemPlane **out, int *n) {
  *out = NULL;
  *n = 0;
  if (!spec || !*spec)
    return WEAR_OK;
  DemPlane *w = calloc(DEM_MAX_WALLS, sizeof *w);
  if (!w)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for walls");
  const char *s = spec;
  int count = 0;
  while (*s) {
    while (*s == ' ' || *s == ';' || *s == '\t' || *s == '\n')
      s++;
    if (!*s)
      break;
    if (count == DEM_MAX_WALLS) {
      free(w);
      return wear_effect_error(e, WEAR_ERR_RANGE, "walls: at most %d planes", DEM_MAX_WALLS);
    }
    double v[6];
    for (int k = 0; k < 6; k++) {
      while (*s == ' ' || *s == ',' || *s == '\t')
        s++;
      char *end;
      v[k] = strtod(s, &end);
      if (end == s || !isfinite(v[k])) {
        free(w);
        return wear_effect_error(e, WEAR_ERR_FORMAT,
                                 "walls = '%s': plane %d needs 6 finite numbers 'px, py, pz, "
                                 "nx, ny, nz' (m, 1), separated by ';'",
                                 spec, count + 1);
      }
      s = end;
    }
    while (*s == ' ' || *s == ',' || *s == '\t')
      s++;
    if (*s && *s != ';') {
      free(w);
      return wear_effect_error(e, WEAR_ERR_FORMAT,
                               "walls = '%s': plane %d: unexpected '%c' after 6 numbers", spec,
                               count + 1, *s);
    }
    double len = sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
    if (!(len > 0)) {
      free(w);
      return wear_effect_error(e, WEAR_ERR_RANGE, "walls: plane %d has a zero normal",
                               count + 1);
    }
    for (int k = 0; k < 3; k++) {
      w[count].p[k] = v[k];
      w[count].n[k] = v[3 + k] / len;
    }
    count++;
  }
  *out = w;
  *n = count;
  return WEAR_OK;
}
