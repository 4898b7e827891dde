"""pywear.dem scenes: the soil-bin factory (insertion, settling, measurement, save and reuse),
the zones and moving window of a tool pass, the static angle test.  They run the dem plugin
through the public scene API; skipped when the plugin is not built."""
import math
import pathlib

import numpy as np
import pytest

import pywear
from pywear import dem
from plugin_marks import needs_plugin


needs_dem = needs_plugin("dem")


# ---- measurements against exact geometry ---------------------------------------------------
def test_solid_fraction_of_a_simple_cubic_lattice_is_pi_over_6():
    # spheres of radius a touching on a cubic lattice of side 2a: the fraction is pi/6 = 0.5236
    # exactly in any box of whole cells.  A lattice aligned with the sampling grid is the worst
    # case (every sphere errs the same way; +1.5 % at a/8); at a/16 it is +0.58 %, so 1 %
    a = 1e-3
    g = (np.arange(4) + 0.5) * 2 * a
    x = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    phi = dem.solid_fraction(x, np.full(len(x), a), (0, 0, 0), (8 * a,) * 3, spacing=a / 16)
    assert phi == pytest.approx(math.pi / 6, rel=0.01)


def test_bed_height_of_a_flat_layer_is_one_diameter():
    a = 1e-3
    g = (np.arange(5) + 0.5) * 2 * a
    xy = np.array(np.meshgrid(g, g, indexing="ij")).reshape(2, -1).T
    x = np.column_stack([xy, np.full(len(xy), a)])
    # every column holds a sphere top at exactly 2a (columns of 2 cells): exact up to round-off
    assert dem.bed_height(x, np.full(len(x), a), (0, 0, 0), (10 * a, 10 * a, 1), cell=4 * a) \
        == pytest.approx(2 * a, rel=1e-12)


def test_insert_spheres_places_without_overlap_inside_the_box_and_repeats_for_a_seed():
    lo, hi = np.zeros(3), np.array([0.02, 0.015, 0.03])
    x, r = dem.insert_spheres(lo, hi, 120, 1.5e-3, (0.95, 1.05), seed=7)
    assert x.shape == (120, 3) and r.shape == (120,)
    assert np.all(r >= 0.95 * 1.5e-3) and np.all(r <= 1.05 * 1.5e-3)
    assert np.all(x - r[:, None] >= lo) and np.all(x + r[:, None] <= hi)
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2) - (r[:, None] + r[None, :])
    np.fill_diagonal(d, np.inf)
    assert d.min() >= 0  # no overlap at all (the insertion tests every neighbour cell)
    x2, r2 = dem.insert_spheres(lo, hi, 120, 1.5e-3, (0.95, 1.05), seed=7)
    assert np.array_equal(x, x2) and np.array_equal(r, r2)
    x3, _ = dem.insert_spheres(lo, hi, 120, 1.5e-3, (0.95, 1.05), seed=8)
    assert not np.array_equal(x, x3)


@pytest.mark.parametrize("kw, key", [(dict(count=2000), "count"), (dict(radius=-1.0), "radius"),
                                     (dict(hi=(0.002, 1, 1)), "wider")])
def test_insert_spheres_refuses_what_cannot_be_placed(kw, key):
    args = dict(lo=(0, 0, 0), hi=(0.02, 0.02, 0.02), count=10, radius=1.5e-3)
    args.update(kw)
    with pytest.raises(pywear.RangeError, match=key):
        dem.insert_spheres(**args)


def test_insert_spheres_with_more_tries_places_the_same_spheres_and_more_of_them():
    # 1 mm spheres in a 16 mm cube at a solid fraction of 0.25 of the box (more of the centres'
    # smaller box): with the former default of 200 tries a sphere finds no free place before
    # the end, with the default 2000 all are placed (measured: 200 fails for seeds 1-4, 2000
    # places all).  A longer search changes nothing that already succeeded (the same draws).
    # The message names the key to raise.
    lo, hi = (0, 0, 0), (0.016, 0.016, 0.016)
    count = int(0.25 * 0.016 ** 3 / (4 / 3 * math.pi * 1e-3 ** 3))
    with pytest.raises(pywear.RangeError, match=r"max_tries = 200 random tries") as e:
        dem.insert_spheres(lo, hi, count, 1e-3, (1, 1), seed=3, max_tries=200)
    placed = int(str(e.value).split("could place only ")[1].split()[0])
    assert 0 < placed < count
    x, r = dem.insert_spheres(lo, hi, count, 1e-3, (1, 1), seed=3)
    assert len(r) == count
    # the spheres 200 tries could place, asked for alone: identical with 200 and 2000 tries
    x200, _ = dem.insert_spheres(lo, hi, placed, 1e-3, (1, 1), seed=3, max_tries=200)
    x2000, _ = dem.insert_spheres(lo, hi, placed, 1e-3, (1, 1), seed=3)
    assert np.array_equal(x200, x2000)
    with pytest.raises(pywear.RangeError, match="max_tries"):
        dem.insert_spheres(lo, hi, 10, 1e-3, max_tries=0)


