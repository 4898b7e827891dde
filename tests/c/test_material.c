/* Materials: the TOML subset reader (accepted constructs, rejected ones with line:column,
 * every truncation of a valid document), the material API, the loader's rules, and the data
 * files against their published values.  The data directory comes from WEAR_DATA_PATH (the
 * test harness sets it to <source>/data). */
#include <locale.h>
#include <math.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "internal.h"

/* ---- a callback that records what the reader reports ------------------------------------------ */
typedef struct Rec {
  char key[128];
  int n;
  double v[16];
  char text[256];
} Rec;

typedef struct Recs {
  Rec r[64];
  int n;
  int fail_at; /* return WEAR_ERR_RANGE on this call (1-based), 0: never */
} Recs;

static int collect(void *user, const char *key, int n, const double *values, const char *text) {
  Recs *rs = user;
  if (rs->fail_at && rs->n + 1 == rs->fail_at)
    return WEAR_ERR_RANGE;
  if (rs->n >= 64)
    return WEAR_OK;
  Rec *r = &rs->r[rs->n++];
  wear_strlcpy(r->key, key, sizeof r->key);
  r->n = n;
  for (int i = 0; i < n && i < 16; i++)
    r->v[i] = values[i];
  wear_strlcpy(r->text, n < 0 ? text : "", sizeof r->text);
  return WEAR_OK;
}

static int noop(void *user, const char *key, int n, const double *values, const char *text) {
  (void)user, (void)key, (void)n, (void)values, (void)text;
  return WEAR_OK;
}

static int parse(WearCtx *ctx, const char *text, Recs *rs) {
  memset(rs, 0, sizeof *rs);
  return wear_toml_parse(ctx, text, "t.toml", collect, rs);
}

static const Rec *rec(const Recs *rs, const char *key) {
  for (int i = 0; i < rs->n; i++)
    if (!strcmp(rs->r[i].key, key))
      return &rs->r[i];
  fprintf(stderr, "no key '%s' reported\n", key);
  return NULL;
}

/* One number for key, or NAN when missing or not a scalar. */
static double num(const Recs *rs, const char *key) {
  const Rec *r = rec(rs, key);
  return r && r->n == 1 ? r->v[0] : NAN;
}

