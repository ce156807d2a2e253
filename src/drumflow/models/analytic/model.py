"""The ``analytic`` model: every instant answer drumflow has, from one case.

Pipeline (each step a pure function of the case, its source named where it is defined):

1. dimensionless groups (:mod:`drumflow.core.numbers`): Fr, Fr*, psi_omega, St, Re, critical speed;
2. regime (:mod:`drumflow.models.analytic.regimes`, Mellmann 2001 bands with drumflow's criteria);
3. dynamic angle of repose from the 001 Fig. 5(a) scaling fitted to 001 Table I, and the mid-chord
   flowing-layer depth from the kinematic flux balance with a mu(I) Bagnold layer
   (:mod:`drumflow.models.analytic.scaling`);
4. the three-zone flow pattern of 000 (:mod:`drumflow.models.analytic.pattern`), with alpha_l and the layer
   sections from the case or, where absent, estimated from step 3 (and marked estimated).

The pattern is a model of a flowing bed; where it cannot be built (a regime without a sliding layer,
or inputs outside its domain) the result says why and the zone metrics are absent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from drumflow.core import numbers
from drumflow.case import Case
from drumflow.core.result import FigureRequest, ModelResult
from drumflow.models.analytic import pattern as pattern_model
from drumflow.models.analytic import regimes, scaling

#: regimes in which a continuous sliding layer over a quasi-solid bed exists (000's three-zone flow)
PATTERN_REGIMES = ("rolling", "cascading", "cataracting")


@dataclass(frozen=True)
class AnalyticAnswers:
    """Everything the analytic model computes for one case."""

    groups: dict[str, float]
    regime: regimes.RegimeResult
    angle_of_repose_rad: float
    flowing_layer: scaling.FlowingLayerEstimate | None
    flowing_layer_note: str | None
    pattern: Any  # pattern_model.FlowPattern | None
    pattern_note: str | None


def dimensionless_groups(case: Case) -> dict[str, float]:
    """The dimensionless groups of a case (:func:`drumflow.core.numbers.dimensionless_groups`)."""
    m, f, op = case.material, case.fluid, case.operation
    return numbers.dimensionless_groups(
        case.drum.radius_m,
        op.omega_rad_s,
        m.particle_diameter_m,
        m.particle_density_kg_m3,
        f.density_kg_m3,
        f.viscosity_pa_s,
        g=op.gravity_m_s2,
    )


def classify(case: Case, froude: float) -> regimes.RegimeResult:
    """The regime of a case: Fr, fill, wall friction, d/D and the bed's avalanche angle atan(mu_d)."""
    m = case.material
    return regimes.classify_regime(
        froude,
        case.operation.fill,
        m.wall_friction,
        m.particle_diameter_m / (2.0 * case.drum.radius_m),
        bed_friction_angle_rad=math.atan(m.mu_d),
    )


def angle_of_repose_rad(case: Case) -> float:
    """The dynamic angle of repose theta_m from the 001 scaling fitted to Table I."""
    m, op = case.material, case.operation
    return float(
        scaling.angle_of_repose_estimate_rad(
            op.omega_rad_s, case.drum.radius_m, m.particle_density_kg_m3, case.fluid.density_kg_m3,
            m.mu_s, m.mu_d, g=op.gravity_m_s2,
        )
    )


def flowing_layer(case: Case) -> scaling.FlowingLayerEstimate:
    """The mid-chord flowing-layer estimate (kinematic flux + mu(I) Bagnold layer)."""
    m, op = case.material, case.operation
    return scaling.flowing_layer_estimate(
        op.omega_rad_s, case.drum.radius_m, op.fill, m.particle_diameter_m, m.particle_density_kg_m3,
        case.fluid.density_kg_m3, m.mu_s, m.mu_d, m.packing_fraction,
        inertial_number_i0=m.inertial_number_i0, g=op.gravity_m_s2,
    )


