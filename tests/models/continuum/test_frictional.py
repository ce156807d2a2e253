"""Frictional stresses (002 eqs 29-32): the friction coefficient each really imposes."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from drumflow.models.continuum.closures import frictional as fr
from drumflow.models.continuum.closures import kinetic_theory as kt
from drumflow.models.continuum.closures.base import SolidState

SIN_285 = math.sin(28.5 * math.pi / 180.0)  # = 0.4771587603


@settings(max_examples=60, deadline=None)
@given(st.floats(1e-3, 1e6), st.floats(1e-4, 1e3))
def test_schaeffer_imposes_sin_phi_exactly(p, gamma):
    # eta = p sin(phi) / (2 sqrt(I_2D)) with sqrt(I_2D) = gamma/2 -> |tau|/p = eta gamma / p = sin(phi)
    eta = fr.schaeffer_viscosity(p, gamma, SIN_285, 0.0, math.inf)
    assert eta * gamma / p == pytest.approx(SIN_285, rel=1e-13)
    assert fr.imposed_friction_schaeffer(SIN_285, gamma, 0.0) == pytest.approx(SIN_285, rel=1e-15)


def test_schaeffer_caps_the_slope_at_atan_sin_phi():
    # atan(sin 28.5 deg) = atan(0.47716) = 25.51 deg, below the 31-39 deg of 001's drums
    assert fr.max_slope_angle_deg(SIN_285) == pytest.approx(25.5085, abs=1e-3)
    # a Schaeffer bed stands at 33.7 deg only with phi = asin(tan 33.7 deg) = asin(0.66692) = 41.83 deg
    assert fr.max_slope_angle_deg(math.sin(math.radians(41.83))) == pytest.approx(33.7, abs=0.01)
    # regularised, it never exceeds sin(phi)
    for gamma in (1e-5, 1e-3, 1.0):
        assert fr.imposed_friction_schaeffer(SIN_285, gamma, 1e-3) < SIN_285


def test_johnson_jackson_pressure_hand_value():
    # phi = 0.6: 0.05 * (0.1)^2 / (0.035)^5 = 5e-4 / 5.2521875e-8 = 9519.9 Pa (phi_max 0.635)
    assert fr.johnson_jackson_pressure(0.6, 0.05, 2.0, 5.0, 0.5, 0.635, 1e-9) == pytest.approx(
        5e-4 / 5.2521875e-8, rel=1e-12
    )
    # phi_max 0.735: 5e-4 / 0.135^5 = 5e-4 / 4.48403e-5 = 11.1507 Pa
    assert fr.johnson_jackson_pressure(0.6, 0.05, 2.0, 5.0, 0.5, 0.735, 1e-9) == pytest.approx(11.1507, rel=1e-5)
    assert fr.johnson_jackson_pressure(0.5, 0.05, 2.0, 5.0, 0.5, 0.635, 1e-9) == 0.0
    # OpenFOAM Schaeffer pressure: 1e24 * 0.1^10 = 1e14 Pa
    assert fr.schaeffer_pressure(0.6, 0.5) == pytest.approx(1e14)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.0, 0.634), st.floats(0.0, 0.634))
def test_johnson_jackson_pressure_monotone(a, b):
    lo, hi = sorted((a, b))
    p = [fr.johnson_jackson_pressure(x, 0.05, 2.0, 5.0, 0.5, 0.635, 1e-9) for x in (lo, hi)]
    assert 0.0 <= p[0] <= p[1]


def test_johnson_jackson_and_linear_imposed_ratios():
    # plastic: |tau_fr| = p_fr sin(phi), independent of the rate
    for gamma in (0.1, 1.0, 10.0):
        eta = fr.johnson_jackson_viscosity(200.0, gamma, SIN_285, 0.0, math.inf)
        assert eta * gamma == pytest.approx(200.0 * SIN_285, rel=1e-13)
    # OpenFOAM's literal eq 30: eta = 0.5 s * p_fr sin(phi) -> tau/p_fr = 0.5 sin(phi) gamma
    assert fr.johnson_jackson_viscosity_openfoam(200.0, SIN_285, 0.5) == pytest.approx(100.0 * SIN_285)
    # linear (002 eq 32): eta = eps p -> tau/p = eps gamma: zero at rest
    assert fr.linear_viscosity(300.0, 0.02) == pytest.approx(6.0)
    assert fr.linear_viscosity(300.0, 0.02) * 0.0 / 300.0 == 0.0


def test_kinetic_theory_plus_frictional_is_a_sum():
    ktc = kt.KineticTheoryStress(rho_s=2500.0, d=0.002, restitution=0.9, phi_max=0.635)
    sch = fr.SchaefferStress(friction_angle_deg=28.5, phi_max=0.635, shear_rate_reg=0.0)
    jj = fr.JohnsonJacksonStress(friction_angle_deg=28.5, phi_max=0.635, shear_rate_reg=0.0)
    total = ktc + sch
    assert total.names == ("kinetic_theory", "schaeffer")
    assert total.extra_fields == ("granular_temperature",)
    state = SolidState(
        phi=np.array([0.45, 0.6]), shear_rate=np.array([5.0, 2.0]), granular_temperature=np.array([1e-3, 1e-4])
    )
    s = total.evaluate(state)
    p_kt = kt.solid_pressure(state.phi, state.granular_temperature, 2500.0, 0.9, 0.635, 1e-6)
    p_fr = fr.johnson_jackson_pressure(state.phi, 0.05, 2.0, 5.0, 0.5, 0.635, 1e-6)
    assert p_fr[0] == 0.0 and p_fr[1] > 0.0  # below / above phi_min_fr = 0.5
    assert s.pressure == pytest.approx(p_kt + p_fr, rel=1e-12)
    eta_kt = kt.shear_viscosity(state.phi, state.granular_temperature, 2500.0, 0.002, 0.9, 0.635, 1e-6)
    # Schaeffer with the total pressure (004 eq 19): + p_s sin(phi)/gamma
    assert s.viscosity == pytest.approx(eta_kt + (p_kt + p_fr) * SIN_285 / state.shear_rate, rel=1e-12)
    # Johnson-Jackson with its own pressure: tau_fr / p_s = sin(phi) p_fr/p_s <= sin(phi)
    s2 = (ktc + jj).evaluate(state)
    tau_fr = (s2.viscosity - eta_kt) * state.shear_rate
    assert tau_fr == pytest.approx(p_fr * SIN_285, rel=1e-12, abs=1e-12)
    assert np.all(tau_fr <= SIN_285 * s2.pressure)


def test_frictional_validation():
    with pytest.raises(ValueError):
        fr.SchaefferStress(friction_angle_deg=0.497)  # radians given as degrees
    with pytest.raises(ValueError):
        fr.LinearStress()  # epsilon has no value in the sources: must be given
    with pytest.raises(ValueError):
        fr.SchaefferStress(pressure_law="unknown")
