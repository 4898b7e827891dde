/* HDF5 files: wear_scene_save, wear_scene_checkpoint, wear_scene_load.
 *
 * Layout ("libwear-1", HDF5 1.8 object formats, so metadata is checksummed and attributes may
 * exceed 64 kB; numbers little-endian f64 / i64 / i32 / u8; strings fixed-length UTF-8,
 * NUL-terminated):
 *   /mesh/nodes (n,3) tets (ntets,4|10) tris (ntris,3) tri_regions (ntris); attr region_names
 *   /fields/<name> (count,ncomp); attrs unit, location, surface
 *   /particles/<array> (n,ncomp), material (n), id (n), vertices (n) = 0..n-1 for XDMF;
 *     attr next_id
 *   /surfaces/<name>/nodes, tris, tri_regions; attrs velocity, omega, origin
 *   /series/<name> (nrows,ncols); attr columns
 *   /materials/<name>/<key> (n) f64 with attr unit, or a scalar string dataset; attrs kind,
 *     source
 *   /meta attrs scene_text wear_version hdf5_version format steps kind;
 *     /meta/effects/<i> attrs instance plugin params clock calls (execution order)
 *   /checkpoint/<instance> (nbytes) u8        (checkpoints only)
 * Groups track link creation order so a loaded scene lists things in the order they were saved.
 *
 * HDF5 builds the file in memory (core driver); it is written to "<path>.tmp-<pid>", fsynced,
 * closed and renamed onto path, and the directory is fsynced after.  A failed write removes the
 * temporary and leaves path untouched.  The XDMF sidecar follows the same way (xdmf.c).
 * HDF5's automatic error printing is switched off around every call here (and restored), and
 * its failures become WEAR_ERR_IO (writing) or WEAR_ERR_FORMAT (reading) naming the file, the
 * object and HDF5's innermost reason. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <inttypes.h>
#include <limits.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>

#include "internal.h"
#include "io_private.h"

#define WEAR_FILE_FORMAT "libwear-1"
/* Sanity caps for counts read from a file (a corrupt count must not drive allocation). */
#define MAX_CHILDREN 1000000
#define MAX_STRING (16u << 20)
/* deflate, the strongest filter HDF5 ships, cannot compress better than about 1032:1. */
#define MAX_FILTER_RATIO 1100u

typedef struct Io {
  WearCtx *ctx;
  const char *path; /* the user's path, for messages */
  hid_t file;
} Io;

/* ---- small shared helpers ------------------------------------------------------------------ */

int wear_io_name_ok(const char *name) {
  return name && name[0] && !strchr(name, '/') && strcmp(name, ".") != 0;
}

/* The directory part of path ("." when there is none); 0 or an errno value. */
static int dir_of(const char *path, char *dir, size_t size) {
  const char *slash = strrchr(path, '/');
  if (!slash) {
    wear_strlcpy(dir, ".", size);
  } else if (slash == path) {
    wear_strlcpy(dir, "/", size);
  } else {
    size_t n = (size_t)(slash - path);
    if (n >= size)
      return ENAMETOOLONG;
    memcpy(dir, path, n);
    dir[n] = '\0';
  }
  return 0;
}

int wear_io_fsync_dir(const char *path) {
  char dir[4096];
  int err = dir_of(path, dir, sizeof dir);
  if (err)
    return err;
  int fd = open(dir, O_RDONLY | O_DIRECTORY);
  if (fd < 0)
    return errno;
  if (fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP && errno != EROFS)
    err = errno;
  close(fd);
  return err;
}

/* A writer killed between creating "<file>.tmp-<pid>" and renaming it leaves the temporary
 * behind.  Remove those whose pid is not a live process: a live one may be another process
 * writing the same file right now (kill(pid, 0) answers EPERM for another user's, which is
 * alive too).  Our own pid counts as stale: a save in this process removes its temporary before
 * returning, so one with our pid was left by a dead process whose pid we were given since.
 * Files written on another host through a shared filesystem cannot be told apart: their pids
 * mean nothing here, so only use this where one machine writes. */
int wear_file_remove_stale_temporaries(WearCtx *ctx, const char *path, int *removed) {
  if (removed)
    *removed = 0;
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, path && path[0], WEAR_ERR_ARGUMENT, "file path is NULL or empty");
  char dir[4096];
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  size_t nbase = strlen(base);
  int n = 0;
  DIR *d = dir_of(path, dir, sizeof dir) == 0 ? opendir(dir) : NULL;
  if (!d) /* nothing to clean where nothing can be listed; the save itself reports the dir */
    return WEAR_OK;
  for (struct dirent *ent; (ent = readdir(d)) != NULL;) {
    const char *name = ent->d_name;
    if (strncmp(name, base, nbase) != 0 || strncmp(name + nbase, ".tmp-", 5) != 0)
      continue;
    const char *digits = name + nbase + 5;
    char *end = NULL;
    errno = 0;
    long pid = strtol(digits, &end, 10);
    if (digits[0] < '1' || digits[0] > '9' || *end != '\0' || errno || pid <= 0 ||
        pid > (long)INT_MAX)
      continue; /* not a temporary of ours */
    if (pid != (long)getpid() && (kill((pid_t)pid, 0) == 0 || errno != ESRCH))
      continue; /* alive (or not ours to judge): may be writing now */
    char full[8192];
    struct stat st;
    snprintf(full, sizeof full, "%s/%s", dir, name);
    if (lstat(full, &st) != 0 || !S_ISREG(st.st_mode))
      continue;
    if (unlink(full) == 0) {
      n++;
      wear_log(ctx, WEAR_LOG_INFO, "removed '%s', left by process %ld that no longer runs",
               full, pid);
    } else {
      wear_log(ctx, WEAR_LOG_WARNING, "cannot remove the stale temporary '%s': %s", full,
               strerror(errno));
    }
  }
  closedir(d);
  if (removed)
    *removed = n;
  wear_ctx_ok(ctx);
  return WEAR_OK;
}

/* Close any HDF5 id by its kind; leaves -1 behind so cleanup code may call it twice. */
static void h5close(hid_t *id) {
  if (*id < 0)
    return;
  switch (H5Iget_type(*id)) {
  case H5I_FILE: H5Fclose(*id); break;
  case H5I_GROUP: H5Gclose(*id); break;
  case H5I_DATASET: H5Dclose(*id); break;
  case H5I_ATTR: H5Aclose(*id); break;
  case H5I_DATASPACE: H5Sclose(*id); break;
  case H5I_DATATYPE: H5Tclose(*id); break;
  case H5I_GENPROP_LST: H5Pclose(*id); break;
  default: break;
  }
  *id = -1;
}

static herr_t innermost_error(unsigned n, const H5E_error2_t *err, void *data) {
  char *buf = data;
  if (n == 0 && err && err->desc)
    snprintf(buf, 256, "%s", err->desc);
  return 0;
}

/* Record an HDF5 failure with the file, the object and HDF5's own innermost reason. */
#define H5_ERR(io, status, what, obj) h5_error((io), (status), __LINE__, __func__, (what), (obj))
static int h5_error(Io *io, int status, int line, const char *func, const char *what,
                    const char *obj) {
  char detail[256] = "";
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, detail);
  H5Eclear2(H5E_DEFAULT);
  const char *sep = obj && obj[0] ? " " : "";
  if (!obj)
    obj = "";
  if (detail[0])
    return wear_error_set(io->ctx, status, __FILE__, line, func, "'%s': %s%s%s (HDF5: %s)",
                          io->path, what, sep, obj, detail);
  return wear_error_set(io->ctx, status, __FILE__, line, func, "'%s': %s%s%s", io->path, what,
                        sep, obj);
}

/* A library call refused what a file holds: keep its reason, name the file and the object. */
static int refused(Io *io, int rc, const char *obj) {
  if (rc == WEAR_OK || rc == WEAR_ERR_MEMORY)
    return rc;
  char msg[1536];
  wear_strlcpy(msg, wear_ctx_last_error(io->ctx), sizeof msg);
  return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s: %s", io->path, obj, msg);
}

/* HDF5 prints its error stack to stderr by default; the library never prints. */
typedef struct Quiet {
  H5E_auto2_t fn;
  void *data;
} Quiet;

static void quiet_begin(Quiet *q) {
  q->fn = NULL;
  q->data = NULL;
  H5Eget_auto2(H5E_DEFAULT, &q->fn, &q->data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static void quiet_end(const Quiet *q) {
  H5Eclear2(H5E_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, q->fn, q->data);
}

/* File access: closing the file closes every object still open in it (no leak on error
 * paths even if a cleanup was missed). */
static hid_t strong_fapl(void) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl >= 0 && H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0)
    h5close(&fapl);
  return fapl;
}

/* ---- writing ------------------------------------------------------------------------------- */

static int make_group(Io *io, hid_t loc, const char *name, const char *obj, hid_t *out) {
  *out = -1;
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  if (gcpl < 0 || H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED |
                                                       H5P_CRT_ORDER_INDEXED) < 0) {
    int rc = H5_ERR(io, WEAR_ERR_IO, "cannot prepare group", obj);
    h5close(&gcpl);
    return rc;
  }
  *out = H5Gcreate2(loc, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
  h5close(&gcpl);
  if (*out < 0)
    return H5_ERR(io, WEAR_ERR_IO, "cannot create group", obj);
  return WEAR_OK;
}

/* Create a dataset of the given shape and write data (may be NULL when it has no elements).
 * out: keep it open for attributes (NULL: close it). */
static int write_dataset(Io *io, hid_t loc, const char *name, const char *obj, hid_t ftype,
                         hid_t mtype, int rank, const hsize_t *dims, const void *data,
                         hid_t *out) {
  int rc = WEAR_OK;
  hsize_t n = 1;
  for (int i = 0; i < rank; i++)
    n *= dims[i];
  hid_t space = H5Screate_simple(rank, dims, NULL);
  hid_t d = -1;
  if (space < 0) {
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot describe the shape of", obj);
    goto done;
  }
  d = H5Dcreate2(loc, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (d < 0) {
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot create dataset", obj);
    goto done;
  }
  /* an empty dataset has nothing to write (and HDF5 refuses a NULL buffer) */
  if (n > 0 && H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot write", obj);
    goto done;
  }
  if (out) {
    *out = d;
    d = -1;
  }
done:
  h5close(&space);
  if (d >= 0 && H5Dclose(d) < 0 && rc == WEAR_OK)
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot close", obj);
  return rc;
}

/* Strings are fixed-length (size = longest + 1, NUL-terminated, UTF-8): variable-length ones
 * live in HDF5's global heap, whose 1.10 reader can loop forever on a corrupt file. */
static hid_t string_type(size_t size) {
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t >= 0 && (H5Tset_size(t, size) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
                 H5Tset_cset(t, H5T_CSET_UTF8) < 0))
    h5close(&t);
  return t;
}

