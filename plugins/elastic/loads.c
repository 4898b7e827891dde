/* The load and constraint specifications of the elastic effect, parsed from its string
 * parameters and checked against the mesh's boundary regions, and the check that the
 * constraints hold every rigid-body motion.
 *
 *   fixed        = "mount, bolt"                      all components zero
 *   displacement = "xmin: x=0; top: x=0, y=0, z=1e-4" prescribed components, m; "x=field"
 *                  takes the value at each node from the node field displacement_field;
 *                  "outer[z=0]: z=0" only the region's nodes on the plane z = 0 (a line
 *                  constraint, as NAFEMS LE10's mid-plane of the outer face)
 *   traction     = "xmax: 0, 0, -1e6; inner: p=2e6"   Pa; p: pressure (pushes into the body)
 *   body_force   = "0, 0, -77000"                     N/m^3
 *   zones        = "x0,y0,z0, x1,y1,z1: E=600e9, nu=0.22, yield=3e9; ..."
 *                  elements whose centroid lies in the box take that material */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "elastic.h"

static char *trim(char *s) {
  while (isspace((unsigned char)*s))
    s++;
  char *end = s + strlen(s);
  while (end > s && isspace((unsigned char)end[-1]))
    *--end = 0;
  return s;
}

static void region_list(const WearMesh *mesh, char *out, size_t n) {
  out[0] = 0;
  for (int r = 0; r < wear_mesh_region_count(mesh); r++) {
    size_t used = strlen(out);
    snprintf(out + used, n - used, "%s%s", r ? ", " : "", wear_mesh_region_name(mesh, r));
  }
}

static int find_region(WearEffect *e, const WearMesh *mesh, const char *key, const char *name,
                       int32_t *id) {
  for (int r = 0; r < wear_mesh_region_count(mesh); r++)
    if (!strcmp(wear_mesh_region_name(mesh, r), name)) {
      *id = r;
      return WEAR_OK;
    }
  char known[512];
  region_list(mesh, known, sizeof known);
  return wear_effect_error(e, WEAR_ERR_KEY,
                           "%s = '%s': the mesh has no boundary region '%s' (regions: %s)", key,
                           wear_effect_string(e, key), name, known[0] ? known : "none");
}

/* Parse "a, b, c" into n finite numbers. */
static int numbers(char *text, double *v, int n) {
  int k = 0;
  for (char *save = NULL, *tok = strtok_r(text, ",", &save); tok;
       tok = strtok_r(NULL, ",", &save)) {
    char *end;
    tok = trim(tok);
    if (k >= n)
      return -1;
    v[k] = strtod(tok, &end);
    if (end == tok || *trim(end) || !isfinite(v[k]))
      return -1;
    k++;
  }
  return k;
}

static int parse_fixed(WearEffect *e, const WearMesh *mesh, ElSpec *sp) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", wear_effect_string(e, "fixed"));
  for (char *save = NULL, *tok = strtok_r(buf, ", ", &save); tok;
       tok = strtok_r(NULL, ", ", &save)) {
    if (sp->ndir >= EL_MAX_SPECS)
      return wear_effect_error(e, WEAR_ERR_RANGE, "fixed: more than %d regions", EL_MAX_SPECS);
    ElDirichlet *d = &sp->dir[sp->ndir];
    int rc = find_region(e, mesh, "fixed", tok, &d->region);
    if (rc)
      return rc;
    d->mask = 7;
    d->on_axis = -1;
    d->value[0] = d->value[1] = d->value[2] = 0;
    sp->ndir++;
  }
  return WEAR_OK;
}

