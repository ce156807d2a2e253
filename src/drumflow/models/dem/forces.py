"""The contact forces of one step (Numba kernels): the race-free two-phase pair loop, then per
particle the walls (:mod:`.wall_forces`) and, fused, the closing half kick.

Race-free accumulation: the particles (sorted by cell, x-column major) are cut into slabs such that
a pair of a row in slab s has its partner in slab s or s + 1 (:func:`.neighbours.slab_bounds`); the
pair loop runs the even slabs in parallel, then the odd ones, each pair adding its force and torques
straight into both particles (no per-pair buffer, no second pass over the pairs); then a loop over
the particles adds the walls and the closing half kick. No two threads write to one location and
the summation order is fixed by the slabs, which depend on the state only, so a run is
bit-reproducible for any thread count.
"""

from __future__ import annotations

import math

import numpy as np
from numba import literally, njit, prange

from drumflow.models.dem.config import G_BETA, G_GX, G_GY, G_GZ, G_LENGTH, G_OMEGA, G_RADIUS, G_ROCK_F
from drumflow.models.dem.contact.model import contact_force
from drumflow.models.dem.wall_forces import lifter_setup, walls_and_kick
from drumflow.models.dem.walls.end_walls import PERIODIC
from drumflow.models.dem.walls.motion import gravity_vector


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _pair_delta(end_mode, pos, rad, i, j, ai, length):
    """Separation (dx, dy, dz), its square and the contact distance a_i + a_j of pair (i, j)."""
    dx = pos[i, 0] - pos[j, 0]
    dy = pos[i, 1] - pos[j, 1]
    dz = pos[i, 2] - pos[j, 2]
    if end_mode == PERIODIC:
        dz -= length * np.floor(dz / length + 0.5)
    return dx, dy, dz, dx * dx + dy * dy + dz * dz, ai + rad[j]


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _touching_pairs(end_mode, pos, rad, i, ai, row_start, partner, history, active, length, touching):
    """Row i's pairs in contact, written to ``touching[:count]`` (branch-free: about a third of the
    listed pairs touch, in no predictable pattern); pairs that stopped touching have their history
    cleared. Returns count."""
    m = 0
    for k in range(row_start[i], row_start[i + 1]):
        dx, dy, dz, r2, rs = _pair_delta(end_mode, pos, rad, i, partner[k], ai, length)
        now = np.uint8(1) if r2 < rs * rs else np.uint8(0)
        if active[k] > now:  # contact just ended (rare)
            for w in range(history.shape[1]):
                history[k, w] = 0.0
        active[k] = now
        touching[m] = k
        m += now
    return m


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _pair_contact(nlaw, tlaw, rlaw, end_mode, pos, vel, omg, rad, mass, i, j, k, ai, history, P_pp,
                  dt_hist, length):
    """Force on i and the torques on i and j of the touching pair k = (i, j), and its overlap ratio."""
    dx, dy, dz, r2, rs = _pair_delta(end_mode, pos, rad, i, j, ai, length)
    aj = rad[j]
    r = math.sqrt(r2)
    delta = rs - r
    inv_r = 1.0 / r
    nx = dx * inv_r
    ny = dy * inv_r
    nz = dz * inv_r
    li = ai - 0.5 * delta
    lj = aj - 0.5 * delta
    m_eff = mass[i] * mass[j] / (mass[i] + mass[j])
    r_eff = ai * aj / rs
    fx, fy, fz, cx, cy, cz, qx, qy, qz, fn_el = contact_force(
        nlaw, tlaw, rlaw, nx, ny, nz, delta, r_eff, m_eff, li, lj,
        vel[i, 0] - vel[j, 0], vel[i, 1] - vel[j, 1], vel[i, 2] - vel[j, 2],
        li * omg[i, 0] + lj * omg[j, 0], li * omg[i, 1] + lj * omg[j, 1], li * omg[i, 2] + lj * omg[j, 2],
        omg[i, 0] - omg[j, 0], omg[i, 1] - omg[j, 1], omg[i, 2] - omg[j, 2],
        history, k, P_pp, dt_hist)
    return (fx, fy, fz, -li * cx + qx, -li * cy + qy, -li * cz + qz, -lj * cx - qx, -lj * cy - qy,
            -lj * cz - qz, delta / min(ai, aj))


@njit(cache=True, fastmath=False, error_model="numpy")
def _max_row(row_start):
    longest = 0
    for i in range(row_start.shape[0] - 1):
        if row_start[i + 1] - row_start[i] > longest:
            longest = row_start[i + 1] - row_start[i]
    return longest