/* Attribute of n values of one type: n == 1 scalar, else one dimension (0 allowed). */
static int write_attr(Io *io, hid_t obj, const char *name, const char *objpath, hid_t ftype,
                      hid_t mtype, hsize_t n, int scalar, const void *data) {
  int rc = WEAR_OK;
  char what[160];
  snprintf(what, sizeof what, "cannot write attribute '%s' of", name);
  hid_t space = scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, NULL);
  hid_t a = -1;
  if (space < 0) {
    rc = H5_ERR(io, WEAR_ERR_IO, what, objpath);
    goto done;
  }
  a = H5Acreate2(obj, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0 || ((scalar || n > 0) && H5Awrite(a, mtype, data) < 0))
    rc = H5_ERR(io, WEAR_ERR_IO, what, objpath);
done:
  h5close(&a);
  h5close(&space);
  return rc;
}

static int write_attr_string(Io *io, hid_t obj, const char *name, const char *value,
                             const char *objpath) {
  const char *v = value ? value : "";
  hid_t t = string_type(strlen(v) + 1);
  if (t < 0)
    return H5_ERR(io, WEAR_ERR_IO, "cannot make a string type for", objpath);
  int rc = write_attr(io, obj, name, objpath, t, t, 1, 1, v);
  h5close(&t);
  return rc;
}

static int write_attr_strings(Io *io, hid_t obj, const char *name, int n,
                              const char *const *values, const char *objpath) {
  size_t size = 1;
  for (int i = 0; i < n; i++)
    if (strlen(values[i]) + 1 > size)
      size = strlen(values[i]) + 1;
  char *buf = wear_calloc(n > 0 ? (size_t)n : 1, size);
  if (!buf)
    return WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory for %d strings", io->path, n);
  for (int i = 0; i < n; i++)
    memcpy(buf + (size_t)i * size, values[i], strlen(values[i]));
  hid_t t = string_type(size);
  int rc = t < 0 ? H5_ERR(io, WEAR_ERR_IO, "cannot make a string type for", objpath)
                 : write_attr(io, obj, name, objpath, t, t, (hsize_t)n, 0, buf);
  h5close(&t);
  free(buf);
  return rc;
}

static int write_attr_f64(Io *io, hid_t obj, const char *name, int n, const double *v,
                          const char *objpath) {
  return write_attr(io, obj, name, objpath, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, (hsize_t)n,
                    n == 1, v);
}

static int write_attr_i64(Io *io, hid_t obj, const char *name, int64_t v, const char *objpath) {
  return write_attr(io, obj, name, objpath, H5T_STD_I64LE, H5T_NATIVE_INT64, 1, 1, &v);
}

static int write_mesh(Io *io, WearMesh *mesh) {
  hid_t g = -1;
  int rc = make_group(io, io->file, "mesh", "/mesh", &g);
  const char **names = NULL;
  if (rc)
    return rc;
  int npt = wear_mesh_nodes_per_tet(mesh);
  if (npt != 4 && npt != 10)
    npt = 4; /* a mesh without tets yet: keep the shape (0, 4) valid */
  hsize_t dn[2] = {(hsize_t)wear_mesh_node_count(mesh), 3};
  hsize_t dt[2] = {(hsize_t)wear_mesh_tet_count(mesh), (hsize_t)npt};
  hsize_t dr[2] = {(hsize_t)wear_mesh_tri_count(mesh), 3};
  rc = write_dataset(io, g, "nodes", "/mesh/nodes", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dn,
                     wear_mesh_nodes(mesh), NULL);
  if (!rc)
    rc = write_dataset(io, g, "tets", "/mesh/tets", H5T_STD_I64LE, H5T_NATIVE_INT64, 2, dt,
                       wear_mesh_tets(mesh), NULL);
  if (!rc)
    rc = write_dataset(io, g, "tris", "/mesh/tris", H5T_STD_I64LE, H5T_NATIVE_INT64, 2, dr,
                       wear_mesh_tris(mesh), NULL);
  if (!rc)
    rc = write_dataset(io, g, "tri_regions", "/mesh/tri_regions", H5T_STD_I32LE,
                       H5T_NATIVE_INT32, 1, dr, wear_mesh_tri_regions(mesh), NULL);
  int nreg = wear_mesh_region_count(mesh);
  if (!rc && nreg > 0 && !(names = wear_calloc((size_t)nreg, sizeof *names)))
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory for %d region names", io->path,
                    nreg);
  if (!rc) {
    for (int i = 0; i < nreg; i++) {
      names[i] = wear_mesh_region_name(mesh, i);
      if (!names[i])
        names[i] = "";
    }
    rc = write_attr_strings(io, g, "region_names", nreg, names, "/mesh");
  }
  free(names);
  h5close(&g);
  return rc;
}

static int write_fields(Io *io, WearScene *scene) {
  hid_t g = -1, d = -1;
  int rc = make_group(io, io->file, "fields", "/fields", &g);
  char obj[WEAR_NAME_MAX + 16];
  for (int i = 0; !rc && i < scene->nfields; i++) {
    WearField *f = scene->fields[i];
    snprintf(obj, sizeof obj, "/fields/%s", f->name);
    hsize_t dims[2] = {(hsize_t)f->count, (hsize_t)f->ncomp};
    rc = write_dataset(io, g, f->name, obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dims, f->data,
                       &d);
    if (!rc)
      rc = write_attr_string(io, d, "unit", f->unit, obj);
    if (!rc)
      rc = write_attr_string(io, d, "location", wear_location_name(f->location), obj);
    if (!rc)
      rc = write_attr_string(io, d, "surface", f->surface, obj);
    h5close(&d);
  }
  h5close(&g);
  return rc;
}

static int write_particles(Io *io, WearParticles *p) {
  hid_t g = -1;
  int rc = make_group(io, io->file, "particles", "/particles", &g);
  char obj[WEAR_NAME_MAX + 16];
  for (int i = 0; !rc && i < WEAR_P_ARRAY_COUNT; i++) {
    const char *name = wear_particle_array_name(i);
    snprintf(obj, sizeof obj, "/particles/%s", name);
    hsize_t dims[2] = {(hsize_t)p->n, (hsize_t)wear_particle_array_ncomp(i)};
    rc = write_dataset(io, g, name, obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dims, p->arr[i],
                       NULL);
  }
  hsize_t n = (hsize_t)p->n;
  if (!rc)
    rc = write_dataset(io, g, "material", "/particles/material", H5T_STD_I32LE,
                       H5T_NATIVE_INT32, 1, &n, p->material, NULL);
  if (!rc)
    rc = write_dataset(io, g, "id", "/particles/id", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, &n,
                       p->id, NULL);
  if (!rc)
    rc = write_attr_i64(io, g, "next_id", p->next_id, "/particles");
  /* 0..n-1: the XDMF Polyvertex topology needs explicit connectivity (ParaView's Xdmf3 reader
   * makes no cells without it); the loader ignores it */
  int64_t *vert = n > 0 ? malloc((size_t)n * sizeof *vert) : NULL;
  if (!rc && n > 0 && !vert)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory for %lld particle indices",
                    io->path, (long long)n);
  for (hsize_t i = 0; !rc && i < n; i++)
    vert[i] = (int64_t)i;
  if (!rc)
    rc = write_dataset(io, g, "vertices", "/particles/vertices", H5T_STD_I64LE,
                       H5T_NATIVE_INT64, 1, &n, vert, NULL);
  free(vert);
  h5close(&g);
  return rc;
}

static int write_surfaces(Io *io, WearScene *scene) {
  hid_t g = -1, s = -1;
  int rc = make_group(io, io->file, "surfaces", "/surfaces", &g);
  char obj[WEAR_NAME_MAX + 32];
  for (int i = 0; !rc && i < scene->nsurfaces; i++) {
    WearSurface *sf = scene->surfaces[i];
    snprintf(obj, sizeof obj, "/surfaces/%s", sf->name);
    rc = make_group(io, g, sf->name, obj, &s);
    if (rc)
      break;
    hsize_t dn[2] = {(hsize_t)sf->nnodes, 3}, dt[2] = {(hsize_t)sf->ntris, 3};
    snprintf(obj, sizeof obj, "/surfaces/%s/nodes", sf->name);
    rc = write_dataset(io, s, "nodes", obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dn, sf->xyz,
                       NULL);
    snprintf(obj, sizeof obj, "/surfaces/%s/tris", sf->name);
    if (!rc)
      rc = write_dataset(io, s, "tris", obj, H5T_STD_I64LE, H5T_NATIVE_INT64, 2, dt, sf->tris,
                         NULL);
    snprintf(obj, sizeof obj, "/surfaces/%s/tri_regions", sf->name);
    if (!rc)
      rc = write_dataset(io, s, "tri_regions", obj, H5T_STD_I32LE, H5T_NATIVE_INT32, 1, dt,
                         sf->tri_region, NULL);
    snprintf(obj, sizeof obj, "/surfaces/%s", sf->name);
    if (!rc)
      rc = write_attr_f64(io, s, "velocity", 3, sf->velocity, obj);
    if (!rc)
      rc = write_attr_f64(io, s, "omega", 3, sf->omega, obj);
    if (!rc)
      rc = write_attr_f64(io, s, "origin", 3, sf->origin, obj);
    h5close(&s);
  }
  h5close(&g);
  return rc;
}

static int write_series(Io *io, WearScene *scene) {
  hid_t g = -1, d = -1;
  int rc = make_group(io, io->file, "series", "/series", &g);
  char obj[WEAR_NAME_MAX + 16];
  for (int i = 0; !rc && i < scene->nseries; i++) {
    WearSeries *s = &scene->series[i];
    snprintf(obj, sizeof obj, "/series/%s", s->name);
    hsize_t dims[2] = {(hsize_t)s->nrows, (hsize_t)s->ncols};
    rc = write_dataset(io, g, s->name, obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dims, s->data,
                       &d);
    if (!rc)
      rc = write_attr_string(io, d, "columns", s->columns, obj);
    h5close(&d);
  }
  h5close(&g);
  return rc;
}

