/* The chisel point: its surface is the exact polyhedron (volume and region areas against their
 * closed forms), its tet mesh keeps the volume to the facet-distance bound, the carbide field
 * marks the tip's volume to one element layer, the quality holds a floor, the same input gives
 * a bit-identical mesh, and impossible dimensions are refused by name. */
#include "geometry_test.h"

/* the defaults of the plugin (docs/geometry.md) */
static const double L = 0.25, W = 0.05, T = 0.012, LN = 0.04, WN = 0.03, LT = 0.025,
                    D = 0.013;
static const int N = 16;

static double hole_area(void) { return 0.5 * N * (D / 2) * (D / 2) * sin(2 * PI / N); }
static double tip_width(void) { return W + (WN - W) * (LN - LT) / LN; }
static double tip_area(void) { return 0.5 * (tip_width() + WN) * LT; }
static double exact_volume(void) {
  return T * (W * (L - LN) + 0.5 * (W + tip_width()) * (LN - LT) + tip_area() - 2 * hole_area());
}

static WearScene *chisel(WearCtx *ctx, double target, int tets) {
  WearEffect *e = NULL;
  WearScene *s = test_scene(ctx, "chisel", &e);
  wear_effect_set_real(e, "target_edge", target);
  wear_effect_set_bool(e, "tetrahedralise", tets);
  wear_effect_set_int(e, "seed", 3);
  return s;
}

