"""Dimensionless groups: values known by construction or computed by hand from 001's data."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drumflow.case.materials import get_fluid, get_material
from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.core.numbers import (
    critical_speed_rad_s,
    critical_speed_rpm,
    dimensionless_groups,
    froude_modified,
    froude_number,
    pore_pressure_number,
    psi_omega,
    rad_s_to_rpm,
    reynolds_number,
    rpm_to_rad_s,
    stokes_number,
)

R_001 = 0.075  # 001's drum radius, m
G_HAND = 9.81  # the g of the hand calculations below (passed explicitly; the default is 9.80665)
GLASS = get_material("glass")
WATER = get_fluid("water")

# physical speeds: zero, or |omega| >= 1e-6 rad/s (below that omega^2 R / g is subnormal and loses digits)
speeds = st.one_of(st.just(0.0), st.floats(min_value=1e-6, max_value=50.0), st.floats(min_value=-50.0, max_value=-1e-6))
radii = st.floats(min_value=1e-3, max_value=10.0)


def test_froude_is_one_at_the_critical_speed_of_a_point_particle():
    # omega_c = sqrt(g/R) makes omega^2 R / g = 1 exactly (d = 0).
    for radius in (0.01, 0.075, 2.5):
        assert froude_number(critical_speed_rad_s(radius), radius) == pytest.approx(1.0, rel=1e-14)


def test_critical_speed_uses_the_particle_centre_radius():
    # With a grain of diameter d its centre runs at R - d/2: omega_c^2 (R - d/2) = g, so Fr = R/(R - d/2).
    omega = critical_speed_rad_s(0.075, particle_diameter_m=0.002)
    assert omega == pytest.approx(math.sqrt(STANDARD_GRAVITY_M_S2 / 0.074), rel=1e-14)
    assert froude_number(omega, 0.075) == pytest.approx(0.075 / 0.074, rel=1e-14)
    # 75 mm radius, d = 0: sqrt(9.80665/0.075) = 11.43483 rad/s = 109.195 rpm.
    assert critical_speed_rpm(0.075) == pytest.approx(11.43483 * 60 / (2 * math.pi), rel=1e-5)


def test_default_g_is_the_standard_acceleration_of_gravity():
    # CGPM 1901: g_n = 9.80665 m/s2, spelled once in drumflow.core.constants
    assert STANDARD_GRAVITY_M_S2 == 9.80665
    assert froude_number(1.0, 9.80665) == 1.0


@given(speeds, radii)
def test_psi_omega_squared_is_froude(omega, radius):
    assert psi_omega(omega, radius) ** 2 == pytest.approx(froude_number(omega, radius), rel=1e-12, abs=1e-300)


@given(speeds, radii, st.floats(min_value=100.0, max_value=2e4))
def test_modified_froude_is_sqrt_froude_without_fluid(omega, radius, rho_s):
    # 001 eq 15 with rho_f = 0: sqrt(rho_s omega^2 R / (g rho_s)) = sqrt(Fr).
    assert froude_modified(omega, radius, rho_s, 0.0) == pytest.approx(
        math.sqrt(froude_number(omega, radius)), rel=1e-12, abs=1e-300
    )


def test_modified_froude_by_hand_pom_in_water_20_rpm():
    # omega = 2 pi 20/60 = 2.094395 rad/s; Fr = 4.386491 * 0.075 / 9.81 = 0.0335359;
    # rho_s/(rho_s - rho_f) = 1382 / 384.2 = 3.597085; Fr* = sqrt(0.120631) = 0.347320.
    value = froude_modified(rpm_to_rad_s(20.0), R_001, 1382.0, 997.8, g=G_HAND)
    assert value == pytest.approx(0.347320, rel=1e-5)


def test_stokes_number_by_hand_glass_in_water():
    # 001 Fig. 5: St = d^1.5 sqrt(drho g rho_s) / (18 eta). d^1.5 = (2e-3)^1.5 = 8.94427e-5;
    # drho g rho_s = 1365.2 * 9.81 * 2363 = 3.164674e7, sqrt = 5625.54; product 0.503167;
    # 18 eta = 0.01719; St = 29.271.
    value = stokes_number(GLASS.particle_diameter_m, GLASS.particle_density_kg_m3, WATER.density_kg_m3, WATER.viscosity_pa_s,
                          g=G_HAND)
    assert value == pytest.approx(29.271, rel=1e-4)


def test_reynolds_number_by_hand_glass_in_water_10_rpm():
    # Re = rho_f omega R d / mu_f = 997.8 * 1.047198 * 0.075 * 0.002 / 9.55e-4 = 0.156734 / 9.55e-4 = 164.12.
    value = reynolds_number(rpm_to_rad_s(10.0), R_001, GLASS.particle_diameter_m, WATER.density_kg_m3, WATER.viscosity_pa_s)
    assert value == pytest.approx(164.12, rel=1e-4)


def test_pore_pressure_number_by_hand():
    # 001 eq 16 with p_f = 100 Pa, glass in water at 10 rpm: Re^(1/2) = 12.8109;
    # sqrt(997.8 * 1365.2) = 1167.13; * 9.81 * 0.002 = 22.8991; K = 100 / (12.8109 * 22.8991) = 0.34088.
    value = pore_pressure_number(100.0, rpm_to_rad_s(10.0), R_001, 2e-3, 2363.0, 997.8, 9.55e-4, g=G_HAND)
    assert value == pytest.approx(0.34088, rel=1e-4)


def test_rpm_conversions():
    assert rpm_to_rad_s(60.0) == pytest.approx(2 * math.pi, rel=1e-15)
    assert rad_s_to_rpm(2 * math.pi) == pytest.approx(60.0, rel=1e-15)
    arr = np.array([5.0, 10.0, 20.0])
    np.testing.assert_allclose(rad_s_to_rpm(rpm_to_rad_s(arr)), arr, rtol=1e-15)


def test_groups_broadcast_over_arrays():
    omega = rpm_to_rad_s(np.array([5.0, 10.0, 20.0]))
    fr = froude_number(omega, R_001)
    assert fr.shape == (3,)
    np.testing.assert_allclose(fr, omega**2 * R_001 / STANDARD_GRAVITY_M_S2)
    np.testing.assert_allclose(froude_modified(omega, R_001, 2363.0, np.array([1.19, 997.8, 0.0]))[2], np.sqrt(fr[2]))


def test_dimensionless_groups_dict():
    groups = dimensionless_groups(R_001, rpm_to_rad_s(10.0), 2e-3, 2363.0, 997.8, 9.55e-4, g=G_HAND)
    assert set(groups) == {
        "froude", "froude_modified", "psi_omega", "stokes", "reynolds",
        "critical_speed_rad_s", "critical_rpm", "speed_fraction_of_critical",
    }
    assert all(isinstance(v, float) for v in groups.values())
    assert groups["psi_omega"] ** 2 == pytest.approx(groups["froude"])
    assert groups["critical_speed_rad_s"] == pytest.approx(math.sqrt(9.81 / 0.074))
    assert groups["speed_fraction_of_critical"] == pytest.approx(rpm_to_rad_s(10.0) / math.sqrt(9.81 / 0.074))
    assert groups["critical_rpm"] == pytest.approx(rad_s_to_rpm(groups["critical_speed_rad_s"]))
    assert groups["stokes"] == pytest.approx(29.271, rel=1e-4)
    assert groups["reynolds"] == pytest.approx(164.12, rel=1e-4)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: froude_modified(1.0, 0.075, 1000.0, 1200.0), "fluid_density"),
        (lambda: froude_modified(1.0, 0.075, 1000.0, 1000.0), "fluid_density"),
        (lambda: froude_number(1.0, -0.075), "radius_m"),
        (lambda: froude_number(float("nan"), 0.075), "omega_rad_s"),
        (lambda: stokes_number(2e-3, 2363.0, 997.8, 0.0), "fluid_viscosity_pa_s"),
        (lambda: stokes_number(-2e-3, 2363.0, 997.8, 1e-3), "particle_diameter_m"),
        (lambda: reynolds_number(1.0, 0.075, 2e-3, -1.0, 1e-3), "fluid_density"),
        (lambda: pore_pressure_number(10.0, 0.0, 0.075, 2e-3, 2363.0, 997.8, 1e-3), "omega_rad_s"),
        (lambda: pore_pressure_number(10.0, 1.0, 0.075, 2e-3, 2363.0, 0.0, 1e-3), "fluid_density"),
        (lambda: critical_speed_rad_s(0.075, particle_diameter_m=0.2), "particle_diameter_m"),
        (lambda: critical_speed_rad_s(0.075, g=0.0), "g"),
    ],
)
def test_nonphysical_input_names_the_argument(call, name):
    with pytest.raises(ValueError, match=name):
        call()


@settings(max_examples=50)
@given(speeds, radii, st.floats(min_value=1100.0, max_value=2e4), st.floats(min_value=0.0, max_value=1000.0))
def test_buoyancy_raises_the_modified_froude_number(omega, radius, rho_s, rho_f):
    # rho_s/(rho_s - rho_f) >= 1, so Fr* >= sqrt(Fr), equality only without fluid.
    assert froude_modified(omega, radius, rho_s, rho_f) >= math.sqrt(froude_number(omega, radius)) * (1 - 1e-12)
