/* Effects: parameter values set by name, validated against the plugin's table at setup, read by
 * the plugin; plus the error and log helpers plugins use, and checkpoint blobs. */
#include <inttypes.h>
#include <math.h>

#include "internal.h"

static WearCtx *ectx(const WearEffect *e) { return e->scene->ctx; }

static WearParamValue *find_value(const WearEffect *e, const char *key) {
  for (int i = 0; i < e->nvalues; i++)
    if (!strcmp(e->values[i].key, key))
      return &e->values[i];
  return NULL;
}

static const WearParamSpec *find_spec(const WearEffect *e, const char *key) {
  if (!e->module)
    return NULL;
  const WearPluginDescriptor *d = e->module->desc;
  for (int i = 0; i < d->nparams; i++)
    if (!strcmp(d->params[i].name, key))
      return &d->params[i];
  return NULL;
}

/* Setting a value after setup would be ignored by the plugin: refuse instead. */
static int new_value(WearEffect *e, const char *key, int type, WearParamValue **out) {
  WearCtx *ctx = ectx(e);
  WEAR_CHECK(ctx, key && *key && strlen(key) < WEAR_NAME_MAX, WEAR_ERR_ARGUMENT,
             "effect '%s': parameter name empty or longer than %d characters", e->instance,
             WEAR_NAME_MAX - 1);
  WEAR_CHECK(ctx, !e->scene->is_setup, WEAR_ERR_STATE,
             "effect '%s': parameter '%s' set after setup; set parameters before "
             "wear_scene_setup",
             e->instance, key);
  WearParamValue *v = find_value(e, key);
  if (!v) {
    WearParamValue *grown =
        wear_realloc_array(e->values, (size_t)e->nvalues + 1, sizeof *grown);
    WEAR_CHECK(ctx, grown, WEAR_ERR_MEMORY, "out of memory");
    e->values = grown;
    v = &e->values[e->nvalues++];
    memset(v, 0, sizeof *v);
    wear_strlcpy(v->key, key, sizeof v->key);
  }
  free(v->text);
  v->text = NULL;
  v->type = type;
  *out = v;
  return WEAR_OK;
}

int wear_effect_set_real(WearEffect *e, const char *key, double value) {
  if (!e)
    return WEAR_ERR_ARGUMENT;
  WearParamValue *v;
  WEAR_CALL(new_value(e, key, WEAR_PARAM_REAL, &v));
  v->real = value;
  return WEAR_OK;
}

int wear_effect_set_int(WearEffect *e, const char *key, int64_t value) {
  if (!e)
    return WEAR_ERR_ARGUMENT;
  WearParamValue *v;
  WEAR_CALL(new_value(e, key, WEAR_PARAM_INT, &v));
  v->integer = value;
  v->real = (double)value;
  return WEAR_OK;
}

int wear_effect_set_bool(WearEffect *e, const char *key, int value) {
  if (!e)
    return WEAR_ERR_ARGUMENT;
  WearParamValue *v;
  WEAR_CALL(new_value(e, key, WEAR_PARAM_BOOL, &v));
  v->integer = value ? 1 : 0;
  v->real = (double)v->integer;
  return WEAR_OK;
}

int wear_effect_set_string(WearEffect *e, const char *key, const char *value) {
  if (!e)
    return WEAR_ERR_ARGUMENT;
  WearParamValue *v;
  WEAR_CALL(new_value(e, key, WEAR_PARAM_STRING, &v));
  v->text = wear_strdup(value);
  WEAR_CHECK(ectx(e), v->text, WEAR_ERR_MEMORY, "out of memory");
  return WEAR_OK;
}

const char *wear_effect_name(const WearEffect *e) { return e ? e->instance : ""; }
const char *wear_effect_plugin(const WearEffect *e) { return e ? e->plugin : ""; }
double wear_effect_clock(const WearEffect *e) { return e ? e->clock : 0.0; }
int wear_effect_clock_kind(const WearEffect *e) {
  return e && e->module ? e->module->desc->clock : -1;
}
WearCtx *wear_effect_ctx(WearEffect *e) { return e ? ectx(e) : NULL; }
int wear_effect_restarting(const WearEffect *e) { return e ? e->restarting : 0; }

static const char *type_name(int type) {
  static const char *const names[] = {"real", "integer", "boolean", "string"};
  return type >= 0 && type <= 3 ? names[type] : "?";
}

