/* HDF5 files: save / checkpoint / load round trips bit for bit, the XDMF sidecar references
 * datasets of exactly the shapes it states, and every kind of bad file or failed write ends in
 * a clean error that leaves what was on disk alone. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdint.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>

#include "check.h"
#include "internal.h"
#include "wear/wear.h"

static char tmpdir[1024]; /* short, so every path built from it fits PATH_MAX */

static void in_tmp(char *out, size_t n, const char *name) {
  snprintf(out, n, "%s/%s", tmpdir, name);
}

/* ---- file helpers -------------------------------------------------------------------------- */
static unsigned char *read_all(const char *path, size_t *n) {
  *n = 0;
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char *buf = malloc(len > 0 ? (size_t)len : 1);
  if (buf && len > 0 && fread(buf, 1, (size_t)len, f) != (size_t)len) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  if (buf)
    *n = (size_t)len;
  return buf;
}

static int write_all(const char *path, const void *data, size_t n) {
  FILE *f = fopen(path, "wb");
  if (!f)
    return -1;
  size_t w = n ? fwrite(data, 1, n, f) : 0;
  fclose(f);
  return w == n ? 0 : -1;
}

/* Files in tmpdir whose name contains part. */
static int count_files(const char *part) {
  DIR *d = opendir(tmpdir);
  int n = 0;
  struct dirent *e;
  while (d && (e = readdir(d)))
    if (strstr(e->d_name, part))
      n++;
  if (d)
    closedir(d);
  return n;
}

static void remove_tree(const char *dir) {
  DIR *d = opendir(dir);
  struct dirent *e;
  char p[PATH_MAX + 300];
  while (d && (e = readdir(d))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
      continue;
    snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
    struct stat st;
    if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
      remove_tree(p);
    else
      unlink(p);
  }
  if (d)
    closedir(d);
  rmdir(dir);
}

/* Every HDF5 id the library opened must be closed again. */
static ssize_t open_hdf5_objects(void) { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); }

/* ---- the scene ----------------------------------------------------------------------------- */
/* A value with every bit of the mantissa in use, so a lossy path cannot round trip it. */
static double odd(int64_t i, int salt) { return sin(0.37 * (double)i + salt) * (1.0 + i) / 3.0; }

static void fill_field(WearField *f, int salt) {
  int64_t n = wear_field_count(f) * wear_field_ncomp(f);
  double *d = wear_field_data(f);
  for (int64_t i = 0; i < n; i++)
    d[i] = odd(i, salt);
}

