/* Private layouts of the core objects and the helpers every core file uses. */
#ifndef WEAR_INTERNAL_H
#define WEAR_INTERNAL_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wear/plugin.h"
#include "wear/wear.h"

/* ---- errors --------------------------------------------------------------------------------
 * wear_error_set records "message (file:line:function)" in the context and returns status, so
 * a failing check reads   return WEAR_ERROR(ctx, WEAR_ERR_RANGE, "dt = %g s ...", dt);
 * WEAR_CALL(ctx, expr) propagates a failing status unchanged (message already recorded). */
int wear_error_set(WearCtx *ctx, int status, const char *file, int line, const char *func,
                   const char *fmt, ...) __attribute__((format(printf, 6, 7)));
void wear_log(WearCtx *ctx, int level, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void wear_logv(WearCtx *ctx, int level, const char *fmt, va_list ap);
void wear_ctx_ok(WearCtx *ctx); /* mark success after a public call */

#define WEAR_ERROR(ctx, status, ...) \
  wear_error_set((ctx), (status), __FILE__, __LINE__, __func__, __VA_ARGS__)
#define WEAR_CALL(expr)            \
  do {                             \
    int wear_call_rc_ = (expr);    \
    if (wear_call_rc_ != WEAR_OK)  \
      return wear_call_rc_;        \
  } while (0)
#define WEAR_CHECK(ctx, cond, status, ...)          \
  do {                                              \
    if (!(cond))                                    \
      return WEAR_ERROR((ctx), (status), __VA_ARGS__); \
  } while (0)

/* Allocation helpers: zeroed memory, NULL on overflow or failure. */
void *wear_calloc(size_t n, size_t size);
void *wear_realloc_array(void *p, size_t n, size_t size);
char *wear_strdup(const char *s);
/* Copy with truncation; always terminates. */
void wear_strlcpy(char *dst, const char *src, size_t n);
/* Levenshtein distance, for "did you mean" hints. */
int wear_edit_distance(const char *a, const char *b);

/* ---- context ------------------------------------------------------------------------------ */
typedef struct WearPluginModule {
  char name[WEAR_NAME_MAX];
  char path[1024];
  const WearPluginDescriptor *desc;
  char requires[512];
  char provides[512];
} WearPluginModule;

struct WearCtx {
  int refcount;
  int status;
  char message[2048];
  WearLogFn log_fn;
  void *log_user;
  int log_level;
  char **plugin_dirs;  /* added by wear_ctx_add_plugin_dir, searched first */
  int nplugin_dirs;
  char **data_dirs;
  int ndata_dirs;
  WearPluginModule **modules; /* opened modules, resident; stable addresses */
  int nmodules;
  /* known plugins left out of this build (from wear_config.h), split once */
  char *unbuilt_buf;
  const char *unbuilt_name[32];
  const char *unbuilt_why[32];
  int nunbuilt;
  /* result of the last wear_ctx_scan_plugins: >= 0 a module index, < 0 -(unbuilt index + 1) */
  int *scan;
  int nscan;
};

void wear_ctx_ref(WearCtx *ctx);
void wear_ctx_unref(WearCtx *ctx);
/* Open (once) the module for a plugin name; NULL and an error when not found. */
int wear_plugin_load(WearCtx *ctx, const char *name, const WearPluginModule **out);
int wear_plugin_known_unbuilt(WearCtx *ctx, const char *name, const char **why);
/* Install directory for plugins or data (absolute, or beside libwear.so in a wheel). */
int wear_install_dir(const char *which, char *out, size_t outlen);

/* ---- mesh ---------------------------------------------------------------------------------- */
struct WearMesh {
  WearCtx *ctx;
  int64_t nnodes;
  double *xyz;          /* nnodes x 3 */
  int64_t ntets;
  int npt;              /* nodes per tet: 4 or 10 */
  int64_t *tets;        /* ntets x npt */
  int64_t ntris;
  int64_t *tris;        /* ntris x 3 */
  int32_t *tri_region;  /* ntris */
  int nregions;
  char (*region_names)[WEAR_NAME_MAX];
  uint64_t generation;
};

uint64_t wear_next_generation(void); /* process-wide unique, so views never alias */
double wear_tet_signed_volume(const double *a, const double *b, const double *c,
                              const double *d);

/* ---- fields -------------------------------------------------------------------------------- */
struct WearField {
  char name[WEAR_NAME_MAX];
  char unit[32];
  char surface[WEAR_NAME_MAX];
  int location;
  int ncomp;
  int64_t count;
  double *data;
  uint64_t generation;
};

int wear_field_resize(WearField *f, int64_t count); /* zero-filled, bumps generation */

/* ---- particles ----------------------------------------------------------------------------- */
struct WearParticles {
  WearCtx *ctx;
  int64_t n, cap;
  double *arr[WEAR_P_ARRAY_COUNT];
  int32_t *material;
  int64_t *id;
  int64_t next_id;
  uint64_t generation;
};

int wear_particles_init(WearParticles *p, WearCtx *ctx);
void wear_particles_free(WearParticles *p);
int wear_particles_reserve(WearParticles *p, int64_t cap);
int wear_particle_array_ncomp(int which);
const char *wear_particle_array_name(int which);
const char *wear_particle_array_unit(int which);

/* ---- surfaces ------------------------------------------------------------------------------ */
struct WearSurface {
  WearCtx *ctx; /* for error messages; the scene holds the reference */
  char name[WEAR_NAME_MAX];
  int64_t nnodes, ntris;
  double *xyz;
  int64_t *tris;
  int32_t *tri_region;
  double velocity[3], omega[3], origin[3];
  uint64_t generation;
};

void wear_surface_free(WearSurface *s);

/* ---- materials ----------------------------------------------------------------------------- */
typedef struct WearProperty {
  char key[128];
  char unit[32];
  int n;          /* number of values; -1: a string property */
  double *values;
  char *text;
} WearProperty;

struct WearMaterial {
  WearCtx *ctx;
  char name[WEAR_NAME_MAX];
  char kind[WEAR_NAME_MAX];
  char source[1024]; /* file it came from, "" when built in code */
  WearProperty *props;
  int nprops;
};

int wear_material_copy(const WearMaterial *src, WearMaterial **out);
int wear_material_set_string(WearMaterial *m, const char *key, const char *value);

/* ---- TOML subset reader (materials; scenes are read by pywear) -----------------------------
 * Tables [a.b], key = number | "string" | true/false | [numbers], comments.  Calls back once
 * per scalar or array with the full dotted key (units are a [units] table: data/README.md). */
typedef int (*WearTomlFn)(void *user, const char *key, int n, const double *values,
                          const char *text);
int wear_toml_parse(WearCtx *ctx, const char *text, const char *origin, WearTomlFn fn,
                    void *user);

/* ---- effects and scene --------------------------------------------------------------------- */
typedef struct WearParamValue {
  char key[WEAR_NAME_MAX];
  int type;       /* type the caller used */
  double real;    /* REAL, INT, BOOL */
  int64_t integer;
  char *text;     /* STRING */
  int used;
} WearParamValue;

struct WearBlob {
  unsigned char *data;
  size_t n, cap;
};

struct WearEffect {
  WearScene *scene;
  char instance[WEAR_NAME_MAX];
  char plugin[WEAR_NAME_MAX];
  const WearPluginModule *module;
  WearParamValue *values;
  int nvalues;
  void *state;
  int created;
  double clock;
  int64_t calls;
  int restarting; /* set during setup when a checkpoint holds this effect */
};

typedef struct WearSeries {
  char name[WEAR_NAME_MAX];
  char *columns;
  int ncols;
  int64_t nrows, cap;
  double *data;
} WearSeries;

struct WearScene {
  WearCtx *ctx;
  char *text;
  WearMesh *mesh;
  WearParticles particles;
  WearSurface **surfaces;
  int nsurfaces;
  WearMaterial **materials;
  int nmaterials;
  WearField **fields;
  int nfields;
  WearSeries *series;
  int nseries;
  WearEffect **effects;  /* execution order after setup */
  int neffects;
  int is_setup;
  int64_t steps;
  char plugins_opened[1024];
  WearObserverFn observer;
  void *observer_user;
  /* restored from a checkpoint: applied to effects at setup */
  WearBlob *pending_state;   /* per effect, by instance name */
  char (*pending_names)[WEAR_NAME_MAX];
  double *pending_clock;
  int64_t *pending_calls;
  int npending;
};

int wear_scene_entity_count(WearScene *scene, int location, const char *surface,
                            int64_t *count);
/* Resize mesh-located fields after a mesh change. */
int wear_scene_resize_mesh_fields(WearScene *scene);
/* Resize particle fields after the particle count changed. */
int wear_scene_resize_particle_fields(WearScene *scene);
/* Store a pending effect state read from a checkpoint. */
int wear_scene_add_pending_state(WearScene *scene, const char *instance, double clock,
                                 int64_t calls, const void *data, size_t n);
int wear_scene_set_step_count(WearScene *scene, int64_t steps);
/* Serialise one effect's parameters as "key=type:value" lines (for /meta). */
int wear_effect_params_text(const WearEffect *e, char **out);
int wear_effect_params_from_text(WearEffect *e, const char *text);
int wear_effect_checkpoint_state(WearEffect *e, WearBlob *blob);
int wear_effect_validate(WearEffect *e);
void wear_blob_free(WearBlob *b);

#endif
