/* The scene: owns mesh, fields, particles, surfaces, materials, series and effects; sets the
 * effects up (loading only the plugins they name) and steps them. */
#include <inttypes.h>
#include <math.h>

#include "internal.h"
#include "surface_private.h"

int wear_scene_create(WearCtx *ctx, WearScene **out) {
  if (!ctx || !out)
    return WEAR_ERR_ARGUMENT;
  *out = NULL;
  WearScene *s = wear_calloc(1, sizeof *s);
  WEAR_CHECK(ctx, s, WEAR_ERR_MEMORY, "out of memory creating a scene");
  s->ctx = ctx;
  wear_ctx_ref(ctx);
  int rc = wear_particles_init(&s->particles, ctx);
  if (rc != WEAR_OK) {
    wear_ctx_unref(ctx);
    free(s);
    return WEAR_ERROR(ctx, rc, "out of memory creating a scene");
  }
  *out = s;
  return WEAR_OK;
}

static void effect_free(WearEffect *e) {
  if (!e)
    return;
  if (e->created) {
    if (e->module->desc->destroy)
      e->module->desc->destroy(e->state);
    else
      free(e->state);
  }
  for (int i = 0; i < e->nvalues; i++)
    free(e->values[i].text);
  free(e->values);
  free(e);
}

void wear_scene_destroy(WearScene **scene) {
  if (!scene || !*scene)
    return;
  WearScene *s = *scene;
  for (int i = 0; i < s->neffects; i++)
    effect_free(s->effects[i]);
  free(s->effects);
  wear_mesh_destroy(&s->mesh);
  wear_particles_free(&s->particles);
  for (int i = 0; i < s->nsurfaces; i++) {
    wear_surface_free(s->surfaces[i]);
    free(s->surfaces[i]);
  }
  free(s->surfaces);
  for (int i = 0; i < s->nmaterials; i++)
    wear_material_destroy(&s->materials[i]);
  free(s->materials);
  for (int i = 0; i < s->nfields; i++) {
    free(s->fields[i]->data);
    free(s->fields[i]);
  }
  free(s->fields);
  for (int i = 0; i < s->nseries; i++) {
    free(s->series[i].columns);
    free(s->series[i].data);
  }
  free(s->series);
  for (int i = 0; i < s->npending; i++)
    wear_blob_free(&s->pending_state[i]);
  free(s->pending_state);
  free(s->pending_names);
  free(s->pending_clock);
  free(s->pending_calls);
  free(s->text);
  WearCtx *ctx = s->ctx;
  free(s);
  wear_ctx_unref(ctx);
  *scene = NULL;
}

WearCtx *wear_scene_ctx(WearScene *scene) { return scene ? scene->ctx : NULL; }

int wear_scene_set_text(WearScene *scene, const char *text) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  char *copy = wear_strdup(text);
  WEAR_CHECK(scene->ctx, copy, WEAR_ERR_MEMORY, "out of memory");
  free(scene->text);
  scene->text = copy;
  return WEAR_OK;
}

const char *wear_scene_text(const WearScene *scene) {
  return scene && scene->text ? scene->text : "";
}

/* ---- entities and fields -------------------------------------------------------------------- */
static WearSurface *find_surface(WearScene *s, const char *name) {
  for (int i = 0; name && i < s->nsurfaces; i++)
    if (!strcmp(s->surfaces[i]->name, name))
      return s->surfaces[i];
  return NULL;
}

int wear_scene_entity_count(WearScene *s, int location, const char *surface, int64_t *count) {
  switch (location) {
  case WEAR_LOC_NODE:
  case WEAR_LOC_ELEMENT:
  case WEAR_LOC_FACE:
    WEAR_CHECK(s->ctx, s->mesh, WEAR_ERR_STATE,
               "a %s field needs a mesh: the scene has none (set one first)",
               wear_location_name(location));
    *count = location == WEAR_LOC_NODE      ? s->mesh->nnodes
             : location == WEAR_LOC_ELEMENT ? s->mesh->ntets
                                            : s->mesh->ntris;
    return WEAR_OK;
  case WEAR_LOC_SURFACE: {
    WearSurface *surf = find_surface(s, surface);
    if (!surf) {
      char names[512] = "";
      for (int i = 0; i < s->nsurfaces; i++) {
        size_t used = strlen(names);
        snprintf(names + used, sizeof names - used, "%s%s", i ? ", " : "", s->surfaces[i]->name);
      }
      return WEAR_ERROR(s->ctx, WEAR_ERR_KEY, "no surface '%s' in the scene (surfaces: %s)",
                        surface ? surface : "(null)", names[0] ? names : "none");
    }
    *count = surf->ntris;
    return WEAR_OK;
  }
  case WEAR_LOC_PARTICLE:
    *count = s->particles.n;
    return WEAR_OK;
  default:
    return WEAR_ERROR(s->ctx, WEAR_ERR_ARGUMENT,
                      "field location %d: must be node, element, face, surface or particle",
                      location);
  }
}

