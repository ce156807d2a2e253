"""linear -- linear spring, seed 003 (Table 2) / Walton & Braun 1986:

    F_n = k delta,  k = K1 m_ref g / d_ref

(003 Table 2's K1 is dimensionless: a stiffness in units of the reference particle weight over its
diameter; K1 = 2000 means a particle resting on another overlaps by d/2000), elastic energy
U = k delta^2 / 2. Damping: :mod:`..damping.linear_dashpot`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from drumflow.models.dem.contact.layout import P_K1

#: parameter-vector slots read
PARAMETERS = {P_K1: "spring constant k = K1 m g / d [N/m]"}


def pack(inputs) -> dict[int, float]:
    return {P_K1: inputs.linear_stiffness_n_m}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def force(delta, r_eff, P, hist, k):
    """(F_n elastic, stiffness, stiffness) of a linear spring [N, N/m, N/m]."""
    k1 = P[P_K1]
    return k1 * delta, k1, k1


def elastic_energy(delta, r_eff, P) -> float:
    """Elastic energy of linear springs, sum of k delta^2 / 2 [J] (NumPy)."""
    return float(np.sum(0.5 * P[P_K1] * delta**2))
