/* libwear public C API.
 *
 * This header is parsed by cffi (pywear/_ffi_build.py): keep it free of function-like macros,
 * inline functions and conditional compilation inside the declarations.  Object-like integer
 * macros are fine.
 *
 * Conventions (see docs/c-api.md):
 *   - every function that can fail returns a WearStatus; the message, with file:line:function,
 *     is kept in the context (wear_ctx_last_error);
 *   - wear_x_create(..., WearX **out) / wear_x_destroy(WearX **x) (NULL-safe, sets *x = NULL);
 *   - the library never aborts, exits or prints; log messages go to the context's callback;
 *   - pointers returned by accessors stay valid until the owning object changes shape (see the
 *     generation counters) or is destroyed.
 */
#ifndef WEAR_WEAR_H
#define WEAR_WEAR_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define WEAR_VERSION_MAJOR 0
#define WEAR_VERSION_MINOR 1
#define WEAR_VERSION_PATCH 0
/* Plugin ABI version: a module built against another value is refused. */
#define WEAR_PLUGIN_ABI 1
#define WEAR_NAME_MAX 64
/* Most components of one field (the DEM's contact histories take 2 + 7 per contact: 36). */
#define WEAR_FIELD_NCOMP_MAX 256

/* ---- status codes ------------------------------------------------------------------------
 * The one list of codes; their messages live in libwear/src/error.c, indexed by code, and
 * tests/c/test_error.c checks that every code has one. */
typedef enum WearStatus {
  WEAR_OK = 0,
  WEAR_ERR_ARGUMENT = 1,   /* a bad argument: NULL, wrong size, wrong type */
  WEAR_ERR_RANGE = 2,      /* a value outside its allowed range */
  WEAR_ERR_KEY = 3,        /* an unknown name: parameter, field, effect, region, material */
  WEAR_ERR_MEMORY = 4,     /* allocation failed */
  WEAR_ERR_IO = 5,         /* a file could not be opened, read or written */
  WEAR_ERR_FORMAT = 6,     /* a file or text is malformed (TOML, HDF5 layout) */
  WEAR_ERR_PLUGIN = 7,     /* a plugin could not be loaded or misbehaved */
  WEAR_ERR_NOT_BUILT = 8,  /* a known plugin left out of this build */
  WEAR_ERR_STATE = 9,      /* a call in the wrong phase (step before setup, ...) */
  WEAR_ERR_MESH = 10,      /* an invalid mesh: inverted or degenerate element, bad index */
  WEAR_ERR_SOLVER = 11,    /* a numerical solver failed */
  WEAR_ERR_DEPENDENCY = 12,/* effect ordering: missing provider or a cycle */
  WEAR_ERR_CANCELLED = 13, /* the observer asked to stop */
  WEAR_ERR_STALE = 14,     /* a handle made stale by remeshing or resizing */
  WEAR_ERR_VERSION = 15,   /* version or ABI mismatch */
  WEAR_STATUS_COUNT = 16
} WearStatus;

const char *wear_status_name(int status);    /* "WEAR_ERR_RANGE" */
const char *wear_status_message(int status); /* generic text of the code */
const char *wear_version_string(void);       /* "0.1.0" */
int wear_version_number(void);               /* 10000*major + 100*minor + patch */

/* ---- opaque objects ---------------------------------------------------------------------- */
typedef struct WearCtx WearCtx;
typedef struct WearMesh WearMesh;
typedef struct WearField WearField;
typedef struct WearParticles WearParticles;
typedef struct WearSurface WearSurface;
typedef struct WearMaterial WearMaterial;
typedef struct WearScene WearScene;
typedef struct WearEffect WearEffect;

/* ---- context ----------------------------------------------------------------------------- */
typedef enum WearLogLevel {
  WEAR_LOG_DEBUG = 10, WEAR_LOG_INFO = 20, WEAR_LOG_WARNING = 30, WEAR_LOG_ERROR = 40
} WearLogLevel;

/* Log sink: level is a WearLogLevel (same numbers as Python's logging). */
typedef void (*WearLogFn)(void *user, int level, const char *message);

