"""mu(I) rheology and the 001 eq 11 pressure against hand values; limits; regularisation."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from drumflow.models.continuum.closures import mu_i
from drumflow.models.continuum.closures.base import SolidState

EQ11 = (0.57, 0.635, 0.05e9, 3.0, 5.0, 1e-9)


def test_eq11_as_printed():
    # phi = 0.6: 5e7 * 0.03^3 / 0.035^5 = 5e7 * 2.7e-5 / 5.2521875e-8 = 2.57036e10 Pa
    assert 0.035**5 == pytest.approx(5.2521875e-8)
    assert mu_i.solid_pressure_eq11(0.6, *EQ11) == pytest.approx(5e7 * 2.7e-5 / 5.2521875e-8, rel=1e-12)
    assert mu_i.solid_pressure_eq11(0.6, *EQ11) == pytest.approx(2.57036e10, rel=1e-5)
    # zero below and at phi_min, as printed (the trap of the dilated layer)
    assert mu_i.solid_pressure_eq11(0.5, *EQ11) == 0.0
    assert mu_i.solid_pressure_eq11(0.57, *EQ11) == 0.0
    # the bed carries ~600 Pa just above phi_min: 5e7 * 2.5e-4^3 / 0.06475^5 = 683 Pa
    assert mu_i.solid_pressure_eq11(0.57025, *EQ11) == pytest.approx(5e7 * 2.5e-4**3 / 0.06475**5, rel=1e-9)


def test_eq11_finite_at_and_beyond_phi_max():
    p = mu_i.solid_pressure_eq11(0.64, 0.57, 0.635, 5e7, 3.0, 5.0, 1e-6)
    # floored gap: 5e7 * 0.07^3 / (1e-6)^5 = 1.715e34
    assert p == pytest.approx(5e7 * 0.07**3 / 1e-30, rel=1e-9)
    assert math.isfinite(p)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 0.634), st.floats(0.0, 0.634))
def test_eq11_nonnegative_and_monotone(a, b):
    lo, hi = sorted((a, b))
    p_lo, p_hi = mu_i.solid_pressure_eq11(lo, *EQ11), mu_i.solid_pressure_eq11(hi, *EQ11)
    assert 0.0 <= p_lo <= p_hi


def test_inertial_number_and_mu_hand_values():
    # gamma_dot = 10 1/s, d = 2 mm, p = 100 Pa, rho_s = 2500: sqrt(p/rho) = 0.2 m/s, I = 0.02/0.2 = 0.1
    assert mu_i.inertial_number(10.0, 0.002, 100.0, 2500.0) == pytest.approx(0.1, rel=1e-12)
    # mu = 0.38 + 0.26 / (0.279/0.1 + 1) = 0.38 + 0.26/3.79 = 0.448602
    assert mu_i.friction_coefficient(0.1, 0.38, 0.64, 0.279) == pytest.approx(0.38 + 0.26 / 3.79, rel=1e-12)
    assert mu_i.friction_coefficient(0.1, 0.38, 0.64, 0.279) == pytest.approx(0.448602, rel=1e-6)
    # no pressure, shearing: I = inf -> mu_d ; no shear: I = 0 -> mu_s
    assert mu_i.inertial_number(1.0, 0.002, 0.0, 2500.0) == math.inf
    assert mu_i.friction_coefficient(math.inf, 0.38, 0.64, 0.279) == 0.64
    assert mu_i.inertial_number(0.0, 0.002, 100.0, 2500.0) == 0.0


def test_mu_limits():
    assert mu_i.friction_coefficient(1e-12, 0.38, 0.64, 0.279) == pytest.approx(0.38, abs=1e-11)
    assert mu_i.friction_coefficient(0.0, 0.38, 0.64, 0.279) == 0.38
    assert mu_i.friction_coefficient(1e12, 0.38, 0.64, 0.279) == pytest.approx(0.64, abs=1e-12)
    # I = I0 gives the midpoint
    assert mu_i.friction_coefficient(0.279, 0.38, 0.64, 0.279) == pytest.approx(0.51)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 100.0), st.floats(0.0, 100.0))
def test_mu_monotone_and_bounded(a, b):
    lo, hi = sorted((a, b))
    m_lo = mu_i.friction_coefficient(lo, 0.38, 0.64, 0.279)
    m_hi = mu_i.friction_coefficient(hi, 0.38, 0.64, 0.279)
    assert 0.38 <= m_lo <= m_hi <= 0.64


def test_effective_viscosity_hand_values():
    args = (0.002, 2500.0, 0.38, 0.64, 0.279)
    mu = 0.38 + 0.26 / 3.79
    # unregularised: mu p / gamma_dot = 0.448602 * 100 / 10 = 4.48602 Pa s
    assert mu_i.effective_viscosity(10.0, 100.0, *args, 0.0, math.inf) == pytest.approx(mu * 10.0, rel=1e-12)
    # gamma_reg = 10: mu p / sqrt(200) = 44.8602 / 14.1421 = 3.17209
    assert mu_i.effective_viscosity(10.0, 100.0, *args, 10.0, math.inf) == pytest.approx(
        mu * 100.0 / math.sqrt(200.0), rel=1e-12
    )
    # at rest: mu_s p / gamma_reg = 0.38 * 100 / 1e-3 = 38000
    assert mu_i.effective_viscosity(0.0, 100.0, *args, 1e-3, math.inf) == pytest.approx(38000.0)
    # cap
    assert mu_i.effective_viscosity(0.0, 100.0, *args, 1e-3, 500.0) == 500.0
    # no pressure, no stress
    assert mu_i.effective_viscosity(5.0, 0.0, *args, 1e-3, math.inf) == 0.0


def test_regularised_stress_converges_to_mu_p():
    # |tau| = mu p gamma / sqrt(gamma^2 + reg^2) -> mu(I) p ; error ~ (reg/gamma)^2 / 2
    gamma, p = 0.01, 100.0
    args = (0.002, 2500.0, 0.38, 0.64, 0.279)
    exact = mu_i.friction_coefficient(mu_i.inertial_number(gamma, 0.002, p, 2500.0), 0.38, 0.64, 0.279) * p
    assert mu_i.shear_stress(gamma, p, *args, 0.0, math.inf) == pytest.approx(exact, rel=1e-14)
    errors = []
    for reg in (1e-2, 1e-3, 1e-4, 1e-5):
        tau = mu_i.shear_stress(gamma, p, *args, reg, math.inf)
        errors.append(abs(tau - exact) / exact)
        assert tau < exact
    assert errors[0] == pytest.approx(1 - 1 / math.sqrt(2), rel=1e-9)
    for coarse, fine in zip(errors, errors[1:]):
        assert fine < coarse / 50  # quadratic: a decade in reg is two decades in error
    assert errors[-1] < 1e-6


def test_shear_induced_pressure_hand_value_and_inverse():
    # phi = 0.5, gamma = 20, d = 2 mm, rho = 2363, phi_c = 0.57, b = 0.31:
    # x = 0.31*0.5*0.002*20/0.07 = 0.0885714 ; p = 2363 * x^2 = 18.5375 Pa
    x = 0.31 * 0.5 * 0.002 * 20.0 / 0.07
    assert mu_i.shear_induced_pressure(0.5, 20.0, 0.002, 2363.0, 0.57, 0.31, 1e-3) == pytest.approx(
        2363.0 * x * x, rel=1e-12
    )
    assert 2363.0 * x * x == pytest.approx(18.5375, rel=1e-5)


@settings(max_examples=50, deadline=None)
@given(st.floats(1e-3, 1.0), st.floats(0.1, 100.0))
def test_shear_pressure_inverts_the_dilatancy_law(inertial, gamma):
    # at phi = phi_c/(1 + b I) the shear-induced pressure gives back I
    phi = mu_i.dilatancy_volume_fraction(inertial, 0.57, 0.31)
    p = mu_i.shear_induced_pressure(phi, gamma, 0.002, 2363.0, 0.57, 0.31, 1e-9)
    assert mu_i.inertial_number(gamma, 0.002, p, 2363.0) == pytest.approx(inertial, rel=1e-9)


def test_closure_pressure_options_in_a_dilated_layer():
    base = dict(rho_s=2363.0, d=0.002, mu_s=0.38, mu_d=0.64)
    state = SolidState(phi=np.array([0.50, 0.60]), shear_rate=np.array([20.0, 0.0]))
    p11 = mu_i.MuIStress(pressure_model="eq11", **base).pressure(state)
    psh = mu_i.MuIStress(pressure_model="eq11_shear", **base).pressure(state)
    assert p11[0] == 0.0  # eq 11 alone: no pressure, hence no friction, in the dilated layer
    assert psh[0] == pytest.approx(18.5375, rel=1e-5)
    assert psh[1] == p11[1]  # at rest the shear part vanishes: eq 11 exactly
    closure = mu_i.MuIStress(**base)
    stress = closure.evaluate(state)
    # flowing cell: |tau| = eta gamma ~ mu(I) p with I from the shear pressure
    diag = closure.diagnostics(state, stress.pressure)
    assert stress.viscosity[0] * 20.0 == pytest.approx(diag["friction_coefficient"][0] * psh[0], rel=1e-6)
    with pytest.raises(ValueError):
        mu_i.MuIStress(pressure_model="hydrostatic", **base)
    with pytest.raises(ValueError):
        mu_i.MuIStress(rho_s=2363.0, d=0.002, mu_s=0.64, mu_d=0.38)  # swapped limits (SPEC trap)
