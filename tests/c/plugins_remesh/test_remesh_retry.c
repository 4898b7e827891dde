/* The wear loop recovers when a wear step is too long for the mesh.  archard wears the top of a
 * 10 x 10 x 5 mm block (8 x 8 x 4 cells, 1.25 mm layers; p = p0 (1 + x / 10 mm), 0.2 to
 * 0.4 mm per 1000 m) to 3000 m in outer steps of up to max_step.  In one outer step of 3000 m
 * the top recedes by up to 1.2 mm, so the tets of the top layer would keep less than a tenth
 * of their volume: archard halves the sub-step until none is short enough (at about 2.8 km),
 * ends the outer step at the last valid shape and waits for a remesh (docs/wear.md, "Retry
 * after a remesh").
 *   retry:  archard (max_step 3000 m) -> remesh: the loop goes on after the remesh and
 *           reaches 3000 m; the removed volume equals that of the same loop in steps of
 *           1000 m from the start.
 *   stop:   archard alone (no remesh): the next step stops with a message naming the tet, a
 *           point near it, the sub-steps tried and the remedy; the mesh is the last valid one.
 *   restart: the 1000 m loop checkpointed after its first remesh, loaded, set up and run on:
 *           the same worn volume as without the interruption (archard saves the state its
 *           relink to the new surface would leave).
 * Skipped (77) when the archard plugin is not built. */
#include "../test_scratch.h"
#include "wear_block.h"

static WearScene *block_scene(WearCtx *ctx, double max_step, int with_remesh, WearEffect **wear) {
  WearSurface *tool = NULL;
  WearScene *s = wear_block_scene(ctx, &tool);
  *wear = wear_block_effects(ctx, s, max_step, with_remesh, NULL);
  CHECK_OK(ctx, wear_scene_setup(s));
  return s;
}

/* Runs the loop to the target; the removed volume (m^3) and the number of outer steps. */
static double run_loop(WearCtx *ctx, double max_step, int *steps, double *first_step) {
  WearEffect *wear = NULL;
  WearScene *s = block_scene(ctx, max_step, 1, &wear);
  double v0 = 0, v1 = 0;
  CHECK_OK(ctx, wear_mesh_volume(wear_scene_mesh(s), &v0));
  *steps = 0;
  *first_step = 0;
  while (wear_effect_clock(wear) < 3000 * (1 - 1e-12) && *steps < 10) {
    int rc = wear_scene_step(s);
    CHECK_OK(ctx, rc);
    if (rc)
      break;
    if (++*steps == 1)
      *first_step = wear_effect_clock(wear);
  }
  CHECK_CLOSE(wear_effect_clock(wear), 3000, 1e-12, "the loop reaches the target distance");
  CHECK_OK(ctx, wear_mesh_volume(wear_scene_mesh(s), &v1));
  CHECK_OK(ctx, wear_mesh_check(wear_scene_mesh(s)));
  wear_scene_destroy(&s);
  return v0 - v1;
}

static void test_retry(WearCtx *ctx) {
  int n_long, n_short;
  double first_long, first_short;
  const double removed_long = run_loop(ctx, 3000, &n_long, &first_long);
  const double removed_short = run_loop(ctx, 1000, &n_short, &first_short);
  /* the law volume: W sum(F_n d_t) over 3000 m = W 3000 p0 1.5e-4 m^2 (mean of 1 + x/10 mm) */
  const double exact = W * 3000 * P0 * 1.5e-4;
  printf("retry: max_step 3000 m: first outer step stopped at %.6g m, %d outer steps, removed "
         "%.9g m^3 (law %.9g); max_step 1000 m: %d steps, removed %.9g m^3; difference "
         "%.2e of the removed volume\n",
         first_long, n_long, removed_long, exact, n_short, removed_short,
         removed_long / removed_short - 1);
  /* the first outer step of 3000 m cannot be taken on this mesh: it stops short (a top tet at
   * a tenth of its volume at ~2.8 km) and the loop goes on after the remesh */
  CHECK(first_long > 2000 && first_long < 3000 * (1 - 1e-9));
  CHECK(n_long >= 2);
  CHECK(n_short == 3);
  /* each loop removes the law volume to archard's accuracy (1e-5 measured in the wear-loop
   * test, the remeshes conserve the volume to 1e-9); the two paths differ only in where the
   * remeshes fall, so they agree to well within the 1e-3 asserted */
  CHECK_CLOSE(removed_long / removed_short, 1, 1e-3, "same worn volume as short steps");
  CHECK_CLOSE(removed_long / exact, 1, 1e-3, "worn volume = law volume");
}

