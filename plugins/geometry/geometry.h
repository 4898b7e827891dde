/* geometry plugin internals.  builders.c makes the tool surfaces (plain C, exact polyhedra with
 * their analytic volume and region areas); cgal_geometry.cpp (the one CGAL translation unit of
 * this plugin) unites ribs with a sweep, checks a surface and imports STL/OBJ/PLY files; the
 * remesh plugin's Mesh_3 library tetrahedralises (remesh.h).  The CGAL unit does not include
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

#define GEO_MAX_REGIONS 8
#define GEO_NAME 32

/* A built tool: its closed surface (regions index names) and what it should measure. */
typedef struct GeoTool {
  RemeshSurf surf;
  int nregions;
  char names[GEO_MAX_REGIONS][GEO_NAME];
  double volume;                    /* analytic, m^3 */
  double area[GEO_MAX_REGIONS];     /* analytic, m^2, by region */
  double carbide_volume;            /* analytic volume of the carbide part, m^3 */
  /* the carbide part is the planform x >= carbide_x over the whole thickness (chisel); none
   * when carbide_x is +inf */
  double carbide_x;
  int nribs;                        /* ribs kept after clipping (sweep) */
} GeoTool;

void geo_tool_free(GeoTool *t);

/* Chisel point (docs/geometry.md): lengths in m. */
typedef struct GeoChiselDims {
  double length, width, thickness, nose_length, nose_width, tip_length;
  double hole_diameter, hole_x, hole_pitch;
  int hole_sides;
} GeoChiselDims;

/* Sweep: a V planform (two wings, a neck) extruded by the thickness, with optional ribs. */
typedef struct GeoSweepDims {
  double span, wing_angle_deg, chord, thickness, neck_length;
  int ribbed;
  double phi, h, theta_deg, lam, margin;
} GeoSweepDims;

/* Build the tool; on failure return a REMESH_ERR_* code with the reason in msg.  The sweep's
 * ribs are returned separately (ribs) for the union; tool->volume and areas already include
 * them. */
int geo_build_chisel(const GeoChiselDims *d, GeoTool *tool, char *msg, size_t len);
int geo_build_sweep(const GeoSweepDims *d, GeoTool *tool, RemeshSurf *ribs, char *msg,
                    size_t len);

/* Signed volume (divergence theorem) and area by region of a closed surface. */
double geo_surf_volume(const RemeshSurf *s);
void geo_surf_areas(const RemeshSurf *s, int nregions, double *area);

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
