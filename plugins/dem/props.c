/* Material properties for the DEM and the contact pair table.
 *
 * A material is looked up in the scene first, then in the data directories (kinds soil, steel,
 * abrasive).  It needs elastic.shear_modulus and elastic.poisson_ratio (elastic.youngs_modulus
 * is taken when given, else E = 2 G (1 + nu)).  The coefficients of a pair (a, b) come from
 * contact.<name or kind of b>.{restitution,static_friction,rolling_friction} of a, else of b
 * with the name or kind of a (data/README.md, "Key names").
 *
 * Restitution to damping: EDEM's map beta = ln e / sqrt(ln^2 e + pi^2) is the one of a linear
 * spring; with the Hertz spring and EDEM's damping 2 sqrt(5/6) beta sqrt(S_n m*) the rebound
 * restitution differs from e (PHYSICS.md §1).  The "exact" map inverts the restitution that the
 * Hertz spring with that damping actually gives, which depends on beta only (not on the speed,
 * the masses or the moduli): in units m* = 1, 4/3 E* sqrt(R*) = 1, v0 = 1 the overlap obeys
 * x'' = -x^{3/2} - sqrt(5) beta x^{1/4} x', integrated here with RK4. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dem.h"

static int material_lookup(WearEffect *e, WearScene *scene, const char *name, WearMaterial **m,
                           int *owned) {
  *owned = 0;
  for (int i = 0; i < wear_scene_material_count(scene); i++) {
    WearMaterial *sm = wear_scene_material_at(scene, i);
    if (sm && !strcmp(wear_material_name(sm), name)) {
      *m = sm;
      return WEAR_OK;
    }
  }
  static const char *const kinds[] = {"soil", "steel", "abrasive"};
  WearCtx *ctx = wear_effect_ctx(e);
  for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
    if (wear_material_find(ctx, kinds[k], name, m) == WEAR_OK) {
      *owned = 1;
      wear_ctx_clear_error(ctx);
      return WEAR_OK;
    }
  }
  wear_ctx_clear_error(ctx);
  return wear_effect_error(e, WEAR_ERR_KEY,
                           "material '%s': not in the scene (%d materials) nor in the data "
                           "directories as soil, steel or abrasive",
                           name, wear_scene_material_count(scene));
}

int dem_material_read(WearEffect *e, WearScene *scene, const char *name, DemMaterial *out) {
  WearMaterial *m = NULL;
  int owned = 0;
  int rc = material_lookup(e, scene, name, &m, &owned);
  if (rc)
    return rc;
  memset(out, 0, sizeof *out);
  snprintf(out->name, sizeof out->name, "%s", wear_material_name(m));
  snprintf(out->kind, sizeof out->kind, "%s", wear_material_kind(m));
  double G = 0, nu = 0, E = 0;
  if (wear_material_real(m, "elastic.shear_modulus", &G) != WEAR_OK ||
      wear_material_real(m, "elastic.poisson_ratio", &nu) != WEAR_OK) {
    rc = wear_effect_error(e, WEAR_ERR_KEY,
                           "material '%s': needs elastic.shear_modulus [Pa] and "
                           "elastic.poisson_ratio [1] for the DEM",
                           name);
    goto out;
  }
  if (wear_material_real(m, "elastic.youngs_modulus", &E) != WEAR_OK)
    E = 2.0 * G * (1.0 + nu);
  wear_ctx_clear_error(wear_effect_ctx(e));
  if (!(G > 0 && isfinite(G)) || !(nu > -1 && nu < 0.5) || !(E > 0 && isfinite(E))) {
    rc = wear_effect_error(e, WEAR_ERR_RANGE,
                           "material '%s': shear modulus %g Pa (range (0, inf) Pa), Poisson "
                           "ratio %g (range (-1, 0.5)), Young's modulus %g Pa (range (0, inf) "
                           "Pa)",
                           name, G, nu, E);
    goto out;
  }
  out->E = E;
  out->G = G;
  out->nu = nu;
out:
  if (owned)
    wear_material_destroy(&m);
  return rc;
}

/* contact.<other>.<what> of material 'self' (by the other's name, then its kind). */
static int coefficient(WearEffect *e, WearScene *scene, const DemMaterial *self,
                       const DemMaterial *other, const char *what, double *v) {
  WearMaterial *m = NULL;
  int owned = 0;
  int rc = material_lookup(e, scene, self->name, &m, &owned);
  if (rc)
    return rc;
  char key[3 * WEAR_NAME_MAX];
  snprintf(key, sizeof key, "contact.%s.%s", other->name, what);
  rc = wear_material_real(m, key, v);
  if (rc) {
    snprintf(key, sizeof key, "contact.%s.%s", other->kind, what);
    rc = wear_material_real(m, key, v);
  }
  wear_ctx_clear_error(wear_effect_ctx(e));
  if (owned)
    wear_material_destroy(&m);
  return rc;
}

