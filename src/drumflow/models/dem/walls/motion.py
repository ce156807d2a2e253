"""Prescribed motion of the drum and the rocking gravity of seed 003 (Fig. 2).

Rotation: the drum turns at constant omega about +z (counter-clockwise seen from +z).

Rocking (003, Fig. 2): instead of tilting the drum, the gravity vector is rotated about the
horizontal axis normal to the drum axis (x) by the rocking angle beta(t). One rocking cycle is a
downward pivot and the return to horizontal; Omega rocking cycles happen per drum revolution, so
the rocking frequency is f = Omega omega / (2 pi) and (drumflow's reading of Fig. 2b, a smooth
sinusoidal excursion from 0 to beta_amp and back)
    beta(t) = beta_amp (1 - cos(2 pi f t)) / 2,
    g(t) = R_x(beta(t)) g0,   g0 = (0, -g, 0):  g(t) = g (0, -cos beta, -sin beta).
A positive beta_amp gives gravity a -z component (the z = 0 end pivots down); 003's beta = -10 deg
pivots the z = L end down. The axial gravity component g_z = -g sin beta is 003 Fig. 2b's curve.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, fastmath=False, error_model="numpy")
def rocking_angle(t, beta_amp, rock_frequency_hz):
    """beta(t) = beta_amp (1 - cos(2 pi f t)) / 2 [rad]."""
    return 0.5 * beta_amp * (1.0 - math.cos(2.0 * math.pi * rock_frequency_hz * t))


@njit(cache=True, fastmath=False, error_model="numpy")
def gravity_vector(t, g0x, g0y, g0z, beta_amp, rock_frequency_hz):
    """g0 rotated about x by beta(t) (right-hand rule)."""
    if beta_amp == 0.0:
        return g0x, g0y, g0z
    b = rocking_angle(t, beta_amp, rock_frequency_hz)
    c = math.cos(b)
    s = math.sin(b)
    return g0x, g0y * c - g0z * s, g0y * s + g0z * c


def rock_frequency_hz(omega_rad_s: float, cycles_per_revolution: float) -> float:
    """f = Omega omega / (2 pi) [Hz]."""
    return cycles_per_revolution * abs(omega_rad_s) / (2.0 * math.pi)


def gravity_series(times, g: float, beta_amp_deg: float, omega_rad_s: float, cycles_per_revolution: float):
    """g(t) for an array of times, shape (n, 3) (numpy; for plots and tests)."""
    f = rock_frequency_hz(omega_rad_s, cycles_per_revolution)
    beta_amp = math.radians(beta_amp_deg)
    return np.array([gravity_vector(float(t), 0.0, -g, 0.0, beta_amp, f) for t in np.asarray(times)])
