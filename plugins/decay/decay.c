/* decay: exponential relaxation of a field towards a target, df/dt = -(f - target)/tau,
 * advanced exactly (f <- target + (f - target) exp(-dt/tau)) so tests can compare against the
 * closed form to round-off.  The time-clock effect of the core's machinery tests and demo. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wear/plugin.h"

static const WearParamSpec params[] = {
  {"field", WEAR_PARAM_STRING, "", 0, "temperature", 0, 0, 0, 0, NULL, "field to relax"},
  {"tau", WEAR_PARAM_REAL, "s", 10, NULL, 0, 1e12, 1, 0, NULL, "relaxation time"},
  {"target", WEAR_PARAM_REAL, "field unit", 0, NULL, -1e300, 1e300, 0, 0, NULL,
   "value the field relaxes towards"},
  {"dt", WEAR_PARAM_REAL, "s", 1, NULL, 0, 1e12, 1, 0, NULL, "time advanced per outer step"},
};

static const char *const requires[] = {"@field", NULL};

typedef struct DecayState {
  double time; /* s since the start: the only state, checkpointed */
} DecayState;

static int decay_create(WearEffect *e, void **state) {
  (void)e;
  *state = calloc(1, sizeof(DecayState));
  return *state ? WEAR_OK : WEAR_ERR_MEMORY;
}

static int decay_step(WearEffect *e, void *state, WearScene *scene, double *advance) {
  DecayState *s = state;
  WearField *f;
  int rc = wear_scene_field(scene, wear_effect_string(e, "field"), &f);
  if (rc)
    return rc;
  const double dt = wear_effect_real(e, "dt"), tau = wear_effect_real(e, "tau");
  const double target = wear_effect_real(e, "target"), factor = exp(-dt / tau);
  double *data = wear_field_data(f);
  int64_t n = wear_field_count(f) * wear_field_ncomp(f);
  for (int64_t i = 0; i < n; i++)
    data[i] = target + (data[i] - target) * factor;
  s->time += dt;
  *advance = dt;
  return WEAR_OK;
}

static int decay_checkpoint(WearEffect *e, void *state, WearBlob *out) {
  (void)e;
  return wear_blob_append(out, state, sizeof(DecayState));
}

static int decay_restore(WearEffect *e, void *state, const void *data, size_t n) {
  if (n != sizeof(DecayState))
    return wear_effect_error(e, WEAR_ERR_FORMAT, "checkpoint state is %zu bytes, expected %zu",
                             n, sizeof(DecayState));
  memcpy(state, data, n);
  return WEAR_OK;
}

static const WearPluginDescriptor descriptor = {
  .abi_version = WEAR_PLUGIN_ABI,
  .name = "decay",
  .version = "0.1.0",
  .license = "MIT",
  .summary = "exponential relaxation of a field towards a target (exact in time)",
  .requires = requires,
  .clock = WEAR_CLOCK_TIME,
  .params = params,
  .nparams = sizeof params / sizeof params[0],
  .create = decay_create,
  .step = decay_step,
  .checkpoint = decay_checkpoint,
  .restore = decay_restore,
};

const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