static void test_stop(WearCtx *ctx) {
  WearEffect *wear = NULL;
  WearScene *s = block_scene(ctx, 3000, 0, &wear);
  CHECK_OK(ctx, wear_scene_step(s)); /* stops short at the last valid shape */
  const double s1 = wear_effect_clock(wear);
  int rc = wear_scene_step(s);
  const char *msg = wear_ctx_last_error(ctx);
  printf("stop: first step to %.6g m, then \"%s\"\n", s1, msg);
  CHECK(s1 > 2000 && s1 < 3000 * (1 - 1e-9));
  CHECK(rc == WEAR_ERR_MESH);
  CHECK(strstr(msg, "reaches the mesh's interior: tet ") != NULL);
  CHECK(strstr(msg, "near (") != NULL && strstr(msg, ") m") != NULL);
  CHECK(strstr(msg, "sub-steps of ") != NULL && strstr(msg, "halvings)") != NULL);
  CHECK(strstr(msg, "no remesh replaced the surface since") != NULL);
  CHECK(strstr(msg, "put a 'remesh' effect after this one") != NULL);
  CHECK(wear_effect_clock(wear) == s1); /* nothing taken, nothing lost */
  CHECK_OK(ctx, wear_mesh_check(wear_scene_mesh(s)));
  wear_scene_destroy(&s);
}

static void test_restart(WearCtx *ctx, double removed_straight) {
  WearEffect *wear = NULL;
  WearScene *s = block_scene(ctx, 1000, 1, &wear);
  double v0 = 0, v1 = 0;
  CHECK_OK(ctx, wear_mesh_volume(wear_scene_mesh(s), &v0));
  CHECK_OK(ctx, wear_scene_step(s)); /* archard 1000 m, then the remesh */
  TestScratch tmp;
  CHECK(test_scratch_make(&tmp, "remesh_retry") == 0);
  CHECK_OK(ctx, wear_scene_checkpoint(s, tmp.h5));
  wear_scene_destroy(&s);
  WearScene *b = NULL;
  CHECK_OK(ctx, wear_scene_load(ctx, tmp.h5, &b));
  if (b) {
    CHECK_OK(ctx, wear_scene_setup(b)); /* archard's state fits the remeshed surface */
    CHECK_OK(ctx, wear_scene_step(b));
    CHECK_OK(ctx, wear_scene_step(b));
    WearEffect *w = NULL;
    CHECK_OK(ctx, wear_scene_effect(b, "archard", &w));
    if (w)
      CHECK_CLOSE(wear_effect_clock(w), 3000, 1e-12, "the restarted loop reaches the target");
    CHECK_OK(ctx, wear_mesh_volume(wear_scene_mesh(b), &v1));
    printf("restart: removed %.12g m^3, straight %.12g m^3\n", v0 - v1, removed_straight);
    /* the same path (seeded remesh, deterministic wear, positions restored exactly): only
     * round-off may differ */
    CHECK_CLOSE((v0 - v1) / removed_straight, 1, 1e-12, "restart changes nothing");
  }
  wear_scene_destroy(&b);
  test_scratch_remove(&tmp);
}

int main(void) {
  WearCtx *ctx = test_ctx();
  WearPluginInfo info;
  if (wear_ctx_plugin_by_name(ctx, "archard", &info) != WEAR_OK || !info.built) {
    printf("archard plugin not built: skipped\n");
    wear_ctx_destroy(&ctx);
    return 77;
  }
  test_stop(ctx);
  test_retry(ctx);
  {
    int n;
    double first;
    test_restart(ctx, run_loop(ctx, 1000, &n, &first));
  }
  wear_ctx_destroy(&ctx);
  CHECK_DONE();
}
