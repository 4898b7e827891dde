/* elastic: linear elasticity of the tool on the scene's tetrahedra (quadratic by default),
 * solved with CHOLMOD; displacement, stress, von Mises, principal stresses and a safety factor
 * against the local yield strength (from a hardness field through Pavlina & Van Tyne 2008, or a
 * yield parameter), the worst point recorded in a time series.
 *
 * Caching: the symbolic analysis is kept while the mesh topology and the constraints are
 * unchanged; the numeric factor while the node positions and materials are unchanged; a step
 * whose only change is the nodal force field costs one solve. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "elastic.h"

static const WearParamSpec params[] = {
  {"E", WEAR_PARAM_REAL, "Pa", 210e9, NULL, 0, 1e13, 1, 0, NULL,
   "Young's modulus of the body (steel 210e9)"},
  {"nu", WEAR_PARAM_REAL, "1", 0.3, NULL, -1, 0.5, 1, 1, NULL, "Poisson's ratio"},
  {"order", WEAR_PARAM_INT, "1", 2, NULL, 1, 2, 0, 0, NULL,
   "element order: 2 quadratic 10-node tets (a 4-node mesh is upgraded internally), 1 linear "
   "(stiff in bending, locks as nu -> 0.5)"},
  {"fixed", WEAR_PARAM_STRING, "", 0, "", 0, 0, 0, 0, NULL,
   "boundary regions clamped in all components, comma-separated"},
  {"displacement", WEAR_PARAM_STRING, "m", 0, "", 0, 0, 0, 0, NULL,
   "prescribed components per region: 'xmin: x=0; top: z=1e-4'"},
  {"displacement_field", WEAR_PARAM_STRING, "m", 0, "", 0, 0, 0, 0, NULL,
   "node field (3 components) read by displacement components given as 'x=field'"},
  {"traction", WEAR_PARAM_STRING, "Pa", 0, "", 0, 0, 0, 0, NULL,
   "surface loads per region: 'xmax: tx, ty, tz; inner: p=2e6' (p pushes into the body)"},
  {"body_force", WEAR_PARAM_STRING, "N/m^3", 0, "0, 0, 0", 0, 0, 0, 0, NULL,
   "force per volume bx, by, bz (gravity: rho g)"},
  {"force_field", WEAR_PARAM_STRING, "N", 0, "", 0, 0, 0, 0, NULL,
   "field of forces (3 components, N) on nodes, boundary faces or a surface's triangles (the "
   "DEM's contact_force on the tool), mapped onto the mesh conserving force and moment"},
  {"surface_tolerance", WEAR_PARAM_REAL, "m", 1e-4, NULL, 0, 1, 0, 0, NULL,
   "largest distance of a force_field surface triangle's centroid from the mesh boundary (in "
   "the reference frame; 1e-12 of the model's size is always allowed for round-off); farther "
   "is refused"},
  {"zones", WEAR_PARAM_STRING, "", 0, "", 0, 0, 0, 0, NULL,
   "material zones by box, elements with centroid inside: 'x0,y0,z0, x1,y1,z1: E=600e9, "
   "nu=0.22, yield=3e9; ...' (m, Pa, 1, Pa)"},
  {"modulus_field", WEAR_PARAM_STRING, "Pa", 0, "", 0, 0, 0, 0, NULL,
   "element field of Young's modulus overriding E and zones"},
  {"yield_strength", WEAR_PARAM_REAL, "Pa", 700e6, NULL, 0, 1e11, 1, 0, NULL,
   "yield strength where no hardness field is given (25CrMo4 QT: about 700e6)"},
  {"hardness_field", WEAR_PARAM_STRING, "HV", 0, "", 0, 0, 0, 0, NULL,
   "node or element field of Vickers hardness; yield = (-90.7 + 2.876 HV) MPa (Pavlina & Van "
   "Tyne 2008); empty: a field named 'hardness' is used when the scene has one"},
  {"aspect_warn", WEAR_PARAM_REAL, "1", 20, NULL, 1, 1e12, 0, 0, NULL,
   "warn when an element's aspect ratio (longest edge / (2 sqrt 6 inradius)) exceeds this"},
  {"ordering", WEAR_PARAM_STRING, "", 0, "metis", 0, 0, 0, 0, "metis|amd",
   "fill-reducing ordering of the Cholesky factorisation"},
  {"recovery", WEAR_PARAM_STRING, "", 0, "auto", 0, 0, 0, 0, "auto|spr|spr2|average",
   "stress to nodes: spr linear patch fit (Zienkiewicz-Zhu), spr2 quadratic fit for P2, average "
   "mean of the element values at the node; auto: spr for P2, average for P1 (docs/elastic.md)"},
  {"series", WEAR_PARAM_STRING, "", 0, "elastic", 0, 0, 0, 0, NULL,
   "time series receiving the worst point of each step"},
};

static const char *const requires[] = {"@force_field", "@modulus_field", "@hardness_field",
                                       "@displacement_field", NULL};
static const char *const provides[] = {"displacement", "stress", "von_mises",
                                       "principal_stress", "safety_factor", NULL};

static const int tet_edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

typedef struct ElasticState {
  ElSpec spec;
  ElSolver *solver;
  /* topology key of the cached analysis */
  uint64_t gen;
  int64_t key_nn, key_nt, key_ntri;
  uint64_t key_topo;
  uint64_t key_values; /* node positions + materials of the cached factor */
  int have_factor;
  /* finite-element mesh (a copy: upgraded to 10 nodes or reduced to 4) */
  int npe;
  int64_t nn, nt, nscene, ntri;
  double size;         /* largest extent of the mesh, m */
  double *xyz;
  int64_t *tets;
  int64_t *face;       /* ntri x 6: corners, midsides 01 12 20 (midsides -1 for P1) */
  int32_t *face_region;
  /* dofs */
  unsigned char *used, *cmask;
  double *uc;          /* 3 nn prescribed values */
  int64_t *freeid;     /* 3 nn -> column or -1 */
  int64_t nfree, *col_node;
  int *col_comp;
  int64_t *colptr, *rows;
  double *vals, *rhs0, *rhs, *sol;
  double *lam, *mu, *eyield; /* per element (eyield 0: none) */
  double *u, *sig;     /* 3 nn, 6 nn */
  double *fload;       /* 3 nn: nodal loads of the force field */
  double fres[6];      /* their resultant force (N) and moment about the origin (N m) */
  int warned_hardness;
  int64_t nanalyse, nfactor, nsolve;
} ElasticState;