# ---- the soil-bin factory ------------------------------------------------------------------
@pytest.fixture(scope="module")
def small_bin(tmp_path_factory):
    path = tmp_path_factory.mktemp("bin") / "bin.h5"
    return dem.soil_bin((0.025, 0.025, 0.015), seed=1, path=path)


@needs_dem
def test_soil_bin_settles_conserves_mass_and_packs_like_a_random_packing(small_bin):
    b = small_bin
    assert b.count > 300
    assert b.settled and b.kinetic_energy_per_particle < 1e-10
    # no particle was lost or created: the bin is closed on five sides and open at the top
    assert b.mass == b.inserted_mass
    # core solid fraction: not above random close packing (0.64, nearly equal spheres cannot
    # pack denser at random) and not below 0.45 (looser than frictional spheres with rolling
    # resistance settle under gravity; random loose packing of frictional spheres is ~0.55,
    # rolling friction lowers it).  The seed's field soil, 1270 kg/m^3 at 2550, is 0.498.
    assert 0.45 <= b.core_solid_fraction <= 0.64
    assert b.core_bulk_density == pytest.approx(b.core_solid_fraction * 2550.0, rel=1e-12)
    # the whole-bed density includes the loose layers at the walls and the rough top: lower
    assert 0.35 * 2550 < b.bulk_density < b.core_bulk_density


@needs_dem
def test_soil_bin_is_saved_reusable_and_deterministic(small_bin, tmp_path):
    with pywear.Scene.load(small_bin.path) as s:
        x = np.array(s.particles.array("position"))
        assert len(s.particles) == small_bin.count
        assert float(np.sum(s.particles.array("mass"))) == small_bin.mass
    again = dem.soil_bin((0.025, 0.025, 0.015), seed=1, path=tmp_path / "again.h5")
    with pywear.Scene.load(again.path) as s:
        assert np.array_equal(np.array(s.particles.array("position")), x)  # bit-identical
    assert again.core_solid_fraction == small_bin.core_solid_fraction


@needs_dem
def test_soil_bin_refuses_bad_sizes():
    with pytest.raises(pywear.RangeError, match="depth"):
        dem.soil_bin((0.02, 0.02, -0.01))
    with pytest.raises(pywear.RangeError, match="insert_fraction"):
        dem.soil_bin((0.02, 0.02, 0.01), insert_fraction=0.5)


# ---- the soil-bin factory: target bulk density ------------------------------------------
REPO = pathlib.Path(__file__).resolve().parents[2]
SEED001_BIN = REPO / "data" / "scenes" / "seed001_bin.toml"


def test_seed001_bin_recipe_is_the_seeds_bin_and_refuses_unknown_keys(tmp_path):
    r = dem.soil_bin_recipe(SEED001_BIN)
    # seed 001 §2.2.2: 900 x 800 x 150 mm, 15 % Rayleigh; §2.2: 1.27 g/cm^3 measured
    assert r["size"] == (0.9, 0.8, 0.15) and r["soil"] == "seed001_soil"
    assert r["target_bulk_density"] == 1270.0 and r["time_step_fraction"] == 0.15
    bad = tmp_path / "bad.toml"
    bad.write_text("[soil_bin]\ntarget_density = 1270.0\n")
    with pytest.raises(pywear.ArgumentError, match="target_bulk_density"):  # the closest key
        dem.soil_bin_recipe(bad)


