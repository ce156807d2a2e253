"""Steady-state detection on synthetic series with a known settling time, and slumping detection on a
synthetic avalanche series."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drumflow.core.statistics import dominant_period, mean_and_stderr
from drumflow.run.steady import steady_window_start

DT = 0.05


def settling_series(tau_s=0.4, seed=0, t_end=6.0):
    """Angle 35 (1 - exp(-t/tau)) deg and energy 1 - exp(-t/tau) J, with noise of 0.1 deg and 2 %."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, t_end + 1e-9, DT)
    settle = 1.0 - np.exp(-t / tau_s)
    return t, 35.0 * settle + rng.normal(0, 0.1, t.size), settle * (1 + rng.normal(0, 0.02, t.size))


def first_steady(t, a, k, window=1.0, angle_tol=1.0, ke_tol=0.3):
    for n in range(2, t.size + 1):
        start = steady_window_start(t[:n], a[:n], k[:n], window, angle_tol, ke_tol)
        if start is not None:
            return start, t[n - 1]
    return None, None


def test_steady_state_is_found_where_the_series_has_settled():
    """tau = 0.4 s: the angle is within 1 deg of its end value from t = tau ln(35 / 0.5) = 1.7 s
    (less noise); a 1 s window with tolerances 1 deg / 30 % opens between 1.3 s and 2.2 s."""
    t, a, k = settling_series()
    start, detected = first_steady(t, a, k)
    assert 1.3 <= start <= 2.2
    assert detected == pytest.approx(start + 1.0, abs=1e-9)


def test_a_series_that_keeps_drifting_is_never_steady():
    t = np.arange(0.0, 6.0, DT)
    start, _ = first_steady(t, 10.0 + 2.0 * t, np.ones_like(t))  # 2 deg/s drift
    assert start is None


def test_avalanche_period_of_a_slumping_series():
    """A sawtooth angle (slow rise, sudden drop) every 0.7 s and a speed spike at each drop: the
    period is found to within a sampling interval."""
    t = np.arange(0.0, 6.0, DT)
    phase = (t % 0.7) / 0.7
    speed = np.where(phase > 0.85, 0.2, 0.01)
    assert dominant_period(speed, DT) == pytest.approx(0.7, abs=DT)
    assert dominant_period(30.0 + 3.0 * phase, DT) == pytest.approx(0.7, abs=DT)


def test_a_steady_noisy_series_has_no_period():
    rng = np.random.default_rng(3)
    assert dominant_period(rng.normal(0.3, 0.01, 120), DT) is None


def test_standard_error_of_a_correlated_series():
    """AR(1) with rho = 0.8: T_eff = T (1 - rho) / (1 + rho) = T / 9, so the standard error is three
    times the naive std / sqrt(T) (within 30 % for T = 20,000)."""
    rng = np.random.default_rng(1)
    x = np.zeros(20_000)
    for i in range(1, x.size):
        x[i] = 0.8 * x[i - 1] + rng.normal()
    mean, err, n_eff = mean_and_stderr(x)
    assert n_eff == pytest.approx(x.size / 9, rel=0.3)
    assert err == pytest.approx(3 * x.std(ddof=1) / math.sqrt(x.size), rel=0.3)
    assert abs(mean) < 4 * err


def test_smoothing_lets_a_noisy_settled_series_be_steady():
    """Snapshot noise of 1 deg (a DEM surface): the spread of 21 raw samples exceeds a 1.5 deg
    tolerance; their trailing means over 0.25 s (5 samples) stay within it."""
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 3.0, DT)
    a = 33.0 + rng.normal(0.0, 1.0, t.size)
    k = 1.0 + rng.normal(0.0, 0.05, t.size)
    assert steady_window_start(t, a, k, 1.0, 1.5, 0.3) is None
    assert steady_window_start(t, a, k, 1.0, 1.5, 0.3, smoothing=0.25) == pytest.approx(t[-1] - 1.0)
