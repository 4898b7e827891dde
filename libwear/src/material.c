/* Materials: a name, a kind and properties by dotted key, each a number, a table of numbers
 * with its unit, or a string.  Files are TOML (the subset toml_lite.c reads); the format and
 * the unit convention are documented in data/README.md:
 *   - top-level strings `name` and `kind` are required;
 *   - every numeric property gets its unit from the [units] table, whose keys are property
 *     keys or prefixes of them ("composition" covers composition.C, composition.Mn, ...; the
 *     longest match wins);
 *   - a property that depends on temperature is a pair X.temperature (K, increasing) and
 *     X.value of equal length. */
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>

#include "internal.h"
#include "wear_config.h"

#define MATERIAL_FILE_MAX (16 * 1024 * 1024) /* far above any material file */

static void describe_errno(int err, char *buf, size_t n) {
  if (strerror_r(err, buf, n) != 0) /* XSI strerror_r: thread-safe, one context per thread */
    snprintf(buf, n, "error %d", err);
}

/* ---- lifetime -------------------------------------------------------------------------------- */
static void prop_clear(WearProperty *p) {
  free(p->values);
  free(p->text);
  p->values = NULL;
  p->text = NULL;
}

static int check_name(WearCtx *ctx, const char *what, const char *s) {
  WEAR_CHECK(ctx, s && *s, WEAR_ERR_ARGUMENT, "material %s is NULL or empty", what);
  WEAR_CHECK(ctx, strlen(s) < WEAR_NAME_MAX, WEAR_ERR_RANGE,
             "material %s '%.80s...' is longer than %d characters", what, s, WEAR_NAME_MAX - 1);
  return WEAR_OK;
}

static int material_new(WearCtx *ctx, WearMaterial **out) {
  WearMaterial *m = wear_calloc(1, sizeof *m);
  WEAR_CHECK(ctx, m, WEAR_ERR_MEMORY, "out of memory creating a material");
  wear_ctx_ref(ctx);
  m->ctx = ctx;
  *out = m;
  return WEAR_OK;
}

int wear_material_create(WearCtx *ctx, const char *name, const char *kind, WearMaterial **out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "material_create: out is NULL");
  *out = NULL;
  WEAR_CALL(check_name(ctx, "name", name));
  WEAR_CALL(check_name(ctx, "kind", kind));
  WearMaterial *m = NULL;
  WEAR_CALL(material_new(ctx, &m));
  wear_strlcpy(m->name, name, sizeof m->name);
  wear_strlcpy(m->kind, kind, sizeof m->kind);
  *out = m;
  wear_ctx_ok(ctx);
  return WEAR_OK;
}

void wear_material_destroy(WearMaterial **m) {
  if (!m || !*m)
    return;
  WearMaterial *mat = *m;
  for (int i = 0; i < mat->nprops; i++)
    prop_clear(&mat->props[i]);
  free(mat->props);
  wear_ctx_unref(mat->ctx);
  free(mat);
  *m = NULL;
}

int wear_material_copy(const WearMaterial *src, WearMaterial **out) {
  if (!src || !out)
    return src ? WEAR_ERROR(src->ctx, WEAR_ERR_ARGUMENT, "material_copy: out is NULL")
               : WEAR_ERR_ARGUMENT;
  *out = NULL;
  WearMaterial *m = NULL;
  WEAR_CALL(material_new(src->ctx, &m));
  memcpy(m->name, src->name, sizeof m->name);
  memcpy(m->kind, src->kind, sizeof m->kind);
  memcpy(m->source, src->source, sizeof m->source);
  if (src->nprops) {
    m->props = wear_calloc((size_t)src->nprops, sizeof *m->props);
    if (!m->props) {
      wear_material_destroy(&m);
      return WEAR_ERROR(src->ctx, WEAR_ERR_MEMORY, "out of memory copying material '%s'",
                        src->name);
    }
  }
  for (int i = 0; i < src->nprops; i++) {
    const WearProperty *p = &src->props[i];
    WearProperty *q = &m->props[i];
    memcpy(q->key, p->key, sizeof q->key);
    memcpy(q->unit, p->unit, sizeof q->unit);
    q->n = p->n;
    m->nprops = i + 1; /* so that destroy frees what was copied so far */
    if (p->n >= 0) {
      q->values = wear_calloc((size_t)p->n, sizeof *q->values);
      if (q->values && p->n)
        memcpy(q->values, p->values, (size_t)p->n * sizeof *q->values);
    } else {
      q->text = wear_strdup(p->text);
    }
    if (p->n >= 0 ? !q->values : !q->text) {
      wear_material_destroy(&m);
      return WEAR_ERROR(src->ctx, WEAR_ERR_MEMORY, "out of memory copying material '%s'",
                        src->name);
    }
  }
  *out = m;
  return WEAR_OK;
}

