"""The contact model: one function that computes the contact geometry once and combines a normal
law, its damping, a tangential law and a rolling law, chosen by literal law codes. The same function
serves particle-particle and particle-wall contacts (a wall is a body of infinite mass and radius
with a prescribed velocity).

Parameter vector ``P`` (float64, one per interaction kind: particle-particle, particle-wall):
"""

from __future__ import annotations

import math

from numba import njit

from drumflow.models.dem.contact.normal import latching_normal, linear_normal
from drumflow.models.dem.contact.rolling import cdt_torque
from drumflow.models.dem.contact.tangential import coulomb_spring_force, rotate_spring

# indices into the parameter vector
P_E_STAR = 0  # effective Young's modulus E* [Pa]
P_G_STAR = 1  # effective shear modulus G* [Pa]
P_BETA = 2  # Hertz damping beta (damping.hertz_damping_beta)
P_K1 = 3  # linear spring constant k = K1 m g / d [N/m]
P_ZETA = 4  # linear dashpot damping ratio
P_K2_RATIO = 5  # latching: k2 / k1 = 1 / e^2
P_KT_RATIO = 6  # linear_history: K0 / K1
P_MU = 7  # Coulomb friction
P_MU_R = 8  # rolling friction coefficient
P_KT_SN = 9  # sqrt(k_t / S_n) = sqrt(4 G* / E*) for Hertz-Mindlin (so gamma_t reuses gamma_n's root)
N_PARAMS = 10

#: internal normal-law codes (the latching option of "linear" is its own code)
NORMAL_HERTZ = 0
NORMAL_LINEAR_DASHPOT = 1
NORMAL_LINEAR_LATCHING = 2

#: contact history per contact: tangential spring xi (3) and the largest overlap (latching spring
#: only; the engine allocates 3 columns for the other laws)
HISTORY_WIDTH = 4


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def contact_force(nlaw, tlaw, rlaw, nx, ny, nz, delta, r_eff, m_eff, li, lj,
                  vx, vy, vz, wsx, wsy, wsz, wrx, wry, wrz, hist, k, P, dt):
    """Force on i and torques of one contact; updates ``hist[k]``.

    n: unit normal pointing from j (or the wall) to i; delta > 0 the overlap; li, lj the lever arms
    (distance of the contact point from the centres; lj = 0 for a wall); v = v_i - v_j (centre
    velocities; for a wall, minus the wall's velocity at the contact point); ws = li omega_i +
    lj omega_j (so that the contact-point relative velocity is v - ws x n); wr = omega_i - omega_j
    for the rolling law.

    Returns (Fx, Fy, Fz, cx, cy, cz, rx, ry, rz, fn_el): the force on i, c = n x F_t (torque on i is
    -li c + r, on j -lj c - r), the rolling torque r on i, and the elastic normal force.
    """
    # relative velocity of the contact points
    cvx = vx - (wsy * nz - wsz * ny)
    cvy = vy - (wsz * nx - wsx * nz)
    cvz = vz - (wsx * ny - wsy * nx)
    vn = cvx * nx + cvy * ny + cvz * nz
    # ---- normal law + damping
    root = 0.0  # sqrt(R* delta)
    sq_sn_m = 0.0  # sqrt(S_n m*)
    if nlaw == NORMAL_HERTZ:
        root = math.sqrt(r_eff * delta)
        kn = (4.0 / 3.0) * P[P_E_STAR] * root
        fn_el = kn * delta
        sq_sn_m = math.sqrt(2.0 * P[P_E_STAR] * root * m_eff)
        fn = fn_el - 2.0 * 0.9128709291752769 * P[P_BETA] * sq_sn_m * vn  # 0.91287 = sqrt(5/6)
    elif nlaw == NORMAL_LINEAR_DASHPOT:
        fn_el, kn = linear_normal(delta, P[P_K1])
        fn = fn_el - 2.0 * P[P_ZETA] * math.sqrt(kn * m_eff) * vn
    else:
        k1 = P[P_K1]
        fn_el, dmax = latching_normal(delta, hist[k, 3], k1, k1 * P[P_K2_RATIO])
        hist[k, 3] = dmax
        fn = fn_el
        kn = k1
    fx = fn * nx
    fy = fn * ny
    fz = fn * nz
    cx = 0.0
    cy = 0.0
    cz = 0.0
    # ---- tangential law
    if tlaw != 2:
        vtx = cvx - vn * nx
        vty = cvy - vn * ny
        vtz = cvz - vn * nz
        hx, hy, hz = rotate_spring(hist[k, 0], hist[k, 1], hist[k, 2], nx, ny, nz)
        hx += vtx * dt
        hy += vty * dt
        hz += vtz * dt
        if tlaw == 0:
            if nlaw == NORMAL_HERTZ:
                kt = 8.0 * P[P_G_STAR] * root
                # sqrt(k_t m*) = sqrt(4 G*/E*) sqrt(S_n m*)
                gt = 2.0 * 0.9128709291752769 * P[P_BETA] * P[P_KT_SN] * sq_sn_m
            else:
                kt = 8.0 * P[P_G_STAR] * math.sqrt(r_eff * delta)
                gt = 2.0 * P[P_ZETA] * math.sqrt(kt * m_eff)
        else:
            kt = P[P_KT_RATIO] * kn
            gt = 0.0
        fmax = P[P_MU] * (fn if fn > 0.0 else 0.0)
        ftx, fty, ftz, hx, hy, hz = coulomb_spring_force(hx, hy, hz, kt, gt, vtx, vty, vtz, fmax)
        hist[k, 0] = hx
        hist[k, 1] = hy
        hist[k, 2] = hz
        fx += ftx
        fy += fty
        fz += ftz
        cx = ny * ftz - nz * fty
        cy = nz * ftx - nx * ftz
        cz = nx * fty - ny * ftx
    # ---- rolling law
    rx = 0.0
    ry = 0.0
    rz = 0.0
    if rlaw == 0:
        rx, ry, rz = cdt_torque(wrx, wry, wrz, P[P_MU_R], fn_el, r_eff)
    return fx, fy, fz, cx, cy, cz, rx, ry, rz, fn_el
