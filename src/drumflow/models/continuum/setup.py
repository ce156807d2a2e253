"""Set-up of a ``continuum`` run: the grid, the closures and the solver of a case
(:func:`build_solver`), and the numerical settings whose defaults depend on the closure
(:func:`numerical_setting`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from drumflow.core.result import RunStopped
from drumflow.case.continuum import ContinuumSettings


class ContinuumRunError(RunStopped):
    """The run was stopped (guard, unsupported closure); the message names the likely cause."""


@dataclass
class Setup:
    solver: Any
    grid: Any
    closures: Any
    settings: ContinuumSettings
    omega: float
    gravity: float
    speed_limit: float


#: numerical settings whose default depends on the closure: name -> (kinetic theory, mu(I)), each
#: measured on the default drum and 004's (docs/models.md, "Coupling and time step" and the grid's
#: "Cell merging of the slivers")
CLOSURE_DEFAULTS = {
    "max_time_step_s": (2.5e-3, 2e-3),        # dt_max [s]
    "acoustic_courant_implicit": (6.0, 8.0),  # c dt/h of the implicit solid pressure
    "acoustic_courant_start_up": (4.0, 8.0),  # the same during the first start_up_s
    "cut_cell_merge_alpha": (0.01, 0.0),      # cut cells below this share their neighbour's phi
    "implicit_pressure_iterations": (2, 1),   # Picard solves of the implicit solid pressure
}


def numerical_setting(s, name: str):
    """The settings' value of ``name``, else its closure default (:data:`CLOSURE_DEFAULTS`)."""
    value = getattr(s, name)
    if value is not None:
        return value
    kinetic_theory, mu_i = CLOSURE_DEFAULTS[name]
    return kinetic_theory if s.solid_stress == "kinetic_theory" else mu_i


def shear_pressure_relaxation_time(s, case) -> float:
    """The relaxation time [s] of the shear rate that mu(I)'s shear-induced pressure reads: the
    setting, else ``sqrt(d/g)/4`` with ``pressure_model = "eq11_shear"``; 0 (none) for a pressure
    that does not read the shear rate."""
    if s.solid_stress != "mu_i" or s.pressure_model != "eq11_shear":
        return 0.0
    if s.shear_pressure_relaxation_time_s is not None:
        return float(s.shear_pressure_relaxation_time_s)
    return 0.25 * math.sqrt(case.material.particle_diameter_m / case.operation.gravity_m_s2)


def build_solver(case, s: ContinuumSettings) -> Setup:
    """Grid, closures and the solver of a case (state all zero)."""
    from drumflow.models.continuum.closures.registry import build_closures
    from drumflow.models.continuum.grid import drum_grid
    from drumflow.models.continuum.solver import ContinuumSolver, SolverOptions
    from drumflow.models.continuum.walls import WallMotion

    R = case.drum.radius_m
    omega = case.operation.omega_rad_s
    g = case.operation.gravity_m_s2
    grid = drum_grid(R, s.cell_size_over_radius, merge_threshold=numerical_setting(s, "cut_cell_merge_alpha"))
    # the end-wall friction closure needs the drum's axial length
    closures = build_closures(s, case.material, case.fluid, drum_length_m=case.drum.length_m)
    try:
        solver = ContinuumSolver(grid, closures, case.material.particle_density_kg_m3, case.fluid.density_kg_m3,
                                 case.fluid.viscosity_pa_s, gravity=(0.0, -g), walls=WallMotion(omega=omega),
                                 options=SolverOptions(courant=s.courant,
                                                         implicit_solid_pressure=s.solid_pressure_coupling == "implicit",
                                                         segregated_stress=s.stress_solve == "segregated",
                                                         acoustic_courant_implicit=numerical_setting(
                                                             s, "acoustic_courant_implicit"),
                                                         acoustic_courant_start_up=numerical_setting(
                                                             s, "acoustic_courant_start_up"),
                                                         start_up_time=s.start_up_s,
                                                         pressure_rate_relaxation_time=shear_pressure_relaxation_time(
                                                             s, case),
                                                         implicit_pressure_iterations=numerical_setting(
                                                             s, "implicit_pressure_iterations"),
                                                         dt_max=numerical_setting(s, "max_time_step_s")))
    except ValueError as exc:  # closures the solver core does not support yet
        raise ContinuumRunError(f"model.continuum: {exc}") from None
    limit = s.guard_speed_factor * (omega * R + math.sqrt(4.0 * g * R))
    return Setup(solver, grid, closures, s, omega, g, limit)