/* Particles and surfaces change size without the scene's knowledge (wear_particles_add): a
 * field on them is brought to the current count whenever it is looked up. */
static int sync_field(WearScene *s, WearField *f) {
  if (f->location != WEAR_LOC_PARTICLE && f->location != WEAR_LOC_SURFACE)
    return WEAR_OK;
  int64_t count;
  WEAR_CALL(wear_scene_entity_count(s, f->location, f->surface, &count));
  if (count != f->count)
    WEAR_CHECK(s->ctx, wear_field_resize(f, count) == WEAR_OK, WEAR_ERR_MEMORY,
               "out of memory resizing field '%s'", f->name);
  return WEAR_OK;
}

int wear_scene_field(WearScene *scene, const char *name, WearField **out) {
  if (!scene || !out)
    return WEAR_ERR_ARGUMENT;
  *out = NULL;
  for (int i = 0; name && i < scene->nfields; i++)
    if (!strcmp(scene->fields[i]->name, name)) {
      WEAR_CALL(sync_field(scene, scene->fields[i]));
      *out = scene->fields[i];
      return WEAR_OK;
    }
  const char *best = NULL;
  int bestd = 1 << 30;
  for (int i = 0; name && i < scene->nfields; i++) {
    int d = wear_edit_distance(name, scene->fields[i]->name);
    if (d < bestd) {
      bestd = d;
      best = scene->fields[i]->name;
    }
  }
  if (best && bestd <= 3)
    return WEAR_ERROR(scene->ctx, WEAR_ERR_KEY, "no field '%s' in the scene; did you mean '%s'?",
                      name ? name : "(null)", best);
  return WEAR_ERROR(scene->ctx, WEAR_ERR_KEY, "no field '%s' in the scene (%d fields)",
                    name ? name : "(null)", scene->nfields);
}

int wear_scene_add_field(WearScene *scene, const char *name, const char *unit, int location,
                         int ncomp, const char *surface, WearField **out) {
  if (!scene || !out)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = scene->ctx;
  *out = NULL;
  WEAR_CHECK(ctx, name && *name && strlen(name) < WEAR_NAME_MAX && !strchr(name, '/'),
             WEAR_ERR_ARGUMENT, "field name '%s': 1 to %d characters, no '/'",
             name ? name : "(null)", WEAR_NAME_MAX - 1);
  WEAR_CHECK(ctx, !unit || strlen(unit) < sizeof((WearField *)0)->unit, WEAR_ERR_ARGUMENT,
             "field '%s': unit '%s' longer than %zu characters", name, unit,
             sizeof((WearField *)0)->unit - 1);
  WEAR_CHECK(ctx, ncomp >= 1 && ncomp <= WEAR_FIELD_NCOMP_MAX, WEAR_ERR_RANGE,
             "field '%s': ncomp = %d components: must be in [1, %d]", name, ncomp,
             WEAR_FIELD_NCOMP_MAX);
  int64_t count;
  WEAR_CALL(wear_scene_entity_count(scene, location, surface, &count));
  for (int i = 0; i < scene->nfields; i++) {
    WearField *f = scene->fields[i];
    if (strcmp(f->name, name))
      continue;
    WEAR_CHECK(ctx,
               f->location == location && f->ncomp == ncomp &&
                   (location != WEAR_LOC_SURFACE || !strcmp(f->surface, surface)),
               WEAR_ERR_ARGUMENT,
               "field '%s' exists on %s with %d components; asked for %s with %d", name,
               wear_location_name(f->location), f->ncomp, wear_location_name(location), ncomp);
    /* particles or a surface may have changed size since the field was made */
    if (f->count != count)
      WEAR_CHECK(ctx, wear_field_resize(f, count) == WEAR_OK, WEAR_ERR_MEMORY,
                 "out of memory resizing field '%s'", name);
    *out = f;
    return WEAR_OK;
  }
  WearField **grown = wear_realloc_array(scene->fields, (size_t)scene->nfields + 1, sizeof *grown);
  WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "out of memory adding field '%s'", name);
  scene->fields = grown;
  WearField *f = wear_calloc(1, sizeof *f);
  WEAR_CHECK(ctx, f, WEAR_ERR_MEMORY, "out of memory adding field '%s'", name);
  wear_strlcpy(f->name, name, sizeof f->name);
  wear_strlcpy(f->unit, unit ? unit : "1", sizeof f->unit);
  wear_strlcpy(f->surface, location == WEAR_LOC_SURFACE ? surface : "", sizeof f->surface);
  f->location = location;
  f->ncomp = ncomp;
  if (wear_field_resize(f, count) != WEAR_OK) {
    free(f);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory for field '%s' (%" PRId64 " x %d)",
                      name, count, ncomp);
  }
  scene->fields[scene->nfields++] = f;
  *out = f;
  return WEAR_OK;
}

int wear_scene_remove_field(WearScene *scene, const char *name) {
  WearField *f;
  WEAR_CALL(wear_scene_field(scene, name, &f));
  int i = 0;
  while (scene->fields[i] != f)
    i++;
  free(f->data);
  free(f);
  memmove(scene->fields + i, scene->fields + i + 1,
          (size_t)(scene->nfields - i - 1) * sizeof *scene->fields);
  scene->nfields--;
  return WEAR_OK;
}

