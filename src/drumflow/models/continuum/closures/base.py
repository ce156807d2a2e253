"""The small interface every closure implements, whose defaults do nothing, and the sum of solid
stresses (closure tuples in the manner of Oceananigans.jl).

A closure is a frozen dataclass holding its parameters (SI, angles already in radians or as
``sin``/``tan``); the Python object validates and packs them, and exposes the Numba ufuncs
(:mod:`._numba`) a solver kernel calls. The choice of law is made when the solver is built, never
inside a cell loop.

Solid stress closures (:class:`SolidStressClosure`) give, for a :class:`SolidState`:

* ``pressure(state)`` -- their contribution to the solid pressure p_s [Pa];
* ``viscosity(state, p_s)`` -- their contribution to the shear viscosity [Pa s], given the TOTAL
  solid pressure p_s of all contributions (a friction law needs the whole pressure);
* ``bulk_viscosity(state, p_s)`` [Pa s];
* ``diagnostics(state, p_s)`` -- named output fields (inertial number, mu, ...);
* ``extra_fields`` -- the fields the closure carries that the solver must store and transport
  (``("granular_temperature",)`` for kinetic theory).

The solid stress is ``sigma_s = -p_s I + 2 eta D' + lambda tr(D) I`` (mixture convention; see
:mod:`.mu_i` for the one definition of p_s). Closures add up: ``kinetic + frictional`` is a
:class:`SolidStressSum` whose pressure and viscosities are the sums of its terms', each viscosity
evaluated with the summed pressure.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from drumflow.models.continuum.closures._numba import ufunc


@dataclass(frozen=True)
class SolidState:
    """The local state a solid-stress closure reads (arrays of one shape, or scalars).

    phi: solid fraction [-]; shear_rate: ``gamma_dot = sqrt(2 D':D')`` [1/s]
    (:func:`.kinematics.shear_rate`); div_u: ``div u_s`` [1/s]; granular_temperature: Theta
    [m^2/s^2] or ``None`` when no closure carries it; pressure_shear_rate: the shear rate a
    rate-dependent solid pressure reads (the solver's relaxed one), ``None``: ``shear_rate``.
    """

    phi: np.ndarray
    shear_rate: np.ndarray
    div_u: np.ndarray | float = 0.0
    granular_temperature: np.ndarray | None = None
    pressure_shear_rate: np.ndarray | None = None

    @property
    def shear_rate_of_pressure(self) -> np.ndarray:
        """The shear rate of a rate-dependent pressure: ``pressure_shear_rate``, else ``shear_rate``."""
        return self.shear_rate if self.pressure_shear_rate is None else self.pressure_shear_rate

    @property
    def strain_sq(self) -> np.ndarray:
        """``D':D' = gamma_dot^2 / 2`` [1/s^2]."""
        g = np.asarray(self.shear_rate, dtype=float)
        return 0.5 * g * g

    def zeros(self) -> np.ndarray:
        """Zeros of the state's broadcast shape."""
        return np.zeros(np.broadcast(np.asarray(self.phi), np.asarray(self.shear_rate)).shape)

    def require_temperature(self, who: str) -> np.ndarray:
        if self.granular_temperature is None:
            raise ValueError(f"{who} needs the granular temperature, but the state has none")
        return np.asarray(self.granular_temperature, dtype=float)


@dataclass(frozen=True)
class SolidStress:
    """Evaluated solid stress coefficients: pressure [Pa], shear and bulk viscosity [Pa s]."""

    pressure: np.ndarray
    viscosity: np.ndarray
    bulk_viscosity: np.ndarray


@dataclass(frozen=True)
class SolidStressClosure:
    """A solid-stress closure that does nothing: zero pressure, zero viscosities, no fields."""

    name: ClassVar[str] = "none"
    extra_fields: ClassVar[tuple[str, ...]] = ()

    def pressure(self, state: SolidState) -> np.ndarray:
        return state.zeros()

    def viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        return state.zeros()

    def bulk_viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        return state.zeros()

    def diagnostics(self, state: SolidState, p_s: np.ndarray) -> dict[str, np.ndarray]:
        return {}

    @property
    def terms(self) -> tuple["SolidStressClosure", ...]:
        return (self,)

    def evaluate(self, state: SolidState) -> SolidStress:
        """Pressure, then both viscosities at that pressure."""
        p = np.asarray(self.pressure(state), dtype=float)
        return SolidStress(p, np.asarray(self.viscosity(state, p)), np.asarray(self.bulk_viscosity(state, p)))

    def __add__(self, other: "SolidStressClosure") -> "SolidStressSum":
        if not isinstance(other, SolidStressClosure):
            return NotImplemented
        return SolidStressSum(self.terms + other.terms)


NoSolidStress = SolidStressClosure


@dataclass(frozen=True)
class SolidStressSum(SolidStressClosure):
    """The sum of solid-stress closures (e.g. kinetic theory + Johnson-Jackson friction)."""

    parts: tuple[SolidStressClosure, ...] = field(default_factory=tuple)
    name: ClassVar[str] = "sum"

    def __post_init__(self) -> None:
        flat: list[SolidStressClosure] = []
        for part in self.parts:
            flat.extend(part.terms)
        # the do-nothing closure contributes nothing: drop it
        object.__setattr__(self, "parts", tuple(p for p in flat if type(p) is not SolidStressClosure))

    @property
    def terms(self) -> tuple[SolidStressClosure, ...]:
        return self.parts

    @property
    def extra_fields(self) -> tuple[str, ...]:  # type: ignore[override]
        seen: list[str] = []
        for part in self.parts:
            seen.extend(f for f in part.extra_fields if f not in seen)
        return tuple(seen)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parts)

    def pressure(self, state: SolidState) -> np.ndarray:
        total = state.zeros()
        for part in self.parts:
            total = total + part.pressure(state)
        return total

    def viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        total = state.zeros()
        for part in self.parts:
            total = total + part.viscosity(state, p_s)
        return total

    def bulk_viscosity(self, state: SolidState, p_s: np.ndarray) -> np.ndarray:
        total = state.zeros()
        for part in self.parts:
            total = total + part.bulk_viscosity(state, p_s)
        return total

    def diagnostics(self, state: SolidState, p_s: np.ndarray) -> dict[str, np.ndarray]:
        out: dict[str, np.ndarray] = {}
        for part in self.parts:
            out.update(part.diagnostics(state, p_s))
        return out