static int write_materials(Io *io, WearScene *scene) {
  hid_t g = -1, mg = -1, d = -1, st = -1;
  int rc = make_group(io, io->file, "materials", "/materials", &g);
  char obj[WEAR_NAME_MAX + 160];
  for (int i = 0; !rc && i < scene->nmaterials; i++) {
    const WearMaterial *m = scene->materials[i];
    snprintf(obj, sizeof obj, "/materials/%s", m->name);
    rc = make_group(io, g, m->name, obj, &mg);
    if (!rc)
      rc = write_attr_string(io, mg, "kind", m->kind, obj);
    if (!rc)
      rc = write_attr_string(io, mg, "source", m->source, obj);
    for (int k = 0; !rc && k < m->nprops; k++) {
      const WearProperty *pr = &m->props[k];
      snprintf(obj, sizeof obj, "/materials/%s/%s", m->name, pr->key);
      if (pr->n >= 0) {
        hsize_t n = (hsize_t)pr->n;
        rc = write_dataset(io, mg, pr->key, obj, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &n,
                           pr->values, &d);
        if (!rc)
          rc = write_attr_string(io, d, "unit", pr->unit, obj);
        h5close(&d);
      } else {
        /* a string property is a scalar string dataset: as an attribute it could clash with
         * the group's own attributes (kind, source) */
        const char *text = pr->text ? pr->text : "";
        if ((st = string_type(strlen(text) + 1)) < 0) {
          rc = H5_ERR(io, WEAR_ERR_IO, "cannot make a string type for", obj);
          break;
        }
        hid_t space = H5Screate(H5S_SCALAR);
        if (space < 0 ||
            (d = H5Dcreate2(mg, pr->key, st, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0 ||
            H5Dwrite(d, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, text) < 0)
          rc = H5_ERR(io, WEAR_ERR_IO, "cannot write", obj);
        h5close(&space);
        h5close(&d);
        h5close(&st);
      }
    }
    h5close(&mg);
  }
  h5close(&g);
  return rc;
}

static int write_meta(Io *io, WearScene *scene, int checkpoint) {
  hid_t g = -1, eg = -1, ei = -1;
  char ver[64], obj[64];
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  snprintf(ver, sizeof ver, "%u.%u.%u", maj, min, rel);
  int rc = make_group(io, io->file, "meta", "/meta", &g);
  if (!rc)
    rc = write_attr_string(io, g, "scene_text", scene->text ? scene->text : "", "/meta");
  if (!rc)
    rc = write_attr_string(io, g, "wear_version", wear_version_string(), "/meta");
  if (!rc)
    rc = write_attr_string(io, g, "hdf5_version", ver, "/meta");
  if (!rc)
    rc = write_attr_string(io, g, "format", WEAR_FILE_FORMAT, "/meta");
  if (!rc)
    rc = write_attr_i64(io, g, "steps", scene->steps, "/meta");
  if (!rc)
    rc = write_attr_string(io, g, "kind", checkpoint ? "checkpoint" : "output", "/meta");
  if (!rc)
    rc = make_group(io, g, "effects", "/meta/effects", &eg);
  for (int i = 0; !rc && i < scene->neffects; i++) {
    WearEffect *e = scene->effects[i];
    char *params = NULL, name[16];
    snprintf(name, sizeof name, "%d", i);
    snprintf(obj, sizeof obj, "/meta/effects/%d", i);
    rc = wear_effect_params_text(e, &params);
    if (!rc)
      rc = make_group(io, eg, name, obj, &ei);
    if (!rc)
      rc = write_attr_string(io, ei, "instance", e->instance, obj);
    if (!rc)
      rc = write_attr_string(io, ei, "plugin", e->plugin, obj);
    /* the version of the module that ran it; "" for an effect never set up in this process */
    if (!rc)
      rc = write_attr_string(io, ei, "plugin_version",
                             e->module && e->module->desc->version ? e->module->desc->version
                                                                   : "",
                             obj);
    if (!rc)
      rc = write_attr_string(io, ei, "params", params ? params : "", obj);
    if (!rc)
      rc = write_attr_f64(io, ei, "clock", 1, &e->clock, obj);
    if (!rc)
      rc = write_attr_i64(io, ei, "calls", e->calls, obj);
    free(params);
    h5close(&ei);
  }
  h5close(&eg);
  h5close(&g);
  return rc;
}

static int write_checkpoint(Io *io, WearScene *scene) {
  hid_t g = -1;
  int rc = make_group(io, io->file, "checkpoint", "/checkpoint", &g);
  char obj[WEAR_NAME_MAX + 16];
  for (int i = 0; !rc && i < scene->neffects; i++) {
    WearEffect *e = scene->effects[i];
    WearBlob blob = {NULL, 0, 0};
    snprintf(obj, sizeof obj, "/checkpoint/%s", e->instance);
    rc = wear_effect_checkpoint_state(e, &blob);
    const WearBlob *state = &blob;
    /* a scene loaded from a checkpoint and not set up yet still carries the states it read:
     * pass them on rather than dropping them */
    for (int k = 0; !rc && !e->created && k < scene->npending; k++)
      if (strcmp(scene->pending_names[k], e->instance) == 0)
        state = &scene->pending_state[k];
    hsize_t n = (hsize_t)state->n;
    if (!rc)
      rc = write_dataset(io, g, e->instance, obj, H5T_STD_U8LE, H5T_NATIVE_UCHAR, 1, &n,
                         state->data, NULL);
    wear_blob_free(&blob);
  }
  h5close(&g);
  return rc;
}

/* Every name becomes an HDF5 link name: refuse the ones HDF5 would misread before touching
 * the disk. */
static int check_names(WearScene *scene, const char *path) {
  WearCtx *ctx = scene->ctx;
  const char *what = NULL, *name = NULL;
  for (int i = 0; !what && i < scene->nfields; i++)
    if (!wear_io_name_ok(scene->fields[i]->name))
      what = "field", name = scene->fields[i]->name;
  for (int i = 0; !what && i < scene->nsurfaces; i++)
    if (!wear_io_name_ok(scene->surfaces[i]->name))
      what = "surface", name = scene->surfaces[i]->name;
  for (int i = 0; !what && i < scene->nseries; i++)
    if (!wear_io_name_ok(scene->series[i].name))
      what = "series", name = scene->series[i].name;
  for (int i = 0; !what && i < scene->nmaterials; i++) {
    const WearMaterial *m = scene->materials[i];
    if (!wear_io_name_ok(m->name))
      what = "material", name = m->name;
    for (int k = 0; !what && k < m->nprops; k++)
      if (!wear_io_name_ok(m->props[k].key))
        what = "material property", name = m->props[k].key;
  }
  for (int i = 0; !what && i < scene->neffects; i++)
    if (!wear_io_name_ok(scene->effects[i]->instance))
      what = "effect instance", name = scene->effects[i]->instance;
  if (what)
    return WEAR_ERROR(ctx, WEAR_ERR_ARGUMENT,
                      "cannot save '%s': %s name '%s' is not usable in HDF5 (empty, '.' or "
                      "containing '/')",
                      path, what, name ? name : "");
  return WEAR_OK;
}

/* write(2) all of buf, retrying short writes. */
static int write_fully(int fd, const unsigned char *buf, size_t n) {
  while (n > 0) {
    ssize_t w = write(fd, buf, n > ((size_t)1 << 30) ? ((size_t)1 << 30) : n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return w < 0 ? errno : EIO;
    buf += w;
    n -= (size_t)w;
  }
  return 0;
}

/* Bob Jenkins' lookup3 hash (public domain, 2006), byte-wise: HDF5's metadata checksum. */
#define ROT32(x, k) (((x) << (k)) | ((x) >> (32 - (k))))
static uint32_t lookup3(const unsigned char *k, size_t length) {
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (uint32_t)length;
  while (length > 12) {
    a += (uint32_t)k[0] | (uint32_t)k[1] << 8 | (uint32_t)k[2] << 16 | (uint32_t)k[3] << 24;
    b += (uint32_t)k[4] | (uint32_t)k[5] << 8 | (uint32_t)k[6] << 16 | (uint32_t)k[7] << 24;
    c += (uint32_t)k[8] | (uint32_t)k[9] << 8 | (uint32_t)k[10] << 16 | (uint32_t)k[11] << 24;
    a -= c; a ^= ROT32(c, 4);  c += b;
    b -= a; b ^= ROT32(a, 6);  a += c;
    c -= b; c ^= ROT32(b, 8);  b += a;
    a -= c; a ^= ROT32(c, 16); c += b;
    b -= a; b ^= ROT32(a, 19); a += c;
    c -= b; c ^= ROT32(b, 4);  b += a;
    length -= 12;
    k += 12;
  }
  if (length == 0)
    return c;
  uint32_t w[3] = {0, 0, 0};
  for (size_t i = 0; i < length; i++)
    w[i / 4] += (uint32_t)k[i] << (8 * (i % 4));
  a += w[0];
  b += w[1];
  c += w[2];
  c ^= b; c -= ROT32(b, 14);
  a ^= c; a -= ROT32(c, 11);
  b ^= a; b -= ROT32(a, 25);
  c ^= b; c -= ROT32(b, 16);
  a ^= c; a -= ROT32(c, 4);
  b ^= a; b -= ROT32(a, 14);
  c ^= b; c -= ROT32(b, 24);
  return c;
}

/* H5Fget_file_image (HDF5 1.10.8) patches the superblock of the image it returns (its status
 * flags / end-of-file address) without recomputing the checksum of a version 2 or 3
 * superblock, so HDF5 refuses the file it produced.  Recompute it: the superblock is at offset
 * 0 (no user block); its checksum covers 12 bytes plus four addresses. */
static void fix_superblock_checksum(unsigned char *img, size_t n) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (n < 12 || memcmp(img, sig, 8) != 0 || (img[8] != 2 && img[8] != 3))
    return;
  size_t addr = img[9], len = 12 + 4 * addr;
  if (addr < 2 || addr > 16 || len + 4 > n)
    return;
  uint32_t c = lookup3(img, len);
  for (int i = 0; i < 4; i++)
    img[len + (size_t)i] = (unsigned char)(c >> (8 * i));
}

/* The file is built by HDF5 in memory (core driver, no backing store) and written out by us:
 * with HDF5 writing to disk itself, a failing write (disk full) makes H5Fclose fail and leaves
 * a half-closed file id behind that HDF5 later crashes on.  This way every disk error is a
 * plain write(2) error, at the price of holding the file image twice while saving. */
static int build_image(Io *io, const char *label, WearScene *scene, int checkpoint,
                       unsigned char **image, size_t *size) {
  int rc = WEAR_OK;
  *image = NULL;
  *size = 0;
  /* HDF5 1.8 object formats: checksummed metadata (a damaged file fails HDF5's checks instead
   * of being parsed) and attributes over 64 kB (a long scene text) in dense storage */
  hid_t fapl = strong_fapl();
  if (fapl < 0 || H5Pset_fapl_core(fapl, (size_t)1 << 20, 0) < 0 ||
      H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18) < 0) {
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot prepare to write the file", "");
    h5close(&fapl);
    return rc;
  }
  /* the name only labels the in-memory file; nothing is created under it */
  io->file = H5Fcreate(label, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  h5close(&fapl);
  if (io->file < 0)
    return H5_ERR(io, WEAR_ERR_IO, "cannot create the file in memory", "");
  if (scene->mesh)
    rc = write_mesh(io, scene->mesh);
  if (!rc)
    rc = write_fields(io, scene);
  if (!rc)
    rc = write_particles(io, &scene->particles);
  if (!rc)
    rc = write_surfaces(io, scene);
  if (!rc)
    rc = write_series(io, scene);
  if (!rc)
    rc = write_materials(io, scene);
  if (!rc)
    rc = write_meta(io, scene, checkpoint);
  if (!rc && checkpoint)
    rc = write_checkpoint(io, scene);
  if (!rc && H5Fflush(io->file, H5F_SCOPE_GLOBAL) < 0)
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot flush the file", "");
  ssize_t n = rc ? -1 : H5Fget_file_image(io->file, NULL, 0);
  if (!rc && n <= 0)
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot size the file image", "");
  if (!rc && !(*image = malloc((size_t)n)))
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory for a file image of %zd bytes",
                    io->path, n);
  if (!rc && H5Fget_file_image(io->file, *image, (size_t)n) != n)
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot copy the file image", "");
  if (!rc)
    fix_superblock_checksum(*image, (size_t)n);
  if (H5Fclose(io->file) < 0 && !rc)
    rc = H5_ERR(io, WEAR_ERR_IO, "cannot close the file", "");
  io->file = -1;
  if (rc) {
    free(*image);
    *image = NULL;
    return rc;
  }
  *size = (size_t)n;
  return WEAR_OK;
}

static int save_file(WearScene *scene, const char *path, int checkpoint) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = scene->ctx;
  WEAR_CHECK(ctx, path && path[0], WEAR_ERR_ARGUMENT, "file path is NULL or empty");
  WEAR_CALL(check_names(scene, path));

  size_t len = strlen(path) + 32;
  char *tmp = malloc(len);
  WEAR_CHECK(ctx, tmp, WEAR_ERR_MEMORY, "no memory for a path");
  snprintf(tmp, len, "%s.tmp-%ld", path, (long)getpid());

  /* a missing directory fails before any work */
  char dir[4096];
  struct stat st;
  WEAR_CALL(wear_file_remove_stale_temporaries(ctx, path, NULL));
  int err = dir_of(path, dir, sizeof dir);
  if (!err && stat(dir, &st) != 0)
    err = errno;
  else if (!err && !S_ISDIR(st.st_mode))
    err = ENOTDIR;
  if (err) {
    free(tmp);
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot save '%s': directory '%s': %s", path, dir,
                      strerror(err));
  }
  Quiet q;
  quiet_begin(&q);
  Io io = {ctx, path, -1};
  unsigned char *image = NULL;
  size_t size = 0;
  int rc = build_image(&io, tmp, scene, checkpoint, &image, &size);
  quiet_end(&q);
  if (rc) {
    free(tmp);
    return rc;
  }
  /* the temporary only now, so it exists only while bytes go to disk */
  int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot save '%s': cannot create '%s': %s", path, tmp,
                    strerror(errno));
    free(image);
    free(tmp);
    return rc;
  }
  if ((err = write_fully(fd, image, size)) != 0)
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot save '%s': writing '%s' failed: %s", path, tmp,
                    strerror(err));
  if (!rc && fsync(fd) != 0)
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot save '%s': fsync of '%s' failed: %s", path, tmp,
                    strerror(errno));
  if (close(fd) != 0 && !rc)
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot save '%s': closing '%s' failed: %s", path, tmp,
                    strerror(errno));
  free(image);
  if (!rc && rename(tmp, path) != 0)
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot rename '%s' onto '%s': %s", tmp, path,
                    strerror(errno));
  if (rc)
    unlink(tmp); /* the old file at path, if any, was never touched */
  free(tmp);
  if (rc)
    return rc;
  if ((err = wear_io_fsync_dir(path)) != 0)
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "'%s': cannot fsync its directory: %s", path,
                      strerror(err));
  WEAR_CALL(wear_xdmf_write(scene, path));
  wear_ctx_ok(ctx);
  return WEAR_OK;
}