/* ---- properties ------------------------------------------------------------------------------ */
static WearProperty *find_prop(const WearMaterial *m, const char *key) {
  for (int i = 0; i < m->nprops; i++)
    if (!strcmp(m->props[i].key, key))
      return &m->props[i];
  return NULL;
}

/* Unknown key: name the closest one, as a typo is the usual cause. */
static int unknown_key(const WearMaterial *m, const char *key) {
  int best = -1, dist = INT_MAX;
  for (int i = 0; i < m->nprops; i++) {
    int d = wear_edit_distance(key, m->props[i].key);
    if (d < dist) {
      dist = d;
      best = i;
    }
  }
  if (best < 0)
    return WEAR_ERROR(m->ctx, WEAR_ERR_KEY, "material '%s' has no property '%s' (it has none)",
                      m->name, key);
  return WEAR_ERROR(m->ctx, WEAR_ERR_KEY, "material '%s' has no property '%s' (closest: '%s')",
                    m->name, key, m->props[best].key);
}

/* The slot for key: the existing one emptied, or a new one at the end. */
static int prop_slot(WearMaterial *m, const char *key, const char *unit, WearProperty **out) {
  WEAR_CHECK(m->ctx, key && *key, WEAR_ERR_ARGUMENT, "material '%s': empty property key",
             m->name);
  WEAR_CHECK(m->ctx, strlen(key) < sizeof m->props[0].key, WEAR_ERR_RANGE,
             "material '%s': property key '%.60s...' longer than %d characters", m->name, key,
             (int)sizeof m->props[0].key - 1);
  WEAR_CHECK(m->ctx, strlen(unit) < sizeof m->props[0].unit, WEAR_ERR_RANGE,
             "material '%s': unit '%s' of '%s' longer than %d characters", m->name, unit, key,
             (int)sizeof m->props[0].unit - 1);
  WearProperty *p = find_prop(m, key);
  if (!p) {
    WEAR_CHECK(m->ctx, m->nprops < INT_MAX, WEAR_ERR_RANGE, "too many properties");
    WearProperty *grown = wear_realloc_array(m->props, (size_t)m->nprops + 1, sizeof *grown);
    WEAR_CHECK(m->ctx, grown, WEAR_ERR_MEMORY, "out of memory adding property '%s'", key);
    m->props = grown;
    p = &m->props[m->nprops++];
    memset(p, 0, sizeof *p);
    wear_strlcpy(p->key, key, sizeof p->key);
    p->n = 0;
    p->values = NULL;
    p->text = NULL;
  }
  *out = p;
  return WEAR_OK;
}