static WearScene *build_scene(WearCtx *ctx, int order) {
  WearScene *s = NULL;
  WearMesh *mesh = NULL;
  WearField *f = NULL;
  WearEffect *e = NULL;
  WearSurface *surf = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  if (!s)
    return NULL;
  CHECK_OK(ctx, wear_scene_set_text(s, "[scene]\nname = \"h\\u00e9at\" # é, \"quotes\"\n"));
  const double lo[3] = {0, 0, 0}, hi[3] = {1.0, 0.5, 0.25};
  const int n[3] = {3, 2, 2};
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, order, &mesh));
  CHECK_OK(ctx, wear_scene_set_mesh(s, &mesh));

  CHECK_OK(ctx, wear_scene_add_field(s, "temperature", "K", WEAR_LOC_NODE, 1, NULL, &f));
  if (f)
    fill_field(f, 1);
  CHECK_OK(ctx, wear_scene_add_field(s, "stress", "Pa", WEAR_LOC_ELEMENT, 6, NULL, &f));
  if (f)
    fill_field(f, 2);
  CHECK_OK(ctx, wear_scene_add_field(s, "flux", "W/m^2", WEAR_LOC_FACE, 3, NULL, &f));
  if (f)
    fill_field(f, 3);
  CHECK_OK(ctx, wear_scene_add_field(s, "grad", "K/m", WEAR_LOC_ELEMENT, 9, NULL, &f));
  if (f)
    fill_field(f, 4);
  CHECK_OK(ctx, wear_scene_add_field(s, "pair", "1", WEAR_LOC_NODE, 2, NULL, &f));
  if (f)
    fill_field(f, 5);

  /* particles: add, give every array known values, remove one so ids have a gap */
  WearParticles *p = wear_scene_particles(s);
  double xyz[15], rad[5];
  int32_t mat[5] = {0, 1, 0, 1, 2};
  for (int i = 0; i < 15; i++)
    xyz[i] = odd(i, 6);
  for (int i = 0; i < 5; i++)
    rad[i] = 1e-3 * (1 + i) + odd(i, 7) * 1e-5;
  CHECK_OK(ctx, wear_particles_add(p, 5, xyz, rad, mat, 2650.0));
  for (int a = 0; a < WEAR_P_ARRAY_COUNT; a++) {
    double *arr = wear_particles_array(p, a);
    int nc = wear_particle_array_ncomp(a);
    for (int i = 0; arr && a != WEAR_P_POSITION && a != WEAR_P_RADIUS && i < 5 * nc; i++)
      arr[i] = odd(i, 10 + a);
  }
  uint8_t gone[5] = {0, 0, 1, 0, 0};
  CHECK_OK(ctx, wear_particles_remove(p, gone));
  CHECK(wear_particles_count(p) == 4);

  /* surfaces: one from arrays with motion, one from the mesh boundary */
  const double sx[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.125};
  const int64_t st[6] = {0, 1, 2, 0, 2, 3};
  const int32_t sr[2] = {0, 1};
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 4, sx, 2, st, sr, &surf));
  const double vel[3] = {1.5, -2.0, 0.1}, om[3] = {0, 0, 0.5}, org[3] = {0.1, 0.2, 0.3};
  if (surf)
    CHECK_OK(ctx, wear_surface_set_motion(surf, vel, om, org));
  CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "bottom", "zmin", NULL));
  CHECK_OK(ctx, wear_scene_add_field(s, "wear_depth", "m", WEAR_LOC_SURFACE, 1, "tool", &f));
  if (f)
    fill_field(f, 8);
  CHECK_OK(ctx, wear_scene_add_field(s, "pressure", "Pa", WEAR_LOC_SURFACE, 1, "bottom", &f));
  if (f)
    fill_field(f, 9);
  CHECK_OK(ctx, wear_scene_add_field(s, "charge", "C", WEAR_LOC_PARTICLE, 1, NULL, &f));
  if (f)
    fill_field(f, 11);
  CHECK_OK(ctx, wear_scene_add_field(s, "spin_axis", "1", WEAR_LOC_PARTICLE, 3, NULL, &f));
  if (f)
    fill_field(f, 12);

  /* a material with scalar, table, empty and string properties */
  WearMaterial *m = NULL;
  CHECK_OK(ctx, wear_material_create(ctx, "steel-x", "steel", &m));
  if (m) {
    const double rho = 7850.0, k[3] = {45.0, 41.25, odd(3, 13)};
    CHECK_OK(ctx, wear_material_set(m, "density", "kg/m^3", 1, &rho));
    CHECK_OK(ctx, wear_material_set(m, "thermal.conductivity", "W/(m K)", 3, k));
    CHECK_OK(ctx, wear_material_set_string(m, "kind_note", "a, b \"c\"\ttab"));
    CHECK_OK(ctx, wear_material_set(m, "empty.table", "1", 0, NULL));
    CHECK_OK(ctx, wear_material_set_string(m, "source", "string named like a group attr"));
    wear_strlcpy(m->source, "/data/materials/steel/x.toml", sizeof m->source);
    CHECK_OK(ctx, wear_scene_add_material(s, m));
    wear_material_destroy(&m);
  }
  CHECK_OK(ctx, wear_material_create(ctx, "sand", "soil", &m));
  if (m) {
    const double phi = 0.6;
    CHECK_OK(ctx, wear_material_set(m, "friction", "1", 1, &phi));
    CHECK_OK(ctx, wear_scene_add_material(s, m));
    wear_material_destroy(&m);
  }

  /* a series of several rows */
  for (int r = 0; r < 7; r++) {
    double row[3] = {0.5 * r, odd(r, 14), odd(r, 15)};
    CHECK_OK(ctx, wear_scene_series_append(s, "probe.tip", "t[s],T[K],x[m]", 3, row));
  }
  double one = 1.0 / 3.0;
  CHECK_OK(ctx, wear_scene_series_append(s, "single", "v[1]", 1, &one));

  /* effects with parameters of every type (never set up: no plugin is opened) */
  CHECK_OK(ctx, wear_scene_add_effect(s, "probe.tip", "probe", &e));
  if (e) {
    CHECK_OK(ctx, wear_effect_set_string(e, "fields", "temperature,stress"));
    CHECK_OK(ctx, wear_effect_set_real(e, "interval", odd(1, 16)));
    CHECK_OK(ctx, wear_effect_set_int(e, "every", -3));
    CHECK_OK(ctx, wear_effect_set_bool(e, "verbose", 1));
    e->clock = odd(2, 17);
    e->calls = 12;
  }
  CHECK_OK(ctx, wear_scene_add_effect(s, "probe.body", "probe", &e));
  if (e)
    CHECK_OK(ctx, wear_effect_set_string(e, "fields", "flux\twith tab\nnewline \\ back"));
  CHECK_OK(ctx, wear_scene_add_effect(s, "bare", "probe", NULL));
  CHECK_OK(ctx, wear_scene_set_step_count(s, 42));
  return s;
}

/* ---- comparison ---------------------------------------------------------------------------- */
static int same_bytes(const void *a, const void *b, size_t n) {
  return n == 0 || (a && b && memcmp(a, b, n) == 0);
}
#define SAME_BYTES(a, b, n) CHECK(same_bytes((a), (b), (n)))