int wear_scene_save(WearScene *scene, const char *path) { return save_file(scene, path, 0); }

int wear_scene_checkpoint(WearScene *scene, const char *path) {
  return save_file(scene, path, 1);
}

/* ---- reading ------------------------------------------------------------------------------- */

/* 1: name is a hard link in loc; 0: absent.  Soft and external links are refused: a file must
 * not make the reader open other files or loop. */
static int link_exists(Io *io, hid_t loc, const char *name, const char *obj, int *exists) {
  *exists = 0;
  htri_t e = H5Lexists(loc, name, H5P_DEFAULT);
  if (e < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot look up", obj);
  if (e == 0)
    return WEAR_OK;
  H5L_info_t info;
  if (H5Lget_info(loc, name, &info, H5P_DEFAULT) < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot look up", obj);
  if (info.type != H5L_TYPE_HARD)
    return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is a soft or external link", io->path,
                      obj);
  *exists = 1;
  return WEAR_OK;
}

static int open_group(Io *io, hid_t loc, const char *name, const char *obj, int required,
                      hid_t *out) {
  int exists;
  *out = -1;
  WEAR_CALL(link_exists(io, loc, name, obj, &exists));
  if (!exists) {
    if (required)
      return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is missing", io->path, obj);
    return WEAR_OK;
  }
  *out = H5Gopen2(loc, name, H5P_DEFAULT);
  if (*out < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot open group", obj);
  return WEAR_OK;
}

/* Names of a group's links, in creation order when the file tracked it (ours do), else by
 * name. */
static void free_names(char **names, int n) {
  for (int i = 0; names && i < n; i++)
    free(names[i]);
  free(names);
}

static int list_children(Io *io, hid_t g, const char *obj, char ***out, int *nout) {
  *out = NULL;
  *nout = 0;
  H5G_info_t info;
  if (H5Gget_info(g, &info) < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot read the group", obj);
  if (info.nlinks > MAX_CHILDREN)
    return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s claims %llu members", io->path, obj,
                      (unsigned long long)info.nlinks);
  int n = (int)info.nlinks;
  if (n == 0)
    return WEAR_OK;
  H5_index_t order = H5_INDEX_NAME;
  unsigned flags = 0;
  hid_t gcpl = H5Gget_create_plist(g);
  if (gcpl >= 0 && H5Pget_link_creation_order(gcpl, &flags) >= 0 &&
      (flags & H5P_CRT_ORDER_TRACKED))
    order = H5_INDEX_CRT_ORDER;
  h5close(&gcpl);
  H5Eclear2(H5E_DEFAULT);
  char **names = wear_calloc((size_t)n, sizeof *names);
  if (!names)
    return WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory for %d names in %s", io->path,
                      n, obj);
  for (int i = 0; i < n; i++) {
    ssize_t len = H5Lget_name_by_idx(g, ".", order, H5_ITER_INC, (hsize_t)i, NULL, 0,
                                     H5P_DEFAULT);
    if (len < 0 || len > 4096 ||
        !(names[i] = malloc((size_t)len + 1)) ||
        H5Lget_name_by_idx(g, ".", order, H5_ITER_INC, (hsize_t)i, names[i], (size_t)len + 1,
                           H5P_DEFAULT) < 0) {
      int rc = (len >= 0 && len <= 4096 && !names[i])
                   ? WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory", io->path)
                   : H5_ERR(io, WEAR_ERR_FORMAT, "cannot list the members of", obj);
      free_names(names, n);
      return rc;
    }
    names[i][len] = '\0';
  }
  *out = names;
  *nout = n;
  return WEAR_OK;
}

/* An open dataset with its shape. */
typedef struct Arr {
  hid_t d;
  int rank;
  hsize_t dims[2];
  hsize_t n;    /* number of elements */
  size_t fsize; /* bytes per element in the file */
} Arr;

#define ARR_INIT {-1, 0, {0, 0}, 0, 0}

/* Open name in loc as a dataset of type class cls (H5T_FLOAT, H5T_INTEGER) and rank in
 * [rmin, rmax] (0 is a scalar; an HDF5 null dataspace counts as one dimension of 0).
 * required = 0: a missing one leaves a->d = -1. */
static int arr_open(Io *io, hid_t loc, const char *name, const char *obj, H5T_class_t cls,
                    int rmin, int rmax, int required, Arr *a) {
  int exists, rc = WEAR_OK;
  hid_t t = -1, s = -1;
  WEAR_CALL(link_exists(io, loc, name, obj, &exists));
  if (!exists) {
    if (required)
      return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is missing", io->path, obj);
    return WEAR_OK;
  }
  a->d = H5Dopen2(loc, name, H5P_DEFAULT);
  if (a->d < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot open the dataset", obj);
  if ((t = H5Dget_type(a->d)) < 0 || (s = H5Dget_space(a->d)) < 0) {
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read the type and shape of", obj);
    goto done;
  }
  if (H5Tget_class(t) != cls) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is not %s", io->path, obj,
                    cls == H5T_FLOAT ? "floating point" : "integer");
    goto done;
  }
  a->fsize = H5Tget_size(t);
  H5S_class_t sc = H5Sget_simple_extent_type(s);
  int rank = sc == H5S_NULL ? 1 : H5Sget_simple_extent_ndims(s);
  if (rank < rmin || rank > rmax || a->fsize == 0) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has %d dimensions, expected %d to %d",
                    io->path, obj, rank, rmin, rmax);
    goto done;
  }
  a->rank = rank;
  a->dims[0] = a->dims[1] = 0;
  if (sc != H5S_NULL && rank > 0 && H5Sget_simple_extent_dims(s, a->dims, NULL) < 0) {
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read the shape of", obj);
    goto done;
  }
  a->n = sc == H5S_NULL ? 0 : 1;
  for (int i = 0; i < rank; i++) {
    if (a->dims[i] != 0 && a->n > (hsize_t)INT64_MAX / a->dims[i]) {
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has an impossible shape", io->path,
                      obj);
      goto done;
    }
    a->n *= a->dims[i];
  }
done:
  h5close(&t);
  h5close(&s);
  if (rc)
    h5close(&a->d);
  return rc;
}

static void arr_close(Arr *a) { h5close(&a->d); }

/* The data of a dataset must really be in the file, checked before anything is allocated for
 * it: a corrupt shape must not make us allocate and read gigabytes of fill values. */
static int arr_check(Io *io, Arr *a, const char *obj) {
  if (a->n == 0)
    return WEAR_OK;
  int rc = WEAR_OK;
  hid_t dcpl = H5Dget_create_plist(a->d);
  if (dcpl < 0) {
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read the storage of", obj);
    goto done;
  }
  H5D_layout_t layout = H5Pget_layout(dcpl);
  int nfilters = H5Pget_nfilters(dcpl);
  int nexternal = H5Pget_external_count(dcpl);
  if ((layout != H5D_CONTIGUOUS && layout != H5D_CHUNKED && layout != H5D_COMPACT) ||
      nfilters < 0 || nexternal != 0) {
    /* external and virtual storage would read other files */
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                    "'%s': %s uses storage libwear does not read (external or virtual)",
                    io->path, obj);
    goto done;
  }
  hsize_t stored = H5Dget_storage_size(a->d);
  hsize_t need = a->n > (hsize_t)UINT64_MAX / a->fsize ? (hsize_t)UINT64_MAX : a->n * a->fsize;
  if ((nfilters == 0 && stored < need) ||
      (nfilters > 0 && need / MAX_FILTER_RATIO > stored)) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                    "'%s': %s holds %llu bytes but its shape needs %llu: truncated or corrupt",
                    io->path, obj, (unsigned long long)stored, (unsigned long long)need);
    goto done;
  }
done:
  h5close(&dcpl);
  return rc;
}

