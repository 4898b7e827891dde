/* Import of a user's tool: small hand-written cubes (20 mm, read with scale 0.001) in ASCII
 * and binary STL, OBJ with quads, a flipped face and a duplicated vertex, and PLY turned
 * inside out are repaired into the 8 cm^3 cube; a gap below the weld distance is closed; a cube
 * with a face missing, two cubes sharing an edge and two overlapping cubes are refused with
 * what is wrong and where. */
#include <unistd.h>

#include "geometry_test.h"

static char dir[256];

static const double A = 20; /* mm */
static const int QUADS[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}; /* outward */

static void corner(int i, double off, double p[3]) {
  p[0] = (i & 1 ? A : 0) + off;
  p[1] = (i & 2 ? A : 0) + off;
  p[2] = (i & 4 ? A : 0) + off;
}

static const char *path_of(const char *name) {
  static char p[512];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  return p;
}

/* ASCII STL of cubes shifted by off[k]; skip_face: a quad left out (-1 none); nudge: moves one
 * occurrence of corner 7 by that much in x (a tiny gap). */
static void write_stl(const char *name, int ncubes, const double *off, int skip_face,
                      double nudge) {
  FILE *f = fopen(path_of(name), "w");
  fprintf(f, "solid cube\n");
  int nudged = 0;
  for (int c = 0; c < ncubes; c++)
    for (int q = 0; q < 6; q++) {
      if (q == skip_face)
        continue;
      for (int t = 0; t < 2; t++) {
        int v[3] = {QUADS[q][0], QUADS[q][1 + t], QUADS[q][2 + t]};
        fprintf(f, " facet normal 0 0 0\n  outer loop\n");
        for (int k = 0; k < 3; k++) {
          double p[3];
          corner(v[k], off[c], p);
          if (v[k] == 7 && !nudged && nudge != 0) {
            p[0] += nudge;
            nudged = 1;
          }
          fprintf(f, "   vertex %.9g %.9g %.9g\n", p[0], p[1], p[2]);
        }
        fprintf(f, "  endloop\n endfacet\n");
      }
    }
  fprintf(f, "endsolid cube\n");
  fclose(f);
}

static void write_binary_stl(const char *name) {
  FILE *f = fopen(path_of(name), "wb");
  char header[80];
  memset(header, 0, sizeof header);
  snprintf(header, sizeof header, "binary cube for libwear's import test");
  fwrite(header, 1, 80, f);
  uint32_t n = 12;
  fwrite(&n, 4, 1, f);
  for (int q = 0; q < 6; q++)
    for (int t = 0; t < 2; t++) {
      int v[3] = {QUADS[q][0], QUADS[q][1 + t], QUADS[q][2 + t]};
      float rec[12] = {0};
      for (int k = 0; k < 3; k++) {
        double p[3];
        corner(v[k], 0, p);
        for (int d = 0; d < 3; d++)
          rec[3 + 3 * k + d] = (float)p[d];
      }
      uint16_t attr = 0;
      fwrite(rec, 4, 12, f);
      fwrite(&attr, 2, 1, f);
    }
  fclose(f);
}

/* OBJ with quads; face 1 written reversed; vertex 9 duplicates vertex 1 (1-based) */
static void write_obj(const char *name) {
  FILE *f = fopen(path_of(name), "w");
  fprintf(f, "# cube with a flipped quad and a duplicated vertex\n");
  for (int i = 0; i < 8; i++) {
    double p[3];
    corner(i, 0, p);
    fprintf(f, "v %g %g %g\n", p[0], p[1], p[2]);
  }
  fprintf(f, "v 0 0 0\n");
  for (int q = 0; q < 6; q++) {
    int v[4];
    for (int k = 0; k < 4; k++)
      v[k] = QUADS[q][q == 1 ? 3 - k : k] + 1;
    if (q == 2)
      v[0] = 9; /* the duplicate of vertex 1 */
    fprintf(f, "f %d %d %d %d\n", v[0], v[1], v[2], v[3]);
  }
  fclose(f);
}

/* PLY, every face reversed (the cube inside out) */
static void write_ply(const char *name) {
  FILE *f = fopen(path_of(name), "w");
  fprintf(f, "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
             "property float z\nelement face 6\nproperty list uchar int vertex_indices\n"
             "end_header\n");
  for (int i = 0; i < 8; i++) {
    double p[3];
    corner(i, 0, p);
    fprintf(f, "%g %g %g\n", p[0], p[1], p[2]);
  }
  for (int q = 0; q < 6; q++)
    fprintf(f, "4 %d %d %d %d\n", QUADS[q][3], QUADS[q][2], QUADS[q][1], QUADS[q][0]);
  fclose(f);
}

static WearScene *import(WearCtx *ctx, const char *name, int tets, int *rc) {
  WearEffect *e = NULL;
  WearScene *s = test_scene(ctx, "file", &e);
  wear_effect_set_string(e, "path", path_of(name));
  wear_effect_set_real(e, "scale", 0.001);
  wear_effect_set_bool(e, "tetrahedralise", tets);
  wear_effect_set_real(e, "target_edge", 0.006);
  *rc = wear_scene_setup(s);
  return s;
}

