/* probe: records min, max and mean of chosen fields into a time series after every outer
 * step, with the step number and the scene's time and distance (the largest clock of the time
 * and distance effects). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wear/plugin.h"

static const WearParamSpec params[] = {
  {"fields", WEAR_PARAM_STRING, "", 0, NULL, 0, 0, 0, 0, NULL,
   "comma-separated names of the fields to record"},
  {"series", WEAR_PARAM_STRING, "", 0, "probe", 0, 0, 0, 0, NULL, "name of the time series"},
};

static const char *const requires[] = {"@fields", NULL};

#define PROBE_MAX_FIELDS 16

static int probe_step(WearEffect *e, void *state, WearScene *scene, double *advance) {
  (void)state;
  (void)advance;
  char names[1024];
  strncpy(names, wear_effect_string(e, "fields"), sizeof names - 1);
  names[sizeof names - 1] = '\0';
  double row[3 + 3 * PROBE_MAX_FIELDS];
  char columns[2048] = "step,time[s],distance[m]";
  double time, distance;
  wear_scene_clock(scene, WEAR_CLOCK_TIME, &time);
  wear_scene_clock(scene, WEAR_CLOCK_DISTANCE, &distance);
  row[0] = (double)(wear_scene_step_count(scene) + 1); /* the step being completed */
  row[1] = time;
  row[2] = distance;
  int ncols = 3;
  char *save = NULL;
  for (char *name = strtok_r(names, ", ", &save); name; name = strtok_r(NULL, ", ", &save)) {
    if (ncols >= 3 + 3 * PROBE_MAX_FIELDS)
      return wear_effect_error(e, WEAR_ERR_RANGE, "fields: at most %d fields per probe",
                               PROBE_MAX_FIELDS);
    WearField *f;
    int rc = wear_scene_field(scene, name, &f);
    if (rc)
      return rc;
    const double *d = wear_field_data(f);
    int64_t n = wear_field_count(f) * wear_field_ncomp(f);
    double lo = INFINITY, hi = -INFINITY, sum = 0;
    for (int64_t i = 0; i < n; i++) {
      lo = fmin(lo, d[i]);
      hi = fmax(hi, d[i]);
      sum += d[i];
    }
    row[ncols++] = n ? lo : NAN;
    row[ncols++] = n ? hi : NAN;
    row[ncols++] = n ? sum / (double)n : NAN;
    size_t used = strlen(columns);
    snprintf(columns + used, sizeof columns - used, ",%s.min[%s],%s.max[%s],%s.mean[%s]", name,
             wear_field_unit(f), name, wear_field_unit(f), name, wear_field_unit(f));
  }
  return wear_scene_series_append(scene, wear_effect_string(e, "series"), columns, ncols, row);
}

static const WearPluginDescriptor descriptor = {
  .abi_version = WEAR_PLUGIN_ABI,
  .name = "probe",
  .version = "0.1.0",
  .license = "MIT",
  .summary = "record min, max and mean of fields into a time series every outer step",
  .requires = requires,
  .clock = WEAR_CLOCK_ONCE,
  .params = params,
  .nparams = sizeof params / sizeof params[0],
  .step = probe_step,
};

const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
