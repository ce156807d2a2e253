"""Packing material properties into the kernels' parameter vectors (Python side: validate, mix, pack).

Effective moduli (same material on both sides unless a wall modulus is given):
    1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,   1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j
A wall is treated as the particle material (E_w = E, nu_w = nu) unless given.
"""

from __future__ import annotations

import numpy as np

from drumflow.models.dem.contact import NORMAL_LAWS, ROLLING_LAWS, TANGENTIAL_LAWS
from drumflow.models.dem.contact.damping import hertz_damping_beta, latching_unloading_ratio, linear_damping_ratio
from drumflow.models.dem.contact.model import (N_PARAMS, NORMAL_HERTZ, NORMAL_LINEAR_DASHPOT, NORMAL_LINEAR_LATCHING, P_BETA, P_E_STAR,
                    P_G_STAR, P_K1, P_K2_RATIO, P_KT_RATIO, P_KT_SN, P_MU, P_MU_R, P_ZETA)


def effective_moduli(e1: float, nu1: float, e2: float, nu2: float) -> tuple[float, float]:
    """(E*, G*) of two bodies (Hertz; Mindlin as in LIGGGHTS)."""
    e_star = 1.0 / ((1 - nu1**2) / e1 + (1 - nu2**2) / e2)
    g_star = 1.0 / (2 * (2 - nu1) * (1 + nu1) / e1 + 2 * (2 - nu2) * (1 + nu2) / e2)
    return e_star, g_star


def normal_code(normal_law: str, latching: bool) -> int:
    if normal_law not in NORMAL_LAWS:
        raise ValueError(f"normal_law {normal_law!r}: must be one of {', '.join(NORMAL_LAWS)}")
    if normal_law == "hertz":
        return NORMAL_HERTZ
    return NORMAL_LINEAR_LATCHING if latching else NORMAL_LINEAR_DASHPOT


def tangential_code(law: str) -> int:
    if law not in TANGENTIAL_LAWS:
        raise ValueError(f"tangential_law {law!r}: must be one of {', '.join(TANGENTIAL_LAWS)}")
    return TANGENTIAL_LAWS[law]


def rolling_code(law: str) -> int:
    if law not in ROLLING_LAWS:
        raise ValueError(f"rolling_law {law!r}: must be one of {', '.join(ROLLING_LAWS)}")
    return ROLLING_LAWS[law]


def pack_parameters(*, youngs_modulus_pa: float, poisson_ratio: float, restitution: float, friction: float,
                    rolling_friction: float, linear_stiffness_n_m: float = 0.0, tangential_stiffness_ratio: float = 0.7,
                    wall: bool = False, wall_youngs_modulus_pa: float | None = None,
                    wall_poisson_ratio: float | None = None) -> np.ndarray:
    """The parameter vector of one interaction kind (see :mod:`.model` for the layout)."""
    if not 0.0 < restitution <= 1.0:
        raise ValueError(f"restitution {restitution!r}: must be in (0, 1]")
    e2 = youngs_modulus_pa
    nu2 = poisson_ratio
    if wall:
        e2 = wall_youngs_modulus_pa if wall_youngs_modulus_pa is not None else youngs_modulus_pa
        nu2 = wall_poisson_ratio if wall_poisson_ratio is not None else poisson_ratio
    e_star, g_star = effective_moduli(youngs_modulus_pa, poisson_ratio, e2, nu2)
    p = np.zeros(N_PARAMS)
    p[P_E_STAR] = e_star
    p[P_G_STAR] = g_star
    p[P_BETA] = hertz_damping_beta(restitution)
    p[P_K1] = linear_stiffness_n_m
    p[P_ZETA] = linear_damping_ratio(restitution)
    p[P_K2_RATIO] = latching_unloading_ratio(restitution)
    p[P_KT_RATIO] = tangential_stiffness_ratio
    p[P_MU] = friction
    p[P_MU_R] = rolling_friction
    p[P_KT_SN] = np.sqrt(4.0 * g_star / e_star)
    return p
