"""mu(I) rheology of the solid phase (seed 001 eqs 11-14) and its granular pressure.

All functions are float64 Numba ufuncs (see :mod:`._numba`), SI units: pressures [Pa], shear rates
[1/s], diameters [m], densities [kg/m^3], viscosities [Pa s].

Which pressure p_s
------------------
001 eq 4 writes ``-grad(phi_s p_s)`` where 002 eq 5 and 004 eq 5 write ``-grad(p_s)``. drumflow
keeps ONE definition everywhere: ``p_s`` is the granular pressure per unit area of mixture (the
002/004 convention), the solid momentum equation has ``-grad(p_s)``, the deviatoric solid stress is
``tau_s = 2 eta D'`` (no extra ``phi_s`` factor), and the inertial number uses this ``p_s``, as in
Jop et al. (2006). The value of 001 eq 11 is taken as this ``p_s``. With this choice the friction
law ``|tau_s| = mu(I) p_s`` is the same as 001's (their ``phi_s tau_s`` with their ``p_s`` is our
``tau_s`` with our ``p_s``); only the inertial number differs from a literal reading of 001, by
``sqrt(phi_s)`` (about 1.27 at phi_s = 0.62).

Equations
---------
Solid pressure, 001 eq 11, written exactly as printed::

    p_s = 0                                                     phi_s <  phi_min
    p_s = E_r (phi_s - phi_min)^eta0 / (phi_max - phi_s)^eta1   phi_s >= phi_min

with ``phi_min = 0.57``, ``phi_max = 0.635``, ``E_r = 0.05 GPa = 5e7 Pa``, ``eta0 = 3``,
``eta1 = 5``. Interpretation: a rate-independent contact (compaction) pressure -- the
Johnson-Jackson frictional pressure of 002 eq 31 with other constants. It diverges at ``phi_max``;
``phi_max - phi_s`` is floored at ``gap_min`` (a parameter, default 1e-6) so that it stays finite if
a cell overshoots. Note on E_r: with the printed 5e7 Pa the overburden of about 600 Pa at the
bottom of the 001 drum is carried at phi_s = 0.5702, i.e. every bed stays at phi_min; the same
formula with ``E_r = 0.05 Pa`` (OpenFOAM's Johnson-Jackson ``Fr``) carries it at phi_s of about
0.61, close to the 0.618 packing 001 measured (a "GPa" for "Pa" slip in 001 is likely). drumflow's
default (``[model.continuum] e_r_pa``) is 0.05 Pa; the printed value is one setting away and needs
the explicit solid-pressure coupling (docs/models/continuum-solid-stress.md, "mu(I)").

Inertial number, 001 eq 12::

    I = gamma_dot d / sqrt(p_s / rho_s)

with ``gamma_dot = sqrt(2 D':D')`` (see :mod:`.kinematics` for why not 001 eq 13 literally).

Friction coefficient, 001 eq 14::

    mu(I) = mu_s + (mu_d - mu_s) / (I0/I + 1)

evaluated as ``mu_s + (mu_d - mu_s) I / (I0 + I)`` (the same, finite at I = 0 and I = inf):
``mu -> mu_s`` as ``I -> 0`` and ``mu -> mu_d`` as ``I -> inf``. mu_s = tan(theta_stop),
mu_d = tan(theta_start) (so mu_d > mu_s: mu_s is the limit at I -> 0); I0 = 0.279 (Jop et al. 2006,
not given by 001) by default.

Effective viscosity (001 eq 6 with ``eta_s = mu(I) p_s / gamma_dot``), regularised::

    eta = min( mu(I) p_s / sqrt(gamma_dot^2 + gamma_reg^2),  eta_max )

``I`` is computed from the true ``gamma_dot`` (so ``mu -> mu_s`` at rest) and only the division is
regularised. The shear stress it gives, ``|tau| = eta gamma_dot = mu p_s gamma_dot /
sqrt(gamma_dot^2 + gamma_reg^2)``, tends to the unregularised ``mu(I) p_s`` as ``gamma_reg -> 0``
with a relative error ``~ (gamma_reg/gamma_dot)^2 / 2``; ``eta_max`` (default ``inf``) is the
cap of Lagrée et al. (2011) when a solver prefers one. Below ``gamma_reg`` the bed creeps: the
regularised law has no true yield stress, a bed on a slope steeper than atan(mu_s) flows, one below
it creeps at a rate ``~ gamma_reg tau / (mu_s p_s)`` -- tighten ``gamma_reg`` until the answer does
not change.

Pressure in the dilated flowing layer
-------------------------------------
Eq 11 vanishes below phi_min = 0.57, so ``mu(I) p_s`` -- all the friction of the flowing layer --
vanishes wherever the layer dilates below 0.57. The option ``eq11_shear`` (default) adds the
shear-induced (Bagnold) pressure implied by a dilatancy law ``phi(I) = phi_c / (1 + b I)``::

    p_shear = rho_s ( b phi_s d gamma_dot / (phi_c - phi_s) )^2 ,   p_s = p_eq11 + p_shear

This is the inverse of the dilatancy law: in steady shear at volume fraction phi_s the pressure is
the one whose inertial number gives back phi_s (the form of sedFoam's ``MuIPPressure``, Chauchat et
al. 2017). ``phi_c`` defaults to eq 11's phi_max (0.635, random close packing: the packing of steady shear
as I -> 0, as in sedFoam); with phi_c at eq 11's phi_min a bed at rest sits above phi_c, on the
floored gap, and the shear pressure explodes. ``b = 0.31`` (order of the measured dilatancy slope;
unverified, to be calibrated),
``phi_c - phi_s`` floored at ``gap_min_shear`` (default 1e-3, sedFoam's value). It is local and
frame-invariant, it reduces to eq 11 where the bed is at rest (gamma_dot = 0), and it gives a
non-zero pressure -- hence Coulomb friction -- in a layer that dilates below 0.57. Option ``eq11``
keeps eq 11 alone, for comparison with 001.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drumflow.models.continuum.closures._numba import ufunc
from drumflow.models.continuum.closures.base import SolidState, SolidStressClosure


#: 001 eq 11 constants
PHI_MIN_EQ11 = 0.57
PHI_MAX_EQ11 = 0.635
E_R_EQ11_PA = 0.05e9
ETA0_EQ11 = 3.0
ETA1_EQ11 = 5.0
#: Jop et al. 2006
I0_JOP = 0.279

PRESSURE_MODELS = ("eq11", "eq11_shear")


@ufunc(7)
def solid_pressure_eq11(phi_s, phi_min, phi_max, e_r, eta0, eta1, gap_min):
    """001 eq 11: ``E_r (phi_s - phi_min)^eta0 / max(phi_max - phi_s, gap_min)^eta1`` for
    ``phi_s >= phi_min``, else 0 [Pa]."""
    if phi_s < phi_min:
        return 0.0
    return e_r * (phi_s - phi_min) ** eta0 / max(phi_max - phi_s, gap_min) ** eta1


@ufunc(7)
def shear_induced_pressure(phi_s, shear_rate, d, rho_s, phi_c, b, gap_min):
    """``rho_s (b phi_s d gamma_dot / max(phi_c - phi_s, gap_min))^2`` [Pa]: the pressure whose
    inertial number gives back phi_s through ``phi = phi_c / (1 + b I)``."""
    ps = max(phi_s, 0.0)
    x = b * ps * d * shear_rate / max(phi_c - ps, gap_min)
    return rho_s * x * x


@ufunc(3)
def dilatancy_volume_fraction(inertial, phi_c, b):
    """Dilatancy law ``phi(I) = phi_c / (1 + b I)`` [-] (the law inverted by
    :func:`shear_induced_pressure`)."""
    return phi_c / (1.0 + b * inertial)


@ufunc(4)
def inertial_number(shear_rate, d, p_s, rho_s):
    """001 eq 12: ``I = gamma_dot d / sqrt(p_s / rho_s)`` [-]; ``inf`` when ``p_s <= 0`` and
    ``gamma_dot > 0``, 0 when ``gamma_dot = 0``."""
    g = abs(shear_rate)
    if g == 0.0:
        return 0.0
    if p_s <= 0.0:
        return math.inf
    return g * d / math.sqrt(p_s / rho_s)


@ufunc(4)
def friction_coefficient(inertial, mu_s, mu_d, i0):
    """001 eq 14: ``mu(I) = mu_s + (mu_d - mu_s)/(I0/I + 1)``, evaluated as
    ``mu_s + (mu_d - mu_s) I/(I0 + I)`` (``mu_d`` at ``I = inf``)."""
    if inertial == math.inf:
        return mu_d
    return mu_s + (mu_d - mu_s) * inertial / (i0 + inertial)


@ufunc(9)
def effective_viscosity(shear_rate, p_s, d, rho_s, mu_s, mu_d, i0, shear_rate_reg, eta_max):
    """Regularised mu(I) viscosity [Pa s]:
    ``min(mu(I) p_s / sqrt(gamma_dot^2 + gamma_reg^2), eta_max)``, 0 where ``p_s <= 0``."""
    if p_s <= 0.0:
        return 0.0
    g = abs(shear_rate)
    mu = friction_coefficient(inertial_number(g, d, p_s, rho_s), mu_s, mu_d, i0)
    denom = math.sqrt(g * g + shear_rate_reg * shear_rate_reg)
    if denom == 0.0:
        return eta_max
    return min(mu * p_s / denom, eta_max)


@ufunc(9)
def shear_stress(shear_rate, p_s, d, rho_s, mu_s, mu_d, i0, shear_rate_reg, eta_max):
    """``|tau| = sqrt(tau':tau'/2) = eta gamma_dot`` [Pa] of the regularised law; equals
    ``mu(I) p_s`` when ``shear_rate_reg = 0`` and ``eta_max = inf``."""
    g = abs(shear_rate)
    if g == 0.0:
        return 0.0
    return g * effective_viscosity(g, p_s, d, rho_s, mu_s, mu_d, i0, shear_rate_reg, eta_max)


# --- closure object (registry row) -------------------------------------------------------------


@dataclass(frozen=True)
class MuIStress(SolidStressClosure):
    """mu(I) solid stress (001 eqs 11-14) with the pressure option ``pressure_model``.

    Parameters (SI): rho_s, d; mu_s, mu_d, i0 of eq 14; phi_min, phi_max, e_r, eta0, eta1, gap_min
    of eq 11; phi_c, b, gap_min_shear of the shear-induced pressure; shear_rate_reg [1/s] and
    eta_max [Pa s] of the regularisation. The dataclass defaults are 001's constants as printed
    (E_r = 5e7 Pa, phi_c = phi_min); the case schema's defaults (:mod:`.settings`) are drumflow's
    choices (E_r = 0.05 Pa, phi_c = phi_max), see the module docstring.
    """

    rho_s: float
    d: float
    mu_s: float
    mu_d: float
    i0: float = I0_JOP
    pressure_model: str = "eq11_shear"
    phi_min: float = PHI_MIN_EQ11
    phi_max: float = PHI_MAX_EQ11
    e_r: float = E_R_EQ11_PA
    eta0: float = ETA0_EQ11
    eta1: float = ETA1_EQ11
    gap_min: float = 1e-6
    phi_c: float = PHI_MIN_EQ11
    b: float = 0.31
    gap_min_shear: float = 1e-3
    shear_rate_reg: float = 1e-3
    eta_max: float = math.inf

    name: ClassVar[str] = "mu_i"
    extra_fields: ClassVar[tuple[str, ...]] = ()

    def __post_init__(self) -> None:
        if self.pressure_model not in PRESSURE_MODELS:
            raise ValueError(f"pressure_model {self.pressure_model!r}; allowed: {', '.join(PRESSURE_MODELS)}")
        if not self.mu_d > self.mu_s > 0:
            raise ValueError(f"mu(I) needs mu_d > mu_s > 0 (got mu_s={self.mu_s}, mu_d={self.mu_d})")
        if not 0 < self.phi_min < self.phi_max < 1:
            raise ValueError(f"need 0 < phi_min < phi_max < 1 (got {self.phi_min}, {self.phi_max})")

    def pressure(self, state: SolidState) -> np.ndarray:
        p = solid_pressure_eq11(
            state.phi, self.phi_min, self.phi_max, self.e_r, self.eta0, self.eta1, self.gap_min
        )
        if self.pressure_model == "eq11_shear":
            p = p + shear_induced_pressure(
                state.phi, state.shear_rate_of_pressure, self.d, self.rho_s, self.phi_c, self.b, self.gap_min_shear
            )
        return np.asarray(p, dtype=float)

    def viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        return effective_viscosity(
            state.shear_rate, p_s, self.d, self.rho_s, self.mu_s, self.mu_d, self.i0,
            self.shear_rate_reg, self.eta_max,
        )

    def diagnostics(self, state: SolidState, p_s: np.ndarray) -> dict[str, np.ndarray]:
        inertial = inertial_number(state.shear_rate, self.d, p_s, self.rho_s)
        return {
            "inertial_number": inertial,
            "friction_coefficient": friction_coefficient(inertial, self.mu_s, self.mu_d, self.i0),
        }