/* "(0, inf) s" style text of a parameter's range. */
static void range_text(const WearParamSpec *p, char *out, size_t n) {
  snprintf(out, n, "%s%g, %g%s %s", p->min_open ? "(" : "[", p->min, p->max,
           p->max_open ? ")" : "]", p->unit ? p->unit : "");
}

static int in_range(const WearParamSpec *p, double x) {
  if (isnan(x))
    return 0;
  if (p->min_open ? !(x > p->min) : !(x >= p->min))
    return 0;
  if (p->max_open ? !(x < p->max) : !(x <= p->max))
    return 0;
  return 1;
}

static int check_choice(WearEffect *e, const WearParamSpec *p, const char *text) {
  if (!p->choices)
    return WEAR_OK;
  char buf[512];
  wear_strlcpy(buf, p->choices, sizeof buf);
  const char *best = NULL;
  int bestd = 1 << 30;
  for (char *save = NULL, *c = strtok_r(buf, "|", &save); c; c = strtok_r(NULL, "|", &save)) {
    if (!strcmp(c, text))
      return WEAR_OK;
    int d = wear_edit_distance(c, text);
    if (d < bestd) {
      bestd = d;
      best = c;
    }
  }
  char hint[WEAR_NAME_MAX + 24] = "";
  if (best && bestd <= 3)
    snprintf(hint, sizeof hint, "; did you mean '%s'?", best);
  return WEAR_ERROR(ectx(e), WEAR_ERR_RANGE, "effect '%s': %s = '%s' is not one of %s%s",
                    e->instance, p->name, text, p->choices, hint);
}

/* Every value the scene set must name a parameter of the table, have a compatible type and
 * lie in range; every required string must be present. */
int wear_effect_validate(WearEffect *e) {
  WearCtx *ctx = ectx(e);
  const WearPluginDescriptor *d = e->module->desc;
  for (int i = 0; i < e->nvalues; i++) {
    WearParamValue *v = &e->values[i];
    const WearParamSpec *p = find_spec(e, v->key);
    if (!p) {
      const char *best = NULL;
      int bestd = 1 << 30;
      char known[1024] = "";
      for (int k = 0; k < d->nparams; k++) {
        int dist = wear_edit_distance(v->key, d->params[k].name);
        if (dist < bestd) {
          bestd = dist;
          best = d->params[k].name;
        }
        size_t used = strlen(known);
        snprintf(known + used, sizeof known - used, "%s%s", k ? ", " : "", d->params[k].name);
      }
      if (best)
        return WEAR_ERROR(ctx, WEAR_ERR_KEY,
                          "effect '%s' (plugin %s): unknown parameter '%s'; did you mean "
                          "'%s'? (known: %s)",
                          e->instance, e->plugin, v->key, best, known);
      return WEAR_ERROR(ctx, WEAR_ERR_KEY,
                        "effect '%s' (plugin %s): unknown parameter '%s' (it takes none)",
                        e->instance, e->plugin, v->key);
    }
    char range[160];
    range_text(p, range, sizeof range);
    switch (p->type) {
    case WEAR_PARAM_REAL:
      WEAR_CHECK(ctx, v->type == WEAR_PARAM_REAL || v->type == WEAR_PARAM_INT, WEAR_ERR_ARGUMENT,
                 "effect '%s': %s must be a real number in %s, got a %s", e->instance, p->name,
                 p->unit, type_name(v->type));
      WEAR_CHECK(ctx, in_range(p, v->real), WEAR_ERR_RANGE,
                 "effect '%s': %s = %g %s is out of range: allowed %s (%s)", e->instance,
                 p->name, v->real, p->unit, range, p->doc ? p->doc : "");
      break;
    case WEAR_PARAM_INT:
      if (v->type == WEAR_PARAM_REAL && v->real == floor(v->real) && fabs(v->real) < 9e15) {
        v->integer = (int64_t)v->real;
        v->type = WEAR_PARAM_INT;
      }
      WEAR_CHECK(ctx, v->type == WEAR_PARAM_INT, WEAR_ERR_ARGUMENT,
                 "effect '%s': %s must be an integer in %s, got a %s", e->instance, p->name,
                 range, type_name(v->type));
      WEAR_CHECK(ctx, in_range(p, (double)v->integer), WEAR_ERR_RANGE,
                 "effect '%s': %s = %" PRId64 " %s is out of range: allowed %s (%s)",
                 e->instance, p->name, v->integer, p->unit, range, p->doc ? p->doc : "");
      break;
    case WEAR_PARAM_BOOL:
      WEAR_CHECK(ctx,
                 v->type == WEAR_PARAM_BOOL ||
                     (v->type == WEAR_PARAM_INT && (v->integer == 0 || v->integer == 1)),
                 WEAR_ERR_ARGUMENT, "effect '%s': %s must be true or false, got a %s",
                 e->instance, p->name, type_name(v->type));
      break;
    case WEAR_PARAM_STRING:
      WEAR_CHECK(ctx, v->type == WEAR_PARAM_STRING, WEAR_ERR_ARGUMENT,
                 "effect '%s': %s must be a string, got a %s", e->instance, p->name,
                 type_name(v->type));
      WEAR_CALL(check_choice(e, p, v->text));
      break;
    }
    v->used = 1;
  }
  for (int k = 0; k < d->nparams; k++) {
    const WearParamSpec *p = &d->params[k];
    if (p->type == WEAR_PARAM_STRING && !p->def_str && !find_value(e, p->name))
      return WEAR_ERROR(ctx, WEAR_ERR_KEY, "effect '%s' (plugin %s): parameter '%s' is required (%s)",
                        e->instance, e->plugin, p->name, p->doc ? p->doc : "");
  }
  return WEAR_OK;
}