static int set_numbers(WearMaterial *m, const char *key, const char *unit, int n,
                       const double *values) {
  if (!unit)
    unit = "";
  WEAR_CHECK(m->ctx, n >= 0 && (n == 0 || values), WEAR_ERR_ARGUMENT,
             "material '%s': property '%s' with %d values and values %s", m->name,
             key ? key : "(null)", n, values ? "given" : "NULL");
  for (int i = 0; i < n; i++)
    WEAR_CHECK(m->ctx, isfinite(values[i]), WEAR_ERR_RANGE,
               "material '%s': property '%s' value %d is %g: material data must be finite",
               m->name, key ? key : "(null)", i, values[i]);
  /* Allocate before touching the slot, so a failure leaves the old value intact. */
  double *copy = wear_calloc((size_t)n, sizeof *copy);
  WEAR_CHECK(m->ctx, copy, WEAR_ERR_MEMORY, "out of memory setting property '%s'",
             key ? key : "(null)");
  if (n)
    memcpy(copy, values, (size_t)n * sizeof *copy);
  WearProperty *p;
  int rc = prop_slot(m, key, unit, &p);
  if (rc != WEAR_OK) {
    free(copy);
    return rc;
  }
  prop_clear(p);
  p->values = copy;
  p->n = n;
  wear_strlcpy(p->unit, unit, sizeof p->unit);
  return WEAR_OK;
}

static int set_text(WearMaterial *m, const char *key, const char *value) {
  WEAR_CHECK(m->ctx, value, WEAR_ERR_ARGUMENT, "material '%s': string property '%s' is NULL",
             m->name, key ? key : "(null)");
  char *copy = wear_strdup(value);
  WEAR_CHECK(m->ctx, copy, WEAR_ERR_MEMORY, "out of memory setting property '%s'",
             key ? key : "(null)");
  WearProperty *p;
  int rc = prop_slot(m, key, "", &p);
  if (rc != WEAR_OK) {
    free(copy);
    return rc;
  }
  prop_clear(p);
  p->text = copy;
  p->n = -1;
  p->unit[0] = '\0';
  return WEAR_OK;
}

int wear_material_set(WearMaterial *m, const char *key, const char *unit, int n,
                      const double *values) {
  if (!m)
    return WEAR_ERR_ARGUMENT;
  WEAR_CALL(set_numbers(m, key, unit, n, values));
  wear_ctx_ok(m->ctx);
  return WEAR_OK;
}

int wear_material_set_string(WearMaterial *m, const char *key, const char *value) {
  if (!m)
    return WEAR_ERR_ARGUMENT;
  WEAR_CALL(set_text(m, key, value));
  wear_ctx_ok(m->ctx);
  return WEAR_OK;
}

const char *wear_material_name(const WearMaterial *m) { return m ? m->name : ""; }
const char *wear_material_kind(const WearMaterial *m) { return m ? m->kind : ""; }

/* A string property reads as n = -1, values NULL and unit "". */
int wear_material_get(const WearMaterial *m, const char *key, int *n, const double **values,
                      const char **unit) {
  if (!m)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(m->ctx, key, WEAR_ERR_ARGUMENT, "material_get: key is NULL");
  const WearProperty *p = find_prop(m, key);
  if (!p)
    return unknown_key(m, key);
  if (n)
    *n = p->n;
  if (values)
    *values = p->n >= 0 ? p->values : NULL;
  if (unit)
    *unit = p->unit;
  wear_ctx_ok(m->ctx);
  return WEAR_OK;
}

int wear_material_real(const WearMaterial *m, const char *key, double *value) {
  if (!m)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(m->ctx, key && value, WEAR_ERR_ARGUMENT, "material_real: key or value is NULL");
  const WearProperty *p = find_prop(m, key);
  if (!p)
    return unknown_key(m, key);
  WEAR_CHECK(m->ctx, p->n >= 0, WEAR_ERR_ARGUMENT,
             "property '%s' of material '%s' is a string, not a number", key, m->name);
  WEAR_CHECK(m->ctx, p->n == 1, WEAR_ERR_ARGUMENT,
             "property '%s' of material '%s' is a table of %d values, not one number "
             "(use wear_material_get)", key, m->name, p->n);
  *value = p->values[0];
  wear_ctx_ok(m->ctx);
  return WEAR_OK;
}

int wear_material_string(const WearMaterial *m, const char *key, const char **value) {
  if (!m)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(m->ctx, key && value, WEAR_ERR_ARGUMENT, "material_string: key or value is NULL");
  const WearProperty *p = find_prop(m, key);
  if (!p)
    return unknown_key(m, key);
  WEAR_CHECK(m->ctx, p->n < 0, WEAR_ERR_ARGUMENT,
             "property '%s' of material '%s' is a number, not a string", key, m->name);
  *value = p->text;
  wear_ctx_ok(m->ctx);
  return WEAR_OK;
}