int wear_scene_has_field(const WearScene *s, const char *name) {
  for (int i = 0; s && name && i < s->nfields; i++)
    if (!strcmp(s->fields[i]->name, name))
      return 1;
  return 0;
}

int wear_scene_field_count(const WearScene *s) { return s ? s->nfields : 0; }
WearField *wear_scene_field_at(WearScene *s, int i) {
  if (!s || i < 0 || i >= s->nfields || sync_field(s, s->fields[i]) != WEAR_OK)
    return NULL;
  return s->fields[i];
}

static int resize_where(WearScene *s, int (*match)(const WearField *)) {
  for (int i = 0; i < s->nfields; i++) {
    WearField *f = s->fields[i];
    if (!match(f))
      continue;
    int64_t count;
    WEAR_CALL(wear_scene_entity_count(s, f->location, f->surface, &count));
    if (count != f->count || f->location <= WEAR_LOC_FACE)
      WEAR_CHECK(s->ctx, wear_field_resize(f, count) == WEAR_OK, WEAR_ERR_MEMORY,
                 "out of memory resizing field '%s'", f->name);
  }
  return WEAR_OK;
}

static int on_mesh(const WearField *f) { return f->location <= WEAR_LOC_FACE; }
static int on_particles(const WearField *f) { return f->location == WEAR_LOC_PARTICLE; }

int wear_scene_resize_mesh_fields(WearScene *s) { return resize_where(s, on_mesh); }

/* Particle fields follow the particle count; values of kept particles are not preserved when
 * the count changes (plugins that need per-particle history keep it themselves). */
int wear_scene_resize_particle_fields(WearScene *s) {
  for (int i = 0; i < s->nfields; i++)
    if (on_particles(s->fields[i]) && s->fields[i]->count != s->particles.n)
      WEAR_CHECK(s->ctx, wear_field_resize(s->fields[i], s->particles.n) == WEAR_OK,
                 WEAR_ERR_MEMORY, "out of memory resizing field '%s'", s->fields[i]->name);
  return WEAR_OK;
}

/* ---- mesh, particles, surfaces, materials ----------------------------------------------------- */
int wear_scene_set_mesh(WearScene *scene, WearMesh **mesh) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(scene->ctx, mesh && *mesh, WEAR_ERR_ARGUMENT, "set_mesh: no mesh given (NULL)");
  WEAR_CHECK(scene->ctx, (*mesh)->ctx == scene->ctx, WEAR_ERR_ARGUMENT,
             "the mesh belongs to another context");
  WearMesh *old = scene->mesh;
  scene->mesh = *mesh;
  *mesh = NULL;
  int rc = wear_scene_resize_mesh_fields(scene);
  wear_mesh_destroy(&old);
  return rc;
}

WearMesh *wear_scene_mesh(WearScene *scene) { return scene ? scene->mesh : NULL; }
WearParticles *wear_scene_particles(WearScene *scene) { return scene ? &scene->particles : NULL; }

static int push_surface(WearScene *scene, WearSurface *surf) {
  WearSurface **grown =
      wear_realloc_array(scene->surfaces, (size_t)scene->nsurfaces + 1, sizeof *grown);
  if (!grown) {
    wear_surface_free(surf);
    free(surf);
    return WEAR_ERROR(scene->ctx, WEAR_ERR_MEMORY, "out of memory adding a surface");
  }
  scene->surfaces = grown;
  scene->surfaces[scene->nsurfaces++] = surf;
  return WEAR_OK;
}

static int check_surface_name(WearScene *scene, const char *name) {
  WEAR_CHECK(scene->ctx, name && *name && strlen(name) < WEAR_NAME_MAX && !strchr(name, '/'),
             WEAR_ERR_ARGUMENT, "surface name '%s': 1 to %d characters, no '/'",
             name ? name : "(null)", WEAR_NAME_MAX - 1);
  WEAR_CHECK(scene->ctx, !find_surface(scene, name), WEAR_ERR_ARGUMENT,
             "a surface named '%s' already exists", name);
  return WEAR_OK;
}

int wear_scene_add_surface(WearScene *scene, const char *name, int64_t nnodes, const double *xyz,
                           int64_t ntris, const int64_t *tris, const int32_t *region,
                           WearSurface **out) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WEAR_CALL(check_surface_name(scene, name));
  WearSurface *surf = wear_calloc(1, sizeof *surf);
  WEAR_CHECK(scene->ctx, surf, WEAR_ERR_MEMORY, "out of memory adding surface '%s'", name);
  int rc = wear_surface_init(surf, name, nnodes, xyz, ntris, tris, region, scene->ctx);
  if (rc != WEAR_OK) {
    wear_surface_free(surf);
    free(surf);
    return rc;
  }
  WEAR_CALL(push_surface(scene, surf));
  if (out)
    *out = surf;
  return WEAR_OK;
}