@needs_dem
def test_soil_bin_reaches_the_target_bulk_density_and_keeps_table_2(tmp_path):
    # The seed-001 recipe on a small bin (25 x 25 x 15 mm, ~380 spheres; ~8 s of CPU for 3
    # pours).  Table 2 pours to ~1313 kg/m^3 in this core, above the field's 1270, so the
    # search must pour with more friction (scale > 1) and end within the 1 % asked.
    recipe = {**dem.soil_bin_recipe(SEED001_BIN), "size": (0.025, 0.025, 0.015)}
    b = dem.soil_bin(**recipe, path=tmp_path / "bin.h5")
    assert abs(b.core_bulk_density - 1270.0) <= 0.01 * 1270.0
    assert b.deposition_friction_scale > 1.0
    assert b.trials[0][0] == 1.0 and b.trials[0][1] > 1270.0 * 1.01  # Table 2 was too dense
    assert len(b.trials) >= 2 and b.trials[-1][1] == b.core_bulk_density
    # more friction while pouring, looser bed: the pours are ordered so (a wrong sign in the
    # knob or a friction that is not applied would break it)
    by_scale = sorted(b.trials)
    assert by_scale[0][1] > by_scale[-1][1]
    assert b.settled and b.mass == b.inserted_mass  # the relaxation lost nothing
    # the saved bed was relaxed with the soil's own friction and says how it was poured
    with pywear.Scene.load(b.path) as s:
        assert 'soil = "seed001_soil"' in s.text
        assert f"deposition_friction_scale = {b.deposition_friction_scale:.17g}" in s.text
        assert len(s.particles) == b.count
    src = dem.SoilSource(b.path)  # a tool pass reads it as any bin
    assert src.soil == "seed001_soil"


@needs_dem
def test_soil_bin_refuses_an_unreachable_target_with_the_range():
    # above the densest packing of spheres (0.7405 x 2550 = 1888 kg/m^3): refused before any
    # particle moves
    with pytest.raises(pywear.RangeError, match=r"target_bulk_density = 2000 kg/m\^3.*1888"):
        dem.soil_bin((0.025, 0.025, 0.015), target_bulk_density=2000.0)
    with pytest.raises(pywear.RangeError, match="target_bulk_density"):
        dem.soil_bin((0.025, 0.025, 0.015), target_bulk_density=-1.0)
    # 900 kg/m^3 (solid fraction 0.35) is far looser than twice Table 2's friction pours
    # (~1180 here): refused after the two pours at the ends, with their densities
    with pytest.raises(pywear.RangeError, match=r"900 kg/m\^3 is not reachable.*x1: 1\d\d\d.*"
                                                r"x2: 1\d\d\d"):
        dem.soil_bin((0.025, 0.025, 0.015), seed=1, target_bulk_density=900.0)


# ---- tool pass: zones, moving window -------------------------------------------------------
def test_zones_split_the_travel():
    z = dem.Zones(0.1, 0.3)
    assert list(z.of([0.0, 0.099, 0.1, 0.299, 0.3, 5.0])) == [0, 0, 1, 1, 2, 2]
    t = dem.Zones.thirds(0.9)
    assert (t.stable_end, t.test_end) == pytest.approx((0.3, 0.6), rel=1e-15)
    with pytest.raises(pywear.RangeError, match="stable_end"):
        dem.Zones(0.3, 0.1)


def test_plate_is_a_flat_rectangle_at_the_rake_angle():
    nodes, tris = dem.plate(0.01, 0.02, 30, nw=2, nl=3)
    assert tris.shape == (12, 3) and nodes.shape == (12, 3)
    e1 = nodes[tris[:, 1]] - nodes[tris[:, 0]]
    e2 = nodes[tris[:, 2]] - nodes[tris[:, 0]]
    area = 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)
    assert area.sum() == pytest.approx(0.01 * 0.02, rel=1e-12)  # width x length, exactly
    top = nodes[:, 2].max()
    assert top == pytest.approx(0.02 * math.sin(math.radians(30)), rel=1e-12)


@needs_dem
def test_moving_window_keeps_the_particle_count_bounded_and_accounts_for_every_particle(
        small_bin):
    src = dem.SoilSource(small_bin.path)
    r = dem.tool_pass(src, dem.plate(0.008, 0.02, 45), speed=1.5, depth=0.008, travel=0.09,
                      window=(0.025, 0.03), duration=5e-3)
    n = r.particles_series
    half = len(n) // 2
    # the window moves with the tool: what it holds does not grow with travel (10 %: one slab
    # more or less, slabs differ in count by the packing's fluctuation)
    assert n[half:].max() <= 1.1 * n[:half].max()
    assert r.max_particles < 0.75 * r.inserted  # far fewer than the soil laid out
    # every particle is accounted for: inserted = present + removed behind + dropped at seams
    assert r.final_particles == r.inserted - r.removed - r.dropped
    assert r.removed > 0
    # dropped: where the small source (13 mm of interior) wraps, between two slabs: 3.3 %
    # measured with 5 ms steps and the front held (4.5 % with hold_distance = 0, 2.7 % before
    # the layout carried the springs); a front left awake slumps at every step and loses
    # ~13 % (measured), so 5 % tells them apart.  (With 1 ms steps each wrap falls between slabs and 8.5 % is dropped
    # from this tiny source, nearly all at its seams.)
    assert r.dropped <= 0.05 * r.inserted
    assert r.test_rows >= 3 and np.all(np.isfinite(r.draft_series))
    assert r.draft > 0  # the soil resists the plate