int wear_material_key_count(const WearMaterial *m) { return m ? m->nprops : 0; }

const char *wear_material_key(const WearMaterial *m, int index) {
  return m && index >= 0 && index < m->nprops ? m->props[index].key : NULL;
}

/* ---- loading --------------------------------------------------------------------------------- */
typedef struct UnitEntry {
  char key[128];
  char unit[32];
  int used;
} UnitEntry;

typedef struct LoadState {
  WearMaterial *m;
  const char *path;
  int have_name, have_kind;
  UnitEntry *units;
  int nunits;
} LoadState;

static int load_entry(void *user, const char *key, int n, const double *values,
                      const char *text) {
  LoadState *st = user;
  WearMaterial *m = st->m;
  WearCtx *ctx = m->ctx;
  if (!strcmp(key, "name") || !strcmp(key, "kind")) {
    int is_name = key[0] == 'n';
    WEAR_CHECK(ctx, n < 0, WEAR_ERR_FORMAT, "%s: '%s' must be a string", st->path, key);
    WEAR_CHECK(ctx, *text && strlen(text) < WEAR_NAME_MAX, WEAR_ERR_FORMAT,
               "%s: '%s' must have 1 to %d characters", st->path, key, WEAR_NAME_MAX - 1);
    wear_strlcpy(is_name ? m->name : m->kind, text, WEAR_NAME_MAX);
    *(is_name ? &st->have_name : &st->have_kind) = 1;
    return WEAR_OK;
  }
  WEAR_CHECK(ctx, strcmp(key, "units"), WEAR_ERR_FORMAT,
             "%s: 'units' must be a table of unit strings", st->path);
  if (!strncmp(key, "units.", 6)) {
    const char *target = key + 6;
    WEAR_CHECK(ctx, n < 0, WEAR_ERR_FORMAT, "%s: the unit of '%s' must be a string", st->path,
               target);
    WEAR_CHECK(ctx, strlen(text) < sizeof st->units[0].unit, WEAR_ERR_FORMAT,
               "%s: unit '%s' of '%s' is longer than %d characters", st->path, text, target,
               (int)sizeof st->units[0].unit - 1);
    UnitEntry *grown = wear_realloc_array(st->units, (size_t)st->nunits + 1, sizeof *grown);
    WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "%s: out of memory", st->path);
    st->units = grown;
    UnitEntry *u = &st->units[st->nunits++];
    wear_strlcpy(u->key, target, sizeof u->key);
    wear_strlcpy(u->unit, text, sizeof u->unit);
    u->used = 0;
    return WEAR_OK;
  }
  WEAR_CHECK(ctx, !find_prop(m, key), WEAR_ERR_FORMAT, "%s: duplicate key '%s'", st->path, key);
  return n < 0 ? set_text(m, key, text) : set_numbers(m, key, "", n, values);
}