int wear_scene_surface_from_mesh(WearScene *scene, const char *name, const char *regions,
                                 WearSurface **out) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(scene->ctx, scene->mesh, WEAR_ERR_STATE,
             "surface '%s' from the mesh: the scene has no mesh", name ? name : "");
  WEAR_CALL(check_surface_name(scene, name));
  WearSurface *surf = wear_calloc(1, sizeof *surf);
  WEAR_CHECK(scene->ctx, surf, WEAR_ERR_MEMORY, "out of memory adding surface '%s'", name);
  int rc = wear_surface_from_mesh_regions(surf, name, scene->mesh, regions, scene->ctx);
  if (rc != WEAR_OK) {
    wear_surface_free(surf);
    free(surf);
    return rc;
  }
  WEAR_CALL(push_surface(scene, surf));
  if (out)
    *out = surf;
  return WEAR_OK;
}

/* Move the validated geometry of fresh into surf (keeping its name, motion and address) and
 * give every field on surf zeroed storage of the new triangle count.  The field buffers are
 * allocated first, so running out of memory leaves everything as it was. */
static int swap_surface_geometry(WearScene *scene, WearSurface *surf, WearSurface *fresh) {
  int nf = 0;
  for (int i = 0; i < scene->nfields; i++)
    nf += scene->fields[i]->location == WEAR_LOC_SURFACE &&
          !strcmp(scene->fields[i]->surface, surf->name);
  double **data = wear_calloc((size_t)(nf > 0 ? nf : 1), sizeof *data);
  int ok = data != NULL;
  for (int i = 0, k = 0; ok && i < scene->nfields; i++) {
    WearField *f = scene->fields[i];
    if (f->location != WEAR_LOC_SURFACE || strcmp(f->surface, surf->name))
      continue;
    data[k] = wear_calloc((size_t)(fresh->ntris > 0 ? fresh->ntris : 1) * (size_t)f->ncomp,
                          sizeof(double));
    ok = data[k++] != NULL;
  }
  if (!ok) {
    for (int k = 0; data && k < nf; k++)
      free(data[k]);
    free(data);
    wear_surface_free(fresh);
    return WEAR_ERROR(scene->ctx, WEAR_ERR_MEMORY, "surface '%s': out of memory for its fields",
                      surf->name);
  }
  for (int i = 0, k = 0; i < scene->nfields; i++) {
    WearField *f = scene->fields[i];
    if (f->location != WEAR_LOC_SURFACE || strcmp(f->surface, surf->name))
      continue;
    free(f->data);
    f->data = data[k++];
    f->count = fresh->ntris;
    f->generation = wear_next_generation();
  }
  free(data);
  free(surf->xyz);
  free(surf->tris);
  free(surf->tri_region);
  surf->xyz = fresh->xyz;
  surf->tris = fresh->tris;
  surf->tri_region = fresh->tri_region;
  surf->nnodes = fresh->nnodes;
  surf->ntris = fresh->ntris;
  surf->generation = fresh->generation; /* new, from wear_surface_init */
  memset(fresh, 0, sizeof *fresh);
  return WEAR_OK;
}

static int surface_to_replace(WearScene *scene, const char *name, WearSurface **surf) {
  *surf = find_surface(scene, name);
  WEAR_CHECK(scene->ctx, *surf, WEAR_ERR_KEY, "replace surface: no surface '%s' in the scene",
             name ? name : "(null)");
  return WEAR_OK;
}

int wear_scene_replace_surface(WearScene *scene, const char *name, int64_t nnodes,
                               const double *xyz, int64_t ntris, const int64_t *tris,
                               const int32_t *region, WearSurface **out) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WearSurface *surf, fresh;
  WEAR_CALL(surface_to_replace(scene, name, &surf));
  WEAR_CALL(wear_surface_init(&fresh, surf->name, nnodes, xyz, ntris, tris, region, scene->ctx));
  WEAR_CALL(swap_surface_geometry(scene, surf, &fresh));
  if (out)
    *out = surf;
  return WEAR_OK;
}

int wear_scene_replace_surface_from_mesh(WearScene *scene, const char *name, const char *regions,
                                         WearSurface **out) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WearSurface *surf, fresh;
  WEAR_CALL(surface_to_replace(scene, name, &surf));
  WEAR_CHECK(scene->ctx, scene->mesh, WEAR_ERR_STATE,
             "replace surface '%s' from the mesh: the scene has no mesh", surf->name);
  WEAR_CALL(wear_surface_from_mesh_regions(&fresh, surf->name, scene->mesh, regions, scene->ctx));
  WEAR_CALL(swap_surface_geometry(scene, surf, &fresh));
  if (out)
    *out = surf;
  return WEAR_OK;
}

int wear_scene_surface(WearScene *scene, const char *name, WearSurface **out) {
  if (!scene || !out)
    return WEAR_ERR_ARGUMENT;
  *out = find_surface(scene, name);
  WEAR_CHECK(scene->ctx, *out, WEAR_ERR_KEY, "no surface '%s' in the scene",
             name ? name : "(null)");
  return WEAR_OK;
}