def flow_pattern(case: Case, angle_rad: float | None = None, depth_m: float | None = None):
    """The three-zone pattern of 000 for a case; alpha_l and sections from ``[model.analytic]`` or,
    where absent, estimated from the dynamic angle and flowing depth (given, or computed here)."""
    m, op, settings = case.material, case.operation, case.model.analytic
    if angle_rad is None:
        angle_rad = angle_of_repose_rad(case)
    if depth_m is None:
        depth_m = flowing_layer(case).depth_m
    sections = None
    if settings.sections:
        sections = [
            pattern_model.LayerSection(radius_m=s.radius_m, thickness_m=s.thickness_m, angle_rad=s.angle_rad)
            for s in settings.sections
        ]
    lifting = None if settings.lifting_angle_deg is None else math.radians(settings.lifting_angle_deg)
    return pattern_model.three_zone_pattern(
        radius_m=case.drum.radius_m,
        fill=op.fill,
        specific_weight_n_m3=m.bulk_density_kg_m3 * op.gravity_m_s2,
        internal_friction_angle_rad=m.internal_friction_angle_rad,
        omega_rad_s=op.omega_rad_s,
        lifting_angle_rad=lifting,
        sections=sections,
        angle_of_repose_rad=angle_rad,
        flowing_depth_m=depth_m,
        n_sections=settings.estimated_sections,
        g=op.gravity_m_s2,
    )


def analytic_answers(case: Case) -> AnalyticAnswers:
    """All analytic answers of a case. Parts that do not apply carry a note instead of a value."""
    groups = dimensionless_groups(case)
    regime = classify(case, groups["froude"])
    angle = angle_of_repose_rad(case)
    layer, layer_note = None, None
    try:
        layer = flowing_layer(case)
    except ValueError as exc:
        layer_note = f"flowing-layer estimate not available: {exc}"
    pattern, pattern_note = None, None
    if regime.regime not in PATTERN_REGIMES:
        pattern_note = (
            f"three-zone pattern (000) not built: regime {regime.regime!r} has no steady sliding layer "
            f"over a quasi-solid bed (it needs one of {', '.join(PATTERN_REGIMES)})"
        )
    elif layer is None:
        pattern_note = f"three-zone pattern (000) not built: {layer_note}"
    else:
        try:
            pattern = flow_pattern(case, angle, layer.depth_m)
        except ValueError as exc:
            pattern_note = f"three-zone pattern (000) not built: {exc}"
    return AnalyticAnswers(groups, regime, angle, layer, layer_note, pattern, pattern_note)


# ------------------------------------------------------------------------------ metrics
def regime_summary(case: Case, answers: AnalyticAnswers | None = None) -> dict[str, Any]:
    """The answer of ``drumflow regime``: regime, transition, groups, critical speed."""
    groups = dimensionless_groups(case) if answers is None else answers.groups
    regime = classify(case, groups["froude"]) if answers is None else answers.regime
    return {
        "regime": regime.regime,
        "transition": regime.transition,
        "candidates": list(regime.candidates),
        "froude": groups["froude"],
        "froude_modified": groups["froude_modified"],
        "psi_omega": groups["psi_omega"],
        "stokes": groups["stokes"],
        "reynolds": groups["reynolds"],
        "critical_rpm": groups["critical_rpm"],
        "critical_froude": regime.critical_froude,
        "critical_wall_friction": regime.critical_wall_friction,
        "speed_fraction_of_critical": groups["speed_fraction_of_critical"],
        "reasons": list(regime.reasons),
    }


def analytic_metrics(answers: AnalyticAnswers) -> dict[str, Any]:
    """The metrics of a set of answers: the common result keys the analytic model can give
    (regime, Froude numbers, angle of repose, flowing depth, surface velocity, zone fractions) and
    its extras (the pattern, the estimates used)."""
    metrics: dict[str, Any] = {}
    groups, regime = answers.groups, answers.regime
    metrics.update(
        regime=regime.regime,
        transition=regime.transition,
        froude=groups["froude"],
        froude_modified=groups["froude_modified"],
        psi_omega=groups["psi_omega"],
        critical_rpm=groups["critical_rpm"],
        angle_of_repose_deg=math.degrees(answers.angle_of_repose_rad),
    )
    if answers.flowing_layer is not None:
        metrics["flowing_depth_m"] = answers.flowing_layer.depth_m
    notes = [n for n in (answers.flowing_layer_note, answers.pattern_note) if n]
    pattern = answers.pattern
    if pattern is not None:
        metrics["surface_velocity_max_m_s"] = max(float(np.max(np.abs(s.velocity_m_s))) for s in pattern.sections)
        metrics["zone_mass_fractions"] = dict(pattern.zone_mass_fractions)
        metrics["pattern"] = pattern.to_dict()
    metrics["estimates"] = {
        "angle_of_repose": "001 Fig. 5(a) scaling theta_m/theta_ave = a + b Fr*, fitted to 001 Table I",
        "flowing_depth": "mid-chord flux omega L^2/2 carried by a mu(I) Bagnold layer at theta_ave",
    }
    if notes:
        metrics["notes"] = notes
    return metrics


