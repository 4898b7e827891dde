/* Fields: named arrays with a unit and a location.  The scene owns them (scene.c); this file
 * holds the accessors and the location names. */
#include "internal.h"

static const char *const location_names[WEAR_LOC_COUNT] = {"node", "element", "face", "surface",
                                                           "particle"};

const char *wear_location_name(int loc) {
  return loc >= 0 && loc < WEAR_LOC_COUNT ? location_names[loc] : "invalid";
}

int wear_location_from_name(const char *name, int *loc) {
  for (int i = 0; name && i < WEAR_LOC_COUNT; i++)
    if (!strcmp(name, location_names[i])) {
      *loc = i;
      return WEAR_OK;
    }
  return WEAR_ERR_KEY;
}

const char *wear_field_name(const WearField *f) { return f ? f->name : ""; }
const char *wear_field_unit(const WearField *f) { return f ? f->unit : ""; }
int wear_field_location(const WearField *f) { return f ? f->location : -1; }
int wear_field_ncomp(const WearField *f) { return f ? f->ncomp : 0; }
int64_t wear_field_count(const WearField *f) { return f ? f->count : 0; }
double *wear_field_data(WearField *f) { return f ? f->data : NULL; }
uint64_t wear_field_generation(const WearField *f) { return f ? f->generation : 0; }
const char *wear_field_surface(const WearField *f) { return f ? f->surface : ""; }

int wear_field_resize(WearField *f, int64_t count) {
  double *data = wear_calloc((size_t)(count > 0 ? count : 0) * (size_t)f->ncomp, sizeof *data);
  if (!data)
    return WEAR_ERR_MEMORY;
  free(f->data);
  f->data = data;
  f->count = count;
  f->generation = wear_next_generation();
  return WEAR_OK;
}