static void compare_scenes(WearScene *a, WearScene *b) {
  CHECK(strcmp(wear_scene_text(a), wear_scene_text(b)) == 0);
  CHECK(wear_scene_step_count(a) == wear_scene_step_count(b));

  WearMesh *ma = wear_scene_mesh(a), *mb = wear_scene_mesh(b);
  CHECK((ma == NULL) == (mb == NULL));
  if (ma && mb) {
    int64_t nn = wear_mesh_node_count(ma), nt = wear_mesh_tet_count(ma),
            nf = wear_mesh_tri_count(ma);
    int npt = wear_mesh_nodes_per_tet(ma);
    CHECK(nn == wear_mesh_node_count(mb));
    CHECK(nt == wear_mesh_tet_count(mb));
    CHECK(nf == wear_mesh_tri_count(mb));
    CHECK(npt == wear_mesh_nodes_per_tet(mb));
    if (nn == wear_mesh_node_count(mb) && nt == wear_mesh_tet_count(mb) &&
        nf == wear_mesh_tri_count(mb) && npt == wear_mesh_nodes_per_tet(mb)) {
      SAME_BYTES(wear_mesh_nodes(ma), wear_mesh_nodes(mb), (size_t)nn * 3 * sizeof(double));
      SAME_BYTES(wear_mesh_tets(ma), wear_mesh_tets(mb), (size_t)(nt * npt) * sizeof(int64_t));
      SAME_BYTES(wear_mesh_tris(ma), wear_mesh_tris(mb), (size_t)nf * 3 * sizeof(int64_t));
      SAME_BYTES(wear_mesh_tri_regions(ma), wear_mesh_tri_regions(mb),
                 (size_t)nf * sizeof(int32_t));
    }
    CHECK(wear_mesh_region_count(ma) == wear_mesh_region_count(mb));
    for (int r = 0; r < wear_mesh_region_count(ma) && r < wear_mesh_region_count(mb); r++)
      CHECK(strcmp(wear_mesh_region_name(ma, r), wear_mesh_region_name(mb, r)) == 0);
    CHECK(wear_mesh_generation(ma) != wear_mesh_generation(mb)); /* not stored */
  }

  CHECK(wear_scene_field_count(a) == wear_scene_field_count(b));
  for (int i = 0; i < wear_scene_field_count(a) && i < wear_scene_field_count(b); i++) {
    WearField *fa = wear_scene_field_at(a, i), *fb = wear_scene_field_at(b, i);
    CHECK(strcmp(wear_field_name(fa), wear_field_name(fb)) == 0);
    CHECK(strcmp(wear_field_unit(fa), wear_field_unit(fb)) == 0);
    CHECK(strcmp(wear_field_surface(fa), wear_field_surface(fb)) == 0);
    CHECK(wear_field_location(fa) == wear_field_location(fb));
    CHECK(wear_field_ncomp(fa) == wear_field_ncomp(fb));
    CHECK(wear_field_count(fa) == wear_field_count(fb));
    if (wear_field_count(fa) == wear_field_count(fb) && wear_field_ncomp(fa) == wear_field_ncomp(fb))
      SAME_BYTES(wear_field_data(fa), wear_field_data(fb),
                 (size_t)(wear_field_count(fa) * wear_field_ncomp(fa)) * sizeof(double));
  }

  WearParticles *pa = wear_scene_particles(a), *pb = wear_scene_particles(b);
  int64_t np = wear_particles_count(pa);
  CHECK(np == wear_particles_count(pb));
  CHECK(pa->next_id == pb->next_id);
  if (np == wear_particles_count(pb)) {
    for (int k = 0; k < WEAR_P_ARRAY_COUNT; k++)
      SAME_BYTES(wear_particles_array(pa, k), wear_particles_array(pb, k),
                 (size_t)(np * wear_particle_array_ncomp(k)) * sizeof(double));
    SAME_BYTES(wear_particles_material(pa), wear_particles_material(pb),
               (size_t)np * sizeof(int32_t));
    SAME_BYTES(wear_particles_ids(pa), wear_particles_ids(pb), (size_t)np * sizeof(int64_t));
  }

  CHECK(wear_scene_surface_count(a) == wear_scene_surface_count(b));
  for (int i = 0; i < wear_scene_surface_count(a) && i < wear_scene_surface_count(b); i++) {
    WearSurface *sa = wear_scene_surface_at(a, i), *sb = wear_scene_surface_at(b, i);
    CHECK(strcmp(wear_surface_name(sa), wear_surface_name(sb)) == 0);
    int64_t nn = wear_surface_node_count(sa), nt = wear_surface_tri_count(sa);
    CHECK(nn == wear_surface_node_count(sb) && nt == wear_surface_tri_count(sb));
    if (nn == wear_surface_node_count(sb) && nt == wear_surface_tri_count(sb)) {
      SAME_BYTES(wear_surface_nodes(sa), wear_surface_nodes(sb), (size_t)nn * 3 * sizeof(double));
      SAME_BYTES(wear_surface_tris(sa), wear_surface_tris(sb), (size_t)nt * 3 * sizeof(int64_t));
      SAME_BYTES(wear_surface_tri_regions(sa), wear_surface_tri_regions(sb),
                 (size_t)nt * sizeof(int32_t));
    }
    double va[9], vb[9];
    CHECK_OK(wear_scene_ctx(a), wear_surface_get_motion(sa, va, va + 3, va + 6));
    CHECK_OK(wear_scene_ctx(b), wear_surface_get_motion(sb, vb, vb + 3, vb + 6));
    SAME_BYTES(va, vb, sizeof va);
  }

  CHECK(wear_scene_series_count(a) == wear_scene_series_count(b));
  for (int i = 0; i < wear_scene_series_count(a) && i < wear_scene_series_count(b); i++) {
    const char *name = wear_scene_series_name(a, i);
    CHECK(strcmp(name, wear_scene_series_name(b, i)) == 0);
    int64_t ra = 0, rb = 0;
    int ca = 0, cb = 0;
    const double *da = NULL, *db = NULL;
    const char *cola = NULL, *colb = NULL;
    CHECK_OK(wear_scene_ctx(a), wear_scene_series(a, name, &ra, &ca, &da, &cola));
    CHECK_OK(wear_scene_ctx(b), wear_scene_series(b, name, &rb, &cb, &db, &colb));
    CHECK(ra == rb && ca == cb && cola && colb && strcmp(cola, colb) == 0);
    if (ra == rb && ca == cb)
      SAME_BYTES(da, db, (size_t)(ra * ca) * sizeof(double));
  }

  CHECK(wear_scene_material_count(a) == wear_scene_material_count(b));
  for (int i = 0; i < wear_scene_material_count(a) && i < wear_scene_material_count(b); i++) {
    WearMaterial *xa = wear_scene_material_at(a, i), *xb = wear_scene_material_at(b, i);
    CHECK(strcmp(wear_material_name(xa), wear_material_name(xb)) == 0);
    CHECK(strcmp(wear_material_kind(xa), wear_material_kind(xb)) == 0);
    CHECK(strcmp(xa->source, xb->source) == 0);
    CHECK(wear_material_key_count(xa) == wear_material_key_count(xb));
    for (int k = 0; k < xa->nprops && k < xb->nprops; k++) {
      const WearProperty *qa = &xa->props[k], *qb = &xb->props[k];
      CHECK(strcmp(qa->key, qb->key) == 0);
      CHECK(qa->n == qb->n);
      if (qa->n >= 0 && qa->n == qb->n) {
        CHECK(strcmp(qa->unit, qb->unit) == 0);
        SAME_BYTES(qa->values, qb->values, (size_t)qa->n * sizeof(double));
      } else if (qa->n < 0 && qb->n < 0) {
        CHECK(qa->text && qb->text && strcmp(qa->text, qb->text) == 0);
      }
    }
  }

  CHECK(wear_scene_effect_count(a) == wear_scene_effect_count(b));
  for (int i = 0; i < wear_scene_effect_count(a) && i < wear_scene_effect_count(b); i++) {
    WearEffect *ea = wear_scene_effect_at(a, i), *eb = wear_scene_effect_at(b, i);
    CHECK(strcmp(wear_effect_name(ea), wear_effect_name(eb)) == 0);
    CHECK(strcmp(wear_effect_plugin(ea), wear_effect_plugin(eb)) == 0);
    char *ta = NULL, *tb = NULL;
    CHECK_OK(wear_scene_ctx(a), wear_effect_params_text(ea, &ta));
    CHECK_OK(wear_scene_ctx(b), wear_effect_params_text(eb, &tb));
    CHECK(ta && tb && strcmp(ta, tb) == 0);
    free(ta);
    free(tb);
    CHECK(ea->nvalues == eb->nvalues);
    for (int k = 0; k < ea->nvalues && k < eb->nvalues; k++) {
      const WearParamValue *va = &ea->values[k], *vb = &eb->values[k];
      CHECK(strcmp(va->key, vb->key) == 0 && va->type == vb->type);
      CHECK(memcmp(&va->real, &vb->real, sizeof va->real) == 0 || va->type == WEAR_PARAM_STRING);
      CHECK(va->integer == vb->integer || va->type == WEAR_PARAM_STRING ||
            va->type == WEAR_PARAM_REAL);
      CHECK((!va->text && !vb->text) || (va->text && vb->text && !strcmp(va->text, vb->text)));
    }
    double ca = wear_effect_clock(ea), cb = wear_effect_clock(eb);
    CHECK(memcmp(&ca, &cb, sizeof ca) == 0);
    CHECK(ea->calls == eb->calls);
  }
  CHECK(!wear_scene_is_setup(b));
  CHECK(wear_ctx_loaded_count(wear_scene_ctx(b)) == 0); /* loading opens no plugin */
}