int wear_scene_surface_count(const WearScene *s) { return s ? s->nsurfaces : 0; }
WearSurface *wear_scene_surface_at(WearScene *s, int i) {
  return s && i >= 0 && i < s->nsurfaces ? s->surfaces[i] : NULL;
}

int wear_scene_add_material(WearScene *scene, const WearMaterial *m) {
  if (!scene || !m)
    return WEAR_ERR_ARGUMENT;
  WearMaterial *copy;
  WEAR_CALL(wear_material_copy(m, &copy));
  for (int i = 0; i < scene->nmaterials; i++)
    if (!strcmp(scene->materials[i]->name, m->name)) {
      wear_material_destroy(&scene->materials[i]); /* a newer definition replaces the old */
      scene->materials[i] = copy;
      return WEAR_OK;
    }
  WearMaterial **grown =
      wear_realloc_array(scene->materials, (size_t)scene->nmaterials + 1, sizeof *grown);
  if (!grown) {
    wear_material_destroy(&copy);
    return WEAR_ERROR(scene->ctx, WEAR_ERR_MEMORY, "out of memory adding a material");
  }
  scene->materials = grown;
  scene->materials[scene->nmaterials++] = copy;
  return WEAR_OK;
}

int wear_scene_material(WearScene *scene, const char *name, WearMaterial **out) {
  if (!scene || !out)
    return WEAR_ERR_ARGUMENT;
  for (int i = 0; name && i < scene->nmaterials; i++)
    if (!strcmp(scene->materials[i]->name, name)) {
      *out = scene->materials[i];
      return WEAR_OK;
    }
  *out = NULL;
  return WEAR_ERROR(scene->ctx, WEAR_ERR_KEY, "no material '%s' in the scene (%d materials)",
                    name ? name : "(null)", scene->nmaterials);
}

int wear_scene_material_count(const WearScene *s) { return s ? s->nmaterials : 0; }
WearMaterial *wear_scene_material_at(WearScene *s, int i) {
  return s && i >= 0 && i < s->nmaterials ? s->materials[i] : NULL;
}

/* ---- series --------------------------------------------------------------------------------- */
static WearSeries *find_series(WearScene *s, const char *name) {
  for (int i = 0; name && i < s->nseries; i++)
    if (!strcmp(s->series[i].name, name))
      return &s->series[i];
  return NULL;
}

int wear_scene_series_append(WearScene *scene, const char *name, const char *columns, int ncols,
                             const double *row) {
  if (!scene || !row)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = scene->ctx;
  WEAR_CHECK(ctx, name && *name && strlen(name) < WEAR_NAME_MAX && !strchr(name, '/'),
             WEAR_ERR_ARGUMENT, "series name '%s': 1 to %d characters, no '/'",
             name ? name : "(null)", WEAR_NAME_MAX - 1);
  WEAR_CHECK(ctx, ncols >= 1, WEAR_ERR_RANGE, "series '%s': ncols = %d: must be >= 1", name,
             ncols);
  WearSeries *ser = find_series(scene, name);
  if (!ser) {
    WearSeries *grown =
        wear_realloc_array(scene->series, (size_t)scene->nseries + 1, sizeof *grown);
    WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "out of memory adding series '%s'", name);
    scene->series = grown;
    ser = &scene->series[scene->nseries];
    memset(ser, 0, sizeof *ser);
    wear_strlcpy(ser->name, name, sizeof ser->name);
    ser->columns = wear_strdup(columns);
    WEAR_CHECK(ctx, ser->columns, WEAR_ERR_MEMORY, "out of memory");
    ser->ncols = ncols;
    scene->nseries++;
  }
  WEAR_CHECK(ctx, ser->ncols == ncols && !strcmp(ser->columns, columns ? columns : ""),
             WEAR_ERR_ARGUMENT, "series '%s' has columns '%s' (%d); a row came with '%s' (%d)",
             name, ser->columns, ser->ncols, columns ? columns : "", ncols);
  if (ser->nrows == ser->cap) {
    int64_t cap = ser->cap ? 2 * ser->cap : 16;
    double *g = wear_realloc_array(ser->data, (size_t)cap * (size_t)ncols, sizeof *g);
    WEAR_CHECK(ctx, g, WEAR_ERR_MEMORY, "out of memory growing series '%s'", name);
    ser->data = g;
    ser->cap = cap;
  }
  memcpy(ser->data + ser->nrows * ncols, row, (size_t)ncols * sizeof *row);
  ser->nrows++;
  return WEAR_OK;
}

int wear_scene_series(WearScene *scene, const char *name, int64_t *nrows, int *ncols,
                      const double **data, const char **columns) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WearSeries *ser = find_series(scene, name);
  WEAR_CHECK(scene->ctx, ser, WEAR_ERR_KEY, "no series '%s' in the scene",
             name ? name : "(null)");
  if (nrows)
    *nrows = ser->nrows;
  if (ncols)
    *ncols = ser->ncols;
  if (data)
    *data = ser->data;
  if (columns)
    *columns = ser->columns;
  return WEAR_OK;
}