static int parse_displacement(WearEffect *e, const WearMesh *mesh, ElSpec *sp) {
  const char *key = "displacement";
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", wear_effect_string(e, key));
  for (char *s1 = NULL, *item = strtok_r(buf, ";", &s1); item; item = strtok_r(NULL, ";", &s1)) {
    item = trim(item);
    if (!*item)
      continue;
    char *colon = strchr(item, ':');
    if (!colon)
      return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                               "%s = '%s': expected 'region: x=ux, y=uy, z=uz' (m) in '%s'", key,
                               wear_effect_string(e, key), item);
    *colon = 0;
    if (sp->ndir >= EL_MAX_SPECS)
      return wear_effect_error(e, WEAR_ERR_RANGE, "%s: more than %d entries", key,
                               EL_MAX_SPECS);
    ElDirichlet *d = &sp->dir[sp->ndir];
    memset(d, 0, sizeof *d);
    d->on_axis = -1;
    char *name = trim(item), *br = strchr(name, '[');
    if (br) {
      char ax = 0, close = 0, *end = NULL;
      *br = 0;
      ax = (char)tolower((unsigned char)*trim(br + 1));
      char *eq = strchr(br + 1, '=');
      if (eq) {
        d->on_value = strtod(eq + 1, &end);
        if (end != eq + 1)
          close = *trim(end);
      }
      d->on_axis = ax == 'x' ? 0 : ax == 'y' ? 1 : ax == 'z' ? 2 : -1;
      if (d->on_axis < 0 || !eq || close != ']' || !isfinite(d->on_value))
        return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                                 "%s = '%s': node filter of '%s' is not '[x=value]', '[y=value]' "
                                 "or '[z=value]' (m)",
                                 key, wear_effect_string(e, key), name);
      name = trim(name);
    }
    int rc = find_region(e, mesh, key, name, &d->region);
    if (rc)
      return rc;
    for (char *s2 = NULL, *c = strtok_r(colon + 1, ",", &s2); c; c = strtok_r(NULL, ",", &s2)) {
      c = trim(c);
      char axis = (char)tolower((unsigned char)c[0]);
      char *eq = strchr(c, '='), *end = NULL;
      int comp = axis == 'x' ? 0 : axis == 'y' ? 1 : axis == 'z' ? 2 : -1;
      if (comp >= 0 && eq && trim(c + 1) == eq && !strcmp(trim(eq + 1), "field")) {
        if (!wear_effect_string(e, "displacement_field")[0])
          return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                                   "%s = '%s': '%s' needs the parameter displacement_field (a "
                                   "node field of 3 components, m)",
                                   key, wear_effect_string(e, key), c);
        d->mask |= 1 << comp;
        d->from_field |= 1 << comp;
        continue;
      }
      double v = eq ? strtod(eq + 1, &end) : NAN;
      if (comp < 0 || !eq || trim(c + 1) != eq || end == eq + 1 || *trim(end) || !isfinite(v))
        return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                                 "%s = '%s': component '%s' is not 'x=value', 'y=value' or "
                                 "'z=value' with a finite value in m (or 'x=field')",
                                 key, wear_effect_string(e, key), c);
      d->mask |= 1 << comp;
      d->value[comp] = v;
    }
    if (!d->mask)
      return wear_effect_error(e, WEAR_ERR_ARGUMENT, "%s = '%s': no component given for '%s'",
                               key, wear_effect_string(e, key), trim(item));
    sp->ndir++;
  }
  return WEAR_OK;
}

static int parse_traction(WearEffect *e, const WearMesh *mesh, ElSpec *sp) {
  const char *key = "traction";
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", wear_effect_string(e, key));
  for (char *s1 = NULL, *item = strtok_r(buf, ";", &s1); item; item = strtok_r(NULL, ";", &s1)) {
    item = trim(item);
    if (!*item)
      continue;
    char *colon = strchr(item, ':');
    if (!colon)
      return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                               "%s = '%s': expected 'region: tx, ty, tz' or 'region: p=value' "
                               "(Pa) in '%s'",
                               key, wear_effect_string(e, key), item);
    *colon = 0;
    if (sp->ntrac >= EL_MAX_SPECS)
      return wear_effect_error(e, WEAR_ERR_RANGE, "%s: more than %d entries", key,
                               EL_MAX_SPECS);
    ElTraction *t = &sp->trac[sp->ntrac];
    memset(t, 0, sizeof *t);
    int rc = find_region(e, mesh, key, trim(item), &t->region);
    if (rc)
      return rc;
    char *val = trim(colon + 1);
    if (val[0] == 'p' && trim(val + 1)[0] == '=') {
      char *end, *num = trim(val + 1) + 1;
      t->p = strtod(num, &end);
      if (end == num || *trim(end) || !isfinite(t->p))
        return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                                 "%s = '%s': pressure '%s' is not a finite number in Pa", key,
                                 wear_effect_string(e, key), val);
    } else if (numbers(val, t->t, 3) != 3) {
      return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                               "%s = '%s': expected three finite numbers 'tx, ty, tz' in Pa or "
                               "'p=value' for region '%s'",
                               key, wear_effect_string(e, key), trim(item));
    }
    sp->ntrac++;
  }
  return WEAR_OK;
}

