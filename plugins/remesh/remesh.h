/* remesh plugin internals: the C side (remesh.c, transfer.c) and the two CGAL translation units
 * (cgal_surface.cpp, cgal_volume.cpp) talk through plain arrays.  Every cgal_* function is
 * extern "C", catches every exception and returns a WearStatus with a message in msg. Arrays it
 * returns are malloc'ed; the caller frees them with remesh_surf_free / free. */
#ifndef WEAR_REMESH_H
#define WEAR_REMESH_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The WearStatus values the CGAL units return.  They do not include wear/wear.h, so that an edit
 * of the public header does not recompile them (minutes each); remesh.c checks at compile time
 * that these equal the WEAR_* codes. */
enum {
  REMESH_OK = 0,
  REMESH_ERR_ARGUMENT = 1,
  REMESH_ERR_RANGE = 2,
  REMESH_ERR_MEMORY = 4,
  REMESH_ERR_MESH = 10
};

/* A closed triangle surface with a region id per triangle (outward normals, right-hand rule). */
typedef struct RemeshSurf {
  int64_t nv, nt;
  double *xyz;     /* nv x 3 */
  int64_t *tris;   /* nt x 3 */
  int32_t *region; /* nt */
} RemeshSurf;

void remesh_surf_free(RemeshSurf *s);

/* What the surface check found (cgal_check_surface). */
typedef struct RemeshCheck {
  int64_t nself;       /* pairs of intersecting triangles */
  int64_t ndegenerate; /* degenerate triangles */
  int64_t tri[2];      /* first offending triangle(s), -1 if none */
  double where[3];     /* a point of the first problem, m */
} RemeshCheck;

/* Build the surface (closed, 2-manifold, outward) and look for self-intersections and degenerate
 * triangles.  Returns WEAR_OK with the counts in chk (the caller decides), or an error when the
 * triangles do not form a closed manifold surface. */
int cgal_check_surface(const RemeshSurf *in, RemeshCheck *chk, char *msg, size_t msglen);

typedef struct RemeshSurfOptions {
  double target;        /* target edge length, m */
  double feature_angle; /* deg: edges whose faces' normals differ by more are sharp */
  int iterations;       /* isotropic remeshing iterations */
  int protect;          /* 1: sharp edges and region boundaries split to <= target, then kept */
} RemeshSurfOptions;

typedef struct RemeshSurfReport {
  double feature_length_in, feature_length_out; /* total length of sharp + region edges, m */
  int64_t nfeature_edges_in, nfeature_edges_out;
  int64_t ndegenerate_out; /* degenerate triangles the remeshing left (the caller falls back) */
} RemeshSurfReport;

/* Isotropic remeshing with sharp edges and region boundaries constrained. */
int cgal_remesh_surface(const RemeshSurf *in, const RemeshSurfOptions *opt, RemeshSurf *out,
                        RemeshSurfReport *rep, char *msg, size_t msglen);

typedef struct RemeshVolOptions {
  double edge_size;      /* m, along protected feature curves */
  double facet_size;     /* m */
  double facet_distance; /* m */
  double facet_angle;    /* deg, lower bound */
  double cell_size;      /* m */
  double radius_edge;    /* cell radius-edge ratio bound (>= 2) */
  double feature_angle;  /* deg */
  double corner_angle;   /* deg: feature curves turning by more at a vertex keep it as a corner */
  int perturb, exude;
  uint32_t seed;
} RemeshVolOptions;

/* Mesh_3 tetrahedralisation of a closed surface with its sharp edges and region boundaries
 * protected; sequential and seeded.  Out: nodes, positive 4-node tets, the boundary triangles
 * with the region of the nearest input triangle. */
int cgal_tetrahedralise(const RemeshSurf *in, const RemeshVolOptions *opt, int64_t *nnodes,
                        double **xyz, int64_t *ntets, int64_t **tets, RemeshSurf *boundary,
                        char *msg, size_t msglen);

/* A graded size field (cgal_tetrahedralise_graded): the facet and cell sizes grow with the
 * distance d from the nearest protected feature curve, min(facet_size | cell_size, fine +
 * grading d), so the mesh is fine only near small features (a sweep's ribs). */
typedef struct RemeshGrading {
  double fine;    /* m, facet and cell size on the feature curves (> 0) */
  double grading; /* 1, growth of the size per metre away from the curves (> 0) */
} RemeshGrading;

/* cgal_tetrahedralise with the graded field; grading NULL: the scalar sizes of opt. */
int cgal_tetrahedralise_graded(const RemeshSurf *in, const RemeshVolOptions *opt,
                               const RemeshGrading *grading, int64_t *nnodes, double **xyz,
                               int64_t *ntets, int64_t **tets, RemeshSurf *boundary, char *msg,
                               size_t msglen);

/* What cgal_tetrahedralise_report did to the boundary nodes after Mesh_3 (the snap below). */
typedef struct RemeshVolReport {
  int64_t nsnapped; /* boundary nodes moved onto the input surface (and kept there) */
  int64_t nundone;  /* snaps undone: a tet at the node would have turned over */
  double max_snap;  /* largest move kept, m */
} RemeshVolReport;

