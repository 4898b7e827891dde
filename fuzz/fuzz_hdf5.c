/* libFuzzer target for the HDF5 reader: every input is written to a temporary file and loaded
 * with wear_scene_load, which must return a status (never crash, leak or read out of bounds);
 * a scene that loads is destroyed again.  Build and run: see fuzz/README.md. */
#include <fcntl.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "wear/wear.h"

/* Findings that belong to HDF5 1.10, not to libwear, so they do not stop a run: HDF5 leaks a
 * metadata-cache block when a checksum fails (leaks whose stack passes through libhdf5; ours
 * do not), and asks malloc for whatever size a corrupt header claims (let malloc say no: HDF5
 * turns that into an error). */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) {
  return "leak:libhdf5_serial.so\nleak:libhdf5.so\n";
}
const char *__asan_default_options(void);
const char *__asan_default_options(void) { return "allocator_may_return_null=1"; }

static WearCtx *ctx;
static char path[256];

static int init(void) {
  if (ctx)
    return 0;
  if (wear_ctx_create(&ctx) != WEAR_OK)
    return -1;
  const char *dir = getenv("TMPDIR");
  snprintf(path, sizeof path, "%s/wear-fuzz-%ld.h5", dir && *dir ? dir : "/tmp", (long)getpid());
  /* HDF5 keeps freed blocks on its own free lists: release them at once so LeakSanitizer and
   * the RSS limit see real usage */
  H5set_free_list_limits(0, 0, 0, 0, 0, 0);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (init() != 0)
    return 0;
  int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0)
    return 0;
  size_t done = 0;
  while (done < size) {
    ssize_t w = write(fd, data + done, size - done);
    if (w <= 0)
      break;
    done += (size_t)w;
  }
  close(fd);
  if (done != size) {
    unlink(path);
    return 0;
  }
  WearScene *scene = NULL;
  int rc = wear_scene_load(ctx, path, &scene);
  unlink(path); /* nothing left behind, however the run ends */
  /* the contract under test: success gives a scene, failure none and a message */
  if ((rc == WEAR_OK) != (scene != NULL) || (rc != WEAR_OK && !wear_ctx_last_error(ctx)[0]))
    abort();
  wear_scene_destroy(&scene);
  /* and no HDF5 object of the file stays open, whatever went wrong */
  if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0)
    abort();
  H5garbage_collect();
  return 0;
}