static void free_fe(ElasticState *s) {
  free(s->xyz); free(s->tets); free(s->face); free(s->face_region); free(s->used);
  free(s->cmask); free(s->uc); free(s->freeid); free(s->col_node); free(s->col_comp);
  free(s->colptr); free(s->rows); free(s->vals); free(s->rhs0); free(s->rhs); free(s->sol);
  free(s->lam); free(s->mu); free(s->eyield); free(s->u); free(s->sig);
  free(s->fload);
  ElSolver *keep = s->solver;
  ElSpec spec = s->spec;
  int64_t na = s->nanalyse, nf = s->nfactor, ns = s->nsolve;
  int wh = s->warned_hardness;
  memset(s, 0, sizeof *s);
  s->solver = keep;
  s->spec = spec;
  s->nanalyse = na; s->nfactor = nf; s->nsolve = ns;
  s->warned_hardness = wh;
}

static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

/* The scene's field of that name, or NULL, without recording an error (absent is normal). */
static WearField *find_field(WearScene *scene, const char *name) {
  for (int i = 0; i < wear_scene_field_count(scene); i++) {
    WearField *f = wear_scene_field_at(scene, i);
    if (f && !strcmp(wear_field_name(f), name))
      return f;
  }
  return NULL;
}

static int oom(WearEffect *e, const char *what) {
  return wear_effect_error(e, WEAR_ERR_MEMORY, "out of memory for %s", what);
}

/* ---- finite-element mesh ------------------------------------------------------------------ */
typedef struct EdgeMid {
  int64_t a, b, mid;
} EdgeMid;

static int cmp_edge(const void *pa, const void *pb) {
  const EdgeMid *x = pa, *y = pb;
  if (x->a != y->a)
    return x->a < y->a ? -1 : 1;
  return (x->b > y->b) - (x->b < y->b);
}

static int64_t find_mid(const EdgeMid *edges, size_t n, int64_t a, int64_t b) {
  EdgeMid key = {a < b ? a : b, a < b ? b : a, 0};
  const EdgeMid *hit = bsearch(&key, edges, n, sizeof *edges, cmp_edge);
  return hit ? hit->mid : -1;
}

static int build_fe(WearEffect *e, ElasticState *s, WearMesh *mesh) {
  WearCtx *ctx = wear_effect_ctx(e);
  const int order = (int)wear_effect_int(e, "order");
  const int spt = wear_mesh_nodes_per_tet(mesh);
  const int64_t nn = wear_mesh_node_count(mesh), nt = wear_mesh_tet_count(mesh);
  const double *xyz = wear_mesh_nodes(mesh);
  const int64_t *tets = wear_mesh_tets(mesh);
  s->nscene = nn;
  s->npe = order == 2 ? 10 : 4;
  s->nt = nt;
  if (order == 2 && spt == 4) { /* upgrade a copy: midside nodes appended after the corners */
    WearMesh *q = NULL;
    int rc = wear_mesh_create(ctx, &q);
    if (!rc)
      rc = wear_mesh_set_nodes(q, nn, xyz);
    if (!rc)
      rc = wear_mesh_set_tets(q, nt, 4, tets);
    if (!rc)
      rc = wear_mesh_make_quadratic(q);
    if (rc) {
      wear_mesh_destroy(&q);
      return rc;
    }
    s->nn = wear_mesh_node_count(q);
    s->xyz = malloc((size_t)s->nn * 3 * sizeof *s->xyz);
    s->tets = malloc((size_t)(nt ? nt : 1) * 10 * sizeof *s->tets);
    if (s->xyz && s->tets) {
      memcpy(s->xyz, wear_mesh_nodes(q), (size_t)s->nn * 3 * sizeof *s->xyz);
      memcpy(s->tets, wear_mesh_tets(q), (size_t)nt * 10 * sizeof *s->tets);
    }
    wear_mesh_destroy(&q);
  } else {
    s->nn = nn;
    s->xyz = malloc((size_t)(nn ? nn : 1) * 3 * sizeof *s->xyz);
    s->tets = malloc((size_t)(nt ? nt : 1) * (size_t)s->npe * sizeof *s->tets);
    if (s->xyz && s->tets) {
      memcpy(s->xyz, xyz, (size_t)nn * 3 * sizeof *s->xyz);
      for (int64_t t = 0; t < nt; t++)
        memcpy(s->tets + t * s->npe, tets + t * spt, (size_t)s->npe * sizeof *s->tets);
    }
  }
  if (!s->xyz || !s->tets)
    return oom(e, "the finite-element mesh");
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int64_t v = 0; v < s->nn; v++)
    for (int d = 0; d < 3; d++) {
      lo[d] = fmin(lo[d], s->xyz[3 * v + d]);
      hi[d] = fmax(hi[d], s->xyz[3 * v + d]);
    }
  s->size = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
  /* Boundary faces with their midside nodes (from the element edges). */
  s->ntri = wear_mesh_tri_count(mesh);
  s->face = malloc((size_t)(s->ntri ? s->ntri : 1) * 6 * sizeof *s->face);
  s->face_region = malloc((size_t)(s->ntri ? s->ntri : 1) * sizeof *s->face_region);
  if (!s->face || !s->face_region)
    return oom(e, "the boundary faces");
  const int64_t *tris = wear_mesh_tris(mesh);
  const int32_t *reg = wear_mesh_tri_regions(mesh);
  EdgeMid *edges = NULL;
  size_t ne = (size_t)nt * 6;
  if (s->npe == 10) {
    edges = malloc((ne ? ne : 1) * sizeof *edges);
    if (!edges)
      return oom(e, "the edge table");
    for (size_t k = 0; k < ne; k++) {
      const int64_t *tet = s->tets + (k / 6) * 10;
      int64_t a = tet[tet_edges[k % 6][0]], b = tet[tet_edges[k % 6][1]];
      edges[k] = (EdgeMid){a < b ? a : b, a < b ? b : a, tet[4 + k % 6]};
    }
    qsort(edges, ne, sizeof *edges, cmp_edge);
  }
  for (int64_t f = 0; f < s->ntri; f++) {
    int64_t *fn = s->face + 6 * f;
    for (int c = 0; c < 3; c++)
      fn[c] = tris[3 * f + c];
    for (int k = 0; k < 3; k++)
      fn[3 + k] = edges ? find_mid(edges, ne, fn[k], fn[(k + 1) % 3]) : -1;
    s->face_region[f] = reg ? reg[f] : 0;
    if (edges && (fn[3] < 0 || fn[4] < 0 || fn[5] < 0)) {
      free(edges);
      return wear_effect_error(e, WEAR_ERR_MESH,
                               "boundary triangle %lld (nodes %lld %lld %lld) is not a face of "
                               "any tetrahedron",
                               (long long)f, (long long)fn[0], (long long)fn[1],
                               (long long)fn[2]);
    }
  }
  free(edges);
  return WEAR_OK;
}

