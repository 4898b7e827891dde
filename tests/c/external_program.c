/* A user's program, built outside the tree with `pkg-config --cflags --libs wear`. */
#include <stdio.h>
#include <string.h>

#include <wear/wear.h>

int main(void) {
  WearCtx *ctx;
  if (wear_ctx_create(&ctx) != WEAR_OK)
    return 1;
  WearMesh *mesh;
  double lo[3] = {0, 0, 0}, hi[3] = {2, 3, 4};
  int n[3] = {2, 2, 2};
  double volume = 0;
  int rc = wear_mesh_box(ctx, lo, hi, n, 1, &mesh);
  if (rc == WEAR_OK)
    rc = wear_mesh_volume(mesh, &volume);
  printf("libwear %s: box volume %.12g m^3\n", wear_version_string(), volume);
  wear_mesh_destroy(&mesh);
  wear_ctx_destroy(&ctx);
  return rc == WEAR_OK && volume > 24 - 1e-12 && volume < 24 + 1e-12 ? 0 : 1;
}
