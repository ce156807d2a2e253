"""Argument checks of the three-zone pattern: each raises ValueError with a one-line message naming
the argument. No physics here."""

from __future__ import annotations

import math

__all__ = ["deg", "require_between", "require_finite", "require_positive"]


def require_finite(name: str, value: float) -> float:
    """``value`` as a float; ValueError unless it is a finite real number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} is not a number; a finite real number is required") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}={value!r} is not finite; a finite real number is required")
    return v


def require_positive(name: str, value: float) -> float:
    """``value`` as a float; ValueError unless it is finite and > 0."""
    v = require_finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name}={value!r} must be > 0")
    return v


def require_between(name: str, value: float, lo: float, hi: float, unit: str = "") -> float:
    """``value`` as a float; ValueError unless lo < value < hi."""
    v = require_finite(name, value)
    if not lo < v < hi:
        raise ValueError(f"{name}={value!r} must lie strictly between {lo:g} and {hi:g}{unit}")
    return v


def deg(x: float) -> float:
    """Radians -> degrees (for messages and metrics)."""
    return math.degrees(x)
