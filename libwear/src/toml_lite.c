/* A strict reader for the subset of TOML that material files use (data/README.md):
 *   comments, blank lines, [table] and [a.b] headers, bare / "basic" / 'literal' keys, dotted
 *   keys, decimal integers and floats, "basic" and 'literal' strings, true / false (reported
 *   as 1 / 0) and arrays of numbers (several lines, comments and a trailing comma allowed).
 * Everything else TOML has (inline tables, arrays of tables, dates, multi-line strings,
 * hexadecimal integers, inf / nan, nested or mixed arrays) and every error (duplicate keys,
 * redefined tables, unterminated strings, garbage after a value) is WEAR_ERR_FORMAT with
 * "origin:line:column: what".  The input is untrusted (it is fuzzed): every read is bounds
 * checked, nothing recurses, keys and arrays have fixed limits. */
#include <locale.h>
#include <math.h>
#include <stdint.h>

#include "internal.h"

#define TOML_KEY_MAX 127        /* joined dotted key, fits WearProperty.key */
#define TOML_PARTS_MAX 16       /* parts of one dotted key, table header included */
#define TOML_ARRAY_MAX 1000000  /* values in one array */
#define TOML_NUMBER_MAX 128     /* characters in one number */

/* What a path names, for duplicate and redefinition checks (the rules of TOML 1.0). */
enum {
  NODE_VALUE = 1,
  NODE_IMPLICIT, /* parent of a [header], may still get its own header */
  NODE_EXPLICIT, /* defined by a [header] */
  NODE_DOTTED    /* created by a dotted key: closed to headers and to later dotted keys */
};

typedef struct TomlKey {
  int nparts;
  int len[TOML_PARTS_MAX];
  char part[TOML_PARTS_MAX][TOML_KEY_MAX + 1];
} TomlKey;

/* A path as length-prefixed parts, so that the quoted key "a.b" and the dotted a.b differ. */
typedef struct TomlNode {
  unsigned char path[TOML_KEY_MAX + 2];
  int plen;
  int type;
} TomlNode;

typedef struct Toml {
  WearCtx *ctx;
  const char *origin;
  const char *s;
  size_t n, pos;
  WearTomlFn fn;
  void *user;
  locale_t cloc;   /* "C" numeric locale: a host program's setlocale must not change '.' */
  char *buf;       /* string or key being read */
  size_t blen, bcap;
  double *vals;
  int nvals, vcap;
  TomlNode *nodes;
  int nnodes, ncap;
  int *hash;       /* open addressing into nodes, -1 empty */
  int hcap;
  TomlKey table;   /* current [header] */
  TomlKey key;     /* key being defined */
} Toml;

/* ---- errors --------------------------------------------------------------------------------- */
static void line_col(const Toml *t, size_t at, int *line, int *col) {
  int l = 1, c = 1;
  if (at > t->n)
    at = t->n;
  for (size_t i = 0; i < at; i++) {
    unsigned char ch = (unsigned char)t->s[i];
    if (ch == '\n') {
      l++;
      c = 1;
    } else if ((ch & 0xC0) != 0x80) { /* count characters, not UTF-8 continuation bytes */
      c++;
    }
  }
  *line = l;
  *col = c;
}

