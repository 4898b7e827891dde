/* snapshot plugin: the pieces shared by the effect (snapshot.c), the writer of one snapshot
 * file (snapshot_h5.c) and the XDMF index (snapshot_xdmf.c). */
#ifndef WEAR_SNAPSHOT_H
#define WEAR_SNAPSHOT_H

#include <stdint.h>
#include <stdio.h>

#include "wear/plugin.h"

/* Written into every snapshot file's root attribute "format". */
#define SNAPSHOT_FORMAT "libwear-snapshot-1"

/* Write snapshot number index of scene at time t (step: outer steps completed) to h5path,
 * atomically: "<h5path>.tmp-<pid>", fsync, rename, fsync of the directory.  A failure leaves
 * any earlier file at h5path untouched. */
int snapshot_write_h5(WearEffect *e, WearScene *scene, const char *h5path, int64_t index,
                      double t, int64_t step);

/* The XDMF Grid (a Spatial collection at time t: particles, then one grid per surface) that
 * describes the file h5base (a basename, as the index references it) just written from scene.
 * Returns a malloc'ed string or NULL when out of memory. */
char *snapshot_xdmf_grid(WearScene *scene, const char *h5base, int64_t index, double t);

/* Write the XDMF index: a Temporal collection of the given grids, atomically (temporary,
 * fsync, rename, fsync of the directory). */
int snapshot_write_index(WearEffect *e, const char *path, int64_t count,
                         char *const *grids);

/* Replace path atomically by the content of the temporary tmp already written and closed:
 * fsync tmp, rename it onto path, fsync the directory.  Removes tmp on failure. */
int snapshot_commit(WearEffect *e, const char *tmp, const char *path);

#endif