int wear_scene_series_count(const WearScene *s) { return s ? s->nseries : 0; }
const char *wear_scene_series_name(const WearScene *s, int i) {
  return s && i >= 0 && i < s->nseries ? s->series[i].name : NULL;
}

/* ---- effects ---------------------------------------------------------------------------------- */
int wear_scene_add_effect(WearScene *scene, const char *instance, const char *plugin,
                          WearEffect **out) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = scene->ctx;
  WEAR_CHECK(ctx, !scene->is_setup, WEAR_ERR_STATE,
             "effect '%s' added after setup: add every effect before wear_scene_setup",
             instance ? instance : "");
  WEAR_CHECK(ctx, instance && *instance && strlen(instance) < WEAR_NAME_MAX &&
                      !strchr(instance, '/'),
             WEAR_ERR_ARGUMENT, "effect name '%s': 1 to %d characters, no '/'",
             instance ? instance : "(null)", WEAR_NAME_MAX - 1);
  WEAR_CHECK(ctx, plugin && *plugin && strlen(plugin) < WEAR_NAME_MAX, WEAR_ERR_ARGUMENT,
             "effect '%s': plugin name empty or too long", instance);
  for (int i = 0; i < scene->neffects; i++)
    WEAR_CHECK(ctx, strcmp(scene->effects[i]->instance, instance), WEAR_ERR_ARGUMENT,
               "the scene already has an effect named '%s'", instance);
  WearEffect **grown =
      wear_realloc_array(scene->effects, (size_t)scene->neffects + 1, sizeof *grown);
  WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "out of memory adding effect '%s'", instance);
  scene->effects = grown;
  WearEffect *e = wear_calloc(1, sizeof *e);
  WEAR_CHECK(ctx, e, WEAR_ERR_MEMORY, "out of memory adding effect '%s'", instance);
  e->scene = scene;
  wear_strlcpy(e->instance, instance, sizeof e->instance);
  wear_strlcpy(e->plugin, plugin, sizeof e->plugin);
  scene->effects[scene->neffects++] = e;
  if (out)
    *out = e;
  return WEAR_OK;
}

int wear_scene_effect_count(const WearScene *s) { return s ? s->neffects : 0; }
WearEffect *wear_scene_effect_at(WearScene *s, int i) {
  return s && i >= 0 && i < s->neffects ? s->effects[i] : NULL;
}

int wear_scene_clock(WearScene *s, int kind, double *value) {
  double v = 0; /* clocks never run backwards from 0 (the core refuses a negative advance) */
  int found = 0;
  for (int i = 0; i < wear_scene_effect_count(s); i++)
    if (wear_effect_clock_kind(s->effects[i]) == kind) {
      v = fmax(v, wear_effect_clock(s->effects[i]));
      found = 1;
    }
  if (value)
    *value = v;
  return found;
}

int wear_scene_effect(WearScene *scene, const char *instance, WearEffect **out) {
  if (!scene || !out)
    return WEAR_ERR_ARGUMENT;
  for (int i = 0; instance && i < scene->neffects; i++)
    if (!strcmp(scene->effects[i]->instance, instance)) {
      *out = scene->effects[i];
      return WEAR_OK;
    }
  *out = NULL;
  return WEAR_ERROR(scene->ctx, WEAR_ERR_KEY, "no effect '%s' in the scene",
                    instance ? instance : "(null)");
}

/* The field names an effect requires or provides: literal names, or "@key" for the
 * comma-separated names in string parameter key. */
typedef struct NameList {
  char names[32][WEAR_NAME_MAX];
  int n;
} NameList;

static void resolve_fields(const WearEffect *e, const char *const *list, NameList *out) {
  out->n = 0;
  for (int i = 0; list && list[i]; i++) {
    if (list[i][0] != '@') {
      if (out->n < 32)
        wear_strlcpy(out->names[out->n++], list[i], WEAR_NAME_MAX);
      continue;
    }
    char buf[1024];
    wear_strlcpy(buf, wear_effect_string(e, list[i] + 1), sizeof buf);
    for (char *save = NULL, *tok = strtok_r(buf, ", ", &save); tok && out->n < 32;
         tok = strtok_r(NULL, ", ", &save))
      wear_strlcpy(out->names[out->n++], tok, WEAR_NAME_MAX);
  }
}

static int list_has(const NameList *l, const char *name) {
  for (int i = 0; i < l->n; i++)
    if (!strcmp(l->names[i], name))
      return 1;
  return 0;
}

/* Order effects so that every provider runs before those that require its fields (stable:
 * ties keep the order the scene listed them in).  Fields the scene already holds need no
 * provider. */
