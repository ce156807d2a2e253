"""linear_history -- seed 003's tangential stiffness as a fraction of the normal one (003 Table 2,
K0/K1):

    k_t = (K0/K1) k_n(delta)   (k_n = k for the linear law, 4/3 E* sqrt(R* delta) for Hertz),

no tangential dashpot, with the spring history and the Coulomb limit of :mod:`.spring`. (Walton &
Braun's incremental-slip softening of k_t is not reproduced: this is a linear spring with history
and a Coulomb cap.)
"""

from __future__ import annotations

from numba import njit

from drumflow.models.dem.contact.layout import P_KT_RATIO, P_MU
from drumflow.models.dem.contact.tangential.spring import spring_force

#: parameter-vector slots read
PARAMETERS = {P_KT_RATIO: "K0 / K1: tangential / normal stiffness", P_MU: "Coulomb friction coefficient mu"}


def pack(inputs) -> dict[int, float]:
    return {P_KT_RATIO: inputs.tangential_stiffness_ratio, P_MU: inputs.friction}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def force(nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn, hist, k, P, dt):
    """Normal force plus the spring's force (k_t = K0/K1 k_n, no dashpot), and c = n x F_t."""
    kt = P[P_KT_RATIO] * kn
    return spring_force(kt, 0.0, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, fn, hist, k, P, dt)
