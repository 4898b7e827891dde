/* Particles (structure of arrays), rigid surfaces and scene fields through the public API. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "internal.h" /* p->cap, to see when the store grows */
#include "wear/wear.h"

#define NP 1000
#define RHO 7850.0

static void test_particle_tables(void) {
  static const char *names[] = {"position", "velocity", "omega", "force",
                                "torque",   "radius",   "mass"};
  static const char *units[] = {"m", "m/s", "rad/s", "N", "N m", "m", "kg"};
  static const int ncomp[] = {3, 3, 3, 3, 3, 1, 1};
  for (int k = 0; k < WEAR_P_ARRAY_COUNT; k++) {
    CHECK(wear_particle_array_name(k) && strcmp(wear_particle_array_name(k), names[k]) == 0);
    CHECK(wear_particle_array_unit(k) && strcmp(wear_particle_array_unit(k), units[k]) == 0);
    CHECK(wear_particle_array_ncomp(k) == ncomp[k]);
  }
  CHECK(wear_particle_array_ncomp(WEAR_P_ARRAY_COUNT) == 0);
  CHECK(wear_particle_array_name(-1) == NULL);
}

static void test_particles(WearCtx *ctx) {
  WearScene *scene = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &scene));
  if (!scene)
    return;
  WearParticles *p = wear_scene_particles(scene);
  CHECK(p != NULL);
  if (!p) {
    wear_scene_destroy(&scene);
    return;
  }
  CHECK(wear_particles_count(p) == 0);
  CHECK(wear_scene_particles(scene) == p);

  double *xyz = malloc(NP * 3 * sizeof *xyz);
  double *rad = malloc(NP * sizeof *rad);
  int32_t *mat = malloc(NP * sizeof *mat);
  uint8_t *flags = calloc(NP, 1);
  if (!xyz || !rad || !mat || !flags) {
    CHECK(!"out of memory");
    goto out;
  }
  for (int i = 0; i < NP; i++) {
    xyz[3 * i + 0] = 0.01 * (i % 10);
    xyz[3 * i + 1] = 0.01 * ((i / 10) % 10);
    xyz[3 * i + 2] = 0.01 * (i / 100);
    rad[i] = 1e-3 * (1 + i % 7);
    mat[i] = i % 3;
  }

  uint64_t g0 = wear_particles_generation(p);
  CHECK_OK(ctx, wear_particles_add(p, NP, xyz, rad, mat, RHO));
  CHECK(wear_particles_count(p) == NP);
  CHECK(wear_particles_generation(p) != g0); /* grew from nothing */

  double *pos = wear_particles_array(p, WEAR_P_POSITION);
  double *r = wear_particles_array(p, WEAR_P_RADIUS);
  double *m = wear_particles_array(p, WEAR_P_MASS);
  int64_t *ids = wear_particles_ids(p);
  int32_t *pm = wear_particles_material(p);
  CHECK(pos && r && m && ids && pm);
  CHECK(wear_particles_array(p, WEAR_P_ARRAY_COUNT) == NULL);
  if (!pos || !r || !m || !ids || !pm)
    goto out;
  int mass_bad = 0, ids_bad = 0, zero_bad = 0, copy_bad = 0;
  for (int i = 0; i < NP; i++) {
    /* Reference in long double: the library's 6 roundings stay within 6 * 2^-53 < 1e-15. */
    long double rl = rad[i];
    long double ref = (long double)RHO * 4.0L / 3.0L * (long double)M_PI * rl * rl * rl;
    if (!(fabsl(m[i] - ref) <= 1e-15L * ref))
      mass_bad++;
    if (ids[i] != i)
      ids_bad++;
    if (pos[3 * i] != xyz[3 * i] || pos[3 * i + 2] != xyz[3 * i + 2] || r[i] != rad[i] ||
        pm[i] != mat[i])
      copy_bad++;
    for (int k = WEAR_P_VELOCITY; k <= WEAR_P_TORQUE; k++)
      for (int c = 0; c < 3; c++)
        if (wear_particles_array(p, k)[3 * i + c] != 0.0)
          zero_bad++;
  }
  CHECK(mass_bad == 0);
  CHECK(ids_bad == 0);
  CHECK(copy_bad == 0);
  CHECK(zero_bad == 0);

  /* Refused input: the message names key, value, range and unit; the store is unchanged. */
  int64_t n0 = wear_particles_count(p);
  uint64_t gen0 = wear_particles_generation(p);
  int64_t next0 = p->next_id;
  double bad_r[5] = {1e-3, 1e-3, 1e-3, -1.0, 1e-3};
  double bad_xyz[15] = {0};
  CHECK_FAILS(ctx, wear_particles_add(p, 5, bad_xyz, bad_r, NULL, RHO), WEAR_ERR_RANGE,
              "particle 3: radius = -1 m");
  CHECK(strstr(wear_ctx_last_error(ctx), "> 0 m") != NULL);
  bad_r[3] = INFINITY;
  CHECK_FAILS(ctx, wear_particles_add(p, 5, bad_xyz, bad_r, NULL, RHO), WEAR_ERR_RANGE,
              "radius = inf m");
  bad_r[3] = 0.0;
  CHECK_FAILS(ctx, wear_particles_add(p, 5, bad_xyz, bad_r, NULL, RHO), WEAR_ERR_RANGE,
              "particle 3: radius = 0 m");
  bad_r[3] = 1e-3;
  CHECK_FAILS(ctx, wear_particles_add(p, 5, bad_xyz, bad_r, NULL, -5.0), WEAR_ERR_RANGE,
              "density = -5 kg/m^3");
  CHECK(strstr(wear_ctx_last_error(ctx), "> 0 kg/m^3") != NULL);
  CHECK_FAILS(ctx, wear_particles_add(p, 5, bad_xyz, bad_r, NULL, NAN), WEAR_ERR_RANGE,
              "density = nan kg/m^3");
  bad_xyz[3 * 2 + 1] = NAN;
  CHECK_FAILS(ctx, wear_particles_add(p, 5, bad_xyz, bad_r, NULL, RHO), WEAR_ERR_RANGE,
              "particle 2: position[1] = nan m");
  CHECK(strstr(wear_ctx_last_error(ctx), "finite") != NULL);
  CHECK_FAILS(ctx, wear_particles_add(p, -1, bad_xyz, bad_r, NULL, RHO), WEAR_ERR_ARGUMENT,
              "n = -1");
  CHECK_FAILS(ctx, wear_particles_add(p, 2, NULL, bad_r, NULL, RHO), WEAR_ERR_ARGUMENT, "NULL");
  CHECK(wear_particles_count(p) == n0);
  CHECK(wear_particles_generation(p) == gen0);
  CHECK(p->next_id == next0);
  CHECK(wear_particles_array(p, WEAR_P_POSITION) == pos);
  CHECK_OK(ctx, wear_particles_add(p, 0, NULL, NULL, NULL, RHO)); /* nothing to add */
  CHECK(wear_particles_count(p) == n0);

  /* Remove every third particle: the rest keep their ids, data and order. */
  for (int i = 0; i < NP; i++)
    flags[i] = (uint8_t)(i % 3 == 0);
  uint64_t gen1 = wear_particles_generation(p);
  CHECK_OK(ctx, wear_particles_remove(p, flags));
  CHECK(wear_particles_count(p) == NP - 334);
  CHECK(wear_particles_generation(p) != gen1);
  ids = wear_particles_ids(p);
  r = wear_particles_array(p, WEAR_P_RADIUS);
  m = wear_particles_array(p, WEAR_P_MASS);
  pos = wear_particles_array(p, WEAR_P_POSITION);
  pm = wear_particles_material(p);
  int stable_bad = 0;
  for (int64_t j = 0, i = 0; i < NP; i++) {
    if (i % 3 == 0)
      continue;
    if (ids[j] != i || r[j] != rad[i] || pos[3 * j + 1] != xyz[3 * i + 1] || pm[j] != mat[i] ||
        m[j] != RHO * (4.0 / 3.0) * M_PI * rad[i] * rad[i] * rad[i])
      stable_bad++;
    j++;
  }
  CHECK(stable_bad == 0);

  /* New particles get fresh ids, never reused ones; growth changes the generation. */
  int64_t cap = p->cap, n1 = wear_particles_count(p);
  int grew = 0, gen_bad = 0;
  for (int k = 0; k < 2000 && !grew; k++) {
    uint64_t before = wear_particles_generation(p);
    CHECK_OK(ctx, wear_particles_add(p, 1, xyz, rad, NULL, RHO));
    if (p->cap != cap) {
      grew = 1;
      if (wear_particles_generation(p) == before)
        gen_bad++;
    }
  }
  CHECK(grew);
  CHECK(gen_bad == 0);
  int64_t n2 = wear_particles_count(p);
  ids = wear_particles_ids(p);
  int unique_bad = 0;
  for (int64_t j = n1; j < n2; j++)
    if (ids[j] != NP + (j - n1))
      unique_bad++;
  for (int64_t j = 1; j < n2; j++)
    if (ids[j] <= ids[j - 1]) /* increasing, hence unique */
      unique_bad++;
  CHECK(unique_bad == 0);
  uint64_t gen2 = wear_particles_generation(p);
  CHECK_OK(ctx, wear_particles_reserve(p, p->cap)); /* no growth, no new generation */
  CHECK(wear_particles_generation(p) == gen2);
  CHECK_OK(ctx, wear_particles_reserve(p, p->cap + 1));
  CHECK(wear_particles_generation(p) != gen2);
  CHECK(wear_particles_count(p) == n2);

  /* Remove with nothing flagged keeps everything. */
  uint8_t *keep = calloc((size_t)n2, 1);
  CHECK(keep != NULL);
  if (keep) {
    uint64_t gen3 = wear_particles_generation(p);
    CHECK_OK(ctx, wear_particles_remove(p, keep));
    CHECK(wear_particles_count(p) == n2);
    CHECK(wear_particles_generation(p) == gen3);
    free(keep);
  }
