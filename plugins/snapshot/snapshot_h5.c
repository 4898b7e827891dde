/* One snapshot file: the particles and the surfaces' current (moved) positions with their
 * fields, at one time.  Layout (HDF5 1.8 object formats as the core's files; numbers
 * little-endian f64 / i64 / i32; strings fixed-length UTF-8, NUL-terminated):
 *   / attrs format ("libwear-snapshot-1"), wear_version, time [s], step, index
 *   /particles/<array> (n, ncomp) f64 for every particle array of wear.h (position, velocity,
 *     omega, force, torque, radius, mass), material (n) i32, id (n) i64,
 *     vertices (n) i64 = 0..n-1 (XDMF Polyvertex connectivity), fields/<name> (n, ncomp)
 *   /surfaces/<name>/nodes (nnodes, 3) positions at time, tris (ntris, 3) i64,
 *     tri_regions (ntris) i32, fields/<name> (ntris, ncomp)
 * Every snapshot is its own file, written to a temporary and renamed into place: a crash at
 * any moment leaves every earlier snapshot whole (docs/snapshot.md argues the choice). */
#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "snapshot.h"

typedef struct Writer {
  WearEffect *e;
  const char *path; /* the final path, for messages */
  int rc;           /* first failure; every later call is skipped */
} Writer;

static herr_t innermost(unsigned n, const H5E_error2_t *err, void *data) {
  if (n == 0 && err && err->desc)
    snprintf(data, 256, "%s", err->desc);
  return 0;
}

/* Record the first HDF5 failure with the object and HDF5's innermost reason. */
static void fail(Writer *w, const char *what, const char *obj) {
  char detail[256] = "";
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, detail);
  H5Eclear2(H5E_DEFAULT);
  if (w->rc == WEAR_OK)
    w->rc = wear_effect_error(w->e, WEAR_ERR_IO, "'%s': %s %s%s%s%s", w->path, what, obj,
                              detail[0] ? " (HDF5: " : "", detail, detail[0] ? ")" : "");
}

static int name_ok(const char *name) {
  return name && name[0] && !strchr(name, '/') && strcmp(name, ".") != 0;
}

static hid_t group(Writer *w, hid_t loc, const char *name, const char *obj) {
  if (w->rc)
    return -1;
  hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0)
    fail(w, "cannot create group", obj);
  return g;
}

