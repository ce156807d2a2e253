"""linear_dashpot -- the linear spring-dashpot (Tsuji et al. 1992 for the linear case; exact for a
linear oscillator):

    F_d = -gamma_n v_n,  gamma_n = 2 zeta sqrt(k m*),  zeta = -ln e / sqrt(pi^2 + ln^2 e)
    restitution e = exp(-pi zeta / sqrt(1 - zeta^2)), contact time t_c = pi / sqrt(k/m* (1 - zeta^2))
    gamma_t = 2 zeta sqrt(k_t m*)   (Mindlin tangential spring)
"""

from __future__ import annotations

import math

from numba import njit

from drumflow.models.dem.contact.layout import P_ZETA

#: parameter-vector slots read
PARAMETERS = {P_ZETA: "damping ratio zeta(e)"}


def linear_damping_ratio(e: float) -> float:
    """zeta(e) = -ln e / sqrt(pi^2 + ln^2 e) of the linear spring-dashpot (0 for e = 1)."""
    if e >= 1.0:
        return 0.0
    le = math.log(e)
    return -le / math.sqrt(math.pi**2 + le**2)


def pack(inputs) -> dict[int, float]:
    return {P_ZETA: linear_damping_ratio(inputs.restitution)}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def normal_force(fn_el, sn, m_eff, vn, P):
    """(fn_el - 2 zeta sqrt(k m*) vn, sqrt(k m*))."""
    sq_sn_m = math.sqrt(sn * m_eff)
    return fn_el - 2.0 * P[P_ZETA] * sq_sn_m * vn, sq_sn_m


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def tangential_coefficient(kt, m_eff, sq_sn_m, P):
    """gamma_t = 2 zeta sqrt(k_t m*)."""
    return 2.0 * P[P_ZETA] * math.sqrt(kt * m_eff)