int wear_ctx_create(WearCtx **out);
void wear_ctx_destroy(WearCtx **ctx);
int wear_ctx_last_status(const WearCtx *ctx);
/* "message (file:line:function)"; "" when the last call succeeded. */
const char *wear_ctx_last_error(const WearCtx *ctx);
void wear_ctx_clear_error(WearCtx *ctx);
int wear_ctx_set_log(WearCtx *ctx, WearLogFn fn, void *user, int min_level);
/* Extra plugin directory searched before WEAR_PLUGIN_PATH and the install directory. */
int wear_ctx_add_plugin_dir(WearCtx *ctx, const char *dir);
/* Extra data directory (materials, quenchants, ...) searched before the install directory. */
int wear_ctx_add_data_dir(WearCtx *ctx, const char *dir);
/* Resolve "materials/steel/25CrMo4.toml" against the data directories. */
int wear_ctx_find_data(WearCtx *ctx, const char *relpath, char *out, size_t outlen);

/* ---- parameters and plugins (introspection) ---------------------------------------------- */
typedef enum WearParamType {
  WEAR_PARAM_REAL = 0, WEAR_PARAM_INT = 1, WEAR_PARAM_BOOL = 2, WEAR_PARAM_STRING = 3
} WearParamType;

/* One row of a plugin's parameter table. */
typedef struct WearParamSpec {
  const char *name;
  int type;             /* WearParamType */
  const char *unit;     /* SI unit, "1" for dimensionless, "" for strings and flags */
  double def;           /* default for REAL, INT, BOOL */
  const char *def_str;  /* default for STRING (NULL: required) */
  double min, max;      /* allowed range for REAL and INT */
  int min_open, max_open; /* 1: bound excluded */
  const char *choices;  /* STRING: "a|b|c" or NULL for any string */
  const char *doc;
} WearParamSpec;

typedef enum WearClock {
  WEAR_CLOCK_TIME = 0,     /* advances in seconds */
  WEAR_CLOCK_DISTANCE = 1, /* advances in metres of travel */
  WEAR_CLOCK_ONCE = 2      /* once per outer step */
} WearClock;

typedef struct WearPluginInfo {
  const char *name;
  const char *version;
  const char *license;
  const char *summary;
  const char *path;       /* module file, "" when not built */
  int built;              /* 1 loadable, 0 left out of the build */
  const char *why;        /* not built: how to enable it */
  const char *requires;   /* comma-separated field names */
  const char *provides;   /* comma-separated field names */
  int clock;              /* WearClock */
  int nparams;
} WearPluginInfo;

/* Scan every plugin directory (this opens the modules found) plus the known plugins left out
 * of the build; then query them by index. */
int wear_ctx_scan_plugins(WearCtx *ctx, int *count);
int wear_ctx_plugin_info(WearCtx *ctx, int index, WearPluginInfo *info);
/* Look one plugin up by name, loading it if needed. */
int wear_ctx_plugin_by_name(WearCtx *ctx, const char *name, WearPluginInfo *info);
int wear_ctx_plugin_param(WearCtx *ctx, const char *plugin, int index, WearParamSpec *spec);
/* Number of plugin modules this context has opened so far. */
int wear_ctx_loaded_count(const WearCtx *ctx);

/* ---- mesh -------------------------------------------------------------------------------- */
typedef struct WearMeshQuality {
  int64_t ntets;
  int64_t ninverted;      /* signed volume < 0 */
  int64_t ndegenerate;    /* |volume| <= 1e-12 * h^3 of the element */
  double min_volume, max_volume;
  double min_dihedral_deg, max_dihedral_deg;
  double max_aspect_ratio;   /* longest edge / (2*sqrt(6)*inradius): 1 for a regular tet */
  double mean_aspect_ratio;
} WearMeshQuality;

int wear_mesh_create(WearCtx *ctx, WearMesh **out);
void wear_mesh_destroy(WearMesh **mesh);
/* Copies the arrays.  Setting nodes or tets bumps the generation. */
int wear_mesh_set_nodes(WearMesh *mesh, int64_t nnodes, const double *xyz);
/* nodes_per_tet: 4 (linear) or 10 (quadratic, VTK/Gmsh ordering: corners, then edges 01 12 20
 * 03 13 23). Indices are 0-based. */
