"""Gidaspow drag (004 eq 9) against hand-computed values, its limits and invariants."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from drumflow.models.continuum.closures import drag

WATER = dict(d=0.002, rho_f=1000.0, mu_f=1e-3)


def test_ergun_hand_value():
    # phi_s = 0.5, |du| = 0.01 m/s, d = 2 mm, water:
    # 150 * 0.25 * 1e-3 / (0.5 * 4e-6) = 18750 ; 1.75 * 0.5 * 1000 * 0.01 / 0.002 = 4375 -> 23125
    assert drag.ergun(0.5, 0.01, 0.002, 1000.0, 1e-3) == pytest.approx(23125.0, rel=1e-12)
    assert drag.gidaspow(0.5, 0.01, 0.002, 1000.0, 1e-3) == pytest.approx(23125.0, rel=1e-12)


def test_wen_yu_hand_value():
    # phi_s = 0.1 (phi_f = 0.9), |du| = 0.01: Re = 0.9*1000*0.01*0.002/1e-3 = 18
    re = 0.9 * 1000.0 * 0.01 * 0.002 / 1e-3
    assert drag.reynolds_number(0.1, 0.01, 0.002, 1000.0, 1e-3) == pytest.approx(18.0)
    cd = 24.0 / re * (1.0 + 0.15 * re**0.687)  # = 2.79009
    k = 0.75 * cd * 0.1 * 0.9 * 1000.0 * 0.01 / 0.002 * 0.9**-2.65  # = 1244.95
    assert k == pytest.approx(1244.95, rel=1e-4)
    assert drag.wen_yu(0.1, 0.01, 0.002, 1000.0, 1e-3) == pytest.approx(k, rel=1e-12)
    assert drag.gidaspow(0.1, 0.01, 0.002, 1000.0, 1e-3) == pytest.approx(k, rel=1e-12)


def test_wen_yu_newton_regime_uses_044():
    # air, d = 10 mm, |du| = 10 m/s, phi_s = 0.1: Re = 0.9*1.2*10*0.01/1.8e-5 = 6000 >= 1000
    # K = 3/4 * 0.44 * 0.1 * 0.9 * 1.2 * 10 / 0.01 * 0.9^-2.65 = 47.12
    k = 0.75 * 0.44 * 0.1 * 0.9 * 1.2 * 10.0 / 0.01 * 0.9**-2.65
    assert k == pytest.approx(47.12, rel=1e-3)
    assert drag.gidaspow(0.1, 10.0, 0.01, 1.2, 1.8e-5) == pytest.approx(k, rel=1e-12)


def test_switch_at_fluid_fraction_08():
    # phi_f = 0.8 exactly is Ergun, just above is Wen-Yu: the documented discontinuity
    args = (1e-4, 0.002, 1000.0, 1e-3)
    assert drag.gidaspow(0.2, *args) == drag.ergun(0.2, *args)
    assert drag.gidaspow(0.1999, *args) == drag.wen_yu(0.1999, *args)
    # at zero slip: Ergun 150*0.04/0.8 = 7.5, Wen-Yu 18*0.2*0.8^-2.65 = 6.45 (units mu_f/d^2)
    unit = 1e-3 / 0.002**2
    assert drag.ergun(0.2, 0.0, 0.002, 1000.0, 1e-3) / unit == pytest.approx(7.5)
    assert drag.wen_yu(0.2, 0.0, 0.002, 1000.0, 1e-3) / unit == pytest.approx(18 * 0.2 * 0.8**-2.65)


def test_blended_is_continuous_and_close_away_from_switch():
    args = (0.01, 0.002, 1000.0, 1e-3)
    lo, hi = drag.gidaspow_blended(0.2 - 1e-9, *args), drag.gidaspow_blended(0.2 + 1e-9, *args)
    assert hi == pytest.approx(lo, rel=1e-6)
    for phi in (0.1, 0.15, 0.25, 0.4):
        assert drag.gidaspow_blended(phi, *args) == pytest.approx(drag.gidaspow(phi, *args), rel=0.02)


def test_low_re_limits_are_stokes():
    # dilute, creeping: K -> 18 mu phi_s / d^2 (Stokes drag of n = phi_s/(pi d^3/6) spheres)
    phi = 1e-6
    stokes = 18.0 * 1e-3 * phi / 0.002**2
    assert drag.wen_yu(phi, 0.0, 0.002, 1000.0, 1e-3) == pytest.approx(stokes, rel=1e-5)
    # at finite Re the Schiller-Naumann correction 0.15 Re^0.687 raises it above Stokes
    assert drag.wen_yu(phi, 1.0, 0.002, 1000.0, 1e-3) > 1.1 * stokes
    assert drag.schiller_naumann(phi, 0.0, 0.002, 1000.0, 1e-3) == pytest.approx(stokes, rel=1e-12)


def test_drag_coefficient_nearly_continuous_at_re_1000():
    # 24/1000 (1 + 0.15 * 1000^0.687) = 0.4383 against 0.44
    below = drag.drag_coefficient(999.999999)
    assert below == pytest.approx(24e-3 * (1 + 0.15 * 1000**0.687), rel=1e-6)
    assert abs(below - 0.44) < 0.005
    assert drag.drag_coefficient(1000.0) == 0.44
    assert drag.drag_coefficient_times_re(0.0) == 24.0


def test_arrays_broadcast():
    phi = np.array([0.05, 0.1, 0.3, 0.55])
    out = drag.gidaspow(phi, 0.02, 0.002, 1.2, 1.8e-5)
    assert out.shape == (4,)
    for p, k in zip(phi, out):
        assert k == drag.gidaspow(float(p), 0.02, 0.002, 1.2, 1.8e-5)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 0.64), st.floats(0.0, 5.0), st.floats(0.0, 5.0))
def test_gidaspow_positive_and_monotone_in_slip(phi, s1, s2):
    lo, hi = sorted((s1, s2))
    k_lo = drag.gidaspow(phi, lo, 0.002, 1.2, 1.8e-5)
    k_hi = drag.gidaspow(phi, hi, 0.002, 1.2, 1.8e-5)
    assert 0.0 <= k_lo <= k_hi * (1 + 1e-12)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.2, 0.64), st.floats(0.2, 0.64), st.floats(0.0, 2.0))
def test_ergun_branch_monotone_in_phi(p1, p2, slip):
    lo, hi = sorted((p1, p2))
    assert drag.gidaspow(lo, slip, 0.002, 1000.0, 1e-3) <= drag.gidaspow(hi, slip, 0.002, 1000.0, 1e-3)