static int pair_coefficient(WearEffect *e, WearScene *scene, const DemMaterial *a,
                            const DemMaterial *b, const char *what, double lo, double hi,
                            double *v) {
  int rc = coefficient(e, scene, a, b, what, v);
  if (rc)
    rc = coefficient(e, scene, b, a, what, v);
  if (rc)
    return wear_effect_error(e, WEAR_ERR_KEY,
                             "materials '%s' and '%s': neither has contact.<%s or %s>.%s nor "
                             "contact.<%s or %s>.%s",
                             a->name, b->name, b->name, b->kind, what, a->name, a->kind, what);
  if (!(*v >= lo && *v <= hi))
    return wear_effect_error(e, WEAR_ERR_RANGE,
                             "materials '%s'-'%s': %s = %g: must be in [%g, %g] (unit 1)",
                             a->name, b->name, what, *v, lo, hi);
  return WEAR_OK;
}

double dem_beta_edem(double e) {
  if (e >= 1.0)
    return 0.0;
  double l = log(e);
  return -l / sqrt(l * l + M_PI * M_PI);
}

static void rhs(double beta, double x, double v, double *a) {
  double xp = x > 0 ? x : 0;
  *a = -xp * sqrt(xp) - sqrt(5.0) * beta * sqrt(sqrt(xp)) * v;
}

double dem_restitution_of_beta(double beta, int clamp) {
  if (beta <= 0)
    return 1.0;
  const double h = 1e-4;
  double x = 0, v = 1;
  for (long k = 0; k < 10000000; k++) {
    double a1, a2, a3, a4;
    rhs(beta, x, v, &a1);
    double x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1;
    rhs(beta, x2, v2, &a2);
    double x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
    rhs(beta, x3, v3, &a3);
    double x4 = x + h * v3, v4 = v + h * a3;
    rhs(beta, x4, v4, &a4);
    double xn = x + h / 6 * (v + 2 * v2 + 2 * v3 + v4);
    double vn = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    if (clamp && vn < 0) {
      double f0 = x * sqrt(x) + sqrt(5.0) * beta * sqrt(sqrt(x)) * v;
      double f1 = xn > 0 ? xn * sqrt(xn) + sqrt(5.0) * beta * sqrt(sqrt(xn)) * vn : -1;
      if (f1 <= 0) { /* the total force vanished inside this step: interpolate the speed */
        double s = f0 > 0 ? f0 / (f0 - f1) : 0;
        return -(v + s * (vn - v));
      }
    }
    if (xn <= 0 && k > 0) {
      double s = x / (x - xn);
      return -(v + s * (vn - v));
    }
    x = xn;
    v = vn;
  }
  return 0.0;
}

double dem_beta_exact(double e, int clamp) {
  if (e >= 1.0)
    return 0.0;
  double lo = 0, hi = 1;
  while (dem_restitution_of_beta(hi, clamp) > e && hi < 1e3)
    hi *= 2;
  for (int it = 0; it < 48; it++) {
    double mid = 0.5 * (lo + hi);
    if (dem_restitution_of_beta(mid, clamp) > e)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

int dem_pair_make(WearEffect *e, WearScene *scene, const DemMaterial *a, const DemMaterial *b,
                  int restmap, int clamp, DemPair *out) {
  memset(out, 0, sizeof *out);
  out->estar = 1.0 / ((1 - a->nu * a->nu) / a->E + (1 - b->nu * b->nu) / b->E);
  out->gstar = 1.0 / ((2 - a->nu) / a->G + (2 - b->nu) / b->G);
  out->ct_cn = sqrt(4.0 * out->gstar / out->estar); /* S_t / S_n = 8 G* / (2 E*) */
  int rc = pair_coefficient(e, scene, a, b, "restitution", 1e-6, 1.0, &out->e);
  if (!rc)
    rc = pair_coefficient(e, scene, a, b, "static_friction", 0.0, 1e3, &out->mu);
  if (!rc)
    rc = pair_coefficient(e, scene, a, b, "rolling_friction", 0.0, 1e3, &out->mur);
  if (rc)
    return rc;
  out->beta = restmap == DEM_REST_EXACT ? dem_beta_exact(out->e, clamp) : dem_beta_edem(out->e);
  return WEAR_OK;
}