@needs_dem
def test_tool_pass_outer_step_is_half_a_millisecond_unless_given(small_bin):
    # the outer step is the sleepers' lag (a touched sleeper wakes at the next one): with 1 ms
    # sleeping at 2 depths lowered CNSP by 14 % and the draft by 19 % at 120 mm on seed 13
    # (3-replica means, 4.1 and 2.8 errors), with 0.5 ms they stayed within 3 % (docs/dem.md)
    src = dem.SoilSource(small_bin.path)
    zones = dem.Zones(0, 0.001)  # the default thirds of 3 mm would start before the soil
    r = dem.tool_pass(src, dem.plate(0.008, 0.02, 45), speed=1.5, depth=0.008, travel=0.003,
                      window=(0.025, 0.03), zones=zones)
    # 2 ms of travel in 0.5 ms steps; the time is a sum of whole substeps, so equal to
    # k x 0.5 ms to rounding (1e-9 relative)
    assert len(r.time) == 4
    assert np.allclose(np.diff(r.time), 5e-4, rtol=1e-9, atol=0)
    r = dem.tool_pass(src, dem.plate(0.008, 0.02, 45), speed=1.5, depth=0.008, travel=0.003,
                      window=(0.025, 0.03), zones=zones, duration=1e-3)
    assert len(r.time) == 2  # a given step is used


def _held_by_friction(field=None, order=1):
    """Two spheres stacked on a floor under a sideways pull (gravity tilted by atan(0.25),
    below sliding, 0.54, and rolling, 0.3, friction of the soil): they are held by their
    tangential and EPSD rolling springs on the floor and with each other.  Returns the scene
    after 20 ms (1 ms when continuing ``field``) and its state (positions, velocities, spins,
    ids, the history rows)."""
    s = pywear.Scene()
    s.add_effect("dem", "dem", walls="0, 0, 0, 0, 0, 1", gravity_x=0.981, duration=1e-3,
                 rolling="epsd", history_field="contact_history")
    x = np.array([[0.0, 0.0, 0.0015], [0.0, 0.0, 0.0045]])[::order]
    s.particles.add(x, 0.0015, 0, 2550.0)
    if field is not None:
        s.particles.array("velocity")[:] = field["v"][::order]
        s.particles.array("omega")[:] = field["w"][::order]
        s.particles.array("position")[:] = field["x"][::order]
        rows = s.add_field("contact_history", "1", "particle", field["rows"].shape[1])
        ids = np.array(s.particles.ids)
        remap = dict(zip(field["ids"][::order], ids))  # the copies' ids
        for k, row in enumerate(field["rows"][::order]):
            row = row.copy()
            row[0] = ids[k]
            for q in range(int(row[1])):
                if row[2 + 7 * q] >= 0:
                    row[2 + 7 * q] = remap[int(row[2 + 7 * q])]
            rows[k] = row
    s.setup()
    s.run(60 if field is None else 1)
    out = dict(x=np.array(s.particles.position), v=np.array(s.particles.velocity),
               w=np.array(s.particles.omega), ids=np.array(s.particles.ids),
               rows=np.array(s.field("contact_history")))
    return s, out


@needs_dem
def test_histories_in_the_field_continue_a_run_in_a_new_scene_with_new_ids():
    s, state = _held_by_friction()
    # two springs: the lower sphere's on the floor and the pair's (on the lower id's row)
    assert list(state["rows"][:, 1]) == [2, 0]
    s.run(1)
    cont = np.array(s.particles.position)  # the run continued for 1 ms
    s.close()
    # the same state in a new scene, the spheres added in the other order (so the pair's ids
    # come the other way round), the rows handed over with the ids remapped
    c, copy = _held_by_friction(state, order=-1)
    c.close()
    moved = np.abs(cont - state["x"]).max()
    # the copy continues as the run did: 5.7e-16 m apart after 1 ms, measured (the run moved
    # 1.7e-6 m).  Not bit-identical: the copy's first force evaluation damps with the stored
    # velocity where the run's used the half-step one (c a dt / 2); 1e-13 m stays 250 times
    # below the 2.6e-8 m that the copy without its springs ends away (measured)
    assert np.abs(copy["x"][::-1] - cont).max() <= 1e-13
    # without the rows the springs start at zero and the spheres slip until they are
    # stretched again: the copy then ends elsewhere, by more than the continuing run moved
    state["rows"] = np.zeros_like(state["rows"])
    c, lost = _held_by_friction(state, order=-1)
    c.close()
    assert np.abs(lost["x"][::-1] - cont).max() > 1e-9  # 2.6e-8 measured