/* Units from [units], then the checks that a file is complete and consistent. */
static int load_finish(LoadState *st) {
  WearMaterial *m = st->m;
  WearCtx *ctx = m->ctx;
  WEAR_CHECK(ctx, st->have_name, WEAR_ERR_FORMAT, "%s: missing top-level string 'name'",
             st->path);
  WEAR_CHECK(ctx, st->have_kind, WEAR_ERR_FORMAT, "%s: missing top-level string 'kind'",
             st->path);
  for (int i = 0; i < m->nprops; i++) {
    WearProperty *p = &m->props[i];
    int best = -1;
    size_t best_len = 0;
    for (int u = 0; u < st->nunits; u++) {
      const char *uk = st->units[u].key;
      size_t ul = strlen(uk);
      int exact = !strcmp(uk, p->key);
      if (exact && p->n < 0)
        return WEAR_ERROR(ctx, WEAR_ERR_FORMAT, "%s: '%s' is a string and takes no unit",
                          st->path, p->key);
      if ((exact || (!strncmp(uk, p->key, ul) && p->key[ul] == '.')) && ul >= best_len) {
        best = u;
        best_len = ul;
      }
    }
    if (p->n < 0)
      continue;
    WEAR_CHECK(ctx, best >= 0, WEAR_ERR_FORMAT,
               "%s: no unit for '%s': add it to [units] (\"1\" when dimensionless)", st->path,
               p->key);
    st->units[best].used = 1;
    wear_strlcpy(p->unit, st->units[best].unit, sizeof p->unit);
  }
  for (int u = 0; u < st->nunits; u++)
    WEAR_CHECK(ctx, st->units[u].used, WEAR_ERR_FORMAT,
               "%s: [units] names '%s', which is no numeric property of this file", st->path,
               st->units[u].key);
  /* Tables against temperature: X.value beside X.temperature in K, increasing. */
  for (int i = 0; i < m->nprops; i++) {
    const WearProperty *v = &m->props[i];
    size_t kl = strlen(v->key);
    if (kl < 6 || strcmp(v->key + kl - 6, ".value"))
      continue;
    char tkey[sizeof v->key + 8];
    snprintf(tkey, sizeof tkey, "%.*s.temperature", (int)(kl - 6), v->key);
    const WearProperty *tp = find_prop(m, tkey);
    WEAR_CHECK(ctx, tp && tp->n >= 0, WEAR_ERR_FORMAT, "%s: table '%s' has no array '%s'",
               st->path, v->key, tkey);
    WEAR_CHECK(ctx, tp->n == v->n && v->n > 0, WEAR_ERR_FORMAT,
               "%s: '%s' has %d values but '%s' has %d", st->path, v->key, v->n, tkey, tp->n);
    WEAR_CHECK(ctx, !strcmp(tp->unit, "K"), WEAR_ERR_FORMAT,
               "%s: '%s' must be in K, not '%s'", st->path, tkey, tp->unit);
    for (int k = 1; k < tp->n; k++)
      WEAR_CHECK(ctx, tp->values[k] > tp->values[k - 1], WEAR_ERR_FORMAT,
                 "%s: '%s' must increase (value %d: %g after %g)", st->path, tkey, k,
                 tp->values[k], tp->values[k - 1]);
  }
  return WEAR_OK;
}

static int read_file(WearCtx *ctx, const char *path, char **out) {
  char why[256];
  FILE *f = fopen(path, "rb");
  if (!f) {
    describe_errno(errno, why, sizeof why);
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot open material file '%s': %s", path, why);
  }
  size_t cap = 4096, len = 0;
  char *buf = malloc(cap);
  if (!buf) {
    fclose(f);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory reading '%s'", path);
  }
  for (;;) {
    if (len + 1 >= cap) {
      if (cap >= MATERIAL_FILE_MAX) {
        free(buf);
        fclose(f);
        return WEAR_ERROR(ctx, WEAR_ERR_FORMAT, "material file '%s' is larger than %d MiB",
                          path, MATERIAL_FILE_MAX >> 20);
      }
      char *grown = realloc(buf, 2 * cap);
      if (!grown) {
        free(buf);
        fclose(f);
        return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "out of memory reading '%s'", path);
      }
      buf = grown;
      cap *= 2;
    }
    size_t got = fread(buf + len, 1, cap - 1 - len, f);
    len += got;
    if (got == 0)
      break;
  }
  int failed = ferror(f);
  int err = errno;
  fclose(f);
  if (failed) {
    free(buf);
    describe_errno(err, why, sizeof why);
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot read material file '%s': %s", path, why);
  }
  buf[len] = '\0';
  if (memchr(buf, '\0', len)) {
    free(buf);
    return WEAR_ERROR(ctx, WEAR_ERR_FORMAT, "%s: NUL byte in a text file", path);
  }
  *out = buf;
  return WEAR_OK;
}

