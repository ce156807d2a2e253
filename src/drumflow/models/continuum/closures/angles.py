"""Angles: the one place where a friction angle typed in degrees becomes radians.

Case files and settings carry angles in degrees (where a person types them); every closure formula
works in radians. A friction angle used in degrees where radians were meant is a known bug of other
codes (sedFoam), so every conversion in :mod:`drumflow.models.continuum.closures` goes through
:func:`friction_angle_rad`, which also refuses values that cannot be a friction angle in degrees.
"""

from __future__ import annotations

import math

import numpy as np


def deg_to_rad(angle_deg):
    """Degrees -> radians (scalar or array), ``angle_deg * pi / 180``."""
    if np.ndim(angle_deg) == 0:
        return float(angle_deg) * math.pi / 180.0
    return np.asarray(angle_deg, dtype=float) * (math.pi / 180.0)


def friction_angle_rad(angle_deg: float) -> float:
    """A friction angle given in degrees, in radians.

    Raises ``ValueError`` unless ``0 < angle_deg < 90``: a friction angle of 0.5 "degrees" is almost
    certainly a value already in radians, so values below 1 degree are refused as well.
    """
    value = float(angle_deg)
    if not (1.0 <= value < 90.0):
        raise ValueError(
            f"friction angle {angle_deg!r} deg is outside [1, 90) deg; angles are given in degrees"
        )
    return deg_to_rad(value)


def sin_friction_angle(angle_deg: float) -> float:
    """``sin(phi)`` of a friction angle given in degrees (Schaeffer's and Johnson-Jackson's factor)."""
    return math.sin(friction_angle_rad(angle_deg))


def tan_friction_angle(angle_deg: float) -> float:
    """``tan(delta)`` of a friction angle given in degrees (wall friction of 002 eq 33)."""
    return math.tan(friction_angle_rad(angle_deg))
