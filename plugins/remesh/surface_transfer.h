/* Scene surfaces carried through a remesh (surface_transfer.c): snapshots of the surfaces that
 * follow the mesh, and the transfer of their per-triangle fields onto the rebuilt surfaces. */
#ifndef WEAR_REMESH_SURFACE_TRANSFER_H
#define WEAR_REMESH_SURFACE_TRANSFER_H

#include "wear/plugin.h"

typedef struct RemeshFieldSnap {
  char name[WEAR_NAME_MAX];
  int ncomp, extensive;
  double *data; /* old values, ntris x ncomp */
} RemeshFieldSnap;

typedef struct RemeshSurfSnap {
  char name[WEAR_NAME_MAX];
  char regions[1024]; /* mesh regions it was built from ("" when not from the mesh) */
  int64_t nv, nt;
  double *xyz;
  int64_t *tris;
  int32_t *region;
  int nfields;
  RemeshFieldSnap *fields;
} RemeshSurfSnap;

/* Copies of the scene surfaces to carry over: with only == NULL those that are the boundary of
 * the old mesh (exactly what wear_scene_surface_from_mesh builds for their regions), else the
 * surface named only.  extensive: comma-separated field names whose per-region totals are
 * conserved. */
int remesh_snap_surfaces(WearScene *scene, WearMesh *old, const char *only, const char *extensive,
                         RemeshSurfSnap **out, int *nout);
void remesh_snaps_free(RemeshSurfSnap *snaps, int n);

/* After the surface s->name was replaced: fill its fields from the snapshot (nearest old
 * triangle of the same region; extensive fields by density, then scaled to the old region
 * totals).  A WearStatus; the message in msg. */
int remesh_transfer_surface_fields(WearScene *scene, const RemeshSurfSnap *s, char *msg,
                                   size_t msglen);

#endif
