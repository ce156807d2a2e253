"""The time loop: velocity Verlet for translation and rotation, the contact laws specialised at
compile time, the neighbour list rebuilt on a skin criterion.

Integrator (velocity Verlet, as LIGGGHTS ``nve/sphere``), per step of dt:
    v += dt/2 F/m,  w += dt/2 T/I,  x += dt v          (kick-drift)
    [rebuild the neighbour list if a particle moved more than skin/2 since the last build]
    F, T = forces(x, v, w, t + dt)                      (damping uses the half-step velocities)
    v += dt/2 F/m,  w += dt/2 T/I                       (kick)
The law codes (normal, tangential, rolling, end-wall mode) are Numba literals: one machine-code
specialisation per combination, compiled on first use and cached on disk; no law test remains in the
hot loop.

Race-free accumulation: the particles (sorted by cell, x-column major) are cut into slabs such that
a pair of a row in slab s has its partner in slab s or s + 1; the pair loop runs the even slabs in
parallel, then the odd ones, each pair adding its force and torques straight into both particles
(no per-pair buffer, no second pass over the pairs); then a loop over the particles adds the walls
and the closing half kick. No two threads write to one location and the summation order is fixed
by the slabs, which depend on the state only, so a run is bit-reproducible for any thread count.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numba
import numpy as np
from numba import literally, njit, prange

from drumflow.models.dem.contact.model import HISTORY_WIDTH, contact_force
from drumflow.models.dem.neighbours import build_half_list, carry_history, slab_bounds, spatial_order
from drumflow.models.dem.state import ParticleState
from drumflow.models.dem.walls.cylinder import cylinder_contact
from drumflow.models.dem.walls.end_walls import PERIODIC, ROTATING
from drumflow.models.dem.walls.lifters import lifter_contact
from drumflow.models.dem.walls.motion import gravity_vector

# geometry / control vector indices
G_RADIUS, G_LENGTH, G_OMEGA, G_GX, G_GY, G_GZ, G_BETA, G_ROCK_F, G_DT, G_SKIN = range(10)
#: lifters: count, height, half thickness, then (cos, sin) of each plate's angle at t = 0
G_NLIFT, G_LIFT_H, G_LIFT_HT, G_LIFT0 = 10, 11, 12, 13
#: most lifters
MAX_LIFTERS = 24
N_GEOM = G_LIFT0 + 2 * MAX_LIFTERS
#: number of wall history rows per particle: cylinder, end wall z = 0, end wall z = L
N_WALLS = 3
#: below this many particles the kernels run on one thread
SMALL_SYSTEM = 4000


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _wall_contact(nlaw, tlaw, rlaw, nx, ny, nz, delta, ai, m, vel, omg, i, vwx, vwy, wall_spin,
                  wall_history, kw, P_pw, dt_hist):
    """Particle ``i`` against a wall moving at (vwx, vwy, 0) and spinning at ``wall_spin`` about z,
    contact normal (nx, ny, nz) and overlap ``delta``: the force on the particle, its torque about
    the particle centre (lever li = a - delta/2) and the rolling torque's z part ``qz`` (for the
    torque on the drum). The same contact model as particle-particle contacts, the wall being a
    body of infinite radius and mass."""
    li = ai - 0.5 * delta
    wfx, wfy, wfz, cx, cy, cz, qx, qy, qz, fn_el = contact_force(
        nlaw, tlaw, rlaw, nx, ny, nz, delta, ai, m, li, 0.0,
        vel[i, 0] - vwx, vel[i, 1] - vwy, vel[i, 2],
        li * omg[i, 0], li * omg[i, 1], li * omg[i, 2],
        omg[i, 0], omg[i, 1], omg[i, 2] - wall_spin,
        wall_history, kw, P_pw, dt_hist)
    return wfx, wfy, wfz, -li * cx + qx, -li * cy + qy, -li * cz + qz, qz


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _clear_slot(history, k):
    """history[k] = 0, writing only the entries that are not already +0.0 (a wall slot is cleared at
    every step without contact: reads, not stores, keep the cache lines clean)."""
    for w in range(history.shape[1]):
        v = history[k, w]
        if v != 0.0 or math.copysign(1.0, v) < 0.0:
            history[k, w] = 0.0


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


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _add6(acc, fx, fy, fz, tx, ty, tz):
    """A contact's force and torque added to the running sums ``acc`` (fx, fy, fz, tx, ty, tz),
    component by component in the order they arrive."""
    return (acc[0] + fx, acc[1] + fy, acc[2] + fz, acc[3] + tx, acc[4] + ty, acc[5] + tz)


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _walls_and_kick(nlaw, tlaw, rlaw, end_mode, lifters, i, sums, worst, pos, vel, omg, rad, mass, force,
                    torque, wall_history, lifter_history, P_pw, geom, dt_hist, overlap_ratio, wall_torque,
                    inv_mass, inv_inertia, half_dt, n_lift, wp):
    """Particle i's wall contacts added to its pair sums ``sums`` (fx, fy, fz, tx, ty, tz), the totals
    stored, the closing half kick (half_dt > 0). ``wp``: (omega, radius, length, lift_h, lift_ht, cw,
    sw, lift_far). (At most 30 arguments: a longer call is compiled as a *args call, which Numba
    cannot inline.)"""
    acc = sums
    omega, radius, length, lift_h, lift_ht, cw, sw, lift_far = wp
    m = mass[i]
    ai = rad[i]
    x = pos[i, 0]
    y = pos[i, 1]
    z = pos[i, 2]
    drum_tz = 0.0
    # cylinder wall (rotating with the drum)
    delta, nx, ny, px, py, vwx, vwy = cylinder_contact(x, y, ai, radius, omega)
    kw = N_WALLS * i
    if delta > 0.0:
        wfx, wfy, wfz, wtx, wty, wtz, qz = _wall_contact(
            nlaw, tlaw, rlaw, nx, ny, 0.0, delta, ai, m, vel, omg, i, vwx, vwy, omega,
            wall_history, kw, P_pw, dt_hist)
        acc = _add6(acc, wfx, wfy, wfz, wtx, wty, wtz)
        drum_tz -= px * wfy - py * wfx + qz
        if delta / ai > worst:
            worst = delta / ai
    else:
        _clear_slot(wall_history, kw)
    if end_mode != PERIODIC:
        w_omega = omega if end_mode == ROTATING else 0.0
        for side in range(2):
            kw = N_WALLS * i + 1 + side
            if side == 0:
                delta = ai - z
                nz = 1.0
            else:
                delta = z + ai - length
                nz = -1.0
            if delta > 0.0:
                wfx, wfy, wfz, wtx, wty, wtz, qz = _wall_contact(
                    nlaw, tlaw, rlaw, 0.0, 0.0, nz, delta, ai, m, vel, omg, i,
                    -w_omega * y, w_omega * x, w_omega, wall_history, kw, P_pw, dt_hist)
                acc = _add6(acc, wfx, wfy, wfz, wtx, wty, wtz)
                if end_mode == ROTATING:
                    drum_tz -= x * wfy - y * wfx + qz
                if delta / ai > worst:
                    worst = delta / ai
            else:
                _clear_slot(wall_history, kw)
    if lifters:
        far = lift_far - ai
        if far <= 0.0 or x * x + y * y >= far * far:
            for li_ in range(n_lift):
                kl = n_lift * i + li_
                cb = geom[G_LIFT0 + 2 * li_]
                sb = geom[G_LIFT0 + 2 * li_ + 1]
                delta, nx, ny, px, py = lifter_contact(x, y, ai, radius, lift_h, lift_ht,
                                                       cb * cw - sb * sw, sb * cw + cb * sw)
                if delta > 0.0:
                    wfx, wfy, wfz, wtx, wty, wtz, qz = _wall_contact(
                        nlaw, tlaw, rlaw, nx, ny, 0.0, delta, ai, m, vel, omg, i, -omega * py,
                        omega * px, omega, lifter_history, kl, P_pw, dt_hist)
                    acc = _add6(acc, wfx, wfy, wfz, wtx, wty, wtz)
                    drum_tz -= px * wfy - py * wfx + qz
                    if delta / ai > worst:
                        worst = delta / ai
                else:
                    _clear_slot(lifter_history, kl)
    fx, fy, fz, tx, ty, tz = acc
    overlap_ratio[i] = worst
    wall_torque[i] = drum_tz
    force[i, 0] = fx
    force[i, 1] = fy
    force[i, 2] = fz
    torque[i, 0] = tx
    torque[i, 1] = ty
    torque[i, 2] = tz
    if half_dt > 0.0:
        a = half_dt * inv_mass[i]
        b = half_dt * inv_inertia[i]
        vel[i, 0] += a * fx
        vel[i, 1] += a * fy
        vel[i, 2] += a * fz
        omg[i, 0] += b * tx
        omg[i, 1] += b * ty
        omg[i, 2] += b * tz


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def _lifter_setup(lifters, geom, t, omega, radius):
    n_lift = 0
    lift_h = 0.0
    lift_ht = 0.0
    cw = 1.0
    sw = 0.0
    lift_far = 0.0
    if lifters:
        n_lift = int(geom[G_NLIFT])
        lift_h = geom[G_LIFT_H]
        lift_ht = geom[G_LIFT_HT]
        cw = math.cos(omega * t)
        sw = math.sin(omega * t)
        # particles with r below this never touch a plate (margin: the skin, far more than a step's
        # displacement, so a contact's history is always cleared on the way in)
        lift_far = radius - lift_h - geom[G_SKIN]
    return n_lift, lift_h, lift_ht, cw, sw, lift_far


@njit(cache=True, fastmath=False, error_model="numpy")
def _balanced_slab_order(phase, m, nthreads, slab_start, row_start):
    """The slabs of one phase (slab 2 q + phase for q < m) in an order whose ``nthreads`` contiguous
    blocks of (nearly) equal length hold (nearly) equal work -- listed pairs plus particles -- so that
    a static split of the iterations balances the threads: slabs sorted by work and dealt in a snake
    (0, 1, .., T-1, T-1, .., 0, 0, ..) to the blocks."""
    t = max(1, min(nthreads, m))
    work = np.empty(m, np.int64)
    for q in range(m):
        s = 2 * q + phase
        work[q] = (row_start[slab_start[s + 1]] - row_start[slab_start[s]]) + (slab_start[s + 1] - slab_start[s])
    idx = np.argsort(-work, kind="mergesort")
    # block b takes the ranks r with snake(r) = b; blocks are laid out one after the other
    size = np.zeros(t, np.int64)
    for r in range(m):
        c = r % (2 * t)
        b = c if c < t else 2 * t - 1 - c
        size[b] += 1
    start = np.zeros(t, np.int64)
    for b in range(1, t):
        start[b] = start[b - 1] + size[b - 1]
    fill = start.copy()
    order = np.empty(m, np.int64)
    for r in range(m):
        c = r % (2 * t)
        b = c if c < t else 2 * t - 1 - c
        order[fill[b]] = idx[r]
        fill[b] += 1
    return order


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
    n_lift, lift_h, lift_ht, cw, sw, lift_far = _lifter_setup(lifters, geom, t, omega, radius)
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
        _walls_and_kick(nlaw, tlaw, rlaw, end_mode, lifters, i,
                        (force[i, 0], force[i, 1], force[i, 2], torque[i, 0], torque[i, 1], torque[i, 2]),
                        overlap_ratio[i], pos, vel, omg, rad, mass, force, torque, wall_history, lifter_history,
                        P_pw, geom, dt_hist, overlap_ratio, wall_torque, inv_mass, inv_inertia, half_dt, n_lift, wp)
    return 0


@njit(cache=True, fastmath=False, parallel=True, error_model="numpy")
def _kick(vel, omg, force, torque, inv_mass, inv_inertia, half_dt):
    for i in prange(vel.shape[0]):
        a = half_dt * inv_mass[i]
        b = half_dt * inv_inertia[i]
        for d in range(3):
            vel[i, d] += a * force[i, d]
            omg[i, d] += b * torque[i, d]


@njit(cache=True, fastmath=False, parallel=True, error_model="numpy")
def _kick_drift(pos, vel, omg, force, torque, inv_mass, inv_inertia, dt, x_ref, disp2):
    half_dt = 0.5 * dt
    for i in prange(pos.shape[0]):
        a = half_dt * inv_mass[i]
        b = half_dt * inv_inertia[i]
        s = 0.0
        for d in range(3):
            vel[i, d] += a * force[i, d]
            omg[i, d] += b * torque[i, d]
            pos[i, d] += dt * vel[i, d]
            e = pos[i, d] - x_ref[i, d]
            s += e * e
        disp2[i] = s


@njit(cache=True, fastmath=False, error_model="numpy")
def advance(nlaw, tlaw, rlaw, end_mode, lifters, pos, vel, omg, rad, mass, inv_mass, inv_inertia, force,
            torque, row_start, partner, slab_start, history, active, wall_history,
            lifter_history, P_pp, P_pw, geom, t0, nsteps, mid_step, x_ref, disp2, overlap_ratio, wall_torque, torque_sum):
    """Run up to ``nsteps`` whole steps from time t0. Returns (steps done, time, needs_rebuild).

    When a drift moves a particle more than skin/2 from ``x_ref`` it returns with needs_rebuild = 1
    *inside* that step (after the drift, before the forces); the caller rebuilds and calls again with
    ``mid_step = 1`` to finish it. ``torque_sum[0]`` accumulates the drum torque over whole steps."""
    literally(nlaw)
    literally(tlaw)
    literally(rlaw)
    literally(end_mode)
    literally(lifters)
    dt = geom[G_DT]
    limit = 0.25 * geom[G_SKIN] * geom[G_SKIN]
    t = t0
    s = 0
    n = pos.shape[0]
    while s < nsteps:
        if mid_step == 0:
            _kick_drift(pos, vel, omg, force, torque, inv_mass, inv_inertia, dt, x_ref, disp2)
            t += dt
            worst = 0.0
            for i in range(n):
                if disp2[i] > worst:
                    worst = disp2[i]
            if worst > limit:
                return s, t, 1
        mid_step = 0
        compute_forces(nlaw, tlaw, rlaw, end_mode, lifters, pos, vel, omg, rad, mass, force, torque,
                       row_start, partner, slab_start, history, active,
                       wall_history, lifter_history, P_pp, P_pw, geom, t, dt, overlap_ratio, wall_torque,
                       inv_mass, inv_inertia, 0.5 * dt)
        tq = 0.0
        for i in range(n):
            tq += wall_torque[i]
        torque_sum[0] += tq
        s += 1
    return s, t, 0


class EngineDiverged(RuntimeError):
    """The state blew up (non-finite or escaped particles), found at a neighbour rebuild."""


@functools.lru_cache(maxsize=None)
def step_functions(nlaw: int, tlaw: int, rlaw: int, end_mode: int, lifters: int = 0):
    """The step functions specialised for one combination of laws (and lifters on / off): (advance,
    forces).

    The law codes are closure constants of two small jitted entry points, so they reach the cached
    kernels as Numba literals (compile-time constants); calling the entries from Python costs
    microseconds, with no type dispatch on the law codes."""

    @njit(fastmath=False)
    def advance_entry(pos, vel, omg, rad, mass, inv_mass, inv_inertia, force, torque, row_start, partner,
                      slab_start, history, active, wall_history, lifter_history, P_pp,
                      P_pw, geom, t0, nsteps, mid_step, x_ref, disp2, overlap_ratio, wall_torque, torque_sum):
        return advance(nlaw, tlaw, rlaw, end_mode, lifters, pos, vel, omg, rad, mass, inv_mass, inv_inertia,
                       force, torque, row_start, partner, slab_start, history, active,
                       wall_history, lifter_history, P_pp, P_pw, geom, t0, nsteps, mid_step, x_ref, disp2, overlap_ratio,
                       wall_torque, torque_sum)

    @njit(fastmath=False)
    def forces_entry(pos, vel, omg, rad, mass, force, torque, row_start, partner, slab_start,
                     history, active, wall_history, lifter_history, P_pp, P_pw, geom, t, dt_hist,
                     overlap_ratio, wall_torque, inv_mass, inv_inertia):
        return compute_forces(nlaw, tlaw, rlaw, end_mode, lifters, pos, vel, omg, rad, mass, force, torque,
                              row_start, partner, slab_start, history, active, wall_history,
                              lifter_history, P_pp,
                              P_pw, geom, t, dt_hist, overlap_ratio, wall_torque, inv_mass, inv_inertia, 0.0)

    return advance_entry, forces_entry


@dataclass
class EngineConfig:
    """Everything the kernels need besides the particles, packed by :mod:`.model` / tests."""

    normal_code: int  # contact.model.NORMAL_*
    tangential_code: int  # contact.TANGENTIAL_LAWS
    rolling_code: int  # contact.ROLLING_LAWS
    end_mode: int  # walls.end_walls ROTATING / STATIC / PERIODIC
    params_pp: np.ndarray
    params_pw: np.ndarray
    drum_radius_m: float
    drum_length_m: float
    omega_rad_s: float
    dt_s: float
    skin_m: float
    gravity: tuple[float, float, float] = (0.0, -9.80665, 0.0)
    rocking_amplitude_rad: float = 0.0
    rocking_frequency_hz: float = 0.0
    sort_particles: bool = True
    #: Numba threads (None: all); systems below SMALL_SYSTEM particles always run on one thread,
    #: where a parallel region's start-up costs more than the work
    threads: int | None = None
    #: lifters (flights, :mod:`.walls.lifters`): count (0 = none, compiled out), radial height,
    #: tangential thickness [m]
    lifter_count: int = 0
    lifter_height_m: float = 0.0
    lifter_thickness_m: float = 0.0

    @property
    def lifters_code(self) -> int:
        return 1 if self.lifter_count > 0 else 0

    def geometry_vector(self) -> np.ndarray:
        g = np.zeros(N_GEOM)
        g[G_RADIUS] = self.drum_radius_m
        g[G_LENGTH] = self.drum_length_m
        g[G_OMEGA] = self.omega_rad_s
        g[G_GX], g[G_GY], g[G_GZ] = self.gravity
        g[G_BETA] = self.rocking_amplitude_rad
        g[G_ROCK_F] = self.rocking_frequency_hz
        g[G_DT] = self.dt_s
        g[G_SKIN] = self.skin_m
        if self.lifter_count > 0:
            if self.lifter_count > MAX_LIFTERS:
                raise ValueError(f"lifter_count = {self.lifter_count}: at most {MAX_LIFTERS}")
            g[G_NLIFT] = self.lifter_count
            g[G_LIFT_H] = self.lifter_height_m
            g[G_LIFT_HT] = 0.5 * self.lifter_thickness_m
            for k in range(self.lifter_count):
                th = 2.0 * math.pi * k / self.lifter_count
                g[G_LIFT0 + 2 * k] = math.cos(th)
                g[G_LIFT0 + 2 * k + 1] = math.sin(th)
        return g


@dataclass
class Engine:
    """A particle state advanced in time under an :class:`EngineConfig`."""

    config: EngineConfig
    state: ParticleState
    time: float = 0.0
    step: int = 0
    rebuilds: int = 0
    #: drum torque about +z exerted by the charge, averaged over each advance() call: (time, N m)
    torque_log: list = field(default_factory=list)

    def __post_init__(self) -> None:
        n = self.state.n
        self.force = np.zeros((n, 3))
        self.torque = np.zeros((n, 3))
        self.wall_history = np.zeros((N_WALLS * n, self.history_width))
        self.lifter_history = np.zeros((self.config.lifter_count * n, self.history_width))
        self.history = np.zeros((0, self.history_width))
        self.row_start = np.zeros(n + 1, np.int64)
        self.partner = np.zeros(0, np.int32)
        self.x_ref = self.state.position.copy()
        self.disp2 = np.zeros(n)
        self.overlap_ratio = np.zeros(n)
        self.wall_torque = np.zeros(n)
        self.geom = self.config.geometry_vector()
        self._mid_step = 0
        self.rebuild(carry=False)
        self._forces(dt_hist=0.0)

    # ------------------------------------------------------------------ neighbours
    @property
    def history_width(self) -> int:
        """Doubles of history per contact: the tangential spring (3), plus the largest overlap (1) for
        the latching spring only (a compact contact history)."""
        from drumflow.models.dem.contact.model import NORMAL_LINEAR_LATCHING

        return HISTORY_WIDTH if self.config.normal_code == NORMAL_LINEAR_LATCHING else HISTORY_WIDTH - 1

    @property
    def z_period(self) -> float:
        return self.config.drum_length_m if self.config.end_mode == PERIODIC else 0.0

    @property
    def cell_size(self) -> float:
        return 2.0 * float(self.state.radius.max()) + self.config.skin_m

    def box(self) -> tuple[np.ndarray, np.ndarray]:
        """The drum's bounding box with a margin of one cell (the cell grid is clipped to it)."""
        c, m = self.config, self.cell_size
        R = c.drum_radius_m
        return np.array([-R - m, -R - m, -m]), np.array([R + m, R + m, c.drum_length_m + m])

    def rebuild(self, carry: bool = True) -> None:
        """Rebuild the Verlet list (optionally sorting the particles), carrying the contact history.

        Raises :class:`EngineDiverged` when a position is not finite or a particle has left the drum
        by more than a drum radius (a blown-up run)."""
        st = self.state
        n = st.n
        box_lo, box_hi = self.box()
        if not np.all(np.isfinite(st.position)):
            raise EngineDiverged(f"non-finite particle positions at t = {self.time:.6g} s")
        R = self.config.drum_radius_m
        far = np.hypot(st.position[:, 0], st.position[:, 1]) > 2 * R
        if self.z_period == 0.0:
            far |= (st.position[:, 2] < -R) | (st.position[:, 2] > self.config.drum_length_m + R)
        if far.any():
            raise EngineDiverged(f"{int(far.sum())} particles left the drum by more than its radius at "
                                 f"t = {self.time:.6g} s")
        if self.z_period > 0.0:
            st.position[:, 2] = np.mod(st.position[:, 2], self.z_period)
        order = np.arange(n)
        if self.config.sort_particles:
            order = spatial_order(st.position, self.cell_size, self.z_period, box_lo, box_hi)
            if not np.array_equal(order, np.arange(n)):
                st.permute(order)
                self.force = np.ascontiguousarray(self.force[order])
                self.torque = np.ascontiguousarray(self.torque[order])
                width = self.wall_history.shape[1]
                wh = self.wall_history.reshape(n, N_WALLS, width)[order]
                self.wall_history = np.ascontiguousarray(wh.reshape(N_WALLS * n, width))
                nl = self.config.lifter_count
                if nl:
                    lh = self._lifter_history().reshape(n, nl, width)[order]
                    self.lifter_history = np.ascontiguousarray(lh.reshape(nl * n, width))
        row_start, partner = build_half_list(st.position, st.radius, self.config.skin_m, self.z_period,
                                             self.cell_size, box_lo, box_hi)
        if carry and self.partner.size:
            history = carry_history(self.row_start, self.partner, self.history, row_start, partner,
                                    order.astype(np.int64))
        else:
            history = np.zeros((partner.size, self.history_width))
        self.row_start, self.partner, self.history = row_start, partner, history
        self.active = (np.abs(history).sum(axis=1) > 0).astype(np.uint8)
        self.x_ref = st.position.copy()
        self.slab_start = self._slabs()
        self.rebuilds += 1

    def _slabs(self) -> np.ndarray:
        """The slabs of the two-phase pair loop, from the positions at the last build (``x_ref``) and
        the list: a function of the state only (so a resumed run finds the same ones)."""
        box_lo, box_hi = self.box()
        bounds = slab_bounds(self.x_ref, self.row_start, self.partner, self.cell_size, self.z_period, box_lo, box_hi)
        nslab = bounds.shape[0] - 1
        threads = min(self.threads(), numba.config.NUMBA_NUM_THREADS)
        orders = [_balanced_slab_order(phase, (nslab - phase + 1) // 2, threads, bounds, self.row_start)
                  for phase in (0, 1)]
        return np.concatenate([np.array([nslab], np.int64), bounds.astype(np.int64), *orders]).astype(np.int64)

    # ------------------------------------------------------------------ stepping
    def _forces(self, dt_hist: float) -> None:
        c, st = self.config, self.state
        _, forces = step_functions(c.normal_code, c.tangential_code, c.rolling_code, c.end_mode, c.lifters_code)
        forces(st.position,
                       st.velocity, st.angular_velocity, st.radius, st.mass, self.force, self.torque,
                       self.row_start, self.partner, self.slab_start, self.history,
                       self.active, self.wall_history, self._lifter_history(), c.params_pp, c.params_pw,
                       self.geom, self.time, dt_hist, self.overlap_ratio, self.wall_torque, st.inv_mass,
                       st.inv_inertia)

    def _lifter_history(self) -> np.ndarray:
        """The lifter springs, (lifter_count n, width), resized (zeros) when the configuration's count
        changed (e.g. an engine built without lifters and given a configuration with them)."""
        want = (self.config.lifter_count * self.state.n, self.history_width)
        lh = getattr(self, "lifter_history", None)
        if lh is None or lh.shape != want:
            self.lifter_history = np.zeros(want)
        return self.lifter_history

    def threads(self) -> int:
        if self.state.n < SMALL_SYSTEM:
            return 1
        return self.config.threads or numba.config.NUMBA_NUM_THREADS

    def advance(self, nsteps: int) -> None:
        """Advance ``nsteps`` whole steps, rebuilding the list as needed."""
        previous = numba.get_num_threads()
        numba.set_num_threads(min(self.threads(), numba.config.NUMBA_NUM_THREADS))
        try:
            self._advance(nsteps)
        finally:
            numba.set_num_threads(previous)

    def _advance(self, nsteps: int) -> None:
        c, st = self.config, self.state
        done = 0
        torque_sum = np.zeros(1)
        stepper, _ = step_functions(c.normal_code, c.tangential_code, c.rolling_code, c.end_mode, c.lifters_code)
        t_start = self.time
        while done < nsteps:
            s, t, need = stepper(
                st.position, st.velocity,
                st.angular_velocity, st.radius, st.mass, st.inv_mass, st.inv_inertia, self.force,
                self.torque, self.row_start, self.partner, self.slab_start, self.history,
                self.active, self.wall_history, self._lifter_history(), c.params_pp, c.params_pw, self.geom,
                self.time, nsteps - done, self._mid_step, self.x_ref, self.disp2, self.overlap_ratio,
                self.wall_torque, torque_sum)
            done += s
            self.step += s
            self.time = t
            if need:
                self.rebuild(carry=True)
                self._mid_step = 1
                st = self.state
            else:
                self._mid_step = 0
        if nsteps > 0:
            self.torque_log.append((0.5 * (t_start + self.time), float(torque_sum[0]) / nsteps))

    # ------------------------------------------------------------------ diagnostics
    def kinetic_energy(self) -> float:
        return self.state.kinetic_energy()

    def max_overlap_ratio(self, reset: bool = True) -> float:
        v = float(self.overlap_ratio.max()) if self.overlap_ratio.size else 0.0
        if reset:
            self.overlap_ratio[:] = 0.0
        return v

    def drum_torque_now(self) -> float:
        """Torque about +z the charge exerts on the drum at the last force evaluation [N m]."""
        return float(self.wall_torque.sum())

    # ------------------------------------------------------------------ checkpoints
    def checkpoint_arrays(self) -> dict[str, np.ndarray]:
        """Everything needed to continue bit-identically (state, forces, lists, history)."""
        out = {f"state_{k}": v for k, v in self.state.arrays().items()}
        out.update(force=self.force, torque=self.torque, wall_history=self.wall_history,
                   lifter_history=self._lifter_history(),
                   history=self.history, row_start=self.row_start, partner=self.partner,
                   active=self.active, x_ref=self.x_ref,
                   overlap_ratio=self.overlap_ratio,
                   scalars=np.array([self.time, self.step, self.rebuilds, self._mid_step], np.float64),
                   torque_log=np.array(self.torque_log, np.float64).reshape(-1, 2))
        return out

    @classmethod
    def from_checkpoint(cls, config: EngineConfig, data) -> "Engine":
        state = ParticleState(**{k[len("state_"):]: np.array(data[k]) for k in data if k.startswith("state_")})
        eng = cls.__new__(cls)
        eng.config = config
        eng.state = state
        n = state.n
        eng.force = np.array(data["force"])
        eng.torque = np.array(data["torque"])
        width = eng.history_width
        eng.wall_history = np.ascontiguousarray(np.array(data["wall_history"])[:, :width])
        eng.history = np.ascontiguousarray(np.array(data["history"])[:, :width])
        if "lifter_history" in data and np.shape(data["lifter_history"])[0] == config.lifter_count * n:
            eng.lifter_history = np.ascontiguousarray(np.array(data["lifter_history"])[:, :width])
        else:
            eng.lifter_history = np.zeros((config.lifter_count * n, width))
        eng.row_start = np.array(data["row_start"])
        eng.partner = np.array(data["partner"])
        eng.active = np.array(data["active"])
        eng.x_ref = np.array(data["x_ref"])
        eng.slab_start = eng._slabs()
        eng.overlap_ratio = np.array(data["overlap_ratio"])
        eng.disp2 = np.zeros(n)
        eng.wall_torque = np.zeros(n)
        eng.geom = config.geometry_vector()
        sc = np.array(data["scalars"])
        eng.time, eng.step, eng.rebuilds, eng._mid_step = float(sc[0]), int(sc[1]), int(sc[2]), int(sc[3])
        eng.torque_log = [tuple(r) for r in np.array(data["torque_log"])]
        return eng


def elastic_energy(engine: "Engine") -> float:
    """Elastic energy stored in the contacts [J]: Hertz 8/15 E* sqrt(R*) delta^(5/2), linear
    k delta^2 / 2 (not defined for the latching spring). Particle-particle and particle-wall."""
    from drumflow.models.dem.contact.model import NORMAL_HERTZ, NORMAL_LINEAR_LATCHING, P_E_STAR, P_K1

    c, st = engine.config, engine.state
    if c.normal_code == NORMAL_LINEAR_LATCHING:
        raise ValueError("the latching spring has no elastic energy function")
    i = np.repeat(np.arange(st.n), np.diff(engine.row_start))
    j = engine.partner.astype(np.int64)
    d = st.position[i] - st.position[j]
    if c.end_mode == PERIODIC:
        L = c.drum_length_m
        d[:, 2] -= L * np.floor(d[:, 2] / L + 0.5)
    r = np.sqrt(np.sum(d * d, axis=1))
    a = st.radius
    delta_pp = np.maximum(a[i] + a[j] - r, 0.0)
    reff_pp = a[i] * a[j] / (a[i] + a[j])
    rc = np.hypot(st.position[:, 0], st.position[:, 1])
    walls = [np.maximum(rc + a - c.drum_radius_m, 0.0)]
    if c.end_mode != PERIODIC:
        walls += [np.maximum(a - st.position[:, 2], 0.0), np.maximum(st.position[:, 2] + a - c.drum_length_m, 0.0)]
    delta_w = np.concatenate(walls)
    reff_w = np.tile(a, len(walls))

    def energy(delta, reff, P):
        if c.normal_code == NORMAL_HERTZ:
            return float(np.sum(8.0 / 15.0 * P[P_E_STAR] * np.sqrt(reff) * delta**2.5))
        return float(np.sum(0.5 * P[P_K1] * delta**2))

    return energy(delta_pp, reff_pp, c.params_pp) + energy(delta_w, reff_w, c.params_pw)


def rayleigh_time_step(radius: float, density: float, youngs_modulus: float, poisson: float, fraction: float) -> float:
    """fraction * Rayleigh time, G = E / (2 (1 + nu))."""
    from drumflow.models.dem.contact.damping import rayleigh_time

    return fraction * rayleigh_time(radius, density, youngs_modulus / (2 * (1 + poisson)), poisson)
