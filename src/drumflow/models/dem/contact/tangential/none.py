"""none -- no tangential force (frictionless contacts); the spring history is left untouched."""

from __future__ import annotations

from numba import njit

#: parameter-vector slots read
PARAMETERS: dict[int, str] = {}


def pack(inputs) -> dict[int, float]:
    return {}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def force(nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn, hist, k, P, dt):
    """The normal force unchanged, c = 0."""
    return fx, fy, fz, 0.0, 0.0, 0.0
