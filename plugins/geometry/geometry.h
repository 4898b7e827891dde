/* geometry plugin internals: the C interface of cgal_geometry.cpp (the one CGAL translation
 * unit of this plugin), which unites ribs with a sweep, checks a surface and imports STL/OBJ/PLY
 * files; builders.h has the tool builders (plain C); the remesh plugin's Mesh_3 library
 * tetrahedralises (remesh.h).  The CGAL unit does not include
 * wear/wear.h (an edit of the public header must not recompile it) and returns the REMESH_*
 * status codes, which remesh.c checks equal the WEAR_* ones. */
#ifndef WEAR_GEOMETRY_H
#define WEAR_GEOMETRY_H

#include <stddef.h>
#include <stdint.h>

#include "remesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- cgal_geometry.cpp ------------------------------------------------------------------- */
typedef struct GeoCheck {
  int64_t nborder_edges;     /* edges with one triangle */
  int64_t nborder_loops;
  double border_length;      /* m, all loops */
  double border_where[3];    /* centroid of the first loop */
  int64_t nnonmanifold;      /* edges with more than two triangles (or a pinched vertex) */
  double nonmanifold_where[3];
  int64_t nself;             /* intersecting pairs of triangles */
  int64_t self_tri[2];
  double self_where[3];
  int64_t ndegenerate;       /* zero-area triangles */
  double degenerate_where[3];
} GeoCheck;

/* Look at a triangle surface: open boundary, non-manifold edges, self-intersections and
 * degenerate triangles.  Returns REMESH_OK with the findings in chk (the caller decides). */
int geo_cgal_check(const RemeshSurf *s, GeoCheck *chk, char *msg, size_t len);

/* a := a united with b (PMP::corefine_and_compute_union); regions follow the faces they came
 * from. */
int geo_cgal_union(const RemeshSurf *a, const RemeshSurf *b, RemeshSurf *out, char *msg,
                   size_t len);

typedef struct GeoImportReport {
  int64_t npoints_in, npolygons_in;
  int64_t nwelded;      /* points merged into another within the weld distance */
  int64_t nremoved;     /* polygons dropped: degenerate after welding or duplicated */
  int64_t nstitched;    /* border edges stitched by PMP::stitch_borders */
  int reversed;         /* 1: the whole surface was turned outward */
  double weld;          /* m, the distance used */
} GeoImportReport;

/* Read STL (ASCII or binary), OBJ, PLY or OFF (by extension), scale to m, weld points closer
 * than weld (m; <= 0: 1e-6 of the bounding-box diagonal), repair the soup, orient it outward
 * and refuse (REMESH_ERR_MESH, what and where in msg) an open, non-manifold or
 * self-intersecting surface. */
int geo_cgal_read(const char *path, double scale, double weld, RemeshSurf *out,
                  GeoImportReport *rep, char *msg, size_t len);

#ifdef __cplusplus
}
#endif
#endif
