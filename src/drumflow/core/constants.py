"""Physical constants used as defaults across drumflow, each spelled once (SI units).

A case carries its own gravitational acceleration (``[operation] gravity_m_s2``); the constants here
are only the defaults of functions called without one.
"""

from __future__ import annotations

#: The standard acceleration of gravity g_n = 9.80665 m/s2, fixed by the 3rd General Conference on
#: Weights and Measures (CGPM, 1901); the default g of every function that takes one.
STANDARD_GRAVITY_M_S2 = 9.80665

__all__ = ["STANDARD_GRAVITY_M_S2"]
