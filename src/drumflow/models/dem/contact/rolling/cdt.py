"""cdt -- constant directional torque, as LIGGGHTS ``rolling_friction cdt`` (Ai et al. 2011, model A):

    tau_i = -mu_r |F_n,el| R* (w - (w.n) n) / |w|,   w = omega_i - omega_j

(against a wall: omega_j = the wall's angular velocity, the drum's for the rotating cylinder and
rotating end walls, zero for static end walls), and tau_j = -tau_i. F_n,el is the elastic normal
force, R* the effective radius (R_i against a wall), n the contact normal. The torque resists
rolling only: its part along the normal (twisting, spin about n) is removed after the direction
w / |w| is taken, as LIGGGHTS does with ``torsionTorque`` off (its default), so a pure twist feels
no torque. mu_r is dimensionless (a coefficient, not a length): the resisting torque is at most
mu_r R* F_n. Below |w| = 1e-12 rad/s the torque is zero.

Against a wall drumflow resists the spin relative to the wall, w = omega_i - Omega_wall (a frame-
independent choice); LIGGGHTS takes the particle's own omega_i there. The two differ only while a
particle's spin lies between 0 and the wall's (docs/models/dem-contact-laws.md, "Wall contacts
compared with LIGGGHTS 3.8").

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
def cdt_torque(wx, wy, wz, nx, ny, nz, mu_r, fn_el, r_eff):
    """CDT rolling torque on particle i for relative angular velocity w = omega_i - omega_j and
    contact normal n (module docstring: the twisting part removed)."""
    w = math.sqrt(wx * wx + wy * wy + wz * wz)
    if w < OMEGA_EPS or fn_el <= 0.0:
        return 0.0, 0.0, 0.0
    twist = wx * nx + wy * ny + wz * nz
    s = -mu_r * fn_el * r_eff / w
    return s * (wx - twist * nx), s * (wy - twist * ny), s * (wz - twist * nz)


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def torque(wx, wy, wz, nx, ny, nz, fn_el, r_eff, P):
    return cdt_torque(wx, wy, wz, nx, ny, nz, P[P_MU_R], fn_el, r_eff)