static int parse_zones(WearEffect *e, ElSpec *sp) {
  const char *key = "zones";
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", wear_effect_string(e, key));
  for (char *s1 = NULL, *item = strtok_r(buf, ";", &s1); item; item = strtok_r(NULL, ";", &s1)) {
    item = trim(item);
    if (!*item)
      continue;
    if (sp->nzone >= EL_MAX_SPECS)
      return wear_effect_error(e, WEAR_ERR_RANGE, "%s: more than %d zones", key, EL_MAX_SPECS);
    ElZone *z = &sp->zone[sp->nzone];
    memset(z, 0, sizeof *z);
    z->nu = wear_effect_real(e, "nu");
    z->E = NAN;
    char *colon = strchr(item, ':');
    double box[6];
    if (colon)
      *colon = 0;
    if (!colon || numbers(item, box, 6) != 6)
      return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                               "%s = '%s': expected 'x0,y0,z0, x1,y1,z1: E=..., nu=..., "
                               "yield=...' (m, Pa, 1, Pa)",
                               key, wear_effect_string(e, key));
    for (int d = 0; d < 3; d++) {
      z->lo[d] = fmin(box[d], box[3 + d]);
      z->hi[d] = fmax(box[d], box[3 + d]);
    }
    for (char *s2 = NULL, *c = strtok_r(colon + 1, ",", &s2); c; c = strtok_r(NULL, ",", &s2)) {
      c = trim(c);
      char *eq = strchr(c, '='), *end = NULL;
      if (!eq)
        return wear_effect_error(e, WEAR_ERR_ARGUMENT, "%s = '%s': '%s' is not name=value", key,
                                 wear_effect_string(e, key), c);
      *eq = 0;
      char *name = trim(c);
      double v = strtod(eq + 1, &end);
      if (end == eq + 1 || *trim(end) || !isfinite(v))
        return wear_effect_error(e, WEAR_ERR_ARGUMENT, "%s = '%s': %s is not a finite number",
                                 key, wear_effect_string(e, key), name);
      if (!strcmp(name, "E")) {
        if (!(v > 0 && v <= 1e13))
          return wear_effect_error(e, WEAR_ERR_RANGE,
                                   "%s: E = %g Pa is out of range: allowed (0, 1e+13] Pa", key, v);
        z->E = v;
      } else if (!strcmp(name, "nu")) {
        if (!(v > -1 && v < 0.5))
          return wear_effect_error(e, WEAR_ERR_RANGE,
                                   "%s: nu = %g 1 is out of range: allowed (-1, 0.5) 1", key, v);
        z->nu = v;
      } else if (!strcmp(name, "yield")) {
        if (!(v > 0))
          return wear_effect_error(e, WEAR_ERR_RANGE,
                                   "%s: yield = %g Pa is out of range: allowed (0, inf) Pa", key,
                                   v);
        z->yield = v;
      } else {
        return wear_effect_error(e, WEAR_ERR_KEY,
                                 "%s = '%s': unknown property '%s' (known: E, nu, yield)", key,
                                 wear_effect_string(e, key), name);
      }
    }
    if (isnan(z->E))
      return wear_effect_error(e, WEAR_ERR_ARGUMENT, "%s = '%s': zone %d has no E (Pa)", key,
                               wear_effect_string(e, key), sp->nzone + 1);
    sp->nzone++;
  }
  return WEAR_OK;
}

int el_spec_parse(WearEffect *e, const WearMesh *mesh, ElSpec *sp) {
  memset(sp, 0, sizeof *sp);
  int rc;
  if ((rc = parse_fixed(e, mesh, sp)) || (rc = parse_displacement(e, mesh, sp)) ||
      (rc = parse_traction(e, mesh, sp)) || (rc = parse_zones(e, sp)))
    return rc;
  char buf[256];
  snprintf(buf, sizeof buf, "%s", wear_effect_string(e, "body_force"));
  if (numbers(buf, sp->body, 3) != 3)
    return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                             "body_force = '%s': expected three finite numbers 'bx, by, bz' in "
                             "N/m^3",
                             wear_effect_string(e, "body_force"));
  if (sp->ndir == 0) {
    char known[512];
    region_list(mesh, known, sizeof known);
    return wear_effect_error(e, WEAR_ERR_ARGUMENT,
                             "no fixed region: set fixed = '<region>' or displacement = "
                             "'<region>: x=0, ...' (regions: %s); an unconstrained body has no "
                             "unique displacement",
                             known[0] ? known : "none");
  }
  return WEAR_OK;
}

/* Jacobi eigen-decomposition of a symmetric 6x6 matrix: eigenvalues in w, vectors in columns
 * of V. */
