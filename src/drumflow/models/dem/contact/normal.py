"""Normal contact force laws (the elastic part; damping is :mod:`.damping`).

Notation: overlap ``delta > 0``, effective radius R* = R_i R_j / (R_i + R_j) (R* = R_i against a
wall), effective mass m* = m_i m_j / (m_i + m_j) (m* = m_i against a wall), effective modulus
1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j.

hertz (code 0) -- Hertz 1882; as LIGGGHTS ``model hertz`` (Di Renzo & Di Maio 2004, eq 3):
    F_n = k_n delta,  k_n = 4/3 E* sqrt(R* delta)      (i.e. F_n = 4/3 E* sqrt(R*) delta^(3/2))
    S_n = dF_n/d delta = 2 E* sqrt(R* delta)           (the tangent stiffness used by the damping)
    elastic energy U = 8/15 E* sqrt(R*) delta^(5/2)

linear (code 1) -- linear spring, seed 003 / Walton & Braun 1986:
    F_n = k delta,  k = K1 m_ref g / d_ref             (003 Table 2's K1 is dimensionless: a
    stiffness in units of the reference particle weight over its diameter; K1 = 2000 means a
    particle resting on another overlaps by d/2000)
    with the *latching spring* option (Walton & Braun 1986, "partially latching spring"): loading
    along k1 = k, unloading along k2 = k1 / e^2 from the largest overlap delta_max,
        F_n = k1 delta                         while delta >= delta_max (loading),
        F_n = max(k2 (delta - delta_0), 0),    delta_0 = delta_max (1 - k1/k2) (unloading),
    so that the rebound speed is exactly e times the impact speed (e = sqrt(k1/k2)); no dashpot.
"""

from __future__ import annotations

import math

from numba import njit

HERTZ = 0
LINEAR = 1


@njit(cache=True, fastmath=False, error_model="numpy")
def hertz_normal(delta, r_eff, e_star):
    """(F_n elastic, tangent stiffness S_n) of a Hertz contact [N, N/m]."""
    root = math.sqrt(r_eff * delta)
    return (4.0 / 3.0) * e_star * root * delta, 2.0 * e_star * root


@njit(cache=True, fastmath=False, error_model="numpy")
def linear_normal(delta, k1):
    """(F_n elastic, stiffness) of a linear spring [N, N/m]."""
    return k1 * delta, k1


@njit(cache=True, fastmath=False, error_model="numpy")
def latching_normal(delta, delta_max, k1, k2):
    """(F_n, new delta_max) of Walton & Braun's latching spring (loading k1, unloading k2)."""
    if delta >= delta_max:
        return k1 * delta, delta
    f = k2 * (delta - delta_max * (1.0 - k1 / k2))
    if f < 0.0:
        f = 0.0
    return f, delta_max


def hertz_energy(delta, r_eff, e_star):
    """Elastic energy of a Hertz contact, 8/15 E* sqrt(R*) delta^(5/2) [J] (numpy)."""
    import numpy as np

    d = np.maximum(delta, 0.0)
    return 8.0 / 15.0 * e_star * np.sqrt(r_eff) * d**2.5