@needs_dem
def test_a_sleeper_keeps_its_wall_spring_frozen():
    # the stack above, at rest and asleep (no tool: any distance; sleep_speed 5 mm/s): the
    # force loop skips a sleeper's walls, and its floor spring must come through unchanged,
    # as its spring with the other sleeper does
    with pywear.Scene() as s:
        s.add_effect("dem", "dem", walls="0, 0, 0, 0, 0, 1", gravity_x=0.981, duration=1e-3,
                     rolling="epsd", sleep_distance=1.0, history_field="contact_history")
        s.particles.add(np.array([[0.0, 0.0, 0.0015], [0.0, 0.0, 0.0045]]), 0.0015, 0, 2550.0)
        s.setup()
        s.run(60)
        first = np.array(s.field("contact_history"))
        s.run(1)
        assert list(s.series("dem")["sleeping"][-2:]) == [2, 2]
        then = np.array(s.field("contact_history"))
    assert list(then[:, 1]) == [2, 0]  # the floor's and the pair's, on the lower id's row
    assert np.any(then[0, 2::7][:2] < 0)  # one of them the floor (wall 0: partner -1)
    # frozen: a step asleep changes neither spring, bit for bit (the sleepers do not move)
    assert np.array_equal(then, first) and np.any(then[0, 3:9] != 0)


def _relaid_median_speed(path, histories, after=2.5e-4):
    """Lay a saved bin out again, in place, from a SoilSource of its whole length, the copies
    added in reverse x order (so every pair's ids come in the other order than in the bin and
    the histories must be turned round), and return the median particle speed (m/s) after
    ``after`` s, with the saved bin's median speed."""
    src = dem.SoilSource(path, margin=0, histories=histories)
    lx, ly, _ = src.size
    xs, rs, _ = src.take(lx)
    rev = np.arange(len(rs))[::-1]
    src.last = (src.last[0][rev], src.last[1][rev])
    with pywear.Scene() as s:
        s.add_effect("dem", "dem", materials=src.soil, walls=dem.box_walls(lx, ly),
                     duration=after, history_field=src.history_field)
        assert dem._add_without_overlap(s, xs[rev], rs[rev], src.particle_density, -1.0,
                                        src) == 0  # the bin's own packing: nothing overlaps
        s.setup()
        s.run(1)
        v = np.linalg.norm(np.array(s.particles.array("velocity")), axis=1)
    with pywear.Scene.load(path) as b:
        v0 = np.linalg.norm(np.array(b.particles.array("velocity")), axis=1)
    return float(np.median(v)), float(np.median(v0))


@needs_dem
def test_a_saved_bin_laid_out_again_keeps_its_springs_and_stays_at_rest(small_bin):
    with pywear.Scene.load(small_bin.path) as b:  # the saved bin holds its histories
        rows = np.array(b.field("contact_history"))
        assert np.array_equal(rows[:, 0], np.array(b.particles.array("ids")))
        assert rows[:, 1].sum() > small_bin.count  # pairs and floor / wall contacts
    kept, saved = _relaid_median_speed(small_bin.path, histories=True)
    lost, _ = _relaid_median_speed(small_bin.path, histories=False)
    # With its springs the relaid bed is the saved one with the velocities zeroed: it moves as
    # the bin did when it was saved (median 4.5e-5 m/s, the settling threshold's residue;
    # 4.6e-5 measured after 0.25 ms), 1.5x allows for the zeroed velocities' rebound.
    assert kept <= 1.5 * saved
    # Without them each contact must slip back the spring it lost (|ht| ~ 3e-8 m) within a
    # contact period (~5e-5 s): ~6e-4 m/s; 3.3e-4 measured, 7x the value with springs.  3x
    # fails if the histories are dropped, or turned the wrong way round (7.0e-4 measured with
    # every ht and hr negated: twice the force error of none), or given to the wrong partner.
    assert lost >= 3 * kept