/* ---- the reader: what it accepts ------------------------------------------------------------- */
static void test_toml_accepts(WearCtx *ctx) {
  Recs rs;
  CHECK_OK(ctx, parse(ctx, "", &rs));
  CHECK(rs.n == 0);
  CHECK_OK(ctx, parse(ctx, "# only a comment\n\n   \t\n# another", &rs));
  CHECK(rs.n == 0);

  /* scalars: integers, floats with exponent, sign and '_', booleans */
  CHECK_OK(ctx, parse(ctx,
                      "i = 42\n"
                      "neg = -17\n"
                      "plus = +3\n"
                      "zero = 0\n"
                      "f = 0.5\n"
                      "e = 1e-3\n"
                      "E = -2.5E+4\n"
                      "big = 1_000_000\n"
                      "avo = 6.022_140e23\n"
                      "t = true\n"
                      "no = false   # comment after a value\n",
                      &rs));
  CHECK(rs.n == 11);
  CHECK(num(&rs, "i") == 42);
  CHECK(num(&rs, "neg") == -17);
  CHECK(num(&rs, "plus") == 3);
  CHECK(num(&rs, "zero") == 0);
  CHECK(num(&rs, "f") == 0.5);
  CHECK(num(&rs, "e") == 1e-3);
  CHECK(num(&rs, "E") == -2.5e4);
  CHECK(num(&rs, "big") == 1e6);
  CHECK(num(&rs, "avo") == 6.022140e23);
  CHECK(num(&rs, "t") == 1);
  CHECK(num(&rs, "no") == 0);
  CHECK(!strcmp(rs.r[0].key, "i") && !strcmp(rs.r[10].key, "no")); /* file order */

  /* strings: escapes in basic strings, none in literal ones; text with n = -1 */
  CHECK_OK(ctx, parse(ctx,
                      "s = \"a\\\"b\\\\c\\nd\\te\\u00e9\\U0001F600\"\n"
                      "lit = 'C:\\path\\no\"escape'\n"
                      "empty = \"\"\n"
                      "hash = \"# not a comment\" # a comment\n",
                      &rs));
  const Rec *r = rec(&rs, "s");
  CHECK(r && r->n == -1 && !strcmp(r->text, "a\"b\\c\nd\te\xc3\xa9\xf0\x9f\x98\x80"));
  r = rec(&rs, "lit");
  CHECK(r && r->n == -1 && !strcmp(r->text, "C:\\path\\no\"escape"));
  r = rec(&rs, "empty");
  CHECK(r && r->n == -1 && !strcmp(r->text, ""));
  r = rec(&rs, "hash");
  CHECK(r && !strcmp(r->text, "# not a comment"));

  /* tables, dotted and quoted keys */
  CHECK_OK(ctx, parse(ctx,
                      "top = 1\n"
                      "[thermal]\n"
                      "k = 2\n"
                      "[ a . b ]  # spaces around dots\n"
                      "c = 3\n"
                      "d.e = 4\n"
                      "d . f = 5\n"
                      "\"quoted key\" = 6\n"
                      "'lit.key' = 7\n"
                      "[units]\n"
                      "\"thermal.k\" = \"W/(m K)\"\n"
                      "[a]            # a parent defined after its child: allowed\n"
                      "z = 8\n"
                      "[fruit]\n"
                      "apple.color = 9\n"
                      "[fruit.apple.texture]  # a sub-table of a dotted table: allowed\n"
                      "smooth = 10\n",
                      &rs));
  CHECK(num(&rs, "top") == 1);
  CHECK(num(&rs, "thermal.k") == 2);
  CHECK(num(&rs, "a.b.c") == 3);
  CHECK(num(&rs, "a.b.d.e") == 4);
  CHECK(num(&rs, "a.b.d.f") == 5);
  CHECK(num(&rs, "a.b.quoted key") == 6);
  CHECK(num(&rs, "a.b.lit.key") == 7);
  r = rec(&rs, "units.thermal.k");
  CHECK(r && r->n == -1 && !strcmp(r->text, "W/(m K)"));
  CHECK(num(&rs, "a.z") == 8);
  CHECK(num(&rs, "fruit.apple.color") == 9);
  CHECK(num(&rs, "fruit.apple.texture.smooth") == 10);

  /* arrays: one line, several lines with comments, trailing comma, empty */
  CHECK_OK(ctx, parse(ctx,
                      "a = [1, 2.5, -3e2]\n"
                      "m = [\n"
                      "  10,   # first\n"
                      "  20,\n"
                      "\n"
                      "  30,   # trailing comma next\n"
                      "]\n"
                      "e = []\n"
                      "tight=[4,5]\n",
                      &rs));
  r = rec(&rs, "a");
  CHECK(r && r->n == 3 && r->v[0] == 1 && r->v[1] == 2.5 && r->v[2] == -300);
  r = rec(&rs, "m");
  CHECK(r && r->n == 3 && r->v[0] == 10 && r->v[1] == 20 && r->v[2] == 30);
  r = rec(&rs, "e");
  CHECK(r && r->n == 0);
  r = rec(&rs, "tight");
  CHECK(r && r->n == 2 && r->v[1] == 5);

  /* CRLF line ends, a byte-order mark, no final newline */
  CHECK_OK(ctx, parse(ctx, "\xEF\xBB\xBFx = 1\r\n[t]\r\ny = [1,\r\n 2]\r\nz = 'w'", &rs));
  CHECK(num(&rs, "x") == 1);
  r = rec(&rs, "t.y");
  CHECK(r && r->n == 2 && r->v[1] == 2);
  r = rec(&rs, "t.z");
  CHECK(r && !strcmp(r->text, "w"));

  /* a key of exactly 127 characters fits */
  char longkey[200];
  memset(longkey, 'k', 127);
  snprintf(longkey + 127, sizeof longkey - 127, " = 1\n");
  CHECK_OK(ctx, parse(ctx, longkey, &rs));
  CHECK(rs.n == 1 && strlen(rs.r[0].key) == 127);

  /* the callback's status comes back unchanged */
  memset(&rs, 0, sizeof rs);
  rs.fail_at = 2;
  CHECK(wear_toml_parse(ctx, "a = 1\nb = 2\nc = 3\n", "t.toml", collect, &rs) == WEAR_ERR_RANGE);
  CHECK(rs.n == 1);
  /* no callback: validation only */
  CHECK_OK(ctx, wear_toml_parse(ctx, "a = 1\n", NULL, NULL, NULL));
  CHECK_FAILS(ctx, wear_toml_parse(ctx, "a = \n", NULL, NULL, NULL), WEAR_ERR_FORMAT,
              "<text>:1:5:");
  CHECK(wear_toml_parse(ctx, NULL, "t", noop, NULL) == WEAR_ERR_ARGUMENT);

  /* numbers do not depend on the host's locale (a decimal comma would break "0.5") */
  const char *old = setlocale(LC_NUMERIC, NULL);
  char saved[64];
  wear_strlcpy(saved, old ? old : "C", sizeof saved);
  if (setlocale(LC_NUMERIC, "de_DE.UTF-8") || setlocale(LC_NUMERIC, "fr_FR.UTF-8")) {
    CHECK_OK(ctx, parse(ctx, "x = 0.5\n", &rs));
    CHECK(num(&rs, "x") == 0.5);
    setlocale(LC_NUMERIC, saved);
  }
}

