/* wear_file_meta / wear_file_meta_effect: the versions block of a saved file read back
 * without loading the scene, against independent sources (the library's own version string,
 * HDF5's H5get_libversion, the plugin registry); files that are not libwear files, a record
 * too long for its buffer and an index out of range refused with the reason. */
#include <unistd.h>

#include "snapshot_test.h"

static void check_meta_of(WearCtx *ctx, const char *path, const char *kind, int64_t steps,
                          int set_up) {
  WearFileMeta m;
  CHECK_OK(ctx, wear_file_meta(ctx, path, &m));
  CHECK(strcmp(m.format, "libwear-1") == 0);
  CHECK(strcmp(m.kind, kind) == 0);
  CHECK(strcmp(m.wear_version, wear_version_string()) == 0);
  unsigned maj, min, rel;
  H5get_libversion(&maj, &min, &rel);
  char h5v[64];
  snprintf(h5v, sizeof h5v, "%u.%u.%u", maj, min, rel);
  CHECK(strcmp(m.hdf5_version, h5v) == 0);
  CHECK(m.steps == steps);
  CHECK(m.neffects == 2);
  /* execution order: decay ('cool') then snapshot ('snap') */
  static const char *const inst[] = {"cool", "snap"}, *const plug[] = {"decay", "snapshot"};
  for (int i = 0; i < 2 && m.neffects == 2; i++) {
    WearFileEffectMeta e;
    CHECK_OK(ctx, wear_file_meta_effect(ctx, path, i, &e));
    CHECK(strcmp(e.instance, inst[i]) == 0);
    CHECK(strcmp(e.plugin, plug[i]) == 0);
    WearPluginInfo info;
    CHECK_OK(ctx, wear_ctx_plugin_by_name(ctx, plug[i], &info));
    CHECK(strcmp(e.plugin_version, set_up ? info.version : "") == 0);
  }
  WearFileEffectMeta e;
  CHECK_FAILS(ctx, wear_file_meta_effect(ctx, path, 2, &e), WEAR_ERR_RANGE,
              "effect index 2 is out of range: the file records 2 effect(s)");
  CHECK_FAILS(ctx, wear_file_meta_effect(ctx, path, -1, &e), WEAR_ERR_RANGE, "index -1");
}

/* An HDF5 file whose /meta says libwear-1 but whose wear_version is 40 characters. */
static void write_long_version(const char *path) {
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(f, "meta", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const char *keys[] = {"format", "wear_version"};
  const char *vals[] = {"libwear-1", "0123456789012345678901234567890123456789"};
  for (int i = 0; i < 2; i++) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(vals[i]) + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(g, keys[i], t, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, vals[i]);
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
  }
  H5Gclose(g);
  H5Fclose(f);
}

int main(void) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  char dir[PATH_MAX], prefix[PATH_MAX + 16], path[PATH_MAX + 64];
  snap_tmpdir(dir, sizeof dir, "file-meta");
  snprintf(prefix, sizeof prefix, "%s/run", dir);
  WearCtx *ctx = NULL;
  CHECK_OK(ctx, wear_ctx_create(&ctx));

  /* a scene saved before setup: no module ran its effects, so no version is recorded */
  WearEffect *snap = NULL;
  WearScene *s = snap_scene(ctx, prefix, &snap);
  CHECK_OK(ctx, wear_effect_set_int(snap, "every", 1));
  snprintf(path, sizeof path, "%s/fresh.h5", dir);
  CHECK_OK(ctx, wear_scene_save(s, path));
  /* the effects were not ordered yet: the scene's order is snap after cool too */
  check_meta_of(ctx, path, "output", 0, 0);

  CHECK_OK(ctx, wear_scene_setup(s));
  CHECK_OK(ctx, wear_scene_run(s, 3));
  snprintf(path, sizeof path, "%s/out.h5", dir);
  CHECK_OK(ctx, wear_scene_save(s, path));
  check_meta_of(ctx, path, "output", 3, 1);
  snprintf(path, sizeof path, "%s/ck.h5", dir);
  CHECK_OK(ctx, wear_scene_checkpoint(s, path));
  check_meta_of(ctx, path, "checkpoint", 3, 1);

  WearFileMeta m;
  snprintf(path, sizeof path, "%s/none.h5", dir);
  CHECK_FAILS(ctx, wear_file_meta(ctx, path, &m), WEAR_ERR_IO, "cannot open");
  CHECK_FAILS(ctx, wear_file_meta(ctx, dir, &m), WEAR_ERR_IO, "it is a directory");
  snprintf(path, sizeof path, "%s/run.xdmf", dir); /* text, not HDF5 */
  CHECK_FAILS(ctx, wear_file_meta(ctx, path, &m), WEAR_ERR_FORMAT, "not an HDF5 file");
  snprintf(path, sizeof path, "%s_000000.h5", prefix); /* HDF5, but a snapshot */
  CHECK_FAILS(ctx, wear_file_meta(ctx, path, &m), WEAR_ERR_FORMAT, "it has no /meta group");
  snprintf(path, sizeof path, "%s/long.h5", dir);
  write_long_version(path);
  CHECK_FAILS(ctx, wear_file_meta(ctx, path, &m), WEAR_ERR_FORMAT,
              "/meta wear_version is 40 characters, at most 31");
  CHECK(m.format[0] == '\0'); /* nothing half-filled on failure */
  CHECK_FAILS(ctx, wear_file_meta(ctx, "", &m), WEAR_ERR_ARGUMENT, "empty");
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  snap_rmdir(dir);
  CHECK_DONE();
}