@njit(cache=True, fastmath=False, parallel=True, error_model="numpy")
def compute_forces(nlaw, tlaw, rlaw, end_mode, lifters, pos, vel, omg, rad, mass, force, torque,
                   row_start, partner, slab_start, history, active,
                   wall_history, lifter_history, P_pp, P_pw, geom, t, dt_hist, overlap_ratio, wall_torque,
                   inv_mass, inv_inertia, half_dt):
    """Contact forces and torques at time t; ``dt_hist`` the spring increment time (0: no update).
    With half_dt > 0 the closing half kick v += half_dt F/m, w += half_dt T/I is fused into the
    wall loop (one pass less over the particles). ``lifters`` (literal 0/1) compiles the lifter
    contacts in or out; their tangential springs live in ``lifter_history`` (row n_lifters i + l).

    Race-free two-phase pair loop: the particles are cut into slabs (``slab_start``,
    :func:`.neighbours.slab_bounds`) such that a pair of a row in slab s has its partner in slab s
    or s + 1. Phase 0 runs the even slabs in parallel, phase 1 the odd ones; within a slab the rows
    go in increasing i and each pair adds its force and torques straight into both particles, so no
    two threads ever write to one particle and every sum is taken in one fixed order (gravity, then
    the phases' contributions in row order) whatever the thread count. Then, per particle, the
    walls, the totals and the closing half kick."""
    literally(nlaw)
    literally(tlaw)
    literally(rlaw)
    literally(end_mode)
    literally(lifters)
    n = pos.shape[0]
    length = geom[G_LENGTH]
    omega = geom[G_OMEGA]
    radius = geom[G_RADIUS]
    gx, gy, gz = gravity_vector(t, geom[G_GX], geom[G_GY], geom[G_GZ], geom[G_BETA], geom[G_ROCK_F])
    n_lift, lift_h, lift_ht, cw, sw, lift_far = lifter_setup(lifters, geom, t, omega, radius)
    wp = (omega, radius, length, lift_h, lift_ht, cw, sw, lift_far)
    for i in prange(n):
        m = mass[i]
        force[i, 0] = m * gx
        force[i, 1] = m * gy
        force[i, 2] = m * gz
        torque[i, 0] = 0.0
        torque[i, 1] = 0.0
        torque[i, 2] = 0.0
    longest = _max_row(row_start)
    # slab_start packs [nslab, bounds (nslab + 1), order of phase 0, order of phase 1] (Engine._slabs)
    nslab = slab_start[0]
    for phase in range(2):
        m = (nslab - phase + 1) // 2
        first = nslab + 2 + (0 if phase == 0 else (nslab + 1) // 2)
        for qs in prange(m):
            # a work-balanced order: each thread's static block of iterations holds about the same
            # number of pairs; which thread takes a slab changes no bit (a particle's pairs come
            # from its own slab and the one before, in different phases)
            s = 2 * slab_start[first + qs] + phase
            touching = np.empty(longest, np.int64)
            for i in range(slab_start[1 + s], slab_start[2 + s]):
                ai = rad[i]
                worst = overlap_ratio[i]
                fx = force[i, 0]
                fy = force[i, 1]
                fz = force[i, 2]
                tx = torque[i, 0]
                ty = torque[i, 1]
                tz = torque[i, 2]
                count = _touching_pairs(end_mode, pos, rad, i, ai, row_start, partner, history, active, length,
                                        touching)
                for q in range(count):
                    k = touching[q]
                    j = partner[k]
                    (pfx, pfy, pfz, tix, tiy, tiz, tjx, tjy, tjz, ratio) = _pair_contact(
                        nlaw, tlaw, rlaw, end_mode, pos, vel, omg, rad, mass, i, j, k, ai, history, P_pp,
                        dt_hist, length)
                    fx += pfx
                    fy += pfy
                    fz += pfz
                    tx += tix
                    ty += tiy
                    tz += tiz
                    force[j, 0] -= pfx
                    force[j, 1] -= pfy
                    force[j, 2] -= pfz
                    torque[j, 0] += tjx
                    torque[j, 1] += tjy
                    torque[j, 2] += tjz
                    if ratio > worst:
                        worst = ratio
                force[i, 0] = fx
                force[i, 1] = fy
                force[i, 2] = fz
                torque[i, 0] = tx
                torque[i, 1] = ty
                torque[i, 2] = tz
                overlap_ratio[i] = worst
    for i in prange(n):
        walls_and_kick(nlaw, tlaw, rlaw, end_mode, lifters, i,
                        (force[i, 0], force[i, 1], force[i, 2], torque[i, 0], torque[i, 1], torque[i, 2]),
                        overlap_ratio[i], pos, vel, omg, rad, mass, force, torque, wall_history, lifter_history,
                        P_pw, geom, dt_hist, overlap_ratio, wall_torque, inv_mass, inv_inertia, half_dt, n_lift, wp)
    return 0

