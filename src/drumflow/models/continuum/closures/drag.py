"""Interphase momentum exchange (drag) coefficient K_fs [kg/(m^3 s)].

The drag force per unit volume on the solids is ``F_d = K_fs (u_f - u_s)`` (001 eq 7, 002 eqs 4-5,
004 eqs 4-5); the fluid feels ``-F_d``. All functions take

``phi_s`` solid volume fraction [-], ``slip = |u_f - u_s|`` [m/s], ``d`` particle diameter [m],
``rho_f`` fluid density [kg/m^3], ``mu_f`` fluid dynamic viscosity [Pa s],

and are float64 Numba ufuncs (see :mod:`._numba`): they broadcast over NumPy arrays and can be
called with scalars from ``@numba.njit`` cell loops.

Equations
---------
Particle Reynolds number, 002 eq 20 / 004 eq 11::

    Re = phi_f rho_f |u_f - u_s| d / mu_f,        phi_f = 1 - phi_s

Single-sphere drag coefficient (Schiller-Naumann), 001 eq 10 / 002 eq 19::

    C_D = 24/Re (1 + 0.15 Re^0.687)   Re < 1000
    C_D = 0.44                        Re >= 1000

Gidaspow, 004 eq 9 (= 002 eq 18)::

    phi_f <= 0.8 (Ergun):  K = 150 phi_s^2 mu_f / (phi_f d^2) + 1.75 phi_s rho_f |u_f - u_s| / d
    phi_f >  0.8 (Wen-Yu): K = 3/4 C_D phi_s phi_f rho_f |u_f - u_s| / d * phi_f^(-2.65)

Interpretations
---------------
* 001 eq 8 writes the two branches with their conditions swapped (Wen-Yu for ``phi_s <= 0.2``
  written with an Ergun-like body, and the other way round) and with ``(1 - phi_s)^-1.65`` in the
  dilute branch: we use Gidaspow's form, 004 eq 9 (Ergun for ``phi_f <= 0.8``, Wen-Yu above).
* 004 eq 10 writes ``C_D = 24/(phi_f Re_s) [1 + 0.15 (phi_f Re_s)^0.687]`` while its eq 11 already
  puts ``phi_f`` into ``Re``; applying ``phi_f`` twice is a transcription slip. We put ``phi_f`` into
  ``Re`` once (002 eq 20) and use ``C_D(Re)`` of 002 eq 19.
* The Wen-Yu branch is evaluated as ``K = 3/4 (C_D Re) mu_f phi_s phi_f^-2.65 / d^2`` (the same
  expression, since ``rho_f |u_f - u_s| = Re mu_f / (phi_f d)``), so that it stays finite at zero
  slip: ``C_D Re -> 24`` and ``K -> 18 mu_f phi_s phi_f^-2.65 / d^2``, which tends to Stokes'
  ``18 mu_f phi_s / d^2`` as ``phi_s -> 0``.
* Gidaspow's switch is discontinuous at ``phi_f = 0.8``: at zero slip the two branches give
  ``150 * 0.04 / 0.8 = 7.5`` and ``18 * 0.2 * 0.8^-2.65 = 6.45`` in units ``mu_f / d^2``. The option
  ``gidaspow_blended`` uses the arctangent blending of Huilin & Gidaspow (2003; unverified),
  ``w = 1/2 + atan(262.5 (phi_s - 0.2)) / pi``, ``K = (1 - w) K_WenYu + w K_Ergun``, continuous and
  within 1 % of the switched form once ``|phi_s - 0.2| > 0.04``.
* ``phi_s`` below zero (round-off of the advection) is read as zero; ``phi_f`` is floored at
  ``1e-8`` so that Ergun stays finite if a cell ever reached ``phi_s = 1`` (phi_s never exceeds the
  packing limit, about 0.64, in a bounded solver).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from drumflow.models.continuum.closures._numba import ufunc
from drumflow.models.continuum.closures.base import DragClosure, no_drag  # noqa: F401 (no_drag: K = 0)


#: fluid fraction at which Gidaspow switches from Ergun (<=) to Wen-Yu (>)
ERGUN_WEN_YU_SWITCH = 0.8
PHI_F_FLOOR = 1e-8


@ufunc(5)
def reynolds_number(phi_s, slip, d, rho_f, mu_f):
    """``Re = phi_f rho_f |u_f - u_s| d / mu_f`` (002 eq 20, 004 eq 11) [-]."""
    phi_f = max(1.0 - max(phi_s, 0.0), PHI_F_FLOOR)
    return phi_f * rho_f * abs(slip) * d / mu_f


@ufunc(1)
def drag_coefficient_times_re(re):
    """``C_D Re`` of Schiller-Naumann (001 eq 10, 002 eq 19): ``24 (1 + 0.15 Re^0.687)`` below
    ``Re = 1000``, ``0.44 Re`` above. Finite (24) at ``Re = 0``."""
    if re < 1000.0:
        return 24.0 * (1.0 + 0.15 * re**0.687)
    return 0.44 * re


@ufunc(1)
def drag_coefficient(re):
    """Schiller-Naumann ``C_D`` (001 eq 10, 002 eq 19); ``inf`` at ``Re = 0``."""
    if re <= 0.0:
        return math.inf
    return drag_coefficient_times_re(re) / re


@ufunc(5)
def ergun(phi_s, slip, d, rho_f, mu_f):
    """Ergun branch of 004 eq 9: ``150 phi_s^2 mu_f / (phi_f d^2) + 1.75 phi_s rho_f |du| / d``."""
    ps = max(phi_s, 0.0)
    phi_f = max(1.0 - ps, PHI_F_FLOOR)
    return 150.0 * ps * ps * mu_f / (phi_f * d * d) + 1.75 * ps * rho_f * abs(slip) / d


@ufunc(5)
def wen_yu(phi_s, slip, d, rho_f, mu_f):
    """Wen-Yu branch of 004 eq 9: ``3/4 C_D phi_s phi_f rho_f |du| / d * phi_f^-2.65``."""
    ps = max(phi_s, 0.0)
    phi_f = max(1.0 - ps, PHI_F_FLOOR)
    re = phi_f * rho_f * abs(slip) * d / mu_f
    return 0.75 * drag_coefficient_times_re(re) * mu_f * ps * phi_f**-2.65 / (d * d)


@ufunc(5)
def gidaspow(phi_s, slip, d, rho_f, mu_f):
    """Gidaspow K_fs (004 eq 9): Ergun for ``phi_f <= 0.8``, Wen-Yu above."""
    if 1.0 - max(phi_s, 0.0) <= ERGUN_WEN_YU_SWITCH:
        return ergun(phi_s, slip, d, rho_f, mu_f)
    return wen_yu(phi_s, slip, d, rho_f, mu_f)


@ufunc(5)
def gidaspow_blended(phi_s, slip, d, rho_f, mu_f):
    """Gidaspow with the arctangent blending of Huilin & Gidaspow (2003, unverified):
    ``w = 1/2 + atan(262.5 (phi_s - 0.2))/pi``, ``K = (1 - w) K_WenYu + w K_Ergun``."""
    w = 0.5 + math.atan(262.5 * (max(phi_s, 0.0) - 0.2)) / math.pi
    return (1.0 - w) * wen_yu(phi_s, slip, d, rho_f, mu_f) + w * ergun(phi_s, slip, d, rho_f, mu_f)


@ufunc(5)
def schiller_naumann(phi_s, slip, d, rho_f, mu_f):
    """Isolated-sphere drag without hindrance: ``K = 3/4 C_D(Re_p) phi_s rho_f |du| / d`` with the
    single-particle ``Re_p = rho_f |du| d / mu_f`` (no ``phi_f``) and ``C_D`` of 002 eq 19; exactly
    Stokes' ``18 mu_f phi_s / d^2`` at ``Re_p -> 0``. For dilute cases and comparisons only: it
    ignores crowding, so it underestimates packed-bed drag by orders of magnitude."""
    ps = max(phi_s, 0.0)
    re = rho_f * abs(slip) * d / mu_f
    # rho_f |du| / d = Re_p mu_f / d^2
    return 0.75 * drag_coefficient_times_re(re) * mu_f * ps / (d * d)


# --- closure objects (registry rows) -----------------------------------------------------------


@dataclass(frozen=True)
class GidaspowDrag(DragClosure):
    """Gidaspow (004 eq 9): Ergun at phi_f <= 0.8, Wen-Yu above (switched)."""

    name: ClassVar[str] = "gidaspow"

    @property
    def kernel(self):
        return gidaspow


@dataclass(frozen=True)
class GidaspowBlendedDrag(DragClosure):
    """Gidaspow with the arctangent blending across phi_f = 0.8 (continuous)."""

    name: ClassVar[str] = "gidaspow_blended"

    @property
    def kernel(self):
        return gidaspow_blended


@dataclass(frozen=True)
class SchillerNaumannDrag(DragClosure):
    """Isolated-sphere Schiller-Naumann drag, no crowding correction."""

    name: ClassVar[str] = "schiller_naumann"

    @property
    def kernel(self):
        return schiller_naumann


NoDrag = DragClosure