/* ---- the reader: what it refuses, and where it says the problem is ---------------------------- */
static void test_toml_rejects(WearCtx *ctx) {
  static const struct {
    const char *text, *where, *why;
  } bad[] = {
      {"a = {x = 1}\n", "t.toml:1:5:", "inline tables"},
      {"[[a]]\nx = 1\n", "t.toml:1:1:", "arrays of tables"},
      {"d = 1979-05-27\n", "t.toml:1:5:", "dates"},
      {"d = 07:32:00\n", "t.toml:1:5:", "dates"},
      {"a = [[1, 2]]\n", "t.toml:1:6:", "nested arrays"},
      {"a = 1\nb = 2\na = 3\n", "t.toml:3:1:", "duplicate key 'a'"},
      {"[t]\nx = 1\n[t]\n", "t.toml:3:1:", "defined twice"},
      {"a.\"b.c\" = 1\na.b.c = 2\n", "t.toml:2:1:", "defined twice"},
      {"a = 1\n[a]\n", "t.toml:2:1:", "already a value"},
      {"a.b = 1\na = 2\n", "t.toml:2:1:", "already a table"},
      {"[a]\nb.c = 1\n[a.b]\n", "t.toml:3:1:", "dotted keys"},
      {"[a.b]\nx = 1\n[a]\nb.y = 2\n", "t.toml:4:1:", "dotted keys cannot add"},
      {"x = 1\ns = \"abc\n", "t.toml:2:5:", "unterminated string"},
      {"s = 'abc\n", "t.toml:1:5:", "unterminated string"},
      {"s = \"\"\"multi\"\"\"\n", "t.toml:1:5:", "multi-line strings"},
      {"a =\nb = 1\n", "t.toml:1:4:", "no value"},
      {"a\n", "t.toml:1:2:", "no value"},
      {"a 1\n", "t.toml:1:3:", "expected '='"},
      {"a = 1 x\n", "t.toml:1:7:", "after a value"},
      {"a = 1,\n", "t.toml:1:6:", "after a value"},
      {"a = \"x\" \"y\"\n", "t.toml:1:9:", "after a value"},
      {"[t] x = 1\n", "t.toml:1:5:", "after a table header"},
      {"a = inf\n", "t.toml:1:5:", "inf and nan"},
      {"a = -nan\n", "t.toml:1:5:", "inf and nan"},
      {"a = [1, nan]\n", "t.toml:1:9:", "inf and nan"},
      {"a = 1e400\n", "t.toml:1:5:", "out of range"},
      {"a = 012\n", "t.toml:1:5:", "leading zeros"},
      {"a = 1.\n", "t.toml:1:5:", "digit must follow"},
      {"a = .5\n", "t.toml:1:5:", "invalid number"},
      {"a = 1e\n", "t.toml:1:5:", "exponent"},
      {"a = 1__0\n", "t.toml:1:5:", "'_'"},
      {"a = 0x1F\n", "t.toml:1:5:", "hexadecimal"},
      {"a = yes\n", "t.toml:1:5:", "strings need quotes"},
      {"a = [1, \"x\"]\n", "t.toml:1:9:", "only numbers"},
      {"a = [true]\n", "t.toml:1:6:", "only numbers"},
      {"a = [1,,2]\n", "t.toml:1:8:", "expected a number"},
      {"a = [1 2]\n", "t.toml:1:8:", "expected ','"},
      {"x = 1\na = [1,\n 2\n", "t.toml:2:5:", "unterminated array"},
      {"s = \"\\q\"\n", "t.toml:1:6:", "invalid escape"},
      {"s = \"\\u12\"\n", "t.toml:1:6:", "hexadecimal digits"},
      {"s = \"\\ud800\"\n", "t.toml:1:6:", "not a Unicode scalar"},
      {"s = \"\\u0000\"\n", "t.toml:1:6:", "not allowed"},
      {"s = \"a\x01\"\n", "t.toml:1:7:", "control character"},
      {"# bad \x7f comment\n", "t.toml:1:7:", "control character"},
      {"\xff = 1\n", "t.toml:1:1:", "UTF-8"},
      {"s = \"\xc3\"\n", "t.toml:1:6:", "UTF-8"},
      {"s = \"\xe9\"\n", "t.toml:1:6:", "UTF-8"},  /* Latin-1, not UTF-8 */
      {"a = 1\rb = 2\n", "t.toml:1:6:", "after a value"},
      {"= 1\n", "t.toml:1:1:", "expected a key"},
      {"\"\" = 1\n", "t.toml:1:1:", "empty key"},
      {"a. = 1\n", "t.toml:1:4:", "expected a key"},
      {"[]\n", "t.toml:1:2:", "expected a key"},
      {"[t\n", "t.toml:1:3:", "expected ']'"},
      {"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q = 1\n", "t.toml:1:33:", "dotted parts"},
  };
  int nbad = (int)(sizeof bad / sizeof bad[0]);
  CHECK(nbad >= 12);
  for (int i = 0; i < nbad; i++) {
    Recs rs;
    int rc = parse(ctx, bad[i].text, &rs);
    if (rc != WEAR_ERR_FORMAT || !strstr(wear_ctx_last_error(ctx), bad[i].where) ||
        !strstr(wear_ctx_last_error(ctx), bad[i].why)) {
      fprintf(stderr, "bad input %d '%s': rc %d, message '%s', expected '%s' ... '%s'\n", i,
              bad[i].text, rc, wear_ctx_last_error(ctx), bad[i].where, bad[i].why);
      check_failures++;
    }
  }

  /* keys: 128 characters is one too many, also when table and key add up */
  char text[400];
  memset(text, 'k', 128);
  snprintf(text + 128, sizeof text - 128, " = 1\n");
  CHECK_FAILS(ctx, wear_toml_parse(ctx, text, "t.toml", noop, NULL), WEAR_ERR_FORMAT,
              "t.toml:1:1: key longer than 127");
  snprintf(text, sizeof text, "[%.*s]\n%.*s = 1\n", 70, "tttttttttttttttttttttttttttttttttttt"
           "tttttttttttttttttttttttttttttttttttttttttttttttttttttttttttt", 70,
           "kkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkk");
  CHECK_FAILS(ctx, wear_toml_parse(ctx, text, "t.toml", noop, NULL), WEAR_ERR_FORMAT,
              "t.toml:2:1: key too long");
}