static int toml_error(Toml *t, size_t at, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int toml_error(Toml *t, size_t at, const char *fmt, ...) {
  char what[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  int line, col;
  line_col(t, at, &line, &col);
  return WEAR_ERROR(t->ctx, WEAR_ERR_FORMAT, "%s:%d:%d: %s", t->origin, line, col, what);
}

/* A character as it should appear in a message: itself when printable, else its code. */
static const char *show(char out[8], size_t n, const char *s, size_t pos) {
  if (pos >= n)
    return "end of input";
  unsigned char c = (unsigned char)s[pos];
  if (c == '\n')
    return "end of line";
  if (c >= 0x20 && c < 0x7f)
    snprintf(out, 8, "'%c'", c);
  else
    snprintf(out, 8, "0x%02X", c);
  return out;
}
#define SHOW(t, at) show(shown_, (t)->n, (t)->s, (at))

/* ---- characters ----------------------------------------------------------------------------- */
static int peek(const Toml *t, size_t off) {
  return t->pos + off < t->n ? (unsigned char)t->s[t->pos + off] : -1;
}

static int is_bare(int c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
         c == '_' || c == '-';
}

static int is_digit(int c) { return c >= '0' && c <= '9'; }

static int is_control(int c) { return (c >= 0 && c < 0x20 && c != '\t') || c == 0x7f; }

static void skip_ws(Toml *t) {
  while (t->pos < t->n && (t->s[t->pos] == ' ' || t->s[t->pos] == '\t'))
    t->pos++;
}

/* At "\n", "\r\n" or the end; a lone '\r' is not a line break. */
static int at_eol(const Toml *t) {
  int c = peek(t, 0);
  return c < 0 || c == '\n' || (c == '\r' && peek(t, 1) == '\n');
}

static void skip_eol(Toml *t) {
  if (peek(t, 0) == '\r')
    t->pos++;
  if (peek(t, 0) == '\n')
    t->pos++;
}

static int skip_comment(Toml *t) {
  if (peek(t, 0) != '#')
    return WEAR_OK;
  while (!at_eol(t)) {
    if (is_control(peek(t, 0)))
      return toml_error(t, t->pos, "control character 0x%02X in a comment", peek(t, 0));
    t->pos++;
  }
  return WEAR_OK;
}

/* Nothing but blanks and a comment may follow a header or a value on its line. */
static int end_of_line(Toml *t, const char *after) {
  char shown_[8];
  skip_ws(t);
  WEAR_CALL(skip_comment(t));
  if (!at_eol(t))
    return toml_error(t, t->pos, "unexpected %s after %s (one key = value per line)",
                      SHOW(t, t->pos), after);
  skip_eol(t);
  return WEAR_OK;
}

/* The whole text must be UTF-8 (TOML requires it; keys and strings reach the callers). */
static int check_utf8(Toml *t) {
  const unsigned char *s = (const unsigned char *)t->s;
  size_t i = 0;
  while (i < t->n) {
    unsigned c = s[i];
    if (c < 0x80) {
      i++;
      continue;
    }
    size_t len;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0)
        lo = 0xA0; /* overlong */
      if (c == 0xED)
        hi = 0x9F; /* surrogates */
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0)
        lo = 0x90;
      if (c == 0xF4)
        hi = 0x8F; /* above U+10FFFF */
    } else {
      return toml_error(t, i, "invalid UTF-8 byte 0x%02X", c);
    }
    if (i + len > t->n)
      return toml_error(t, i, "truncated UTF-8 sequence");
    for (size_t k = 1; k < len; k++) {
      unsigned b = s[i + k];
      unsigned l = k == 1 ? lo : 0x80, h = k == 1 ? hi : 0xBF;
      if (b < l || b > h)
        return toml_error(t, i, "invalid UTF-8 sequence");
    }
    i += len;
  }
  return WEAR_OK;
}

/* ---- buffers -------------------------------------------------------------------------------- */
static int buf_put(Toml *t, char c) {
  if (t->blen + 1 >= t->bcap) {
    size_t cap = t->bcap ? 2 * t->bcap : 64;
    char *grown = wear_realloc_array(t->buf, cap, 1);
    if (!grown)
      return WEAR_ERROR(t->ctx, WEAR_ERR_MEMORY, "%s: out of memory reading a string", t->origin);
    t->buf = grown;
    t->bcap = cap;
  }
  t->buf[t->blen++] = c;
  t->buf[t->blen] = '\0';
  return WEAR_OK;
}

static int val_put(Toml *t, double v, size_t at) {
  if (t->nvals >= TOML_ARRAY_MAX)
    return toml_error(t, at, "array longer than %d values", TOML_ARRAY_MAX);
  if (t->nvals >= t->vcap) {
    int cap = t->vcap ? 2 * t->vcap : 16;
    double *grown = wear_realloc_array(t->vals, (size_t)cap, sizeof *grown);
    if (!grown)
      return WEAR_ERROR(t->ctx, WEAR_ERR_MEMORY, "%s: out of memory reading an array", t->origin);
    t->vals = grown;
    t->vcap = cap;
  }
  t->vals[t->nvals++] = v;
  return WEAR_OK;
}

