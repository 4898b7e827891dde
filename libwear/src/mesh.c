/* WearMesh: nodes, tetrahedra and region-tagged boundary triangles, with a generation counter
 * that changes whenever an array is replaced (so views of the old arrays can tell). */
#include <math.h>
#include <stdatomic.h>

#include "internal.h"
#include "mesh_private.h"

/* The one piece of process-wide state: a counter, so that no two arrays ever share a
 * generation, even across meshes and contexts. */
static _Atomic uint64_t next_generation = 1;

uint64_t wear_next_generation(void) {
  return atomic_fetch_add(&next_generation, 1);
}

int wear_mesh_create(WearCtx *ctx, WearMesh **out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "out is NULL");
  *out = NULL;
  WearMesh *mesh = wear_calloc(1, sizeof *mesh);
  WEAR_CHECK(ctx, mesh, WEAR_ERR_MEMORY, "out of memory for a mesh");
  wear_ctx_ref(ctx);
  mesh->ctx = ctx;
  mesh->npt = 4;
  mesh->generation = wear_next_generation();
  *out = mesh;
  return WEAR_OK;
}

void wear_mesh_destroy(WearMesh **mesh) {
  if (!mesh || !*mesh)
    return;
  WearMesh *m = *mesh;
  free(m->xyz);
  free(m->tets);
  free(m->tris);
  free(m->tri_region);
  free(m->region_names);
  wear_ctx_unref(m->ctx);
  free(m);
  *mesh = NULL;
}

int wear_mesh_set_nodes(WearMesh *mesh, int64_t nnodes, const double *xyz) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  WEAR_CHECK(ctx, nnodes >= 0, WEAR_ERR_RANGE, "nnodes = %lld: must be >= 0",
             (long long)nnodes);
  WEAR_CHECK(ctx, xyz || nnodes == 0, WEAR_ERR_ARGUMENT, "xyz is NULL for %lld nodes",
             (long long)nnodes);
  for (int64_t i = 0; i < nnodes; i++)
    for (int c = 0; c < 3; c++)
      WEAR_CHECK(ctx, isfinite(xyz[3 * i + c]), WEAR_ERR_RANGE,
                 "node %lld %c = %g m: must be finite", (long long)i, "xyz"[c], xyz[3 * i + c]);
  double *copy = NULL;
  if (nnodes > 0) {
    copy = wear_calloc((size_t)nnodes, 3 * sizeof *copy);
    WEAR_CHECK(ctx, copy, WEAR_ERR_MEMORY, "out of memory for %lld nodes", (long long)nnodes);
    memcpy(copy, xyz, (size_t)nnodes * 3 * sizeof *copy);
  }
  free(mesh->xyz);
  mesh->xyz = copy;
  mesh->nnodes = nnodes;
  mesh->generation = wear_next_generation();
  return WEAR_OK;
}

int wear_mesh_set_tets(WearMesh *mesh, int64_t ntets, int nodes_per_tet, const int64_t *conn) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  WEAR_CHECK(ctx, nodes_per_tet == 4 || nodes_per_tet == 10, WEAR_ERR_RANGE,
             "nodes_per_tet = %d: must be 4 or 10", nodes_per_tet);
  WEAR_CHECK(ctx, ntets >= 0, WEAR_ERR_RANGE, "ntets = %lld: must be >= 0", (long long)ntets);
  WEAR_CHECK(ctx, conn || ntets == 0, WEAR_ERR_ARGUMENT, "conn is NULL for %lld tets",
             (long long)ntets);
  for (int64_t t = 0; t < ntets; t++)
    for (int k = 0; k < nodes_per_tet; k++) {
      int64_t v = conn[t * nodes_per_tet + k];
      WEAR_CHECK(ctx, v >= 0 && v < mesh->nnodes, WEAR_ERR_MESH,
                 "tet %lld (position %d): node index %lld is outside [0, %lld)",
                 (long long)t, k, (long long)v, (long long)mesh->nnodes);
    }
  int64_t *copy = NULL;
  if (ntets > 0) {
    copy = wear_calloc((size_t)ntets, (size_t)nodes_per_tet * sizeof *copy);
    WEAR_CHECK(ctx, copy, WEAR_ERR_MEMORY, "out of memory for %lld tets", (long long)ntets);
    memcpy(copy, conn, (size_t)ntets * (size_t)nodes_per_tet * sizeof *copy);
  }
  free(mesh->tets);
  mesh->tets = copy;
  mesh->ntets = ntets;
  mesh->npt = nodes_per_tet;
  mesh->generation = wear_next_generation();
  return WEAR_OK;
}