/* cgal_tetrahedralise_graded that also reports the snap (rep may be NULL). */
int cgal_tetrahedralise_report(const RemeshSurf *in, const RemeshVolOptions *opt,
                               const RemeshGrading *grading, int64_t *nnodes, double **xyz,
                               int64_t *ntets, int64_t **tets, RemeshSurf *boundary,
                               RemeshVolReport *rep, char *msg, size_t msglen);

/* The snap of cgal_tetrahedralise on its own (tests drive it with hand-made meshes): every node
 * of the boundary triangles btris (nbtris x 3) off the surface's triangles by more than 0 and
 * less than tol (m) moves to its closest point on them; a move after which a tet of tets
 * (ntets x 4, positive) at a moved node is not positive is undone, repeated until every such
 * tet is positive (an undo can turn over a tet whose other node stays moved).  xyz is updated
 * in place.  REMESH_OK, or an error naming the bad argument. */
int remesh_snap_boundary_nodes(const RemeshSurf *surface, int64_t nbtris, const int64_t *btris,
                               int64_t nnodes, int64_t ntets, const int64_t *tets, double *xyz,
                               double tol, RemeshVolReport *rep, char *msg, size_t msglen);

/* Triangles of surface (a resampling of reference) whose normal points against the normal of
 * the reference triangle nearest their centroid: folded over onto a neighbour.  Nearly flat
 * triangles of either are not counted.  *nflipped, and where[] the first one's centroid (m).
 * REMESH_OK, or an error naming the bad argument. */
int remesh_count_flipped(const RemeshSurf *reference, const RemeshSurf *surface,
                         int64_t *nflipped, double where[3], char *msg, size_t msglen);

/* The boundary of a set of kept cells (cgal_tetrahedralise takes Mesh_3's kept cells as the
 * mesh): every face of exactly one cell, in cell order and face order, outward (the opposite
 * node on its inner side, by the exact orientation predicate), into *btris (malloc'ed,
 * *nbtris x 3).  Refused with REMESH_ERR_MESH and a message naming the count and a point:
 * a boundary face with a node marked in volume_node (a node Mesh_3 put inside the volume, so
 * the boundary would leave the input surface; not_surface, if >= 0, is how many boundary faces
 * are not Mesh_3's surface facets, for the message), or a boundary edge not in exactly two
 * boundary faces (cells meeting along an edge only: not a manifold solid). */
int remesh_kept_cells_boundary(int64_t nnodes, const double *xyz, const unsigned char *volume_node,
                               int64_t ncells, const int64_t *cells, int64_t not_surface,
                               int64_t *nbtris, int64_t **btris, char *msg, size_t msglen);

/* ---- conserve.c: plain C, the volume-conserving normal offset after a remesh ------------- */
typedef struct RemeshConserveReport {
  double volume_old, volume_new; /* enclosed by the old surface / by the corrected new one, m^3 */
  double volume_start;           /* enclosed by the new surface before the correction, m^3 */
  double max_offset;             /* the largest region offset (signed, outward +), m */
  int worst_region;              /* its region id, -1 if none */
  double free_area;              /* area of the triangles with a free node, m^2 */
  double uncorrected;            /* largest volume change of a region without free nodes, m^3 */
  int64_t nfree;                 /* free nodes moved */
  int iterations;                /* Newton steps taken */
} RemeshConserveReport;

/* Move the free nodes of the new surface (tris index xyz, nnodes entries; only nodes used by
 * tris move) along their normals, one offset per region, so that each region encloses the
 * volume it enclosed in old (see conserve.c).  Free: every triangle at the node in one region,
 * no edge at it sharper than feature_angle_deg.  Status REMESH_OK or REMESH_ERR_MEMORY. */
int remesh_conserve_volume(const RemeshSurf *old, int64_t nnodes, double *xyz, int64_t nt,
                           const int64_t *tris, const int32_t *region, double feature_angle_deg,
                           RemeshConserveReport *rep);

/* ---- transfer.c: plain C, an AABB tree over the old tets ---------------------------------- */
typedef struct RemeshLocator RemeshLocator;

/* nodes_per_tet 4 or 10 (values at 10-node tets are interpolated with the quadratic shape
 * functions). */
int remesh_locator_create(int64_t nnodes, const double *xyz, int64_t ntets, int nodes_per_tet,
                          const int64_t *tets, RemeshLocator **out);
void remesh_locator_destroy(RemeshLocator **loc);

/* Where point p lies: the tet and its barycentric coordinates.  A point outside every tet is
 * snapped to the nearest tet within snap (m): its coordinates clamped to the tet; *dist is then
 * the distance moved (0 inside).  Returns 0 found, 1 farther than snap. */
int remesh_locate(const RemeshLocator *loc, const double p[3], double snap, int64_t *tet,
                  double bary[4], double *dist);

/* Value of a node field (ncomp per node) at a located point. */
void remesh_interpolate(const RemeshLocator *loc, int64_t tet, const double bary[4],
                        const double *field, int ncomp, double *out);

#ifdef __cplusplus
}
#endif
#endif