/* ---- XDMF: every DataItem names a dataset of exactly its Dimensions and type ---------------- */
static int attr_value(const char *tag, const char *tag_end, const char *name, char *out,
                      size_t n) {
  char key[64];
  snprintf(key, sizeof key, " %s=\"", name);
  const char *p = strstr(tag, key);
  if (!p || p > tag_end)
    return 0;
  p += strlen(key);
  const char *q = strchr(p, '"');
  if (!q || q > tag_end || (size_t)(q - p) >= n)
    return 0;
  memcpy(out, p, (size_t)(q - p));
  out[q - p] = '\0';
  return 1;
}

/* Returns the number of DataItems checked; *bad counts mismatches. */
static int check_xdmf(const char *xdmf_path, const char *h5name, int *bad) {
  size_t len;
  char *text = (char *)read_all(xdmf_path, &len);
  int items = 0;
  *bad = 0;
  CHECK(text != NULL);
  if (!text)
    return 0;
  text = realloc(text, len + 1);
  text[len] = '\0';
  CHECK(strncmp(text, "<?xml", 5) == 0);
  CHECK(strstr(text, "<Xdmf Version=\"3.0\"") != NULL);
  int open_grids = 0, close_grids = 0;
  for (const char *p = text; (p = strstr(p, "<Grid ")); p++)
    open_grids++;
  for (const char *p = text; (p = strstr(p, "</Grid>")); p++)
    close_grids++;
  CHECK(open_grids == close_grids);

  char dirpart[PATH_MAX];
  wear_strlcpy(dirpart, xdmf_path, sizeof dirpart);
  char *slash = strrchr(dirpart, '/');
  if (slash)
    *slash = '\0';
  for (const char *p = text; (p = strstr(p, "<DataItem")); p++) {
    const char *gt = strchr(p, '>');
    const char *end = gt ? strstr(gt, "</DataItem>") : NULL;
    if (!gt || !end) {
      (*bad)++;
      break;
    }
    char dims[128], ntype[32], prec[8], ref[PATH_MAX];
    if (!attr_value(p, gt, "Dimensions", dims, sizeof dims) ||
        !attr_value(p, gt, "NumberType", ntype, sizeof ntype) ||
        !attr_value(p, gt, "Precision", prec, sizeof prec) || (size_t)(end - gt - 1) >= sizeof ref) {
      printf("DataItem without Dimensions/NumberType/Precision: %.80s\n", p);
      (*bad)++;
      continue;
    }
    memcpy(ref, gt + 1, (size_t)(end - gt - 1));
    ref[end - gt - 1] = '\0';
    char *colon = strchr(ref, ':');
    if (!colon) {
      (*bad)++;
      continue;
    }
    *colon = '\0';
    const char *file = ref, *dset = colon + 1;
    CHECK(strcmp(file, h5name) == 0);
    hsize_t want[4];
    int wrank = 0;
    for (char *tok = strtok(dims, " "); tok && wrank < 4; tok = strtok(NULL, " "))
      want[wrank++] = (hsize_t)strtoull(tok, NULL, 10);
    char h5path[PATH_MAX * 2];
    snprintf(h5path, sizeof h5path, "%s/%s", dirpart, file);
    hid_t f = H5Fopen(h5path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = f >= 0 ? H5Dopen2(f, dset, H5P_DEFAULT) : -1;
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    hid_t ty = d >= 0 ? H5Dget_type(d) : -1;
    hsize_t have[4] = {0, 0, 0, 0};
    int hrank = sp >= 0 ? H5Sget_simple_extent_dims(sp, have, NULL) : -1;
    int ok = d >= 0 && hrank == wrank;
    for (int i = 0; ok && i < wrank; i++)
      ok = have[i] == want[i];
    H5T_class_t cls = ty >= 0 ? H5Tget_class(ty) : H5T_NO_CLASS;
    size_t size = ty >= 0 ? H5Tget_size(ty) : 0;
    int type_ok = ((!strcmp(ntype, "Float") && cls == H5T_FLOAT) ||
                   (!strcmp(ntype, "Int") && cls == H5T_INTEGER)) &&
                  size == (size_t)atoi(prec);
    if (!ok || !type_ok) {
      printf("XDMF DataItem %s:%s Dimensions \"%.40s\" %s%s does not match the file "
                      "(rank %d, %llu x %llu, class %d size %zu)\n",
              file, dset, dims, ntype, prec, hrank, (unsigned long long)have[0],
              (unsigned long long)have[1], (int)cls, size);
      (*bad)++;
    }
    if (ty >= 0)
      H5Tclose(ty);
    if (sp >= 0)
      H5Sclose(sp);
    if (d >= 0)
      H5Dclose(d);
    if (f >= 0)
      H5Fclose(f);
    items++;
  }
  free(text);
  return items;
}

/* ---- tests --------------------------------------------------------------------------------- */
static void test_round_trip(WearCtx *ctx) {
  char path[PATH_MAX], xdmf[PATH_MAX];
  in_tmp(path, sizeof path, "scene.h5");
  in_tmp(xdmf, sizeof xdmf, "scene.xdmf");
  WearScene *a = build_scene(ctx, 1), *b = NULL;
  if (!a)
    return;
  CHECK_OK(ctx, wear_scene_save(a, path));
  CHECK(wear_ctx_last_status(ctx) == WEAR_OK);
  CHECK(access(xdmf, F_OK) == 0);
  CHECK(count_files(".tmp-") == 0);
  CHECK_OK(ctx, wear_scene_load(ctx, path, &b));
  CHECK(b != NULL);
  if (b) {
    compare_scenes(a, b);
    CHECK(b->npending == 0); /* an output file carries no effect state */
    /* a loaded scene saves to the same content again */
    char again[PATH_MAX];
    in_tmp(again, sizeof again, "again.h5");
    CHECK_OK(ctx, wear_scene_save(b, again));
    WearScene *c = NULL;
    CHECK_OK(ctx, wear_scene_load(ctx, again, &c));
    if (c)
      compare_scenes(a, c);
    wear_scene_destroy(&c);
  }
  CHECK(open_hdf5_objects() == 0);

  /* the XDMF sidecar */
  int bad = 0;
  int items = check_xdmf(xdmf, "scene.h5", &bad);
  /* mesh: tets, nodes, 4 fields; boundary: tris, nodes, regions, flux; tool: 4; bottom: 4;
   * particles: vertices, position, 6 arrays, material, id, 2 fields */
  printf("xdmf: %d DataItems checked, %d mismatches\n", items, bad);
  CHECK(items == 6 + 4 + 4 + 4 + 12);
  CHECK(bad == 0);
  size_t n;
  char *text = (char *)read_all(xdmf, &n);
  if (text) {
    text = realloc(text, n + 1);
    text[n] = '\0';
    CHECK(strstr(text, "TopologyType=\"Tetrahedron\"") != NULL);
    CHECK(strstr(text, "TopologyType=\"Polyvertex\"") != NULL);
    CHECK(strstr(text, "Name=\"stress\" AttributeType=\"Tensor6\" Center=\"Cell\"") != NULL);
    CHECK(strstr(text, "Name=\"grad\" AttributeType=\"Tensor\" Center=\"Cell\"") != NULL);
    CHECK(strstr(text, "Name=\"temperature\" AttributeType=\"Scalar\" Center=\"Node\"") != NULL);
    CHECK(strstr(text, "Name=\"pair\" AttributeType=\"Matrix\" Center=\"Node\"") != NULL);
    CHECK(strstr(text, "Name=\"flux\" AttributeType=\"Vector\" Center=\"Cell\"") != NULL);
    CHECK(strstr(text, "Name=\"wear_depth\" AttributeType=\"Scalar\" Center=\"Cell\"") != NULL);
    CHECK(strstr(text, "Name=\"charge\" AttributeType=\"Scalar\" Center=\"Node\"") != NULL);
    free(text);
  }

  /* checkpoint: kind, plus the states (passed through from pending ones, some empty) */
  char ck[PATH_MAX];
  in_tmp(ck, sizeof ck, "ck.h5");
  const char state[7] = {'a', 'b', 'c', 0, 'd', 'e', (char)0xff};
  CHECK_OK(ctx, wear_scene_add_pending_state(a, "probe.tip", 1.25, 9, state, sizeof state));
  CHECK_OK(ctx, wear_scene_checkpoint(a, ck));
  WearScene *k = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, ck, &k));
  if (k) {
    compare_scenes(a, k);
    CHECK(k->npending == 3);
    for (int i = 0; i < k->npending && i < 3; i++) {
      WearEffect *e = wear_scene_effect_at(a, i);
      CHECK(strcmp(k->pending_names[i], e->instance) == 0);
      CHECK(memcmp(&k->pending_clock[i], &e->clock, sizeof e->clock) == 0);
      CHECK(k->pending_calls[i] == e->calls);
      size_t want = i == 0 ? sizeof state : 0;
      CHECK(k->pending_state[i].n == want);
      if (want)
        SAME_BYTES(k->pending_state[i].data, state, want);
    }
    /* a checkpoint of the loaded scene (not set up) keeps the states it read */
    char ck2[PATH_MAX];
    in_tmp(ck2, sizeof ck2, "ck2.h5");
    CHECK_OK(ctx, wear_scene_checkpoint(k, ck2));
    WearScene *k2 = NULL;
    CHECK_OK(ctx, wear_scene_load(ctx, ck2, &k2));
    CHECK(k2 && k2->npending == 3 && k2->pending_state[0].n == sizeof state);
    wear_scene_destroy(&k2);
  }
  bad = 0;
  in_tmp(xdmf, sizeof xdmf, "ck.xdmf");
  items = check_xdmf(xdmf, "ck.h5", &bad);
  CHECK(items > 0 && bad == 0);

  /* the file itself: layout names as documented */
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(f >= 0);
  if (f >= 0) {
    const char *must[] = {"/mesh/nodes", "/mesh/tets", "/mesh/tris", "/mesh/tri_regions",
                          "/fields/temperature", "/particles/position", "/particles/material",
                          "/particles/id", "/surfaces/tool/nodes", "/series/probe.tip",
                          "/materials/steel-x/density", "/meta/effects/0", "/meta/effects/2"};
    for (size_t i = 0; i < sizeof must / sizeof must[0]; i++) {
      htri_t ok = H5Oexists_by_name(f, must[i], H5P_DEFAULT);
      if (ok <= 0)
        printf("missing %s\n", must[i]);
      CHECK(ok > 0);
    }
    CHECK(H5Aexists_by_name(f, "/meta", "scene_text", H5P_DEFAULT) > 0);
    CHECK(H5Aexists_by_name(f, "/mesh", "generation", H5P_DEFAULT) == 0);
    CHECK(H5Lexists(f, "checkpoint", H5P_DEFAULT) == 0);
    H5Fclose(f);
  }
  wear_scene_destroy(&k);
  wear_scene_destroy(&b);
  wear_scene_destroy(&a);
  CHECK(open_hdf5_objects() == 0);
}

