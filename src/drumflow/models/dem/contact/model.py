"""The contact model: one function that computes the contact kinematics once and combines a normal
law, its damping, a tangential law and a rolling law, each the sub-model of :mod:`drumflow.case.contact_registry` whose
literal law code it is given (:mod:`.dispatch`). The same function serves particle-particle and
particle-wall contacts (a wall is a body of infinite mass and radius with a prescribed velocity).

Parameter vector ``P`` and contact history: :mod:`.layout`.
"""

from __future__ import annotations

from numba import njit

from drumflow.models.dem.contact.dispatch import damping_normal_force, normal_force, rolling_torque, tangential_force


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
    fn_el, kn, sn = normal_force(nlaw, delta, r_eff, P, hist, k)
    fn, sq_sn_m = damping_normal_force(nlaw, fn_el, sn, m_eff, vn, P)
    fx, fy, fz, cx, cy, cz = tangential_force(tlaw, nlaw, fn * nx, fn * ny, fn * nz, cvx, cvy, cvz, vn, nx, ny, nz,
                                              delta, r_eff, m_eff, kn, sq_sn_m, fn, hist, k, P, dt)
    rx, ry, rz = rolling_torque(rlaw, wrx, wry, wrz, nx, ny, nz, fn_el, r_eff, P)
    return fx, fy, fz, cx, cy, cz, rx, ry, rz, fn_el
