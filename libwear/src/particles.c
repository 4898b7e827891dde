/* Particle store: structure of arrays owned by the scene.  Every reallocation and every
 * removal bumps the generation so that views taken before the change can be refused. */
#include <math.h>
#include <stdint.h>

#include "internal.h"

static const struct {
  const char *name;
  const char *unit;
  int ncomp;
} particle_arrays[WEAR_P_ARRAY_COUNT] = {
    [WEAR_P_POSITION] = {"position", "m", 3},  [WEAR_P_VELOCITY] = {"velocity", "m/s", 3},
    [WEAR_P_OMEGA] = {"omega", "rad/s", 3},    [WEAR_P_FORCE] = {"force", "N", 3},
    [WEAR_P_TORQUE] = {"torque", "N m", 3},    [WEAR_P_RADIUS] = {"radius", "m", 1},
    [WEAR_P_MASS] = {"mass", "kg", 1},
};

int wear_particle_array_ncomp(int which) {
  if (which < 0 || which >= WEAR_P_ARRAY_COUNT)
    return 0;
  return particle_arrays[which].ncomp;
}

const char *wear_particle_array_name(int which) {
  if (which < 0 || which >= WEAR_P_ARRAY_COUNT)
    return NULL;
  return particle_arrays[which].name;
}

const char *wear_particle_array_unit(int which) {
  if (which < 0 || which >= WEAR_P_ARRAY_COUNT)
    return NULL;
  return particle_arrays[which].unit;
}

int wear_particles_init(WearParticles *p, WearCtx *ctx) {
  if (!p)
    return WEAR_ERROR(ctx, WEAR_ERR_ARGUMENT, "particles: NULL store");
  memset(p, 0, sizeof *p);
  /* No reference: the scene owns the store and already holds the context. */
  p->ctx = ctx;
  p->generation = wear_next_generation();
  return WEAR_OK;
}

void wear_particles_free(WearParticles *p) {
  if (!p)
    return;
  WearCtx *ctx = p->ctx;
  for (int k = 0; k < WEAR_P_ARRAY_COUNT; k++)
    free(p->arr[k]);
  free(p->material);
  free(p->id);
  memset(p, 0, sizeof *p);
  p->ctx = ctx; /* the store stays usable (empty) after free */
}

int wear_particles_reserve(WearParticles *p, int64_t cap) {
  if (!p)
    return WEAR_ERROR(NULL, WEAR_ERR_ARGUMENT, "particles: NULL store");
  if (cap < 0)
    return WEAR_ERROR(p->ctx, WEAR_ERR_ARGUMENT, "particles: capacity %lld must be >= 0",
                      (long long)cap);
  if (cap <= p->cap)
    return WEAR_OK;
  /* Geometric growth keeps repeated small adds amortised O(1). */
  int64_t grown = p->cap < 16 ? 16 : p->cap + p->cap / 2;
  if (grown < cap)
    grown = cap;
  if ((uint64_t)grown > SIZE_MAX / (3 * sizeof(double)))
    return WEAR_ERROR(p->ctx, WEAR_ERR_MEMORY, "particles: capacity %lld is too large",
                      (long long)cap);
  size_t ncap = (size_t)grown;

  /* All-or-nothing: allocate every new array before releasing the old ones, so a failure
   * leaves the store (and every pointer into it) as it was. */
  double *arr[WEAR_P_ARRAY_COUNT] = {0};
  int32_t *material = wear_calloc(ncap, sizeof *material);
  int64_t *id = wear_calloc(ncap, sizeof *id);
  int ok = material && id;
  for (int k = 0; k < WEAR_P_ARRAY_COUNT && ok; k++) {
    arr[k] = wear_calloc(ncap * (size_t)particle_arrays[k].ncomp, sizeof(double));
    ok = arr[k] != NULL;
  }
  if (!ok) {
    for (int k = 0; k < WEAR_P_ARRAY_COUNT; k++)
      free(arr[k]);
    free(material);
    free(id);
    return WEAR_ERROR(p->ctx, WEAR_ERR_MEMORY, "particles: cannot allocate %lld particles",
                      (long long)grown);
  }
  size_t n = (size_t)p->n;
  for (int k = 0; k < WEAR_P_ARRAY_COUNT; k++) {
    if (n)
      memcpy(arr[k], p->arr[k], n * (size_t)particle_arrays[k].ncomp * sizeof(double));
    free(p->arr[k]);
    p->arr[k] = arr[k];
  }
  if (n) {
    memcpy(material, p->material, n * sizeof *material);
    memcpy(id, p->id, n * sizeof *id);
  }
  free(p->material);
  free(p->id);
  p->material = material;
  p->id = id;
  p->cap = grown;
  p->generation = wear_next_generation();
  return WEAR_OK;
}

int64_t wear_particles_count(const WearParticles *p) { return p ? p->n : 0; }

