"""hertz -- Hertz 1882; as LIGGGHTS ``model hertz`` (Di Renzo & Di Maio 2004, eq 3):

    F_n = k_n delta,  k_n = 4/3 E* sqrt(R* delta)      (i.e. F_n = 4/3 E* sqrt(R*) delta^(3/2))
    S_n = dF_n/d delta = 2 E* sqrt(R* delta)           (the tangent stiffness used by the damping)
    elastic energy U = 8/15 E* sqrt(R*) delta^(5/2)

Damping: :mod:`..damping.hertz_restitution`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from drumflow.models.dem.contact.layout import P_E_STAR

#: parameter-vector slots read
PARAMETERS = {P_E_STAR: "effective Young's modulus E* [Pa]"}


def pack(inputs) -> dict[int, float]:
    return {P_E_STAR: inputs.e_star}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def force(delta, r_eff, P, hist, k):
    """(F_n elastic, secant stiffness k_n, tangent stiffness S_n) of a Hertz contact [N, N/m, N/m]."""
    root = math.sqrt(r_eff * delta)
    kn = (4.0 / 3.0) * P[P_E_STAR] * root
    return kn * delta, kn, 2.0 * P[P_E_STAR] * root


def elastic_energy(delta, r_eff, P) -> float:
    """Elastic energy of Hertz contacts, sum of 8/15 E* sqrt(R*) delta^(5/2) [J] (NumPy)."""
    d = np.maximum(delta, 0.0)
    return float(np.sum(8.0 / 15.0 * P[P_E_STAR] * np.sqrt(r_eff) * d**2.5))