/* ---- the reader: every prefix and many single-byte changes of a valid document ---------------- */
static const char valid_doc[] =
    "# header comment\n"
    "name = \"25CrMo4 \\u00e9\\t\"\n"
    "kind = 'steel'\n"
    "density = 7_850.0   # kg/m3\n"
    "flag = true\n"
    "[composition]\n"
    "C = 0.25\n"
    "\"Mo\" = 2.2e-1\n"
    "[thermal.conductivity]\n"
    "temperature = [293.15, 373.15,\n"
    "  573.15, # comment\n"
    "]\n"
    "value = [43.5, 42.7, 40.6]\n"
    "sub.key = -1E+3\n"
    "[units]\n"
    "\"thermal.conductivity.value\" = \"W/(m K)\"\r\n";

static void test_toml_robust(WearCtx *ctx) {
  size_t len = strlen(valid_doc);
  Recs rs;
  CHECK_OK(ctx, parse(ctx, valid_doc, &rs));
  CHECK(rs.n == 10);
  char *copy = malloc(len + 1);
  CHECK(copy != NULL);
  if (!copy)
    return;
  int ok = 0, format = 0, other = 0;
  for (size_t cut = 0; cut <= len; cut++) {
    memcpy(copy, valid_doc, cut);
    copy[cut] = '\0';
    int rc = wear_toml_parse(ctx, copy, "cut.toml", noop, NULL);
    if (rc == WEAR_OK)
      ok++;
    else if (rc == WEAR_ERR_FORMAT && strstr(wear_ctx_last_error(ctx), "cut.toml:"))
      format++;
    else
      other++;
  }
  CHECK(other == 0);
  CHECK(ok > 0 && format > 0);
  /* each byte replaced by characters that matter to the grammar */
  static const char subst[] = "\"'[]{}=.,#\n\r\t \\_+-e0x\x01\x80\xff";
  other = 0;
  for (size_t i = 0; i < len; i++)
    for (size_t k = 0; k < sizeof subst - 1; k++) {
      memcpy(copy, valid_doc, len + 1);
      copy[i] = subst[k];
      int rc = wear_toml_parse(ctx, copy, "sub.toml", noop, NULL);
      if (rc != WEAR_OK && rc != WEAR_ERR_FORMAT)
        other++;
    }
  CHECK(other == 0);
  free(copy);

  /* deep and wide inputs stay bounded: long arrays, many keys, many brackets */
  size_t big = 200000;
  char *s = malloc(big + 64);
  CHECK(s != NULL);
  if (!s)
    return;
  size_t p = (size_t)snprintf(s, 64, "a = [");
  while (p + 3 < big) {
    s[p++] = '1';
    s[p++] = ',';
  }
  s[p++] = ']';
  s[p] = '\0';
  CHECK_OK(ctx, wear_toml_parse(ctx, s, "big.toml", noop, NULL));
  memset(s, '[', big);
  s[big] = '\0';
  CHECK(wear_toml_parse(ctx, s, "brackets.toml", noop, NULL) == WEAR_ERR_FORMAT);
  p = 0;
  for (int i = 0; p + 32 < big; i++)
    p += (size_t)snprintf(s + p, 32, "k%d = %d\n", i, i);
  CHECK_OK(ctx, wear_toml_parse(ctx, s, "keys.toml", noop, NULL));
  free(s);
}