out:
  free(xyz);
  free(rad);
  free(mat);
  free(flags);
  wear_scene_destroy(&scene);
  CHECK(scene == NULL);
}

/* Unit cube: 8 corners, 12 triangles with outward normals. */
static const double cube_xyz[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                    0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
static const int64_t cube_tris[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                      1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};

static void test_surfaces(WearCtx *ctx) {
  WearScene *scene = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &scene));
  if (!scene)
    return;
  WearSurface *s = NULL;
  CHECK_OK(ctx, wear_scene_add_surface(scene, "cube", 8, cube_xyz, 12, cube_tris, NULL, &s));
  CHECK(s != NULL);
  if (!s) {
    wear_scene_destroy(&scene);
    return;
  }
  WearSurface *again = NULL;
  CHECK_OK(ctx, wear_scene_surface(scene, "cube", &again));
  CHECK(again == s);
  CHECK(strcmp(wear_surface_name(s), "cube") == 0);
  CHECK(wear_surface_node_count(s) == 8);
  CHECK(wear_surface_tri_count(s) == 12);
  CHECK(wear_surface_nodes(s) != cube_xyz); /* copied */
  CHECK(memcmp(wear_surface_nodes(s), cube_xyz, sizeof cube_xyz) == 0);
  CHECK(memcmp(wear_surface_tris(s), cube_tris, sizeof cube_tris) == 0);
  CHECK(wear_surface_tri_regions(s)[11] == 0);
  CHECK(wear_surface_generation(s) != 0);
  double area = 0;
  CHECK_OK(ctx, wear_surface_area(s, &area));
  CHECK_CLOSE(area, 6.0, 1e-14, "12 half-unit triangles: exact in binary");

  double v[3], w[3], o[3], x[24];
  CHECK_OK(ctx, wear_surface_get_motion(s, v, w, o));
  CHECK(v[0] == 0 && w[1] == 0 && o[2] == 0); /* at rest by default */

  /* Translation: X + v t exactly. */
  const double vel[3] = {0.25, -1.5, 3.0}, zero[3] = {0, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(s, vel, zero, zero));
  CHECK_OK(ctx, wear_surface_positions(s, 0.75, x));
  int trans_bad = 0;
  for (int i = 0; i < 24; i++)
    if (x[i] != cube_xyz[i] + vel[i % 3] * 0.75)
      trans_bad++;
  CHECK(trans_bad == 0);

  /* A quarter turn about z maps node 1 (1,0,0) to (0,1,0). */
  const double wz[3] = {0, 0, M_PI / 2};
  CHECK_OK(ctx, wear_surface_set_motion(s, zero, wz, zero));
  CHECK_OK(ctx, wear_surface_positions(s, 1.0, x));
  CHECK_CLOSE(x[3], 0.0, 1e-15, "cos(pi/2) rounds to 6e-17");
  CHECK_CLOSE(x[4], 1.0, 1e-15, "sin(pi/2) in double");
  CHECK_CLOSE(x[5], 0.0, 1e-15, "no z motion");
  CHECK_CLOSE(x[0], 0.0, 1e-15, "node 0 on the axis");

  /* A general motion is rigid: every pairwise distance is kept. */
  const double vg[3] = {0.1, 0.2, -0.3}, wg[3] = {0.3, -0.7, 1.1}, og[3] = {0.5, 0.2, -0.1};
  CHECK_OK(ctx, wear_surface_set_motion(s, vg, wg, og));
  CHECK_OK(ctx, wear_surface_get_motion(s, v, w, o));
  CHECK(memcmp(v, vg, sizeof v) == 0 && memcmp(w, wg, sizeof w) == 0 &&
        memcmp(o, og, sizeof o) == 0);
  CHECK_OK(ctx, wear_surface_positions(s, 2.7, x));
  double worst = 0;
  for (int i = 0; i < 8; i++)
    for (int j = i + 1; j < 8; j++) {
      double d0 = 0, d1 = 0;
      for (int c = 0; c < 3; c++) {
        double a = cube_xyz[3 * i + c] - cube_xyz[3 * j + c], b = x[3 * i + c] - x[3 * j + c];
        d0 += a * a;
        d1 += b * b;
      }
      worst = fmax(worst, fabs(sqrt(d1) - sqrt(d0)));
    }
  CHECK_CLOSE(worst, 0.0, 1e-12, "rotation is orthogonal up to round-off");
  double c0[3] = {0};
  CHECK_OK(ctx, wear_surface_positions(s, 0.0, x)); /* t = 0: the reference */
  for (int i = 0; i < 24; i++)
    c0[i % 3] = fmax(c0[i % 3], fabs(x[i] - cube_xyz[i]));
  CHECK_CLOSE(c0[0] + c0[1] + c0[2], 0.0, 1e-15, "identity at t = 0 up to origin round trip");

  /* Non-finite motion is refused and the previous motion kept. */
  const double bad[3] = {0, NAN, 0};
  CHECK(wear_surface_set_motion(s, bad, zero, zero) == WEAR_ERR_RANGE);
  CHECK(wear_surface_set_motion(s, zero, zero, (const double[3]){INFINITY, 0, 0}) ==
        WEAR_ERR_RANGE);
  CHECK_OK(ctx, wear_surface_get_motion(s, v, w, o));
  CHECK(memcmp(v, vg, sizeof v) == 0 && memcmp(o, og, sizeof o) == 0);
  CHECK(wear_surface_positions(s, 0.0, NULL) == WEAR_ERR_ARGUMENT);

  /* Degenerate triangle 3 (collinear corners, and a sliver thinner than 1e-14). */
  double flat[24];
  memcpy(flat, cube_xyz, sizeof flat);
  int64_t tris[36];
  memcpy(tris, cube_tris, sizeof tris);
  tris[9] = 0, tris[10] = 1, tris[11] = 0; /* repeated corner */
  WearSurface *bad_s = NULL;
  CHECK_FAILS(ctx, wear_scene_add_surface(scene, "flat", 8, flat, 12, tris, NULL, &bad_s),
              WEAR_ERR_MESH, "triangle 3");
  const double sliver_xyz[9] = {0, 0, 0, 1, 0, 0, 0.5, 1e-16, 0};
  const int64_t sliver_tri[12] = {0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2};
  const double thin_xyz[9] = {0, 0, 0, 1, 0, 0, 0.5, 1e-10, 0};
  CHECK_FAILS(ctx, wear_scene_add_surface(scene, "sliver", 3, sliver_xyz, 1, sliver_tri, NULL,
                                          &bad_s),
              WEAR_ERR_MESH, "triangle 0");
  CHECK_OK(ctx, wear_scene_add_surface(scene, "thin", 3, thin_xyz, 1, sliver_tri, NULL,
                                       &bad_s));
  tris[9] = 0, tris[10] = 1, tris[11] = 8; /* out of range */
  CHECK_FAILS(ctx, wear_scene_add_surface(scene, "oob", 8, flat, 12, tris, NULL, &bad_s),
              WEAR_ERR_MESH, "triangle 3");
  wear_scene_destroy(&scene);
}

