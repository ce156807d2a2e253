"""Set-up of a ``continuum`` run: the grid, the closures and the solver of a case
(:func:`build_solver`), with the numerical settings of ``[model.continuum.numerics]`` resolved
(:func:`numerical_setting`: an absent one takes its solid-stress closure's default from the one
table :data:`drumflow.case.continuum.CLOSURE_DEFAULTS`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from drumflow.case.continuum import CLOSURE_DEFAULTS, ContinuumSettings
from drumflow.core.result import RunStopped
from drumflow.models.continuum.closures.registry import build_closures
from drumflow.models.continuum.grid import drum_grid
from drumflow.models.continuum.segregation import SpeciesTransport, closure_of
from drumflow.models.continuum.two_fluid_mixture import TwoFluidTransport, mixture_of
from drumflow.models.continuum.solver import ContinuumSolver, SolverOptions
from drumflow.models.continuum.walls import WallMotion


class ContinuumRunError(RunStopped):
    """The run was stopped (guard, unsupported closure); the message names the likely cause."""


@dataclass
class Setup:
    """A run's solver, grid and closures, its settings, the drum's omega [rad/s], g [m/s^2] and the
    guard's speed bound [m/s]."""

    solver: Any
    grid: Any
    closures: Any
    settings: ContinuumSettings
    omega: float
    gravity: float
    speed_limit: float


def numerical_setting(s: ContinuumSettings, name: str):
    """``s.numerics.<name>`` when set, else the default of the case's solid-stress closure (the
    table :data:`drumflow.case.continuum.CLOSURE_DEFAULTS`; a solid stress without a column there
    takes mu_i's)."""
    value = getattr(s.numerics, name)
    if value is not None:
        return value
    by_closure = CLOSURE_DEFAULTS[name]
    return by_closure.get(s.solid_stress, by_closure["mu_i"])


def shear_pressure_relaxation_time(s: ContinuumSettings, case) -> float:
    """The relaxation time [s] of the shear rate that mu(I)'s shear-induced pressure reads: the
    setting, else ``sqrt(d/g)/4`` with ``pressure_model = "eq11_shear"``; 0 (none) for a pressure
    that does not read the shear rate."""
    if s.solid_stress != "mu_i" or s.pressure_model != "eq11_shear":
        return 0.0
    if s.numerics.shear_pressure_relaxation_time_s is not None:
        return float(s.numerics.shear_pressure_relaxation_time_s)
    return 0.25 * math.sqrt(case.material.particle_diameter_m / case.operation.gravity_m_s2)


def solver_options(s: ContinuumSettings, case) -> SolverOptions:
    """The solver's options from ``[model.continuum.numerics]``, each absent one resolved."""
    n = s.numerics
    return SolverOptions(
        courant=n.courant,
        implicit_solid_pressure=n.solid_pressure_coupling == "implicit",
        segregated_stress=n.stress_solve == "segregated",
        acoustic_courant_implicit=numerical_setting(s, "acoustic_courant_implicit"),
        pressure_rate_relaxation_time=shear_pressure_relaxation_time(s, case),
        implicit_pressure_iterations=n.implicit_pressure_iterations,
        implicit_pressure_tolerance=n.implicit_pressure_tolerance,
        implicit_pressure_reject_residual=n.implicit_pressure_reject_residual,
        dt_max=numerical_setting(s, "max_time_step_s"),
        shear_rate_cap_factor=n.shear_rate_cap_factor,
    )


def species_transport(case, s: ContinuumSettings, solver: ContinuumSolver):
    """How a case's ``[mixture]`` moves apart: the segregation equation or the two-fluid relative
    momentum (``model.continuum.mixture_model``)."""
    if s.mixture_model == "two_fluid":
        kt = solver.kinetic_theory
        return TwoFluidTransport(mixture_of(case.mixture, kt.restitution, s.solid_solid_friction_coefficient,
                                            kt.phi_max, kt.gap_min, kt.d, s.mixture_granular_temperature))
    return SpeciesTransport(closure_of(case.mixture, s.segregation_size_coefficient,
                                       s.segregation_density_coefficient, s.mixing_diffusion_coefficient))


def build_solver(case, s: ContinuumSettings) -> Setup:
    """Grid, closures and the solver of a case (state all zero). The settings were validated with
    the case (a mesh too coarse to hold a flowing layer is refused there, before any work)."""
    R = case.drum.radius_m
    omega = case.operation.omega_rad_s
    g = case.operation.gravity_m_s2
    grid = drum_grid(R, s.cell_size_over_radius, merge_threshold=numerical_setting(s, "cut_cell_merge_alpha"))
    # the end-wall friction closure needs the drum's axial length and how its end walls move
    closures = build_closures(s, case.material, case.fluid, drum_length_m=case.drum.length_m,
                              drum_end_walls=case.drum.end_walls)
    try:
        solver = ContinuumSolver(grid, closures, case.material.particle_density_kg_m3, case.fluid.density_kg_m3,
                                 case.fluid.viscosity_pa_s, gravity=(0.0, -g), walls=WallMotion(omega=omega),
                                 options=solver_options(s, case))
    except ValueError as exc:  # closures the solver core does not support yet
        raise ContinuumRunError(f"model.continuum: {exc}") from None
    if getattr(case, "mixture", None) is not None:
        solver.species = species_transport(case, s, solver)
    limit = s.guard_speed_factor * (omega * R + math.sqrt(4.0 * g * R))
    return Setup(solver, grid, closures, s, omega, g, limit)
