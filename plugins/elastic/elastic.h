/* Internal interfaces of the elasticity plugin: the finite-element kernels (fe_elastic.c), the
 * CHOLMOD solver (solver_cholmod.c), stress recovery (recovery.c) and the load and constraint
 * specifications (loads.c).  Nothing here is part of the public API. */
#ifndef WEAR_ELASTIC_H
#define WEAR_ELASTIC_H

#include <stddef.h>
#include <stdint.h>

#include "wear/plugin.h"

/* ---- finite elements (fe_elastic.c) ------------------------------------------------------- */
/* Lamé constants of (E, nu). */
void el_lame(double E, double nu, double *lambda, double *mu);

/* Element stiffness of a 4- or 10-node tet (npe), isoparametric, 1-point (P1) or 4-point (P2,
 * exact for straight-sided elements) rule.  x: npe x 3 node coordinates; K: (3 npe)^2,
 * row-major, dof 3*node + component.  Returns 0, or -1 when the Jacobian is not positive at a
 * quadrature point (an inverted or degenerate element). */
int el_stiffness(int npe, const double *x, double lambda, double mu, double *K);
/* Consistent nodal forces of a body force b (N/m^3): f (3 npe) += int N b dV. */
int el_body_force(int npe, const double *x, const double b[3], double *f);
/* Consistent nodal forces of a traction on a 3- or 6-node boundary triangle (nfn; corners then
 * midsides 01 12 20), outward normal by the right-hand rule.  traction: Pa, 3 components;
 * pressure: Pa (positive pushes into the body: t = -p n), added to the traction.  f: 3 nfn.
 * area (optional) receives the face area. */
void el_face_load(int nfn, const double *x, const double traction[3], double pressure,
                  double *f, double *area);
/* Sample points of an element for stress recovery: 1 (P1, centroid) or 4 (P2, the Gauss points
 * of the stiffness rule).  Writes the points (nsample x 3) and the stress there (nsample x 6,
 * Voigt xx yy zz xy yz zx); returns nsample.  u: 3 npe element displacements. */
int el_stress_samples(int npe, const double *x, const double *u, double lambda, double mu,
                      double *pts, double *sig);
/* Stress at a point given in barycentric coordinates (L1, L2, L3; L0 = 1 - sum). */
void el_stress_at(int npe, const double *x, const double *u, double lambda, double mu,
                  const double xi[3], double sig[6]);

/* ---- stresses (recovery.c) ---------------------------------------------------------------- */
double el_von_mises(const double s[6]);
/* Principal stresses, descending. */
void el_principal(const double s[6], double p[3]);
/* Superconvergent patch recovery (Zienkiewicz-Zhu) of element sample stresses to the vertex
 * nodes: for every vertex a linear polynomial is fitted by least squares to the samples of the
 * elements around it; midside nodes take the mean of their two vertices' polynomials.  A patch
 * too small for a linear fit falls back to the mean of the element values extrapolated to the
 * node.  out: nnodes x 6.  Returns WEAR_OK or WEAR_ERR_MEMORY. */
typedef struct ElMesh {
  int64_t nnodes, ntets;
  int npe;              /* 4 or 10 */
  const double *xyz;    /* nnodes x 3 */
  const int64_t *tets;  /* ntets x npe */
} ElMesh;
/* mode: 0 mean of the element values at the node, 1 linear patch fit (SPR), 2 quadratic patch
 * fit for P2 (linear for P1). */
int el_recover(const ElMesh *m, const double *u, const double *lambda, const double *mu,
               int mode, double *out);

/* ---- solver (solver_cholmod.c) ------------------------------------------------------------ */
typedef struct ElSolver ElSolver;
typedef struct ElTimes {
  double analyse_s, factor_s, solve_s;
  int64_t nnz_L;
  int ordering;         /* 0 natural/other, 1 AMD, 2 METIS */
} ElTimes;
/* ordering: "metis" or "amd". */
int el_solver_create(WearEffect *e, const char *ordering, ElSolver **out);
void el_solver_destroy(ElSolver **s);
/* Pattern of the upper triangle (CSC, n columns, rows sorted): the solver copies it and runs
 * the symbolic analysis (once per pattern). */
int el_solver_analyse(ElSolver *s, int64_t n, const int64_t *colptr, const int64_t *rows);
/* Numeric factorisation of the values (same layout as the pattern).  On failure names the
 * first failing column; col_node maps a column to a node id and col_comp to its component. */
int el_solver_factor(ElSolver *s, const double *values, const int64_t *col_node,
                     const int *col_comp);
/* x = A^-1 b, with the relative residual checked. */
int el_solver_solve(ElSolver *s, const double *b, double *x);
void el_solver_times(const ElSolver *s, ElTimes *t);

/* ---- loads and constraints (loads.c) ------------------------------------------------------ */
#define EL_MAX_SPECS 32
typedef struct ElDirichlet {
  int32_t region;
  int mask;             /* bit c: component c prescribed */
  int from_field;       /* bit c: value from the displacement_field at each node */
  int on_axis;          /* -1, or only the region's nodes with coordinate on_axis == on_value */
  double on_value;      /* m */
  double value[3];      /* m */
} ElDirichlet;
typedef struct ElTraction {
  int32_t region;
  double t[3];          /* Pa */
  double p;             /* Pa, pressure */
} ElTraction;
typedef struct ElZone {
  double lo[3], hi[3];  /* m */
  double E, nu, yield;  /* Pa, 1, Pa (yield 0: not set) */
} ElZone;
typedef struct ElSpec {
  ElDirichlet dir[EL_MAX_SPECS];
  int ndir;
  ElTraction trac[EL_MAX_SPECS];
  int ntrac;
  ElZone zone[EL_MAX_SPECS];
  int nzone;
  double body[3];       /* N/m^3 */
} ElSpec;
/* Parse and validate the string parameters against the mesh's regions. */
int el_spec_parse(WearEffect *e, const WearMesh *mesh, ElSpec *spec);
/* Check that the prescribed components hold every rigid-body motion of the body (nodes:
 * positions, cmask: per node bits of prescribed components, used: node in an element). */
int el_check_rigid(WearEffect *e, int64_t nnodes, const double *xyz, const unsigned char *cmask,
                   const unsigned char *used);

/* ---- forces from a surface field (surface_load.c) ---------------------------------------- */
typedef struct ElFaces {
  int64_t nfaces;
  const int64_t *face;  /* nfaces x 6: corners, midsides 01 12 20 (unused for nfn = 3) */
  int nfn;              /* 3 or 6 */
  const double *xyz;    /* finite-element node positions */
} ElFaces;
/* Add to fn (3 per finite-element node) the nodal loads of the per-triangle forces F (N, 3 per
 * triangle, world frame) of the surface: each applied at its triangle's reference centroid,
 * projected onto the nearest boundary face (within tol, m; farther is an error naming the
 * triangle and the distance), spread with the face's shape functions with the resultant and
 * the moment kept exactly; forces rotated back by the surface's rotation at time (s). */
int el_surface_loads(WearEffect *e, const char *field, WearSurface *surf, const double *F,
                     double time, double tol, const ElFaces *fc, double *fn);

#endif