/* ---- degrees of freedom and the matrix pattern ---------------------------------------------- */
/* A constraint with a node filter '[z=0]' holds only the nodes on that plane (tolerance 1e-9 of
 * the model's size). */
static int on_filter(const ElasticState *s, const ElDirichlet *d, int64_t v) {
  if (d->on_axis < 0)
    return 1;
  return fabs(s->xyz[3 * v + d->on_axis] - d->on_value) <= 1e-9 * s->size;
}

static int build_dofs(WearEffect *e, ElasticState *s) {
  const int64_t nn = s->nn;
  s->used = calloc((size_t)nn, 1);
  s->cmask = calloc((size_t)nn, 1);
  s->uc = calloc((size_t)nn * 3, sizeof *s->uc);
  s->freeid = malloc((size_t)nn * 3 * sizeof *s->freeid);
  if (!s->used || !s->cmask || !s->uc || !s->freeid)
    return oom(e, "the degrees of freedom");
  for (int64_t k = 0; k < s->nt * s->npe; k++)
    s->used[s->tets[k]] = 1;
  const int nfn = s->npe == 10 ? 6 : 3;
  for (int i = 0; i < s->spec.ndir; i++) {
    const ElDirichlet *d = &s->spec.dir[i];
    for (int64_t f = 0; f < s->ntri; f++) {
      if (s->face_region[f] != d->region)
        continue;
      for (int k = 0; k < nfn; k++) {
        int64_t v = s->face[6 * f + k];
        if (on_filter(s, d, v))
          s->cmask[v] |= (unsigned char)d->mask;
      }
    }
  }
  int rc = el_check_rigid(e, nn, s->xyz, s->cmask, s->used);
  if (rc)
    return rc;
  s->nfree = 0;
  for (int64_t v = 0; v < nn; v++)
    for (int c = 0; c < 3; c++)
      s->freeid[3 * v + c] = s->used[v] && !(s->cmask[v] & (1 << c)) ? s->nfree++ : -1;
  s->col_node = malloc((size_t)(s->nfree ? s->nfree : 1) * sizeof *s->col_node);
  s->col_comp = malloc((size_t)(s->nfree ? s->nfree : 1) * sizeof *s->col_comp);
  if (!s->col_node || !s->col_comp)
    return oom(e, "the degrees of freedom");
  for (int64_t v = 0; v < nn; v++)
    for (int c = 0; c < 3; c++)
      if (s->freeid[3 * v + c] >= 0) {
        s->col_node[s->freeid[3 * v + c]] = v;
        s->col_comp[s->freeid[3 * v + c]] = c;
      }
  return WEAR_OK;
}

static int cmp_i64(const void *a, const void *b) {
  int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
  return (x > y) - (x < y);
}

/* Upper-triangle CSC pattern: column (v, c) holds the free dofs (w, d) <= it of the nodes w
 * sharing an element with v. */
static int build_pattern(WearEffect *e, ElasticState *s) {
  const int64_t nn = s->nn, nt = s->nt;
  const int npe = s->npe;
  int64_t *ns = calloc((size_t)nn + 1, sizeof *ns);
  int64_t *nel = malloc((size_t)(nt ? nt : 1) * (size_t)npe * sizeof *nel);
  int64_t *fill = calloc((size_t)nn, sizeof *fill);
  int64_t *buf = malloc((size_t)(nt ? nt : 1) * (size_t)npe * sizeof *buf);
  int64_t *adjs = calloc((size_t)nn + 1, sizeof *adjs);
  int rc = WEAR_OK;
  int64_t *adj = NULL;
  if (!ns || !nel || !fill || !buf || !adjs) {
    rc = oom(e, "the matrix pattern");
    goto out;
  }
  for (int64_t k = 0; k < nt * npe; k++)
    ns[s->tets[k] + 1]++;
  for (int64_t v = 0; v < nn; v++)
    ns[v + 1] += ns[v];
  for (int64_t t = 0; t < nt; t++)
    for (int k = 0; k < npe; k++) {
      int64_t v = s->tets[t * npe + k];
      nel[ns[v] + fill[v]++] = t;
    }
  /* node adjacency, two passes over a scratch buffer */
  for (int pass = 0; pass < 2; pass++) {
    for (int64_t v = 0; v < nn; v++) {
      int64_t m = 0;
      for (int64_t a = ns[v]; a < ns[v + 1]; a++)
        for (int k = 0; k < npe; k++)
          buf[m++] = s->tets[nel[a] * npe + k];
      qsort(buf, (size_t)m, sizeof *buf, cmp_i64);
      int64_t u = 0;
      for (int64_t i = 0; i < m; i++)
        if (i == 0 || buf[i] != buf[i - 1]) {
          if (pass)
            adj[adjs[v] + u] = buf[i];
          u++;
        }
      if (!pass)
        adjs[v + 1] = u;
    }
    if (!pass) {
      for (int64_t v = 0; v < nn; v++)
        adjs[v + 1] += adjs[v];
      adj = malloc((size_t)(adjs[nn] ? adjs[nn] : 1) * sizeof *adj);
      if (!adj) {
        rc = oom(e, "the node adjacency");
        goto out;
      }
    }
  }
  s->colptr = calloc((size_t)s->nfree + 1, sizeof *s->colptr);
  if (!s->colptr) {
    rc = oom(e, "the matrix pattern");
    goto out;
  }
  for (int pass = 0; pass < 2; pass++) {
    int64_t nz = 0;
    for (int64_t v = 0; v < nn; v++)
      for (int c = 0; c < 3; c++) {
        int64_t J = s->freeid[3 * v + c];
        if (J < 0)
          continue;
        for (int64_t a = adjs[v]; a < adjs[v + 1]; a++)
          for (int d = 0; d < 3; d++) {
            int64_t I = s->freeid[3 * adj[a] + d];
            if (I >= 0 && I <= J) {
              if (pass)
                s->rows[nz] = I;
              nz++;
            }
          }
        if (!pass)
          s->colptr[J + 1] = nz;
      }
    if (!pass) {
      s->rows = malloc((size_t)(nz ? nz : 1) * sizeof *s->rows);
      s->vals = malloc((size_t)(nz ? nz : 1) * sizeof *s->vals);
      if (!s->rows || !s->vals) {
        rc = oom(e, "the stiffness matrix");
        goto out;
      }
    }
  }
out:
  free(ns); free(nel); free(fill); free(buf); free(adjs); free(adj);
  return rc;
}

