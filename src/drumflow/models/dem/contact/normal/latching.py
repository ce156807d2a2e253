"""linear with ``latching_spring = true`` -- Walton & Braun 1986, the "partially latching spring":
loading along k1 = k (the :mod:`.linear` spring), unloading along k2 = k1 / e^2 from the largest
overlap delta_max:

    F_n = k1 delta                         while delta >= delta_max (loading),
    F_n = max(k2 (delta - delta_0), 0),    delta_0 = delta_max (1 - k1/k2) (unloading),

so that the rebound speed is exactly e times the impact speed (e = sqrt(k1/k2)); no dashpot
(:mod:`..damping.hysteresis`). delta_max is kept in the contact's history row, column
:data:`..layout.HISTORY_DELTA_MAX`. The law has no elastic energy function (the unloading branch
stores less than the loading one).
"""

from __future__ import annotations

from numba import njit

from drumflow.models.dem.contact.layout import HISTORY_DELTA_MAX, P_K1, P_K2_RATIO

#: parameter-vector slots read
PARAMETERS = {P_K1: "loading stiffness k1 = K1 m g / d [N/m]", P_K2_RATIO: "k2 / k1 = 1 / e^2"}


def latching_unloading_ratio(e: float) -> float:
    """k2 / k1 = 1 / e^2 of the latching spring."""
    return 1.0 / (e * e)


def pack(inputs) -> dict[int, float]:
    return {P_K1: inputs.linear_stiffness_n_m, P_K2_RATIO: latching_unloading_ratio(inputs.restitution)}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def latching_normal(delta, delta_max, k1, k2):
    """(F_n, new delta_max) of Walton & Braun's latching spring (loading k1, unloading k2)."""
    if delta >= delta_max:
        return k1 * delta, delta
    f = k2 * (delta - delta_max * (1.0 - k1 / k2))
    if f < 0.0:
        f = 0.0
    return f, delta_max


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def force(delta, r_eff, P, hist, k):
    """(F_n, k1, k1); updates the largest overlap in ``hist[k]``."""
    k1 = P[P_K1]
    fn_el, dmax = latching_normal(delta, hist[k, HISTORY_DELTA_MAX], k1, k1 * P[P_K2_RATIO])
    hist[k, HISTORY_DELTA_MAX] = dmax
    return fn_el, k1, k1


def elastic_energy(delta, r_eff, P) -> float:
    raise ValueError("the latching spring has no elastic energy function")
