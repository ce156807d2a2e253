"""Lifters (flights): N thin rectangular plates on the cylinder wall, rotating with the drum.

Plate l (l = 0 .. N-1) sits at the angle theta_l(t) = 2 pi l / N + omega t (counter-clockwise seen
from +z, as the drum). In its own frame -- radial unit e_r = (cos theta_l, sin theta_l), tangential
unit e_t = (-sin theta_l, cos theta_l) -- the plate is the box

    R - h <= s <= R + h,   |u| <= t_l / 2,   any z (it spans the drum length),

with s = x . e_r, u = x . e_t, h the height and t_l the thickness. (The part beyond the wall, s > R,
only keeps the outer face out of reach; no particle centre gets there.)

Contact of a sphere (centre c, radius a) with the box: the closest point p of the box to c (in the
(s, u) plane: s and u clamped to the box), distance d = |c - p|, overlap delta = a - d, normal
n = (c - p) / d (wall -> particle). A centre inside the box (a deep penetration that a sound time
step never produces) takes the nearest face: delta = a + depth, n that face's outward normal. The
plate is a rigid body turning about z: its velocity at p is omega (-p_y, p_x, 0), its spin omega.
The force law is the particle-wall one (the cylinder's), see :func:`..wall_forces.wall_contact`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def lifter_contact(x, y, a, radius, height, half_thickness, c, s_):
    """(delta, nx, ny, px, py) of a sphere at (x, y) with the plate whose radial direction is
    (c, s_) = (cos theta, sin theta); delta <= 0: no contact."""
    s = x * c + y * s_
    u = -x * s_ + y * c
    if u > half_thickness + a or u < -half_thickness - a or s < radius - height - a:
        return -1.0, 0.0, 0.0, 0.0, 0.0
    s_in = radius - height
    s_out = radius + height
    cs = s if s > s_in else s_in
    if cs > s_out:
        cs = s_out
    cu = u
    if cu > half_thickness:
        cu = half_thickness
    elif cu < -half_thickness:
        cu = -half_thickness
    ds = s - cs
    du = u - cu
    d2 = ds * ds + du * du
    if d2 > 0.0:
        if d2 >= a * a:
            return -1.0, 0.0, 0.0, 0.0, 0.0
        d = math.sqrt(d2)
        ns = ds / d
        nu = du / d
        delta = a - d
    else:  # centre inside the box: the nearest face
        depth_in = s - s_in
        depth_p = half_thickness - u
        depth_m = u + half_thickness
        if depth_in <= depth_p and depth_in <= depth_m:
            ns, nu, depth = -1.0, 0.0, depth_in
            cs = s_in
        elif depth_p <= depth_m:
            ns, nu, depth = 0.0, 1.0, depth_p
            cu = half_thickness
        else:
            ns, nu, depth = 0.0, -1.0, depth_m
            cu = -half_thickness
        delta = a + depth
    nx = ns * c - nu * s_
    ny = ns * s_ + nu * c
    px = cs * c - cu * s_
    py = cs * s_ + cu * c
    return delta, nx, ny, px, py


def lifter_angles(count: int, omega: float, t: float):
    """Angles [rad] of the plates at time t (numpy; for output and tests)."""
    return 2.0 * math.pi * np.arange(count) / max(count, 1) + omega * t


def inside_lifters(x, y, count: int, radius: float, height: float, thickness: float, clearance: float,
                   theta0: float = 0.0):
    """Mask of points (x, y) closer than ``clearance`` to a plate at its t = 0 angles (numpy; for
    the filling)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    hit = np.zeros(x.shape, bool)
    for th in lifter_angles(count, 0.0, 0.0) + theta0:
        c, s_ = math.cos(th), math.sin(th)
        s = x * c + y * s_
        u = -x * s_ + y * c
        ds = s - np.clip(s, radius - height, radius + height)
        du = u - np.clip(u, -0.5 * thickness, 0.5 * thickness)
        hit |= ds * ds + du * du < clearance * clearance
    return hit