/* ---- materials and assembly ------------------------------------------------------------- */
static void elem_x(const ElasticState *s, int64_t t, double *x) {
  for (int k = 0; k < s->npe; k++)
    memcpy(x + 3 * k, s->xyz + 3 * s->tets[t * s->npe + k], 3 * sizeof *x);
}

static int materials(WearEffect *e, ElasticState *s, WearScene *scene) {
  const double E0 = wear_effect_real(e, "E"), nu0 = wear_effect_real(e, "nu");
  s->lam = malloc((size_t)(s->nt ? s->nt : 1) * sizeof *s->lam);
  s->mu = malloc((size_t)(s->nt ? s->nt : 1) * sizeof *s->mu);
  s->eyield = calloc((size_t)(s->nt ? s->nt : 1), sizeof *s->eyield);
  if (!s->lam || !s->mu || !s->eyield)
    return oom(e, "the element materials");
  const double *Ef = NULL;
  const char *mf = wear_effect_string(e, "modulus_field");
  if (mf[0]) {
    WearField *f;
    if (wear_scene_field(scene, mf, &f))
      return wear_effect_error(e, WEAR_ERR_KEY, "modulus_field = '%s': no such field", mf);
    if (wear_field_location(f) != WEAR_LOC_ELEMENT || wear_field_ncomp(f) != 1 ||
        wear_field_count(f) != s->nt)
      return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                               "modulus_field = '%s': must be an element field with 1 "
                               "component (Pa), got %s with %d",
                               mf, wear_location_name(wear_field_location(f)),
                               wear_field_ncomp(f));
    Ef = wear_field_data(f);
  }
  double numax = -1;
  for (int64_t t = 0; t < s->nt; t++) {
    double x[30], c[3] = {0};
    elem_x(s, t, x);
    for (int k = 0; k < 4; k++)
      for (int d = 0; d < 3; d++)
        c[d] += 0.25 * x[3 * k + d];
    double E = E0, nu = nu0;
    for (int z = 0; z < s->spec.nzone; z++) {
      const ElZone *zn = &s->spec.zone[z];
      if (c[0] >= zn->lo[0] && c[0] <= zn->hi[0] && c[1] >= zn->lo[1] && c[1] <= zn->hi[1] &&
          c[2] >= zn->lo[2] && c[2] <= zn->hi[2]) {
        E = zn->E;
        nu = zn->nu;
        s->eyield[t] = zn->yield;
      }
    }
    if (Ef) {
      E = Ef[t];
      if (!(E > 0 && E <= 1e13))
        return wear_effect_error(e, WEAR_ERR_RANGE,
                                 "modulus_field '%s': element %lld has E = %g Pa, out of range: "
                                 "allowed (0, 1e+13] Pa",
                                 mf, (long long)t, E);
    }
    el_lame(E, nu, &s->lam[t], &s->mu[t]);
    numax = fmax(numax, nu);
  }
  if (s->npe == 4 && numax > 0.45)
    wear_effect_log(e, WEAR_LOG_WARNING,
                    "order = 1 with nu = %g: linear tetrahedra lock as nu -> 0.5 (volumetric "
                    "locking), displacements and stresses come out too small; use order = 2",
                    numax);
  return WEAR_OK;
}

static int64_t find_pos(const ElasticState *s, int64_t I, int64_t J) {
  int64_t lo = s->colptr[J], hi = s->colptr[J + 1] - 1;
  while (lo <= hi) {
    int64_t mid = (lo + hi) / 2;
    if (s->rows[mid] == I)
      return mid;
    if (s->rows[mid] < I)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return -1;
}

/* Add the load f on nodes (ids) to the right-hand side. */
static void add_load(ElasticState *s, double *rhs, int n, const int64_t *ids, const double *f) {
  for (int k = 0; k < n; k++)
    for (int c = 0; c < 3; c++) {
      int64_t I = s->freeid[3 * ids[k] + c];
      if (I >= 0)
        rhs[I] += f[3 * k + c];
    }
}

/* Values of the prescribed components: constants, or the displacement_field at the node (a
 * midside node added by the internal upgrade takes the mean of its edge's ends). */
static int prescribed(WearEffect *e, ElasticState *s, WearScene *scene) {
  const double *D = NULL;
  int need = 0;
  for (int i = 0; i < s->spec.ndir; i++)
    need |= s->spec.dir[i].from_field;
  if (need) {
    const char *name = wear_effect_string(e, "displacement_field");
    WearField *f;
    if (wear_scene_field(scene, name, &f))
      return wear_effect_error(e, WEAR_ERR_KEY, "displacement_field = '%s': no such field",
                               name);
    if (wear_field_location(f) != WEAR_LOC_NODE || wear_field_ncomp(f) != 3 ||
        wear_field_count(f) != s->nscene)
      return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                               "displacement_field = '%s': must be a node field with 3 "
                               "components (m)",
                               name);
    D = wear_field_data(f);
  }
  double *full = NULL;
  if (D && s->nn > s->nscene) {
    full = malloc((size_t)s->nn * 3 * sizeof *full);
    if (!full)
      return oom(e, "the prescribed displacements");
    memcpy(full, D, (size_t)s->nscene * 3 * sizeof *full);
    for (int64_t t = 0; t < s->nt; t++)
      for (int k = 0; k < 6; k++) {
        int64_t m = s->tets[10 * t + 4 + k], a = s->tets[10 * t + tet_edges[k][0]],
                b = s->tets[10 * t + tet_edges[k][1]];
        if (m >= s->nscene)
          for (int c = 0; c < 3; c++)
            full[3 * m + c] = 0.5 * (D[3 * a + c] + D[3 * b + c]);
      }
    D = full;
  }
  memset(s->uc, 0, (size_t)s->nn * 3 * sizeof *s->uc);
  const int nfn = s->npe == 10 ? 6 : 3;
  for (int i = 0; i < s->spec.ndir; i++) {
    const ElDirichlet *d = &s->spec.dir[i];
    for (int64_t f = 0; f < s->ntri; f++) {
      if (s->face_region[f] != d->region)
        continue;
      for (int k = 0; k < nfn; k++) {
        int64_t v = s->face[6 * f + k];
        if (!on_filter(s, d, v))
          continue;
        for (int c = 0; c < 3; c++)
          if (d->mask & (1 << c))
            s->uc[3 * v + c] = d->from_field & (1 << c) ? D[3 * v + c] : d->value[c];
      }
    }
  }
  free(full);
  return WEAR_OK;
}