static const double VOL = 8e-6; /* (20 mm)^3 in m^3 */

static void expect_cube(WearCtx *ctx, const char *name, double tol, const char *why) {
  int rc;
  WearScene *s = import(ctx, name, 0, &rc);
  CHECK_OK(ctx, rc);
  WearSurface *sf = NULL;
  if (rc == WEAR_OK && wear_scene_surface(s, "tool", &sf) == WEAR_OK) {
    CHECK_CLOSE(test_surface_volume(sf), VOL, tol, why);
    CHECK_CLOSE(test_surface_area(sf, 0), 6 * 4e-4, 6 * 4e-4 * tol / VOL, why);
  } else {
    fprintf(stderr, "  reading %s\n", name);
  }
  wear_scene_destroy(&s);
}

static void expect_refusal(WearCtx *ctx, const char *name, const char *text) {
  int rc;
  WearScene *s = import(ctx, name, 0, &rc);
  CHECK(rc == WEAR_ERR_MESH);
  const char *msg = wear_ctx_last_error(ctx);
  printf("%s: %s\n", name, msg);
  if (!strstr(msg, text)) {
    fprintf(stderr, "message for %s lacks '%s'\n", name, text);
    check_failures++;
  }
  wear_scene_destroy(&s);
}

int main(void) {
  const char *tmp = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/wear-geometry-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 1;
  }
  WearCtx *ctx = test_ctx();
  const double zero[2] = {0, 0};
  write_stl("cube.stl", 1, zero, -1, 0);
  write_binary_stl("cube_binary.stl");
  write_obj("cube.obj");
  write_ply("cube.ply");
  write_stl("cube_gap.stl", 1, zero, -1, 1e-5); /* 1e-8 m, below 1e-6 of the 35 mm diagonal */
  write_stl("cube_open.stl", 1, zero, 1, 0);    /* the top face (z = 20 mm) missing */
  const double touching[2] = {0, 20};           /* corner to corner: cube 2 shares vertex 7 */
  write_stl("cubes_vertex.stl", 2, touching, -1, 0);
  const double overlap[2] = {0, 10};
  write_stl("cubes_overlap.stl", 2, overlap, -1, 0);
  /* the 20 mm corners are exact in binary32 and decimal, so the repaired cubes are exact up to
   * the divergence theorem's round-off */
  expect_cube(ctx, "cube.stl", 1e-18, "exact corners");
  expect_cube(ctx, "cube_binary.stl", 1e-18, "exact corners");
  expect_cube(ctx, "cube.obj", 1e-18, "quads split, face turned, duplicate merged");
  expect_cube(ctx, "cube.ply", 1e-18, "turned outward");
  /* one corner 1e-8 m off: the volume moves by at most 1e-8 m x a face (4e-4 m^2) */
  expect_cube(ctx, "cube_gap.stl", 1e-8 * 4e-4, "the welded corner moved by the gap");
  expect_refusal(ctx, "cube_open.stl", "open: 1 boundary loop(s) of 4 edges, total length 0.08 m");
  expect_refusal(ctx, "cube_open.stl", "around (0.01, 0.01, 0.02) m");
  expect_refusal(ctx, "cubes_vertex.stl", "not manifold");
  expect_refusal(ctx, "cubes_overlap.stl", "intersects itself");
  /* a missing file: an argument error naming it */
  {
    int rc;
    WearScene *s = import(ctx, "nothing.stl", 0, &rc);
    CHECK(rc == WEAR_ERR_ARGUMENT && strstr(wear_ctx_last_error(ctx), "nothing.stl"));
    wear_scene_destroy(&s);
  }
  /* the imported cube tetrahedralised: flat faces, protected edges, so the volume is exact up
   * to round-off (1e-12 relative) */
  {
    int rc;
    WearScene *s = import(ctx, "cube.stl", 1, &rc);
    CHECK_OK(ctx, rc);
    WearMesh *m = wear_scene_mesh(s);
    if (rc == WEAR_OK && m) {
      double v = 0;
      CHECK_OK(ctx, wear_mesh_volume(m, &v));
      CHECK_CLOSE(v, VOL, 1e-12 * VOL, "flat faces, protected edges");
      CHECK_CLOSE(test_region_area(m, "surface"), 6 * 4e-4, 1e-12 * 6 * 4e-4, "same");
      printf("cube: %lld tets\n", (long long)wear_mesh_tet_count(m));
    }
    wear_scene_destroy(&s);
  }
  const char *names[] = {"cube.stl", "cube_binary.stl", "cube.obj", "cube.ply", "cube_gap.stl",
                         "cube_open.stl", "cubes_vertex.stl", "cubes_overlap.stl"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    unlink(path_of(names[i]));
  rmdir(dir);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