int wear_mesh_set_tets(WearMesh *mesh, int64_t ntets, int nodes_per_tet, const int64_t *conn);
/* Boundary triangles (3 corner nodes each, outward normal by right-hand rule) and their region
 * ids; region ids index wear_mesh_region_name. */
int wear_mesh_set_boundary(WearMesh *mesh, int64_t ntris, const int64_t *tris,
                           const int32_t *region);
int wear_mesh_add_region(WearMesh *mesh, const char *name, int32_t *id);
int wear_mesh_region_count(const WearMesh *mesh);
const char *wear_mesh_region_name(const WearMesh *mesh, int32_t id);
int wear_mesh_region_id(const WearMesh *mesh, const char *name, int32_t *id);

int64_t wear_mesh_node_count(const WearMesh *mesh);
int64_t wear_mesh_tet_count(const WearMesh *mesh);
int64_t wear_mesh_tri_count(const WearMesh *mesh);
int wear_mesh_nodes_per_tet(const WearMesh *mesh);
uint64_t wear_mesh_generation(const WearMesh *mesh);
double *wear_mesh_nodes(WearMesh *mesh);          /* nnodes x 3 */
int64_t *wear_mesh_tets(WearMesh *mesh);          /* ntets x nodes_per_tet */
int64_t *wear_mesh_tris(WearMesh *mesh);          /* ntris x 3 */
int32_t *wear_mesh_tri_regions(WearMesh *mesh);   /* ntris */

/* Structured meshes: each hexahedral cell split into 6 tetrahedra (Kuhn), so the mesh is
 * conforming; boundary regions xmin xmax ymin ymax zmin zmax. order 1 or 2. */
int wear_mesh_box(WearCtx *ctx, const double lo[3], const double hi[3], const int n[3],
                  int order, WearMesh **out);
/* Cylinder about the z axis from z=0 to z=length: nr square rings mapped onto circles (the
 * side is a regular polygon of 8*nr segments with its nodes on the circle), nz layers; regions
 * side, bottom, top. order 1 or 2. */
int wear_mesh_cylinder(WearCtx *ctx, double radius, double length, int nr, int nz,
                       int order, WearMesh **out);
/* Faces used by exactly one tet become the boundary, in region "boundary". */
int wear_mesh_extract_boundary(WearMesh *mesh);
/* Add midside nodes (4-node to 10-node); positions are edge midpoints. */
int wear_mesh_make_quadratic(WearMesh *mesh);
int wear_mesh_quality(const WearMesh *mesh, WearMeshQuality *q);
/* Error WEAR_ERR_MESH naming the first inverted or degenerate tet and out-of-range index. */
int wear_mesh_check(const WearMesh *mesh);
int wear_mesh_volume(const WearMesh *mesh, double *volume);
/* Area of the boundary triangles in a region (region < 0: all). */
int wear_mesh_area(const WearMesh *mesh, int32_t region, double *area);

/* ---- fields ------------------------------------------------------------------------------ */
typedef enum WearLocation {
  WEAR_LOC_NODE = 0,       /* mesh nodes */
  WEAR_LOC_ELEMENT = 1,    /* mesh tetrahedra */
  WEAR_LOC_FACE = 2,       /* mesh boundary triangles */
  WEAR_LOC_SURFACE = 3,    /* triangles of a WearSurface (see wear_field_surface) */
  WEAR_LOC_PARTICLE = 4,   /* particles */
  WEAR_LOC_COUNT = 5
} WearLocation;

const char *wear_location_name(int loc); /* "node", "element", "face", "surface", "particle" */
int wear_location_from_name(const char *name, int *loc);

const char *wear_field_name(const WearField *f);
const char *wear_field_unit(const WearField *f);
int wear_field_location(const WearField *f);
int wear_field_ncomp(const WearField *f);
int64_t wear_field_count(const WearField *f);      /* number of entities */
double *wear_field_data(WearField *f);             /* count x ncomp, row-major */
/* Changes whenever the storage is reallocated (mesh replaced, particles grown). */
uint64_t wear_field_generation(const WearField *f);
const char *wear_field_surface(const WearField *f); /* surface name for WEAR_LOC_SURFACE */

