/* Private helpers shared by the HDF5 writer/reader (io_hdf5.c) and the XDMF sidecar (xdmf.c). */
#ifndef WEAR_IO_PRIVATE_H
#define WEAR_IO_PRIVATE_H

#include "internal.h"

/* Write the XDMF 3 sidecar of an HDF5 file just written from this scene: "<base>.xdmf" beside
 * h5path ("x.h5" -> "x.xdmf", any other name -> name + ".xdmf"), atomically (temporary file,
 * fsync, rename).  Its DataItems reference h5path by basename with the shapes io_hdf5.c wrote. */
int wear_xdmf_write(WearScene *scene, const char *h5path);

/* fsync the directory that holds path, so a rename into it survives a crash.  Returns 0 or an
 * errno value (filesystems that cannot sync directories count as success). */
int wear_io_fsync_dir(const char *path);

/* A scene name usable as an HDF5 link name: nonempty, no '/', not "." (1) or not (0). */
int wear_io_name_ok(const char *name);

#endif