/* Stiffness values, the lifting of prescribed displacements and the fixed loads (body force,
 * tractions): everything that depends on geometry and material. */
static int assemble(WearEffect *e, ElasticState *s) {
  const int npe = s->npe, n3 = 3 * npe;
  memset(s->vals, 0, (size_t)s->colptr[s->nfree] * sizeof *s->vals);
  free(s->rhs0);
  free(s->rhs);
  free(s->sol);
  size_t nf = (size_t)(s->nfree ? s->nfree : 1);
  s->rhs0 = calloc(nf, sizeof *s->rhs0);
  s->rhs = calloc(nf, sizeof *s->rhs);
  s->sol = calloc(nf, sizeof *s->sol);
  if (!s->rhs0 || !s->rhs || !s->sol)
    return oom(e, "the load vector");
  double K[900], x[30];
  for (int64_t t = 0; t < s->nt; t++) {
    const int64_t *tet = s->tets + t * npe;
    elem_x(s, t, x);
    if (el_stiffness(npe, x, s->lam[t], s->mu[t], K))
      return wear_effect_error(e, WEAR_ERR_MESH,
                               "element %lld (nodes %lld %lld %lld %lld) is inverted or "
                               "degenerate: its Jacobian is not positive",
                               (long long)t, (long long)tet[0], (long long)tet[1],
                               (long long)tet[2], (long long)tet[3]);
    for (int i = 0; i < n3; i++) {
      int64_t I = s->freeid[3 * tet[i / 3] + i % 3];
      if (I < 0)
        continue;
      for (int j = 0; j < n3; j++) {
        int64_t gj = 3 * tet[j / 3] + j % 3, J = s->freeid[gj];
        if (J >= 0) {
          if (I <= J)
            s->vals[find_pos(s, I, J)] += K[i * n3 + j];
        } else if (s->uc[gj] != 0) {
          s->rhs0[I] -= K[i * n3 + j] * s->uc[gj];
        }
      }
    }
    const double *b = s->spec.body;
    if (b[0] != 0 || b[1] != 0 || b[2] != 0) {
      double f[30] = {0};
      el_body_force(npe, x, b, f);
      add_load(s, s->rhs0, npe, tet, f);
    }
  }
  const int nfn = npe == 10 ? 6 : 3;
  for (int i = 0; i < s->spec.ntrac; i++) {
    const ElTraction *tr = &s->spec.trac[i];
    for (int64_t f = 0; f < s->ntri; f++) {
      if (s->face_region[f] != tr->region)
        continue;
      double fx[18], ff[18] = {0};
      for (int k = 0; k < nfn; k++)
        memcpy(fx + 3 * k, s->xyz + 3 * s->face[6 * f + k], 3 * sizeof *fx);
      el_face_load(nfn, fx, tr->t, tr->p, ff, NULL);
      add_load(s, s->rhs0, nfn, s->face + 6 * f, ff);
    }
  }
  return WEAR_OK;
}

/* The scene's time: the furthest clock of its time effects (what the DEM has simulated), at
 * which a rotating surface's forces are turned back into its reference frame. */
static double scene_time(WearScene *scene) {
  double t;
  wear_scene_clock(scene, WEAR_CLOCK_TIME, &t);
  return t;
}

/* Nodal loads of the force field into s->fload (3 per finite-element node): a node field as
 * given, a face field as the uniform traction F / area of each face, a surface field mapped onto
 * the boundary faces (surface_load.c). */
static int field_loads(WearEffect *e, ElasticState *s, WearScene *scene, const char *name) {
  WearField *f;
  if (wear_scene_field(scene, name, &f))
    return wear_effect_error(e, WEAR_ERR_KEY, "force_field = '%s': no such field", name);
  const double *F = wear_field_data(f);
  int loc = wear_field_location(f);
  if (wear_field_ncomp(f) != 3)
    return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                             "force_field = '%s': needs 3 components (N), has %d", name,
                             wear_field_ncomp(f));
  const int nfn = s->npe == 10 ? 6 : 3;
  if (loc == WEAR_LOC_NODE && wear_field_count(f) == s->nscene) {
    for (int64_t v = 0; v < s->nscene; v++)
      for (int c = 0; c < 3; c++)
        s->fload[3 * v + c] += F[3 * v + c];
    /* order 1 on a 10-node mesh: a midside node's force goes half to each end of its edge
     * (once per edge: the first tet that holds it) */
    WearMesh *mesh = wear_scene_mesh(scene);
    if (s->npe == 4 && wear_mesh_nodes_per_tet(mesh) == 10) {
      unsigned char *done = calloc((size_t)s->nscene, 1);
      if (!done)
        return oom(e, "the nodal forces");
      const int64_t *st = wear_mesh_tets(mesh);
      for (int64_t t = 0; t < s->nt; t++)
        for (int k = 0; k < 6; k++) {
          int64_t m = st[10 * t + 4 + k];
          if (done[m])
            continue;
          done[m] = 1;
          int64_t a = st[10 * t + tet_edges[k][0]], b = st[10 * t + tet_edges[k][1]];
          for (int c = 0; c < 3; c++) { /* moved off the midside node, which has no dofs */
            s->fload[3 * a + c] += 0.5 * F[3 * m + c];
            s->fload[3 * b + c] += 0.5 * F[3 * m + c];
            s->fload[3 * m + c] = 0;
          }
        }
      free(done);
    }
    return WEAR_OK;
  }
  if (loc == WEAR_LOC_FACE && wear_field_count(f) == s->ntri) {
    /* a face's force spread as the uniform traction F / area (consistent nodal loads) */
    for (int64_t t = 0; t < s->ntri; t++) {
      double fx[18], ff[18] = {0}, area, unit[3] = {0, 0, 0};
      for (int k = 0; k < nfn; k++)
        memcpy(fx + 3 * k, s->xyz + 3 * s->face[6 * t + k], 3 * sizeof *fx);
      el_face_load(nfn, fx, unit, 0, ff, &area);
      if (!(area > 0))
        continue;
      double tr[3] = {F[3 * t] / area, F[3 * t + 1] / area, F[3 * t + 2] / area};
      memset(ff, 0, sizeof ff);
      el_face_load(nfn, fx, tr, 0, ff, NULL);
      for (int k = 0; k < nfn; k++)
        for (int c = 0; c < 3; c++)
          s->fload[3 * s->face[6 * t + k] + c] += ff[3 * k + c];
    }
    return WEAR_OK;
  }
  if (loc == WEAR_LOC_SURFACE) {
    WearSurface *surf = NULL;
    const char *sname = wear_field_surface(f);
    if (!sname || wear_scene_surface(scene, sname, &surf))
      return wear_effect_error(e, WEAR_ERR_KEY,
                               "force_field = '%s': its surface '%s' is not in the scene", name,
                               sname ? sname : "(none)");
    if (wear_field_count(f) != wear_surface_tri_count(surf))
      return wear_effect_error(e, WEAR_ERR_STATE,
                               "force_field = '%s': %lld entries for the %lld triangles of "
                               "surface '%s'",
                               name, (long long)wear_field_count(f),
                               (long long)wear_surface_tri_count(surf), sname);
    ElFaces fc = {s->ntri, s->face, nfn, s->xyz};
    return el_surface_loads(e, name, surf, F, scene_time(scene),
                            wear_effect_real(e, "surface_tolerance"), &fc, s->fload);
  }
  return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                           "force_field = '%s': must live on the mesh nodes, its boundary faces "
                           "or a surface (it is a %s field of %lld entries; the mesh has %lld "
                           "nodes and %lld boundary faces)",
                           name, wear_location_name(loc), (long long)wear_field_count(f),
                           (long long)s->nscene, (long long)s->ntri);
}