static int order_effects(WearScene *s) {
  int n = s->neffects;
  if (n == 0)
    return WEAR_OK;
  NameList *req = wear_calloc((size_t)n, sizeof *req), *prov = wear_calloc((size_t)n, sizeof *prov);
  char *edge = wear_calloc((size_t)n * (size_t)n, 1); /* edge[a*n+b]: a before b */
  int *indeg = wear_calloc((size_t)n, sizeof *indeg), *done = wear_calloc((size_t)n, sizeof *done);
  WearEffect **order = wear_calloc((size_t)n, sizeof *order);
  int rc = WEAR_OK;
  if (!req || !prov || !edge || !indeg || !done || !order) {
    rc = WEAR_ERROR(s->ctx, WEAR_ERR_MEMORY, "out of memory ordering effects");
    goto out;
  }
  for (int i = 0; i < n; i++) {
    resolve_fields(s->effects[i], s->effects[i]->module->desc->requires, &req[i]);
    resolve_fields(s->effects[i], s->effects[i]->module->desc->provides, &prov[i]);
  }
  for (int b = 0; b < n && rc == WEAR_OK; b++)
    for (int k = 0; k < req[b].n && rc == WEAR_OK; k++) {
      const char *f = req[b].names[k];
      int found = 0;
      for (int a = 0; a < n; a++)
        if (a != b && list_has(&prov[a], f)) {
          found = 1;
          if (!edge[a * n + b]) {
            edge[a * n + b] = 1;
            indeg[b]++;
          }
        }
      if (!found && !list_has(&prov[b], f)) {
        WearField *fld = NULL;
        for (int i = 0; i < s->nfields; i++)
          if (!strcmp(s->fields[i]->name, f))
            fld = s->fields[i];
        if (!fld)
          rc = WEAR_ERROR(s->ctx, WEAR_ERR_DEPENDENCY,
                          "effect '%s' requires field '%s', which no effect of the scene "
                          "provides and the scene does not hold",
                          s->effects[b]->instance, f);
      }
    }
  for (int placed = 0; placed < n && rc == WEAR_OK; placed++) {
    int pick = -1;
    for (int i = 0; i < n && pick < 0; i++)
      if (!done[i] && indeg[i] == 0)
        pick = i;
    if (pick < 0) {
      char names[512] = "";
      for (int i = 0; i < n; i++)
        if (!done[i]) {
          size_t used = strlen(names);
          snprintf(names + used, sizeof names - used, "%s%s", used ? " -> " : "",
                   s->effects[i]->instance);
        }
      rc = WEAR_ERROR(s->ctx, WEAR_ERR_DEPENDENCY,
                      "effects form a cycle through their required and provided fields: %s",
                      names);
      break;
    }
    done[pick] = 1;
    order[placed] = s->effects[pick];
    for (int b = 0; b < n; b++)
      if (edge[pick * n + b])
        indeg[b]--;
  }
  if (rc == WEAR_OK)
    memcpy(s->effects, order, (size_t)n * sizeof *order);
out:
  free(req);
  free(prov);
  free(edge);
  free(indeg);
  free(done);
  free(order);
  return rc;
}

static void note_plugin(WearScene *s, const char *name) {
  char want[WEAR_NAME_MAX + 2];
  snprintf(want, sizeof want, ",%s,", name);
  char have[sizeof s->plugins_opened + 2];
  snprintf(have, sizeof have, ",%s,", s->plugins_opened);
  if (strstr(have, want))
    return;
  size_t used = strlen(s->plugins_opened);
  snprintf(s->plugins_opened + used, sizeof s->plugins_opened - used, "%s%s", used ? "," : "",
           name);
}

static int has_pending(const WearScene *s, const WearEffect *e) {
  for (int i = 0; i < s->npending; i++)
    if (!strcmp(s->pending_names[i], e->instance))
      return 1;
  return 0;
}

static int apply_pending(WearScene *s, WearEffect *e) {
  for (int i = 0; i < s->npending; i++) {
    if (strcmp(s->pending_names[i], e->instance))
      continue;
    e->clock = s->pending_clock[i];
    e->calls = s->pending_calls[i];
    if (s->pending_state[i].n) {
      WEAR_CHECK(s->ctx, e->module->desc->restore, WEAR_ERR_PLUGIN,
                 "effect '%s': the checkpoint holds state but plugin %s cannot restore it",
                 e->instance, e->plugin);
      int rc = e->module->desc->restore(e, e->state, s->pending_state[i].data,
                                        s->pending_state[i].n);
      if (rc != WEAR_OK)
        return rc;
    }
  }
  return WEAR_OK;
}