/* ---- the material API ------------------------------------------------------------------------- */
static void test_api(WearCtx *ctx) {
  WearMaterial *m = NULL;
  CHECK(wear_material_create(NULL, "x", "steel", &m) == WEAR_ERR_ARGUMENT);
  CHECK_FAILS(ctx, wear_material_create(ctx, "", "steel", &m), WEAR_ERR_ARGUMENT, "name");
  CHECK_FAILS(ctx, wear_material_create(ctx, "x", NULL, &m), WEAR_ERR_ARGUMENT, "kind");
  CHECK(m == NULL);
  CHECK_OK(ctx, wear_material_create(ctx, "test_steel", "steel", &m));
  CHECK(!strcmp(wear_material_name(m), "test_steel"));
  CHECK(!strcmp(wear_material_kind(m), "steel"));
  CHECK(wear_material_key_count(m) == 0);
  double v;
  CHECK_FAILS(ctx, wear_material_real(m, "density", &v), WEAR_ERR_KEY, "it has none");

  CHECK_OK(ctx, wear_material_set(m, "density", "kg/m^3", 1, (double[]){7850}));
  double table[3] = {1, 2, 3};
  CHECK_OK(ctx, wear_material_set(m, "thermal.conductivity.value", "W/(m K)", 3, table));
  CHECK_OK(ctx, wear_material_set_string(m, "standard", "EN 10083-3"));
  CHECK(wear_material_key_count(m) == 3);
  CHECK(!strcmp(wear_material_key(m, 1), "thermal.conductivity.value"));
  CHECK(wear_material_key(m, 3) == NULL && wear_material_key(m, -1) == NULL);

  int n;
  const double *vals;
  const char *unit, *str;
  CHECK_OK(ctx, wear_material_real(m, "density", &v));
  CHECK(v == 7850);
  CHECK_OK(ctx, wear_material_get(m, "thermal.conductivity.value", &n, &vals, &unit));
  CHECK(n == 3 && vals[2] == 3 && !strcmp(unit, "W/(m K)"));
  CHECK_OK(ctx, wear_material_string(m, "standard", &str));
  CHECK(!strcmp(str, "EN 10083-3"));
  CHECK_OK(ctx, wear_material_get(m, "standard", &n, &vals, &unit));
  CHECK(n == -1 && vals == NULL && !strcmp(unit, ""));
  CHECK_FAILS(ctx, wear_material_real(m, "thermal.conductivity.value", &v), WEAR_ERR_ARGUMENT,
              "table of 3 values");
  CHECK_FAILS(ctx, wear_material_real(m, "standard", &v), WEAR_ERR_ARGUMENT, "is a string");
  CHECK_FAILS(ctx, wear_material_string(m, "density", &str), WEAR_ERR_ARGUMENT, "not a string");
  CHECK_FAILS(ctx, wear_material_real(m, "densty", &v), WEAR_ERR_KEY, "closest: 'density'");

  /* replacing keeps the position; bad values leave the old one */
  CHECK_OK(ctx, wear_material_set(m, "density", "kg/m^3", 1, (double[]){7800}));
  CHECK(wear_material_key_count(m) == 3 && !strcmp(wear_material_key(m, 0), "density"));
  CHECK_FAILS(ctx, wear_material_set(m, "density", "kg/m^3", 1, (double[]){NAN}), WEAR_ERR_RANGE,
              "finite");
  CHECK_FAILS(ctx, wear_material_set(m, "density", "kg/m^3", 2, NULL), WEAR_ERR_ARGUMENT,
              "density");
  CHECK_OK(ctx, wear_material_real(m, "density", &v));
  CHECK(v == 7800);
  CHECK_OK(ctx, wear_material_set_string(m, "density", "now a string"));
  CHECK_OK(ctx, wear_material_string(m, "density", &str));
  CHECK(!strcmp(str, "now a string"));
  CHECK_OK(ctx, wear_material_set(m, "density", NULL, 1, (double[]){7850}));
  CHECK_FAILS(ctx, wear_material_set(m, "", "1", 1, (double[]){1}), WEAR_ERR_ARGUMENT, "empty");
  char longkey[200];
  memset(longkey, 'k', 150);
  longkey[150] = '\0';
  CHECK_FAILS(ctx, wear_material_set(m, longkey, "1", 1, (double[]){1}), WEAR_ERR_RANGE,
              "longer than 127");
  CHECK_FAILS(ctx, wear_material_set(m, "x", "a unit string far longer than 31 chars", 1,
                                     (double[]){1}), WEAR_ERR_RANGE, "longer than 31");
  CHECK_OK(ctx, wear_material_set(m, "empty", "1", 0, NULL));

  /* a deep copy outlives the original */
  WearMaterial *c = NULL;
  CHECK_OK(ctx, wear_material_copy(m, &c));
  wear_material_destroy(&m);
  CHECK(m == NULL);
  wear_material_destroy(&m); /* NULL-safe */
  wear_material_destroy(NULL);
  CHECK(c && wear_material_key_count(c) == 4);
  CHECK_OK(ctx, wear_material_get(c, "thermal.conductivity.value", &n, &vals, &unit));
  CHECK(n == 3 && vals[0] == 1 && !strcmp(unit, "W/(m K)"));
  CHECK_OK(ctx, wear_material_string(c, "standard", &str));
  CHECK(!strcmp(str, "EN 10083-3"));
  CHECK(!strcmp(wear_material_name(c), "test_steel"));
  wear_material_destroy(&c);
  CHECK(wear_material_key_count(NULL) == 0 && !strcmp(wear_material_name(NULL), ""));
}

/* ---- the loader's rules, on files written here ------------------------------------------------ */
static char tmpdir[64];