static void jacobi6(double A[6][6], double w[6], double V[6][6]) {
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++)
      V[i][j] = i == j;
  for (int sweep = 0; sweep < 60; sweep++) {
    double off = 0;
    for (int i = 0; i < 6; i++)
      for (int j = i + 1; j < 6; j++)
        off += A[i][j] * A[i][j];
    if (off < 1e-30)
      break;
    for (int p = 0; p < 6; p++)
      for (int q = p + 1; q < 6; q++) {
        if (fabs(A[p][q]) < 1e-300)
          continue;
        double theta = (A[q][q] - A[p][p]) / (2 * A[p][q]);
        double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 6; k++) {
          double akp = A[k][p], akq = A[k][q];
          A[k][p] = c * akp - s * akq;
          A[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 6; k++) {
          double apk = A[p][k], aqk = A[q][k];
          A[p][k] = c * apk - s * aqk;
          A[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 6; k++) {
          double vkp = V[k][p], vkq = V[k][q];
          V[k][p] = c * vkp - s * vkq;
          V[k][q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < 6; i++)
    w[i] = A[i][i];
}

int el_check_rigid(WearEffect *e, int64_t nnodes, const double *xyz, const unsigned char *cmask,
                   const unsigned char *used) {
  double c[3] = {0}, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY,
                                                                      -INFINITY};
  int64_t n = 0;
  for (int64_t v = 0; v < nnodes; v++)
    if (used[v]) {
      for (int d = 0; d < 3; d++) {
        c[d] += xyz[3 * v + d];
        lo[d] = fmin(lo[d], xyz[3 * v + d]);
        hi[d] = fmax(hi[d], xyz[3 * v + d]);
      }
      n++;
    }
  if (!n)
    return WEAR_OK;
  double L = 0;
  for (int d = 0; d < 3; d++) {
    c[d] /= (double)n;
    L = fmax(L, hi[d] - lo[d]);
  }
  /* G = sum over prescribed components of r r^T, r = the six rigid modes at that component:
   * translations e_x, e_y, e_z and rotations e_k x (x - c) / L. */
  double G[6][6] = {{0}};
  for (int64_t v = 0; v < nnodes; v++) {
    if (!used[v] || !cmask[v])
      continue;
    double r[3] = {(xyz[3 * v] - c[0]) / L, (xyz[3 * v + 1] - c[1]) / L,
                   (xyz[3 * v + 2] - c[2]) / L};
    for (int comp = 0; comp < 3; comp++) {
      if (!(cmask[v] & (1 << comp)))
        continue;
      double row[6] = {comp == 0, comp == 1, comp == 2, 0, 0, 0};
      /* (e_k x r)_comp */
      row[3] = comp == 1 ? -r[2] : comp == 2 ? r[1] : 0; /* e_x x r = (0, -rz, ry) */
      row[4] = comp == 0 ? r[2] : comp == 2 ? -r[0] : 0; /* e_y x r = (rz, 0, -rx) */
      row[5] = comp == 0 ? -r[1] : comp == 1 ? r[0] : 0; /* e_z x r = (-ry, rx, 0) */
      for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
          G[i][j] += row[i] * row[j];
    }
  }
  double w[6], V[6][6];
  jacobi6(G, w, V);
  double wmax = 0;
  for (int i = 0; i < 6; i++)
    wmax = fmax(wmax, w[i]);
  char free_modes[512] = "";
  int nfree = 0;
  static const char *const names[6] = {"translation x", "translation y", "translation z",
                                       "rotation about x", "rotation about y",
                                       "rotation about z"};
  for (int i = 0; i < 6; i++) {
    if (w[i] > 1e-10 * fmax(wmax, 1e-300) && wmax > 0)
      continue;
    /* Describe the free mode by its largest component. */
    int best = 0;
    for (int k = 1; k < 6; k++)
      if (fabs(V[k][i]) > fabs(V[best][i]))
        best = k;
    size_t used_len = strlen(free_modes);
    snprintf(free_modes + used_len, sizeof free_modes - used_len, "%s%s", nfree ? ", " : "",
             names[best]);
    nfree++;
  }
  if (nfree)
    return wear_effect_error(e, WEAR_ERR_SOLVER,
                             "the body is not held: the constraints (fixed, displacement) leave "
                             "%d rigid-body motion%s free (%s), so the stiffness matrix is "
                             "singular; constrain more components or regions",
                             nfree, nfree > 1 ? "s" : "", free_modes);
  return WEAR_OK;
}