int wear_scene_setup(WearScene *scene) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  if (scene->is_setup)
    return WEAR_OK;
  WearCtx *ctx = scene->ctx;
  /* 1. load exactly the plugins the effects name, and validate their parameters */
  for (int i = 0; i < scene->neffects; i++) {
    WearEffect *e = scene->effects[i];
    if (!e->module) {
      int rc = wear_plugin_load(ctx, e->plugin, &e->module);
      if (rc != WEAR_OK) {
        char msg[sizeof ctx->message];
        wear_strlcpy(msg, ctx->message, sizeof msg);
        return WEAR_ERROR(ctx, rc, "effect '%s': %s", e->instance, msg);
      }
      note_plugin(scene, e->plugin);
    }
    WEAR_CALL(wear_effect_validate(e));
  }
  /* 2. order them from requires/provides */
  WEAR_CALL(order_effects(scene));
  /* 3. create and set up each, in order (a provider's fields exist before a requirer's setup) */
  for (int i = 0; i < scene->neffects; i++) {
    WearEffect *e = scene->effects[i];
    const WearPluginDescriptor *d = e->module->desc;
    if (!e->created) {
      e->state = NULL;
      int rc = d->create ? d->create(e, &e->state) : WEAR_OK;
      if (rc != WEAR_OK)
        return rc;
      e->created = 1;
    }
    e->restarting = has_pending(scene, e);
    int rc = d->setup ? d->setup(e, e->state, scene) : WEAR_OK;
    if (rc == WEAR_OK)
      rc = apply_pending(scene, e);
    e->restarting = 0;
    if (rc != WEAR_OK)
      return rc;
  }
  scene->is_setup = 1;
  wear_log(ctx, WEAR_LOG_INFO, "scene set up: %d effect(s), plugins %s", scene->neffects,
           scene->plugins_opened[0] ? scene->plugins_opened : "none");
  return WEAR_OK;
}

int wear_scene_is_setup(const WearScene *s) { return s ? s->is_setup : 0; }
const char *wear_scene_plugins(const WearScene *s) { return s ? s->plugins_opened : ""; }

int wear_scene_set_observer(WearScene *scene, WearObserverFn fn, void *user) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  scene->observer = fn;
  scene->observer_user = user;
  return WEAR_OK;
}

int wear_scene_step(WearScene *scene) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(scene->ctx, scene->is_setup, WEAR_ERR_STATE,
             "wear_scene_step before wear_scene_setup");
  for (int i = 0; i < scene->neffects; i++) {
    WearEffect *e = scene->effects[i];
    const WearPluginDescriptor *d = e->module->desc;
    double advance = d->clock == WEAR_CLOCK_ONCE ? 1.0 : 0.0;
    if (d->step) {
      int rc = d->step(e, e->state, scene, &advance);
      if (rc != WEAR_OK) {
        if (wear_ctx_last_status(scene->ctx) == WEAR_OK)
          wear_effect_error(e, rc, "step failed with %s", wear_status_name(rc));
        return rc;
      }
      WEAR_CHECK(scene->ctx, isfinite(advance) && advance >= 0, WEAR_ERR_PLUGIN,
                 "effect '%s': plugin %s advanced its clock by %g: must be finite and >= 0",
                 e->instance, e->plugin, advance);
    }
    e->clock += advance;
    e->calls++;
    WEAR_CALL(wear_scene_resize_particle_fields(scene));
  }
  scene->steps++;
  if (scene->observer && scene->observer(scene->observer_user, scene, scene->steps))
    return WEAR_ERROR(scene->ctx, WEAR_ERR_CANCELLED,
                      "cancelled by the observer after step %" PRId64 " (results kept)",
                      scene->steps);
  return WEAR_OK;
}

int wear_scene_run(WearScene *scene, int64_t nsteps) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(scene->ctx, nsteps >= 0, WEAR_ERR_RANGE,
             "run: nsteps = %" PRId64 " steps: must be >= 0", nsteps);
  for (int64_t i = 0; i < nsteps; i++)
    WEAR_CALL(wear_scene_step(scene));
  return WEAR_OK;
}

int64_t wear_scene_step_count(const WearScene *s) { return s ? s->steps : 0; }

int wear_scene_set_step_count(WearScene *s, int64_t steps) {
  s->steps = steps;
  return WEAR_OK;
}

int wear_scene_add_pending_state(WearScene *s, const char *instance, double clock, int64_t calls,
                                 const void *data, size_t n) {
  size_t k = (size_t)s->npending + 1;
  WearBlob *b = wear_realloc_array(s->pending_state, k, sizeof *b);
  if (b)
    s->pending_state = b;
  char(*names)[WEAR_NAME_MAX] = wear_realloc_array(s->pending_names, k, sizeof *names);
  if (names)
    s->pending_names = names;
  double *c = wear_realloc_array(s->pending_clock, k, sizeof *c);
  if (c)
    s->pending_clock = c;
  int64_t *calls_arr = wear_realloc_array(s->pending_calls, k, sizeof *calls_arr);
  if (calls_arr)
    s->pending_calls = calls_arr;
  WEAR_CHECK(s->ctx, b && names && c && calls_arr, WEAR_ERR_MEMORY, "out of memory");
  WearBlob *blob = &s->pending_state[s->npending];
  memset(blob, 0, sizeof *blob);
  WEAR_CHECK(s->ctx, wear_blob_append(blob, data, n) == WEAR_OK, WEAR_ERR_MEMORY,
             "out of memory");
  wear_strlcpy(s->pending_names[s->npending], instance, WEAR_NAME_MAX);
  s->pending_clock[s->npending] = clock;
  s->pending_calls[s->npending] = calls;
  s->npending++;
  return WEAR_OK;
}