static void test_surface_from_mesh(WearCtx *ctx) {
  WearScene *scene = NULL;
  WearMesh *mesh = NULL;
  const double lo[3] = {0, 0, 0}, hi[3] = {2, 3, 0.5};
  const int n[3] = {4, 3, 2};
  CHECK_OK(ctx, wear_scene_create(ctx, &scene));
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &mesh));
  if (!scene || !mesh) {
    wear_mesh_destroy(&mesh);
    wear_scene_destroy(&scene);
    return;
  }
  CHECK_OK(ctx, wear_scene_set_mesh(scene, &mesh));
  CHECK(mesh == NULL);
  WearMesh *sm = wear_scene_mesh(scene);
  int32_t zmax = -1;
  CHECK_OK(ctx, wear_mesh_region_id(sm, "zmax", &zmax));

  WearSurface *top = NULL;
  CHECK_OK(ctx, wear_scene_surface_from_mesh(scene, "top", "zmax", &top));
  CHECK(top != NULL);
  if (top) {
    double area = 0;
    CHECK_OK(ctx, wear_surface_area(top, &area));
    CHECK_CLOSE(area, 2.0 * 3.0, 1e-12, "sum of 24 triangles, round-off only");
    CHECK(wear_surface_tri_count(top) == 2 * n[0] * n[1]);
    CHECK(wear_surface_node_count(top) == (n[0] + 1) * (n[1] + 1)); /* compacted */
    int bad = 0;
    for (int64_t i = 0; i < wear_surface_node_count(top); i++)
      if (wear_surface_nodes(top)[3 * i + 2] != 0.5)
        bad++;
    for (int64_t t = 0; t < wear_surface_tri_count(top); t++)
      if (wear_surface_tri_regions(top)[t] != zmax)
        bad++;
    CHECK(bad == 0);
    double mesh_area = 0;
    CHECK_OK(ctx, wear_mesh_area(sm, zmax, &mesh_area));
    CHECK_CLOSE(area, mesh_area, 1e-12, "same triangles, same sum");
  }
  WearSurface *sides = NULL, *all = NULL, *none = NULL;
  CHECK_OK(ctx, wear_scene_surface_from_mesh(scene, "sides", "xmin, xmax", &sides));
  if (sides) {
    double area = 0;
    CHECK_OK(ctx, wear_surface_area(sides, &area));
    CHECK_CLOSE(area, 2 * 3.0 * 0.5, 1e-12, "two 3 x 0.5 faces, round-off only");
  }
  CHECK_OK(ctx, wear_scene_surface_from_mesh(scene, "all", NULL, &all));
  if (all) {
    double area = 0;
    CHECK_OK(ctx, wear_surface_area(all, &area));
    CHECK_CLOSE(area, 2 * (2 * 3 + 2 * 0.5 + 3 * 0.5), 1e-12, "box surface, round-off only");
    CHECK(wear_surface_tri_count(all) == wear_mesh_tri_count(sm));
  }
  CHECK_FAILS(ctx, wear_scene_surface_from_mesh(scene, "bad", "zmaxx", &none), WEAR_ERR_KEY,
              "zmaxx");
  CHECK(strstr(wear_ctx_last_error(ctx), "xmin") != NULL); /* lists the mesh's regions */
  CHECK_FAILS(ctx, wear_scene_surface_from_mesh(scene, "bad", "top,zmax", &none),
              WEAR_ERR_KEY, "'top'");
  wear_scene_destroy(&scene);
}

