/* fill: sets a field to value + gradient . x once, at setup.  The smallest effect that
 * provides a field, so a scene can start from a known state without any physics plugin. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wear/plugin.h"

static const WearParamSpec params[] = {
  {"field", WEAR_PARAM_STRING, "", 0, NULL, 0, 0, 0, 0, NULL, "name of the field to create"},
  {"unit", WEAR_PARAM_STRING, "", 0, "1", 0, 0, 0, 0, NULL, "unit of the field (SI)"},
  {"location", WEAR_PARAM_STRING, "", 0, "node", 0, 0, 0, 0, "node|element|face",
   "where the field lives"},
  {"value", WEAR_PARAM_REAL, "field unit", 0, NULL, -1e300, 1e300, 0, 0, NULL,
   "value at the origin"},
  {"gradient", WEAR_PARAM_STRING, "field unit/m", 0, "0,0,0", 0, 0, 0, 0, NULL,
   "gradient gx,gy,gz of the field"},
};

static const char *const provides[] = {"@field", NULL};

/* Element and face values use the centroid of their corner nodes. */
static void centroid(const double *xyz, const int64_t *conn, int nc, double c[3]) {
  c[0] = c[1] = c[2] = 0;
  for (int k = 0; k < nc; k++)
    for (int d = 0; d < 3; d++)
      c[d] += xyz[3 * conn[k] + d] / nc;
}

static int fill_setup(WearEffect *e, void *state, WearScene *scene) {
  (void)state;
  double g[3];
  char tail;
  if (sscanf(wear_effect_string(e, "gradient"), "%lf , %lf , %lf %c", &g[0], &g[1], &g[2],
             &tail) != 3 ||
      !isfinite(g[0]) || !isfinite(g[1]) || !isfinite(g[2]))
    return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                             "gradient = '%s': expected three finite numbers 'gx,gy,gz' in "
                             "field unit/m",
                             wear_effect_string(e, "gradient"));
  /* a checkpoint restored the field with its later values: keep them */
  if (wear_effect_restarting(e))
    return WEAR_OK;
  int loc;
  wear_location_from_name(wear_effect_string(e, "location"), &loc);
  WearMesh *mesh = wear_scene_mesh(scene);
  if (!mesh)
    return wear_effect_error(e, WEAR_ERR_STATE, "the scene has no mesh to fill a field on");
  WearField *f;
  int rc = wear_scene_add_field(scene, wear_effect_string(e, "field"),
                                wear_effect_string(e, "unit"), loc, 1, NULL, &f);
  if (rc)
    return rc;
  const double v0 = wear_effect_real(e, "value");
  const double *xyz = wear_mesh_nodes(mesh);
  double *data = wear_field_data(f);
  int64_t n = wear_field_count(f);
  for (int64_t i = 0; i < n; i++) {
    double c[3];
    if (loc == WEAR_LOC_NODE)
      memcpy(c, xyz + 3 * i, sizeof c);
    else if (loc == WEAR_LOC_ELEMENT)
      centroid(xyz, wear_mesh_tets(mesh) + i * wear_mesh_nodes_per_tet(mesh), 4, c);
    else
      centroid(xyz, wear_mesh_tris(mesh) + 3 * i, 3, c);
    data[i] = v0 + g[0] * c[0] + g[1] * c[1] + g[2] * c[2];
  }
  return WEAR_OK;
}

static const WearPluginDescriptor descriptor = {
  .abi_version = WEAR_PLUGIN_ABI,
  .name = "fill",
  .version = "0.1.0",
  .license = "MIT",
  .summary = "set a mesh field to value + gradient . x at setup",
  .provides = provides,
  .clock = WEAR_CLOCK_ONCE,
  .params = params,
  .nparams = sizeof params / sizeof params[0],
  .setup = fill_setup,
};

const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
