"""pywear.dem helpers that need no scene."""
import math

import pytest

import pywear


def test_rayleigh_step_of_the_seed001_soil():
    # seed 001: R = 1.5 mm with size factor 0.95-1.05, 2550 kg/m^3, G = 1e8 Pa, nu = 0.3;
    # it prints T_R = 2.4426e-5 s (5 digits, so 1e-4 relative) and uses 15 % of it
    t = pywear.dem.rayleigh_timestep(0.95 * 1.5e-3, 2550.0, 1e8, 0.3)
    assert t == pytest.approx(2.4426e-5, rel=1e-4)
    assert 0.15 * t == pytest.approx(3.664e-6, rel=1e-3)


def test_rayleigh_step_scales_with_radius_and_wave_speed():
    # T_R is linear in R and in sqrt(rho/G): exact ratios up to round-off
    a = pywear.dem.rayleigh_timestep(1e-3, 2500.0, 1e8, 0.25)
    assert pywear.dem.rayleigh_timestep(2e-3, 2500.0, 1e8, 0.25) == pytest.approx(2 * a, rel=1e-15)
    assert pywear.dem.rayleigh_timestep(1e-3, 10000.0, 1e8, 0.25) == pytest.approx(2 * a, rel=1e-15)


@pytest.mark.parametrize("args, key", [((0.0, 2550.0, 1e8, 0.3), "radius"),
                                       ((1e-3, -1.0, 1e8, 0.3), "density"),
                                       ((1e-3, 2550.0, math.nan, 0.3), "shear_modulus"),
                                       ((1e-3, 2550.0, 1e8, 0.5), "poisson")])
def test_rayleigh_step_refuses_bad_input(args, key):
    with pytest.raises(ValueError, match=key):
        pywear.dem.rayleigh_timestep(*args)