static const char *write_file(const char *rel, const char *text) {
  static char path[256];
  snprintf(path, sizeof path, "%s/%s", tmpdir, rel);
  char dir[256];
  wear_strlcpy(dir, path, sizeof dir);
  for (char *p = dir + strlen(tmpdir) + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      mkdir(dir, 0700);
      *p = '/';
    }
  FILE *f = fopen(path, "wb");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
  return path;
}

static void test_load_rules(WearCtx *ctx) {
  wear_strlcpy(tmpdir, "/tmp/wear_test_material_XXXXXX", sizeof tmpdir);
  CHECK(mkdtemp(tmpdir) != NULL);
  WearMaterial *m = NULL;
  const char *p;

  p = write_file("good.toml", "name = \"g\"\nkind = \"steel\"\nx = 1\n[t]\nT = 2\nu = 3\n"
                              "[units]\nx = \"m\"\nt = \"Pa\"\n\"t.u\" = \"K\"\n");
  CHECK_OK(ctx, wear_material_load(ctx, p, &m));
  int n;
  const double *v;
  const char *unit;
  CHECK_OK(ctx, wear_material_get(m, "t.T", &n, &v, &unit));
  CHECK(!strcmp(unit, "Pa")); /* the prefix "t" */
  CHECK_OK(ctx, wear_material_get(m, "t.u", &n, &v, &unit));
  CHECK(!strcmp(unit, "K")); /* the longest match wins */
  CHECK(!strcmp(m->source, p));
  wear_material_destroy(&m);

  p = write_file("noname.toml", "kind = \"steel\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "noname.toml: missing "
              "top-level string 'name'");
  p = write_file("nokind.toml", "name = \"x\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "'kind'");
  p = write_file("numname.toml", "name = 3\nkind = \"steel\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "'name' must be a string");
  p = write_file("nounit.toml", "name = \"x\"\nkind = \"steel\"\ndensity = 1\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "no unit for 'density'");
  p = write_file("unused.toml", "name = \"x\"\nkind = \"steel\"\n[units]\ndensty = \"kg/m^3\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "names 'densty'");
  p = write_file("strunit.toml", "name = \"x\"\nkind = \"steel\"\nd = \"s\"\n[units]\nd = \"m\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "takes no unit");
  p = write_file("numunit.toml", "name = \"x\"\nkind = \"steel\"\nd = 1\n[units]\nd = 1\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "must be a string");
  p = write_file("table1.toml", "name = \"x\"\nkind = \"steel\"\n[k]\ntemperature = [1, 2]\n"
                                "value = [1, 2, 3]\n[units]\nk.temperature = \"K\"\nk.value = \"1\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "has 3 values");
  p = write_file("table2.toml", "name = \"x\"\nkind = \"steel\"\n[k]\ntemperature = [2, 1]\n"
                                "value = [1, 2]\n[units]\nk.temperature = \"K\"\nk.value = \"1\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "must increase");
  p = write_file("table3.toml", "name = \"x\"\nkind = \"steel\"\n[k]\ntemperature = [1, 2]\n"
                                "value = [1, 2]\n[units]\nk.temperature = \"C\"\nk.value = \"1\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "must be in K");
  p = write_file("table4.toml", "name = \"x\"\nkind = \"steel\"\nk.value = [1]\n[units]\nk = \"1\"\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "no array 'k.temperature'");
  p = write_file("syntax.toml", "name = \"x\"\nkind = \"steel\"\ndensity = 7850 kg\n");
  CHECK_FAILS(ctx, wear_material_load(ctx, p, &m), WEAR_ERR_FORMAT, "syntax.toml:3:16:");
  CHECK(m == NULL);

  /* find checks that a file says what its path says */
  CHECK_OK(ctx, wear_ctx_add_data_dir(ctx, tmpdir));
  write_file("materials/steel/wrong.toml", "name = \"other\"\nkind = \"steel\"\n");
  CHECK_FAILS(ctx, wear_material_find(ctx, "steel", "wrong", &m), WEAR_ERR_FORMAT,
              "name = \"wrong\"");
  write_file("materials/steel/mine.toml", "name = \"mine\"\nkind = \"steel\"\nx = 2\n"
                                          "[units]\nx = \"1\"\n");
  CHECK_OK(ctx, wear_material_find(ctx, "steel", "mine", &m));
  wear_material_destroy(&m);

  /* clean up what this test wrote */
  static const char *const files[] = {
      "good.toml", "noname.toml", "nokind.toml", "numname.toml", "nounit.toml", "unused.toml",
      "strunit.toml", "numunit.toml", "table1.toml", "table2.toml", "table3.toml",
      "table4.toml", "syntax.toml", "materials/steel/wrong.toml", "materials/steel/mine.toml",
      "materials/steel", "materials", ""};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s", tmpdir, files[i]);
    remove(path);
  }
}

/* ---- the data files against their sources ----------------------------------------------------- */
static double real(WearCtx *ctx, const WearMaterial *m, const char *key) {
  double v = NAN;
  CHECK_OK(ctx, wear_material_real(m, key, &v));
  return v;
}

/* value of a X.temperature / X.value table at a temperature that is one of its points */
static double table_at(WearCtx *ctx, const WearMaterial *m, const char *table, double T) {
  char tk[128], vk[128];
  snprintf(tk, sizeof tk, "%s.temperature", table);
  snprintf(vk, sizeof vk, "%s.value", table);
  int nt = 0, nv = 0;
  const double *t = NULL, *v = NULL;
  CHECK_OK(ctx, wear_material_get(m, tk, &nt, &t, NULL));
  CHECK_OK(ctx, wear_material_get(m, vk, &nv, &v, NULL));
  CHECK(nt == nv && nt > 1);
  for (int i = 0; t && v && i < nt && i < nv; i++)
    if (fabs(t[i] - T) < 1e-9)
      return v[i];
  return NAN;
}

static void test_data(WearCtx *ctx) {
  const char *data = getenv("WEAR_DATA_PATH");
  CHECK(data != NULL);
  if (!data)
    return;
  CHECK_OK(ctx, wear_ctx_add_data_dir(ctx, data));
  WearMaterial *m = NULL;
  const char *unit, *s;
  int n;
  const double *v;

  CHECK_OK(ctx, wear_material_find(ctx, "steel", "25CrMo4", &m));
  if (m) {
    double C = real(ctx, m, "composition.C");
    CHECK(C >= 0.22 && C <= 0.29); /* EN 10083-3 */
    CHECK(real(ctx, m, "composition_min.C") == 0.22);
    CHECK(real(ctx, m, "composition_max.C") == 0.29);
    static const char *const elements[] = {"C", "Si", "Mn", "Cr", "Mo", "Ni", "V", "Co"};
    for (int i = 0; i < 8; i++) {
      char key[64];
      snprintf(key, sizeof key, "composition.%s", elements[i]);
      CHECK_OK(ctx, wear_material_get(m, key, &n, &v, &unit));
      CHECK(n == 1 && !strcmp(unit, "wt%"));
    }
    for (int i = 0; i < 5; i++) { /* nominal inside the standard's range */
      char kmin[64], kmax[64], k[64];
      snprintf(k, sizeof k, "composition.%s", elements[i]);
      snprintf(kmin, sizeof kmin, "composition_min.%s", elements[i]);
      snprintf(kmax, sizeof kmax, "composition_max.%s", elements[i]);
      double x = real(ctx, m, k);
      CHECK(x >= real(ctx, m, kmin) && x <= real(ctx, m, kmax));
    }
    CHECK(real(ctx, m, "density") == 7850);
    CHECK(real(ctx, m, "elastic.youngs_modulus") == 210e9);
    CHECK(real(ctx, m, "elastic.poisson_ratio") == 0.3);
    CHECK(real(ctx, m, "metallurgy.latent_heat_pearlite") == 82e3);
    CHECK(real(ctx, m, "metallurgy.austenitising_temperature") == 1123.15);
    CHECK(real(ctx, m, "metallurgy.grain_size_astm") == 8);
    CHECK(table_at(ctx, m, "thermal.conductivity", 373.15) == 42.7); /* AISI 4130, 100 C */
    CHECK(table_at(ctx, m, "thermal.conductivity", 573.15) == 40.6); /* 300 C */
    CHECK(table_at(ctx, m, "thermal.specific_heat", 373.15) == 477);
    CHECK_OK(ctx, wear_material_get(m, "thermal.conductivity.value", &n, &v, &unit));
    CHECK(!strcmp(unit, "W/(m K)"));
    CHECK_OK(ctx, wear_material_string(m, "standard", &s));
    CHECK(!strcmp(s, "EN 10083-3"));
    CHECK(strstr(m->source, "materials/steel/25CrMo4.toml") != NULL);
    /* an unknown key names the closest one */
    double x;
    CHECK_FAILS(ctx, wear_material_real(m, "composition.Crr", &x), WEAR_ERR_KEY,
                "closest: 'composition.Cr'");
    CHECK_FAILS(ctx, wear_material_real(m, "thermal.conductivity", &x), WEAR_ERR_KEY,
                "closest: 'thermal.conductivity.value'");
  }
  wear_material_destroy(&m);

  CHECK_OK(ctx, wear_material_find(ctx, "steel", "65Mn", &m));
  if (m) {
    double C = real(ctx, m, "composition.C");
    CHECK(C >= 0.62 && C <= 0.70); /* GB/T 1222 */
    double Mn = real(ctx, m, "composition.Mn");
    CHECK(Mn >= 0.90 && Mn <= 1.20);
    CHECK(real(ctx, m, "density") == 7850);              /* seed 001 Table 2 */
    CHECK(real(ctx, m, "elastic.shear_modulus") == 7.9e10);
    CHECK(real(ctx, m, "elastic.poisson_ratio") == 0.3);
    CHECK(real(ctx, m, "contact.soil.restitution") == 0.5);
    CHECK(real(ctx, m, "contact.soil.static_friction") == 0.64);
    CHECK(real(ctx, m, "contact.soil.rolling_friction") == 0.2);
    CHECK_CLOSE(real(ctx, m, "elastic.youngs_modulus"),
                2 * 7.9e10 * 1.3, 1e-9 * 2.054e11, "E = 2G(1+nu), rounded to 4 digits");
  }
  wear_material_destroy(&m);

  CHECK_OK(ctx, wear_material_find(ctx, "soil", "seed001_soil", &m));
  if (m) {
    double rho = real(ctx, m, "density"), G = real(ctx, m, "elastic.shear_modulus");
    double nu = real(ctx, m, "elastic.poisson_ratio"), R = real(ctx, m, "particle.radius");
    double fmin = real(ctx, m, "particle.size_factor_min");
    CHECK(rho == 2550 && G == 1e8 && nu == 0.3 && R == 1.5e-3);
    CHECK(fmin == 0.95 && real(ctx, m, "particle.size_factor_max") == 1.05);
    CHECK(real(ctx, m, "bulk_density") == 1270);
    CHECK(real(ctx, m, "moisture_content") == 22.33);
    CHECK(real(ctx, m, "contact.soil.restitution") == 0.6);
    CHECK(real(ctx, m, "contact.soil.static_friction") == 0.54);
    CHECK(real(ctx, m, "contact.soil.rolling_friction") == 0.3);
    CHECK_OK(ctx, wear_material_get(m, "elastic.shear_modulus", &n, &v, &unit));
    CHECK(!strcmp(unit, "Pa"));
    /* EDEM's Rayleigh step from the smallest particle: the seed prints 2.4426e-5 s */
    const double pi = 3.14159265358979323846;
    double TR = pi * fmin * R * sqrt(rho / G) / (0.1631 * nu + 0.8766);
    CHECK_CLOSE(TR, 2.4426e-5, 1e-4 * 2.4426e-5, "the seed prints 5 significant digits");
  }
  wear_material_destroy(&m);

  CHECK_OK(ctx, wear_material_find(ctx, "quenchant", "water", &m));
  if (m) {
    CHECK(table_at(ctx, m, "heat_transfer_coefficient", 623.15) == 15000); /* 350 C peak */
    CHECK(table_at(ctx, m, "heat_transfer_coefficient", 1173.15) == 500);  /* film boiling */
    CHECK(table_at(ctx, m, "heat_transfer_coefficient", 373.15) == 1200);  /* convection */
    CHECK_OK(ctx, wear_material_get(m, "heat_transfer_coefficient.value", &n, &v, &unit));
    CHECK(n == 13 && !strcmp(unit, "W/(m^2 K)"));
    CHECK(real(ctx, m, "bath_temperature") == 293.15);
  }
  wear_material_destroy(&m);

  CHECK_OK(ctx, wear_material_find(ctx, "abrasive", "g65_sand", &m));
  if (m) {
    CHECK(real(ctx, m, "hardness") == 1100); /* seed 000: Ha = 1100 HV30 */
    CHECK_OK(ctx, wear_material_get(m, "hardness", &n, &v, &unit));
    CHECK(!strcmp(unit, "HV30"));
  }
  wear_material_destroy(&m);

  /* not found: the message says where it looked and what there is */
  CHECK_FAILS(ctx, wear_material_find(ctx, "soil", "clay", &m), WEAR_ERR_KEY,
              "no soil material 'clay'");
  CHECK(strstr(wear_ctx_last_error(ctx), "available: seed001_soil") != NULL);
  CHECK(strstr(wear_ctx_last_error(ctx), "materials/soil") != NULL);
  CHECK_FAILS(ctx, wear_material_find(ctx, "steel", "25CrMo5", &m), WEAR_ERR_KEY,
              "did you mean '25CrMo4'?");
  CHECK(strstr(wear_ctx_last_error(ctx), "65Mn") != NULL);
  CHECK_FAILS(ctx, wear_material_find(ctx, "stone", "granite", &m), WEAR_ERR_KEY,
              "kinds available: abrasive, quenchant, soil, steel");
  CHECK_FAILS(ctx, wear_material_find(ctx, "steel", "../steel/25CrMo4", &m), WEAR_ERR_ARGUMENT,
              "not a plain name");
  CHECK_FAILS(ctx, wear_material_find(ctx, "..", "x", &m), WEAR_ERR_ARGUMENT, "plain name");
  CHECK(m == NULL);

  /* a missing file names its path and the system's reason */
  CHECK_FAILS(ctx, wear_material_load(ctx, "/nonexistent/dir/steel.toml", &m), WEAR_ERR_IO,
              "'/nonexistent/dir/steel.toml': No such file or directory");
  CHECK_FAILS(ctx, wear_material_load(ctx, data, &m), WEAR_ERR_IO, data); /* a directory */
  CHECK(m == NULL);
}

int main(void) {
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx) != WEAR_OK) {
    fprintf(stderr, "cannot create a context\n");
    return 1;
  }
  test_toml_accepts(ctx);
  test_toml_rejects(ctx);
  test_toml_robust(ctx);
  test_api(ctx);
  test_load_rules(ctx);
  test_data(ctx);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
