/* Scene surfaces carried through a remesh (surface_transfer.c): snapshots of the surfaces that
 * follow the mesh, and the transfer of their per-triangle fields onto the rebuilt surfaces. */
#ifndef WEAR_REMESH_SURFACE_TRANSFER_H
#define WEAR_REMESH_SURFACE_TRANSFER_H

#include <stddef.h>

#include "wear/plugin.h"

/* The next name of a comma-separated list such as extensive_fields = "a, b": skips the spaces
 * and commas before it, trims the spaces after it.  *p moves past it; 0 when the list ends. */
static inline int remesh_list_next(const char **p, const char **name, size_t *len) {
  const char *s = *p;
  while (*s == ' ' || *s == ',')
    s++;
  if (!*s)
    return 0;
  const char *q = s;
  while (*q && *q != ',')
    q++;
  const char *end = q;
  while (end > s && end[-1] == ' ')
    end--;
  *name = s;
  *len = (size_t)(end - s);
  *p = q;
  return 1;
}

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
