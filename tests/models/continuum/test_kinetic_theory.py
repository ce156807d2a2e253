"""Kinetic theory (002 eqs 6-17, 004 eqs 8-18) against hand values, limits and invariants."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from drumflow.models.continuum.closures import kinetic_theory as kt
from drumflow.models.continuum.closures.base import SolidState

# state: phi = 0.3, Theta = 0.01 m2/s2, rho_s = 1000, d = 1 mm, e = 0.9, phi_max = 0.6
PHI, TH, RHO, D, E, PMAX, GAP = 0.3, 0.01, 1000.0, 0.001, 0.9, 0.6, 1e-9
G0 = 1.0 / (1.0 - 0.5 ** (1.0 / 3.0))  # (0.3/0.6)^(1/3) = 0.7937005 -> g0 = 4.847322
SQ = math.sqrt(TH / math.pi)  # 0.0564190


def test_radial_distribution_hand_value_and_limits():
    assert G0 == pytest.approx(4.847322, rel=1e-6)
    assert kt.radial_distribution(PHI, PMAX, GAP) == pytest.approx(G0, rel=1e-12)
    assert kt.radial_distribution(0.0, PMAX, GAP) == 1.0
    # -> infinity at phi_max: 1 - (1 - x)^(1/3) ~ x/3, x = gap/phi_max -> g0 ~ 3 phi_max / gap
    assert kt.radial_distribution(PMAX, PMAX, 1e-9) == pytest.approx(3 * PMAX / 1e-9, rel=1e-3)
    assert kt.radial_distribution(PMAX - 1e-6, PMAX, 1e-12) > 1e6


def test_pressure_hand_value_and_dilute_limit():
    # phi rho Theta = 3 ; 2 rho (1+e) phi^2 g0 Theta = 2*1000*1.9*0.09*4.847322*0.01 = 16.5778
    expected = 3.0 + 2.0 * 1000.0 * 1.9 * 0.09 * G0 * 0.01
    assert expected == pytest.approx(19.5778, rel=1e-5)
    assert kt.solid_pressure(PHI, TH, RHO, E, PMAX, GAP) == pytest.approx(expected, rel=1e-12)
    # dilute: p -> phi rho_s Theta
    phi = 1e-7
    assert kt.solid_pressure(phi, TH, RHO, E, PMAX, GAP) / (phi * RHO * TH) == pytest.approx(1.0, abs=1e-6)


def test_viscosities_conductivity_dissipation_hand_values():
    args = (RHO, D, E, PMAX, GAP)
    col = 0.8 * 0.09 * 1000.0 * 0.001 * G0 * 1.9 * SQ  # = 0.0374122
    assert col == pytest.approx(0.0374122, rel=1e-5)
    assert kt.collisional_viscosity(PHI, TH, *args) == pytest.approx(col, rel=1e-12)
    kin = 10.0 * 1000.0 * 0.001 * math.sqrt(math.pi * TH) / (96.0 * 1.9 * G0) * (1 + 0.8 * 0.3 * G0 * 1.9) ** 2
    assert kt.kinetic_viscosity(PHI, TH, *args) == pytest.approx(kin, rel=1e-12)
    assert kt.shear_viscosity(PHI, TH, *args) == pytest.approx(col + kin, rel=1e-12)
    lam = 4.0 / 3.0 * 0.09 * 1000.0 * 0.001 * G0 * 1.9 * SQ
    assert kt.bulk_viscosity(PHI, TH, *args) == pytest.approx(lam, rel=1e-12)
    assert lam / col == pytest.approx(5.0 / 3.0)  # Lun: lambda = 5/3 eta_col
    # conductivity with Gidaspow's 6/5 (002 eq 15 prints 64/5)
    kap = 150.0 * 1.0 * math.sqrt(math.pi * TH) / (384.0 * 1.9 * G0) * (1 + 1.2 * 0.3 * G0 * 1.9) ** 2 + (
        2.0 * 0.09 * 1.0 * G0 * 1.9 * SQ
    )
    wrong = 150.0 * 1.0 * math.sqrt(math.pi * TH) / (384.0 * 1.9 * G0) * (1 + 12.8 * 0.3 * G0 * 1.9) ** 2
    assert kt.conductivity(PHI, TH, *args) == pytest.approx(kap, rel=1e-12)
    assert kt.conductivity(PHI, TH, *args) < wrong / 10
    # dissipation, div u = -2 1/s: 3 (1 - 0.81) 0.09 1000 g0 0.01 (4/0.001 * SQ + 2)
    gam = 3.0 * 0.19 * 0.09 * 1000.0 * G0 * 0.01 * (4000.0 * SQ + 2.0)
    assert kt.dissipation(PHI, TH, -2.0, *args) == pytest.approx(gam, rel=1e-12)
    assert kt.dissipation(PHI, TH, 0.0, RHO, D, 1.0, PMAX, GAP) == 0.0  # elastic: none
    # drag exchange -3 K Theta
    assert kt.drag_exchange(250.0, TH) == pytest.approx(-7.5)


def test_dilute_kinetic_viscosity_is_chapman_enskog():
    # elastic hard spheres, phi -> 0: eta -> 5/96 rho d sqrt(pi Theta) = 5/(16 d^2) sqrt(m k T / pi)
    # (this g0 tends to 1 only as phi^(1/3): at phi = 1e-15, g0 - 1 = 1.2e-5)
    phi = 1e-15
    ce = 5.0 / 96.0 * RHO * D * math.sqrt(math.pi * TH)
    assert kt.kinetic_viscosity(phi, TH, RHO, D, 1.0, PMAX, GAP) == pytest.approx(ce, rel=3e-5)
    m = RHO * math.pi * D**3 / 6.0
    assert ce == pytest.approx(5.0 / (16.0 * D**2) * math.sqrt(m * (m * TH) / math.pi), rel=1e-12)


def _balance(theta, phi, strain_sq, div_u, k_fs, e):
    """Independent residual of production - dissipation - exchange (002 eq 14, local)."""
    g0 = 1.0 / (1.0 - (phi / PMAX) ** (1.0 / 3.0))
    sq = math.sqrt(theta / math.pi)
    p = phi * RHO * theta * (1 + 2 * (1 + e) * phi * g0)
    eta = 0.8 * phi**2 * RHO * D * g0 * (1 + e) * sq + 10 * RHO * D * math.sqrt(math.pi * theta) / (
        96 * (1 + e) * g0
    ) * (1 + 0.8 * phi * g0 * (1 + e)) ** 2
    lam = 4 / 3 * phi**2 * RHO * D * g0 * (1 + e) * sq
    prod = -p * div_u + 2 * eta * strain_sq + lam * div_u**2
    diss = 3 * (1 - e**2) * phi**2 * RHO * g0 * theta * (4 / D * sq - div_u)
    return prod - diss - 3 * k_fs * theta, prod


@pytest.mark.parametrize(
    "phi, strain_sq, div_u, k_fs",
    [(0.3, 50.0, 0.0, 0.0), (0.5, 2.0, 0.0, 300.0), (0.45, 8.0, -0.5, 10.0), (0.2, 0.5, 0.3, 0.0)],
)
def test_algebraic_temperature_balances_production_and_dissipation(phi, strain_sq, div_u, k_fs):
    theta = kt.algebraic_temperature(phi, strain_sq, div_u, k_fs, RHO, D, E, PMAX, GAP)
    assert theta > 0
    residual, production = _balance(theta, phi, strain_sq, div_u, k_fs, E)
    assert abs(residual) <= 1e-9 * abs(production)


def test_algebraic_temperature_closed_form_simple_shear():
    # no drag, no dilation: Theta = 2 H1 D':D' / G1 with H1 = eta/sqrt(Theta), G1 = 12(1-e^2)phi^2 rho g0/(d sqrt(pi))
    h1 = 0.8 * 0.09 * 1000 * 0.001 * G0 * 1.9 / math.sqrt(math.pi) + 10 * 1.0 * math.sqrt(math.pi) / (
        96 * 1.9 * G0
    ) * (1 + 0.8 * 0.3 * G0 * 1.9) ** 2
    g1 = 12 * 0.19 * 0.09 * 1000 * G0 / (0.001 * math.sqrt(math.pi))
    expected = 2 * h1 * 50.0 / g1
    assert kt.algebraic_temperature(0.3, 50.0, 0.0, 0.0, RHO, D, E, PMAX, GAP) == pytest.approx(expected, rel=1e-12)


def test_mean_free_path_hand_values():
    """lambda = d / (6 sqrt(2) phi g0). Answer at phi = 0.3 (g0 = 4.847322, module constant G0),
    d = 1 mm: 1e-3 / (8.485281 * 0.3 * 4.847322) = 8.1042e-5 m; at phi = 0.01 (g0 = 1/(1 - (1/60)^(1/3))
    = 1.34307) 1e-3 / (8.485281 * 0.01 * 1.34307) = 8.7748e-3 m; inf for phi = 0."""
    assert kt.mean_free_path(PHI, D, PMAX, GAP) == pytest.approx(D / (6 * math.sqrt(2) * PHI * G0), rel=1e-12)
    assert kt.mean_free_path(PHI, D, PMAX, GAP) == pytest.approx(8.1042e-5, rel=1e-4)
    g0_dilute = 1.0 / (1.0 - (0.01 / PMAX) ** (1.0 / 3.0))
    assert kt.mean_free_path(0.01, D, PMAX, GAP) == pytest.approx(D / (6 * math.sqrt(2) * 0.01 * g0_dilute), rel=1e-12)
    assert kt.mean_free_path(0.01, D, PMAX, GAP) == pytest.approx(8.7748e-3, rel=1e-4)
    assert kt.mean_free_path(0.0, D, PMAX, GAP) == math.inf


def test_algebraic_temperature_edge_cases_and_trends():
    args = (RHO, D)
    assert kt.algebraic_temperature(0.3, 0.0, 0.0, 0.0, *args, E, PMAX, GAP) == 0.0  # no shear
    assert kt.algebraic_temperature(0.0, 50.0, 0.0, 0.0, *args, E, PMAX, GAP) == 0.0  # no solids
    assert kt.algebraic_temperature(0.3, 50.0, 0.0, 0.0, *args, 1.0, PMAX, GAP) == math.inf  # elastic, no sink
    assert math.isfinite(kt.algebraic_temperature(0.3, 50.0, 0.0, 100.0, *args, 1.0, PMAX, GAP))  # drag sink
    # 004's trend: Theta rises with e
    t85 = kt.algebraic_temperature(0.5, 10.0, 0.0, 0.0, *args, 0.85, PMAX, GAP)
    t95 = kt.algebraic_temperature(0.5, 10.0, 0.0, 0.0, *args, 0.95, PMAX, GAP)
    assert t95 > t85 > 0


@settings(max_examples=50, deadline=None)
@given(st.floats(0.01, 0.59), st.floats(0.01, 0.59), st.floats(1e-6, 1.0))
def test_pressure_and_viscosity_positive_and_monotone_in_phi(a, b, theta):
    lo, hi = sorted((a, b))
    args = (RHO, D, E, PMAX, 1e-9)
    assert 0 < kt.solid_pressure(lo, theta, RHO, E, PMAX, 1e-9) <= kt.solid_pressure(hi, theta, RHO, E, PMAX, 1e-9)
    assert 0 < kt.collisional_viscosity(lo, theta, *args) <= kt.collisional_viscosity(hi, theta, *args)
    assert kt.radial_distribution(lo, PMAX, 1e-9) <= kt.radial_distribution(hi, PMAX, 1e-9)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.05, 0.58), st.floats(0.01, 100.0), st.floats(0.01, 100.0))
def test_algebraic_temperature_rises_with_shear(phi, s1, s2):
    lo, hi = sorted((s1, s2))
    t_lo = kt.algebraic_temperature(phi, lo, 0.0, 1.0, RHO, D, E, PMAX, 1e-9)
    t_hi = kt.algebraic_temperature(phi, hi, 0.0, 1.0, RHO, D, E, PMAX, 1e-9)
    assert 0 < t_lo <= t_hi * (1 + 1e-12)


def test_closure_object_carries_granular_temperature():
    closure = kt.KineticTheoryStress(rho_s=RHO, d=D, restitution=E, phi_max=PMAX, temperature="algebraic")
    assert closure.extra_fields == ("granular_temperature",)
    state = SolidState(phi=np.array([PHI]), shear_rate=np.array([10.0]), granular_temperature=np.array([TH]))
    stress = closure.evaluate(state)
    assert stress.pressure[0] == pytest.approx(kt.solid_pressure(PHI, TH, RHO, E, PMAX, 1e-6))
    with pytest.raises(ValueError, match="granular temperature"):
        closure.pressure(SolidState(phi=np.array([PHI]), shear_rate=np.array([10.0])))
    # gamma_dot = 10 -> D':D' = 50
    assert closure.equilibrium_temperature(state)[0] == pytest.approx(
        kt.algebraic_temperature(PHI, 50.0, 0.0, 0.0, RHO, D, E, PMAX, 1e-6)
    )


@pytest.mark.parametrize("phi, e", [(0.58, 0.9), (0.3, 0.95), (0.5, 0.85)])
def test_simple_shear_friction_is_rate_independent(phi, e):
    # tau/p from the algebraic Theta at two shear rates equals sqrt(H1 G1)/P1 (rho_s and d cancel)
    g0 = 1.0 / (1.0 - (phi / 0.635) ** (1.0 / 3.0))
    h1 = 10 * math.sqrt(math.pi) / (96 * (1 + e) * g0) * (1 + 0.8 * phi * g0 * (1 + e)) ** 2 + (
        0.8 * phi**2 * g0 * (1 + e) / math.sqrt(math.pi)
    )
    g1 = 12 * (1 - e**2) * phi**2 * g0 / math.sqrt(math.pi)
    p1 = phi * (1 + 2 * (1 + e) * phi * g0)
    expected = math.sqrt(h1 * g1) / p1
    assert kt.simple_shear_friction(phi, e, 0.635, 1e-9) == pytest.approx(expected, rel=1e-12)
    for gamma, rho, d in ((1.0, 2363.0, 0.002), (30.0, 1164.0, 0.0062)):
        th = kt.algebraic_temperature(phi, 0.5 * gamma**2, 0.0, 0.0, rho, d, e, 0.635, 1e-9)
        tau = kt.shear_viscosity(phi, th, rho, d, e, 0.635, 1e-9) * gamma
        assert tau / kt.solid_pressure(phi, th, rho, e, 0.635, 1e-9) == pytest.approx(expected, rel=1e-10)
    # 0.31 at phi = 0.58, e = 0.9
    assert kt.simple_shear_friction(0.58, 0.9, 0.635, 1e-9) == pytest.approx(0.3085, abs=5e-4)