def test_a_layout_writes_each_pair_once_so_a_sphere_with_ten_contacts_fits(tmp_path):
    # A saved "bin" of eleven spheres: one touched by ten, five of them before it in x and five
    # after, each pair saved on the partner's row as the plugin writes it.  Laid out again, a
    # pair both of whose copies come in one call goes on one row only: from both ends the
    # centre's row would need 2 + 7 x 10 = 72 components, over the core's 64 (a 96 mm bin of
    # the seed's soil failed so, bench/dem_accuracy.py).
    r = 0.0015
    c = np.array([0.01, 0.01, 0.005])
    k = np.arange(10)
    dx = np.where(k % 2, 0.5, -0.5)  # five partners before the centre in x, five after
    th = 2 * np.pi * k / 10
    d = np.stack([dx, np.sqrt(1 - dx ** 2) * np.cos(th), np.sqrt(1 - dx ** 2) * np.sin(th)], 1)
    x = np.vstack([c, c + 2 * r * d])
    with pywear.Scene() as s:
        ids = np.asarray(s.particles.add(x, r, 0, 2550.0))
        rows = s.add_field("contact_history", "1", "particle", 9)
        rows[:] = 0
        ht = 1e-8 * (k[:, None] + 1) * np.array([1.0, -2.0, 3.0])  # seen from the partner
        for q in range(10):
            rows[q + 1, :] = [ids[q + 1], 1, ids[0], *ht[q], *(0.5 * ht[q])]
        rows[0, :2] = [ids[0], 0]
        s.text = ("[soil_bin]\nsoil = \"seed001_soil\"\nsize = [0.02, 0.02, 0.01]\nseed = 1\n"
                  "bed_height = 0.008\nparticle_density = 2550\n")
        s.save(str(tmp_path / "star.h5"))
    src = dem.SoilSource(tmp_path / "star.h5", margin=0)
    xs, rs, _ = src.take(0.02)
    with pywear.Scene() as s:
        new = np.asarray(s.particles.add(xs, rs, 0, 2550.0))
        assert src.hand_over(s, src.last, new) == 10  # each pair once
        out = np.array(s.field("contact_history"))
    # which saved sphere each copy is (the copies keep the saved positions: margin 0)
    was = np.array([int(np.argmin(np.linalg.norm(x - p, axis=1))) for p in xs])
    seen = {}
    for row in out:
        for q in range(int(row[1])):
            a, b = int(was[list(new).index(int(row[0]))]), int(was[list(new).index(
                int(row[2 + 7 * q]))])
            seen[frozenset((a, b))] = (a, row[3 + 7 * q: 6 + 7 * q])
    assert set(seen) == {frozenset((0, q)) for q in range(1, 11)}  # the ten pairs, once each
    for q in range(1, 11):  # the spring as seen from the row's sphere: turned on the centre's
        a, h = seen[frozenset((0, q))]
        assert np.array_equal(h, ht[q - 1] if a == q else -ht[q - 1])
    assert out.shape[1] <= 64 and int(out[was.tolist().index(0), 1]) == 5  # those after it


@needs_dem
def test_history_field_of_the_wrong_shape_is_refused_with_its_name():
    with pywear.Scene() as s:
        s.add_effect("dem", "dem", walls="0, 0, 0, 0, 0, 1", history_field="mine")
        s.particles.add([[0, 0, 0.002]], 0.0015, 0, 2550.0)
        s.add_field("mine", "1", "particle", 4)  # not 2 + 7 k components
        s.field("mine")[0, :] = (0, 1, 5, 0)
        s.setup()
        with pytest.raises(pywear.WearError, match="history_field = 'mine'.*2 \\+ 7 k"):
            s.run(1)


@needs_dem
def test_hold_distance_holds_what_is_beyond_it_and_nothing_nearer():
    # a still tool at the origin; two spheres in the air beyond sleep_distance: the one beyond
    # hold_distance is held where it is, the nearer one (not supported, so not asleep) falls
    with pywear.Scene() as s:
        s.add_effect("dem", "dem", duration=1e-3, sleep_distance=0.01, hold_distance=0.05)
        s.add_surface("tool", np.array([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0], [0.0, 0.01, 0.0]]),
                      np.array([[0, 1, 2]], dtype=np.int64))
        x0 = np.array([[0.1, 0.0, 0.01], [0.03, 0.0, 0.01]])
        s.particles.add(x0, 0.0015, 0, 2550.0)
        s.setup()
        s.run(10)
        x = np.array(s.particles.position)
        assert s.series("dem")["sleeping"][-1] == 1
    assert np.array_equal(x[0], x0[0])  # held: not moved at all
    # free fall over 10 ms: g t^2 / 2 = 4.905e-4 m; velocity Verlet is exact for a constant
    # force, so only round-off (1e-12 m) separates it
    assert x0[1, 2] - x[1, 2] == pytest.approx(0.5 * 9.81 * 0.01 ** 2, abs=1e-12)