/* region NULL puts every triangle in region 0. */
int wear_mesh_set_boundary(WearMesh *mesh, int64_t ntris, const int64_t *tris,
                           const int32_t *region) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  WEAR_CHECK(ctx, ntris >= 0, WEAR_ERR_RANGE, "ntris = %lld: must be >= 0", (long long)ntris);
  WEAR_CHECK(ctx, tris || ntris == 0, WEAR_ERR_ARGUMENT, "tris is NULL for %lld triangles",
             (long long)ntris);
  for (int64_t t = 0; t < ntris; t++) {
    for (int k = 0; k < 3; k++) {
      int64_t v = tris[3 * t + k];
      WEAR_CHECK(ctx, v >= 0 && v < mesh->nnodes, WEAR_ERR_MESH,
                 "boundary tri %lld (position %d): node index %lld is outside [0, %lld)",
                 (long long)t, k, (long long)v, (long long)mesh->nnodes);
    }
    int32_t r = region ? region[t] : 0;
    WEAR_CHECK(ctx, r >= 0 && r < mesh->nregions, WEAR_ERR_KEY,
               "boundary tri %lld region = %d: outside [0, %d), the mesh has %d regions "
               "(add them with wear_mesh_add_region)",
               (long long)t, (int)r, mesh->nregions, mesh->nregions);
  }
  int64_t *tcopy = NULL;
  int32_t *rcopy = NULL;
  if (ntris > 0) {
    tcopy = wear_calloc((size_t)ntris, 3 * sizeof *tcopy);
    rcopy = wear_calloc((size_t)ntris, sizeof *rcopy);
    if (!tcopy || !rcopy) {
      free(tcopy);
      free(rcopy);
      return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory for %lld boundary triangles",
                        (long long)ntris);
    }
    memcpy(tcopy, tris, (size_t)ntris * 3 * sizeof *tcopy);
    if (region)
      memcpy(rcopy, region, (size_t)ntris * sizeof *rcopy);
  }
  free(mesh->tris);
  free(mesh->tri_region);
  mesh->tris = tcopy;
  mesh->tri_region = rcopy;
  mesh->ntris = ntris;
  /* The header promises a bump for nodes and tets; the triangle arrays were reallocated too,
   * and face-located views of them must not survive it. */
  mesh->generation = wear_next_generation();
  return WEAR_OK;
}

int wear_mesh_add_region(WearMesh *mesh, const char *name, int32_t *id) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  WEAR_CHECK(ctx, name && name[0], WEAR_ERR_ARGUMENT, "region name is NULL or empty");
  size_t len = strlen(name);
  WEAR_CHECK(ctx, len < WEAR_NAME_MAX, WEAR_ERR_ARGUMENT,
             "region name '%.20s...' has %zu characters: at most %d", name, len,
             WEAR_NAME_MAX - 1);
  for (int r = 0; r < mesh->nregions; r++)
    if (strcmp(mesh->region_names[r], name) == 0) {
      if (id)
        *id = r;
      return WEAR_OK;
    }
  char(*names)[WEAR_NAME_MAX] =
      wear_realloc_array(mesh->region_names, (size_t)mesh->nregions + 1, sizeof *names);
  WEAR_CHECK(ctx, names, WEAR_ERR_MEMORY, "out of memory for region '%s'", name);
  mesh->region_names = names;
  memset(names[mesh->nregions], 0, sizeof names[0]);
  wear_strlcpy(names[mesh->nregions], name, sizeof names[0]);
  if (id)
    *id = mesh->nregions;
  mesh->nregions++;
  return WEAR_OK;
}

