/* XDMF 3 sidecar of a libwear HDF5 file, so ParaView (Xdmf3 reader) opens it: one Grid for the
 * tetrahedra with node and element fields, one for the boundary triangles with face fields, one
 * per surface with its fields, one Polyvertex grid for the particles.  Every DataItem points at
 * "<basename>.h5:/dataset" with exactly the shape io_hdf5.c wrote.  Written like the HDF5 file:
 * a temporary, fsync, rename. */
#include <errno.h>
#include <inttypes.h>
#include <unistd.h>

#include "internal.h"
#include "io_private.h"

typedef struct Xdmf {
  FILE *f;
  const char *h5base; /* basename of the HDF5 file, as DataItems reference it */
} Xdmf;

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

/* <DataItem> of a dataset: d1 = 0 for a one-dimensional one. */
static void data_item(Xdmf *x, const char *indent, const char *group, const char *name,
                      const char *leaf, int64_t d0, int64_t d1, const char *type, int precision) {
  FILE *f = x->f;
  fprintf(f, "%s<DataItem Dimensions=\"%" PRId64, indent, d0);
  if (d1 > 0)
    fprintf(f, " %" PRId64, d1);
  fprintf(f, "\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">", type, precision);
  put_escaped(f, x->h5base);
  fprintf(f, ":%s", group);
  if (name) {
    fputc('/', f);
    put_escaped(f, name);
  }
  if (leaf) {
    fputc('/', f);
    fputs(leaf, f);
  }
  fputs("</DataItem>\n", f);
}

static const char *attribute_type(int ncomp) {
  switch (ncomp) {
  case 1: return "Scalar";
  case 3: return "Vector";
  case 6: return "Tensor6";
  case 9: return "Tensor";
  default: return "Matrix";
  }
}

static void field_attribute(Xdmf *x, const WearField *f, const char *center) {
  fputs("      <Attribute Name=\"", x->f);
  put_escaped(x->f, f->name);
  fprintf(x->f, "\" AttributeType=\"%s\" Center=\"%s\">\n", attribute_type(f->ncomp), center);
  data_item(x, "        ", "/fields", f->name, NULL, f->count, f->ncomp, "Float", 8);
  fputs("      </Attribute>\n", x->f);
}

/* A named array beside the fields (regions, particle arrays). */
static void plain_attribute(Xdmf *x, const char *name, const char *group, const char *gname,
                            const char *leaf, int64_t n, int64_t ncomp, const char *type,
                            int precision, const char *center) {
  fprintf(x->f, "      <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"%s\">\n", name,
          attribute_type(ncomp > 0 ? (int)ncomp : 1), center);
  data_item(x, "        ", group, gname, leaf, n, ncomp, type, precision);
  fputs("      </Attribute>\n", x->f);
}

/* Fields at one location (and, for surface fields, on one surface) that have entities. */
static void fields_at(Xdmf *x, WearScene *scene, int location, const char *surface,
                      const char *center) {
  for (int i = 0; i < scene->nfields; i++) {
    const WearField *f = scene->fields[i];
    if (f->location != location || f->count <= 0)
      continue;
    if (location == WEAR_LOC_SURFACE && strcmp(f->surface, surface) != 0)
      continue;
    field_attribute(x, f, center);
  }
}

static void write_mesh_grids(Xdmf *x, WearScene *scene) {
  WearMesh *m = scene->mesh;
  FILE *f = x->f;
  int64_t nn = m->nnodes, nt = m->ntets, nf = m->ntris;
  if (nn <= 0)
    return;
  if (nt > 0 && (m->npt == 4 || m->npt == 10)) {
    fputs("    <Grid Name=\"mesh\" GridType=\"Uniform\">\n", f);
    fprintf(f, "      <Topology TopologyType=\"%s\" NumberOfElements=\"%" PRId64
               "\" NodesPerElement=\"%d\">\n",
            m->npt == 10 ? "Tetrahedron_10" : "Tetrahedron", nt, m->npt);
    data_item(x, "        ", "/mesh", NULL, "tets", nt, m->npt, "Int", 8);
    fputs("      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n", f);
    data_item(x, "        ", "/mesh", NULL, "nodes", nn, 3, "Float", 8);
    fputs("      </Geometry>\n", f);
    fields_at(x, scene, WEAR_LOC_NODE, NULL, "Node");
    fields_at(x, scene, WEAR_LOC_ELEMENT, NULL, "Cell");
    fputs("    </Grid>\n", f);
  }
  if (nf > 0) {
    fputs("    <Grid Name=\"boundary\" GridType=\"Uniform\">\n", f);
    fprintf(f, "      <Topology TopologyType=\"Triangle\" NumberOfElements=\"%" PRId64
               "\" NodesPerElement=\"3\">\n", nf);
    data_item(x, "        ", "/mesh", NULL, "tris", nf, 3, "Int", 8);
    fputs("      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n", f);
    data_item(x, "        ", "/mesh", NULL, "nodes", nn, 3, "Float", 8);
    fputs("      </Geometry>\n", f);
    plain_attribute(x, "region", "/mesh", NULL, "tri_regions", nf, 0, "Int", 4, "Cell");
    fields_at(x, scene, WEAR_LOC_FACE, NULL, "Cell");
    fputs("    </Grid>\n", f);
  }
}

static void write_surface_grid(Xdmf *x, WearScene *scene, const WearSurface *s) {
  FILE *f = x->f;
  if (s->nnodes <= 0 || s->ntris <= 0)
    return;
  fputs("    <Grid Name=\"", f);
  put_escaped(f, s->name);
  fputs("\" GridType=\"Uniform\">\n", f);
  fprintf(f, "      <Topology TopologyType=\"Triangle\" NumberOfElements=\"%" PRId64
             "\" NodesPerElement=\"3\">\n", s->ntris);
  data_item(x, "        ", "/surfaces", s->name, "tris", s->ntris, 3, "Int", 8);
  fputs("      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n", f);
  data_item(x, "        ", "/surfaces", s->name, "nodes", s->nnodes, 3, "Float", 8);
  fputs("      </Geometry>\n", f);
  plain_attribute(x, "region", "/surfaces", s->name, "tri_regions", s->ntris, 0, "Int", 4,
                  "Cell");
  fields_at(x, scene, WEAR_LOC_SURFACE, s->name, "Cell");
  fputs("    </Grid>\n", f);
}

static void write_particle_grid(Xdmf *x, WearScene *scene) {
  const WearParticles *p = &scene->particles;
  FILE *f = x->f;
  if (p->n <= 0)
    return;
  fputs("    <Grid Name=\"particles\" GridType=\"Uniform\">\n", f);
  /* one vertex cell per particle (/particles/vertices is 0..n-1) */
  fprintf(f, "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%" PRId64
             "\" NodesPerElement=\"1\">\n", p->n);
  data_item(x, "        ", "/particles", NULL, "vertices", p->n, 0, "Int", 8);
  fputs("      </Topology>\n", f);
  fputs("      <Geometry GeometryType=\"XYZ\">\n", f);
  data_item(x, "        ", "/particles", NULL, wear_particle_array_name(WEAR_P_POSITION), p->n,
            3, "Float", 8);
  fputs("      </Geometry>\n", f);
  for (int i = 0; i < WEAR_P_ARRAY_COUNT; i++) {
    if (i == WEAR_P_POSITION)
      continue;
    const char *name = wear_particle_array_name(i);
    plain_attribute(x, name, "/particles", NULL, name, p->n, wear_particle_array_ncomp(i),
                    "Float", 8, "Node");
  }
  plain_attribute(x, "material", "/particles", NULL, "material", p->n, 0, "Int", 4, "Node");
  plain_attribute(x, "id", "/particles", NULL, "id", p->n, 0, "Int", 8, "Node");
  fields_at(x, scene, WEAR_LOC_PARTICLE, NULL, "Node");
  fputs("    </Grid>\n", f);
}

int wear_xdmf_write(WearScene *scene, const char *h5path) {
  if (!scene)
    return WEAR_ERR_ARGUMENT;
  WearCtx *ctx = scene->ctx;
  WEAR_CHECK(ctx, h5path && h5path[0], WEAR_ERR_ARGUMENT, "file path is NULL or empty");
  size_t len = strlen(h5path);
  int has_h5 = len > 3 && strcmp(h5path + len - 3, ".h5") == 0;
  char *path = malloc(len + 8), *tmp = malloc(len + 40);
  if (!path || !tmp) {
    free(path);
    free(tmp);
    return WEAR_ERROR(ctx, WEAR_ERR_MEMORY, "no memory for a path");
  }
  memcpy(path, h5path, has_h5 ? len - 3 : len);
  strcpy(path + (has_h5 ? len - 3 : len), ".xdmf");
  snprintf(tmp, len + 40, "%s.tmp-%ld", path, (long)getpid());
  const char *slash = strrchr(h5path, '/');

  int rc = wear_file_remove_stale_temporaries(ctx, path, NULL);
  if (rc) {
    free(path);
    free(tmp);
    return rc;
  }
  Xdmf x = {fopen(tmp, "w"), slash ? slash + 1 : h5path};
  if (!x.f) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot create '%s': %s", tmp, strerror(errno));
    goto done;
  }
  fputs("<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
        "  <Domain>\n", x.f);
  if (scene->mesh)
    write_mesh_grids(&x, scene);
  for (int i = 0; i < scene->nsurfaces; i++)
    write_surface_grid(&x, scene, scene->surfaces[i]);
  write_particle_grid(&x, scene);
  fprintf(x.f, "    <Information Name=\"steps\" Value=\"%" PRId64 "\"/>\n", scene->steps);
  fputs("  </Domain>\n</Xdmf>\n", x.f);
  int err = 0;
  if (fflush(x.f) != 0 || ferror(x.f))
    err = errno ? errno : EIO;
  if (!err && fsync(fileno(x.f)) != 0)
    err = errno;
  if (fclose(x.f) != 0 && !err)
    err = errno ? errno : EIO;
  if (err) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot write '%s': %s", tmp, strerror(err));
    unlink(tmp);
    goto done;
  }
  if (rename(tmp, path) != 0) {
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "cannot rename '%s' onto '%s': %s", tmp, path,
                    strerror(errno));
    unlink(tmp);
    goto done;
  }
  if ((err = wear_io_fsync_dir(path)) != 0)
    rc = WEAR_ERROR(ctx, WEAR_ERR_IO, "'%s': cannot fsync its directory: %s", path,
                    strerror(err));
done:
  free(path);
  free(tmp);
  return rc;
}
