"""hertz_restitution -- the damping of LIGGGHTS ``model hertz`` (Tsuji et al. 1992 form; Di Renzo &
Di Maio 2004):

    F_d = -gamma_n v_n,  gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*),  S_n = 2 E* sqrt(R* delta)
    gamma_t = 2 sqrt(5/6) beta sqrt(k_t m*),  k_t = 8 G* sqrt(R* delta)   (Mindlin)
    beta = -ln e / sqrt(ln^2 e + pi^2)

Because gamma_n ~ delta^(1/4), the damped Hertz oscillator scales to one dimensionless equation

    x'' = -x^(3/2) - c x^(1/4) x',  c = 2 sqrt(5/6) beta sqrt(3/2)   (m* = 1, 4/3 E* sqrt(R*) = 1, v0 = 1)

so e depends on beta alone, not on the impact speed. :func:`hertz_rebound_exact` integrates it; it
gives back e = exp(-pi beta / sqrt(1 - beta^2)) to 1e-7 for beta in 0.05..0.5 (tests/models/dem/
test_contact_laws.py): the sqrt(5/6) factor makes the closed form exact for Hertz as well (Antypov &
Elliott 2011, EPL 94, 50004, for this damping form).

The tangential coefficient reuses sqrt(S_n m*): sqrt(k_t m*) = sqrt(k_t / S_n) sqrt(S_n m*) with
sqrt(k_t / S_n) = sqrt(4 G* / E*), a constant of the pair of materials (slot ``P_KT_SN``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from drumflow.models.dem.contact.layout import P_BETA, P_KT_SN

#: parameter-vector slots read
PARAMETERS = {P_BETA: "damping coefficient beta(e)", P_KT_SN: "sqrt(k_t / S_n) = sqrt(4 G* / E*)"}


def liggghts_beta(e: float) -> float:
    """LIGGGHTS's closed form beta = -ln e / sqrt(ln^2 e + pi^2) (0 for e = 1)."""
    if e >= 1.0:
        return 0.0
    le = math.log(e)
    return -le / math.sqrt(le**2 + math.pi**2)


def hertz_damping_beta(e: float) -> float:
    """beta in gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*) so that a Hertz impact rebounds with e:
    beta = -ln e / sqrt(ln^2 e + pi^2) (exact, see the module docstring)."""
    return liggghts_beta(e)


def hertz_rebound_exact(beta: float) -> float:
    """Exact restitution of the damped Hertz oscillator with LIGGGHTS's damping coefficient beta.

    Scaled variables: m* x'' = -(4/3) E* sqrt(R*) x^(3/2) - 2 sqrt(5/6) beta sqrt(m* 2 E* sqrt(R*))
    x^(1/4) x'. Units with m* = 1, (4/3) E* sqrt(R*) = 1, v0 = 1: then 2 E* sqrt(R*) = 3/2 and the
    damping term is 2 sqrt(5/6) beta sqrt(3/2) x^(1/4) x', independent of the scale, so e depends on
    beta alone."""
    from scipy.integrate import solve_ivp

    c = 2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(1.5)

    def rhs(t, y):
        x = max(y[0], 0.0)
        return [y[1], -(x**1.5) - c * x**0.25 * y[1]]

    def leave(t, y):
        return y[0]

    leave.terminal = True
    leave.direction = -1
    sol = solve_ivp(rhs, (0.0, 50.0), [1e-12, 1.0], events=leave, rtol=1e-11, atol=1e-14, max_step=0.01)
    if sol.t_events[0].size == 0:
        return 0.0
    return float(-sol.y_events[0][0][1])


def pack(inputs) -> dict[int, float]:
    return {P_BETA: hertz_damping_beta(inputs.restitution), P_KT_SN: np.sqrt(4.0 * inputs.g_star / inputs.e_star)}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def normal_force(fn_el, sn, m_eff, vn, P):
    """(fn_el - gamma_n vn, sqrt(S_n m*)); 0.9128709291752769 = sqrt(5/6)."""
    sq_sn_m = math.sqrt(sn * m_eff)
    return fn_el - 2.0 * 0.9128709291752769 * P[P_BETA] * sq_sn_m * vn, sq_sn_m


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def tangential_coefficient(kt, m_eff, sq_sn_m, P):
    """gamma_t = 2 sqrt(5/6) beta sqrt(4 G*/E*) sqrt(S_n m*) (= 2 sqrt(5/6) beta sqrt(k_t m*))."""
    return 2.0 * 0.9128709291752769 * P[P_BETA] * P[P_KT_SN] * sq_sn_m
