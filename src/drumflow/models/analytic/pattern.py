"""The three-zone flow pattern of Naumenko (2017) ("000": "Modeling a flow pattern of the granular
fill in the cross section of a rotating chamber", Eastern-European Journal of Enterprise
Technologies, doi:10.15587/1729-4061.2017.110444), eqs 6-22 and the 30-step algorithm.

Zone I is the quasi-solid body that turns with the drum, zone II the non-free fall, zone III the
sliding layer. From the drum radius R, fill kappa, specific weight gamma, internal friction angle
phi, angular speed omega, the lifting angle alpha_l and one or more normal sections of the layer
(R03, h, alpha3), :func:`three_zone_pattern` returns

* beta (eq 13), alpha1 (eq 11), delta (eq 12), the surface pressure p (eq 10) and the band widths
  a, b (eqs 8-9) -- :mod:`.three_zone.bed`;
* the sliding line AB (eqs 6-7): both families of sliding lines from point A and the composed line
  of steps 9-13 -- :mod:`.three_zone.sliding_line`;
* each section's velocity profile V_x3(y3) (eqs 14-21) and the linear quasi-solid profile from V03
  to Vs along the radius below the section's base O3 (eq 22, step 28) -- :mod:`.three_zone.layer`;
* the free surface A-C-D (the stream AC of zone II, step 15) -- :mod:`.three_zone.free_surface`;
* the zones as polygons that tile the bed exactly, their areas and mass fractions --
  :mod:`.three_zone.zones`.

Where alpha_l or the sections are not given they are estimated (:mod:`.three_zone.estimates`) and
the output names them in ``FlowPattern.estimated_inputs``. Each module states its equations and the
reading chosen for each unclear formula of the OCR'd source (derivations in
docs/models/analytic-pattern.md).

Conventions: SI units, angles in radians. The drum axis is the z axis through the origin, gravity
points along -y, omega > 0 turns the drum counter-clockwise seen from +z, so the bed is carried up
on the +x side; point A, where the fill leaves the wall, lies on the +x side and the layer flows
towards -x. Naumenko's figures show the mirror image (drum turning clockwise); every construction is
stated in drumflow's convention.

This module is the public face: it re-exports the functions of the parts that callers use.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Mapping, Sequence

import numpy as np

from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.models.analytic.three_zone.bed import (
    band_widths,
    check_geometry,
    free_surface_tilt,
    pressure_tilt,
    relative_speed,
    solve_beta,
    surface_pressure,
)
from drumflow.models.analytic.three_zone.checks import deg, require_between, require_finite, require_positive
from drumflow.models.analytic.three_zone.estimates import (
    EstimatedInputs,
    estimate_inputs,
    estimate_lifting_angle,
    estimate_sections,
    heuristic_surface_estimate,
    max_mid_depth,
)
from drumflow.models.analytic.three_zone.free_surface import (
    STREAM_SPEED_FRACTION,
    FreeSurface,
    build_surface,
    stream_speed,
)
from drumflow.models.analytic.three_zone.layer import (
    LayerSection,
    SectionProfile,
    cubic_largest_real_root,
    layer_mean_velocity,
    layer_profile_constants,
    layer_velocity,
    section_profile,
    solve_w,
)
from drumflow.models.analytic.three_zone.polygons import close_ring, polygon_area
from drumflow.models.analytic.three_zone.sliding_line import (
    SlidingLineAB,
    sliding_line_ab,
    sliding_line_end,
    sliding_line_local,
)
from drumflow.models.analytic.three_zone.zones import (
    ZONE_NAMES,
    LayerCut,
    ZoneIICut,
    cut_layer,
    cut_zone_ii,
    layer_base_xy,
    section_positions,
    zone_areas,
    zone_polygons,
)

__all__ = [
    "ZONE_NAMES",
    "LayerSection",
    "SectionProfile",
    "EstimatedInputs",
    "FlowPattern",
    "STREAM_SPEED_FRACTION",
    "solve_beta",
    "relative_speed",
    "free_surface_tilt",
    "pressure_tilt",
    "surface_pressure",
    "band_widths",
    "sliding_line_end",
    "sliding_line_local",
    "layer_profile_constants",
    "cubic_largest_real_root",
    "solve_w",
    "layer_velocity",
    "layer_mean_velocity",
    "section_profile",
    "stream_speed",
    "heuristic_surface_estimate",
    "estimate_lifting_angle",
    "estimate_inputs",
    "three_zone_pattern",
    "polygon_area",
]


@dataclass(frozen=True)
class FlowPattern:
    """A complete three-zone flow pattern (000 Fig. 1 / Fig. 4a), in drumflow's frame.

    Angles in radians, lengths in m. Polygons are closed (N, 2) arrays (last vertex = first),
    traversed counter-clockwise; their wall parts are a polygon with a vertex every 0.5 deg.

    Attributes:
        radius_m, fill, specific_weight_n_m3, internal_friction_angle_rad, omega_rad_s, g: inputs.
        psi_omega: omega / sqrt(g/R).
        beta_rad: half central angle of the bed segment at rest (eq 13).
        alpha_l_rad: lifting angle (elevation of A).
        alpha1_rad: tilt of the free surface before sliding (eq 11), the x1 axis.
        delta_rad: tilt of the surface pressure to the normal of the rest surface (eq 12).
        p_pa: surface pressure of the centrifugal forces near S (eq 10).
        a_m, b_m: widths of the surface and submerged bands (eqs 8, 9).
        surface_angle_rad: angle of the straight free surface CD of the layer.
        surface_angle_source: "given", "sections" (mean alpha3) or "estimated".
        point_a_xy: A on the wall.
        points_xy: named points A, H, B, C, D, E, T (see docs) as (2,) arrays.
        sliding_frame: origin A and unit vectors e1 (x1) and e2 (y1) of eqs 6-7.
        sliding_line_xy: the composed sliding line A-H-B (steps 9-13), cut at the wall.
        sliding_line_local: the same in (x1, y1).
        zone_boundary_ab_xy: the part of AB from A to B that bounds zone II (with the closing
            normal to CD when AB ends inside the bed); (0, 2) when zone II is empty.
        sliding_families: {"upper", "lower"}: each family of eqs 6-7 from A over its whole
            monotone range, in drum coordinates, cut at the wall (the lower family usually leaves
            the drum at A, so it may be just the point A).
        sliding_families_local: the same families in (x1, y1), not cut.
        submerged_band_sign: "upper" or "lower", the family used below H.
        surface_band_reached: False when a >= b so the surface-band line cannot reach depth a.
        sections: the SectionProfile of every section.
        free_surface_xy: the free surface A-C-D (parabola AC of zone II, straight CD).
        layer_base_xy: the base of the sliding layer from C to E (BC and BE).
        bed_polygon_xy: the whole bed.
        zone_polygons: {"quasi_solid", "free_fall", "sliding_layer"} polygons; an empty zone is a
            (0, 2) array.
        zone_areas_m2: exact areas (circular wall), adding up to bed_area_m2.
        zone_mass_fractions: area fractions (one bulk density for the whole bed).
        bed_area_m2: kappa pi R^2.
        estimated_inputs: names of the inputs that were estimated (empty when all were given).
        notes: remarks on the construction (estimates, degenerate zones).
    """

    radius_m: float
    fill: float
    specific_weight_n_m3: float
    internal_friction_angle_rad: float
    omega_rad_s: float
    g: float
    psi_omega: float
    beta_rad: float
    alpha_l_rad: float
    alpha1_rad: float
    delta_rad: float
    p_pa: float
    a_m: float
    b_m: float
    surface_angle_rad: float
    surface_angle_source: str
    point_a_xy: np.ndarray
    points_xy: Mapping[str, np.ndarray]
    sliding_frame: Mapping[str, np.ndarray]
    sliding_line_xy: np.ndarray
    sliding_line_local: np.ndarray
    zone_boundary_ab_xy: np.ndarray
    sliding_families: Mapping[str, np.ndarray]
    sliding_families_local: Mapping[str, np.ndarray]
    submerged_band_sign: str
    surface_band_reached: bool
    sections: tuple[SectionProfile, ...]
    free_surface_xy: np.ndarray
    layer_base_xy: np.ndarray
    bed_polygon_xy: np.ndarray
    zone_polygons: Mapping[str, np.ndarray]
    zone_areas_m2: Mapping[str, float]
    zone_mass_fractions: Mapping[str, float]
    bed_area_m2: float
    estimated_inputs: tuple[str, ...]
    notes: tuple[str, ...] = field(default=())

    @property
    def is_estimated(self) -> bool:
        """True when any input (lifting angle, sections, surface angle, depth) was estimated."""
        return bool(self.estimated_inputs)

    def to_dict(self) -> dict:
        """JSON-safe metrics: SI units, angles in degrees (keys ending in ``deg``)."""
        sections = []
        for sp in self.sections:
            s = sp.section
            sections.append(
                {
                    "radius_m": float(s.radius_m),
                    "thickness_m": float(s.thickness_m),
                    "angle_deg": deg(s.angle_rad),
                    "side": s.side,
                    "position_m": float(sp.position_m),
                    "base_point_xy_m": [float(v) for v in sp.base_point_xy],
                    "mean_velocity_m_s": float(sp.mean_velocity_m_s),
                    "base_velocity_m_s": float(sp.base_velocity_m_s),
                    "surface_velocity_m_s": float(sp.surface_velocity_m_s),
                    "zero_velocity_height_m": float(sp.zero_velocity_height_m),
                    "w_m_s2": float(sp.w_m_s2),
                    "wall_speed_m_s": float(sp.wall_speed_m_s),
                }
            )
        out = {
            "model": "000 three-zone flow pattern",
            "radius_m": float(self.radius_m),
            "fill": float(self.fill),
            "omega_rad_s": float(self.omega_rad_s),
            "psi_omega": float(self.psi_omega),
            "internal_friction_angle_deg": deg(self.internal_friction_angle_rad),
            "beta_deg": deg(self.beta_rad),
            "lifting_angle_deg": deg(self.alpha_l_rad),
            "alpha1_deg": deg(self.alpha1_rad),
            "delta_deg": deg(self.delta_rad),
            "surface_pressure_pa": float(self.p_pa),
            "surface_band_width_m": float(self.a_m),
            "submerged_band_width_m": float(self.b_m),
            "angle_of_repose_deg": deg(self.surface_angle_rad),
            "surface_angle_source": self.surface_angle_source,
            "submerged_band_sign": self.submerged_band_sign,
            "surface_band_reached": bool(self.surface_band_reached),
            "points_xy_m": {k: [float(v[0]), float(v[1])] for k, v in self.points_xy.items()},
            "sections": sections,
            "zone_areas_m2": {k: float(v) for k, v in self.zone_areas_m2.items()},
            "zone_mass_fractions": {k: float(v) for k, v in self.zone_mass_fractions.items()},
            "bed_area_m2": float(self.bed_area_m2),
            "estimated_inputs": list(self.estimated_inputs),
            "notes": list(self.notes),
        }
        if self.sections:
            out["flowing_depth_m"] = float(max(sp.section.thickness_m for sp in self.sections))
            out["surface_velocity_max_m_s"] = float(
                max(sp.surface_velocity_m_s for sp in self.sections)
            )
        return out



# ----------------------------------------------------------------------------------------------
# the steps of three_zone_pattern
# ----------------------------------------------------------------------------------------------
@dataclass
class _Record:
    """The inputs estimated and the remarks on the construction, in the order they arise."""

    estimated: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class _Drum:
    """The checked inputs of one pattern, with beta (eq 13) and psi_omega (000 sec. 5)."""

    radius: float
    fill: float
    gamma: float
    phi: float
    omega: float
    g: float
    beta: float
    psi: float


def _checked_drum(
    radius_m, fill, specific_weight_n_m3, internal_friction_angle_rad, omega_rad_s, g, submerged_band_sign
) -> _Drum:
    """The inputs checked (ValueError naming the argument), beta (eq 13, step 5) and psi_omega."""
    R = require_positive("radius_m", radius_m)
    kappa = require_between("fill", fill, 0.0, 1.0)
    gamma = require_positive("specific_weight_n_m3", specific_weight_n_m3)
    phi = require_between("internal_friction_angle_rad", internal_friction_angle_rad, 0.0, 0.5 * math.pi)
    om = require_positive("omega_rad_s", omega_rad_s)
    gg = require_positive("g", g)
    if submerged_band_sign not in ("upper", "lower"):
        raise ValueError(f"submerged_band_sign={submerged_band_sign!r} must be 'upper' or 'lower'")
    beta = solve_beta(kappa)  # eq 13, step 5
    psi = om / math.sqrt(gg / R)
    return _Drum(R, kappa, gamma, phi, om, gg, beta, psi)


def _user_sections(sections) -> tuple[LayerSection, ...] | None:
    if sections is None:
        return None
    user_sections = tuple(_as_section(s, i) for i, s in enumerate(sections))
    if not user_sections:
        raise ValueError("sections=[] is empty; give at least one section or None to estimate")
    return user_sections


def _surface_angle(drum: _Drum, angle_of_repose_rad, user_sections, particle_diameter_m, rec: _Record):
    """(theta, its source, the heuristic (angle, depth) or None): the angle of the straight free
    surface CD, given, the mean alpha3 of the sections, or :func:`heuristic_surface_estimate`."""
    if angle_of_repose_rad is not None:
        theta = require_between("angle_of_repose_rad", angle_of_repose_rad, 0.0, 0.5 * math.pi)
        return theta, "given", None
    if user_sections is not None:
        return float(np.mean([s.angle_rad for s in user_sections])), "sections", None
    if particle_diameter_m is None:
        raise ValueError(
            "angle_of_repose_rad is None and no sections are given: supply angle_of_repose_rad "
            "(e.g. from the 001 scalings) or particle_diameter_m for the heuristic estimate"
        )
    heuristic = heuristic_surface_estimate(drum.radius, drum.fill, drum.phi, drum.omega, particle_diameter_m, drum.g)
    theta = heuristic[0]
    rec.estimated.append("angle_of_repose_rad")
    rec.notes.append(f"surface angle {deg(theta):.2f} deg from the heuristic phi + 12 deg tanh(psi/0.3)")
    return theta, "estimated", heuristic


@dataclass(frozen=True)
class _LiftedBed:
    """The bed lifted to A: alpha_l, alpha1 (eq 11), delta (eq 12), p (eq 10), a, b (eqs 8-9), and
    the surface angle theta (an estimated one lowered to alpha1 where it was steeper)."""

    alpha_l: float
    alpha1: float
    delta: float
    p: float
    a: float
    b: float
    theta: float


def _lifted_bed(drum: _Drum, lifting_angle_rad, theta: float, theta_source: str, rec: _Record) -> _LiftedBed:
    """Steps 3 and 5-8: the lifting angle (given or estimated), eqs 10-12 and the band widths."""
    kappa, beta = drum.fill, drum.beta
    if lifting_angle_rad is None:
        alpha_l = estimate_lifting_angle(kappa, theta, drum.psi)
        rec.estimated.append("lifting_angle_rad")
        rec.notes.append(f"lifting angle {deg(alpha_l):.2f} deg estimated (estimate_lifting_angle)")
    else:
        alpha_l = require_finite("lifting_angle_rad", lifting_angle_rad)
    alpha1 = free_surface_tilt(alpha_l, beta)  # eq 11, step 6
    delta = pressure_tilt(alpha_l, beta)  # eq 12, step 6
    if theta_source == "estimated" and alpha1 < theta:
        rec.notes.append(f"estimated surface angle lowered from {deg(theta):.2f} deg to alpha1")
        theta = alpha1
    check_geometry(drum.radius, kappa, beta, drum.phi, alpha_l, alpha1)

    p = surface_pressure(drum.gamma, drum.omega, drum.radius, beta, alpha_l, drum.g)  # eq 10, step 7
    a, b = band_widths(p, drum.gamma, alpha1, delta, drum.phi)  # eqs 8-9, step 8
    if not (p > 0.0 and a > 0.0 and b > 0.0):
        raise ValueError(
            f"eqs 8-10 give p={p!r} Pa, a={a!r} m, b={b!r} m for lifting_angle_rad={alpha_l!r} "
            f"({deg(alpha_l):.2f} deg), fill={kappa:g}; all must be positive: eq 10 needs "
            f"cos^2(delta) > cos^2(beta), i.e. |alpha_l/2 - beta| < min(beta, pi - beta) "
            f"(beta={deg(beta):.2f} deg)"
        )
    return _LiftedBed(alpha_l, alpha1, delta, p, a, b, theta)


def _layer_sections(
    drum: _Drum,
    sf: FreeSurface,
    theta: float,
    user_sections,
    flowing_depth_m,
    heuristic,
    particle_diameter_m,
    n_sections: int,
    rec: _Record,
) -> tuple[tuple[LayerSection, ...], float | None]:
    """Steps 18-19, 29: (the sections, the mid depth of the semi-elliptic layer or None). Given
    sections are used as they are; otherwise they are estimated on a semi-elliptic layer whose mid
    depth is ``flowing_depth_m`` or the heuristic one (capped at 0.6 of what the bed allows)."""
    if user_sections is not None:
        return user_sections, None
    if flowing_depth_m is None:
        if heuristic is None:
            if particle_diameter_m is None:
                raise ValueError(
                    "no sections and no flowing_depth_m: supply sections, flowing_depth_m or "
                    "particle_diameter_m for the heuristic estimate"
                )
            heuristic = heuristic_surface_estimate(
                drum.radius, drum.fill, drum.phi, drum.omega, particle_diameter_m, drum.g
            )
        depth = heuristic[1]
        rec.estimated.append("flowing_depth_m")
        rec.notes.append(f"mid-layer depth {depth:.4g} m from the heuristic 0.7 L (psi^2 d/R)^(1/4)")
        cap = 0.6 * max_mid_depth(sf, int(n_sections))
        if depth > cap:
            rec.notes.append(f"heuristic depth capped at {cap:.4g} m (0.6 of what the bed below CD allows)")
            depth = cap
    else:
        depth = require_positive("flowing_depth_m", flowing_depth_m)
    secs = estimate_sections(sf, depth, theta, int(n_sections))
    rec.estimated.append("sections")
    return secs, depth


def _section_profiles(drum: _Drum, sf: FreeSurface, secs, positions) -> tuple[SectionProfile, ...]:
    """Steps 20-28 for every section, with its base O3 at depth h below CD."""
    profiles = []
    for sec, s_i in zip(secs, positions):
        base = (sf.c + sec.thickness_m) * sf.n_in + s_i * sf.tau
        profiles.append(section_profile(sec, drum.radius, drum.omega, drum.phi, base_point_xy=base, position_m=s_i))
    return tuple(profiles)


def _assemble(
    drum: _Drum,
    bed: _LiftedBed,
    theta_source: str,
    submerged_band_sign: str,
    sf: FreeSurface,
    profiles: tuple[SectionProfile, ...],
    line: SlidingLineAB,
    layer: LayerCut,
    zone_ii: ZoneIICut,
    rec: _Record,
) -> FlowPattern:
    """Step 30: the zone areas and fractions, the named points and the FlowPattern."""
    areas = zone_areas(layer, zone_ii, drum.radius)
    total = sum(areas.values())
    points = {
        "A": sf.A.copy(),
        "H": line.point_h.copy(),
        "B": np.asarray(zone_ii.point_b, dtype=float),
        "C": sf.C.copy(),
        "D": sf.D.copy(),
        "E": np.asarray(layer.point_e, dtype=float),
    }
    return FlowPattern(
        radius_m=drum.radius,
        fill=drum.fill,
        specific_weight_n_m3=drum.gamma,
        internal_friction_angle_rad=drum.phi,
        omega_rad_s=drum.omega,
        g=drum.g,
        psi_omega=drum.psi,
        beta_rad=drum.beta,
        alpha_l_rad=bed.alpha_l,
        alpha1_rad=bed.alpha1,
        delta_rad=bed.delta,
        p_pa=bed.p,
        a_m=bed.a,
        b_m=bed.b,
        surface_angle_rad=bed.theta,
        surface_angle_source=theta_source,
        point_a_xy=sf.A.copy(),
        points_xy=points,
        sliding_frame={"origin": sf.A.copy(), "e1": line.e1, "e2": line.e2},
        sliding_line_xy=line.ab_xy,
        sliding_line_local=line.ab_local,
        zone_boundary_ab_xy=zone_ii.boundary_ab,
        sliding_families=line.families_xy,
        sliding_families_local=line.families_local,
        submerged_band_sign=submerged_band_sign,
        surface_band_reached=line.surface_band_reached,
        sections=profiles,
        free_surface_xy=np.vstack([sf.trajectory, sf.D[None, :]]),
        layer_base_xy=layer.layer_base_xy,
        bed_polygon_xy=close_ring(layer.bed_ring),
        zone_polygons=zone_polygons(layer, zone_ii),
        zone_areas_m2=areas,
        zone_mass_fractions={k_: v / total for k_, v in areas.items()},
        bed_area_m2=layer.bed_area_m2,
        estimated_inputs=tuple(rec.estimated),
        notes=tuple(rec.notes),
    )


# ----------------------------------------------------------------------------------------------
# the pattern
# ----------------------------------------------------------------------------------------------
def _as_section(obj, i) -> LayerSection:
    if isinstance(obj, LayerSection):
        sec = obj
    else:
        try:
            vals = tuple(obj)
        except TypeError:
            raise ValueError(f"sections[{i}]={obj!r} must be a LayerSection or (R03, h, alpha3)") from None
        if len(vals) not in (3, 4):
            raise ValueError(f"sections[{i}]={obj!r} must be a LayerSection or (R03, h, alpha3[, side])")
        sec = LayerSection(*vals)
    require_positive(f"sections[{i}].radius_m", sec.radius_m)
    require_positive(f"sections[{i}].thickness_m", sec.thickness_m)
    require_between(f"sections[{i}].angle_rad", sec.angle_rad, 0.0, 0.5 * math.pi)
    if sec.side not in ("upper", "lower"):
        raise ValueError(f"sections[{i}].side={sec.side!r} must be 'upper' or 'lower'")
    return sec



def three_zone_pattern(
    radius_m: float,
    fill: float,
    specific_weight_n_m3: float,
    internal_friction_angle_rad: float,
    omega_rad_s: float,
    lifting_angle_rad: float | None = None,
    sections: Sequence[LayerSection] | None = None,
    angle_of_repose_rad: float | None = None,
    flowing_depth_m: float | None = None,
    g: float = STANDARD_GRAVITY_M_S2,
    *,
    particle_diameter_m: float | None = None,
    n_sections: int = 3,
    submerged_band_sign: Literal["upper", "lower"] = "upper",
) -> FlowPattern:
    """The three-zone flow pattern of 000 (eqs 6-22, steps 1-30), in drumflow's frame.

    Args:
        radius_m: drum radius R.
        fill: kappa, bulk fill degree at rest, 0 < kappa < 1.
        specific_weight_n_m3: gamma = bulk density * g (N/m^3).
        internal_friction_angle_rad: phi.
        omega_rad_s: drum speed, > 0 (counter-clockwise).
        lifting_angle_rad: alpha_l (elevation of A); estimated when None.
        sections: normal layer sections (R03, h, alpha3); estimated when None.
        angle_of_repose_rad: angle of the straight free surface CD; when None, the mean alpha3 of
            the given sections, else :func:`heuristic_surface_estimate`.
        flowing_depth_m: mid-layer thickness for estimated sections; when None and no sections
            are given, :func:`heuristic_surface_estimate` (needs particle_diameter_m).
        g: gravitational acceleration (m/s2).
        particle_diameter_m: only for the heuristic estimate.
        n_sections: number of estimated sections.
        submerged_band_sign: family of eqs 6-7 below H: "upper" (default, spans exactly
            a <= y1 <= a + b) or "lower" (the literal "opposite family" of step 11).

    Construction of what 000 takes from photographs (docs/models/analytic-pattern.md):

    * free surface A-C-D: the parabola AC of a stream leaving A horizontally with a quarter of the
      wall's horizontal speed there (:func:`stream_speed`, step 15) and falling under gravity until
      it lands at C on the straight surface CD at the surface angle; CD is lowered until the bed
      area is kappa pi R^2 exactly;
    * zone III: the band between CD and the layer base, whose depth below CD is interpolated
      through the sections (piecewise linear, zero at C and D) or, for estimated sections, a
      semi-ellipse, and kept above 0.995 of the bed depth below CD, so the base ends at D (= E);
    * zone II: the part of the remaining bed above the sliding line AB, from A to where AB first
      meets the layer base, the free surface or the wall (B); if AB ends inside the bed, it is closed
      along the normal to CD from its end up to the layer base or free surface; zone II is empty
      when AB leaves A outside the bed (below a steep stream AC) or inside the layer;
    * zone I: the rest. The three zones tile the bed exactly; areas are exact for the circular wall.
    """
    drum = _checked_drum(
        radius_m, fill, specific_weight_n_m3, internal_friction_angle_rad, omega_rad_s, g, submerged_band_sign
    )
    rec = _Record()
    user_sections = _user_sections(sections)
    theta, theta_source, heuristic = _surface_angle(drum, angle_of_repose_rad, user_sections, particle_diameter_m, rec)
    bed = _lifted_bed(drum, lifting_angle_rad, theta, theta_source, rec)
    theta = bed.theta
    # free surface and bed (steps 4, 15-17 constructed)
    v_stream = stream_speed(drum.omega, drum.radius, bed.alpha_l, drum.g)
    sf = build_surface(drum.radius, drum.beta, theta, bed.alpha_l, v_stream, drum.g)
    secs, semi_ellipse_depth = _layer_sections(
        drum, sf, theta, user_sections, flowing_depth_m, heuristic, particle_diameter_m, n_sections, rec
    )
    positions = section_positions(sf, secs, drum.radius)
    profiles = _section_profiles(drum, sf, secs, positions)
    layer = cut_layer(sf, layer_base_xy(sf, secs, positions, semi_ellipse_depth, drum.radius), drum.radius)
    line = sliding_line_ab(sf.A, bed.alpha1, drum.phi, bed.a, bed.b, drum.radius, submerged_band_sign)  # steps 9-13
    if line.note:
        rec.notes.append(line.note)
    zone_ii = cut_zone_ii(layer, line, sf, drum.radius)
    rec.notes.extend(zone_ii.notes)
    return _assemble(drum, bed, theta_source, submerged_band_sign, sf, profiles, line, layer, zone_ii, rec)
