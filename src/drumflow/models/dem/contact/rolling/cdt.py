"""cdt -- constant directional torque, as LIGGGHTS ``rolling_friction cdt`` (Ai et al. 2011, model A):

    tau_i = -mu_r |F_n,el| R* w / |w|,   w = omega_i - omega_j

(against a wall: omega_j = the wall's angular velocity, the drum's for the rotating cylinder and
rotating end walls, zero for static end walls), and tau_j = -tau_i. F_n,el is the elastic normal
force, R* the effective radius (R_i against a wall). mu_r is dimensionless (a coefficient, not a
length): the resisting torque is mu_r R* F_n. Below |w| = 1e-12 rad/s the torque is zero.

A sphere rolling on a plane with this torque decelerates at a = 5/7 mu_r g (rolling without slip,
I = 2/5 m R^2) and stops after s = 7 v0^2 / (10 mu_r g) (tests/models/dem/test_friction_rolling.py).
"""

from __future__ import annotations

import math

from numba import njit

from drumflow.models.dem.contact.layout import P_MU_R

#: below this relative angular speed [rad/s] the CDT torque is switched off
OMEGA_EPS = 1e-12

#: parameter-vector slots read
PARAMETERS = {P_MU_R: "rolling friction coefficient mu_r"}


def pack(inputs) -> dict[int, float]:
    return {P_MU_R: inputs.rolling_friction}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def cdt_torque(wx, wy, wz, mu_r, fn_el, r_eff):
    """CDT rolling torque on particle i for relative angular velocity w = omega_i - omega_j."""
    w = math.sqrt(wx * wx + wy * wy + wz * wz)
    if w < OMEGA_EPS or fn_el <= 0.0:
        return 0.0, 0.0, 0.0
    s = -mu_r * fn_el * r_eff / w
    return s * wx, s * wy, s * wz


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def torque(wx, wy, wz, fn_el, r_eff, P):
    return cdt_torque(wx, wy, wz, P[P_MU_R], fn_el, r_eff)