def pattern_fields(pattern) -> Any:
    """The pattern's profiles as an xarray dataset (CF-style names and units)."""
    import xarray as xr

    n_points = max(len(s.y3_m) for s in pattern.sections)

    def padded(values) -> np.ndarray:
        out = np.full(n_points, np.nan)
        out[: len(values)] = values
        return out

    sections = pattern.sections
    data = xr.Dataset(
        {
            "layer_height": (("section", "point"), np.stack([padded(s.y3_m) for s in sections]),
                             {"units": "m", "long_name": "height y3 above the layer base O3, normal to the flow"}),
            "layer_velocity": (("section", "point"), np.stack([padded(s.velocity_m_s) for s in sections]),
                               {"units": "m s-1", "long_name": "sliding-layer velocity V_x3 along the flow (000 eq 14)"}),
            "quasi_solid_radius": (("section", "point"), np.stack([padded(s.quasi_solid_r_m) for s in sections]),
                                   {"units": "m", "long_name": "radius below O3 in the quasi-solid zone"}),
            "quasi_solid_velocity": (("section", "point"), np.stack([padded(s.quasi_solid_velocity_m_s) for s in sections]),
                                     {"units": "m s-1", "long_name": "quasi-solid speed omega r (000 steps 27-28)"}),
            "sliding_line_x": (("sliding_line_point",), pattern.sliding_line_xy[:, 0], {"units": "m", "long_name": "sliding line AB, x"}),
            "sliding_line_y": (("sliding_line_point",), pattern.sliding_line_xy[:, 1], {"units": "m", "long_name": "sliding line AB, y"}),
        },
        coords={"section": np.arange(len(sections))},
        attrs={"title": "drumflow analytic three-zone flow pattern (Naumenko 2017)", "Conventions": "CF-1.8"},
    )
    return data


def run_analytic(case: Case, log) -> ModelResult:
    """Model runner of the registry: the analytic answers as metrics, fields and figures."""
    answers = analytic_answers(case)
    log.info(f"regime {answers.regime.regime} (transition={answers.regime.transition}); "
             f"Fr = {answers.groups['froude']:.4g}, Fr* = {answers.groups['froude_modified']:.4g}")
    for note in (answers.flowing_layer_note, answers.pattern_note):
        if note:
            log.info(note)
    metrics = analytic_metrics(answers)
    if getattr(case, "mixture", None) is not None:
        note = ("a binary mixture: the analytic model gives the regime, angle and layer of the mixture's mean "
                "material (volume-weighted species properties); it predicts no segregation")
        log.info(note)
        metrics["mixture"] = note
    m = case.material
    figures = {
        "regime_map": FigureRequest("analytic_regime_map", {
            "wall_friction": m.wall_friction,
            "particle_to_drum_diameter_ratio": m.particle_diameter_m / (2 * case.drum.radius_m),
            "bed_friction_angle_rad": math.atan(m.mu_d),
            "case_point": (case.operation.fill, answers.groups["froude"]),
        })
    }
    captions = {"regime_map": "Regime map: Froude number against fill, the case marked with a star."}
    fields = None
    if answers.pattern is not None:
        figures["pattern"] = FigureRequest("analytic_pattern", {"pattern": answers.pattern})
        captions["pattern"] = ("Three-zone flow pattern (000): quasi-solid zone I, non-free fall II, sliding "
                               "layer III, sliding line AB and velocity profiles to one scale.")
        fields = pattern_fields(answers.pattern)
    return ModelResult(metrics=metrics, fields=fields, figures=figures, captions=captions)
