"""The tangential spring shared by the tangential laws (see :mod:`drumflow.models.dem.contact.tangential`):
rotation of the history xi into the tangent plane, its increment v_t dt, the spring-dashpot force
F_t = -k_t xi - gamma_t v_t capped by Coulomb's mu max(F_n, 0) (LIGGGHTS ``tangential history``).
"""

from __future__ import annotations

import math

from numba import njit

from drumflow.models.dem.contact.layout import P_MU

#: parameter-vector slots read (each law that uses the spring packs them)
PARAMETERS = {P_MU: "Coulomb friction coefficient mu"}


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


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def spring_force(kt, gt, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, fn, hist, k, P, dt):
    """The spring of stiffness kt and dashpot gt advanced by dt and its force added to (fx, fy, fz):
    (fx, fy, fz, cx, cy, cz), c = n x F_t; updates ``hist[k]``."""
    vtx = cvx - vn * nx
    vty = cvy - vn * ny
    vtz = cvz - vn * nz
    hx, hy, hz = rotate_spring(hist[k, 0], hist[k, 1], hist[k, 2], nx, ny, nz)
    hx += vtx * dt
    hy += vty * dt
    hz += vtz * dt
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
    return fx, fy, fz, cx, cy, cz