/* Read the whole dataset into buf (a->n elements of mtype). */
static int arr_read(Io *io, Arr *a, const char *obj, hid_t mtype, void *buf) {
  if (a->n == 0)
    return WEAR_OK;
  WEAR_CALL(arr_check(io, a, obj));
  if (H5Dread(a->d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot read", obj);
  return WEAR_OK;
}

/* Allocate and read a whole dataset (NULL when it is empty). */
static int arr_read_alloc(Io *io, Arr *a, const char *obj, hid_t mtype, size_t msize,
                          void **out) {
  *out = NULL;
  if (a->n == 0)
    return WEAR_OK;
  if (a->n > (hsize_t)(SIZE_MAX / msize))
    return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is too large", io->path, obj);
  WEAR_CALL(arr_check(io, a, obj));
  void *buf = malloc((size_t)a->n * msize);
  if (!buf)
    return WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory for %s (%llu values)",
                      io->path, obj, (unsigned long long)a->n);
  int rc = arr_read(io, a, obj, mtype, buf);
  if (rc) {
    free(buf);
    return rc;
  }
  *out = buf;
  return WEAR_OK;
}

/* Read a string (attribute when is_attr, else dataset) holding one value or, with many != NULL,
 * an array of them.  Fixed-length and variable-length strings are both accepted. */
static int read_strings(Io *io, hid_t id, int is_attr, const char *obj, char ***many, int *nmany,
                        char **one) {
  int rc = WEAR_OK;
  hid_t t = is_attr ? H5Aget_type(id) : H5Dget_type(id);
  hid_t s = is_attr ? H5Aget_space(id) : H5Dget_space(id);
  hid_t mt = -1;
  char **vals = NULL;
  char *fixed = NULL;
  hssize_t n = 0;
  if (t < 0 || s < 0) {
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read the type of", obj);
    goto done;
  }
  if (H5Tget_class(t) != H5T_STRING) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is not a string", io->path, obj);
    goto done;
  }
  n = H5Sget_simple_extent_type(s) == H5S_NULL ? 0 : H5Sget_simple_extent_npoints(s);
  if (n < 0 || n > (many ? 65536 : 1) || (!many && n != 1) ||
      H5Sget_simple_extent_ndims(s) > 1) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s holds %lld strings, expected %s",
                    io->path, obj, (long long)n, many ? "a list" : "one");
    goto done;
  }
  if (!(vals = wear_calloc(n > 0 ? (size_t)n : 1, sizeof *vals))) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory", io->path);
    goto done;
  }
  htri_t var = H5Tis_variable_str(t);
  if (var < 0) {
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read the type of", obj);
    goto done;
  }
  if (var) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                    "'%s': %s is a variable-length string; libwear files hold fixed-length ones",
                    io->path, obj);
    goto done;
  }
  {
    size_t size = H5Tget_size(t);
    if (size == 0 || size > MAX_STRING || (n > 0 && size > MAX_STRING / (size_t)n)) {
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has strings of %zu bytes", io->path,
                      obj, size);
      goto done;
    }
    if (!(fixed = calloc((size_t)(n > 0 ? n : 1), size))) {
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory", io->path);
      goto done;
    }
    /* NULLPAD keeps every byte; NULLTERM would drop the last one to place a terminator */
    if ((mt = H5Tcopy(H5T_C_S1)) < 0 || H5Tset_size(mt, size) < 0 ||
        H5Tset_cset(mt, H5Tget_cset(t)) < 0 ||
        H5Tset_strpad(mt, H5T_STR_NULLPAD) < 0 ||
        (n > 0 && (is_attr ? H5Aread(id, mt, fixed)
                           : H5Dread(id, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, fixed)) < 0)) {
      rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read", obj);
      goto done;
    }
    for (hssize_t i = 0; i < n; i++) {
      if (!(vals[i] = malloc(size + 1))) {
        rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "'%s': no memory", io->path);
        goto done;
      }
      memcpy(vals[i], fixed + (size_t)i * size, size);
      vals[i][size] = '\0';
    }
  }
  if (many) {
    *many = vals;
    *nmany = (int)n;
    vals = NULL;
  } else {
    *one = vals[0];
    vals[0] = NULL;
  }
done:
  if (vals)
    free_names(vals, (int)n);
  free(fixed);
  h5close(&mt);
  h5close(&t);
  h5close(&s);
  return rc;
}

static int attr_open(Io *io, hid_t obj, const char *name, const char *objpath, int required,
                     hid_t *out) {
  *out = -1;
  htri_t e = H5Aexists(obj, name);
  if (e < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot look up attributes of", objpath);
  if (e == 0) {
    if (required)
      return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has no attribute '%s'", io->path,
                        objpath, name);
    return WEAR_OK;
  }
  *out = H5Aopen(obj, name, H5P_DEFAULT);
  if (*out < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot open an attribute of", objpath);
  return WEAR_OK;
}

/* String attribute into a malloc'd copy; a missing optional one reads as "". */
static int read_attr_string(Io *io, hid_t obj, const char *name, const char *objpath,
                            int required, char **out) {
  hid_t a;
  char what[256];
  *out = NULL;
  WEAR_CALL(attr_open(io, obj, name, objpath, required, &a));
  if (a < 0) {
    *out = wear_strdup("");
    return *out ? WEAR_OK : WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "no memory");
  }
  snprintf(what, sizeof what, "%s attribute '%s'", objpath, name);
  int rc = read_strings(io, a, 1, what, NULL, NULL, out);
  h5close(&a);
  return rc;
}

/* n numbers of an attribute (class float or integer); a missing optional one leaves out. */
static int read_attr_numbers(Io *io, hid_t obj, const char *name, const char *objpath,
                             int required, H5T_class_t cls, hid_t mtype, int n, void *out) {
  hid_t a, t = -1, s = -1;
  int rc = WEAR_OK;
  WEAR_CALL(attr_open(io, obj, name, objpath, required, &a));
  if (a < 0)
    return WEAR_OK;
  if ((t = H5Aget_type(a)) < 0 || (s = H5Aget_space(a)) < 0) {
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read an attribute of", objpath);
    goto done;
  }
  if (H5Tget_class(t) != cls || H5Sget_simple_extent_type(s) == H5S_NULL ||
      H5Sget_simple_extent_npoints(s) != n) {
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': attribute '%s' of %s is not %d %s",
                    io->path, name, objpath, n, cls == H5T_FLOAT ? "real(s)" : "integer(s)");
    goto done;
  }
  if (H5Aread(a, mtype, out) < 0)
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read an attribute of", objpath);
done:
  h5close(&t);
  h5close(&s);
  h5close(&a);
  return rc;
}

/* Region names: a list of strings, or (also accepted) one string joined by ','. */
static int read_region_names(Io *io, hid_t g, char ***names, int *n) {
  hid_t a;
  *names = NULL;
  *n = 0;
  WEAR_CALL(attr_open(io, g, "region_names", "/mesh", 0, &a));
  if (a < 0)
    return WEAR_OK;
  hid_t s = H5Aget_space(a);
  int scalar = s >= 0 && H5Sget_simple_extent_type(s) == H5S_SCALAR;
  h5close(&s);
  int rc;
  if (!scalar) {
    rc = read_strings(io, a, 1, "/mesh attribute 'region_names'", names, n, NULL);
  } else {
    char *joined = NULL;
    rc = read_strings(io, a, 1, "/mesh attribute 'region_names'", NULL, NULL, &joined);
    int count = 0;
    for (char *c = joined; !rc && *c; c++)
      count += *c == ',';
    if (!rc && joined[0]) {
      char **list = wear_calloc((size_t)count + 1, sizeof *list);
      char *save = NULL, *tok = list ? strtok_r(joined, ",", &save) : NULL;
      int k = 0;
      if (!list)
        rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "no memory");
      for (; !rc && tok && k <= count; tok = strtok_r(NULL, ",", &save)) {
        if (!(list[k++] = wear_strdup(tok)))
          rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "no memory");
      }
      if (rc)
        free_names(list, count + 1);
      else {
        *names = list;
        *n = k;
      }
    }
    free(joined);
  }
  h5close(&a);
  return rc;
}

/* Every index of a connectivity table in [0, limit). */
static int check_indices(Io *io, const int64_t *idx, hsize_t n, int64_t limit, const char *obj,
                         const char *what) {
  for (hsize_t i = 0; i < n; i++)
    if (idx[i] < 0 || idx[i] >= limit)
      return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                        "'%s': %s entry %llu is %" PRId64 ", outside 0..%" PRId64 " (%s)",
                        io->path, obj, (unsigned long long)i, idx[i], limit - 1, what);
  return WEAR_OK;
}

static int read_mesh(Io *io, WearScene *scene) {
  hid_t g;
  WEAR_CALL(open_group(io, io->file, "mesh", "/mesh", 0, &g));
  if (g < 0)
    return WEAR_OK;
  Arr an = ARR_INIT, at = ARR_INIT, ar = ARR_INIT, ag = ARR_INIT;
  double *xyz = NULL;
  int64_t *tets = NULL, *tris = NULL;
  int32_t *regs = NULL;
  char **names = NULL;
  int nnames = 0;
  WearMesh *mesh = NULL;
  int rc = arr_open(io, g, "nodes", "/mesh/nodes", H5T_FLOAT, 2, 2, 1, &an);
  if (!rc && an.dims[1] != 3)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': /mesh/nodes has %llu columns, expected 3",
                    io->path, (unsigned long long)an.dims[1]);
  if (!rc)
    rc = arr_open(io, g, "tets", "/mesh/tets", H5T_INTEGER, 2, 2, 1, &at);
  if (!rc && at.dims[1] != 4 && at.dims[1] != 10)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                    "'%s': /mesh/tets has %llu nodes per tet, expected 4 or 10", io->path,
                    (unsigned long long)at.dims[1]);
  if (!rc)
    rc = arr_open(io, g, "tris", "/mesh/tris", H5T_INTEGER, 2, 2, 0, &ar);
  if (!rc && ar.d >= 0 && ar.dims[1] != 3)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': /mesh/tris has %llu columns, expected 3",
                    io->path, (unsigned long long)ar.dims[1]);
  if (!rc && ar.d >= 0)
    rc = arr_open(io, g, "tri_regions", "/mesh/tri_regions", H5T_INTEGER, 1, 1, 1, &ag);
  if (!rc && ar.d >= 0 && ag.dims[0] != ar.dims[0])
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                    "'%s': /mesh/tri_regions has %llu entries for %llu triangles", io->path,
                    (unsigned long long)ag.dims[0], (unsigned long long)ar.dims[0]);
  if (!rc)
    rc = read_region_names(io, g, &names, &nnames);
  if (!rc)
    rc = arr_read_alloc(io, &an, "/mesh/nodes", H5T_NATIVE_DOUBLE, sizeof *xyz, (void **)&xyz);
  if (!rc)
    rc = arr_read_alloc(io, &at, "/mesh/tets", H5T_NATIVE_INT64, sizeof *tets, (void **)&tets);
  if (!rc && ar.d >= 0)
    rc = arr_read_alloc(io, &ar, "/mesh/tris", H5T_NATIVE_INT64, sizeof *tris, (void **)&tris);
  if (!rc && ag.d >= 0)
    rc = arr_read_alloc(io, &ag, "/mesh/tri_regions", H5T_NATIVE_INT32, sizeof *regs,
                        (void **)&regs);
  int64_t nnodes = (int64_t)an.dims[0], ntets = (int64_t)at.dims[0];
  int64_t ntris = ar.d >= 0 ? (int64_t)ar.dims[0] : 0;
  /* checked here too, whatever the mesh setters check: everything downstream indexes with
   * these */
  if (!rc)
    rc = check_indices(io, tets, at.n, nnodes, "/mesh/tets", "a node index");
  if (!rc)
    rc = check_indices(io, tris, ar.d >= 0 ? ar.n : 0, nnodes, "/mesh/tris", "a node index");
  for (int64_t i = 0; !rc && i < ntris; i++)
    if (regs[i] < 0 || regs[i] >= nnames)
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                      "'%s': /mesh/tri_regions entry %" PRId64 " is %d but the mesh has %d "
                      "region names",
                      io->path, i, (int)regs[i], nnames);
  if (!rc)
    rc = wear_mesh_create(io->ctx, &mesh);
  if (!rc && nnodes > 0)
    rc = refused(io, wear_mesh_set_nodes(mesh, nnodes, xyz), "/mesh/nodes");
  if (!rc && ntets > 0)
    rc = refused(io, wear_mesh_set_tets(mesh, ntets, (int)at.dims[1], tets), "/mesh/tets");
  for (int i = 0; !rc && i < nnames; i++) {
    int32_t id = -1;
    rc = refused(io, wear_mesh_add_region(mesh, names[i], &id), "/mesh region_names");
    if (!rc && id != i)
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': /mesh region name '%s' is repeated",
                      io->path, names[i]);
  }
  if (!rc && ntris > 0)
    rc = refused(io, wear_mesh_set_boundary(mesh, ntris, tris, regs), "/mesh/tris");
  if (!rc)
    rc = refused(io, wear_scene_set_mesh(scene, &mesh), "/mesh");
  wear_mesh_destroy(&mesh);
  free_names(names, nnames);
  free(xyz);
  free(tets);
  free(tris);
  free(regs);
  arr_close(&an);
  arr_close(&at);
  arr_close(&ar);
  arr_close(&ag);
  h5close(&g);
  return rc;
}

