"""hysteresis -- no normal dashpot: the latching spring (:mod:`..normal.latching`, Walton & Braun
1986) dissipates by unloading along a stiffer branch, k2 = k1 / e^2, which gives the restitution e
exactly. A Mindlin tangential spring keeps the linear dashpot's coefficient,
gamma_t = 2 zeta sqrt(k_t m*), zeta = -ln e / sqrt(pi^2 + ln^2 e) (:mod:`.linear_dashpot`).
"""

from __future__ import annotations

import math

from numba import njit

from drumflow.models.dem.contact.damping.linear_dashpot import linear_damping_ratio
from drumflow.models.dem.contact.layout import P_ZETA

#: parameter-vector slots read
PARAMETERS = {P_ZETA: "damping ratio zeta(e) of the tangential dashpot"}


def pack(inputs) -> dict[int, float]:
    return {P_ZETA: linear_damping_ratio(inputs.restitution)}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def normal_force(fn_el, sn, m_eff, vn, P):
    """(fn_el, 0): no dashpot."""
    return fn_el, 0.0


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def tangential_coefficient(kt, m_eff, sq_sn_m, P):
    """gamma_t = 2 zeta sqrt(k_t m*)."""
    return 2.0 * P[P_ZETA] * math.sqrt(kt * m_eff)