static void test_variants(WearCtx *ctx) {
  /* quadratic mesh, a path without .h5, an empty scene */
  char path[PATH_MAX], xdmf[PATH_MAX];
  WearScene *a = build_scene(ctx, 2), *b = NULL;
  in_tmp(path, sizeof path, "quad.out");
  in_tmp(xdmf, sizeof xdmf, "quad.out.xdmf");
  if (a) {
    CHECK_OK(ctx, wear_scene_save(a, path));
    CHECK_OK(ctx, wear_scene_load(ctx, path, &b));
    if (b)
      compare_scenes(a, b);
    int bad = 0;
    CHECK(check_xdmf(xdmf, "quad.out", &bad) > 0 && bad == 0);
    size_t n;
    char *text = (char *)read_all(xdmf, &n);
    text = text ? realloc(text, n + 1) : NULL;
    if (text)
      text[n] = '\0';
    CHECK(text && strstr(text, "Tetrahedron_10") != NULL);
    free(text);
  }
  wear_scene_destroy(&a);
  wear_scene_destroy(&b);

  /* texts longer than an HDF5 attribute may be (64 kB): scene text and a parameter */
  a = build_scene(ctx, 1);
  size_t big = 200000;
  char *text = malloc(big + 1);
  if (a && text) {
    for (size_t i = 0; i < big; i++)
      text[i] = (char)('a' + i % 26);
    text[big] = '\0';
    CHECK_OK(ctx, wear_scene_set_text(a, text));
    text[70000] = '\0';
    CHECK_OK(ctx, wear_effect_set_string(wear_scene_effect_at(a, 2), "fields", text));
    in_tmp(path, sizeof path, "long.h5");
    CHECK_OK(ctx, wear_scene_save(a, path));
    CHECK_OK(ctx, wear_scene_load(ctx, path, &b));
    if (b) {
      compare_scenes(a, b);
      CHECK(strlen(wear_scene_text(b)) == big);
    }
  }
  free(text);
  wear_scene_destroy(&a);
  wear_scene_destroy(&b);

  WearScene *e = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &e));
  in_tmp(path, sizeof path, "empty.h5");
  in_tmp(xdmf, sizeof xdmf, "empty.xdmf");
  if (e) {
    CHECK_OK(ctx, wear_scene_checkpoint(e, path));
    CHECK_OK(ctx, wear_scene_load(ctx, path, &b));
    if (b) {
      compare_scenes(e, b);
      CHECK(wear_scene_mesh(b) == NULL);
    }
    int bad = 0;
    CHECK(check_xdmf(xdmf, "empty.h5", &bad) == 0 && bad == 0);
  }
  wear_scene_destroy(&e);
  wear_scene_destroy(&b);
  CHECK(open_hdf5_objects() == 0);
}