static int read_particles(Io *io, WearScene *scene) {
  hid_t g;
  WEAR_CALL(open_group(io, io->file, "particles", "/particles", 0, &g));
  if (g < 0)
    return WEAR_OK;
  WearParticles *p = &scene->particles;
  Arr arr[WEAR_P_ARRAY_COUNT + 2];
  char obj[WEAR_NAME_MAX + 16];
  int rc = WEAR_OK;
  int64_t next_id = 0;
  for (int i = 0; i < WEAR_P_ARRAY_COUNT + 2; i++)
    arr[i] = (Arr)ARR_INIT;
  for (int i = 0; !rc && i < WEAR_P_ARRAY_COUNT; i++) {
    const char *name = wear_particle_array_name(i);
    int ncomp = wear_particle_array_ncomp(i);
    snprintf(obj, sizeof obj, "/particles/%s", name);
    rc = arr_open(io, g, name, obj, H5T_FLOAT, 2, 2, 1, &arr[i]);
    if (!rc && (arr[i].dims[1] != (hsize_t)ncomp || arr[i].dims[0] != arr[0].dims[0]))
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                      "'%s': %s has shape (%llu, %llu), expected (%llu, %d)", io->path, obj,
                      (unsigned long long)arr[i].dims[0], (unsigned long long)arr[i].dims[1],
                      (unsigned long long)arr[0].dims[0], ncomp);
  }
  hsize_t n = arr[0].dims[0];
  Arr *am = &arr[WEAR_P_ARRAY_COUNT], *ai = &arr[WEAR_P_ARRAY_COUNT + 1];
  if (!rc)
    rc = arr_open(io, g, "material", "/particles/material", H5T_INTEGER, 1, 1, 1, am);
  if (!rc)
    rc = arr_open(io, g, "id", "/particles/id", H5T_INTEGER, 1, 1, 1, ai);
  if (!rc && (am->dims[0] != n || ai->dims[0] != n))
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                    "'%s': /particles/material and /particles/id must have %llu entries",
                    io->path, (unsigned long long)n);
  if (!rc)
    rc = read_attr_numbers(io, g, "next_id", "/particles", 1, H5T_INTEGER, H5T_NATIVE_INT64, 1,
                           &next_id);
  if (!rc && next_id < 0)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': /particles next_id is negative", io->path);
  /* every array's data is in the file before storage for n particles is allocated */
  for (int i = 0; !rc && i < WEAR_P_ARRAY_COUNT + 2; i++) {
    snprintf(obj, sizeof obj, "/particles/%s",
             i < WEAR_P_ARRAY_COUNT ? wear_particle_array_name(i)
                                    : i == WEAR_P_ARRAY_COUNT ? "material" : "id");
    rc = arr_check(io, &arr[i], obj);
  }
  if (!rc && n > 0) {
    rc = wear_particles_reserve(p, (int64_t)n);
    if (!rc && (!p->material || !p->id))
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "no particle storage after reserve");
    for (int i = 0; !rc && i < WEAR_P_ARRAY_COUNT; i++) {
      snprintf(obj, sizeof obj, "/particles/%s", wear_particle_array_name(i));
      rc = p->arr[i] ? arr_read(io, &arr[i], obj, H5T_NATIVE_DOUBLE, p->arr[i])
                     : WEAR_ERROR(io->ctx, WEAR_ERR_MEMORY, "no particle storage");
    }
    if (!rc)
      rc = arr_read(io, am, "/particles/material", H5T_NATIVE_INT32, p->material);
    if (!rc)
      rc = arr_read(io, ai, "/particles/id", H5T_NATIVE_INT64, p->id);
  }
  if (!rc) {
    p->n = (int64_t)n;
    p->next_id = next_id;
    p->generation = wear_next_generation();
  }
  for (int i = 0; i < WEAR_P_ARRAY_COUNT + 2; i++)
    arr_close(&arr[i]);
  h5close(&g);
  return rc;
}

static int read_surfaces(Io *io, WearScene *scene) {
  hid_t g, s = -1;
  WEAR_CALL(open_group(io, io->file, "surfaces", "/surfaces", 0, &g));
  if (g < 0)
    return WEAR_OK;
  char **names = NULL, obj[WEAR_NAME_MAX + 32], grp[WEAR_NAME_MAX + 16];
  int n = 0;
  int rc = list_children(io, g, "/surfaces", &names, &n);
  for (int i = 0; !rc && i < n; i++) {
    Arr an = ARR_INIT, at = ARR_INIT, ar = ARR_INIT;
    double *xyz = NULL, vel[3] = {0, 0, 0}, om[3] = {0, 0, 0}, org[3] = {0, 0, 0};
    int64_t *tris = NULL;
    int32_t *regs = NULL;
    WearSurface *sf = NULL;
    snprintf(grp, sizeof grp, "/surfaces/%s", names[i]);
    if (strlen(names[i]) >= WEAR_NAME_MAX) {
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': surface name %s is too long", io->path,
                      grp);
      break;
    }
    rc = open_group(io, g, names[i], grp, 1, &s);
    snprintf(obj, sizeof obj, "%s/nodes", grp);
    if (!rc)
      rc = arr_open(io, s, "nodes", obj, H5T_FLOAT, 2, 2, 1, &an);
    if (!rc && an.dims[1] != 3)
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has %llu columns, expected 3",
                      io->path, obj, (unsigned long long)an.dims[1]);
    if (!rc)
      rc = arr_read_alloc(io, &an, obj, H5T_NATIVE_DOUBLE, sizeof *xyz, (void **)&xyz);
    snprintf(obj, sizeof obj, "%s/tris", grp);
    if (!rc)
      rc = arr_open(io, s, "tris", obj, H5T_INTEGER, 2, 2, 1, &at);
    if (!rc && at.dims[1] != 3)
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has %llu columns, expected 3",
                      io->path, obj, (unsigned long long)at.dims[1]);
    if (!rc)
      rc = arr_read_alloc(io, &at, obj, H5T_NATIVE_INT64, sizeof *tris, (void **)&tris);
    if (!rc)
      rc = check_indices(io, tris, at.n, (int64_t)an.dims[0], obj, "a node index");
    snprintf(obj, sizeof obj, "%s/tri_regions", grp);
    if (!rc)
      rc = arr_open(io, s, "tri_regions", obj, H5T_INTEGER, 1, 1, 1, &ar);
    if (!rc && ar.dims[0] != at.dims[0])
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has %llu entries for %llu triangles",
                      io->path, obj, (unsigned long long)ar.dims[0],
                      (unsigned long long)at.dims[0]);
    if (!rc)
      rc = arr_read_alloc(io, &ar, obj, H5T_NATIVE_INT32, sizeof *regs, (void **)&regs);
    if (!rc)
      rc = read_attr_numbers(io, s, "velocity", grp, 0, H5T_FLOAT, H5T_NATIVE_DOUBLE, 3, vel);
    if (!rc)
      rc = read_attr_numbers(io, s, "omega", grp, 0, H5T_FLOAT, H5T_NATIVE_DOUBLE, 3, om);
    if (!rc)
      rc = read_attr_numbers(io, s, "origin", grp, 0, H5T_FLOAT, H5T_NATIVE_DOUBLE, 3, org);
    if (!rc)
      rc = refused(io, wear_scene_add_surface(scene, names[i], (int64_t)an.dims[0], xyz,
                                              (int64_t)at.dims[0], tris, regs, &sf),
                   grp);
    if (!rc)
      rc = refused(io, wear_surface_set_motion(sf, vel, om, org), grp);
    free(xyz);
    free(tris);
    free(regs);
    arr_close(&an);
    arr_close(&at);
    arr_close(&ar);
    h5close(&s);
  }
  free_names(names, n);
  h5close(&g);
  return rc;
}