@needs_dem
def test_tool_pass_refuses_a_hold_distance_that_would_hold_the_tool_s_soil(small_bin):
    with pytest.raises(pywear.RangeError, match="hold_distance = 0.005 m.*sleep_distance"):
        dem.tool_pass(dem.SoilSource(small_bin.path), dem.plate(0.008, 0.02, 45), speed=1.5,
                      depth=0.008, travel=0.01, window=(0.025, 0.03), sleep_distance=0.01,
                      hold_distance=0.005)


# ---- static angle test ---------------------------------------------------------------------
def _cone(alpha_deg, radius, n=4000, seed=3):
    # small spheres on the surface of a cone of base radius `radius` and slope alpha (uniform
    # per area): its silhouette from any side is a triangle with that slope
    rng = np.random.default_rng(seed)
    h = radius * math.tan(math.radians(alpha_deg))
    rho = radius * np.sqrt(rng.random(n))
    th = 2 * math.pi * rng.random(n)
    p = np.column_stack([rho * np.cos(th), rho * np.sin(th), h * (1 - rho / radius)])
    return p, np.full(n, 1e-5)


@pytest.mark.parametrize("alpha", [25.0, 35.69, 45.0])
def test_pile_angle_of_a_cone_is_its_slope(alpha):
    x, r = _cone(alpha, 0.04)
    mean, std, views, sides = dem.pile_angle(x, r, centre=(0, 0), bins=1e-3)
    assert views.shape == (6,) and sides.shape == (6, 2)
    # the highest of 4000 surface points in each 1 mm bin lies a little inside the true
    # silhouette (no point exactly on it): -0.1 deg measured, so 0.3 deg
    assert mean == pytest.approx(alpha, abs=0.3)
    assert std < 0.3


def test_pile_angle_refuses_a_flat_layer():
    # spheres rolled away into one layer: no slope to measure, an error rather than NaN
    g = np.arange(-10, 11) * 2e-3
    xy = np.array(np.meshgrid(g, g)).reshape(2, -1).T
    x = np.column_stack([xy, np.full(len(xy), 1e-3)])
    with pytest.raises(pywear.RangeError, match="no pile"):
        dem.pile_angle(x, np.full(len(x), 1e-3))


def test_pipe_faces_sit_at_the_inner_radius():
    nodes, tris = dem.pipe(0.046, 0.105, segments=24)
    mid = nodes[tris].mean(axis=1)  # face centroids: inner radius D/2 at every face
    # a face's centroid is at the apothem only on the face's midline: the two triangles of a
    # face average their 3 nodes, off the midline by 1/6 of a side: within 2 % of R
    rr = np.hypot(mid[:, 0], mid[:, 1])
    assert np.all(np.abs(rr - 0.023) < 0.02 * 0.023)
    assert nodes[:, 2].max() == 0.105 and nodes[:, 2].min() == 0.0


@needs_dem
def test_static_angle_reduced():
    # Reduced seed-001 static angle test: a 20 mm x 30 mm pipe (seed: 46 x 105 mm) lifted at
    # 0.1 m/s (seed: 0.01 m/s), ~290 spheres, ~6 s of CPU.  The seed measured 35.69 deg (std
    # 1.16 over six views).  This pile is 7 diameters across, so each silhouette edge is a few
    # spheres: the view-to-view std is 3-7 deg, and five runs (seeds 1-3 here, two more with
    # a looser fill) gave 33.9, 34.5, 40.6, 38.7, 40.8 deg: 37.7 +- 3.1 (std over runs).  The
    # band of +-7 deg around the seed's value is 2.3 of those stds.  Wrong physics fails it:
    # without rolling friction the spheres roll away and no pile is left (pile_angle raises).
    a = dem.static_angle(diameter=0.02, height=0.03, lift_speed=0.1, seed=1,
                         insert_fraction=0.3)
    assert a.count == a.fill_count  # nothing left the domain
    assert a.angle == pytest.approx(35.69, abs=7.0)
    assert np.all(np.isfinite(a.views))


