/* Replacing a scene surface in place (what a remesh of the tool does): the handle, name and
 * motion stay, the generation changes, fields on the surface are resized and zeroed with a new
 * generation (fields elsewhere are not touched), a refused geometry leaves everything as it
 * was, the from-mesh variant numbers the new boundary like wear_scene_surface_from_mesh, and a
 * checkpoint written after a replacement loads back with the new geometry. */
#include <unistd.h>

#include "check.h"
#include "wear/wear.h"

/* A unit tetrahedron surface scaled by s (4 nodes, 4 outward triangles). */
static const int64_t tet_tris[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
static void tet_nodes(double s, double *x) {
  const double u[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 12; i++)
    x[i] = s * u[i];
}

int main(void) {
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx) != WEAR_OK)
    return 1;
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  const double lo[3] = {0, 0, 0}, hi[3] = {0.02, 0.01, 0.01};
  const int n[3] = {2, 1, 1};
  WearMesh *m = NULL;
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &m));
  CHECK_OK(ctx, wear_scene_set_mesh(s, &m));

  double x[12];
  tet_nodes(0.01, x);
  WearSurface *tool = NULL;
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 4, x, 4, tet_tris, NULL, &tool));
  const double v[3] = {1.5, 0, 0}, w[3] = {0, 0, 2}, o[3] = {0.1, 0.2, 0.3};
  CHECK_OK(ctx, wear_surface_set_motion(tool, v, w, o));
  WearField *depth = NULL, *temp = NULL;
  CHECK_OK(ctx, wear_scene_add_field(s, "wear_depth", "m", WEAR_LOC_SURFACE, 1, "tool", &depth));
  CHECK_OK(ctx, wear_scene_add_field(s, "temperature", "K", WEAR_LOC_NODE, 1, NULL, &temp));
  for (int i = 0; i < 4; i++)
    wear_field_data(depth)[i] = 1e-6 * (i + 1);
  for (int64_t i = 0; i < wear_field_count(temp); i++)
    wear_field_data(temp)[i] = 300 + (double)i;
  const uint64_t g_surf = wear_surface_generation(tool), g_depth = wear_field_generation(depth),
                 g_temp = wear_field_generation(temp);

  /* 1. refusals leave the surface and its fields as they were */
  {
    double bad[12];
    tet_nodes(0.01, bad);
    bad[9] = bad[10] = bad[11] = 0; /* node 3 onto node 0: triangles 1 and 3 degenerate */
    CHECK_FAILS(ctx, wear_scene_replace_surface(s, "tool", 4, bad, 4, tet_tris, NULL, NULL),
                WEAR_ERR_MESH, "degenerate");
    CHECK_FAILS(ctx, wear_scene_replace_surface(s, "tol", 4, x, 4, tet_tris, NULL, NULL),
                WEAR_ERR_KEY, "no surface 'tol'");
    CHECK(wear_surface_generation(tool) == g_surf && wear_field_generation(depth) == g_depth);
    CHECK(wear_surface_tri_count(tool) == 4 && wear_field_data(depth)[3] == 4e-6);
  }
  /* 2. a finer geometry: 5 nodes, 6 triangles (the tet with one face split at its centroid) */
  {
    double y[15];
    tet_nodes(0.02, y);
    for (int k = 0; k < 3; k++)
      y[12 + k] = (y[3 + k] + y[6 + k] + y[9 + k]) / 3; /* centroid of face 1 2 3 */
    const int64_t tris[18] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 4, 2, 3, 4, 3, 1, 4};
    const int32_t reg[6] = {0, 1, 2, 3, 3, 3};
    WearSurface *same = NULL;
    CHECK_OK(ctx, wear_scene_replace_surface(s, "tool", 5, y, 6, tris, reg, &same));
    CHECK(same == tool); /* replaced in place: pointers held by effects stay valid */
    CHECK(strcmp(wear_surface_name(tool), "tool") == 0);
    CHECK(wear_surface_node_count(tool) == 5 && wear_surface_tri_count(tool) == 6);
    CHECK(wear_surface_generation(tool) != g_surf);
    CHECK(memcmp(wear_surface_nodes(tool), y, sizeof y) == 0);
    CHECK(wear_surface_tri_regions(tool)[5] == 3);
    double vv[3], ww[3], oo[3];
    CHECK_OK(ctx, wear_surface_get_motion(tool, vv, ww, oo));
    CHECK(memcmp(vv, v, sizeof v) == 0 && memcmp(ww, w, sizeof w) == 0 &&
          memcmp(oo, o, sizeof o) == 0);
    /* the surface field follows the triangle count, zeroed, with a new generation */
    CHECK(wear_field_count(depth) == 6 && wear_field_generation(depth) != g_depth);
    int zero = 1;
    for (int i = 0; i < 6; i++)
      zero = zero && wear_field_data(depth)[i] == 0;
    CHECK(zero);
    /* a mesh field is not touched */
    CHECK(wear_field_generation(temp) == g_temp && wear_field_data(temp)[1] == 301);
    /* area of the scaled tet: 3 right triangles (s^2/2) + the slanted face (sqrt(3)/2 s^2),
     * exact up to round-off */
    double a;
    CHECK_OK(ctx, wear_surface_area(tool, &a));
    CHECK_CLOSE(a, 0.02 * 0.02 * (1.5 + sqrt(3) / 2), 1e-18, "round-off of 6 triangle areas");
  }
  /* 3. same triangle count again: the field is still zeroed and re-generated */
  {
    wear_field_data(depth)[0] = 7;
    uint64_t g = wear_field_generation(depth);
    double y[12];
    tet_nodes(0.03, y);
    CHECK_OK(ctx, wear_scene_replace_surface(s, "tool", 4, y, 4, tet_tris, NULL, NULL));
    CHECK(wear_field_count(depth) == 4 && wear_field_generation(depth) != g);
    CHECK(wear_field_data(depth)[0] == 0);
  }
  /* 4. from the mesh: rebuilt from the boundary of a new (finer) mesh, as surface_from_mesh
   * would number it */
  {
    WearSurface *skin = NULL;
    CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "skin", "zmax, xmin", &skin));
    CHECK(wear_surface_tri_count(skin) == 2 * 2 + 2); /* 2 cells on zmax, 1 on xmin: 2 tris each */
    const int n2[3] = {4, 2, 2};
    CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n2, 1, &m));
    CHECK_OK(ctx, wear_scene_set_mesh(s, &m));
    CHECK_FAILS(ctx, wear_scene_replace_surface_from_mesh(s, "skin", "zmax, xmim", NULL),
                WEAR_ERR_KEY, "did you mean 'xmin'");
    CHECK(wear_surface_tri_count(skin) == 6);
    CHECK_OK(ctx, wear_scene_replace_surface_from_mesh(s, "skin", "zmax, xmin", NULL));
    CHECK(wear_surface_tri_count(skin) == 2 * 8 + 2 * 4);
    WearSurface *ref = NULL;
    CHECK_OK(ctx, wear_scene_surface_from_mesh(s, "skin_ref", "zmax, xmin", &ref));
    CHECK(wear_surface_node_count(ref) == wear_surface_node_count(skin));
    CHECK(memcmp(wear_surface_nodes(ref), wear_surface_nodes(skin),
                 24 * (size_t)wear_surface_node_count(ref)) == 0);
    CHECK(memcmp(wear_surface_tris(ref), wear_surface_tris(skin),
                 24 * (size_t)wear_surface_tri_count(ref)) == 0);
    CHECK(memcmp(wear_surface_tri_regions(ref), wear_surface_tri_regions(skin),
                 4 * (size_t)wear_surface_tri_count(ref)) == 0);
  }
  /* 5. a checkpoint after the replacements holds the new geometry and field sizes */
  {
    wear_field_data(depth)[2] = 2.5e-6;
    char path[] = "/tmp/wear_test_surface_replace_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    close(fd);
    char h5[64], xdmf[64];
    snprintf(h5, sizeof h5, "%s.h5", path);
    snprintf(xdmf, sizeof xdmf, "%s.xdmf", path);
    CHECK_OK(ctx, wear_scene_checkpoint(s, h5));
    WearScene *b = NULL;
    CHECK_OK(ctx, wear_scene_load(ctx, h5, &b));
    WearSurface *bt = NULL;
    WearField *bd = NULL;
    if (b) {
      CHECK_OK(ctx, wear_scene_surface(b, "tool", &bt));
      CHECK_OK(ctx, wear_scene_field(b, "wear_depth", &bd));
    }
    if (bt && bd) {
      CHECK(wear_surface_node_count(bt) == 4 && wear_surface_tri_count(bt) == 4);
      CHECK(memcmp(wear_surface_nodes(bt), wear_surface_nodes(tool), 12 * sizeof(double)) == 0);
      double vv[3], ww[3], oo[3];
      CHECK_OK(ctx, wear_surface_get_motion(bt, vv, ww, oo));
      CHECK(memcmp(vv, v, sizeof v) == 0 && memcmp(oo, o, sizeof o) == 0);
      CHECK(wear_field_count(bd) == 4 && wear_field_data(bd)[2] == 2.5e-6);
    }
    wear_scene_destroy(&b);
    unlink(h5);
    unlink(xdmf);
    unlink(path);
  }
  wear_scene_destroy(&s);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