/* Loads that may change every step: the force field, with its resultant force and moment
 * about the origin (s->fres) as the nodal loads carry them. */
static int step_loads(WearEffect *e, ElasticState *s, WearScene *scene) {
  memcpy(s->rhs, s->rhs0, (size_t)s->nfree * sizeof *s->rhs);
  memset(s->fres, 0, sizeof s->fres);
  const char *name = wear_effect_string(e, "force_field");
  if (!name[0])
    return WEAR_OK;
  free(s->fload);
  s->fload = calloc((size_t)s->nn * 3, sizeof *s->fload);
  if (!s->fload)
    return oom(e, "the nodal forces");
  int rc = field_loads(e, s, scene, name);
  if (rc)
    return rc;
  for (int64_t v = 0; v < s->nn; v++) {
    const double *x = s->xyz + 3 * v, *fv = s->fload + 3 * v;
    if (fv[0] == 0 && fv[1] == 0 && fv[2] == 0)
      continue;
    add_load(s, s->rhs, 1, &v, fv);
    s->fres[0] += fv[0];
    s->fres[1] += fv[1];
    s->fres[2] += fv[2];
    s->fres[3] += x[1] * fv[2] - x[2] * fv[1];
    s->fres[4] += x[2] * fv[0] - x[0] * fv[2];
    s->fres[5] += x[0] * fv[1] - x[1] * fv[0];
  }
  return WEAR_OK;
}

/* ---- results -------------------------------------------------------------------------------- */
/* Yield strength per scene node, Pa. */
static int node_yield(WearEffect *e, ElasticState *s, WearScene *scene, double *sy) {
  const char *hname = wear_effect_string(e, "hardness_field");
  WearField *hf = NULL;
  if (hname[0]) {
    if (wear_scene_field(scene, hname, &hf))
      return wear_effect_error(e, WEAR_ERR_KEY, "hardness_field = '%s': no such field", hname);
  } else if ((hf = find_field(scene, "hardness")) != NULL) {
    hname = "hardness";
    if (!s->warned_hardness++)
      wear_effect_log(e, WEAR_LOG_INFO,
                      "yield strength from the scene's 'hardness' field (Pavlina & Van Tyne)");
  }
  const double y0 = wear_effect_real(e, "yield_strength");
  /* element -> node over the scene mesh, whose nodes the fields live on */
  WearMesh *smesh = wear_scene_mesh(scene);
  const int snpt = wear_mesh_nodes_per_tet(smesh);
  const int64_t *stets = wear_mesh_tets(smesh);
  for (int64_t v = 0; v < s->nscene; v++)
    sy[v] = y0;
  if (hf) {
    int loc = wear_field_location(hf);
    int64_t cnt = wear_field_count(hf);
    if (wear_field_ncomp(hf) != 1 ||
        !((loc == WEAR_LOC_NODE && cnt == s->nscene) || (loc == WEAR_LOC_ELEMENT && cnt == s->nt)))
      return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                               "hardness_field = '%s': must be a node or element field with 1 "
                               "component (HV)",
                               hname);
    const double *H = wear_field_data(hf);
    for (int64_t i = 0; i < cnt; i++)
      if (!(H[i] > 90.7 / 2.876 && H[i] <= 1200))
        return wear_effect_error(e, WEAR_ERR_RANGE,
                                 "hardness_field '%s': %s %lld has %g HV, out of range: allowed "
                                 "(31.5, 1200] HV (Pavlina & Van Tyne: yield = -90.7 + 2.876 HV "
                                 "MPa must be positive)",
                                 hname, wear_location_name(loc), (long long)i, H[i]);
    if (loc == WEAR_LOC_NODE) {
      for (int64_t v = 0; v < s->nscene; v++)
        sy[v] = (-90.7 + 2.876 * H[v]) * 1e6;
    } else {
      for (int64_t v = 0; v < s->nscene; v++)
        sy[v] = INFINITY;
      for (int64_t t = 0; t < s->nt; t++)
        for (int k = 0; k < snpt; k++) {
          int64_t v = stets[t * snpt + k];
          sy[v] = fmin(sy[v], (-90.7 + 2.876 * H[t]) * 1e6);
        }
    }
  }
  /* zones with their own yield strength: a node takes the weakest element around it */
  int any = 0;
  for (int z = 0; z < s->spec.nzone; z++)
    any |= s->spec.zone[z].yield > 0;
  if (any) {
    double *base = malloc((size_t)(s->nscene ? s->nscene : 1) * sizeof *base);
    if (!base)
      return oom(e, "the yield strengths");
    memcpy(base, sy, (size_t)s->nscene * sizeof *base);
    for (int64_t v = 0; v < s->nscene; v++)
      sy[v] = INFINITY;
    for (int64_t t = 0; t < s->nt; t++)
      for (int k = 0; k < snpt; k++) {
        int64_t v = stets[t * snpt + k];
        sy[v] = fmin(sy[v], s->eyield[t] > 0 ? s->eyield[t] : base[v]);
      }
    for (int64_t v = 0; v < s->nscene; v++)
      if (isinf(sy[v]))
        sy[v] = base[v];
    free(base);
  }
  return WEAR_OK;
}