@needs_dem
def test_calibrated_soil_is_table_2_with_the_calibrated_rolling_friction_and_piles_lower():
    # data/materials/soil/seed001_soil_calibrated.toml: Table 2 with the soil-soil rolling
    # friction calibrated on the full-size static angle test (docs/dem.md, "Calibrating the
    # rolling friction"; 0.2127 stood at 35.94 deg, Table 2's 0.3 at 43.5).  Everything else
    # must be seed001_soil's, exactly.
    table2 = pywear.materials.load("soil", "seed001_soil")
    cal = pywear.materials.load("soil", "seed001_soil_calibrated")
    assert cal["contact.soil.rolling_friction"] == 0.2127
    assert table2["contact.soil.rolling_friction"] == 0.3
    for key in table2.keys():
        if key not in ("contact.soil.rolling_friction", "description"):
            assert cal[key] == table2[key] and cal.unit(key) == table2.unit(key), key
    assert set(cal.keys()) == set(table2.keys())
    # The reduced pile (20 x 30 mm, ~300 spheres, ~3 s of CPU each) with either soil, the same
    # insertion.  Measured at these settings, seeds 1 / 2 / 3: Table 2 33.6 / 37.0 / 39.8 deg,
    # calibrated 22.0 / 25.4 / 34.3, lower by 11.6 / 11.6 / 5.5 (9.6 +- 3.5).  The margin of
    # 2 deg is 2.2 of those stds below the mean; if the file's rolling friction did not reach
    # the soil-soil pairs the two runs would be bit-identical (difference 0).  (The reduced
    # pile is far below the full size's 35.9 deg: too small to stand for it, docs/dem.md.)
    kw = dict(diameter=0.02, height=0.03, lift_speed=0.1, seed=1, insert_fraction=0.3,
              time_step_fraction=0.3)
    low = dem.static_angle(soil="seed001_soil_calibrated", **kw)
    high = dem.static_angle(soil="seed001_soil", **kw)
    assert low.count == low.fill_count and high.count == high.fill_count  # none left
    assert high.angle - low.angle > 2.0


@needs_dem
def test_a_sphere_with_twelve_neighbours_is_handed_its_springs_once_each(tmp_path):
    # An FCC cluster: a sphere touching 12 others, which touch 4 of each other (36 contacts).
    # The centre is added last, so its 12 pairs lie on its neighbours' rows (the lower ids), as
    # the effect writes them; handing them over from the centre's side alone would need a row
    # of 2 + 7 x 12 = 86 components, above the core's former 64 (tool_pass stopped with 'ncomp = 65'
    # on a 2 x coarse sweep bin before hand_over put each pair on its lower id's row).
    r, c = 0.0015, np.array([0.01, 0.01, 0.01])
    dirs = [(a, b, 0) for a in (1, -1) for b in (1, -1)] + \
        [(a, 0, b) for a in (1, -1) for b in (1, -1)] + [(0, a, b) for a in (1, -1) for b in (1, -1)]
    x = np.vstack([c + 2 * r * (1 - 1e-4) * np.array(d) / math.sqrt(2) for d in dirs] + [c])
    path = tmp_path / "cluster.h5"
    with pywear.Scene() as s:
        s.add_effect("dem", "dem", gravity_z=0.0, duration=1e-6, history_field="contact_history")
        s.particles.add(x, r, 0, 2550.0)
        s.setup()
        s.run(1)
        saved = np.array(s.field("contact_history"))
        s.text = ("[soil_bin]\nsoil = \"seed001_soil\"\nsize = [0.02, 0.02, 0.02]\nseed = 1\n"
                  "bed_height = 0.02\nparticle_density = 2550.0\n")
        s.save(str(path))
    assert saved[:, 1].sum() == 36 and saved[-1, 1] == 0  # all on the neighbours' rows
    src = dem.SoilSource(path, margin=0)
    xs, rs, _ = src.take(0.02)  # the cluster in x order: new ids, the centre no longer last
    with pywear.Scene() as s:
        s.add_effect("dem", "dem", gravity_z=0.0, duration=1e-6, history_field="contact_history")
        assert dem._add_without_overlap(s, xs, rs, 2550.0, -1.0, src) == 0
        rows = np.array(s.field("contact_history"))
        # every contact handed once (the exact count: a pair written twice or lost fails)
        assert src.handed == 36 and src.cut == 0 and rows[:, 1].sum() == 36
        assert rows.shape[1] <= 64  # fits even the core's former 64-component limit
        s.setup()
        s.run(1)  # the effect takes them: its own export holds the same 36
        assert np.array(s.field("contact_history"))[:, 1].sum() == 36
