"""Frictional (enduring-contact) solid stress added to kinetic theory above phi_min_fr (002 sec 2.2).

All functions are float64 Numba ufuncs (see :mod:`._numba`); pressures [Pa], shear rates [1/s]
(``gamma_dot = sqrt(2 D':D') = 2 sqrt(I_2D)``, :mod:`.kinematics`), viscosities [Pa s]. Friction
angles enter as ``sin(phi)`` computed once from degrees by :func:`.angles.sin_friction_angle`.

Frictional pressure
-------------------
Johnson-Jackson, 002 eq 31 (the defaults of OpenFOAM's kineticTheory tutorial: Fr = 0.05 Pa,
n = 2, p = 5, phi_min_fr = 0.5)::

    p_fr = Fr (phi - phi_min_fr)^n / (phi_max - phi)^p        (0 below phi_min_fr)

with ``phi_max - phi`` floored at ``gap_min``. Schaeffer's own frictional pressure as OpenFOAM
implements it (``SchaefferFrictionalStress::frictionalPressure``)::

    p_fr = 1e24 Pa (phi - phi_min_fr)^10

Frictional viscosities and the friction coefficient each really imposes
-----------------------------------------------------------------------
In simple shear the deviatoric stress is ``|tau| = eta gamma_dot`` and the imposed friction
coefficient is ``mu_eff = |tau| / p`` with ``p`` the solid pressure that acts on the shear plane.

* Schaeffer, 002 eq 29 (004 eq 19): ``eta_fr = p sin(phi) / (2 sqrt(I_2D)) = p sin(phi) /
  gamma_dot``, so ``|tau_fr| / p = sin(phi)`` exactly, at every rate. Which ``p``: 004 eq 19 uses
  the solid pressure ``p_s`` (kinetic + frictional, option ``viscosity_pressure = "total"``, the
  default); OpenFOAM uses the frictional pressure alone (``"frictional"``). A bed held only by this
  stress stands at most at ``atan(sin(phi))``: 25.5 deg for phi = 28.5 deg, well below the
  31-39 deg the drums of 001 show (Chen et al. 2024, Table I); to reach a repose angle theta it needs
  ``phi = asin(tan(theta))`` (41.8 deg for theta = 33.7 deg). Regularised as
  ``p sin(phi) / sqrt(gamma_dot^2 + gamma_reg^2)``, capped at ``eta_max``.
* Johnson-Jackson, 002 eq 30: printed as ``mu_fr = p_fr sin(phi)``, which has units of a stress,
  not a viscosity. Interpretation (default, ``viscosity_form = "plastic"``, Johnson & Jackson 1987):
  the frictional *stress* is ``|tau_fr| = p_fr sin(phi)``, i.e. ``eta_fr = p_fr sin(phi) /
  gamma_dot`` with the frictional pressure only, so ``|tau_fr| / p_s = sin(phi) p_fr / p_s <=
  sin(phi)`` -- the same atan(sin(phi)) ceiling, lowered further where the kinetic pressure is a
  part of p_s. OpenFOAM (``JohnsonJacksonFrictionalStress::nu``) reads eq 30 literally with a hidden
  time constant, ``eta_fr = (0.5 s) p_fr sin(phi)`` (``viscosity_form = "openfoam"``): then
  ``|tau_fr| / p_fr = 0.5 s * sin(phi) * gamma_dot``, a rate-proportional friction that vanishes at
  rest and reaches sin(phi) only at gamma_dot = 2 1/s.
* Linear in pressure, 002 eq 32: ``eta_fr = epsilon p_s`` with ``epsilon`` [s], so ``|tau| / p_s =
  epsilon gamma_dot``: no yield stress at all (a bed at rest has no friction), the friction grows
  linearly with the shear rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drumflow.models.continuum.closures._numba import ufunc
from drumflow.models.continuum.closures.angles import sin_friction_angle
from drumflow.models.continuum.closures.base import SolidState, SolidStressClosure


@ufunc(7)
def johnson_jackson_pressure(phi, fr, n, p_exp, phi_min_fr, phi_max, gap_min):
    """002 eq 31: ``Fr (phi - phi_min_fr)^n / max(phi_max - phi, gap_min)^p`` [Pa], 0 below
    ``phi_min_fr``."""
    if phi <= phi_min_fr:
        return 0.0
    return fr * (phi - phi_min_fr) ** n / max(phi_max - phi, gap_min) ** p_exp


@ufunc(2)
def schaeffer_pressure(phi, phi_min_fr):
    """OpenFOAM's Schaeffer frictional pressure ``1e24 (phi - phi_min_fr)^10`` [Pa]."""
    if phi <= phi_min_fr:
        return 0.0
    return 1e24 * (phi - phi_min_fr) ** 10


