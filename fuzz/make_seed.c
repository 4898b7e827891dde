/* Writes the seed corpus file fuzz/corpus/hdf5/small.h5: a checkpoint touching every part of
 * the layout (mesh, node/element/face/surface/particle fields, particles, a surface, a series, a
 * material with a string property, an effect with parameters and state), kept small.
 *   cc -Ilibwear/include -Ilibwear/src fuzz/make_seed.c -Lbuild/libwear -lwear -o /tmp/make_seed
 *   LD_LIBRARY_PATH=build/libwear /tmp/make_seed fuzz/corpus/hdf5/small.h5 */
#include <stdio.h>

#include "internal.h" /* wear_material_set_string, wear_scene_add_pending_state */
#include "wear/wear.h"

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s out.h5\n", argv[0]);
    return 2;
  }
  WearCtx *ctx = NULL;
  WearScene *s = NULL;
  WearMesh *mesh = NULL;
  WearField *f = NULL;
  WearSurface *surf = NULL;
  WearMaterial *m = NULL;
  WearEffect *e = NULL;
  int rc = wear_ctx_create(&ctx);
  if (!rc)
    rc = wear_scene_create(ctx, &s);
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const int n[3] = {1, 1, 1};
  if (!rc)
    rc = wear_mesh_box(ctx, lo, hi, n, 1, &mesh);
  if (!rc)
    rc = wear_scene_set_mesh(s, &mesh);
  if (!rc)
    rc = wear_scene_set_text(s, "[scene]\nname = \"seed\"\n");
  const char *names[3] = {"temperature", "stress", "flux"};
  const int locs[3] = {WEAR_LOC_NODE, WEAR_LOC_ELEMENT, WEAR_LOC_FACE}, nc[3] = {1, 6, 3};
  for (int i = 0; !rc && i < 3; i++) {
    rc = wear_scene_add_field(s, names[i], "1", locs[i], nc[i], NULL, &f);
    for (int64_t k = 0; !rc && k < wear_field_count(f) * nc[i]; k++)
      wear_field_data(f)[k] = 0.5 * (double)k;
  }
  const double xyz[6] = {0.2, 0.2, 0.2, 0.7, 0.7, 0.7}, r[2] = {0.01, 0.02};
  const int32_t mat[2] = {0, 0};
  if (!rc)
    rc = wear_particles_add(wear_scene_particles(s), 2, xyz, r, mat, 2650.0);
  if (!rc)
    rc = wear_scene_add_field(s, "charge", "C", WEAR_LOC_PARTICLE, 1, NULL, &f);
  const double sx[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const int64_t st[3] = {0, 1, 2};
  const int32_t sr[1] = {0};
  if (!rc)
    rc = wear_scene_add_surface(s, "tool", 3, sx, 1, st, sr, &surf);
  if (!rc)
    rc = wear_scene_add_field(s, "wear_depth", "m", WEAR_LOC_SURFACE, 1, "tool", &f);
  const double row[2] = {0.0, 1.0}, rho = 7850.0;
  if (!rc)
    rc = wear_scene_series_append(s, "probe", "t[s],T[K]", 2, row);
  if (!rc)
    rc = wear_material_create(ctx, "steel", "steel", &m);
  if (!rc)
    rc = wear_material_set(m, "density", "kg/m^3", 1, &rho);
  if (!rc)
    rc = wear_material_set_string(m, "note", "seed");
  if (!rc)
    rc = wear_scene_add_material(s, m);
  wear_material_destroy(&m);
  if (!rc)
    rc = wear_scene_add_effect(s, "probe", "probe", &e);
  if (!rc)
    rc = wear_effect_set_string(e, "fields", "temperature");
  const unsigned char state[4] = {1, 2, 3, 4};
  if (!rc)
    rc = wear_scene_add_pending_state(s, "probe", 1.5, 3, state, sizeof state);
  if (!rc)
    rc = wear_scene_checkpoint(s, argv[1]);
  if (rc)
    fprintf(stderr, "make_seed: %s\n", wear_ctx_last_error(ctx));
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  return rc ? 1 : 0;
}