int main(void) {
  WearCtx *ctx = test_ctx();
  /* 1. the descriptor */
  {
    WearPluginInfo info;
    memset(&info, 0, sizeof info);
    int rc = wear_ctx_plugin_by_name(ctx, "geometry", &info);
    CHECK_OK(ctx, rc);
    if (rc) {
      wear_ctx_destroy(&ctx);
      CHECK_DONE();
    }
    CHECK(info.built == 1 && info.clock == WEAR_CLOCK_ONCE);
    CHECK(strcmp(info.license, "GPL-3.0-or-later") == 0);
    for (int i = 0; i < info.nparams; i++) {
      WearParamSpec p;
      CHECK_OK(ctx, wear_ctx_plugin_param(ctx, "geometry", i, &p));
      CHECK(p.doc && p.doc[0]);
      if (p.type == WEAR_PARAM_REAL)
        CHECK(p.unit && p.unit[0]); /* every dimension says its unit */
    }
  }
  /* 2. the surface: the exact polyhedron */
  {
    WearScene *s = chisel(ctx, 0.004, 0);
    CHECK_OK(ctx, wear_scene_setup(s));
    WearSurface *sf = NULL;
    CHECK_OK(ctx, wear_scene_surface(s, "tool", &sf));
    if (sf) {
      const double wt = tip_width();
      const double s_tip = sqrt(LT * LT + 0.25 * (wt - WN) * (wt - WN));
      const double s_bt = sqrt((LN - LT) * (LN - LT) + 0.25 * (W - wt) * (W - wt));
      const double a_tip = 2 * tip_area() + T * (WN + 2 * s_tip);
      const double a_mount = 2 * N * D * sin(PI / N) * T;
      const double a_body = 2 * (W * (L - LN) + 0.5 * (W + wt) * (LN - LT) - 2 * hole_area()) +
                            T * (W + 2 * (L - LN) + 2 * s_bt);
      /* planar triangles of a polyhedron: only round-off (1e-12 relative, sums of ~1e3
       * products of O(0.1 m) numbers) */
      CHECK_CLOSE(test_surface_volume(sf), exact_volume(), 1e-12 * exact_volume(),
                  "divergence-theorem volume of the exact polyhedron");
      CHECK_CLOSE(test_surface_area(sf, 0), a_tip, 1e-12 * a_tip, "region tip, closed form");
      CHECK_CLOSE(test_surface_area(sf, 1), a_body, 1e-12 * a_body, "region body, closed form");
      CHECK_CLOSE(test_surface_area(sf, 2), a_mount, 1e-12 * a_mount, "region mount");
      CHECK_CLOSE(test_series(s, "volume_exact"), exact_volume(), 1e-15, "plugin's closed form");
    }
    wear_scene_destroy(&s);
  }
  /* 3. the tet mesh at 4 mm: volume, regions, carbide, quality */
  WearScene *first = NULL;
  {
    double t0 = test_now();
    WearScene *s = chisel(ctx, 0.004, 1);
    CHECK_OK(ctx, wear_scene_setup(s));
    double dt = test_now() - t0;
    WearMesh *m = wear_scene_mesh(s);
    CHECK(m && wear_mesh_tet_count(m) > 1000);
    if (m && wear_mesh_tet_count(m) > 0) {
      double v = 0;
      CHECK_OK(ctx, wear_mesh_volume(m, &v));
      double area = 0;
      for (int r = 0; r < 3; r++)
        area += test_region_area(m, wear_mesh_region_name(m, r));
      /* Mesh_3 puts boundary nodes on the input surface, so its facets are chords of it: the
       * volume moves by at most facet_distance (target / 10) times the area; the flat faces
       * and sharp edges are exact, only the 16-gon hole walls are re-chorded */
      CHECK_CLOSE(v, exact_volume(), 0.0004 * area, "facet_distance x boundary area");
      /* the tip's flat faces and straight edges are protected: its area is exact to the
       * re-chording of nothing, up to round-off of ~1e4 facets */
      const double wt = tip_width(), s_tip = sqrt(LT * LT + 0.25 * (wt - WN) * (wt - WN));
      const double a_tip = 2 * tip_area() + T * (WN + 2 * s_tip);
      CHECK_CLOSE(test_region_area(m, "tip"), a_tip, 1e-9 * a_tip, "flat protected region");
      /* carbide: tets with their centroid in the tip; the interface plane (tip_width x T) is
       * resolved to one element, so the marked volume is within interface area x target */
      double vc = test_series(s, "carbide_mesh");
      CHECK_CLOSE(vc, T * tip_area(), wt * T * 0.004, "one element layer at the interface");
      WearField *f = NULL;
      CHECK_OK(ctx, wear_scene_field(s, "carbide", &f));
      if (f) {
        CHECK(wear_field_location(f) == WEAR_LOC_ELEMENT);
        CHECK(wear_field_count(f) == wear_mesh_tet_count(m));
      }
      WearMeshQuality q;
      CHECK_OK(ctx, wear_mesh_quality(m, &q));
      printf("chisel at 4 mm: %lld nodes, %lld tets, volume %.9g (exact %.9g, rel %.2e), "
             "carbide %.4g (exact %.4g), min dihedral %.2f deg, max radius-edge %.2f, %.1f s\n",
             (long long)wear_mesh_node_count(m), (long long)wear_mesh_tet_count(m), v,
             exact_volume(), (v - exact_volume()) / exact_volume(), vc, T * tip_area(),
             q.min_dihedral_deg, test_series(s, "max_radius_edge"), dt);
      CHECK(q.ninverted == 0 && q.ndegenerate == 0);
      /* floor: Mesh_3 with sliver perturbation and exudation guarantees no angle; measured
       * 4.7 deg at 4 mm (docs/geometry.md), so 3 deg catches a return of slivers (~0 deg) */
      CHECK(q.min_dihedral_deg > 3);
      CHECK(test_series(s, "max_radius_edge") < 10);
      int32_t id;
      CHECK_OK(ctx, wear_mesh_region_id(m, "mount", &id));
    }
    first = s;
  }
  /* 4. determinism: the same dimensions and seed again, bit for bit */
  {
    WearScene *s = chisel(ctx, 0.004, 1);
    CHECK_OK(ctx, wear_scene_setup(s));
    WearMesh *a = wear_scene_mesh(first), *b = wear_scene_mesh(s);
    CHECK(a && b);
    if (a && b) {
      int64_t nn = wear_mesh_node_count(a), nt = wear_mesh_tet_count(a), nb = wear_mesh_tri_count(a);
      CHECK(nn == wear_mesh_node_count(b) && nt == wear_mesh_tet_count(b) &&
            nb == wear_mesh_tri_count(b));
      if (nn == wear_mesh_node_count(b) && nt == wear_mesh_tet_count(b) &&
          nb == wear_mesh_tri_count(b)) {
        CHECK(memcmp(wear_mesh_nodes(a), wear_mesh_nodes(b), sizeof(double) * 3 * (size_t)nn) == 0);
        CHECK(memcmp(wear_mesh_tets(a), wear_mesh_tets(b), sizeof(int64_t) * 4 * (size_t)nt) == 0);
        CHECK(memcmp(wear_mesh_tri_regions(a), wear_mesh_tri_regions(b),
                     sizeof(int32_t) * (size_t)nb) == 0);
      }
    }
    wear_scene_destroy(&s);
    wear_scene_destroy(&first);
  }
  /* 5. impossible dimensions are refused with the key, the value and the bound */
  {
    WearEffect *e = NULL;
    WearScene *s = test_scene(ctx, "chisel", &e);
    wear_effect_set_real(e, "tip_length", 0.05);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "tip_length = 0.05 m");
    wear_scene_destroy(&s);
    s = test_scene(ctx, "chisel", &e);
    wear_effect_set_real(e, "hole_pitch", 0.04);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "hole_pitch = 0.04 m");
    wear_scene_destroy(&s);
    s = test_scene(ctx, "chisel", &e);
    wear_effect_set_int(e, "hole_sides", 12);
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "multiple of 8");
    wear_scene_destroy(&s);
    s = test_scene(ctx, "chisel", &e);
    wear_effect_set_real(e, "width", 0.5); /* the table's range */
    CHECK_FAILS(ctx, wear_scene_setup(s), WEAR_ERR_RANGE, "width");
    wear_scene_destroy(&s);
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
