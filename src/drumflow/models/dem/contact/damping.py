"""Restitution coefficient -> normal (and tangential) damping, per normal law.

linear spring + dashpot (Tsuji et al. 1992 for the linear case; exact for a linear oscillator):
    F_d = -gamma_n v_n,  gamma_n = 2 zeta sqrt(k m*),  zeta = -ln e / sqrt(pi^2 + ln^2 e)
    restitution e = exp(-pi zeta / sqrt(1 - zeta^2)), contact time t_c = pi / sqrt(k/m* (1 - zeta^2)).

Hertz (LIGGGHTS ``model hertz``, Di Renzo & Di Maio 2004; Tsuji et al. 1992 form):
    F_d = -gamma_n v_n,  gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*),  S_n = 2 E* sqrt(R* delta)
    (and gamma_t = 2 sqrt(5/6) beta sqrt(S_t m*), S_t = 8 G* sqrt(R* delta), for Mindlin).
    beta = -ln e / sqrt(ln^2 e + pi^2)  (the same beta as the linear zeta).
    Because gamma_n ~ delta^(1/4), the damped Hertz oscillator scales to one dimensionless equation
        x'' = -x^(3/2) - c x^(1/4) x',  c = 2 sqrt(5/6) beta sqrt(3/2)   (m* = 1, 4/3 E* sqrt(R*) = 1, v0 = 1)
    so e depends on beta alone, not on the impact speed. :func:`hertz_rebound_exact` integrates it;
    it gives back exp(-pi beta / sqrt(1 - beta^2)) to 1e-9 for beta in 0.05..0.8 (checked in
    tests/dem/test_damping.py): the sqrt(5/6) factor makes the closed form exact for Hertz as well
    (the result of Antypov & Elliott 2011, EPL 94, 50004, for this damping form).
    The contact ends when the overlap returns to zero; the force is not clipped at zero (an
    attractive damping force at the end of the contact), the convention under which e is exact.

latching linear spring: no dashpot; k2 = k1 / e^2 (Walton & Braun 1986), see :mod:`.normal`.
"""

from __future__ import annotations

import math

import numpy as np


def linear_damping_ratio(e: float) -> float:
    """zeta(e) = -ln e / sqrt(pi^2 + ln^2 e) of the linear spring-dashpot (0 for e = 1)."""
    if e >= 1.0:
        return 0.0
    le = math.log(e)
    return -le / math.sqrt(math.pi**2 + le**2)


def hertz_rebound_exact(beta: float) -> float:
    """Exact restitution of the damped Hertz oscillator with LIGGGHTS's damping coefficient beta.

    Scaled variables: m* x'' = -(4/3) E* sqrt(R*) x^(3/2) - 2 sqrt(5/6) beta sqrt(m* 2 E* sqrt(R*))
    x^(1/4) x'. With x = X s, t = T tau, s^(3/2)... choose units so that m* = 1, (4/3) E* sqrt(R*) = 1,
    v0 = 1: then 2 E* sqrt(R*) = 3/2 and the damping term is 2 sqrt(5/6) beta sqrt(3/2) x^(1/4) x'.
    In these units the damping term is independent of the scale, so e depends on beta alone."""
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


def hertz_damping_beta(e: float) -> float:
    """beta in gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*) so that a Hertz impact rebounds with e:
    beta = -ln e / sqrt(ln^2 e + pi^2) (exact, see the module docstring)."""
    return liggghts_beta(e)


def liggghts_beta(e: float) -> float:
    """LIGGGHTS's closed form beta = -ln e / sqrt(ln^2 e + pi^2) (for comparison / docs)."""
    if e >= 1.0:
        return 0.0
    le = math.log(e)
    return -le / math.sqrt(le**2 + math.pi**2)


def latching_unloading_ratio(e: float) -> float:
    """k2 / k1 = 1 / e^2 of the latching spring."""
    return 1.0 / (e * e)


def hertz_contact_time(m_eff: float, r_eff: float, e_star: float, v: float) -> float:
    """Elastic Hertz contact duration t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) [s]."""
    return 2.868 * (m_eff**2 / (r_eff * e_star**2 * v)) ** 0.2


def rayleigh_time(radius: float, density: float, shear_modulus: float, poisson: float) -> float:
    """Rayleigh time t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) [s] (Li et al. 2005)."""
    return math.pi * radius * math.sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766)


def linear_contact_time(k: float, m_eff: float, zeta: float) -> float:
    """Contact duration of the linear spring-dashpot, pi / sqrt(k/m* (1 - zeta^2)) [s]."""
    return math.pi / math.sqrt(k / m_eff * (1.0 - zeta * zeta))


__all__ = [
    "linear_damping_ratio",
    "hertz_damping_beta",
    "liggghts_beta",
    "latching_unloading_ratio",
    "hertz_contact_time",
    "rayleigh_time",
    "linear_contact_time",
    "np",
]
