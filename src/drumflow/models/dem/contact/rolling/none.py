"""none -- no rolling resistance."""

from __future__ import annotations

from numba import njit

#: parameter-vector slots read
PARAMETERS: dict[int, str] = {}


def pack(inputs) -> dict[int, float]:
    return {}


@njit(cache=True, fastmath=False, error_model="numpy", inline="always")
def torque(wx, wy, wz, nx, ny, nz, fn_el, r_eff, P):
    return 0.0, 0.0, 0.0
