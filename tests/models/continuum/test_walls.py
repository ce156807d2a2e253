"""Johnson-Jackson wall (002 eq 33) and its granular-energy condition (Johnson & Jackson 1987)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from drumflow.models.continuum.closures import walls
from drumflow.models.continuum.closures.base import NoSlipWall

# u = 0.1 m/s, phi = 0.6, phi_max = 0.63, rho_s = 2500, g0 = 10, Theta = 1e-4, spec = 0.1,
# N_f = 100 Pa, tan(delta) = 0.4
COLL = math.pi * math.sqrt(3) / 6 * 0.1 * (0.6 / 0.63) * 2500 * 10 * 0.01  # = 21.5929 Pa s/m


def test_shear_stress_hand_value():
    assert COLL == pytest.approx(21.5929, rel=1e-5)
    tau = walls.johnson_jackson_shear_stress(0.1, 0.6, 1e-4, 2500.0, 10.0, 0.63, 0.1, 100.0, 0.4, 0.0)
    # -21.5929 * 0.1 - 100 * 0.4 = -42.15929
    assert tau == pytest.approx(-COLL * 0.1 - 40.0, rel=1e-12)
    assert tau == pytest.approx(-42.1593, rel=1e-5)
    # opposes the slip: odd in u
    assert walls.johnson_jackson_shear_stress(-0.1, 0.6, 1e-4, 2500.0, 10.0, 0.63, 0.1, 100.0, 0.4, 0.0) == -tau


def test_zero_slip_gives_zero_stress():
    args = (0.6, 1e-4, 2500.0, 10.0, 0.63, 0.1, 100.0, 0.4)
    assert walls.johnson_jackson_shear_stress(0.0, *args, 0.0) == 0.0
    assert walls.johnson_jackson_shear_stress(0.0, *args, 1e-6) == 0.0
    # regularised sign: continuous through zero
    assert abs(walls.johnson_jackson_shear_stress(1e-9, *args, 1e-6)) < 40.0 * 1e-3 + 1e-6


def test_heat_flux_hand_value_and_equilibrium():
    # heating 21.5929 * 0.1^2 = 0.215929 ; loss pi sqrt3/4 (0.6/0.63) (1 - 0.81) 2500 * 10 * 1e-6 = 0.00615396
    loss = math.pi * math.sqrt(3) / 4 * (0.6 / 0.63) * 0.19 * 2500 * 10 * 1e-6
    q = walls.johnson_jackson_heat_flux(0.1, 0.6, 1e-4, 2500.0, 10.0, 0.63, 0.1, 0.9)
    assert q == pytest.approx(COLL * 0.01 - loss, rel=1e-12)
    assert q == pytest.approx(0.209775, rel=1e-5)
    # no slip: pure dissipation, negative
    assert walls.johnson_jackson_heat_flux(0.0, 0.6, 1e-4, 2500.0, 10.0, 0.63, 0.1, 0.9) == pytest.approx(-loss)
    # q = 0 at Theta = 2 spec u^2 / (3 (1 - e_w^2)) = 2*0.1*0.01/(3*0.19) = 0.00350877
    th = walls.johnson_jackson_equilibrium_temperature(0.1, 0.1, 0.9)
    assert th == pytest.approx(0.002 / 0.57, rel=1e-12)
    assert walls.johnson_jackson_heat_flux(0.1, 0.6, th, 2500.0, 10.0, 0.63, 0.1, 0.9) == pytest.approx(0.0, abs=1e-12)


@settings(max_examples=50, deadline=None)
@given(st.floats(-2.0, 2.0), st.floats(0.0, 0.63), st.floats(0.0, 1.0), st.floats(0.0, 1000.0))
def test_wall_stress_always_opposes_slip(u, phi, theta, normal):
    tau = walls.johnson_jackson_shear_stress(u, phi, theta, 2500.0, 5.0, 0.63, 0.5, normal, 0.4, 0.0)
    assert tau * u <= 0.0
    # bounded by the Coulomb part plus the collisional drag
    coll = math.pi * math.sqrt(3) / 6 * 0.5 * (phi / 0.63) * 2500.0 * 5.0 * math.sqrt(theta)
    assert abs(tau) <= coll * abs(u) + 0.4 * normal + 1e-9


def test_wall_closures():
    assert NoSlipWall().velocity_condition == "dirichlet"
    assert np.all(NoSlipWall().shear_stress(np.ones(3), 0.6, 0.0, 1.0, 100.0) == 0.0)
    jj = walls.JohnsonJacksonWall(rho_s=2500.0, phi_max=0.63, specularity=0.1, wall_friction=0.4, slip_reg=0.0)
    assert jj.velocity_condition == "stress"
    assert jj.shear_stress(0.1, 0.6, 1e-4, 10.0, 100.0) == pytest.approx(-COLL * 0.1 - 40.0)
    with pytest.raises(ValueError):
        walls.JohnsonJacksonWall(rho_s=2500.0, phi_max=0.63, specularity=1.5)
