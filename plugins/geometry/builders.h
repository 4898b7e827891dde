/* geometry plugin: the tool builders (builders.c, plain C).  The chisel point and the sweep
 * are exact polyhedra whose volume and region areas have closed forms; the ribs of a ribbed
 * sweep come back separately for the union (geometry.h).  Kept apart from geometry.h so that an
 * edit here does not recompile the CGAL unit (minutes). */
#ifndef WEAR_GEOMETRY_BUILDERS_H
#define WEAR_GEOMETRY_BUILDERS_H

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
  /* the closest distance between two feature curves that are not adjacent (plate thickness,
   * rib height, gap between ribs), m: Mesh_3's protecting balls must be smaller */
  double feature_gap;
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

#ifdef __cplusplus
}
#endif
#endif