/* ---- particles (structure of arrays) ----------------------------------------------------- */
typedef enum WearParticleArray {
  WEAR_P_POSITION = 0,  /* m, 3 */
  WEAR_P_VELOCITY = 1,  /* m/s, 3 */
  WEAR_P_OMEGA = 2,     /* rad/s, 3 */
  WEAR_P_FORCE = 3,     /* N, 3 */
  WEAR_P_TORQUE = 4,    /* N m, 3 */
  WEAR_P_RADIUS = 5,    /* m, 1 */
  WEAR_P_MASS = 6,      /* kg, 1 */
  WEAR_P_ARRAY_COUNT = 7
} WearParticleArray;

int64_t wear_particles_count(const WearParticles *p);
uint64_t wear_particles_generation(const WearParticles *p);
/* Append n particles (positions n x 3, radii n, material ids n; density sets the mass).
 * Velocity and spin start at zero.  May reallocate: bumps the generation. */
int wear_particles_add(WearParticles *p, int64_t n, const double *xyz, const double *radius,
                       const int32_t *material, double density);
/* Remove the particles whose flag is nonzero, keeping the order of the rest. */
int wear_particles_remove(WearParticles *p, const uint8_t *flags);
double *wear_particles_array(WearParticles *p, int which); /* WearParticleArray */
int32_t *wear_particles_material(WearParticles *p);
int64_t *wear_particles_ids(WearParticles *p);             /* stable ids */

/* ---- surfaces (rigid triangle meshes: tools, walls) -------------------------------------- */
int64_t wear_surface_node_count(const WearSurface *s);
int64_t wear_surface_tri_count(const WearSurface *s);
const char *wear_surface_name(const WearSurface *s);
double *wear_surface_nodes(WearSurface *s);       /* reference positions, n x 3 */
int64_t *wear_surface_tris(WearSurface *s);
int32_t *wear_surface_tri_regions(WearSurface *s);
uint64_t wear_surface_generation(const WearSurface *s);
/* Rigid motion: x(t) = origin + R(omega t)(X - origin) + velocity t. */
int wear_surface_set_motion(WearSurface *s, const double velocity[3], const double omega[3],
                            const double origin[3]);
int wear_surface_get_motion(const WearSurface *s, double velocity[3], double omega[3],
                            double origin[3]);
/* Current positions at time t into out (n x 3). */
int wear_surface_positions(const WearSurface *s, double t, double *out);
int wear_surface_area(const WearSurface *s, double *area);

/* ---- materials ---------------------------------------------------------------------------- */
/* A material is a named set of properties, each a number or a table (array) with a unit. */
int wear_material_load(WearCtx *ctx, const char *path, WearMaterial **out);
/* Load by name from the data directories: kind "steel", "soil", "quenchant", "abrasive". */
int wear_material_find(WearCtx *ctx, const char *kind, const char *name, WearMaterial **out);
int wear_material_create(WearCtx *ctx, const char *name, const char *kind, WearMaterial **out);
void wear_material_destroy(WearMaterial **m);
const char *wear_material_name(const WearMaterial *m);
const char *wear_material_kind(const WearMaterial *m);
int wear_material_set(WearMaterial *m, const char *key, const char *unit, int n,
                      const double *values);
/* Property by dotted key ("composition.C", "thermal.conductivity"): values and unit. */
int wear_material_get(const WearMaterial *m, const char *key, int *n, const double **values,
                      const char **unit);
int wear_material_real(const WearMaterial *m, const char *key, double *value);
int wear_material_string(const WearMaterial *m, const char *key, const char **value);
int wear_material_key_count(const WearMaterial *m);
const char *wear_material_key(const WearMaterial *m, int index);

/* ---- scene -------------------------------------------------------------------------------- */
/* Observer: called after every outer step; return nonzero to stop (WEAR_ERR_CANCELLED; the
 * steps already taken are kept). */
typedef int (*WearObserverFn)(void *user, WearScene *scene, int64_t step);

