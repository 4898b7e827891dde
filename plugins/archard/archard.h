/* archard: wear laws on a tool surface, recession of its nodes, wear-step control over
 * distance.  Internal declarations shared by the plugin's files, one concern per file:
 *
 *   laws.c       the wear laws: Archard (constant W, or W = K/H(x)) and seed 000's regression
 *                (its Eq. 9), hardness unit conversion, the regression's fitted domain
 *   recession.c  surface geometry (areas, normals, adjacency) and the node recession that
 *                turns a wear volume per triangle into a motion of every node
 *   stepping.c   the distance step: recession limit, inverted triangles or tets, worn through
 *   measures.c   removed volume between two shapes, thickness and width at sections
 *   archard.c    the descriptor, parameter table, setup, step, checkpoint
 *
 * Nothing here prints, aborts or exits.  SI units inside; the regression converts at its
 * edge (laws.c). */
#ifndef WEAR_ARCHARD_H
#define WEAR_ARCHARD_H

#include <stdint.h>

/* ---- laws.c ------------------------------------------------------------------------------ */
#define ARCHARD_HV_TO_PA 9.80665e6 /* 1 HV = 1 kgf/mm^2 = 9.80665e6 Pa */

/* Seed 000, Eq. 9: W [mm^3/m] = A F/S + B Ha/Hm + C (F Ha)/(S Hm). */
#define CHOTEBORSKY_A 9e-5
#define CHOTEBORSKY_B 1.03e-3
#define CHOTEBORSKY_C 7e-5
#define CHOTEBORSKY_S_CM2 2.64          /* specimen area of the G65 tests, cm^2 */
#define CHOTEBORSKY_F_MIN 10.0          /* fitted domain, N */
#define CHOTEBORSKY_F_MAX 100.0
#define CHOTEBORSKY_HA_MIN 600.0        /* HV30 */
#define CHOTEBORSKY_HA_MAX 1100.0
#define CHOTEBORSKY_HM_MIN 200.0        /* HV30 */
#define CHOTEBORSKY_HM_MAX 800.0

/* Hardness value in unit ("HV", "HV30", "HV10", "Pa", "kPa", "MPa", "GPa") to Pa.  Returns 0,
 * or -1 for a unit it does not know. */
int archard_hardness_to_pa(double value, const char *unit, double *pa);

/* The bare regression: W in mm^3 per metre of sliding for load F (N) on area S (cm^2),
 * abrasive hardness Ha and steel hardness Hm (HV30).  The pywear function of the same name. */
double choteborsky_rate(double F, double S, double Ha, double Hm);

/* Reading of F/S: the regression's coefficients belong to F/S in N/cm^2 (ARCHARD_STRESS_NCM2,
 * the default) or, as the seed's text allows, to a stress in kPa (ARCHARD_STRESS_KPA). */
enum { ARCHARD_STRESS_NCM2 = 0, ARCHARD_STRESS_KPA = 1 };

/* The regression applied to a local normal stress p (Pa): wear depth per metre of sliding,
 * m/m, i.e. W(p) / S with W from Eq. 9 and S the specimen area. */
double choteborsky_depth_per_slide(double p, double Ha, double Hm, int stress_unit);

/* The fitted domain in terms of the local stress: [p_min, p_max] in Pa for the reading. */
void choteborsky_stress_domain(int stress_unit, double *p_min, double *p_max);

/* 0 inside the fitted domain; otherwise a bit set: 1 stress, 2 Ha, 4 Hm. */
int choteborsky_out_of_domain(double p, double Ha, double Hm, int stress_unit);

/* ---- recession.c ------------------------------------------------------------------------- */
typedef struct ArchardGeom {
  int64_t nn, nt;
  double *xyz;           /* the surface's nodes, live (nn x 3) */
  const int64_t *tris;   /* nt x 3 */
  double *area;          /* nt */
  double *normal;        /* nt x 3, unit, outward (right-hand rule) */
  double *edge;          /* nn: shortest edge at the node */
  int64_t *adj_off;      /* nn + 1: CSR of the triangles at each node */
  int64_t *adj_tri;
} ArchardGeom;

/* Build the node -> triangle adjacency and allocate the geometry arrays; 0 or -1 (memory). */
int archard_geom_init(ArchardGeom *g, int64_t nn, double *xyz, int64_t nt, const int64_t *tris);
void archard_geom_free(ArchardGeom *g);
/* Areas, unit normals and shortest edges from the current node positions. */
void archard_geom_update(ArchardGeom *g);

/* Node recession rates from wear volume rates per triangle q (m^3 per m of travel).
 * Each triangle gives a third of its volume to each corner: V_i = sum_t q_t / 3.  The node
 * moves along the unit inward direction u_i of sum_t q_t n_t (the area-weighted normal
 * sum_t A_t n_t weighted by the local depth q_t / A_t; where the depth is uniform they agree),
 * by rate r_i = V_i / D_i with D_i = sum_t (A_t / 3) (u_i . (-n_t)), which makes the swept
 * volume sum_i r_i D_i equal sum_t q_t to first order.  A node on the rim of an unworn face
 * (q_t = 0) that meets the worn ones at an edge (its inward normal more than 30 degrees from
 * u_i) slides within that face's plane (u_i projected onto it), so such faces stay planar; a
 * node hemmed in by them does not move.  An unworn face continuing the worn ones smoothly is
 * not held: it is where the worn region grows (a scar's rim).  Nodes with fixed[i] set (touching
 * a non-wearing region), or with no wear, get r_i = 0.  rate: nn, dir: nn x 3.  into (nn x 3,
 * may be NULL) gets the direction before the projection onto unworn faces: it points into the
 * material where dir may run along an unworn face (the direction the thickness is cast
 * along). */
