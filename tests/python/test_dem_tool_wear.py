"""pywear.dem.tool_pass's wear outputs: the tool's per-triangle sums over the test zone (F_n x
slip, slip, normal impulse, contacts begun), and the Archard depth derived from them
(archard_wear).  The closed-form scene: one sphere resting on a horizontal tool triangle that
slides under it, so F_n = m g and the slip velocity falls linearly (Coulomb sliding with
rolling friction).  Skipped when the dem plugin is not built."""
import math

import numpy as np
import pytest

import pywear
from pywear import dem, materials
from pywear.errors import ArgumentError, RangeError
from plugin_marks import needs_plugin


needs_dem = needs_plugin("dem")

G = 9.81          # m/s^2, the dem effect's default gravity
R = 1.5e-3        # m, the sphere
RHO = 2550.0      # kg/m^3, seed001_soil
SPEED = 1.0       # m/s, the tool
PLATE_Z = 6e-3    # m, the tool's plane: bed_height 12 mm - depth 6 mm
X_SPHERE = 0.02   # m, in the source bin
MARGIN = 4 * R    # m, SoilSource's default: its interior starts here


def _one_sphere_bin(path):
    """A 'bin' of one sphere lying on the tool's plane at the Hertz static overlap, in the
    layout soil_bin saves (tool_pass reads only the particles and the [soil_bin] text)."""
    soil = materials.load("soil", "seed001_soil")
    steel = materials.load("steel", "65Mn")
    e_soil = 2 * soil.real("elastic.shear_modulus") * (1 + soil.real("elastic.poisson_ratio"))
    e_star = 1 / ((1 - soil.real("elastic.poisson_ratio") ** 2) / e_soil
                  + (1 - steel.real("elastic.poisson_ratio") ** 2)
                  / steel.real("elastic.youngs_modulus"))
    m = 4 / 3 * math.pi * R ** 3 * RHO
    # Hertz on a plane: m g = 4/3 E* sqrt(R) delta^1.5 (8e-8 m: starting at rest there)
    delta = (3 * m * G / (4 * e_star * math.sqrt(R))) ** (2 / 3)
    with pywear.Scene() as s:
        s.particles.add([(X_SPHERE, 0.01, PLATE_Z + R - delta)], R, 0, RHO)
        s.text = ("[soil_bin]\nsoil = \"seed001_soil\"\nsize = [0.08, 0.02, 0.02]\nseed = 1\n"
                  f"bed_height = 0.012\nparticle_density = {RHO}\n")
        s.save(str(path))
    return m


def _tool():
    """A horizontal triangle, 16 mm wide at its front edge (x = 0), its apex 40 mm behind on
    y = 0, where the sphere slides (its projection stays inside it, > R from its edges), and a
    second triangle beside it that the sphere never touches (> 4 mm away)."""
    nodes = np.array([(0.0, -0.008, 0.0), (0.0, 0.008, 0.0), (-0.04, 0.0, 0.0),
                      (-0.04, 0.008, 0.0)])
    return nodes, np.array([(0, 1, 2), (1, 3, 2)])


def _pass(path, zones, **kw):
    x = X_SPHERE - MARGIN + R  # where tool_pass lays the sphere out (its slab starts at R)
    start = x + 0.004          # the front edge 4 mm ahead: 4-14 mm over the 10 ms
    return dem.tool_pass(dem.SoilSource(path), _tool(), SPEED, 0.006, 0.01, start=start,
                         zones=dem.Zones(start + zones[0], start + zones[1]), **kw)


@pytest.fixture(scope="module")
def sphere(tmp_path_factory):
    path = tmp_path_factory.mktemp("wear") / "one.h5"
    return path, _one_sphere_bin(path)


