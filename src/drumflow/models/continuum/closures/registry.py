"""The closures of a run, built from the registry: ``build_closures(settings, material, fluid)``.

The registry itself -- family -> name -> ("module:Class", the inputs of its parameters) -- is
:data:`drumflow.case.closure_registry.CLOSURE_REGISTRY`, a table of strings that the case schema
reads for its allowed names without importing the closures (its docstring shows how to add a
closure: one file and one line). Here each row's class is imported (:func:`closure_class`) and
made from the resolved inputs of the case (:func:`closure_inputs`, every parameter in SI; angles
are converted once, in :mod:`.angles`): the builder reads the table, it holds no per-closure code.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
from dataclasses import dataclass
from typing import Any

from drumflow.case.closure_registry import (
    CLOSURE_REGISTRY,
    closure_families,
    closure_names,
    closure_row,
    parameter_inputs,
)
from drumflow.models.continuum.closures.base import DragClosure, SolidStressSum, WallClosure
from drumflow.models.continuum.closures.end_walls import NoEndWalls

__all__ = ["CLOSURE_REGISTRY", "ClosureSet", "build_closure", "build_closures", "closure_class", "closure_families",
           "closure_inputs", "closure_names"]

#: default I0 of mu(I) when neither the settings nor the material give one (Jop et al. 2006)
_I0_JOP = 0.279


def closure_class(family: str, name: str) -> type:
    """The class of closure ``name`` of ``family`` (imported from its registry row)."""
    module, _, attribute = closure_row(family, name)[0].partition(":")
    return getattr(importlib.import_module(module), attribute)


def closure_parameters(family: str, name: str) -> dict[str, str]:
    """Closure ``name`` of ``family``: each parameter (a field of its class) -> the input it takes."""
    return parameter_inputs(closure_row(family, name)[1])


@dataclass(frozen=True)
class ClosureSet:
    """The closures of one run."""

    drag: DragClosure
    solid_stress: SolidStressSum
    wall: WallClosure
    end_walls: object = NoEndWalls()

    @property
    def extra_fields(self) -> tuple[str, ...]:
        return self.solid_stress.extra_fields


def _friction_angle_deg(settings, material) -> float:
    if settings.internal_friction_angle_deg is not None:
        return settings.internal_friction_angle_deg
    if getattr(material, "internal_friction_angle_deg", None) is not None:
        return material.internal_friction_angle_deg
    # Chen et al. (2024)'s theta_ave = atan((mu_s + mu_d)/2), in degrees (to radians in .angles)
    return math.degrees(math.atan(0.5 * (material.mu_s + material.mu_d)))


def _given(value, default):
    return value if value is not None else default


def closure_inputs(settings, material, fluid, drum_length_m: float | None = None,
                   drum_end_walls: str = "rotating") -> dict[str, Any]:
    """The inputs the closures' parameters take: every key of ``settings``
    (:class:`drumflow.case.continuum.ContinuumSettings`) and of its ``numerics`` with each absent
    value resolved, plus the material's, the fluid's and the drum's values (the vocabulary of
    :mod:`drumflow.case.closure_registry`)."""
    inputs: dict[str, Any] = {name: getattr(settings, name) for name in type(settings).model_fields
                              if name != "numerics"}
    inputs.update({name: getattr(settings.numerics, name) for name in type(settings.numerics).model_fields})
    e = _given(settings.restitution_coefficient, material.restitution_coefficient)
    inputs.update(
        particle_density_kg_m3=material.particle_density_kg_m3,
        particle_diameter_m=material.particle_diameter_m,
        mu_s=material.mu_s,
        mu_d=material.mu_d,
        fluid_density_kg_m3=fluid.density_kg_m3,
        fluid_viscosity_pa_s=fluid.viscosity_pa_s,
        drum_length_m=None if drum_length_m is None else float(drum_length_m),
        end_walls_turning=drum_end_walls == "rotating",
        inertial_number_i0=_given(settings.inertial_number_i0, getattr(material, "inertial_number_i0", _I0_JOP)),
        restitution_coefficient=e,
        dilatancy_phi_c=_given(settings.dilatancy_phi_c, settings.phi_max_eq11),
        viscosity_max_pa_s=_given(settings.numerics.viscosity_max_pa_s, math.inf),
        internal_friction_angle_deg=_friction_angle_deg(settings, material),
        wall_friction=_given(settings.wall_friction, material.wall_friction),
        wall_restitution=_given(settings.wall_restitution, e),
        end_wall_friction=settings.end_wall_friction_for(fluid.state),
    )
    return inputs


def build_closure(family: str, name: str, inputs: dict[str, Any]):
    """Closure ``name`` of ``family``: its class made with the inputs its registry row names."""
    cls = closure_class(family, name)
    fields = {f.name for f in dataclasses.fields(cls)} if dataclasses.is_dataclass(cls) else set()
    parameters = closure_parameters(family, name)
    unknown = sorted(set(parameters) - fields)
    if unknown:
        raise TypeError(f"{family} closure {name!r}: {cls.__name__} has no parameter {', '.join(unknown)}")
    return cls(**{parameter: inputs[source] for parameter, source in parameters.items()})


def build_closures(settings, material, fluid, drum_length_m: float | None = None,
                   drum_end_walls: str = "rotating") -> ClosureSet:
    """The :class:`ClosureSet` of validated ``settings``
    (:class:`drumflow.case.continuum.ContinuumSettings`) for a material
    (:class:`drumflow.case.materials.Material` or the case's material section) and a fluid. The
    end-wall friction follows the drum (``drum.end_walls``): walls turning with the drum
    (``rotating``), walls at rest (``static``), or none (``periodic``: an axially periodic drum has
    no end walls); it needs the drum's axial length ``drum_length_m`` (without it: no end-wall
    friction). The solid stress is the sum of the chosen solid stress and frictional stress."""
    inputs = closure_inputs(settings, material, fluid, drum_length_m, drum_end_walls)
    main = build_closure("solid_stress", settings.solid_stress, inputs)
    # the Johnson-Jackson wall's packing limit is that of the solid stress in use
    inputs["solid_stress_phi_max"] = getattr(main, "phi_max", None)
    friction = build_closure("frictional", settings.frictional or "none", inputs)
    end_walls = settings.end_walls if drum_length_m is not None and drum_end_walls != "periodic" else "none"
    return ClosureSet(
        drag=build_closure("drag", settings.drag, inputs),
        solid_stress=SolidStressSum((main, friction)),
        wall=build_closure("wall", settings.wall, inputs),
        end_walls=build_closure("end_walls", end_walls, inputs),
    )