int wear_mesh_region_count(const WearMesh *mesh) {
  return mesh ? mesh->nregions : 0;
}

const char *wear_mesh_region_name(const WearMesh *mesh, int32_t id) {
  if (!mesh || id < 0 || id >= mesh->nregions)
    return NULL;
  return mesh->region_names[id];
}

int wear_mesh_region_id(const WearMesh *mesh, const char *name, int32_t *id) {
  if (!mesh)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = mesh->ctx;
  WEAR_CHECK(ctx, name && id, WEAR_ERR_ARGUMENT, "name or id is NULL");
  int best = -1, best_dist = 0;
  for (int r = 0; r < mesh->nregions; r++) {
    if (strcmp(mesh->region_names[r], name) == 0) {
      *id = r;
      return WEAR_OK;
    }
    int d = wear_edit_distance(name, mesh->region_names[r]);
    if (best < 0 || d < best_dist) {
      best = r;
      best_dist = d;
    }
  }
  if (best < 0)
    return WEAR_ERROR(ctx, WEAR_ERR_KEY, "unknown region '%s': the mesh has no regions", name);
  return WEAR_ERROR(ctx, WEAR_ERR_KEY, "unknown region '%s': did you mean '%s'? (%d regions)",
                    name, mesh->region_names[best], mesh->nregions);
}

int64_t wear_mesh_node_count(const WearMesh *mesh) {
  return mesh ? mesh->nnodes : 0;
}

int64_t wear_mesh_tet_count(const WearMesh *mesh) {
  return mesh ? mesh->ntets : 0;
}

int64_t wear_mesh_tri_count(const WearMesh *mesh) {
  return mesh ? mesh->ntris : 0;
}

int wear_mesh_nodes_per_tet(const WearMesh *mesh) {
  return mesh ? mesh->npt : 0;
}

uint64_t wear_mesh_generation(const WearMesh *mesh) {
  return mesh ? mesh->generation : 0;
}

double *wear_mesh_nodes(WearMesh *mesh) {
  return mesh ? mesh->xyz : NULL;
}

int64_t *wear_mesh_tets(WearMesh *mesh) {
  return mesh ? mesh->tets : NULL;
}

int64_t *wear_mesh_tris(WearMesh *mesh) {
  return mesh ? mesh->tris : NULL;
}

int32_t *wear_mesh_tri_regions(WearMesh *mesh) {
  return mesh ? mesh->tri_region : NULL;
}

int wear_mesh_check_indices(const WearMesh *mesh) {
  WearCtx *ctx = mesh->ctx;
  for (int64_t t = 0; t < mesh->ntets; t++)
    for (int k = 0; k < mesh->npt; k++) {
      int64_t v = mesh->tets[t * mesh->npt + k];
      WEAR_CHECK(ctx, v >= 0 && v < mesh->nnodes, WEAR_ERR_MESH,
                 "tet %lld (position %d): node index %lld is outside [0, %lld)",
                 (long long)t, k, (long long)v, (long long)mesh->nnodes);
    }
  for (int64_t t = 0; t < mesh->ntris; t++)
    for (int k = 0; k < 3; k++) {
      int64_t v = mesh->tris[3 * t + k];
      WEAR_CHECK(ctx, v >= 0 && v < mesh->nnodes, WEAR_ERR_MESH,
                 "boundary tri %lld (position %d): node index %lld is outside [0, %lld)",
                 (long long)t, k, (long long)v, (long long)mesh->nnodes);
    }
  return WEAR_OK;
}
