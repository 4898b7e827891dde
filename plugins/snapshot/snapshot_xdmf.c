/* The XDMF 3 index of a snapshot series: one Temporal collection whose members are Spatial
 * collections (one per snapshot, with its Time) holding a Polyvertex grid for the particles
 * and a Triangle grid per surface.  Each member's text is made once, when its file is written,
 * and kept (and checkpointed) by the effect, so rewriting the index never reopens old files.
 * DataItems reference "<file>.h5:/dataset" with the shapes snapshot_h5.c wrote. */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "snapshot.h"

/* Text escaped for an XML attribute value or element content. */
static void put_escaped(FILE *f, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
    case '&': fputs("&amp;", f); break;
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '"': fputs("&quot;", f); break;
    case '\'': fputs("&apos;", f); break;
    default: fputc(*s, f); break;
    }
  }
}

/* <DataItem> for "<h5base>:<path>"; d1 == 0 for a one-dimensional dataset. */
static void data_item(FILE *f, const char *h5base, const char *path, int64_t d0, int64_t d1,
                      const char *type, int precision) {
  fprintf(f, "          <DataItem Dimensions=\"%" PRId64, d0);
  if (d1 > 0)
    fprintf(f, " %" PRId64, d1);
  fprintf(f, "\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">", type, precision);
  put_escaped(f, h5base);
  fputc(':', f);
  put_escaped(f, path);
  fputs("</DataItem>\n", f);
}

static const char *attribute_type(int64_t ncomp) {
  switch (ncomp) {
  case 0:
  case 1: return "Scalar";
  case 3: return "Vector";
  case 6: return "Tensor6";
  case 9: return "Tensor";
  default: return "Matrix";
  }
}

static void attribute(FILE *f, const char *h5base, const char *name, const char *path,
                      int64_t n, int64_t ncomp, const char *type, int precision,
                      const char *center) {
  fputs("        <Attribute Name=\"", f);
  put_escaped(f, name);
  fprintf(f, "\" AttributeType=\"%s\" Center=\"%s\">\n", attribute_type(ncomp), center);
  data_item(f, h5base, path, n, ncomp, type, precision);
  fputs("        </Attribute>\n", f);
}

/* The fields at one location with one value per entity of the grid (count): a particle field
 * not yet resized to particles added since (the core resizes after each effect) stays in the
 * file but out of the grid, which ParaView would refuse whole. */
static void field_attributes(FILE *f, WearScene *scene, const char *h5base, const char *group,
                             int location, const char *surface, int64_t count,
                             const char *center) {
  char path[4 * WEAR_NAME_MAX];
  for (int i = 0; i < wear_scene_field_count(scene); i++) {
    WearField *fd = wear_scene_field_at(scene, i);
    if (wear_field_location(fd) != location || wear_field_count(fd) != count ||
        (surface && strcmp(wear_field_surface(fd), surface) != 0))
      continue;
    snprintf(path, sizeof path, "%s/fields/%s", group, wear_field_name(fd));
    attribute(f, h5base, wear_field_name(fd), path, wear_field_count(fd), wear_field_ncomp(fd),
              "Float", 8, center);
  }
}

static void particle_grid(FILE *f, WearScene *scene, const char *h5base) {
  WearParticles *p = wear_scene_particles(scene);
  int64_t n = wear_particles_count(p);
  if (n <= 0)
    return; /* ParaView refuses a grid without points */
  fputs("      <Grid Name=\"particles\" GridType=\"Uniform\">\n", f);
  fprintf(f, "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%" PRId64
             "\" NodesPerElement=\"1\">\n", n);
  data_item(f, h5base, "/particles/vertices", n, 0, "Int", 8);
  fputs("        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n", f);
  data_item(f, h5base, "/particles/position", n, 3, "Float", 8);
  fputs("        </Geometry>\n", f);
  static const char *const names[] = {"velocity", "omega", "force", "torque"};
  char path[64];
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    snprintf(path, sizeof path, "/particles/%s", names[i]);
    attribute(f, h5base, names[i], path, n, 3, "Float", 8, "Node");
  }
  attribute(f, h5base, "radius", "/particles/radius", n, 1, "Float", 8, "Node");
  attribute(f, h5base, "mass", "/particles/mass", n, 1, "Float", 8, "Node");
  attribute(f, h5base, "material", "/particles/material", n, 0, "Int", 4, "Node");
  attribute(f, h5base, "id", "/particles/id", n, 0, "Int", 8, "Node");
  field_attributes(f, scene, h5base, "/particles", WEAR_LOC_PARTICLE, NULL, n, "Node");
  fputs("      </Grid>\n", f);
}

