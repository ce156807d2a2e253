"""Kinetic theory of granular flow (KTGF): seed 002 Table 1 eqs 6-17, seed 004 Table 2 eqs 8-18.

All functions are float64 Numba ufuncs (see :mod:`._numba`). Arguments: ``phi`` solid fraction
[-], ``theta`` granular temperature Theta [m^2/s^2] (004 eq 20: one third of the mean square
velocity fluctuation), ``rho_s`` [kg/m^3], ``d`` [m], ``e`` particle-particle restitution [-],
``phi_max`` packing limit [-], ``gap_min`` floor of ``phi_max - phi`` [-].

Convention (interpretation)
---------------------------
All viscosities here are *mixture* coefficients (Gidaspow 1994): the solid stress is
``sigma_s = -p_s I + 2 eta_s D' + lambda_s tr(D) I`` with no further ``phi_s`` factor, and the
momentum equation has ``-grad(p_s)`` (002 eq 5, 004 eq 5; the same p_s as :mod:`.mu_i`). The
sources mix this with the per-phase convention of Fluent (``tau_s = phi_s mu_s (...)``, 002 eq 9
and 004 eq 7): 002 eq 11 and 004 eq 18 are per-phase forms, 004 eq 17 and 002 eq 13 are mixture
forms, so multiplying every one by the ``phi_s`` of 002 eq 9 / 004 eq 7 would count ``phi_s`` twice
in the collisional and bulk terms. Written in the mixture convention:

Radial distribution at contact, 004 eq 14 (= 002 eq 7; Ogawa et al. / Lun form, OpenFOAM's
"SinclairJackson")::

    g0 = 1 / (1 - (phi/phi_max)^(1/3))            -> inf as phi -> phi_max, -> 1 as phi -> 0

Solid pressure, kinetic + collisional (Lun et al.), 002 eq 6 / 004 eq 8::

    p_s = phi rho_s Theta + 2 rho_s (1 + e) phi^2 g0 Theta   -> phi rho_s Theta (dilute)

Collisional shear viscosity (Gidaspow), 004 eq 17 (= 002 eq 9 x eq 11)::

    eta_col = 4/5 phi^2 rho_s d g0 (1 + e) sqrt(Theta/pi)

Kinetic shear viscosity (Gidaspow), 004 eq 18 x phi (= 002 eq 9 x eq 12 with the garbled sigma_0
read as ``phi g0``)::

    eta_kin = 10 rho_s d sqrt(pi Theta) / (96 (1 + e) g0) [1 + 4/5 phi g0 (1 + e)]^2

Bulk viscosity (Lun et al.), 002 eq 13::

    lambda_s = 4/3 phi^2 rho_s d g0 (1 + e) sqrt(Theta/pi)

Conductivity of granular energy (Gidaspow), 002 eq 15 with 6/5 (not the printed 64/5) and the
garbled ``phi_0`` read as ``g0``::

    kappa = 150 rho_s d sqrt(pi Theta) / (384 (1 + e) g0) [1 + 6/5 phi g0 (1 + e)]^2
            + 2 phi^2 rho_s d g0 (1 + e) sqrt(Theta/pi)

Collisional dissipation (Lun et al.), 002 eq 16 / 004 eq 13::

    gamma_s = 3 (1 - e^2) phi^2 rho_s g0 Theta (4/d sqrt(Theta/pi) - div u_s)

Fluid-particle exchange, 002 eq 17 / 004 eq 15: ``phi_fs = -3 K_fs Theta``.

Transport equation, 002 eq 14 (004 eq 12 prints a garbled production ``(grad p_s I + phi_s
div tau):grad u``; we use 002's)::

    3/2 [d(phi rho_s Theta)/dt + div(phi rho_s u_s Theta)]
        = (-p_s I + tau_s):grad u_s + div(kappa grad Theta) - gamma_s + phi_fs

with ``(-p_s I + tau_s):grad u_s = -p_s div u + 2 eta_s D':D' + lambda_s (div u)^2``
(:func:`production`). The solver integrates it; this module gives the coefficients.

Algebraic granular temperature (local equilibrium, the option 004 used): drop time derivative,
convection and conduction; production = dissipation + exchange. Every coefficient is a power of
``s = sqrt(Theta)``: ``p_s = P1 s^2``, ``eta = H1 s``, ``lambda = L1 s``, ``gamma_s = G1 s^3 -
G0 s^2 div u``, so after division by ``s > 0`` the balance is the quadratic::

    G1 s^2 + B s - C = 0,   B = (P1 - G0) div u + 3 K_fs,   C = 2 H1 D':D' + L1 (div u)^2 >= 0

    s = 2 C / (B + sqrt(B^2 + 4 G1 C))     (the non-negative root, written without cancellation)

with ``P1 = phi rho_s (1 + 2 (1 + e) phi g0)``, ``H1 = eta_kin/s + eta_col/s``,
``L1 = 4/3 phi^2 rho_s d g0 (1 + e)/sqrt(pi)``, ``G1 = 12 (1 - e^2) phi^2 rho_s g0 / (d sqrt(pi))``,
``G0 = 3 (1 - e^2) phi^2 rho_s g0``. Only the kinetic-theory viscosities produce granular energy
here (a frictional viscosity adds none, as in Fluent and OpenFOAM). With ``e = 1`` and no drag the
balance has no finite root for a sheared state and ``inf`` is returned; with ``C = 0`` (no shear)
Theta = 0.

Local equilibrium needs a mean free path (:func:`mean_free_path`, ``d / (6 sqrt(2) phi g0)``)
short against the length over which the shear changes. In the dilute limit the balance above
gives ``Theta = H1 gamma_dot^2 / G1 ~ (gamma_dot d)^2 / phi^2`` (the dilute viscosity does not
vanish with phi, the dissipation does as phi^2): a fluctuation velocity of the order of the
velocity difference over a free path. The solver caps it at the velocity difference over a grain
diameter, ``Theta d^2 / (d^2 + lambda^2)`` (:func:`free_path_factor`; interpretation, not in 004:
a Knudsen-type correction of the local balance, which 004's Fluent runs did not need or did not
state; in the dense layer ``lambda < 0.01 d`` and the factor is 1 within 1e-4). The length is the
grain's, not the cell's: the physics is the same on every mesh.

Friction coefficient kinetic theory imposes: in steady simple shear with the algebraic Theta,
``Theta = H1 gamma_dot^2 / G1`` and ``|tau| / p_s = sqrt(H1 G1) / P1`` -- a rate-independent friction
coefficient that depends only on phi and e (:func:`simple_shear_friction`): 0.38 (20.7 deg) at
e = 0.85, 0.31 (17.1 deg) at e = 0.9 and 0.22 (12.3 deg) at e = 0.95, for phi = 0.58, phi_max =
0.635. It falls as e rises -- the trend of 004 (the angle of repose falls as e rises) -- and is far
below the 0.6-0.8 of a drum's angle of repose, which is why a frictional part is added.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drumflow.models.continuum.closures._numba import ufunc
from drumflow.models.continuum.closures.base import SolidState, SolidStressClosure


SQRT_PI = math.sqrt(math.pi)


@ufunc(3)
def radial_distribution(phi, phi_max, gap_min):
    """004 eq 14: ``g0 = 1 / (1 - (phi/phi_max)^(1/3))``, with ``phi`` capped at
    ``phi_max - gap_min`` and floored at 0 [-]."""
    x = min(max(phi, 0.0), phi_max - gap_min)
    return 1.0 / (1.0 - (x / phi_max) ** (1.0 / 3.0))


@ufunc(6)
def solid_pressure(phi, theta, rho_s, e, phi_max, gap_min):
    """002 eq 6 / 004 eq 8: ``phi rho_s Theta + 2 rho_s (1 + e) phi^2 g0 Theta`` [Pa]."""
    ph = max(phi, 0.0)
    th = max(theta, 0.0)
    g0 = radial_distribution(ph, phi_max, gap_min)
    return ph * rho_s * th * (1.0 + 2.0 * (1.0 + e) * ph * g0)


@ufunc(7)
def collisional_viscosity(phi, theta, rho_s, d, e, phi_max, gap_min):
    """004 eq 17: ``4/5 phi^2 rho_s d g0 (1 + e) sqrt(Theta/pi)`` [Pa s]."""
    ph = max(phi, 0.0)
    g0 = radial_distribution(ph, phi_max, gap_min)
    return 0.8 * ph * ph * rho_s * d * g0 * (1.0 + e) * math.sqrt(max(theta, 0.0) / math.pi)


@ufunc(7)
def kinetic_viscosity(phi, theta, rho_s, d, e, phi_max, gap_min):
    """Gidaspow (004 eq 18 x phi): ``10 rho_s d sqrt(pi Theta) / (96 (1+e) g0)
    [1 + 4/5 phi g0 (1+e)]^2`` [Pa s]."""
    ph = max(phi, 0.0)
    g0 = radial_distribution(ph, phi_max, gap_min)
    f = 1.0 + 0.8 * ph * g0 * (1.0 + e)
    return 10.0 * rho_s * d * math.sqrt(math.pi * max(theta, 0.0)) / (96.0 * (1.0 + e) * g0) * f * f


@ufunc(7)
def shear_viscosity(phi, theta, rho_s, d, e, phi_max, gap_min):
    """``eta_col + eta_kin`` (004 eq 16 without the frictional part) [Pa s]."""
    return collisional_viscosity(phi, theta, rho_s, d, e, phi_max, gap_min) + kinetic_viscosity(
        phi, theta, rho_s, d, e, phi_max, gap_min
    )


@ufunc(7)
def bulk_viscosity(phi, theta, rho_s, d, e, phi_max, gap_min):
    """002 eq 13 (Lun): ``4/3 phi^2 rho_s d g0 (1 + e) sqrt(Theta/pi)`` [Pa s]."""
    ph = max(phi, 0.0)
    g0 = radial_distribution(ph, phi_max, gap_min)
    return 4.0 / 3.0 * ph * ph * rho_s * d * g0 * (1.0 + e) * math.sqrt(max(theta, 0.0) / math.pi)


@ufunc(7)
def conductivity(phi, theta, rho_s, d, e, phi_max, gap_min):
    """Gidaspow (002 eq 15 with 6/5): ``150 rho_s d sqrt(pi Theta)/(384 (1+e) g0)
    [1 + 6/5 phi g0 (1+e)]^2 + 2 phi^2 rho_s d g0 (1+e) sqrt(Theta/pi)`` [kg/(m s)]."""
    ph = max(phi, 0.0)
    th = max(theta, 0.0)
    g0 = radial_distribution(ph, phi_max, gap_min)
    f = 1.0 + 1.2 * ph * g0 * (1.0 + e)
    dilute = 150.0 * rho_s * d * math.sqrt(math.pi * th) / (384.0 * (1.0 + e) * g0) * f * f
    return dilute + 2.0 * ph * ph * rho_s * d * g0 * (1.0 + e) * math.sqrt(th / math.pi)


@ufunc(8)
def dissipation(phi, theta, div_u, rho_s, d, e, phi_max, gap_min):
    """002 eq 16 / 004 eq 13: ``3 (1 - e^2) phi^2 rho_s g0 Theta (4/d sqrt(Theta/pi) - div u)``
    [W/m^3]."""
    ph = max(phi, 0.0)
    th = max(theta, 0.0)
    g0 = radial_distribution(ph, phi_max, gap_min)
    return 3.0 * (1.0 - e * e) * ph * ph * rho_s * g0 * th * (4.0 / d * math.sqrt(th / math.pi) - div_u)


@ufunc(2)
def drag_exchange(k_fs, theta):
    """002 eq 17 / 004 eq 15: ``phi_fs = -3 K_fs Theta`` [W/m^3] (a sink of granular energy)."""
    return -3.0 * k_fs * max(theta, 0.0)


@ufunc(5)
def production(p_s, eta, lam, strain_sq, div_u):
    """``(-p_s I + tau_s):grad u = -p_s div u + 2 eta D':D' + lambda (div u)^2`` [W/m^3], with
    ``strain_sq = D':D'`` (:func:`.kinematics.strain_rate_squared`)."""
    return -p_s * div_u + 2.0 * eta * strain_sq + lam * div_u * div_u


@ufunc(9)
def algebraic_temperature(phi, strain_sq, div_u, k_fs, rho_s, d, e, phi_max, gap_min):
    """Local-equilibrium Theta [m^2/s^2]: the non-negative root of
    ``G1 s^2 + B s - C = 0`` (module docstring), ``Theta = s^2``; 0 for ``phi <= 0`` or no shear,
    ``inf`` when the balance has no finite root (``e = 1`` with no drag and no compression)."""
    ph = max(phi, 0.0)
    if ph <= 0.0:
        return 0.0
    g0 = radial_distribution(ph, phi_max, gap_min)
    f = 1.0 + 0.8 * ph * g0 * (1.0 + e)
    h1 = 10.0 * rho_s * d * SQRT_PI / (96.0 * (1.0 + e) * g0) * f * f + (
        0.8 * ph * ph * rho_s * d * g0 * (1.0 + e) / SQRT_PI
    )
    l1 = 4.0 / 3.0 * ph * ph * rho_s * d * g0 * (1.0 + e) / SQRT_PI
    p1 = ph * rho_s * (1.0 + 2.0 * (1.0 + e) * ph * g0)
    g0coef = 3.0 * (1.0 - e * e) * ph * ph * rho_s * g0
    g1 = 4.0 / (d * SQRT_PI) * g0coef
    c = 2.0 * h1 * max(strain_sq, 0.0) + l1 * div_u * div_u
    if c <= 0.0:
        return 0.0
    b = (p1 - g0coef) * div_u + 3.0 * k_fs
    disc = b * b + 4.0 * g1 * c
    if b >= 0.0:
        denom = b + math.sqrt(disc)
        if denom <= 0.0:
            return math.inf
        s = 2.0 * c / denom
    else:
        if g1 <= 0.0:
            return math.inf
        s = (-b + math.sqrt(disc)) / (2.0 * g1)
    return s * s


@ufunc(4)
def mean_free_path(phi, d, phi_max, gap_min):
    """Mean free path between collisions, ``lambda = d / (6 sqrt(2) phi g0)`` [m] (Chapman &
    Cowling's dilute gas, ``sqrt(2) pi n d^2`` collisions per unit length with
    ``n = 6 phi / (pi d^3)``, times the Enskog factor ``g0``); ``inf`` for ``phi <= 0``."""
    ph = max(phi, 0.0)
    if ph <= 0.0:
        return math.inf
    return d / (6.0 * math.sqrt(2.0) * ph * radial_distribution(ph, phi_max, gap_min))


@ufunc(4)
def free_path_factor(phi, d, phi_max, gap_min):
    """``f_K = d^2 / (d^2 + lambda^2)`` [-], ``lambda`` the :func:`mean_free_path`: the cap of the
    local balance at the velocity difference over a grain diameter (module docstring, "Local
    equilibrium"); 1 within 1e-4 in a dense bed, 0 for ``phi <= 0``."""
    lam = mean_free_path(phi, d, phi_max, gap_min)
    if math.isinf(lam):
        return 0.0
    return d * d / (d * d + lam * lam)


@ufunc(4)
def simple_shear_friction(phi, e, phi_max, gap_min):
    """``|tau| / p_s`` that kinetic theory imposes in steady simple shear with the algebraic Theta
    (no drag, no dilation) [-]: ``Theta = H1 gamma_dot^2 / G1`` so ``|tau| / p_s = sqrt(H1 G1) / P1``,
    independent of the shear rate, of rho_s and of d (0.31 at phi = 0.58, e = 0.9; 0.22 at e = 0.95)."""
    ph = max(phi, 0.0)
    if ph <= 0.0:
        return math.inf
    g0 = radial_distribution(ph, phi_max, gap_min)
    f = 1.0 + 0.8 * ph * g0 * (1.0 + e)
    # per unit rho_s (which cancels) and with d = 1 (which cancels too)
    h1 = 10.0 * SQRT_PI / (96.0 * (1.0 + e) * g0) * f * f + 0.8 * ph * ph * g0 * (1.0 + e) / SQRT_PI
    g1 = 12.0 * (1.0 - e * e) * ph * ph * g0 / SQRT_PI
    p1 = ph * (1.0 + 2.0 * (1.0 + e) * ph * g0)
    return math.sqrt(h1 * g1) / p1


# --- closure object (registry row) -------------------------------------------------------------


TEMPERATURE_MODES = ("transport", "algebraic")


@dataclass(frozen=True)
class KineticTheoryStress(SolidStressClosure):
    """KTGF solid stress (Lun pressure, Gidaspow viscosities, Lun bulk viscosity), carrying the
    granular temperature; ``temperature = "transport"`` (002 eq 14, integrated by the solver with
    :func:`conductivity`, :func:`dissipation`, :func:`drag_exchange`, :func:`production`) or
    ``"algebraic"`` (:func:`algebraic_temperature`)."""

    rho_s: float
    d: float
    restitution: float
    phi_max: float = 0.635
    gap_min: float = 1e-6
    temperature: str = "transport"

    name: ClassVar[str] = "kinetic_theory"
    extra_fields: ClassVar[tuple[str, ...]] = ("granular_temperature",)

    def __post_init__(self) -> None:
        if self.temperature not in TEMPERATURE_MODES:
            raise ValueError(f"temperature {self.temperature!r}; allowed: {', '.join(TEMPERATURE_MODES)}")
        if not 0 < self.restitution <= 1:
            raise ValueError(f"restitution must be in (0, 1], got {self.restitution}")

    def _args(self):
        return self.rho_s, self.d, self.restitution, self.phi_max, self.gap_min

    def pressure(self, state: SolidState) -> np.ndarray:
        theta = state.require_temperature(self.name)
        return solid_pressure(state.phi, theta, self.rho_s, self.restitution, self.phi_max, self.gap_min)

    def viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        return shear_viscosity(state.phi, state.require_temperature(self.name), *self._args())

    def bulk_viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        return bulk_viscosity(state.phi, state.require_temperature(self.name), *self._args())

    def diagnostics(self, state: SolidState, p_s: np.ndarray) -> dict[str, np.ndarray]:
        return {"granular_temperature": state.require_temperature(self.name)}

    def equilibrium_temperature(self, state: SolidState, k_fs=0.0) -> np.ndarray:
        """The algebraic (local-equilibrium) Theta of this state [m^2/s^2]."""
        return algebraic_temperature(state.phi, state.strain_sq, state.div_u, k_fs, *self._args())

    def conductivity(self, state: SolidState) -> np.ndarray:
        return conductivity(state.phi, state.require_temperature(self.name), *self._args())

    def dissipation(self, state: SolidState) -> np.ndarray:
        return dissipation(state.phi, state.require_temperature(self.name), state.div_u, *self._args())