double wear_effect_real(const WearEffect *e, const char *key) {
  const WearParamValue *v = e ? find_value(e, key) : NULL;
  if (v)
    return v->type == WEAR_PARAM_INT || v->type == WEAR_PARAM_BOOL ? (double)v->integer : v->real;
  const WearParamSpec *p = e ? find_spec(e, key) : NULL;
  return p ? p->def : NAN;
}

int64_t wear_effect_int(const WearEffect *e, const char *key) {
  const WearParamValue *v = e ? find_value(e, key) : NULL;
  if (v)
    return v->type == WEAR_PARAM_REAL ? (int64_t)v->real : v->integer;
  const WearParamSpec *p = e ? find_spec(e, key) : NULL;
  return p ? (int64_t)p->def : 0;
}

int wear_effect_bool(const WearEffect *e, const char *key) {
  return wear_effect_int(e, key) != 0;
}

const char *wear_effect_string(const WearEffect *e, const char *key) {
  const WearParamValue *v = e ? find_value(e, key) : NULL;
  if (v && v->type == WEAR_PARAM_STRING)
    return v->text;
  const WearParamSpec *p = e ? find_spec(e, key) : NULL;
  return p && p->def_str ? p->def_str : "";
}

int wear_effect_is_set(const WearEffect *e, const char *key) {
  return e && find_value(e, key) != NULL;
}