int wear_scene_create(WearCtx *ctx, WearScene **out);
void wear_scene_destroy(WearScene **scene);
WearCtx *wear_scene_ctx(WearScene *scene);
/* Free text recorded under /meta/scene (the TOML a scene came from). */
int wear_scene_set_text(WearScene *scene, const char *text);
const char *wear_scene_text(const WearScene *scene);

/* The scene takes ownership of mesh (*mesh set to NULL).  Replacing the mesh bumps every
 * mesh-located field's generation and resizes it (contents reset to 0) unless the caller
 * transfers them first. */
int wear_scene_set_mesh(WearScene *scene, WearMesh **mesh);
WearMesh *wear_scene_mesh(WearScene *scene);
WearParticles *wear_scene_particles(WearScene *scene);
int wear_scene_add_surface(WearScene *scene, const char *name, int64_t nnodes,
                           const double *xyz, int64_t ntris, const int64_t *tris,
                           const int32_t *region, WearSurface **out);
/* The boundary triangles of the scene's mesh in the named regions (comma-separated, or NULL
 * for all) as a surface. */
int wear_scene_surface_from_mesh(WearScene *scene, const char *name, const char *regions,
                                 WearSurface **out);
int wear_scene_surface(WearScene *scene, const char *name, WearSurface **out);
/* Replace the geometry (nodes, triangles, regions) of the existing surface `name` in place (a
 * remesh): the WearSurface keeps its address, name and motion, and gets a new generation, so
 * views of the old geometry go stale.  Every field on the surface is resized to the new
 * triangle count and zero-filled with a new generation, even when the count is unchanged (the
 * old values belong to the old triangles; the caller transfers them).  The new geometry is
 * validated like wear_scene_add_surface's; on refusal the surface and its fields are left as
 * they were. */
int wear_scene_replace_surface(WearScene *scene, const char *name, int64_t nnodes,
                               const double *xyz, int64_t ntris, const int64_t *tris,
                               const int32_t *region, WearSurface **out);
/* The same with the boundary triangles of the scene's (new) mesh in the named regions (NULL:
 * all), numbered as wear_scene_surface_from_mesh numbers them. */
int wear_scene_replace_surface_from_mesh(WearScene *scene, const char *name, const char *regions,
                                         WearSurface **out);
int wear_scene_surface_count(const WearScene *scene);
WearSurface *wear_scene_surface_at(WearScene *scene, int index);
/* The scene copies the material. */
int wear_scene_add_material(WearScene *scene, const WearMaterial *m);
int wear_scene_material(WearScene *scene, const char *name, WearMaterial **out);
int wear_scene_material_count(const WearScene *scene);
WearMaterial *wear_scene_material_at(WearScene *scene, int index);

/* Fields: created on demand (an existing field of the same name, location and ncomp is
 * returned; a clash is WEAR_ERR_ARGUMENT).  surface: surface name for WEAR_LOC_SURFACE. */
int wear_scene_add_field(WearScene *scene, const char *name, const char *unit, int location,
                         int ncomp, const char *surface, WearField **out);
int wear_scene_field(WearScene *scene, const char *name, WearField **out);
/* 1 when the scene holds a field of that name; records no error (for optional inputs). */
int wear_scene_has_field(const WearScene *scene, const char *name);
int wear_scene_field_count(const WearScene *scene);
WearField *wear_scene_field_at(WearScene *scene, int index);
int wear_scene_remove_field(WearScene *scene, const char *name);

/* Time series: a table of rows; columns named "name[unit]" comma-separated. */
int wear_scene_series_append(WearScene *scene, const char *name, const char *columns,
                             int ncols, const double *row);
int wear_scene_series(WearScene *scene, const char *name, int64_t *nrows, int *ncols,
                      const double **data, const char **columns);
int wear_scene_series_count(const WearScene *scene);
const char *wear_scene_series_name(const WearScene *scene, int index);

/* Effects: instance name (unique in the scene, e.g. "probe" or "probe.tip") and the plugin that
 * implements it.  Parameters are set by name and validated at setup against the plugin's
 * table. */
int wear_scene_add_effect(WearScene *scene, const char *instance, const char *plugin,
                          WearEffect **out);
