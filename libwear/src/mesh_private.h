/* Helpers shared by the mesh files (mesh.c, mesh_generate.c, mesh_quality.c) only. */
#ifndef WEAR_MESH_PRIVATE_H
#define WEAR_MESH_PRIVATE_H

#include "internal.h"

/* WEAR_ERR_MESH naming the first tet or boundary triangle whose node index is outside
 * [0, nnodes).  The arrays are writable through the accessors and set_nodes may shrink the node
 * list, so every reader of the connectivity checks it before dereferencing. */
int wear_mesh_check_indices(const WearMesh *mesh);

#endif