@ufunc(5)
def schaeffer_viscosity(p, shear_rate, sin_phi, shear_rate_reg, eta_max):
    """002 eq 29: ``p sin(phi) / (2 sqrt(I_2D)) = p sin(phi) / gamma_dot``, regularised as
    ``/ sqrt(gamma_dot^2 + gamma_reg^2)`` and capped at ``eta_max`` [Pa s]; 0 for ``p <= 0``."""
    if p <= 0.0:
        return 0.0
    g = abs(shear_rate)
    denom = math.sqrt(g * g + shear_rate_reg * shear_rate_reg)
    if denom == 0.0:
        return eta_max
    return min(p * sin_phi / denom, eta_max)


@ufunc(5)
def johnson_jackson_viscosity(p_fr, shear_rate, sin_phi, shear_rate_reg, eta_max):
    """002 eq 30 read as a plastic stress ``|tau_fr| = p_fr sin(phi)``: ``eta_fr = p_fr sin(phi) /
    sqrt(gamma_dot^2 + gamma_reg^2)``, capped at ``eta_max`` [Pa s]."""
    return schaeffer_viscosity(p_fr, shear_rate, sin_phi, shear_rate_reg, eta_max)


@ufunc(3)
def johnson_jackson_viscosity_openfoam(p_fr, sin_phi, time_scale):
    """002 eq 30 as OpenFOAM reads it: ``eta_fr = time_scale p_fr sin(phi)`` (time_scale = 0.5 s
    there) [Pa s]."""
    return time_scale * max(p_fr, 0.0) * sin_phi


@ufunc(2)
def linear_viscosity(p, epsilon):
    """002 eq 32: ``eta_fr = epsilon p_s`` (epsilon in s) [Pa s]."""
    return epsilon * max(p, 0.0)


@ufunc(3)
def imposed_friction_schaeffer(sin_phi, shear_rate, shear_rate_reg):
    """``|tau|/p`` that Schaeffer imposes: ``sin(phi) gamma_dot / sqrt(gamma_dot^2 + gamma_reg^2)``
    (``sin(phi)`` exactly when unregularised)."""
    g = abs(shear_rate)
    if g == 0.0:
        return 0.0
    return sin_phi * g / math.sqrt(g * g + shear_rate_reg * shear_rate_reg)


def max_slope_angle_deg(friction_coefficient: float) -> float:
    """Steepest slope [deg] a bed can stand on when its shear-to-pressure ratio is capped at
    ``friction_coefficient`` (``atan(mu)``): ``max_slope_angle_deg(sin(28.5 deg)) = 25.5``."""
    return math.degrees(math.atan(friction_coefficient))


# --- closure objects (registry rows) -----------------------------------------------------------


PRESSURE_LAWS = ("johnson_jackson", "schaeffer", "none")