/* A dataset of rank 1 (d1 == 0) or 2; data may be NULL when it has no elements. */
static void dataset(Writer *w, hid_t loc, const char *name, const char *obj, hid_t ftype,
                    hid_t mtype, int64_t d0, int64_t d1, const void *data) {
  if (w->rc)
    return;
  hsize_t dims[2] = {(hsize_t)d0, (hsize_t)d1};
  hid_t space = H5Screate_simple(d1 > 0 ? 2 : 1, dims, NULL), d = -1;
  if (space >= 0)
    d = H5Dcreate2(loc, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  /* HDF5 refuses a NULL buffer even for an empty selection: nothing to write then */
  if (space < 0 || d < 0 ||
      (d0 * (d1 > 0 ? d1 : 1) > 0 && H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
    fail(w, "cannot write", obj);
  if (d >= 0 && H5Dclose(d) < 0)
    fail(w, "cannot close", obj);
  if (space >= 0)
    H5Sclose(space);
}

static void attr_scalar(Writer *w, hid_t loc, const char *name, hid_t ftype, hid_t mtype,
                        const void *value) {
  if (w->rc)
    return;
  hid_t space = H5Screate(H5S_SCALAR), a = -1;
  if (space >= 0)
    a = H5Acreate2(loc, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT);
  if (space < 0 || a < 0 || H5Awrite(a, mtype, value) < 0)
    fail(w, "cannot write the attribute", name);
  if (a >= 0)
    H5Aclose(a);
  if (space >= 0)
    H5Sclose(space);
}

/* Fixed-length strings like the core's files: variable-length ones live in HDF5's global
 * heap, which old readers can loop on when a file is damaged. */
static void attr_string(Writer *w, hid_t loc, const char *name, const char *value) {
  if (w->rc)
    return;
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0 || H5Tset_size(t, strlen(value) + 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
      H5Tset_cset(t, H5T_CSET_UTF8) < 0)
    fail(w, "cannot make a string type for", name);
  attr_scalar(w, loc, name, t, t, value);
  if (t >= 0)
    H5Tclose(t);
}

/* fields/<name> of the fields at one location (and surface) into group loc. */
static void fields_at(Writer *w, WearScene *scene, hid_t loc, const char *objbase, int location,
                      const char *surface) {
  char obj[4 * WEAR_NAME_MAX];
  snprintf(obj, sizeof obj, "%s/fields", objbase);
  hid_t g = group(w, loc, "fields", obj);
  for (int i = 0; !w->rc && i < wear_scene_field_count(scene); i++) {
    WearField *f = wear_scene_field_at(scene, i);
    if (wear_field_location(f) != location ||
        (surface && strcmp(wear_field_surface(f), surface) != 0))
      continue;
    snprintf(obj, sizeof obj, "%s/fields/%s", objbase, wear_field_name(f));
    if (!name_ok(wear_field_name(f))) {
      w->rc = wear_effect_error(w->e, WEAR_ERR_ARGUMENT,
                                "'%s': field name '%s' is not usable in HDF5 (empty, '.' or "
                                "containing '/')", w->path, wear_field_name(f));
      break;
    }
    dataset(w, g, wear_field_name(f), obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
            wear_field_count(f), wear_field_ncomp(f), wear_field_data(f));
  }
  if (g >= 0)
    H5Gclose(g);
}

static void write_particles(Writer *w, WearScene *scene, hid_t file) {
  WearParticles *p = wear_scene_particles(scene);
  int64_t n = wear_particles_count(p);
  /* the names and shapes of the core's own files (/particles in io_hdf5.c) */
  static const char *const names[WEAR_P_ARRAY_COUNT] = {
      [WEAR_P_POSITION] = "position", [WEAR_P_VELOCITY] = "velocity",
      [WEAR_P_OMEGA] = "omega",       [WEAR_P_FORCE] = "force",
      [WEAR_P_TORQUE] = "torque",     [WEAR_P_RADIUS] = "radius",
      [WEAR_P_MASS] = "mass"};
  static const int ncomp[WEAR_P_ARRAY_COUNT] = {
      [WEAR_P_POSITION] = 3, [WEAR_P_VELOCITY] = 3, [WEAR_P_OMEGA] = 3, [WEAR_P_FORCE] = 3,
      [WEAR_P_TORQUE] = 3,   [WEAR_P_RADIUS] = 1,   [WEAR_P_MASS] = 1};
  char obj[64];
  hid_t g = group(w, file, "particles", "/particles");
  for (int i = 0; i < WEAR_P_ARRAY_COUNT; i++) {
    snprintf(obj, sizeof obj, "/particles/%s", names[i]);
    dataset(w, g, names[i], obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, ncomp[i],
            wear_particles_array(p, i));
  }
  dataset(w, g, "material", "/particles/material", H5T_STD_I32LE, H5T_NATIVE_INT32, n, 0,
          wear_particles_material(p));
  dataset(w, g, "id", "/particles/id", H5T_STD_I64LE, H5T_NATIVE_INT64, n, 0,
          wear_particles_ids(p));
  /* ParaView's Xdmf3 reader makes no cells for a Polyvertex grid without connectivity */
  int64_t *vert = n > 0 ? malloc((size_t)n * sizeof *vert) : NULL;
  if (!w->rc && n > 0 && !vert)
    w->rc = wear_effect_error(w->e, WEAR_ERR_MEMORY, "'%s': no memory for %" PRId64
                              " particle indices", w->path, n);
  for (int64_t i = 0; !w->rc && i < n; i++)
    vert[i] = i;
  dataset(w, g, "vertices", "/particles/vertices", H5T_STD_I64LE, H5T_NATIVE_INT64, n, 0, vert);
  free(vert);
  fields_at(w, scene, g, "/particles", WEAR_LOC_PARTICLE, NULL);
  if (g >= 0)
    H5Gclose(g);
}

static void write_surfaces(Writer *w, WearScene *scene, hid_t file, double t) {
  hid_t g = group(w, file, "surfaces", "/surfaces");
  char obj[4 * WEAR_NAME_MAX];
  for (int i = 0; !w->rc && i < wear_scene_surface_count(scene); i++) {
    WearSurface *s = wear_scene_surface_at(scene, i);
    const char *name = wear_surface_name(s);
    int64_t nn = wear_surface_node_count(s), nt = wear_surface_tri_count(s);
    if (!name_ok(name)) {
      w->rc = wear_effect_error(w->e, WEAR_ERR_ARGUMENT,
                                "'%s': surface name '%s' is not usable in HDF5 (empty, '.' or "
                                "containing '/')", w->path, name);
      break;
    }
    double *xyz = nn > 0 ? malloc((size_t)nn * 3 * sizeof *xyz) : NULL;
    if (nn > 0 && !xyz) {
      w->rc = wear_effect_error(w->e, WEAR_ERR_MEMORY, "'%s': no memory for %" PRId64
                                " surface nodes", w->path, nn);
      break;
    }
    /* where the surface is now: its rigid motion evaluated at the snapshot's time */
    int rc = wear_surface_positions(s, t, xyz);
    if (rc) {
      free(xyz);
      w->rc = rc;
      break;
    }
    snprintf(obj, sizeof obj, "/surfaces/%s", name);
    hid_t sg = group(w, g, name, obj);
    snprintf(obj, sizeof obj, "/surfaces/%s/nodes", name);
    dataset(w, sg, "nodes", obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, nn, 3, xyz);
    snprintf(obj, sizeof obj, "/surfaces/%s/tris", name);
    dataset(w, sg, "tris", obj, H5T_STD_I64LE, H5T_NATIVE_INT64, nt, 3, wear_surface_tris(s));
    snprintf(obj, sizeof obj, "/surfaces/%s/tri_regions", name);
    dataset(w, sg, "tri_regions", obj, H5T_STD_I32LE, H5T_NATIVE_INT32, nt, 0,
            wear_surface_tri_regions(s));
    snprintf(obj, sizeof obj, "/surfaces/%s", name);
    fields_at(w, scene, sg, obj, WEAR_LOC_SURFACE, name);
    free(xyz);
    if (sg >= 0)
      H5Gclose(sg);
  }
  if (g >= 0)
    H5Gclose(g);
}

int snapshot_write_h5(WearEffect *e, WearScene *scene, const char *h5path, int64_t index,
                      double t, int64_t step) {
  Writer w = {e, h5path, WEAR_OK};
  /* temporaries of this file that a killed run left (a restart writes the same names again) */
  int rc = wear_file_remove_stale_temporaries(wear_effect_ctx(e), h5path, NULL);
  if (rc)
    return rc;
  size_t len = strlen(h5path) + 32;
  char *tmp = malloc(len);
  if (!tmp)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "no memory for a path");
  snprintf(tmp, len, "%s.tmp-%ld", h5path, (long)getpid());

  H5E_auto2_t old_fn = NULL;
  void *old_data = NULL;
  H5Eget_auto2(H5E_DEFAULT, &old_fn, &old_data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* the library never prints */
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS), file = -1;
  /* HDF5 1.8 object formats: checksummed metadata, like the core's files */
  if (fapl < 0 || H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18) < 0 ||
      H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0)
    fail(&w, "cannot prepare to write", "the file");
  if (!w.rc && (file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl)) < 0)
    fail(&w, "cannot create", tmp);
  if (fapl >= 0)
    H5Pclose(fapl);
  hid_t root = w.rc ? -1 : H5Gopen2(file, "/", H5P_DEFAULT);
  if (!w.rc && root < 0)
    fail(&w, "cannot open", "/");
  attr_string(&w, root, "format", SNAPSHOT_FORMAT);
  attr_string(&w, root, "wear_version", wear_version_string());
  attr_scalar(&w, root, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &t);
  attr_scalar(&w, root, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step);
  attr_scalar(&w, root, "index", H5T_STD_I64LE, H5T_NATIVE_INT64, &index);
  if (root >= 0)
    H5Gclose(root);
  if (!w.rc)
    write_particles(&w, scene, file);
  if (!w.rc)
    write_surfaces(&w, scene, file, t);
  if (file >= 0 && H5Fclose(file) < 0)
    fail(&w, "cannot close", tmp);
  H5Eclear2(H5E_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, old_fn, old_data);
  rc = w.rc;
  if (rc)
    unlink(tmp);
  else
    rc = snapshot_commit(e, tmp, h5path);
  free(tmp);
  return rc;
}