int wear_effect_error(WearEffect *e, int status, const char *fmt, ...) {
  if (!e)
    return status;
  char text[1400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  WearCtx *ctx = ectx(e);
  ctx->status = status;
  snprintf(ctx->message, sizeof ctx->message, "effect '%s' (plugin %s): %s", e->instance,
           e->plugin, text);
  return status;
}

void wear_effect_log(WearEffect *e, int level, const char *fmt, ...) {
  if (!e)
    return;
  char text[1400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  wear_log(ectx(e), level, "%s: %s", e->instance, text);
}

/* ---- serialised parameters: one "key<TAB>type<TAB>value" line each, strings escaped -------- */
static int text_append(char **buf, size_t *len, size_t *cap, const char *s, size_t n) {
  if (*len + n + 1 > *cap) {
    size_t nc = (*cap ? *cap * 2 : 256) + n;
    char *g = realloc(*buf, nc);
    if (!g)
      return WEAR_ERR_MEMORY;
    *buf = g;
    *cap = nc;
  }
  memcpy(*buf + *len, s, n);
  *len += n;
  (*buf)[*len] = '\0';
  return WEAR_OK;
}

int wear_effect_params_text(const WearEffect *e, char **out) {
  char *buf = NULL;
  size_t len = 0, cap = 0;
  int rc = text_append(&buf, &len, &cap, "", 0);
  for (int i = 0; rc == WEAR_OK && i < e->nvalues; i++) {
    const WearParamValue *v = &e->values[i];
    char head[WEAR_NAME_MAX + 64];
    int hn = snprintf(head, sizeof head, "%s\t%s\t", v->key, type_name(v->type));
    rc = text_append(&buf, &len, &cap, head, (size_t)hn);
    char num[64];
    int nn = 0;
    if (v->type == WEAR_PARAM_REAL)
      nn = snprintf(num, sizeof num, "%.17g", v->real);
    else if (v->type != WEAR_PARAM_STRING)
      nn = snprintf(num, sizeof num, "%" PRId64, v->integer);
    if (v->type != WEAR_PARAM_STRING) {
      if (rc == WEAR_OK)
        rc = text_append(&buf, &len, &cap, num, (size_t)nn);
    } else {
      for (const char *c = v->text; rc == WEAR_OK && c && *c; c++) {
        const char *esc = *c == '\n' ? "\\n" : *c == '\t' ? "\\t" : *c == '\\' ? "\\\\" : NULL;
        rc = esc ? text_append(&buf, &len, &cap, esc, 2) : text_append(&buf, &len, &cap, c, 1);
      }
    }
    if (rc == WEAR_OK)
      rc = text_append(&buf, &len, &cap, "\n", 1);
  }
  if (rc != WEAR_OK) {
    free(buf);
    return WEAR_ERROR(ectx(e), WEAR_ERR_MEMORY, "out of memory");
  }
  *out = buf;
  return WEAR_OK;
}

int wear_effect_params_from_text(WearEffect *e, const char *text) {
  WearCtx *ctx = ectx(e);
  char *copy = wear_strdup(text);
  WEAR_CHECK(ctx, copy, WEAR_ERR_MEMORY, "out of memory");
  int rc = WEAR_OK;
  for (char *save = NULL, *line = strtok_r(copy, "\n", &save); line && rc == WEAR_OK;
       line = strtok_r(NULL, "\n", &save)) {
    char *t1 = strchr(line, '\t');
    char *t2 = t1 ? strchr(t1 + 1, '\t') : NULL;
    if (!t1 || !t2) {
      rc = WEAR_ERROR(ctx, WEAR_ERR_FORMAT, "effect '%s': malformed stored parameter line '%.60s'",
                      e->instance, line);
      break;
    }
    *t1 = *t2 = '\0';
    const char *key = line, *type = t1 + 1, *val = t2 + 1;
    char *end = NULL;
    if (!strcmp(type, "real")) {
      double x = strtod(val, &end);
      rc = *val && !*end ? wear_effect_set_real(e, key, x) : WEAR_ERR_FORMAT;
    } else if (!strcmp(type, "integer") || !strcmp(type, "boolean")) {
      long long x = strtoll(val, &end, 10);
      rc = *val && !*end ? (type[0] == 'i' ? wear_effect_set_int(e, key, x)
                                           : wear_effect_set_bool(e, key, (int)x))
                         : WEAR_ERR_FORMAT;
    } else if (!strcmp(type, "string")) {
      char *s = wear_strdup(val), *w = s;
      if (!s) {
        rc = WEAR_ERR_MEMORY;
        break;
      }
      for (const char *r = val; *r; r++) {
        if (*r == '\\' && r[1]) {
          r++;
          *w++ = *r == 'n' ? '\n' : *r == 't' ? '\t' : *r;
        } else {
          *w++ = *r;
        }
      }
      *w = '\0';
      rc = wear_effect_set_string(e, key, s);
      free(s);
    } else {
      rc = WEAR_ERR_FORMAT;
    }
    if (rc == WEAR_ERR_FORMAT)
      WEAR_ERROR(ctx, rc, "effect '%s': stored parameter '%s' has bad type or value", e->instance,
                 key);
  }
  free(copy);
  return rc;
}

/* ---- checkpoint blobs ---------------------------------------------------------------------- */
int wear_blob_append(WearBlob *blob, const void *data, size_t n) {
  if (!blob || (n && !data))
    return WEAR_ERR_ARGUMENT;
  if (blob->n + n > blob->cap) {
    size_t nc = blob->cap ? blob->cap : 256;
    while (nc < blob->n + n)
      nc *= 2;
    unsigned char *g = realloc(blob->data, nc);
    if (!g)
      return WEAR_ERR_MEMORY;
    blob->data = g;
    blob->cap = nc;
  }
  if (n)
    memcpy(blob->data + blob->n, data, n);
  blob->n += n;
  return WEAR_OK;
}

void wear_blob_free(WearBlob *b) {
  if (b) {
    free(b->data);
    b->data = NULL;
    b->n = b->cap = 0;
  }
}

int wear_effect_checkpoint_state(WearEffect *e, WearBlob *blob) {
  memset(blob, 0, sizeof *blob);
  if (!e->module || !e->module->desc->checkpoint || !e->created)
    return WEAR_OK;
  int rc = e->module->desc->checkpoint(e, e->state, blob);
  if (rc != WEAR_OK) {
    wear_blob_free(blob);
    if (wear_ctx_last_status(ectx(e)) == WEAR_OK)
      WEAR_ERROR(ectx(e), rc, "effect '%s': checkpoint failed", e->instance);
  }
  return rc;
}
