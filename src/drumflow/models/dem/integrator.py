"""The time loop in compiled code: velocity Verlet for translation and rotation, the law codes
specialised at compile time.

Integrator (velocity Verlet, as LIGGGHTS ``nve/sphere``), per step of dt:
    v += dt/2 F/m,  w += dt/2 T/I,  x += dt v          (kick-drift)
    [rebuild the neighbour list if a particle moved more than skin/2 since the last build]
    F, T = forces(x, v, w, t + dt)                      (damping uses the half-step velocities)
    v += dt/2 F/m,  w += dt/2 T/I                       (kick, fused into the force kernel)
The law codes (normal, tangential, rolling, end-wall mode, lifters) are Numba literals: one
machine-code specialisation per combination, compiled on first use and cached on disk; no law test
remains in the hot loop.
"""

from __future__ import annotations

import functools

from numba import literally, njit, prange

from drumflow.models.dem.config import G_DT, G_SKIN
from drumflow.models.dem.forces import compute_forces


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