void archard_node_rates(const ArchardGeom *g, const double *q, const unsigned char *fixed,
                        double *rate, double *dir, double *sweep, double *into);

/* The first-order motion xnew = x + rate ds dir conserves the volume to first order only: at
 * a convex edge where two worn faces meet, their removed layers overlap.  The first-order
 * volume of each triangle, target_t = (A_t/3) sum_corners rate ds (dir . -n_t), sums to
 * sum_t q_t ds exactly; each iteration measures the volume each triangle actually swept
 * (archard_swept_volume) and moves each moving node further along dir by its share of the
 * difference, sum_t (target_t - swept_t) / 3, over its swept area sweep_i (D_i above).  Where
 * the first order is exact (a flat face, whatever the depth pattern) nothing changes.
 * target, per_tri: nt scratch. */
void archard_conserve(const ArchardGeom *g, double ds, const double *rate, const double *dir,
                      const double *sweep, double *xnew, double *target, double *per_tri,
                      int iterations);

/* ---- stepping.c -------------------------------------------------------------------------- */
/* The largest distance step so that no node recedes more than fraction of its shortest edge:
 * min_i fraction * edge_i / rate_i (INFINITY when nothing moves); *node gets the limiting
 * node (-1 when none). */
double archard_recession_limit(const ArchardGeom *g, const double *rate, double fraction,
                               int64_t *node);

/* Moller-Trumbore: the distance t > 0 along d (any length: in units of |d|) from o to the
 * triangle abc, edges included with a relative slack of 1e-12; INFINITY if none.  The
 * thickness cast's test (and bench/wear_thickness.c's full scan). */
double archard_ray_hit(const double *o, const double *d, const double *a, const double *b,
                       const double *c);

/* Thickness of material along each moving node's inward direction: the distance from the
 * node to the nearest triangle (not touching it) hit from inside (its outward normal facing
 * along the ray).  INFINITY where the ray leaves through no triangle (open surface).
 * Only nodes with rate > 0 are cast.  thick: nn. */
void archard_thickness(const ArchardGeom *g, const double *rate, const double *dir,
                       double *thick);

/* 1 when moving the nodes to xnew would flip or collapse a surface triangle: its normal
 * turned by 90 degrees or more from the current one, or (xref not NULL) from the one it had
 * at the reference positions xref (the setup shape); *tri gets the first. */
int archard_surface_inverts(const ArchardGeom *g, const double *xnew, const double *xref,
                            int64_t *tri);

/* 1 when the surface moved to xnew intersects itself: two triangles sharing no corner meet,
 * or two sharing one corner meet beyond it (edge neighbours are archard_surface_inverts').
 * Only the triangles with a moved node are tested, against the triangles near them (buckets
 * over xnew).  The same criterion as the remesh effect's check (CGAL's exact
 * self_intersections), in floating point with touching counted.  pair gets the first two
 * triangles, where a point between them (m).  0 none, -1 out of memory. */
int archard_surface_self_intersects(const ArchardGeom *g, const double *xnew, int64_t pair[2],
                                    double where[3]);

/* 1 when one of the listed tets (nodes_per_tet >= 4, corners first), moved to x_new, would
 * flip or keep less than keep (a fraction) of its reference volume ref[k]; *tet gets it. */
int archard_tets_invert(const double *x_new, const int64_t *tets, int nodes_per_tet,
                        const int64_t *list, int64_t nlist, const double *ref, double keep,
                        int64_t *tet);
/* Signed volumes of the listed tets. */
void archard_tet_volumes(const double *x, const int64_t *tets, int nodes_per_tet,
                         const int64_t *list, int64_t nlist, double *vol);

/* ---- measures.c -------------------------------------------------------------------------- */
/* Volume of the region between the old and the new surface (same connectivity): the sum
 * over triangles of the polyhedron old triangle, new triangle and the three ruled sides, each
 * side split along the diagonal from the old end of its lower-numbered node to the new end of
 * the other, so neighbours share their side exactly.  Positive for material removed (the new
 * surface inside the old).  per_tri (nt, may be NULL) gets each triangle's share. */
double archard_swept_volume(int64_t nt, const int64_t *tris, const double *x_old,
                            const double *x_new, double *per_tri);

/* Cut the surface with the plane x[axis] = value; the extents of the cut along axes a and b
 * (0 x, 1 y, 2 z).  Returns the number of cut segments (0: the plane misses; extents 0). */
int64_t archard_section(const ArchardGeom *g, int axis, double value, int a, int b,
                        double *extent_a, double *extent_b);

/* The cut segments of the same plane as (a0, b0, a1, b1) in seg (4 per segment, at most cap
 * written; seg may be NULL).  Returns the number of segments (may exceed cap). */
int64_t archard_profile(const ArchardGeom *g, int axis, double value, int a, int b,
                        double *seg, int64_t cap);

#endif