static int read_fields(Io *io, WearScene *scene) {
  hid_t g;
  WEAR_CALL(open_group(io, io->file, "fields", "/fields", 0, &g));
  if (g < 0)
    return WEAR_OK;
  char **names = NULL, obj[WEAR_NAME_MAX + 16];
  int n = 0;
  int rc = list_children(io, g, "/fields", &names, &n);
  for (int i = 0; !rc && i < n; i++) {
    Arr a = ARR_INIT;
    char *unit = NULL, *locname = NULL, *surface = NULL;
    int loc = -1;
    int64_t count = -1;
    WearField *f = NULL;
    snprintf(obj, sizeof obj, "/fields/%s", names[i]);
    if (strlen(names[i]) >= WEAR_NAME_MAX) {
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': field name %s is too long", io->path,
                      obj);
      break;
    }
    rc = arr_open(io, g, names[i], obj, H5T_FLOAT, 2, 2, 1, &a);
    if (!rc)
      rc = read_attr_string(io, a.d, "location", obj, 1, &locname);
    if (!rc)
      rc = read_attr_string(io, a.d, "unit", obj, 0, &unit);
    if (!rc)
      rc = read_attr_string(io, a.d, "surface", obj, 0, &surface);
    if (!rc && wear_location_from_name(locname, &loc) != WEAR_OK)
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has an unknown location '%s'",
                      io->path, obj, locname);
    if (!rc && (strlen(unit) >= sizeof f->unit || strlen(surface) >= WEAR_NAME_MAX))
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has a unit or surface name too long",
                      io->path, obj);
    if (!rc && (a.dims[1] < 1 || a.dims[1] > INT_MAX))
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has %llu components", io->path, obj,
                      (unsigned long long)a.dims[1]);
    if (!rc && loc == WEAR_LOC_SURFACE) {
      WearSurface *sf = NULL;
      if (wear_scene_surface(scene, surface, &sf) != WEAR_OK)
        rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s lives on surface '%s', which the "
                        "file does not hold", io->path, obj, surface);
    }
    if (!rc)
      rc = refused(io, wear_scene_entity_count(scene, loc,
                                               loc == WEAR_LOC_SURFACE ? surface : NULL, &count),
                   obj);
    if (!rc && (hsize_t)count != a.dims[0])
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                      "'%s': %s has %llu rows but the file holds %" PRId64 " %s entities",
                      io->path, obj, (unsigned long long)a.dims[0], count, locname);
    if (!rc)
      rc = refused(io, wear_scene_add_field(scene, names[i], unit, loc,
                                            (int)a.dims[1],
                                            loc == WEAR_LOC_SURFACE ? surface : NULL, &f),
                   obj);
    if (!rc && (f->count != count || (hsize_t)f->ncomp != a.dims[1] || (count > 0 && !f->data)))
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s does not match the field made for it",
                      io->path, obj);
    if (!rc)
      rc = arr_read(io, &a, obj, H5T_NATIVE_DOUBLE, f->data);
    free(unit);
    free(locname);
    free(surface);
    arr_close(&a);
  }
  free_names(names, n);
  h5close(&g);
  return rc;
}

static int read_series(Io *io, WearScene *scene) {
  hid_t g;
  WEAR_CALL(open_group(io, io->file, "series", "/series", 0, &g));
  if (g < 0)
    return WEAR_OK;
  char **names = NULL, obj[WEAR_NAME_MAX + 16];
  int n = 0;
  int rc = list_children(io, g, "/series", &names, &n);
  for (int i = 0; !rc && i < n; i++) {
    Arr a = ARR_INIT;
    char *columns = NULL;
    double *data = NULL;
    snprintf(obj, sizeof obj, "/series/%s", names[i]);
    if (strlen(names[i]) >= WEAR_NAME_MAX) {
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': series name %s is too long", io->path,
                      obj);
      break;
    }
    rc = arr_open(io, g, names[i], obj, H5T_FLOAT, 2, 2, 1, &a);
    if (!rc)
      rc = read_attr_string(io, a.d, "columns", obj, 1, &columns);
    if (!rc && (a.dims[1] < 1 || a.dims[1] > INT_MAX))
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has %llu columns", io->path, obj,
                      (unsigned long long)a.dims[1]);
    if (!rc)
      rc = arr_read_alloc(io, &a, obj, H5T_NATIVE_DOUBLE, sizeof *data, (void **)&data);
    /* a series exists once it has a row: an empty one in a file is simply not recreated */
    for (hsize_t r = 0; !rc && r < a.dims[0]; r++)
      rc = refused(io, wear_scene_series_append(scene, names[i], columns, (int)a.dims[1],
                                                data + r * a.dims[1]),
                   obj);
    free(data);
    free(columns);
    arr_close(&a);
  }
  free_names(names, n);
  h5close(&g);
  return rc;
}

static int read_material(Io *io, hid_t g, const char *name, WearScene *scene) {
  hid_t mg = -1, d = -1, t = -1;
  char grp[WEAR_NAME_MAX + 16], obj[WEAR_NAME_MAX + 4200];
  char *kind = NULL, *source = NULL, **keys = NULL;
  int nkeys = 0, rc;
  WearMaterial *m = NULL;
  snprintf(grp, sizeof grp, "/materials/%s", name);
  if (strlen(name) >= WEAR_NAME_MAX)
    return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': material name %s is too long", io->path,
                      grp);
  rc = open_group(io, g, name, grp, 1, &mg);
  if (!rc)
    rc = read_attr_string(io, mg, "kind", grp, 1, &kind);
  if (!rc)
    rc = read_attr_string(io, mg, "source", grp, 0, &source);
  if (!rc && strlen(source) >= sizeof m->source)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s source is too long", io->path, grp);
  if (!rc)
    rc = refused(io, wear_material_create(io->ctx, name, kind, &m), grp);
  if (!rc)
    wear_strlcpy(m->source, source, sizeof m->source);
  if (!rc)
    rc = list_children(io, mg, grp, &keys, &nkeys);
  for (int k = 0; !rc && k < nkeys; k++) {
    snprintf(obj, sizeof obj, "%s/%s", grp, keys[k]);
    int exists;
    rc = link_exists(io, mg, keys[k], obj, &exists);
    if (rc)
      break;
    if ((d = H5Dopen2(mg, keys[k], H5P_DEFAULT)) < 0 || (t = H5Dget_type(d)) < 0) {
      rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot open the dataset", obj);
      break;
    }
    if (H5Tget_class(t) == H5T_STRING) {
      char *text = NULL;
      rc = read_strings(io, d, 0, obj, NULL, NULL, &text);
      if (!rc)
        rc = refused(io, wear_material_set_string(m, keys[k], text), obj);
      free(text);
    } else {
      Arr a = ARR_INIT;
      char *unit = NULL;
      double *vals = NULL, none = 0.0;
      h5close(&d);
      rc = arr_open(io, mg, keys[k], obj, H5T_FLOAT, 0, 1, 1, &a);
      if (!rc && a.n > INT_MAX)
        rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is too long", io->path, obj);
      if (!rc)
        rc = read_attr_string(io, a.d, "unit", obj, 0, &unit);
      if (!rc)
        rc = arr_read_alloc(io, &a, obj, H5T_NATIVE_DOUBLE, sizeof *vals, (void **)&vals);
      if (!rc)
        rc = refused(io, wear_material_set(m, keys[k], unit, (int)a.n, vals ? vals : &none),
                     obj);
      free(vals);
      free(unit);
      arr_close(&a);
    }
    h5close(&t);
    h5close(&d);
  }
  if (!rc)
    rc = refused(io, wear_scene_add_material(scene, m), grp);
  h5close(&t);
  h5close(&d);
  h5close(&mg);
  wear_material_destroy(&m);
  free_names(keys, nkeys);
  free(kind);
  free(source);
  return rc;
}

static int read_materials(Io *io, WearScene *scene) {
  hid_t g;
  WEAR_CALL(open_group(io, io->file, "materials", "/materials", 0, &g));
  if (g < 0)
    return WEAR_OK;
  char **names = NULL;
  int n = 0;
  int rc = list_children(io, g, "/materials", &names, &n);
  for (int i = 0; !rc && i < n; i++)
    rc = read_material(io, g, names[i], scene);
  free_names(names, n);
  h5close(&g);
  return rc;
}

static int read_effects(Io *io, WearScene *scene, hid_t meta, int checkpoint) {
  hid_t eg, cg = -1, ei = -1;
  WEAR_CALL(open_group(io, meta, "effects", "/meta/effects", 0, &eg));
  if (eg < 0)
    return WEAR_OK;
  H5G_info_t info;
  int rc = WEAR_OK;
  memset(&info, 0, sizeof info);
  if (H5Gget_info(eg, &info) < 0)
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot read the group", "/meta/effects");
  else if (info.nlinks > MAX_CHILDREN)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': /meta/effects claims %llu members",
                    io->path, (unsigned long long)info.nlinks);
  if (!rc && checkpoint && info.nlinks > 0)
    rc = open_group(io, io->file, "checkpoint", "/checkpoint", 1, &cg);
  for (int i = 0; !rc && i < (int)info.nlinks; i++) {
    char name[16], obj[64], cobj[WEAR_NAME_MAX + 16];
    char *instance = NULL, *plugin = NULL, *params = NULL;
    double clock = 0.0;
    int64_t calls = 0;
    unsigned char *bytes = NULL;
    Arr a = ARR_INIT;
    WearEffect *e = NULL;
    snprintf(name, sizeof name, "%d", i);
    snprintf(obj, sizeof obj, "/meta/effects/%d", i);
    rc = open_group(io, eg, name, obj, 1, &ei);
    if (!rc)
      rc = read_attr_string(io, ei, "instance", obj, 1, &instance);
    if (!rc)
      rc = read_attr_string(io, ei, "plugin", obj, 1, &plugin);
    if (!rc)
      rc = read_attr_string(io, ei, "params", obj, 0, &params);
    if (!rc)
      rc = read_attr_numbers(io, ei, "clock", obj, 0, H5T_FLOAT, H5T_NATIVE_DOUBLE, 1, &clock);
    if (!rc)
      rc = read_attr_numbers(io, ei, "calls", obj, 0, H5T_INTEGER, H5T_NATIVE_INT64, 1, &calls);
    if (!rc && (strlen(instance) >= WEAR_NAME_MAX || strlen(plugin) >= WEAR_NAME_MAX))
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s instance or plugin name too long",
                      io->path, obj);
    if (!rc)
      rc = refused(io, wear_scene_add_effect(scene, instance, plugin, &e), obj);
    if (!rc && params[0])
      rc = refused(io, wear_effect_params_from_text(e, params), obj);
    if (!rc) {
      e->clock = clock;
      e->calls = calls;
    }
    if (!rc && checkpoint) {
      snprintf(cobj, sizeof cobj, "/checkpoint/%s", instance);
      if (!wear_io_name_ok(instance))
        rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s has an unusable instance name",
                        io->path, obj);
      if (!rc)
        rc = arr_open(io, cg, instance, cobj, H5T_INTEGER, 1, 1, 1, &a);
      if (!rc)
        rc = arr_read_alloc(io, &a, cobj, H5T_NATIVE_UCHAR, 1, (void **)&bytes);
      if (!rc)
        rc = refused(io, wear_scene_add_pending_state(scene, instance, clock, calls, bytes,
                                                      (size_t)a.n),
                     cobj);
    }
    free(bytes);
    arr_close(&a);
    free(instance);
    free(plugin);
    free(params);
    h5close(&ei);
  }
  h5close(&cg);
  h5close(&eg);
  return rc;
}

/* /meta must say format "libwear-1"; kind says whether effect states follow. */
static int read_meta_header(Io *io, hid_t *meta, int *checkpoint) {
  int exists;
  char *format = NULL, *kind = NULL;
  *meta = -1;
  WEAR_CALL(link_exists(io, io->file, "meta", "/meta", &exists));
  if (!exists)
    return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                      "'%s' is not a libwear file: it has no /meta group", io->path);
  WEAR_CALL(open_group(io, io->file, "meta", "/meta", 1, meta));
  int rc = read_attr_string(io, *meta, "format", "/meta", 0, &format);
  if (!rc && strcmp(format, WEAR_FILE_FORMAT) != 0)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                    "'%s' is not a libwear file: /meta format is '%s', expected '%s'", io->path,
                    format[0] ? format : "(missing)", WEAR_FILE_FORMAT);
  if (!rc)
    rc = read_attr_string(io, *meta, "kind", "/meta", 0, &kind);
  if (!rc) {
    if (!kind[0] || strcmp(kind, "output") == 0)
      *checkpoint = 0;
    else if (strcmp(kind, "checkpoint") == 0)
      *checkpoint = 1;
    else
      rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT,
                      "'%s': /meta kind is '%s', expected 'output' or 'checkpoint'", io->path,
                      kind);
  }
  free(format);
  free(kind);
  if (rc)
    h5close(meta);
  return rc;
}