int wear_material_load(WearCtx *ctx, const char *path, WearMaterial **out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "material_load: out is NULL");
  *out = NULL;
  WEAR_CHECK(ctx, path && *path, WEAR_ERR_ARGUMENT, "material_load: empty path");
  char *text = NULL;
  WEAR_CALL(read_file(ctx, path, &text));
  WearMaterial *m = NULL;
  int rc = material_new(ctx, &m);
  if (rc != WEAR_OK) {
    free(text);
    return rc;
  }
  wear_strlcpy(m->source, path, sizeof m->source);
  LoadState st = {.m = m, .path = path};
  rc = wear_toml_parse(ctx, text, path, load_entry, &st);
  if (rc == WEAR_OK)
    rc = load_finish(&st);
  free(text);
  free(st.units);
  if (rc != WEAR_OK) {
    wear_material_destroy(&m);
    return rc;
  }
  *out = m;
  wear_ctx_ok(ctx);
  return WEAR_OK;
}

/* ---- finding by name ------------------------------------------------------------------------- */
/* A kind or name becomes part of a path: plain names only, nothing that climbs directories. */
static int plain_name(const char *s) {
  if (!s || !*s || *s == '.' || strlen(s) >= WEAR_NAME_MAX)
    return 0;
  for (const char *p = s; *p; p++)
    if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
          *p == '_' || *p == '-' || *p == '.'))
      return 0;
  return 1;
}

typedef struct NameList {
  char (*names)[WEAR_NAME_MAX];
  int n;
  char looked[1024]; /* directories searched, for the message */
} NameList;

static void list_add(NameList *l, const char *name) {
  for (int i = 0; i < l->n; i++)
    if (!strcmp(l->names[i], name))
      return;
  char(*grown)[WEAR_NAME_MAX] = wear_realloc_array(l->names, (size_t)l->n + 1, sizeof *grown);
  if (!grown)
    return; /* the list only decorates an error message */
  l->names = grown;
  wear_strlcpy(l->names[l->n++], name, WEAR_NAME_MAX);
}

/* Entries of base/sub: the stems of *.toml files (want_dirs 0) or subdirectories (1). */
static void scan_dir(NameList *l, const char *base, const char *sub, int want_dirs) {
  char dir[PATH_MAX];
  if (snprintf(dir, sizeof dir, "%s/%s", base, sub) >= (int)sizeof dir)
    return;
  /* The same directory may come from code and from WEAR_DATA_PATH: name it once. */
  size_t used = strlen(l->looked), dl = strlen(dir);
  int seen = 0;
  for (const char *p = l->looked; (p = strstr(p, dir)) != NULL; p += dl)
    if ((p == l->looked || p[-1] == ' ') && (p[dl] == ',' || p[dl] == '\0'))
      seen = 1;
  if (!seen)
    snprintf(l->looked + used, sizeof l->looked - used, "%s%s", used ? ", " : "", dir);
  DIR *d = opendir(dir);
  if (!d)
    return;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    char name[WEAR_NAME_MAX];
    size_t len = strlen(e->d_name);
    if (e->d_name[0] == '.' || len >= sizeof name + 5)
      continue;
    if (want_dirs) {
      char full[PATH_MAX];
      if (snprintf(full, sizeof full, "%s/%s", dir, e->d_name) >= (int)sizeof full)
        continue;
      DIR *sd = opendir(full);
      if (!sd)
        continue;
      closedir(sd);
      if (len < sizeof name)
        list_add(l, e->d_name);
    } else if (len > 5 && !strcmp(e->d_name + len - 5, ".toml") && len - 5 < sizeof name) {
      memcpy(name, e->d_name, len - 5);
      name[len - 5] = '\0';
      list_add(l, name);
    }
  }
  closedir(d);
}

static int compare_names(const void *a, const void *b) { return strcmp(a, b); }