static void test_bad_files(WearCtx *ctx) {
  char path[PATH_MAX], good[PATH_MAX];
  WearScene *s = (WearScene *)&s; /* must come back NULL */

  CHECK_FAILS(ctx, wear_scene_load(ctx, "/nonexistent/dir/x.h5", &s), WEAR_ERR_IO,
              "/nonexistent/dir/x.h5");
  CHECK(s == NULL);

  in_tmp(path, sizeof path, "text.h5");
  const char *txt = "this is not HDF5\n";
  CHECK(write_all(path, txt, strlen(txt)) == 0);
  s = (WearScene *)&s;
  CHECK_FAILS(ctx, wear_scene_load(ctx, path, &s), WEAR_ERR_FORMAT, "not an HDF5 file");
  CHECK(s == NULL);
  CHECK(strstr(wear_ctx_last_error(ctx), path) != NULL);

  in_tmp(path, sizeof path, "empty-file.h5");
  CHECK(write_all(path, "", 0) == 0);
  CHECK_FAILS(ctx, wear_scene_load(ctx, path, &s), WEAR_ERR_FORMAT, path);

  /* HDF5, but not ours */
  in_tmp(path, sizeof path, "raw.h5");
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(f, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  H5Fclose(f);
  CHECK_FAILS(ctx, wear_scene_load(ctx, path, &s), WEAR_ERR_FORMAT, "not a libwear file");
  CHECK(s == NULL);
  f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  g = H5Gcreate2(f, "meta", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  H5Fclose(f);
  CHECK_FAILS(ctx, wear_scene_load(ctx, path, &s), WEAR_ERR_FORMAT, "not a libwear file");

  /* a directory */
  CHECK_FAILS(ctx, wear_scene_load(ctx, tmpdir, &s), WEAR_ERR_IO, "directory");

  /* truncated copies of a valid file: clean errors, never a crash */
  WearScene *a = build_scene(ctx, 1);
  in_tmp(good, sizeof good, "good.h5");
  if (a)
    CHECK_OK(ctx, wear_scene_checkpoint(a, good));
  wear_scene_destroy(&a);
  size_t n = 0;
  unsigned char *bytes = read_all(good, &n);
  CHECK(bytes && n > 1000);
  in_tmp(path, sizeof path, "cut.h5");
  int clean = 0, tries = 0;
  const double fractions[] = {0.5, 0.01, 0.1, 0.25, 0.75, 0.9, 0.99, 0.999};
  for (size_t i = 0; bytes && i < sizeof fractions / sizeof fractions[0]; i++) {
    size_t cut = (size_t)(fractions[i] * (double)n);
    CHECK(write_all(path, bytes, cut) == 0);
    s = (WearScene *)&s;
    int rc = wear_scene_load(ctx, path, &s);
    tries++;
    if ((rc == WEAR_ERR_FORMAT || rc == WEAR_ERR_IO) && s == NULL &&
        strstr(wear_ctx_last_error(ctx), path))
      clean++;
    else
      printf("truncated at %zu of %zu bytes: rc %d, %s\n", cut, n, rc,
              wear_ctx_last_error(ctx));
    if (i == 0)
      printf("first half: %s\n", wear_ctx_last_error(ctx));
    if (rc == WEAR_OK)
      wear_scene_destroy(&s);
  }
  printf("truncated copies: %d of %d refused cleanly\n", clean, tries);
  CHECK(clean == tries);

  /* a file whose dataset claims more data than it stores: /fields/temperature recreated
   * without its data */
  in_tmp(path, sizeof path, "liar.h5");
  CHECK(write_all(path, bytes, n) == 0);
  f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  if (f >= 0) {
    /* same shape as before, but the data was never written */
    hsize_t dims[2] = {0, 0};
    hid_t old = H5Dopen2(f, "/fields/temperature", H5P_DEFAULT);
    hid_t osp = H5Dget_space(old);
    H5Sget_simple_extent_dims(osp, dims, NULL);
    H5Sclose(osp);
    H5Dclose(old);
    H5Ldelete(f, "/fields/temperature", H5P_DEFAULT);
    hid_t sp = H5Screate_simple(2, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE);
    hid_t d = H5Dcreate2(f, "/fields/temperature", H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl,
                         H5P_DEFAULT);
    hid_t as = H5Screate(H5S_SCALAR), st = H5Tcopy(H5T_C_S1);
    H5Tset_size(st, 5);
    hid_t at = H5Acreate2(d, "location", st, as, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(at, st, "node");
    H5Aclose(at);
    H5Tclose(st);
    H5Sclose(as);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(sp);
    H5Fclose(f);
    CHECK_FAILS(ctx, wear_scene_load(ctx, path, &s), WEAR_ERR_FORMAT, "truncated or corrupt");
    CHECK(strstr(wear_ctx_last_error(ctx), "/fields/temperature") != NULL);
  }
  /* a variable-length string where libwear writes fixed-length ones: refused, not followed
   * into the global heap */
  in_tmp(path, sizeof path, "vlen.h5");
  CHECK(write_all(path, bytes, n) == 0);
  f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  if (f >= 0) {
    hid_t m = H5Gopen2(f, "/meta", H5P_DEFAULT);
    H5Adelete(m, "kind");
    hid_t as = H5Screate(H5S_SCALAR), st = H5Tcopy(H5T_C_S1);
    H5Tset_size(st, H5T_VARIABLE);
    const char *kind = "output";
    hid_t at = H5Acreate2(m, "kind", st, as, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(at, st, &kind);
    H5Aclose(at);
    H5Tclose(st);
    H5Sclose(as);
    H5Gclose(m);
    H5Fclose(f);
    CHECK_FAILS(ctx, wear_scene_load(ctx, path, &s), WEAR_ERR_FORMAT, "variable-length");
  }
  free(bytes);
  CHECK(open_hdf5_objects() == 0);
}

static void test_failed_writes(WearCtx *ctx) {
  char path[PATH_MAX], missing_dir[1100];
  WearScene *a = build_scene(ctx, 1);
  if (!a)
    return;

  /* into a directory that does not exist: an I/O error and nothing created */
  in_tmp(missing_dir, sizeof missing_dir, "no-such-dir");
  snprintf(path, sizeof path, "%s/out.h5", missing_dir);
  int before = count_files("");
  CHECK_FAILS(ctx, wear_scene_save(a, path), WEAR_ERR_IO, path);
  CHECK(access(missing_dir, F_OK) != 0);
  CHECK(count_files("") == before);

  /* over an existing file: first write it, then make writes fail in three ways */
  in_tmp(path, sizeof path, "keep.h5");
  CHECK_OK(ctx, wear_scene_save(a, path));
  size_t n0 = 0, n1 = 0;
  unsigned char *old = read_all(path, &n0);
  CHECK(old && n0 > 0);
  char xdmf[PATH_MAX];
  in_tmp(xdmf, sizeof xdmf, "keep.xdmf");
  size_t nx0 = 0, nx1 = 0;
  unsigned char *oldx = read_all(xdmf, &nx0);
  WearField *t = NULL;
  CHECK_OK(ctx, wear_scene_field(a, "temperature", &t));
  if (t)
    wear_field_data(t)[0] = -1.0; /* so a partial overwrite would show */

  /* (1) the temporary cannot be created: a directory is in its place */
  char tmp[PATH_MAX + 64];
  snprintf(tmp, sizeof tmp, "%s.tmp-%ld", path, (long)getpid());
  CHECK(mkdir(tmp, 0700) == 0);
  CHECK_FAILS(ctx, wear_scene_save(a, path), WEAR_ERR_IO, path);
  rmdir(tmp);

  /* (2) the disk fills up mid-write (file size limit well below the file's size) */
  struct rlimit lim, small;
  getrlimit(RLIMIT_FSIZE, &lim);
  small = lim;
  small.rlim_cur = 8192;
  void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
  CHECK(setrlimit(RLIMIT_FSIZE, &small) == 0);
  int rc = wear_scene_save(a, path);
  setrlimit(RLIMIT_FSIZE, &lim);
  signal(SIGXFSZ, prev);
  CHECK(rc == WEAR_ERR_IO);
  printf("disk full: %s\n", wear_ctx_last_error(ctx));
  CHECK(strstr(wear_ctx_last_error(ctx), path) != NULL);
  CHECK(count_files(".tmp-") == 0);

  /* (3) a name HDF5 cannot store: refused before anything is written */
  WearMaterial *m = NULL;
  CHECK_OK(ctx, wear_material_create(ctx, "bad", "steel", &m));
  const double one = 1.0;
  if (m && wear_material_set(m, "a/b", "1", 1, &one) == WEAR_OK) {
    CHECK_OK(ctx, wear_scene_add_material(a, m));
    CHECK_FAILS(ctx, wear_scene_save(a, path), WEAR_ERR_ARGUMENT, "a/b");
  }
  wear_material_destroy(&m);

  unsigned char *now = read_all(path, &n1);
  CHECK(now && n1 == n0 && memcmp(old, now, n0) == 0);
  unsigned char *nowx = read_all(xdmf, &nx1);
  CHECK(nowx && oldx && nx1 == nx0 && memcmp(oldx, nowx, nx0) == 0);
  CHECK(count_files(".tmp-") == 0);
  WearScene *b = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, path, &b));
  WearField *tb = NULL;
  if (b)
    CHECK_OK(ctx, wear_scene_field(b, "temperature", &tb));
  CHECK(tb && wear_field_data(tb)[0] != -1.0);
  wear_scene_destroy(&b);
  free(old);
  free(now);
  free(oldx);
  free(nowx);
  wear_scene_destroy(&a);
  CHECK(open_hdf5_objects() == 0);
}

int main(void) {
  const char *base = getenv("TMPDIR");
  snprintf(tmpdir, sizeof tmpdir, "%s/wear-hdf5-XXXXXX", base && *base ? base : "/tmp");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 1;
  }
  WearCtx *ctx = NULL;
  CHECK(wear_ctx_create(&ctx) == WEAR_OK);
  if (!ctx)
    CHECK_DONE();

  /* the library must print nothing (HDF5's own error stack included): run with stderr in a
   * file, and keep the test's own reports on stdout */
  H5E_auto2_t fn0 = NULL, fn1 = NULL;
  void *d0 = NULL, *d1 = NULL;
  H5Eget_auto2(H5E_DEFAULT, &fn0, &d0);
  char errpath[1100];
  snprintf(errpath, sizeof errpath, "%s.stderr", tmpdir);
  fflush(stderr);
  int saved = dup(2);
  int errfd = open(errpath, O_CREAT | O_TRUNC | O_WRONLY, 0600);
  if (saved >= 0 && errfd >= 0)
    dup2(errfd, 2);

  test_round_trip(ctx);
  test_variants(ctx);
  test_bad_files(ctx);
  test_failed_writes(ctx);

  fflush(stderr);
  if (saved >= 0) {
    dup2(saved, 2);
    close(saved);
  }
  if (errfd >= 0)
    close(errfd);
  /* CHECK failures also went to the file: show them; any other line came from the library */
  size_t n = 0;
  char *err = (char *)read_all(errpath, &n);
  if (err && n) {
    fwrite(err, 1, n, stderr);
    err = realloc(err, n + 1);
    err[n] = '\0';
    int foreign = 0;
    for (char *save = NULL, *line = strtok_r(err, "\n", &save); line;
         line = strtok_r(NULL, "\n", &save))
      if (!strstr(line, "test_hdf5.c:"))
        foreign++;
    if (foreign)
      fprintf(stderr, "%d line(s) on stderr did not come from the test's checks\n", foreign);
    CHECK(foreign == 0);
  }
  free(err);
  unlink(errpath);
  H5Eget_auto2(H5E_DEFAULT, &fn1, &d1);
  CHECK(fn0 == fn1 && d0 == d1); /* HDF5's error printing restored */

  wear_ctx_destroy(&ctx);
  remove_tree(tmpdir);
  CHECK_DONE();
}