@ufunc(5)
def no_drag(phi_s, slip, d, rho_f, mu_f):
    """``K = 0``: the phases do not exchange momentum (tests, or a vacuum); the kernel of the
    default :class:`DragClosure` (the drag laws are in :mod:`.drag`)."""
    return 0.0


@dataclass(frozen=True)
class DragClosure:
    """Interphase momentum exchange: ``K_fs = kernel(phi_s, |u_f - u_s|, d, rho_f, mu_f)``.

    The default (``name = "none"``) exchanges nothing. ``kernel`` is the Numba ufunc the solver
    calls in its cell loop; :meth:`coefficient` evaluates it over arrays.
    """

    diameter_m: float
    fluid_density_kg_m3: float
    fluid_viscosity_pa_s: float
    name: ClassVar[str] = "none"

    @property
    def kernel(self):
        return no_drag

    def coefficient(self, phi_s, slip) -> np.ndarray:
        """K_fs [kg/(m^3 s)] at solid fraction ``phi_s`` and slip ``|u_f - u_s|`` [m/s]."""
        return self.kernel(phi_s, slip, self.diameter_m, self.fluid_density_kg_m3, self.fluid_viscosity_pa_s)


@dataclass(frozen=True)
class WallClosure:
    """Solid-phase wall condition. The default is the no-slip wall: the solver imposes
    ``u_s = u_wall``; no wall stress law, no granular-energy flux (both return zeros)."""

    name: ClassVar[str] = "no_slip"
    #: "dirichlet" (velocity imposed) or "stress" (tangential stress imposed, partial slip)
    velocity_condition: ClassVar[str] = "dirichlet"

    def shear_stress(self, u_slip, phi, theta, g0, normal_stress) -> np.ndarray:
        return np.zeros(np.broadcast(np.asarray(u_slip), np.asarray(phi)).shape)

    def heat_flux(self, u_slip, phi, theta, g0) -> np.ndarray:
        return np.zeros(np.broadcast(np.asarray(u_slip), np.asarray(phi)).shape)


NoSlipWall = WallClosure