int wear_effect_set_real(WearEffect *e, const char *key, double value);
int wear_effect_set_int(WearEffect *e, const char *key, int64_t value);
int wear_effect_set_bool(WearEffect *e, const char *key, int value);
int wear_effect_set_string(WearEffect *e, const char *key, const char *value);
const char *wear_effect_name(const WearEffect *e);
const char *wear_effect_plugin(const WearEffect *e);
double wear_effect_clock(const WearEffect *e);  /* seconds, metres or steps so far */
int wear_effect_clock_kind(const WearEffect *e);
int wear_scene_effect_count(const WearScene *scene);
WearEffect *wear_scene_effect_at(WearScene *scene, int index); /* in execution order after setup */
/* The scene's clock of one kind (WEAR_CLOCK_TIME: seconds simulated, WEAR_CLOCK_DISTANCE:
 * metres): the furthest clock of its effects of that kind, 0 when none (*value may be NULL).
 * Returns 1 when an effect of that kind exists, else 0. */
int wear_scene_clock(WearScene *scene, int kind, double *value);
int wear_scene_effect(WearScene *scene, const char *instance, WearEffect **out);

/* Load the named plugins (only those), validate parameters, order the effects, run each
 * plugin's setup.  Idempotent once it succeeded. */
int wear_scene_setup(WearScene *scene);
int wear_scene_is_setup(const WearScene *scene);
/* Comma-separated names of the plugin modules this scene caused to be opened. */
const char *wear_scene_plugins(const WearScene *scene);
int wear_scene_set_observer(WearScene *scene, WearObserverFn fn, void *user);
/* One outer step: every effect once, in order. */
int wear_scene_step(WearScene *scene);
/* nsteps outer steps (the observer may stop it early). */
int wear_scene_run(WearScene *scene, int64_t nsteps);
int64_t wear_scene_step_count(const WearScene *scene);

/* ---- files (HDF5 + XDMF) ------------------------------------------------------------------ */
/* Write mesh, fields, particles, surfaces, series and /meta to path (atomically: a temporary
 * file renamed into place) and path with .xdmf beside it. */
int wear_scene_save(WearScene *scene, const char *path);
/* Same plus each effect's state and clocks, so wear_scene_load + wear_scene_setup resumes. */
int wear_scene_checkpoint(WearScene *scene, const char *path);
/* Read a file written by save or checkpoint into a new scene (not set up). */
int wear_scene_load(WearCtx *ctx, const char *path, WearScene **out);
/* Remove the "<path>.tmp-<pid>" files beside path that a writer killed mid-save left behind:
 * those whose process no longer runs (one of a live process may be a save in progress).  Save,
 * checkpoint and the XDMF sidecar call it for their own file first; *removed (may be NULL)
 * counts the files removed.  Pids only mean something on this machine: do not point it at a
 * directory that other hosts write into. */
int wear_file_remove_stale_temporaries(WearCtx *ctx, const char *path, int *removed);

/* What a saved file's /meta says about how it was written, read without loading the scene
 * (strings as recorded, NUL-terminated; one longer than its buffer is WEAR_ERR_FORMAT). */
typedef struct WearFileMeta {
  char format[32];       /* "libwear-1" */
  char kind[16];         /* "output" or "checkpoint" ("" in a file that predates it) */
  char wear_version[32]; /* the libwear that wrote it */
  char hdf5_version[32]; /* the HDF5 it was written with */
  int64_t steps;         /* outer steps the scene had taken */
  int neffects;          /* entries for wear_file_meta_effect */
} WearFileMeta;
typedef struct WearFileEffectMeta {
  char instance[64];
  char plugin[64];
  char plugin_version[32]; /* "" when the file does not record it (effect never set up) */
} WearFileEffectMeta;
int wear_file_meta(WearCtx *ctx, const char *path, WearFileMeta *out);
/* Effect index (0 .. neffects-1, execution order) of the file's /meta/effects. */
int wear_file_meta_effect(WearCtx *ctx, const char *path, int index, WearFileEffectMeta *out);

#ifdef __cplusplus
}
#endif
#endif