@needs_dem
def test_one_sliding_sphere_gives_its_weight_times_the_closed_form_slip(sphere):
    path, m = sphere
    # the test zone: outer steps 6-15 of 20 (0.5 ms each): t from 3 to 8 ms, the difference
    # of the accumulators read after steps 6 and 16
    r = _pass(path, (0.003, 0.008))
    t1, t2 = 0.003, 0.008
    assert r.test_rows == 10
    assert r.test_duration == pytest.approx(t2 - t1, rel=1e-9)  # whole substeps: rounding
    assert r.test_travel == pytest.approx(SPEED * (t2 - t1), rel=1e-9)
    # the plate slides under the sphere: friction mu m g accelerates it (a = mu g) and spins
    # it (r w' = 5/2 mu g), rolling friction mu_r m g r slows the spin (-5/2 mu_r g), so the
    # slip speed falls as v - a_s t, a_s = g (3.5 mu - 2.5 mu_r), steel-soil mu 0.64, mu_r 0.2
    # (65Mn.toml), still sliding at 10 ms (it would stick at 58 ms)
    steel = materials.load("steel", "65Mn")
    mu = steel.real("contact.soil.static_friction")
    mu_r = steel.real("contact.soil.rolling_friction")
    a_s = G * (3.5 * mu - 2.5 * mu_r)
    slip = SPEED * (t2 - t1) - 0.5 * a_s * (t2 ** 2 - t1 ** 2)
    # 1e-4 (measured 7e-6; without the rolling term it is 3 % off): the lever arms are
    # R - delta, not R (5e-5), the tangential spring's onset before sliding (8e-8 m of 4.5 mm)
    # and the substep sum of a linear speed (a_s dt / 2v, 3e-5)
    assert r.tri_slip[0] == pytest.approx(slip, rel=1e-4)
    # F_n = m g while it rests on the plate: F_n x slip = m g x slip.  It starts at rest at
    # the static overlap, so it does not oscillate: measured 5e-15; 1e-9 allows an overlap a
    # little off the effect's own (an oscillation damped by e = 0.5 long before 3 ms)
    assert r.tri_slip_force[0] == pytest.approx(m * G * r.tri_slip[0], rel=1e-9)
    # momentum: the plate carries the weight, the normal impulse is m g (t2 - t1) (same 1e-9)
    assert r.tri_impulse[0] == pytest.approx(m * G * (t2 - t1), rel=1e-9)
    # and it is the series' vertical force integrated over the test zone's rows: the contact
    # normal is exactly z on a horizontal face, so the two sums agree to rounding (1e-12)
    test = r.zone == 1
    fz_dt = -np.sum(r.vertical_series[test]) * 5e-4
    assert r.tri_impulse.sum() == pytest.approx(fz_dt, rel=1e-12)
    assert np.sum(r.normal_force_series[test]) * 5e-4 == pytest.approx(fz_dt, rel=1e-12)
    assert np.sum(r.slip_force_series[test]) == pytest.approx(r.tri_slip_force.sum(), rel=1e-12)
    # the contact began before the test zone: none begins inside it; nothing on triangle 1
    assert r.tri_contacts.tolist() == [0.0, 0.0]
    assert r.tri_slip[1] == r.tri_slip_force[1] == r.tri_impulse[1] == 0.0
    # Archard with seed 001's W: depth = W F_n slip / area on the one triangle; AW, the
    # area-weighted mean over the tool, is the same volume over both areas (exact arithmetic)
    a0, a1 = 0.5 * 0.016 * 0.04, 0.5 * 0.008 * 0.04
    assert r.tri_area == pytest.approx([a0, a1], rel=1e-12)
    w = 0.8e-12
    assert r.wear_constant == w
    assert r.wear_depth[0] == pytest.approx(w * r.tri_slip_force[0] / a0, rel=1e-12)
    assert r.wear_depth[1] == 0.0
    assert r.aw == pytest.approx(w * r.tri_slip_force[0] / (a0 + a1), rel=1e-12)
    assert r.aw_per_metre == pytest.approx(r.aw / r.test_travel, rel=1e-12)
    assert r.wear_rate == pytest.approx(r.tri_slip_force.sum() / r.test_travel, rel=1e-12)
    # another W scales it
    assert r.archard(2 * w).aw == pytest.approx(2 * r.aw, rel=1e-12)


