"""Wall motion of the continuum solver: a rigid wall that translates and rotates about the drum axis.

The drum wall turns at ``omega`` [rad/s] about the origin (positive counter-clockwise seen from +z,
the right-hand rule about the drum axis): its velocity at ``(x, y)`` is ``U + omega e_z x r = (U_x - omega y,
U_y + omega x)``. The same rigid field, extended over the whole domain, is stress free
(``D = 0``), so the solver writes the viscous stress on the deviation ``u - u_rigid``, which is
zero on a no-slip wall (``homogeneous Dirichlet``): a drum turning as a solid body carries no
spurious stress, whatever the mesh. The solid wall *law* (no-slip, Johnson-Jackson) is a closure
(:mod:`.closures.walls`); this solver implements ``no_slip`` (and ``free_slip`` strip walls).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WallMotion:
    """Rigid motion of the walls: rotation ``omega`` [rad/s] about the origin plus translation
    ``(ux, uy)`` [m/s]."""

    omega: float = 0.0
    ux: float = 0.0
    uy: float = 0.0

    def velocity(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Rigid velocity ``(U_x - omega y, U_y + omega x)`` at points ``(x, y)`` [m/s]."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return self.ux - self.omega * y, self.uy + self.omega * x
