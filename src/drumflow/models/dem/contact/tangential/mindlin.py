"""mindlin -- Mindlin 1949 no-slip stiffness, LIGGGHTS ``tangential history`` with ``model hertz``
(Di Renzo & Di Maio 2004, eq 10):

    k_t = 8 G* sqrt(R* delta),  1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j
    gamma_t from the normal law's damping form (:mod:`..damping`): 2 sqrt(5/6) beta sqrt(k_t m*)
    with Hertz (the same beta as the normal damping; zero for e = 1), 2 zeta sqrt(k_t m*) with the
    linear laws

with the spring history and the Coulomb limit of :mod:`.spring`.
"""

from __future__ import annotations

import math

from numba import njit

from drumflow.models.dem.contact.dispatch import damping_tangential_coefficient
from drumflow.models.dem.contact.layout import P_G_STAR, P_MU
from drumflow.models.dem.contact.tangential.spring import spring_force

#: parameter-vector slots read
PARAMETERS = {P_G_STAR: "effective shear modulus G* [Pa]", P_MU: "Coulomb friction coefficient mu"}


def pack(inputs) -> dict[int, float]:
    return {P_G_STAR: inputs.g_star, P_MU: inputs.friction}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def force(nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn, hist, k, P, dt):
    """Normal force plus the Mindlin spring's force, and c = n x F_t."""
    kt = 8.0 * P[P_G_STAR] * math.sqrt(r_eff * delta)
    gt = damping_tangential_coefficient(nlaw, kt, m_eff, sq_sn_m, P)
    return spring_force(kt, gt, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, fn, hist, k, P, dt)