static int read_all(Io *io, WearScene *scene, hid_t meta, int checkpoint) {
  char *text = NULL;
  int64_t steps = 0;
  int rc = read_attr_string(io, meta, "scene_text", "/meta", 0, &text);
  if (!rc && text[0])
    rc = wear_scene_set_text(scene, text);
  free(text);
  if (!rc)
    rc = read_attr_numbers(io, meta, "steps", "/meta", 0, H5T_INTEGER, H5T_NATIVE_INT64, 1,
                           &steps);
  if (!rc && steps < 0)
    rc = WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': /meta steps is negative", io->path);
  /* order matters: fields are sized from the mesh, the particles and the surfaces */
  if (!rc)
    rc = read_mesh(io, scene);
  if (!rc)
    rc = read_particles(io, scene);
  if (!rc)
    rc = read_surfaces(io, scene);
  if (!rc)
    rc = read_fields(io, scene);
  if (!rc)
    rc = read_series(io, scene);
  if (!rc)
    rc = read_materials(io, scene);
  if (!rc)
    rc = read_effects(io, scene, meta, checkpoint);
  if (!rc)
    rc = refused(io, wear_scene_set_step_count(scene, steps), "/meta steps");
  return rc;
}

int wear_scene_load(WearCtx *ctx, const char *path, WearScene **out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "out is NULL");
  *out = NULL;
  WEAR_CHECK(ctx, path && path[0], WEAR_ERR_ARGUMENT, "file path is NULL or empty");

  /* the plain checks first, so a missing or unreadable file is an I/O error, not a format one */
  struct stat st;
  if (stat(path, &st) != 0)
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
  if (S_ISDIR(st.st_mode))
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot open '%s': it is a directory", path);
  int fd = open(path, O_RDONLY);
  if (fd < 0)
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
  close(fd);

  Quiet q;
  quiet_begin(&q);
  Io io = {ctx, path, -1};
  WearScene *scene = NULL;
  hid_t meta = -1, fapl = -1;
  int rc = WEAR_OK, checkpoint = 0;
  htri_t is = H5Fis_hdf5(path);
  if (is <= 0) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_FORMAT, "'%s' is not an HDF5 file (no HDF5 signature)", path);
    goto done;
  }
  if ((fapl = strong_fapl()) < 0) {
    rc = H5_ERR(&io, WEAR_ERR_IO, "cannot prepare to read the file", "");
    goto done;
  }
  io.file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
  if (io.file < 0) {
    rc = H5_ERR(&io, WEAR_ERR_FORMAT, "cannot be opened as HDF5 (truncated or corrupt?)", "");
    goto done;
  }
  rc = read_meta_header(&io, &meta, &checkpoint);
  if (!rc)
    rc = wear_scene_create(ctx, &scene);
  if (!rc)
    rc = read_all(&io, scene, meta, checkpoint);
done:
  h5close(&meta);
  h5close(&fapl);
  if (io.file >= 0 && H5Fclose(io.file) < 0 && !rc)
    rc = H5_ERR(&io, WEAR_ERR_FORMAT, "cannot close the file", "");
  quiet_end(&q);
  if (rc) {
    wear_scene_destroy(&scene);
    return rc;
  }
  *out = scene;
  wear_ctx_ok(ctx);
  return WEAR_OK;
}

/* ---- /meta without the scene: wear_file_meta, wear_file_meta_effect ---------------------- */

/* Copy a string read from the file into a fixed buffer; longer than it fits is a format error,
 * not a silent truncation. */
static int copy_text(Io *io, const char *text, char *dst, size_t size, const char *what) {
  if (strlen(text) >= size)
    return WEAR_ERROR(io->ctx, WEAR_ERR_FORMAT, "'%s': %s is %zu characters, at most %zu",
                      io->path, what, strlen(text), size - 1);
  wear_strlcpy(dst, text, size);
  return WEAR_OK;
}

/* Open path read-only and its /meta (format checked, as wear_scene_load does); the caller
 * closes *meta and io->file, and ends q. */
static int meta_open(WearCtx *ctx, const char *path, Io *io, Quiet *q, hid_t *meta,
                     int *checkpoint) {
  *meta = -1;
  io->ctx = ctx;
  io->path = path;
  io->file = -1;
  quiet_begin(q); /* first: meta_close ends it on every path */
  struct stat st;
  if (stat(path, &st) != 0)
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
  if (S_ISDIR(st.st_mode))
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot open '%s': it is a directory", path);
  int fd = open(path, O_RDONLY);
  if (fd < 0)
    return WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
  close(fd);
  if (H5Fis_hdf5(path) <= 0)
    return WEAR_ERROR(ctx, WEAR_ERR_FORMAT, "'%s' is not an HDF5 file (no HDF5 signature)", path);
  hid_t fapl = strong_fapl();
  if (fapl < 0)
    return H5_ERR(io, WEAR_ERR_IO, "cannot prepare to read the file", "");
  io->file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
  h5close(&fapl);
  if (io->file < 0)
    return H5_ERR(io, WEAR_ERR_FORMAT, "cannot be opened as HDF5 (truncated or corrupt?)", "");
  return read_meta_header(io, meta, checkpoint);
}

static int meta_close(Io *io, hid_t *meta, const Quiet *q, int rc) {
  h5close(meta);
  if (io->file >= 0 && H5Fclose(io->file) < 0 && !rc)
    rc = H5_ERR(io, WEAR_ERR_FORMAT, "cannot close the file", "");
  io->file = -1;
  quiet_end(q);
  if (!rc)
    wear_ctx_ok(io->ctx);
  return rc;
}

int wear_file_meta(WearCtx *ctx, const char *path, WearFileMeta *out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "out is NULL");
  memset(out, 0, sizeof *out);
  WEAR_CHECK(ctx, path && path[0], WEAR_ERR_ARGUMENT, "file path is NULL or empty");
  Io io;
  Quiet q;
  hid_t meta = -1, eg = -1;
  int checkpoint = 0;
  char *text = NULL;
  int rc = meta_open(ctx, path, &io, &q, &meta, &checkpoint);
  /* read_meta_header checked format and kind: recorded as the file says */
  static const char *const keys[] = {"format", "wear_version", "hdf5_version"};
  char *const dst[] = {out->format, out->wear_version, out->hdf5_version};
  const size_t size[] = {sizeof out->format, sizeof out->wear_version,
                         sizeof out->hdf5_version};
  for (int i = 0; !rc && i < 3; i++) {
    char what[64];
    snprintf(what, sizeof what, "/meta %s", keys[i]);
    rc = read_attr_string(&io, meta, keys[i], "/meta", 0, &text);
    if (!rc)
      rc = copy_text(&io, text, dst[i], size[i], what);
    free(text);
    text = NULL;
  }
  if (!rc) {
    /* a file from before the kind was recorded is an output */
    rc = read_attr_string(&io, meta, "kind", "/meta", 0, &text);
    if (!rc)
      rc = copy_text(&io, text, out->kind, sizeof out->kind, "/meta kind");
    free(text);
  }
  if (!rc)
    rc = read_attr_numbers(&io, meta, "steps", "/meta", 0, H5T_INTEGER, H5T_NATIVE_INT64, 1,
                           &out->steps);
  if (!rc)
    rc = open_group(&io, meta, "effects", "/meta/effects", 0, &eg);
  if (!rc && eg >= 0) {
    H5G_info_t info;
    if (H5Gget_info(eg, &info) < 0)
      rc = H5_ERR(&io, WEAR_ERR_FORMAT, "cannot read the group", "/meta/effects");
    else if (info.nlinks > MAX_CHILDREN)
      rc = WEAR_ERROR(ctx, WEAR_ERR_FORMAT, "'%s': /meta/effects claims %llu members", path,
                      (unsigned long long)info.nlinks);
    else
      out->neffects = (int)info.nlinks;
  }
  h5close(&eg);
  rc = meta_close(&io, &meta, &q, rc);
  if (rc)
    memset(out, 0, sizeof *out);
  return rc;
}

int wear_file_meta_effect(WearCtx *ctx, const char *path, int index, WearFileEffectMeta *out) {
  if (!ctx)
    return WEAR_ERR_ARGUMENT;
  WEAR_CHECK(ctx, out, WEAR_ERR_ARGUMENT, "out is NULL");
  memset(out, 0, sizeof *out);
  WEAR_CHECK(ctx, path && path[0], WEAR_ERR_ARGUMENT, "file path is NULL or empty");
  Io io;
  Quiet q;
  hid_t meta = -1, eg = -1, ei = -1;
  int checkpoint = 0;
  char name[16], obj[64], *text = NULL;
  int rc = meta_open(ctx, path, &io, &q, &meta, &checkpoint);
  if (!rc)
    rc = open_group(&io, meta, "effects", "/meta/effects", 0, &eg);
  H5G_info_t info;
  memset(&info, 0, sizeof info);
  if (!rc && eg >= 0 && H5Gget_info(eg, &info) < 0)
    rc = H5_ERR(&io, WEAR_ERR_FORMAT, "cannot read the group", "/meta/effects");
  if (!rc && (index < 0 || (hsize_t)index >= info.nlinks))
    rc = WEAR_ERROR(ctx, WEAR_ERR_RANGE, "'%s': effect index %d is out of range: the file "
                    "records %llu effect(s)", path, index, (unsigned long long)info.nlinks);
  snprintf(name, sizeof name, "%d", index);
  snprintf(obj, sizeof obj, "/meta/effects/%d", index);
  if (!rc)
    rc = open_group(&io, eg, name, obj, 1, &ei);
  static const char *const keys[] = {"instance", "plugin", "plugin_version"};
  char *const dst[] = {out->instance, out->plugin, out->plugin_version};
  const size_t size[] = {sizeof out->instance, sizeof out->plugin, sizeof out->plugin_version};
  for (int i = 0; !rc && i < 3; i++) {
    char what[96];
    snprintf(what, sizeof what, "%s %s", obj, keys[i]);
    /* instance and plugin are always there; plugin_version only from files that record it */
    rc = read_attr_string(&io, ei, keys[i], obj, i < 2, &text);
    if (!rc)
      rc = copy_text(&io, text, dst[i], size[i], what);
    free(text);
    text = NULL;
  }
  h5close(&ei);
  h5close(&eg);
  rc = meta_close(&io, &meta, &q, rc);
  if (rc)
    memset(out, 0, sizeof *out);
  return rc;
}
