/* libwear plugin ABI.
 *
 * A plugin is a loadable module named wear-<name>.so that exports one function,
 *
 *     const WearPluginDescriptor *wear_plugin_descriptor(void);
 *
 * returning a constant descriptor.  The core opens modules RTLD_NOW | RTLD_LOCAL |
 * RTLD_NODELETE, checks abi_version == WEAR_PLUGIN_ABI and that the descriptor's name matches
 * the file name, and never unloads them.
 *
 * Lifetime of an effect (one instance of a plugin in a scene):
 *   create(effect, &state)        after parameters were validated
 *   setup(effect, state, scene)   fields it provides are created here
 *   step(effect, state, scene, &advance)   once per outer step; *advance is what its clock moved
 *   checkpoint / restore          opaque state bytes stored in the checkpoint file
 *   destroy(state)                cannot fail
 * Any entry may be NULL: create (state NULL), setup and step (nothing to do), checkpoint and
 * restore (stateless), destroy (free(state)).
 * Entries return a WearStatus; on error they call wear_effect_error() first.
 */
#ifndef WEAR_PLUGIN_H
#define WEAR_PLUGIN_H

#include "wear.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Growable byte buffer a plugin writes its checkpoint into. */
typedef struct WearBlob WearBlob;
int wear_blob_append(WearBlob *blob, const void *data, size_t n);

typedef struct WearPluginDescriptor {
  int abi_version;              /* WEAR_PLUGIN_ABI */
  const char *name;             /* registry name, lower case: "probe", "quench" */
  const char *version;
  const char *license;          /* SPDX identifier */
  const char *summary;          /* one line */
  const char *const *requires;  /* NULL-terminated field names it reads (or NULL) */
  const char *const *provides;  /* NULL-terminated field names it creates (or NULL) */
  int clock;                    /* WearClock */
  const WearParamSpec *params;
  int nparams;
  int (*create)(WearEffect *effect, void **state);
  int (*setup)(WearEffect *effect, void *state, WearScene *scene);
  int (*step)(WearEffect *effect, void *state, WearScene *scene, double *advance);
  int (*checkpoint)(WearEffect *effect, void *state, WearBlob *out);
  int (*restore)(WearEffect *effect, void *state, const void *data, size_t n);
  void (*destroy)(void *state);
} WearPluginDescriptor;

typedef const WearPluginDescriptor *(*WearPluginEntryFn)(void);

/* Parameter values as validated at setup (the default when the scene did not set one). */
double wear_effect_real(const WearEffect *e, const char *key);
int64_t wear_effect_int(const WearEffect *e, const char *key);
int wear_effect_bool(const WearEffect *e, const char *key);
const char *wear_effect_string(const WearEffect *e, const char *key);
/* 1 when the scene set the key explicitly. */
int wear_effect_is_set(const WearEffect *e, const char *key);
WearCtx *wear_effect_ctx(WearEffect *e);
/* 1 while a scene loaded from a checkpoint is being set up: the fields were restored from the
 * file and restore() follows setup(), so setup must not re-initialise them. */
int wear_effect_restarting(const WearEffect *e);

/* Record an error in the context, prefixed with the effect instance; returns status. */
int wear_effect_error(WearEffect *e, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
void wear_effect_log(WearEffect *e, int level, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Closest point q on triangle (a, b, c) to p.  feature: 0 the face, 1 an edge (vertices ea,
 * eb in 0..2), 2 a vertex (ea = eb = its index).  Used by the DEM's mesh contacts and the
 * remesher's snapping of nodes that fall just outside the old mesh. */
void wear_closest_point_triangle(const double p[3], const double a[3], const double b[3],
                                 const double c[3], double q[3], int *feature, int *ea,
                                 int *eb);

#ifdef __cplusplus
}
#endif
#endif