/* ---- strings -------------------------------------------------------------------------------- */
static int put_utf8(Toml *t, uint32_t cp) {
  if (cp < 0x80)
    return buf_put(t, (char)cp);
  if (cp < 0x800) {
    WEAR_CALL(buf_put(t, (char)(0xC0 | (cp >> 6))));
  } else if (cp < 0x10000) {
    WEAR_CALL(buf_put(t, (char)(0xE0 | (cp >> 12))));
    WEAR_CALL(buf_put(t, (char)(0x80 | ((cp >> 6) & 0x3F))));
  } else {
    WEAR_CALL(buf_put(t, (char)(0xF0 | (cp >> 18))));
    WEAR_CALL(buf_put(t, (char)(0x80 | ((cp >> 12) & 0x3F))));
    WEAR_CALL(buf_put(t, (char)(0x80 | ((cp >> 6) & 0x3F))));
  }
  return buf_put(t, (char)(0x80 | (cp & 0x3F)));
}

static int read_escape(Toml *t) {
  size_t at = t->pos; /* the backslash */
  char shown_[8];
  int c = peek(t, 1);
  t->pos += 2;
  switch (c) {
  case '"': return buf_put(t, '"');
  case '\\': return buf_put(t, '\\');
  case 'n': return buf_put(t, '\n');
  case 't': return buf_put(t, '\t');
  case 'r': return buf_put(t, '\r');
  case 'b': return buf_put(t, '\b');
  case 'f': return buf_put(t, '\f');
  case 'u':
  case 'U': {
    int digits = c == 'u' ? 4 : 8;
    uint32_t cp = 0;
    for (int i = 0; i < digits; i++) {
      int h = peek(t, 0);
      int v = is_digit(h) ? h - '0' : (h >= 'a' && h <= 'f') ? h - 'a' + 10
            : (h >= 'A' && h <= 'F') ? h - 'A' + 10 : -1;
      if (v < 0)
        return toml_error(t, at, "\\%c needs %d hexadecimal digits", c, digits);
      cp = cp * 16 + (uint32_t)v;
      t->pos++;
    }
    if (cp == 0)
      return toml_error(t, at, "\\u0000 is not allowed (strings end at NUL in C)");
    if ((cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF)
      return toml_error(t, at, "\\%c%0*X is not a Unicode scalar value", c, digits, (unsigned)cp);
    return put_utf8(t, cp);
  }
  default:
    t->pos = at;
    return toml_error(t, at, "invalid escape: %s after '\\' in a string", SHOW(t, at + 1));
  }
}

/* "basic" or 'literal' string on one line into t->buf; t->pos on the opening quote. */
static int read_string(Toml *t, const char *what) {
  size_t start = t->pos;
  char quote = t->s[t->pos];
  if (peek(t, 1) == quote && peek(t, 2) == quote)
    return toml_error(t, start, "multi-line strings are not supported in %s", what);
  t->pos++;
  t->blen = 0;
  WEAR_CALL(buf_put(t, '\0'));
  t->blen = 0;
  for (;;) {
    int c = peek(t, 0);
    if (c < 0 || c == '\n' || (c == '\r' && peek(t, 1) == '\n'))
      return toml_error(t, start, "unterminated string (the closing %c must be on the same line)",
                        quote);
    if (c == quote) {
      t->pos++;
      return WEAR_OK;
    }
    if (is_control(c))
      return toml_error(t, t->pos, "control character 0x%02X in a string (use an escape)", c);
    if (c == '\\' && quote == '"') {
      WEAR_CALL(read_escape(t));
      continue;
    }
    WEAR_CALL(buf_put(t, (char)c));
    t->pos++;
  }
}

/* ---- keys ----------------------------------------------------------------------------------- */
static int read_key(Toml *t, TomlKey *k) {
  char shown_[8];
  k->nparts = 0;
  size_t joined = 0;
  for (;;) {
    skip_ws(t);
    size_t start = t->pos;
    int c = peek(t, 0);
    const char *text;
    size_t len;
    if (is_bare(c)) {
      while (is_bare(peek(t, 0)))
        t->pos++;
      text = t->s + start;
      len = t->pos - start;
    } else if (c == '"' || c == '\'') {
      WEAR_CALL(read_string(t, "keys"));
      text = t->buf;
      len = t->blen;
      if (len == 0)
        return toml_error(t, start, "empty key");
    } else {
      return toml_error(t, start, "expected a key, found %s", SHOW(t, start));
    }
    if (k->nparts >= TOML_PARTS_MAX)
      return toml_error(t, start, "key has more than %d dotted parts", TOML_PARTS_MAX);
    joined += len + (k->nparts ? 1 : 0);
    if (joined > TOML_KEY_MAX)
      return toml_error(t, start, "key longer than %d characters", TOML_KEY_MAX);
    memcpy(k->part[k->nparts], text, len);
    k->part[k->nparts][len] = '\0';
    k->len[k->nparts] = (int)len;
    k->nparts++;
    skip_ws(t);
    if (peek(t, 0) != '.')
      return WEAR_OK;
    t->pos++;
  }
}

/* The first nparts of a (header) then of b (key), joined by '.'; fails when too long. */
static int join_key(const TomlKey *a, int na, const TomlKey *b, int nb, char *out) {
  size_t len = 0;
  out[0] = '\0';
  for (int i = 0; i < na + nb; i++) {
    const char *p = i < na ? a->part[i] : b->part[i - na];
    size_t pl = (size_t)(i < na ? a->len[i] : b->len[i - na]);
    if (len + pl + (i ? 1 : 0) > TOML_KEY_MAX)
      return 0;
    if (i)
      out[len++] = '.';
    memcpy(out + len, p, pl);
    len += pl;
    out[len] = '\0';
  }
  return 1;
}

/* ---- the table of defined paths ------------------------------------------------------------- */
static int encode_path(const TomlKey *a, int na, const TomlKey *b, int nb, TomlNode *node) {
  int len = 0;
  for (int i = 0; i < na + nb; i++) {
    const char *p = i < na ? a->part[i] : b->part[i - na];
    int pl = i < na ? a->len[i] : b->len[i - na];
    if (len + 1 + pl > (int)sizeof node->path)
      return 0;
    node->path[len++] = (unsigned char)pl;
    memcpy(node->path + len, p, (size_t)pl);
    len += pl;
  }
  node->plen = len;
  return 1;
}

static uint32_t path_hash(const TomlNode *node) {
  uint32_t h = 2166136261u; /* FNV-1a */
  for (int i = 0; i < node->plen; i++)
    h = (h ^ node->path[i]) * 16777619u;
  return h;
}

static int node_find(const Toml *t, const TomlNode *node) {
  if (!t->hcap)
    return -1;
  uint32_t mask = (uint32_t)t->hcap - 1;
  for (uint32_t i = path_hash(node) & mask;; i = (i + 1) & mask) {
    int idx = t->hash[i];
    if (idx < 0)
      return -1;
    const TomlNode *o = &t->nodes[idx];
    if (o->plen == node->plen && !memcmp(o->path, node->path, (size_t)node->plen))
      return idx;
  }
}

static int node_add(Toml *t, const TomlNode *node) {
  if (t->nnodes >= t->ncap) {
    int cap = t->ncap ? 2 * t->ncap : 32;
    TomlNode *grown = wear_realloc_array(t->nodes, (size_t)cap, sizeof *grown);
    if (!grown)
      return WEAR_ERROR(t->ctx, WEAR_ERR_MEMORY, "%s: out of memory", t->origin);
    t->nodes = grown;
    t->ncap = cap;
  }
  if (2 * (t->nnodes + 1) > t->hcap) { /* keep the load under one half */
    int cap = t->hcap ? 2 * t->hcap : 64;
    int *h = wear_realloc_array(NULL, (size_t)cap, sizeof *h);
    if (!h)
      return WEAR_ERROR(t->ctx, WEAR_ERR_MEMORY, "%s: out of memory", t->origin);
    for (int i = 0; i < cap; i++)
      h[i] = -1;
    free(t->hash);
    t->hash = h;
    t->hcap = cap;
    for (int k = 0; k < t->nnodes; k++) {
      uint32_t mask = (uint32_t)cap - 1, i = path_hash(&t->nodes[k]) & mask;
      while (h[i] >= 0)
        i = (i + 1) & mask;
      h[i] = k;
    }
  }
  uint32_t mask = (uint32_t)t->hcap - 1, i = path_hash(node) & mask;
  while (t->hash[i] >= 0)
    i = (i + 1) & mask;
  t->nodes[t->nnodes] = *node;
  t->hash[i] = t->nnodes++;
  return WEAR_OK;
}

/* ---- statements ----------------------------------------------------------------------------- */
static int read_header(Toml *t) {
  size_t start = t->pos;
  if (peek(t, 1) == '[')
    return toml_error(t, start, "arrays of tables ([[...]]) are not supported");
  t->pos++;
  TomlKey *k = &t->table;
  WEAR_CALL(read_key(t, k));
  skip_ws(t);
  if (peek(t, 0) != ']') {
    char shown_[8];
    return toml_error(t, t->pos, "expected ']' to close the table header, found %s",
                      SHOW(t, t->pos));
  }
  t->pos++;
  WEAR_CALL(end_of_line(t, "a table header"));

  char name[TOML_KEY_MAX + 1];
  TomlNode node;
  for (int i = 1; i <= k->nparts; i++) {
    join_key(k, i, k, 0, name);
    encode_path(k, i, k, 0, &node);
    int idx = node_find(t, &node);
    int last = i == k->nparts;
    if (idx >= 0 && t->nodes[idx].type == NODE_VALUE)
      return toml_error(t, start, "'%s' is already a value, not a table", name);
    if (!last) {
      if (idx < 0) {
        node.type = NODE_IMPLICIT;
        WEAR_CALL(node_add(t, &node));
      }
      continue;
    }
    if (idx < 0) {
      node.type = NODE_EXPLICIT;
      WEAR_CALL(node_add(t, &node));
    } else if (t->nodes[idx].type == NODE_IMPLICIT) {
      t->nodes[idx].type = NODE_EXPLICIT;
    } else if (t->nodes[idx].type == NODE_EXPLICIT) {
      return toml_error(t, start, "table [%s] is defined twice", name);
    } else {
      return toml_error(t, start, "table [%s] was already defined by dotted keys", name);
    }
  }
  return WEAR_OK;
}

/* Length of the word at t->pos that could be a number, boolean or date: what a scalar is
 * made of, so that "12abc" or "1979-05-27" is judged as one token. */
static size_t token_len(const Toml *t) {
  size_t p = t->pos;
  while (p < t->n) {
    int c = (unsigned char)t->s[p];
    if (!(is_bare(c) || c == '+' || c == '.' || c == ':'))
      break;
    p++;
  }
  return p - t->pos;
}

static int is_word(const Toml *t, const char *w) {
  size_t len = strlen(w);
  return token_len(t) == len && !memcmp(t->s + t->pos, w, len);
}

/* One number token: decimal integer or float as TOML writes them. */
static int read_number(Toml *t, double *out) {
  char shown_[8];
  size_t start = t->pos;
  size_t len = token_len(t);
  t->pos += len;
  if (len == 0)
    return toml_error(t, start, "expected a value, found %s", SHOW(t, start));
  if (len >= TOML_NUMBER_MAX)
    return toml_error(t, start, "number longer than %d characters", TOML_NUMBER_MAX - 1);
  char tok[TOML_NUMBER_MAX];
  memcpy(tok, t->s + start, len);
  tok[len] = '\0';

  const char *p = tok + (tok[0] == '+' || tok[0] == '-');
  if (!strcmp(p, "inf") || !strcmp(p, "nan"))
    return toml_error(t, start, "'%s': inf and nan are not allowed in material data", tok);
  if (p[0] == '0' && (p[1] == 'x' || p[1] == 'o' || p[1] == 'b'))
    return toml_error(t, start, "'%s': hexadecimal, octal and binary integers are not supported",
                      tok);
  if (strchr(tok, ':') || (len >= 5 && is_digit(tok[0]) && is_digit(tok[1]) && is_digit(tok[2]) &&
                           is_digit(tok[3]) && tok[4] == '-'))
    return toml_error(t, start, "'%s': dates and times are not supported", tok);
  if ((p[0] >= 'a' && p[0] <= 'z') || (p[0] >= 'A' && p[0] <= 'Z'))
    return toml_error(t, start, "invalid value '%s' (strings need quotes)", tok);

  /* [+-] int [. digits] [eE [+-] digits]; '_' only between digits; no leading zeros. */
  char clean[TOML_NUMBER_MAX];
  size_t cl = 0, i = (size_t)(p - tok);
  if (i)
    clean[cl++] = tok[0];
  const char *bad = NULL;
  for (int part = 0; part < 3 && !bad; part++) {
    if (part == 1) {
      if (tok[i] != '.')
        continue;
      clean[cl++] = tok[i++];
    } else if (part == 2) {
      if (tok[i] != 'e' && tok[i] != 'E')
        break;
      clean[cl++] = tok[i++];
      if (tok[i] == '+' || tok[i] == '-')
        clean[cl++] = tok[i++];
    }
    if (!is_digit(tok[i])) {
      bad = part == 1 ? "a digit must follow '.'" : part == 2 ? "the exponent has no digits"
                                                              : "invalid number";
      break;
    }
    if (part == 0 && tok[i] == '0' && (is_digit(tok[i + 1]) || tok[i + 1] == '_'))
      bad = "leading zeros are not allowed";
    while (!bad && (is_digit(tok[i]) || tok[i] == '_')) {
      if (tok[i] == '_' && !(is_digit(tok[i - 1]) && is_digit(tok[i + 1])))
        bad = "'_' must stand between two digits";
      else if (tok[i] != '_')
        clean[cl++] = tok[i];
      i++;
    }
  }
  if (!bad && tok[i])
    bad = "invalid number";
  if (bad)
    return toml_error(t, start, "'%s': %s", tok, bad);
  clean[cl] = '\0';

  /* Underflow (ERANGE with a tiny result) is accepted; only overflow to inf loses the value. */
  locale_t old = t->cloc ? uselocale(t->cloc) : (locale_t)0;
  char *end = NULL;
  double v = strtod(clean, &end);
  if (old)
    uselocale(old);
  if (!end || *end || !isfinite(v))
    return toml_error(t, start, "'%s': number out of range", tok);
  *out = v;
  return WEAR_OK;
}

/* Blanks, line breaks and comments inside an array. */
static int skip_array_space(Toml *t) {
  for (;;) {
    skip_ws(t);
    WEAR_CALL(skip_comment(t));
    if (t->pos >= t->n || !at_eol(t))
      return WEAR_OK;
    skip_eol(t);
  }
}

static int read_array(Toml *t) {
  char shown_[8];
  size_t start = t->pos;
  t->pos++;
  t->nvals = 0;
  for (;;) {
    WEAR_CALL(skip_array_space(t));
    int c = peek(t, 0);
    if (c < 0)
      return toml_error(t, start, "unterminated array (no closing ']')");
    if (c == ']' && t->nvals == 0) {
      t->pos++;
      return WEAR_OK;
    }
    size_t at = t->pos;
    if (c == '[')
      return toml_error(t, at, "nested arrays are not supported");
    if (c == '{')
      return toml_error(t, at, "inline tables are not supported");
    if (c == '"' || c == '\'')
      return toml_error(t, at, "arrays may hold only numbers");
    if (c == ',' || c == ']')
      return toml_error(t, at, "expected a number, found %s", SHOW(t, at));
    if (is_word(t, "true") || is_word(t, "false"))
      return toml_error(t, at, "arrays may hold only numbers");
    double v;
    WEAR_CALL(read_number(t, &v));
    WEAR_CALL(val_put(t, v, at));
    WEAR_CALL(skip_array_space(t));
    c = peek(t, 0);
    if (c == ',') {
      t->pos++;
      WEAR_CALL(skip_array_space(t));
      if (peek(t, 0) == ']') { /* trailing comma */
        t->pos++;
        return WEAR_OK;
      }
      continue;
    }
    if (c == ']') {
      t->pos++;
      return WEAR_OK;
    }
    if (c < 0)
      return toml_error(t, start, "unterminated array (no closing ']')");
    return toml_error(t, t->pos, "expected ',' or ']' in an array, found %s", SHOW(t, t->pos));
  }
}

static int read_keyval(Toml *t) {
  char shown_[8];
  size_t start = t->pos;
  TomlKey *k = &t->key;
  WEAR_CALL(read_key(t, k));
  char name[TOML_KEY_MAX + 1];
  if (t->table.nparts + k->nparts > TOML_PARTS_MAX ||
      !join_key(&t->table, t->table.nparts, k, k->nparts, name))
    return toml_error(t, start, "key too long: the table and key together exceed %d characters "
                      "or %d dotted parts", TOML_KEY_MAX, TOML_PARTS_MAX);
  skip_ws(t);
  if (peek(t, 0) != '=') {
    if (at_eol(t) || peek(t, 0) == '#')
      return toml_error(t, t->pos, "key '%s' has no value (expected '=')", name);
    return toml_error(t, t->pos, "expected '=' after key '%s', found %s", name, SHOW(t, t->pos));
  }
  t->pos++;
  skip_ws(t);
  if (at_eol(t) || peek(t, 0) == '#')
    return toml_error(t, t->pos, "key '%s' has no value after '='", name);

  /* Parents created by the dotted parts of this key, then the key itself. */
  TomlNode node;
  int nt = t->table.nparts;
  for (int i = 1; i <= k->nparts; i++) {
    char sub[TOML_KEY_MAX + 1];
    join_key(&t->table, nt, k, i, sub);
    encode_path(&t->table, nt, k, i, &node);
    int idx = node_find(t, &node);
    if (i == k->nparts) {
      if (idx >= 0)
        return toml_error(t, start, t->nodes[idx].type == NODE_VALUE ? "duplicate key '%s'"
                                    : "'%s' is already a table, it cannot take a value", sub);
      node.type = NODE_VALUE;
      WEAR_CALL(node_add(t, &node));
      /* Callers see only the joined key: a."b.c" and a.b.c would be the same to them. */
      TomlNode flat;
      size_t fl = strlen(name);
      flat.path[0] = 0xFF; /* no part length is 0xFF, so flat names never meet paths */
      memcpy(flat.path + 1, name, fl);
      flat.plen = (int)fl + 1;
      flat.type = NODE_VALUE;
      if (node_find(t, &flat) >= 0)
        return toml_error(t, start, "key '%s' is defined twice (once with a quoted dot)", name);
      WEAR_CALL(node_add(t, &flat));
    } else if (idx < 0) {
      node.type = NODE_DOTTED;
      WEAR_CALL(node_add(t, &node));
    } else if (t->nodes[idx].type == NODE_VALUE) {
      return toml_error(t, start, "'%s' is already a value, not a table", sub);
    } else if (t->nodes[idx].type == NODE_EXPLICIT) {
      return toml_error(t, start, "table [%s] was defined by a header: dotted keys cannot add to it",
                        sub);
    } else {
      t->nodes[idx].type = NODE_DOTTED; /* an implicit table is now defined */
    }
  }

  size_t at = t->pos;
  int c = peek(t, 0);
  int n = 1;
  double one = 0;
  const double *values = &one;
  const char *text = NULL;
  if (c == '"' || c == '\'') {
    WEAR_CALL(read_string(t, "values"));
    n = -1;
    values = NULL;
    text = t->buf;
  } else if (c == '[') {
    WEAR_CALL(read_array(t));
    n = t->nvals;
    values = t->vals;
  } else if (c == '{') {
    return toml_error(t, at, "inline tables ({...}) are not supported: use a [table]");
  } else if (is_word(t, "true")) {
    one = 1;
    t->pos += 4;
  } else if (is_word(t, "false")) {
    t->pos += 5;
  } else {
    WEAR_CALL(read_number(t, &one));
  }
  WEAR_CALL(end_of_line(t, "a value"));
  if (t->fn)
    return t->fn(t->user, name, n, values, text);
  return WEAR_OK;
}

int wear_toml_parse(WearCtx *ctx, const char *text, const char *origin, WearTomlFn fn,
                    void *user) {
  if (!text)
    return WEAR_ERROR(ctx, WEAR_ERR_ARGUMENT, "TOML text is NULL");
  Toml t;
  memset(&t, 0, sizeof t);
  t.ctx = ctx;
  t.origin = origin && *origin ? origin : "<text>";
  t.s = text;
  t.n = strlen(text);
  t.fn = fn;
  t.user = user;
  t.cloc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  if (!t.cloc)
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "%s: cannot create the C locale", t.origin);

  int rc = check_utf8(&t);
  if (rc == WEAR_OK && t.n >= 3 && !memcmp(t.s, "\xEF\xBB\xBF", 3))
    t.pos = 3; /* byte-order mark some editors write */
  while (rc == WEAR_OK && t.pos < t.n) {
    skip_ws(&t);
    rc = skip_comment(&t);
    if (rc != WEAR_OK)
      break;
    int c = peek(&t, 0);
    if (c < 0)
      break;
    if (at_eol(&t)) {
      skip_eol(&t);
      continue;
    }
    if (c == '\r') {
      rc = toml_error(&t, t.pos, "carriage return without a line feed");
      break;
    }
    rc = c == '[' ? read_header(&t) : read_keyval(&t);
  }
  freelocale(t.cloc);
  free(t.buf);
  free(t.vals);
  free(t.nodes);
  free(t.hash);
  return rc;
}