uint64_t wear_particles_generation(const WearParticles *p) { return p ? p->generation : 0; }

int wear_particles_add(WearParticles *p, int64_t n, const double *xyz, const double *radius,
                       const int32_t *material, double density) {
  if (!p)
    return WEAR_ERROR(NULL, WEAR_ERR_ARGUMENT, "particles: NULL store");
  WearCtx *ctx = p->ctx;
  WEAR_CHECK(ctx, n >= 0, WEAR_ERR_ARGUMENT, "particles: n = %lld: must be >= 0",
             (long long)n);
  if (n == 0) {
    wear_ctx_ok(ctx);
    return WEAR_OK;
  }
  WEAR_CHECK(ctx, xyz && radius, WEAR_ERR_ARGUMENT,
             "particles: positions and radii must not be NULL (n = %lld)", (long long)n);
  WEAR_CHECK(ctx, isfinite(density) && density > 0, WEAR_ERR_RANGE,
             "particles: density = %g kg/m^3: must be finite and > 0 kg/m^3", density);
  WEAR_CHECK(ctx, n <= INT64_MAX - p->n, WEAR_ERR_ARGUMENT, "particles: n = %lld is too large",
             (long long)n);
  /* Validate everything before touching the store, so a refused add changes nothing. */
  for (int64_t i = 0; i < n; i++) {
    double r = radius[i];
    WEAR_CHECK(ctx, isfinite(r) && r > 0, WEAR_ERR_RANGE,
               "particle %lld: radius = %g m: must be finite and > 0 m", (long long)i, r);
    for (int c = 0; c < 3; c++)
      WEAR_CHECK(ctx, isfinite(xyz[3 * i + c]), WEAR_ERR_RANGE,
                 "particle %lld: position[%d] = %g m: must be finite", (long long)i, c,
                 xyz[3 * i + c]);
  }
  WEAR_CALL(wear_particles_reserve(p, p->n + n));

  int64_t base = p->n;
  double *pos = p->arr[WEAR_P_POSITION] + 3 * base;
  double *rad = p->arr[WEAR_P_RADIUS] + base;
  double *mass = p->arr[WEAR_P_MASS] + base;
  memcpy(pos, xyz, (size_t)n * 3 * sizeof(double));
  memcpy(rad, radius, (size_t)n * sizeof(double));
  for (int64_t i = 0; i < n; i++) {
    double r = radius[i];
    mass[i] = density * (4.0 / 3.0) * M_PI * r * r * r;
    p->material[base + i] = material ? material[i] : 0;
    p->id[base + i] = p->next_id + i;
  }
  /* Slots past n may hold values from removed particles: kinematics start at rest. */
  static const int zeroed[] = {WEAR_P_VELOCITY, WEAR_P_OMEGA, WEAR_P_FORCE, WEAR_P_TORQUE};
  for (size_t k = 0; k < sizeof zeroed / sizeof zeroed[0]; k++)
    memset(p->arr[zeroed[k]] + 3 * base, 0, (size_t)n * 3 * sizeof(double));
  p->next_id += n;
  p->n += n;
  /* Even without a reallocation the count changed: views of the old length are stale. */
  p->generation = wear_next_generation();
  wear_ctx_ok(ctx);
  return WEAR_OK;
}

int wear_particles_remove(WearParticles *p, const uint8_t *flags) {
  if (!p)
    return WEAR_ERROR(NULL, WEAR_ERR_ARGUMENT, "particles: NULL store");
  WearCtx *ctx = p->ctx;
  if (p->n == 0) {
    wear_ctx_ok(ctx);
    return WEAR_OK;
  }
  WEAR_CHECK(ctx, flags, WEAR_ERR_ARGUMENT, "particles: NULL flags for %lld particles",
             (long long)p->n);
  int64_t j = 0;
  for (int64_t i = 0; i < p->n; i++) {
    if (flags[i])
      continue;
    if (j != i) {
      for (int k = 0; k < WEAR_P_ARRAY_COUNT; k++) {
        int nc = particle_arrays[k].ncomp;
        memcpy(p->arr[k] + nc * j, p->arr[k] + nc * i, (size_t)nc * sizeof(double));
      }
      p->material[j] = p->material[i];
      p->id[j] = p->id[i];
    }
    j++;
  }
  if (j != p->n) {
    p->n = j;
    p->generation = wear_next_generation();
  }
  wear_ctx_ok(ctx);
  return WEAR_OK;
}

double *wear_particles_array(WearParticles *p, int which) {
  if (!p || which < 0 || which >= WEAR_P_ARRAY_COUNT)
    return NULL;
  return p->arr[which];
}

int32_t *wear_particles_material(WearParticles *p) { return p ? p->material : NULL; }

int64_t *wear_particles_ids(WearParticles *p) { return p ? p->id : NULL; }