static int write_results(WearEffect *e, ElasticState *s, WearScene *scene) {
  WearField *fu, *fs, *fv, *fp, *fsf;
  int rc;
  if ((rc = wear_scene_field(scene, "displacement", &fu)) ||
      (rc = wear_scene_field(scene, "stress", &fs)) ||
      (rc = wear_scene_field(scene, "von_mises", &fv)) ||
      (rc = wear_scene_field(scene, "principal_stress", &fp)) ||
      (rc = wear_scene_field(scene, "safety_factor", &fsf)))
    return rc;
  const int64_t n = s->nscene;
  if (wear_field_count(fu) != n)
    return wear_effect_error(e, WEAR_ERR_STATE, "the displacement field has %lld entries, the "
                             "mesh %lld nodes", (long long)wear_field_count(fu), (long long)n);
  double *U = wear_field_data(fu), *S = wear_field_data(fs), *V = wear_field_data(fv);
  double *P = wear_field_data(fp), *SF = wear_field_data(fsf);
  memcpy(U, s->u, (size_t)n * 3 * sizeof *U);
  memcpy(S, s->sig, (size_t)n * 6 * sizeof *S);
  /* order 1 on a 10-node mesh: midside nodes interpolate their edge */
  if (s->npe == 4 && n == s->nn) {
    WearMesh *mesh = wear_scene_mesh(scene);
    if (wear_mesh_nodes_per_tet(mesh) == 10) {
      const int64_t *st = wear_mesh_tets(mesh);
      for (int64_t t = 0; t < s->nt; t++)
        for (int k = 0; k < 6; k++) {
          int64_t m = st[10 * t + 4 + k], a = st[10 * t + tet_edges[k][0]],
                  b = st[10 * t + tet_edges[k][1]];
          for (int c = 0; c < 3; c++)
            U[3 * m + c] = 0.5 * (s->u[3 * a + c] + s->u[3 * b + c]);
          for (int c = 0; c < 6; c++)
            S[6 * m + c] = 0.5 * (s->sig[6 * a + c] + s->sig[6 * b + c]);
        }
    }
  }
  double *sy = malloc((size_t)(n ? n : 1) * sizeof *sy);
  if (!sy)
    return oom(e, "the yield strengths");
  rc = node_yield(e, s, scene, sy);
  if (rc) {
    free(sy);
    return rc;
  }
  int64_t worst = -1, vmax_at = -1;
  double umax = 0;
  for (int64_t v = 0; v < n; v++) {
    V[v] = el_von_mises(S + 6 * v);
    el_principal(S + 6 * v, P + 3 * v);
    SF[v] = V[v] > sy[v] * 1e-6 ? sy[v] / V[v] : 1e6;
    if (worst < 0 || SF[v] < SF[worst])
      worst = v;
    if (vmax_at < 0 || V[v] > V[vmax_at])
      vmax_at = v;
    umax = fmax(umax, sqrt(U[3 * v] * U[3 * v] + U[3 * v + 1] * U[3 * v + 1] +
                           U[3 * v + 2] * U[3 * v + 2]));
  }
  free(sy);
  if (worst < 0)
    return WEAR_OK;
  ElTimes tm;
  el_solver_times(s->solver, &tm);
  const double *xw = s->xyz + 3 * worst;
  double row[19] = {SF[worst], xw[0], xw[1], xw[2], V[worst], (double)worst, V[vmax_at], umax,
                    (double)s->nfree, tm.analyse_s, tm.factor_s, tm.solve_s, (double)tm.nnz_L,
                    s->fres[0], s->fres[1], s->fres[2], s->fres[3], s->fres[4], s->fres[5]};
  return wear_scene_series_append(
      scene, wear_effect_string(e, "series"),
      "min_safety_factor[1],x[m],y[m],z[m],von_mises_at_min[Pa],node[1],max_von_mises[Pa],"
      "max_displacement[m],dofs[1],analyse_time[s],factor_time[s],solve_time[s],nnz_L[1],"
      "field_force_x[N],field_force_y[N],field_force_z[N],field_moment_x[N m],"
      "field_moment_y[N m],field_moment_z[N m]",
      19, row);
}

/* ---- entry points ------------------------------------------------------------------------ */
static int elastic_create(WearEffect *e, void **state) {
  ElasticState *s = calloc(1, sizeof *s);
  if (!s)
    return oom(e, "the elastic state");
  int rc = el_solver_create(e, wear_effect_string(e, "ordering"), &s->solver);
  if (rc) {
    free(s);
    return rc;
  }
  *state = s;
  return WEAR_OK;
}

static void elastic_destroy(void *state) {
  ElasticState *s = state;
  if (!s)
    return;
  free_fe(s);
  el_solver_destroy(&s->solver);
  free(s);
}

static int elastic_setup(WearEffect *e, void *state, WearScene *scene) {
  ElasticState *s = state;
  WearMesh *mesh = wear_scene_mesh(scene);
  if (!mesh || wear_mesh_tet_count(mesh) == 0)
    return wear_effect_error(e, WEAR_ERR_STATE, "the scene has no tetrahedral mesh to analyse");
  int rc = el_spec_parse(e, mesh, &s->spec);
  if (rc)
    return rc;
  static const struct { const char *name, *unit; int ncomp; } out[] = {
    {"displacement", "m", 3}, {"stress", "Pa", 6}, {"von_mises", "Pa", 1},
    {"principal_stress", "Pa", 3}, {"safety_factor", "1", 1}};
  for (size_t i = 0; i < sizeof out / sizeof out[0]; i++) {
    WearField *f;
    if ((rc = wear_scene_add_field(scene, out[i].name, out[i].unit, WEAR_LOC_NODE,
                                   out[i].ncomp, NULL, &f)))
      return rc;
  }
  return WEAR_OK;
}

static uint64_t topology_key(WearMesh *mesh) {
  uint64_t h = 1469598103934665603ull;
  int64_t nt = wear_mesh_tri_count(mesh);
  h = fnv(h, wear_mesh_tris(mesh), (size_t)nt * 3 * sizeof(int64_t));
  if (wear_mesh_tri_regions(mesh))
    h = fnv(h, wear_mesh_tri_regions(mesh), (size_t)nt * sizeof(int32_t));
  return h;
}

