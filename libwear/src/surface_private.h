/* Construction of WearSurface objects, for scene.c (the layout is in internal.h). */
#ifndef WEAR_SURFACE_PRIVATE_H
#define WEAR_SURFACE_PRIVATE_H

#include "internal.h"

/* Fill caller-owned storage *s (overwritten, not freed first) with copies of the arrays.
 * region may be NULL (all 0).  Refuses (WEAR_ERR_MESH) an index out of range or a degenerate
 * triangle, naming it; on failure *s is left zeroed.  Release with wear_surface_free, which
 * frees the arrays, not s itself.  ctx only receives the error message. */
int wear_surface_init(WearSurface *s, const char *name, int64_t nnodes, const double *xyz,
                      int64_t ntris, const int64_t *tris, const int32_t *region, WearCtx *ctx);

/* The boundary triangles of mesh whose region is in regions_csv ("xmin, zmax"; NULL: all) as a
 * surface with compacted nodes; the triangles keep the mesh's region ids.  An unknown region
 * is WEAR_ERR_KEY naming it and listing the mesh's regions; a selection with no triangles is
 * WEAR_ERR_MESH. */
int wear_surface_from_mesh_regions(WearSurface *s, const char *name, const WearMesh *mesh,
                                   const char *regions_csv, WearCtx *ctx);

#endif