static void surface_grid(FILE *f, WearScene *scene, WearSurface *s, const char *h5base) {
  const char *name = wear_surface_name(s);
  int64_t nn = wear_surface_node_count(s), nt = wear_surface_tri_count(s);
  if (nn <= 0 || nt <= 0)
    return;
  char path[4 * WEAR_NAME_MAX];
  fputs("      <Grid Name=\"", f);
  put_escaped(f, name);
  fputs("\" GridType=\"Uniform\">\n", f);
  fprintf(f, "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"%" PRId64
             "\" NodesPerElement=\"3\">\n", nt);
  snprintf(path, sizeof path, "/surfaces/%s/tris", name);
  data_item(f, h5base, path, nt, 3, "Int", 8);
  fputs("        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n", f);
  snprintf(path, sizeof path, "/surfaces/%s/nodes", name);
  data_item(f, h5base, path, nn, 3, "Float", 8);
  fputs("        </Geometry>\n", f);
  snprintf(path, sizeof path, "/surfaces/%s/tri_regions", name);
  attribute(f, h5base, "region", path, nt, 0, "Int", 4, "Cell");
  snprintf(path, sizeof path, "/surfaces/%s", name);
  field_attributes(f, scene, h5base, path, WEAR_LOC_SURFACE, name, nt, "Cell");
  fputs("      </Grid>\n", f);
}

char *snapshot_xdmf_grid(WearScene *scene, const char *h5base, int64_t index, double t) {
  char *text = NULL;
  size_t size = 0;
  FILE *f = open_memstream(&text, &size);
  if (!f)
    return NULL;
  fprintf(f, "    <Grid Name=\"snapshot_%06" PRId64 "\" GridType=\"Collection\" "
             "CollectionType=\"Spatial\">\n", index);
  /* %.17g: the time read back from the index is the double the file holds */
  fprintf(f, "      <Time Value=\"%.17g\"/>\n", t);
  particle_grid(f, scene, h5base);
  for (int i = 0; i < wear_scene_surface_count(scene); i++)
    surface_grid(f, scene, wear_scene_surface_at(scene, i), h5base);
  fputs("    </Grid>\n", f);
  if (fclose(f) != 0) {
    free(text);
    return NULL;
  }
  return text;
}

/* fsync the directory holding path so that a rename into it survives a crash. */
static int fsync_dir(const char *path) {
  char dir[4096];
  const char *slash = strrchr(path, '/');
  if (!slash)
    strcpy(dir, ".");
  else if (slash == path)
    strcpy(dir, "/");
  else if ((size_t)(slash - path) >= sizeof dir)
    return ENAMETOOLONG;
  else {
    memcpy(dir, path, (size_t)(slash - path));
    dir[slash - path] = '\0';
  }
  int fd = open(dir, O_RDONLY | O_DIRECTORY), err = 0;
  if (fd < 0)
    return errno;
  if (fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP && errno != EROFS)
    err = errno;
  close(fd);
  return err;
}

int snapshot_commit(WearEffect *e, const char *tmp, const char *path) {
  int fd = open(tmp, O_RDONLY | O_CLOEXEC), err = 0;
  if (fd < 0 || fsync(fd) != 0)
    err = errno;
  if (fd >= 0)
    close(fd);
  if (err) {
    unlink(tmp);
    return wear_effect_error(e, WEAR_ERR_IO, "cannot save '%s': fsync of '%s' failed: %s", path,
                             tmp, strerror(err));
  }
  if (rename(tmp, path) != 0) {
    err = errno;
    unlink(tmp);
    return wear_effect_error(e, WEAR_ERR_IO, "cannot rename '%s' onto '%s': %s", tmp, path,
                             strerror(err));
  }
  if ((err = fsync_dir(path)) != 0)
    return wear_effect_error(e, WEAR_ERR_IO, "'%s': cannot fsync its directory: %s", path,
                             strerror(err));
  return WEAR_OK;
}

int snapshot_write_index(WearEffect *e, const char *path, int64_t count,
                         char *const *grids) {
  int rc = wear_file_remove_stale_temporaries(wear_effect_ctx(e), path, NULL);
  if (rc)
    return rc;
  size_t len = strlen(path) + 32;
  char *tmp = malloc(len);
  if (!tmp)
    return wear_effect_error(e, WEAR_ERR_MEMORY, "no memory for a path");
  snprintf(tmp, len, "%s.tmp-%ld", path, (long)getpid());
  FILE *f = fopen(tmp, "w");
  if (!f) {
    rc = wear_effect_error(e, WEAR_ERR_IO, "cannot create '%s': %s", tmp, strerror(errno));
    free(tmp);
    return rc;
  }
  fputs("<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
        "  <Domain>\n"
        "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
        f);
  for (int64_t i = 0; i < count; i++)
    fputs(grids[i], f);
  fputs("    </Grid>\n  </Domain>\n</Xdmf>\n", f);
  int err = 0;
  if (fflush(f) != 0 || ferror(f))
    err = errno ? errno : EIO;
  if (fclose(f) != 0 && !err)
    err = errno ? errno : EIO;
  if (err) {
    unlink(tmp);
    rc = wear_effect_error(e, WEAR_ERR_IO, "cannot write '%s': %s", tmp, strerror(err));
  } else {
    rc = snapshot_commit(e, tmp, path);
  }
  free(tmp);
  return rc;
}
