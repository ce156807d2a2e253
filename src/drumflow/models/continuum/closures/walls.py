"""Wall conditions for the solid phase: no-slip, and Johnson-Jackson partial slip.

All functions are float64 Numba ufuncs (see :mod:`._numba`). ``u_slip = (u_s - u_wall) . t`` is the
signed tangential slip velocity of the solids relative to the (rotating) wall [m/s], ``phi`` the
solid fraction of the wall cell, ``theta`` its granular temperature [m^2/s^2], ``g0`` the radial
distribution at that ``phi`` (:func:`.kinetic_theory.radial_distribution`), ``rho_s`` [kg/m^3].

No-slip (default, as 001 and 004)
---------------------------------
``u_s = u_f = u_wall`` (a Dirichlet condition the solver imposes), no granular-energy flux through
the wall. It imposes no friction limit: the wall holds the bed with whatever stress it takes.

Johnson-Jackson partial slip, 002 eq 33 (Johnson & Jackson 1987)
----------------------------------------------------------------
Tangential stress exerted by the wall on the solids (opposes the slip)::

    tau_w = - pi/6 sqrt(3) phi_spec (phi/phi_max) rho_s g0 sqrt(Theta) u_slip
            - N_f tan(delta) u_slip / |u_slip|

``phi_spec`` the specularity coefficient (0 = smooth, 1 = fully diffuse), ``N_f`` the normal
frictional stress on the wall [Pa] (the solver passes the frictional or total solid pressure of the
wall cell), ``tan(delta)`` the particle-wall friction coefficient (the material's ``wall_friction``).
The sign function is regularised as ``u / sqrt(u^2 + u_reg^2)`` (``u_reg`` a parameter; 0 gives
the exact sign with ``sign(0) = 0``), so zero slip gives zero stress. Friction it imposes: at most
``tan(delta)`` times ``N_f``, plus a collisional drag proportional to the slip; a bed whose wall
friction is below the critical value of the slipping regime slips (a torque balance on the rigid
bed, :func:`drumflow.models.analytic.regimes.critical_wall_friction`).
With mu(I) there is no Theta (pass 0, or an algebraic Theta): only the Coulomb part acts.

Matching granular-energy condition (Johnson & Jackson 1987, the Robin condition)::

    q_w = pi/6 sqrt(3) phi_spec (phi/phi_max) rho_s g0 sqrt(Theta) u_slip^2
          - sqrt(3) pi/4 (phi/phi_max) (1 - e_w^2) rho_s g0 Theta^(3/2)

``q_w`` [W/m^2] is the flux of fluctuation energy from the wall INTO the bed: slip heating minus
inelastic wall dissipation (``e_w`` the particle-wall restitution). With the outward normal ``n``
the solver imposes ``kappa dTheta/dn = q_w`` (``-kappa grad Theta . n = -q_w``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from drumflow.models.continuum.closures._numba import ufunc
from drumflow.models.continuum.closures.base import NoSlipWall, WallClosure  # noqa: F401


JJ_SLIP_COEFF = math.pi * math.sqrt(3.0) / 6.0
JJ_DISSIPATION_COEFF = math.pi * math.sqrt(3.0) / 4.0


@ufunc(10)
def johnson_jackson_shear_stress(
    u_slip, phi, theta, rho_s, g0, phi_max, specularity, normal_stress, tan_delta, slip_reg
):
    """002 eq 33: wall shear stress on the solids [Pa], opposing ``u_slip``; 0 at zero slip."""
    if u_slip == 0.0:
        return 0.0
    collisional = (
        JJ_SLIP_COEFF * specularity * (max(phi, 0.0) / phi_max) * rho_s * g0 * math.sqrt(max(theta, 0.0))
    )
    sign = u_slip / math.hypot(u_slip, slip_reg)
    return -collisional * u_slip - max(normal_stress, 0.0) * tan_delta * sign


@ufunc(8)
def johnson_jackson_heat_flux(u_slip, phi, theta, rho_s, g0, phi_max, specularity, e_wall):
    """Johnson & Jackson (1987) granular-energy flux from the wall into the bed [W/m^2]:
    slip heating minus wall dissipation."""
    ratio = max(phi, 0.0) / phi_max
    th = max(theta, 0.0)
    heating = JJ_SLIP_COEFF * specularity * ratio * rho_s * g0 * math.sqrt(th) * u_slip * u_slip
    loss = JJ_DISSIPATION_COEFF * ratio * (1.0 - e_wall * e_wall) * rho_s * g0 * th**1.5
    return heating - loss


@ufunc(3)
def johnson_jackson_equilibrium_temperature(u_slip, specularity, e_wall):
    """Wall temperature at which the Robin flux vanishes (``q_w = 0``):
    ``Theta = 2 phi_spec u_slip^2 / (3 (1 - e_w^2))`` [m^2/s^2]; ``inf`` for ``e_w = 1`` with slip."""
    loss = 3.0 * (1.0 - e_wall * e_wall)
    if loss <= 0.0:
        return math.inf if u_slip != 0.0 else 0.0
    return 2.0 * specularity * u_slip * u_slip / loss


# --- closure objects (registry rows) -----------------------------------------------------------


@dataclass(frozen=True)
class JohnsonJacksonWall(WallClosure):
    """Johnson-Jackson partial slip (002 eq 33) with the matching Robin condition on Theta."""

    rho_s: float
    phi_max: float
    specularity: float = 0.1
    wall_friction: float = 0.4
    wall_restitution: float = 0.9
    slip_reg: float = 1e-6

    name: ClassVar[str] = "johnson_jackson"
    velocity_condition: ClassVar[str] = "stress"

    def __post_init__(self) -> None:
        if not 0 <= self.specularity <= 1:
            raise ValueError(f"specularity must be in [0, 1], got {self.specularity}")
        if not 0 < self.wall_restitution <= 1:
            raise ValueError(f"wall restitution must be in (0, 1], got {self.wall_restitution}")

    def shear_stress(self, u_slip, phi, theta, g0, normal_stress):
        return johnson_jackson_shear_stress(
            u_slip, phi, theta, self.rho_s, g0, self.phi_max, self.specularity, normal_stress,
            self.wall_friction, self.slip_reg,
        )

    def heat_flux(self, u_slip, phi, theta, g0):
        return johnson_jackson_heat_flux(
            u_slip, phi, theta, self.rho_s, g0, self.phi_max, self.specularity, self.wall_restitution
        )
