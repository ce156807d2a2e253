"""The result of measuring a source (:class:`Measurement`) and the dimensionless groups every
measurement reports; shared by the particle and continuum analyses."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from drumflow.core import numbers
from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.core.frames import DrumFrames
from drumflow.measure.coarse_grain import CrossSectionFields
from drumflow.measure.layer import LayerResult
from drumflow.measure.surface import SurfaceResult


@dataclass
class Measurement:
    """Everything measured on one source."""

    frames: DrumFrames
    fields: CrossSectionFields
    phi_bulk: float
    omega_rad_s: float
    omega_source: str
    surface: Optional[SurfaceResult]
    layer: Optional[LayerResult]
    metrics: dict[str, Any]
    extra: dict[str, Any] = field(default_factory=dict)


def dimensionless_groups(omega: float, R: float, case=None) -> dict:
    """Fr = omega^2 R / g, psi_omega = omega / sqrt(g/R) (000) and, with a case (densities), the
    modified Froude number Fr* of 001 eq 15 (:mod:`drumflow.core.numbers`)."""
    g = case.operation.gravity_m_s2 if case is not None else STANDARD_GRAVITY_M_S2
    out = {"froude": float(numbers.froude_number(abs(omega), R, g)), "psi_omega": float(numbers.psi_omega(abs(omega), R, g))}
    if case is not None and omega != 0:
        out["froude_modified"] = float(numbers.froude_modified(abs(omega), R, case.material.particle_density_kg_m3,
                                                               case.fluid.density_kg_m3, g))
    return out
