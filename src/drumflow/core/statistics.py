"""Means of correlated time series and their uncertainty, shared by the models' results and the
measurement layer.

A series x_1..x_T sampled at equal intervals has the effective number of independent samples
T_eff = T / (1 + 2 sum_k rho_k) (rho_k its autocorrelation at lag k; the sum runs over the positive
values until the first non-positive one, the initial positive sequence), and its mean the standard
error std(x) / sqrt(T_eff).
"""

from __future__ import annotations

import math

import numpy as np


def autocorrelation_n_eff(values: np.ndarray) -> float:
    """Effective number of independent samples T / (1 + 2 sum_k rho_k), summing the positive
    autocorrelations rho_k until the first non-positive one."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    T = len(v)
    if T < 3 or np.var(v) == 0:
        return float(T)
    d = v - v.mean()
    tau = 1.0
    for k in range(1, T // 2):
        rho = float(np.dot(d[:-k], d[k:]) / np.dot(d, d))
        if rho <= 0:
            break
        tau += 2.0 * rho
    return max(1.0, T / tau)


def mean_and_stderr(values: np.ndarray) -> tuple[float, float, float]:
    """(mean, standard error of the mean, T_eff) of a series sampled at equal intervals (module
    docstring); (nan, nan, 0) for an empty series, a standard error of nan for one sample."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan, math.nan, 0.0
    n_eff = autocorrelation_n_eff(v)
    if v.size < 2:
        return float(v.mean()), math.nan, n_eff
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(n_eff)), n_eff


#: the smallest autocorrelation at which a repeating series counts as periodic
PERIODIC_AUTOCORRELATION = 0.2


def dominant_period(values: np.ndarray, interval: float) -> float | None:
    """The period of a repeating series sampled every ``interval``: the lag of the highest
    autocorrelation between its first non-positive value and half the series, when that
    autocorrelation exceeds ``PERIODIC_AUTOCORRELATION``; else None (not periodic, or too short)."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    T = v.size
    if T < 6 or np.var(v) == 0:
        return None
    d = v - v.mean()
    rho = np.array([float(np.dot(d[:-k], d[k:]) / np.dot(d, d)) for k in range(1, T // 2 + 1)])
    below = np.nonzero(rho <= 0.0)[0]
    if below.size == 0 or below[0] + 1 >= rho.size:
        return None
    k = int(below[0] + np.argmax(rho[below[0]:]))
    if rho[k] <= PERIODIC_AUTOCORRELATION:
        return None
    return (k + 1) * interval