static uint64_t values_key(WearEffect *e, WearMesh *mesh, WearScene *scene) {
  uint64_t h = 1469598103934665603ull;
  h = fnv(h, wear_mesh_nodes(mesh), (size_t)wear_mesh_node_count(mesh) * 3 * sizeof(double));
  const char *mf = wear_effect_string(e, "modulus_field");
  WearField *f;
  if (mf[0] && (f = find_field(scene, mf)) != NULL)
    h = fnv(h, wear_field_data(f), (size_t)wear_field_count(f) * sizeof(double));
  const char *df = wear_effect_string(e, "displacement_field");
  if (df[0] && (f = find_field(scene, df)) != NULL)
    h = fnv(h, wear_field_data(f), (size_t)wear_field_count(f) * 3 * sizeof(double));
  return h;
}

static int elastic_step(WearEffect *e, void *state, WearScene *scene, double *advance) {
  ElasticState *s = state;
  WearMesh *mesh = wear_scene_mesh(scene);
  *advance = 1;
  if (!mesh || wear_mesh_tet_count(mesh) == 0)
    return wear_effect_error(e, WEAR_ERR_STATE, "the scene has no tetrahedral mesh to analyse");
  int rc;
  uint64_t topo = topology_key(mesh);
  int new_topology = !s->xyz || s->gen != wear_mesh_generation(mesh) ||
                     s->key_nn != wear_mesh_node_count(mesh) ||
                     s->key_nt != wear_mesh_tet_count(mesh) ||
                     s->key_ntri != wear_mesh_tri_count(mesh) || s->key_topo != topo;
  uint64_t vkey = values_key(e, mesh, scene);
  if (new_topology) {
    free_fe(s);
    if ((rc = wear_mesh_check(mesh)))
      return rc;
    WearMeshQuality q;
    if ((rc = wear_mesh_quality(mesh, &q)))
      return rc;
    if (q.max_aspect_ratio > wear_effect_real(e, "aspect_warn"))
      wear_effect_log(e, WEAR_LOG_WARNING,
                      "mesh quality: max aspect ratio %.3g (mean %.3g; longest edge / (2 sqrt 6 "
                      "inradius), 1 for a regular tet) exceeds aspect_warn = %g; min dihedral "
                      "%.3g deg; stresses in such elements are unreliable",
                      q.max_aspect_ratio, q.mean_aspect_ratio,
                      wear_effect_real(e, "aspect_warn"), q.min_dihedral_deg);
    if ((rc = el_spec_parse(e, mesh, &s->spec)) || (rc = build_fe(e, s, mesh)) ||
        (rc = build_dofs(e, s)) || (rc = build_pattern(e, s)))
      return rc;
    s->u = calloc((size_t)s->nn * 3, sizeof *s->u);
    s->sig = calloc((size_t)s->nn * 6, sizeof *s->sig);
    if (!s->u || !s->sig)
      return oom(e, "the results");
    if ((rc = el_solver_analyse(s->solver, s->nfree, s->colptr, s->rows)))
      return rc;
    s->nanalyse++;
    s->gen = wear_mesh_generation(mesh);
    s->key_nn = wear_mesh_node_count(mesh);
    s->key_nt = wear_mesh_tet_count(mesh);
    s->key_ntri = wear_mesh_tri_count(mesh);
    s->key_topo = topo;
    s->have_factor = 0;
  }
  if (!s->have_factor || s->key_values != vkey) {
    s->have_factor = 0;
    if (!new_topology) { /* node positions moved: refresh the copy (midsides included) */
      free(s->xyz);
      free(s->tets);
      free(s->face);
      free(s->face_region);
      s->xyz = NULL;
      s->tets = s->face = NULL;
      s->face_region = NULL;
      if ((rc = build_fe(e, s, mesh)))
        return rc;
    }
    free(s->lam);
    free(s->mu);
    free(s->eyield);
    s->lam = s->mu = s->eyield = NULL;
    if ((rc = materials(e, s, scene)) || (rc = prescribed(e, s, scene)) ||
        (rc = assemble(e, s)))
      return rc;
    if ((rc = el_solver_factor(s->solver, s->vals, s->col_node, s->col_comp)))
      return rc;
    s->nfactor++;
    s->key_values = vkey;
    s->have_factor = 1;
  }
  if ((rc = step_loads(e, s, scene)) || (rc = el_solver_solve(s->solver, s->rhs, s->sol)))
    return rc;
  s->nsolve++;
  for (int64_t v = 0; v < s->nn; v++)
    for (int c = 0; c < 3; c++) {
      int64_t I = s->freeid[3 * v + c];
      s->u[3 * v + c] = I >= 0 ? s->sol[I] : s->uc[3 * v + c];
    }
  ElMesh em = {s->nn, s->nt, s->npe, s->xyz, s->tets};
  const char *rec = wear_effect_string(e, "recovery");
  int mode = !strcmp(rec, "average") ? 0 : !strcmp(rec, "spr2") ? 2 : !strcmp(rec, "spr") ? 1
             : s->npe == 10 ? 1 : 0;
  if (el_recover(&em, s->u, s->lam, s->mu, mode, s->sig))
    return oom(e, "the stress recovery");
  ElTimes tm;
  el_solver_times(s->solver, &tm);
  wear_effect_log(e, WEAR_LOG_DEBUG,
                  "%lld equations, nnz(L) %lld, %s ordering; analyses %lld, factorisations %lld, "
                  "solves %lld; last analyse %.3g s, factor %.3g s, solve %.3g s",
                  (long long)s->nfree, (long long)tm.nnz_L,
                  tm.ordering == 2 ? "METIS" : tm.ordering == 1 ? "AMD" : "other",
                  (long long)s->nanalyse, (long long)s->nfactor, (long long)s->nsolve,
                  tm.analyse_s, tm.factor_s, tm.solve_s);
  return write_results(e, s, scene);
}

static const WearPluginDescriptor descriptor = {
  .abi_version = WEAR_PLUGIN_ABI,
  .name = "elastic",
  .version = "0.1.0",
  .license = "MIT (links GPL-2.0-or-later CHOLMOD Supernodal)",
  .summary = "linear elasticity on P1/P2 tets (CHOLMOD): displacement, stress, von Mises, safety "
             "factor against yield",
  .requires = requires,
  .provides = provides,
  .clock = WEAR_CLOCK_ONCE,
  .params = params,
  .nparams = sizeof params / sizeof params[0],
  .create = elastic_create,
  .setup = elastic_setup,
  .step = elastic_step,
  .destroy = elastic_destroy,
};

const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