@dataclass(frozen=True)
class _Frictional(SolidStressClosure):
    """Common part: the frictional pressure law (added to p_s) and the friction angle."""

    friction_angle_deg: float = 28.5
    pressure_law: str = "johnson_jackson"
    fr: float = 0.05
    n: float = 2.0
    p_exp: float = 5.0
    phi_min_fr: float = 0.5
    phi_max: float = 0.635
    gap_min: float = 1e-6
    shear_rate_reg: float = 1e-3
    eta_max: float = math.inf

    def __post_init__(self) -> None:
        if self.pressure_law not in PRESSURE_LAWS:
            raise ValueError(f"pressure_law {self.pressure_law!r}; allowed: {', '.join(PRESSURE_LAWS)}")
        if not 0 < self.phi_min_fr < self.phi_max < 1:
            raise ValueError(f"need 0 < phi_min_fr < phi_max < 1 (got {self.phi_min_fr}, {self.phi_max})")
        sin_friction_angle(self.friction_angle_deg)  # validates the angle (degrees)

    @property
    def sin_phi(self) -> float:
        """``sin(phi)``, converted from degrees in :mod:`.angles`."""
        return sin_friction_angle(self.friction_angle_deg)

    def frictional_pressure(self, phi) -> np.ndarray:
        if self.pressure_law == "johnson_jackson":
            return johnson_jackson_pressure(
                phi, self.fr, self.n, self.p_exp, self.phi_min_fr, self.phi_max, self.gap_min
            )
        if self.pressure_law == "schaeffer":
            return schaeffer_pressure(phi, self.phi_min_fr)
        return np.zeros(np.shape(phi))

    def pressure(self, state: SolidState) -> np.ndarray:
        return np.broadcast_to(self.frictional_pressure(state.phi), state.zeros().shape).astype(float)


@dataclass(frozen=True)
class SchaefferStress(_Frictional):
    """Schaeffer (002 eq 29): ``eta = p sin(phi) / gamma_dot``; ``|tau|/p = sin(phi)``.
    ``viscosity_pressure``: ``"total"`` (004 eq 19, p_s of all closures) or ``"frictional"``
    (OpenFOAM, the frictional pressure only)."""

    viscosity_pressure: str = "total"
    name: ClassVar[str] = "schaeffer"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.viscosity_pressure not in ("total", "frictional"):
            raise ValueError(f"viscosity_pressure {self.viscosity_pressure!r}; allowed: total, frictional")

    def viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        p = p_s if self.viscosity_pressure == "total" else self.frictional_pressure(state.phi)
        return schaeffer_viscosity(p, state.shear_rate, self.sin_phi, self.shear_rate_reg, self.eta_max)


@dataclass(frozen=True)
class JohnsonJacksonStress(_Frictional):
    """Johnson-Jackson (002 eqs 30-31): ``|tau_fr| = p_fr sin(phi)`` (``viscosity_form =
    "plastic"``) or OpenFOAM's ``eta = time_scale p_fr sin(phi)`` (``"openfoam"``)."""

    viscosity_form: str = "plastic"
    time_scale_s: float = 0.5
    name: ClassVar[str] = "johnson_jackson"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.viscosity_form not in ("plastic", "openfoam"):
            raise ValueError(f"viscosity_form {self.viscosity_form!r}; allowed: plastic, openfoam")

    def viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        p_fr = self.frictional_pressure(state.phi)
        if self.viscosity_form == "openfoam":
            return np.broadcast_to(
                johnson_jackson_viscosity_openfoam(p_fr, self.sin_phi, self.time_scale_s), state.zeros().shape
            ).astype(float)
        return johnson_jackson_viscosity(p_fr, state.shear_rate, self.sin_phi, self.shear_rate_reg, self.eta_max)


@dataclass(frozen=True)
class LinearStress(_Frictional):
    """Linear in pressure (002 eq 32): ``eta = epsilon p_s``, epsilon [s]; ``|tau|/p_s =
    epsilon gamma_dot``. ``epsilon_s`` has no value in the sources and must be given."""

    epsilon_s: float = math.nan
    name: ClassVar[str] = "linear"

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (self.epsilon_s > 0):
            raise ValueError(f"linear frictional viscosity needs epsilon_s > 0 [s], got {self.epsilon_s}")

    def viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        return np.broadcast_to(linear_viscosity(p_s, self.epsilon_s), state.zeros().shape).astype(float)