static void check_field(WearField *f, const char *name, int loc, int ncomp, int64_t count) {
  CHECK(f != NULL);
  if (!f)
    return;
  CHECK(strcmp(wear_field_name(f), name) == 0);
  CHECK(wear_field_location(f) == loc);
  CHECK(wear_field_ncomp(f) == ncomp);
  CHECK(wear_field_count(f) == count);
  if (wear_field_count(f) != count)
    fprintf(stderr, "  field %s: count %lld, expected %lld\n", name,
            (long long)wear_field_count(f), (long long)count);
  CHECK(count == 0 || wear_field_data(f) != NULL);
  int nonzero = 0;
  for (int64_t i = 0; i < wear_field_count(f) * ncomp; i++)
    if (wear_field_data(f)[i] != 0.0)
      nonzero++;
  CHECK(nonzero == 0);
}

static void test_fields(WearCtx *ctx) {
  WearScene *scene = NULL;
  WearMesh *mesh = NULL;
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const int n[3] = {3, 2, 2};
  CHECK_OK(ctx, wear_scene_create(ctx, &scene));
  CHECK_OK(ctx, wear_mesh_box(ctx, lo, hi, n, 1, &mesh));
  if (!scene || !mesh) {
    wear_mesh_destroy(&mesh);
    wear_scene_destroy(&scene);
    return;
  }
  CHECK_OK(ctx, wear_scene_set_mesh(scene, &mesh));
  WearMesh *sm = wear_scene_mesh(scene);
  WearSurface *tool = NULL;
  CHECK_OK(ctx, wear_scene_add_surface(scene, "tool", 8, cube_xyz, 12, cube_tris, NULL, &tool));
  WearParticles *p = wear_scene_particles(scene);
  double xyz[3 * 25] = {0}, rad[25];
  for (int i = 0; i < 25; i++)
    rad[i] = 1e-3;
  CHECK_OK(ctx, wear_particles_add(p, 20, xyz, rad, NULL, RHO));

  WearField *f = NULL, *g = NULL;
  CHECK_OK(ctx, wear_scene_add_field(scene, "temperature", "K", WEAR_LOC_NODE, 1, NULL, &f));
  check_field(f, "temperature", WEAR_LOC_NODE, 1, wear_mesh_node_count(sm));
  if (f)
    CHECK(strcmp(wear_field_unit(f), "K") == 0);
  CHECK_OK(ctx, wear_scene_add_field(scene, "temperature", "K", WEAR_LOC_NODE, 1, NULL, &g));
  CHECK(g == f); /* same name: same field */
  CHECK_OK(ctx, wear_scene_field(scene, "temperature", &g));
  CHECK(g == f);
  CHECK_FAILS(ctx, wear_scene_add_field(scene, "temperature", "K", WEAR_LOC_NODE, 3, NULL, &g),
              WEAR_ERR_ARGUMENT, "temperature");
  CHECK_FAILS(ctx, wear_scene_add_field(scene, "temperature", "K", WEAR_LOC_ELEMENT, 1, NULL,
                                        &g),
              WEAR_ERR_ARGUMENT, "temperature");

  CHECK_OK(ctx, wear_scene_add_field(scene, "stress", "Pa", WEAR_LOC_ELEMENT, 6, NULL, &f));
  check_field(f, "stress", WEAR_LOC_ELEMENT, 6, wear_mesh_tet_count(sm));
  CHECK(wear_mesh_tet_count(sm) == 6 * 3 * 2 * 2);
  CHECK_OK(ctx, wear_scene_add_field(scene, "heat_flux", "W/m^2", WEAR_LOC_FACE, 1, NULL, &f));
  check_field(f, "heat_flux", WEAR_LOC_FACE, 1, wear_mesh_tri_count(sm));
  CHECK_OK(ctx, wear_scene_add_field(scene, "wear_depth", "m", WEAR_LOC_SURFACE, 1, "tool", &f));
  check_field(f, "wear_depth", WEAR_LOC_SURFACE, 1, 12);
  if (f)
    CHECK(strcmp(wear_field_surface(f), "tool") == 0);
  CHECK_FAILS(ctx, wear_scene_add_field(scene, "gap", "m", WEAR_LOC_SURFACE, 1, "nosuch", &g),
              WEAR_ERR_KEY, "nosuch");

  CHECK_OK(ctx, wear_scene_add_field(scene, "contacts", "1", WEAR_LOC_PARTICLE, 1, NULL, &f));
  check_field(f, "contacts", WEAR_LOC_PARTICLE, 1, 20);
  /* More particles through the scene's store: a later add_field sees the new count. */
  CHECK_OK(ctx, wear_particles_add(wear_scene_particles(scene), 5, xyz, rad, NULL, RHO));
  CHECK_OK(ctx, wear_scene_add_field(scene, "charge", "C", WEAR_LOC_PARTICLE, 1, NULL, &g));
  check_field(g, "charge", WEAR_LOC_PARTICLE, 1, 25);
  CHECK_OK(ctx, wear_scene_add_field(scene, "contacts", "1", WEAR_LOC_PARTICLE, 1, NULL, &g));
  CHECK(g == f);
  check_field(g, "contacts", WEAR_LOC_PARTICLE, 1, 25);
  CHECK(wear_scene_field_count(scene) == 6);
  /* The component limit (a DEM contact-history row takes 2 + 7 per contact): the largest is
   * accepted, one more and none are refused naming the range. */
  CHECK_OK(ctx, wear_scene_add_field(scene, "wide", "1", WEAR_LOC_PARTICLE, WEAR_FIELD_NCOMP_MAX,
                                     NULL, &f));
  check_field(f, "wide", WEAR_LOC_PARTICLE, WEAR_FIELD_NCOMP_MAX, 25);
  CHECK_FAILS(ctx, wear_scene_add_field(scene, "wider", "1", WEAR_LOC_PARTICLE,
                                        WEAR_FIELD_NCOMP_MAX + 1, NULL, &g),
              WEAR_ERR_RANGE, "must be in [1, 256]");
  CHECK_FAILS(ctx, wear_scene_add_field(scene, "none", "1", WEAR_LOC_PARTICLE, 0, NULL, &g),
              WEAR_ERR_RANGE, "ncomp = 0");
  CHECK(wear_scene_field_count(scene) == 7);
  wear_scene_destroy(&scene);
}

int main(void) {
  WearCtx *ctx = NULL;
  if (wear_ctx_create(&ctx) != WEAR_OK || !ctx) {
    fprintf(stderr, "wear_ctx_create failed\n");
    return 1;
  }
  test_particle_tables();
  test_particles(ctx);
  test_surfaces(ctx);
  test_surface_from_mesh(ctx);
  test_fields(ctx);
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
