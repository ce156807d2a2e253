"""Friction of the drum's flat end walls on the 2D cross-section (a depth-averaged side-wall term).

The continuum model solves the drum's cross-section; the real drum of 001 is only ``L = 30 mm``
(15 grain diameters) long, between two flat end walls that rotate with it. Grains that move
relative to the drum rub on both end walls. Averaged over the axial length, with a Coulomb law on
each wall and the wall-normal stress taken equal to the granular pressure (an isotropic stress, a
Janssen coefficient of 1), the force per unit volume on the solid phase is::

    f_w = - (2 mu_w / L) p_s  u' / |u'|,          u' = u_s - (omega e_z x r)          (1)

``mu_w`` the grain-wall friction coefficient, ``u'`` the solid velocity relative to the end walls.
The walls move as the case's ``drum.end_walls`` says: turning with the drum (``rotating``, 001's drum),
``u' = u_s - omega e_z x r``, the deviation from rigid rotation, zero in the passive bed, so that the
term acts only where the grains slide past the walls, in the flowing layer; at rest (``static``),
``u' = u_s``, so the walls also brake the bed carried up with the drum; a periodic drum has no end
walls (:class:`NoEndWalls`).
This is the side-wall friction of narrow-channel flows, Jop, Forterre & Pouliquen (2005, J. Fluid
Mech. 541, 167), eq 2.4: ``mu_w p h / W`` per unit area of a layer of depth ``h`` between walls ``W``
apart, which is (1) integrated over the depth. It is drumflow's addition to 001's model (001 eqs 1-7
carry no end-wall term); docs/models/continuum-walls.md says why: a 2D mu(I) bed with Table III's coefficients
rolls several degrees below Table I.

Regularised as the mu(I) viscosity is: ``u'/|u'|`` -> ``u'/sqrt(|u'|^2 + u_reg^2)``, so the term
is a drag towards the wall velocity with the coefficient (kg m^-3 s^-1)::

    K_w = 2 mu_w p_s / (L sqrt(|u'|^2 + u_reg^2))                                          (2)

that the solver treats point-implicitly (like the interphase drag), with ``|u'|`` lagged.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np


@dataclass(frozen=True)
class NoEndWalls:
    """A drum without end-wall friction (an infinitely long drum, or periodic ends)."""

    name: ClassVar[str] = "none"
    turning: ClassVar[bool] = True

    def coefficient(self, p_s, slip_speed) -> np.ndarray:
        return np.zeros_like(np.asarray(p_s, dtype=float))

    def wall_velocity(self, rigid_x, rigid_y) -> tuple[np.ndarray, np.ndarray]:
        return rigid_x, rigid_y


@dataclass(frozen=True)
class CoulombEndWalls:
    """Eq (2): two flat Coulomb end walls ``length`` [m] apart, friction ``friction`` [-],
    regularising speed ``velocity_reg`` [m/s]; ``turning``: the walls turn with the drum (else they
    are at rest)."""

    friction: float
    length: float
    velocity_reg: float = 1e-4
    turning: bool = True

    name: ClassVar[str] = "coulomb"

    def __post_init__(self) -> None:
        if not self.length > 0:
            raise ValueError(f"end-wall friction needs the drum length > 0 (got {self.length})")
        if not self.friction >= 0:
            raise ValueError(f"end-wall friction coefficient must be >= 0 (got {self.friction})")
        if not self.velocity_reg > 0:
            raise ValueError(f"end-wall regularising speed must be > 0 (got {self.velocity_reg})")

    def wall_velocity(self, rigid_x, rigid_y) -> tuple[np.ndarray, np.ndarray]:
        """The end walls' velocity at the cells, given the drum's rigid rotation there."""
        if self.turning:
            return rigid_x, rigid_y
        return np.zeros_like(rigid_x), np.zeros_like(rigid_y)

    def coefficient(self, p_s, slip_speed) -> np.ndarray:
        """``K_w`` of eq (2) [kg/(m^3 s)] for the granular pressure ``p_s`` [Pa] and the speed
        ``|u'|`` [m/s] of the solids relative to the end walls."""
        p = np.maximum(np.asarray(p_s, dtype=float), 0.0)
        u = np.asarray(slip_speed, dtype=float)
        return 2.0 * self.friction * p / (self.length * np.sqrt(u * u + self.velocity_reg ** 2))

    def force(self, p_s, ux, uy) -> tuple[np.ndarray, np.ndarray]:
        """Eq (1) with the regularisation: the force per volume [N/m^3] for the relative velocity
        ``(ux, uy)``."""
        k = self.coefficient(p_s, np.hypot(ux, uy))
        return -k * np.asarray(ux, dtype=float), -k * np.asarray(uy, dtype=float)