/* Every data directory in the order wear_ctx_find_data searches them. */
static void scan_data_dirs(WearCtx *ctx, NameList *l, const char *sub, int want_dirs) {
  for (int i = 0; i < ctx->ndata_dirs; i++)
    scan_dir(l, ctx->data_dirs[i], sub, want_dirs);
  const char *env = getenv("WEAR_DATA_PATH");
  if (env && *env) {
    char *copy = wear_strdup(env);
    for (char *save = NULL, *d = copy ? strtok_r(copy, ":", &save) : NULL; d;
         d = strtok_r(NULL, ":", &save))
      scan_dir(l, d, sub, want_dirs);
    free(copy);
  }
  char inst[PATH_MAX];
  if (wear_install_dir(WEAR_DATA_DIR, inst, sizeof inst))
    scan_dir(l, inst, sub, want_dirs);
  if (l->n > 1)
    qsort(l->names, (size_t)l->n, sizeof *l->names, compare_names);
}

static void join_names(const NameList *l, const char *want, char *out, size_t n) {
  size_t used = 0;
  out[0] = '\0';
  for (int i = 0; i < l->n && used + 1 < n; i++) {
    snprintf(out + used, n - used, "%s%s", i ? ", " : "", l->names[i]);
    used = strlen(out);
  }
  if (!l->n)
    snprintf(out, n, "none");
  int best = -1, dist = INT_MAX;
  for (int i = 0; i < l->n; i++) {
    int d = wear_edit_distance(want, l->names[i]);
    if (d < dist) {
      dist = d;
      best = i;
    }
  }
  if (best >= 0 && dist <= 1 + (int)strlen(want) / 4 && used + 1 < n) /* a typo, not a guess */
    snprintf(out + used, n - used, "; did you mean '%s'?", l->names[best]);
}

static int not_found(WearCtx *ctx, const char *kind, const char *name) {
  char sub[WEAR_NAME_MAX + 16], list[512];
  NameList l = {0};
  snprintf(sub, sizeof sub, "materials/%s", kind);
  scan_data_dirs(ctx, &l, sub, 0);
  if (l.n) {
    join_names(&l, name, list, sizeof list);
    free(l.names);
    return WEAR_ERROR(ctx, WEAR_ERR_KEY, "no %s material '%s' (looked in: %s; available: %s)",
                      kind, name, l.looked, list);
  }
  free(l.names);
  NameList kinds = {0};
  scan_data_dirs(ctx, &kinds, "materials", 1);
  join_names(&kinds, kind, list, sizeof list);
  free(kinds.names);
  return WEAR_ERROR(ctx, WEAR_ERR_KEY, "no %s material '%s': no material of kind '%s' "
                    "(looked in: %s; kinds available: %s)", kind, name, kind, kinds.looked, list);
}

int wear_material_find(WearCtx *ctx, const char *kind, const char *name, WearMaterial **out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "material_find: out is NULL");
  *out = NULL;
  WEAR_CHECK(ctx, plain_name(kind), WEAR_ERR_ARGUMENT,
             "material kind '%s' is not a plain name (letters, digits, _ - .)",
             kind ? kind : "(null)");
  WEAR_CHECK(ctx, plain_name(name), WEAR_ERR_ARGUMENT,
             "material name '%s' is not a plain name (letters, digits, _ - .)",
             name ? name : "(null)");
  char rel[2 * WEAR_NAME_MAX + 32], path[PATH_MAX];
  snprintf(rel, sizeof rel, "materials/%s/%s.toml", kind, name);
  if (wear_ctx_find_data(ctx, rel, path, sizeof path) != WEAR_OK)
    return not_found(ctx, kind, name);
  WearMaterial *m = NULL;
  WEAR_CALL(wear_material_load(ctx, path, &m));
  if (strcmp(m->kind, kind) || strcmp(m->name, name)) {
    int rc = WEAR_ERROR(ctx, WEAR_ERR_FORMAT,
                        "%s declares %s material '%s': a file materials/%s/%s.toml must say "
                        "kind = \"%s\" and name = \"%s\"", path, m->kind, m->name, kind, name,
                        kind, name);
    wear_material_destroy(&m);
    return rc;
  }
  *out = m;
  wear_ctx_ok(ctx);
  return WEAR_OK;
}