@needs_dem
def test_a_test_zone_from_the_first_step_sums_the_same_without_accumulate(
        sphere):
    path, m = sphere
    r = _pass(path, (0.0, 0.01))  # every step in the test zone: t from 0 to 10 ms
    assert r.test_rows == 20
    # the sphere touches the plate when the pass is set up (the effect's first force pass), so
    # its contact is not one begun during the pass: none is counted, on either triangle
    assert r.tri_contacts.tolist() == [0.0, 0.0]
    # the weight from t = 0, where the sphere starts at rest at the static overlap (1e-9 as
    # above: any start off it adds m v_z, which it has not)
    assert r.tri_impulse[0] == pytest.approx(m * G * 0.01, rel=1e-9)
    # the same sums from the per-step accumulators (accumulate off), added up step by step:
    # the same contacts, so equal to the rounding of 20 sums (1e-12)
    q = _pass(path, (0.0, 0.01), accumulate=False)
    for a, b in ((r.tri_slip_force, q.tri_slip_force), (r.tri_slip, q.tri_slip),
                 (r.tri_impulse, q.tri_impulse), (r.tri_contacts, q.tri_contacts)):
        assert a == pytest.approx(b, rel=1e-12, abs=0)


def test_archard_wear_is_w_times_slip_force_over_area():
    # three triangles: depth_i = W fs_i / A_i; AW = W sum fs / sum A (a volume over an area)
    wear = dem.archard_wear([2.0, 0.0, 1.0], [1e-4, 2e-4, 1e-4], 1e-12, travel=0.5)
    assert wear.depth.tolist() == pytest.approx([2e-8, 0.0, 1e-8], rel=1e-12)
    assert wear.aw == pytest.approx(3e-12 / 4e-4, rel=1e-12)
    assert wear.depth_max == pytest.approx(2e-8, rel=1e-12)
    assert wear.volume == pytest.approx(3e-12, rel=1e-12)
    assert wear.wear_rate == pytest.approx(6.0, rel=1e-12)       # N m / m
    assert wear.aw_per_metre == pytest.approx(wear.aw / 0.5, rel=1e-12)
    assert dem.archard_wear([1.0], [1.0], 1e-12).wear_rate is None  # no travel: no rates


@pytest.mark.parametrize("w", [0.0, -1e-12, 2e-6, float("nan"), float("inf"), True, "1e-12"])
def test_archard_wear_refuses_a_wear_constant_outside_its_range(w):
    with pytest.raises(RangeError, match=r"wear_constant = .* m\^2/N: must be in \(0, 1e-06\]"):
        dem.archard_wear([1.0], [1.0], w)


@pytest.mark.parametrize("kw, match", [
    (dict(slip_force=[1.0, -1.0], area=[1.0, 1.0]), r"slip_force\[1\] = -1.0 N m: must be a "
                                                    r"finite number >= 0"),
    (dict(slip_force=[1.0, float("nan")], area=[1.0, 1.0]), r"slip_force\[1\] = nan N m"),
    (dict(slip_force=[1.0, 1.0], area=[1.0, 0.0]), r"area\[1\] = 0.0 m\^2: every triangle "
                                                   r"needs a finite area > 0"),
    (dict(slip_force=[1.0], area=[1.0], travel=0.0), r"travel = 0.0 m: must be a finite "
                                                     r"number > 0"),
])
def test_archard_wear_refuses_bad_sums_areas_and_travel_naming_them(kw, match):
    with pytest.raises(RangeError, match=match):
        dem.archard_wear(wear_constant=1e-12, **kw)


def test_archard_wear_needs_one_area_per_triangle():
    with pytest.raises(ArgumentError, match=r"one value per triangle"):
        dem.archard_wear([1.0, 2.0], [1.0], 1e-12)


@needs_dem
def test_tool_pass_refuses_a_bad_wear_constant_and_a_degenerate_triangle(
        sphere):
    path, _ = sphere
    with pytest.raises(RangeError, match=r"tool_pass: wear_constant = 0 m\^2/N: must be in"):
        _pass(path, (0.0, 0.01), wear_constant=0)
    nodes, tris = _tool()
    flat = (nodes, np.array([(0, 1, 2), (0, 0, 2)]))  # a repeated node: no area
    with pytest.raises(RangeError, match=r"tool triangle 1 has area 0.0 m\^2"):
        dem.tool_pass(dem.SoilSource(path), flat, SPEED, 0.006, 0.01)
    # a test zone beyond the travel holds no outer step: no wear over no travel, and no rate
    # per metre (None, not a division by zero)
    r = _pass(path, (0.02, 0.03))
    assert r.test_rows == 0 and r.test_travel == 0.0 and r.aw == 0.0
    assert r.aw_per_metre is None and r.wear_rate is None and r.wear_volume_rate is None
