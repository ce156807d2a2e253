"""Tangential contact force laws, with the tangential spring (history) and the Coulomb limit.

History: the tangential spring xi (a vector per contact, kept across neighbour-list rebuilds) is each
step rotated into the current tangent plane (its normal component removed and its length kept, as
LIGGGHTS ``tangential history``), then incremented, xi += v_t dt, v_t the tangential relative velocity
of the contact points.

mindlin (code 0) -- Mindlin 1949 no-slip stiffness, LIGGGHTS ``tangential history`` with ``model
hertz`` (Di Renzo & Di Maio 2004, eq 10):
    k_t = 8 G* sqrt(R* delta),  1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j
    gamma_t = 2 sqrt(5/6) beta sqrt(k_t m*)   (same beta as the normal damping; zero for e = 1)
linear_history (code 1) -- seed 003's tangential stiffness as a fraction of the normal one:
    k_t = (K0/K1) k_n(delta)  (k_n = k for the linear law, 4/3 E* sqrt(R* delta) for Hertz),
    no tangential dashpot. (Walton & Braun's incremental-slip softening of k_t is not reproduced:
    this is a linear spring with history and a Coulomb cap.)
none (code 2) -- no tangential force (frictionless).

Coulomb limit (all laws): F_t = -k_t xi - gamma_t v_t; if the spring part k_t |xi| exceeds
mu max(F_n, 0), the spring is cut back to xi <- xi mu F_n / (k_t |xi|) and F_t = -k_t xi (sliding, no
dashpot) -- the LIGGGHTS rule.
"""

from __future__ import annotations

import math

from numba import njit

MINDLIN = 0
LINEAR_HISTORY = 1
NONE = 2


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def rotate_spring(hx, hy, hz, nx, ny, nz):
    """The spring xi rotated into the tangent plane of normal n, its length kept."""
    old2 = hx * hx + hy * hy + hz * hz
    dot = hx * nx + hy * ny + hz * nz
    hx -= dot * nx
    hy -= dot * ny
    hz -= dot * nz
    new2 = hx * hx + hy * hy + hz * hz
    if new2 > 0.0:
        s = math.sqrt(old2 / new2)
        hx *= s
        hy *= s
        hz *= s
    return hx, hy, hz


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def coulomb_spring_force(hx, hy, hz, kt, gamma_t, vtx, vty, vtz, fmax):
    """(F_t, new xi) of a tangential spring-dashpot capped by Coulomb's fmax = mu F_n."""
    fsx = -kt * hx
    fsy = -kt * hy
    fsz = -kt * hz
    fs2 = fsx * fsx + fsy * fsy + fsz * fsz
    if fs2 > fmax * fmax:
        if fs2 > 0.0:
            r = fmax / math.sqrt(fs2)
            hx *= r
            hy *= r
            hz *= r
        return -kt * hx, -kt * hy, -kt * hz, hx, hy, hz
    return fsx - gamma_t * vtx, fsy - gamma_t * vty, fsz - gamma_t * vtz, hx, hy, hz
