"""The three-zone flow pattern of seed 000 (Naumenko 2017), eqs 6-22 and the 30-step algorithm.

Zone I is the quasi-solid body that turns with the drum, zone II the non-free fall, zone III the
sliding layer. From the drum radius R, fill kappa, specific weight gamma, internal friction angle
phi, angular speed omega, the lifting angle alpha_l and one or more normal sections of the layer
(R03, h, alpha3), :func:`three_zone_pattern` returns

* beta (eq 13), alpha1 (eq 11), delta (eq 12), the surface pressure p (eq 10) and the band widths
  a, b (eqs 8-9);
* the sliding line AB (eqs 6-7): both families of sliding lines from point A and the composed line
  of steps 9-13;
* each section's velocity profile V_x3(y3) (eqs 14-21) and the linear quasi-solid profile from V03
  to Vs along the radius below the section's base O3 (eq 22, step 28);
* the zones as polygons that tile the bed exactly, their areas and mass fractions.

Where alpha_l or the sections are not given they are estimated (:func:`estimate_inputs`) and the
output names them in ``FlowPattern.estimated_inputs``.

Conventions (SPEC.md): SI units, angles in radians. The drum axis is the z axis through the origin,
gravity points along -y, omega > 0 turns the drum counter-clockwise seen from +z, so the bed is
carried up on the +x side; point A, where the fill leaves the wall, lies on the +x side and the
layer flows towards -x. Naumenko's figures show the mirror image (drum turning clockwise); every
construction below is stated in drumflow's convention.

Interpretations of the OCR'd source (details and derivations in docs/models.md):

* alpha_l is the elevation of A above the horizontal through the drum axis. At rest the upper end
  of the bed surface sits at elevation beta - pi/2, so eq 11, alpha1 = alpha_l - beta + pi/2, is the
  tilt of the bed segment rotated rigidly until its upper end reaches A ("free surface before
  sliding"); it is the x1 axis of eqs 6-7.
* eq 10 is printed correctly: p = rho omega^2 (R^2 - r_S^2)/2 with rho = gamma/g and
  r_S = R cos(beta)/cos(delta), the distance from the axis of the point S of the rest surface whose
  radius makes the angle delta of eq 12 with the surface normal. p > 0 needs 0 < alpha_l < 4 beta.
* eq 9: the ``sin alpha`` of the denominator is sin(alpha1).
* eq 7 is printed correctly: it is the integral of
  dx1/dOmega = 2 b sin(alpha1) sin(alpha1 - phi) (+-cos(phi) + sin(2 Omega + alpha1)) / den^2,
  den = sin(alpha1) -+ sin(phi) sin(2 Omega + alpha1), the same prefactor as dy1/dOmega from eq 6.
  The arctan is evaluated on its continuous branch (atan2 form).
* eqs 14-19: profile (14) is a signed square root, V = sign(A) sqrt|A| with
  A = k W y3 - V03^2, k = 2 sin(alpha3) cos(phi)/(1 - sin(phi)); W is the largest real root of the
  cubic obtained from "mean of (14) over 0..h equals V_x3a" (eq 20), which gives eqs 17-19 with
  d = k h and c = -2/(3 d); in eq 15 the -q/3 stands outside both cube roots.
* Sliding-line families: with the upper sign, eq 6 runs from y1 = 0 to exactly y1 = b (where the
  line turns parallel to x1, at Omega = pi/4 - phi/2); with the lower sign only to
  b sin(alpha1 - phi)/sin(alpha1 + phi) < b, and it runs back towards the wall: it leaves A at the
  angle atan2(1 + sin phi, sin alpha1 - cos phi) (about 85-100 deg) to x1, more than the angle beta
  between x1 and the wall, so it leaves the drum at A unless the fill is about one half or more.
  So the surface band (step 9, 0 <= y1 <= a) is the
  upper-sign line from A, and by default the submerged band (step 11, a <= y1 <= a + b) is the
  upper-sign expression restarted at H (the only one that spans exactly the band width b); the
  literal "opposite family" reading (lower sign from H) is available with
  ``submerged_band_sign="lower"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Mapping, Sequence

import numpy as np
from scipy.optimize import brentq
from drumflow.models.analytic.scaling import segment_half_angle_rad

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

#: Zone keys, in the order of 000: I quasi-solid, II non-free fall, III sliding layer.
ZONE_NAMES = ("quasi_solid", "free_fall", "sliding_layer")

_ARC_STEP_RAD = math.radians(0.5)  # vertex spacing of the wall in the zone polygons
_N_STREAM = 41  # points of the free surface AC of zone II
_N_BASE = 121  # points of the layer base
_N_SLIDE = 161  # points of each section of the sliding line
_N_PROFILE = 65  # points of each velocity profile
#: The layer base is kept above this fraction of the bed depth below CD (so it ends at D).
_LAYER_ROOM_FRACTION = 0.995
#: Fraction of the horizontal wall speed at A kept by the stream AC of zone II (drumflow's choice).
STREAM_SPEED_FRACTION = 0.25


# ----------------------------------------------------------------------------------------------
# validation helpers
# ----------------------------------------------------------------------------------------------
def _finite(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} is not a number; a finite real number is required") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}={value!r} is not finite; a finite real number is required")
    return v


def _positive(name: str, value: float) -> float:
    v = _finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name}={value!r} must be > 0")
    return v


def _open_interval(name: str, value: float, lo: float, hi: float, unit: str = "") -> float:
    v = _finite(name, value)
    if not lo < v < hi:
        raise ValueError(f"{name}={value!r} must lie strictly between {lo:g} and {hi:g}{unit}")
    return v


def _deg(x: float) -> float:
    return math.degrees(x)


# ----------------------------------------------------------------------------------------------
# data classes
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LayerSection:
    """One normal section of the sliding layer (000 steps 18-19).

    Attributes:
        radius_m: R03, distance of the section's base O3 (on the layer base BE) from the drum axis.
        thickness_m: h, layer thickness in the section (from O3 to the free surface).
        angle_rad: alpha3, inclination of the layer base at O3 to the horizontal (0 < alpha3 < pi/2).
        side: where O3 lies along the layer: "upper" (towards A, +x, the paper's "upper cross
            sections") or "lower" of the foot of the perpendicular from the drum axis to the free
            surface. Only used to place the section in the drawing and in the layer geometry.
    """

    radius_m: float
    thickness_m: float
    angle_rad: float
    side: Literal["upper", "lower"] = "upper"


@dataclass(frozen=True)
class SectionProfile:
    """Velocities in one normal section of the layer and in the radial section below it.

    Velocities along the layer are positive down the slope (the flow direction x3).

    Attributes:
        section: the input section (R03, h, alpha3).
        y3_m: heights above the base O3, 0..h, with the zero-velocity height inserted.
        velocity_m_s: V_x3(y3) of eq 14, signed square root.
        mean_velocity_m_s: V_x3a of eq 20, omega (R^2 - R03^2)/(2 h).
        profile_mean_m_s: the mean of eq 14 over 0..h, analytically; equals V_x3a.
        base_velocity_m_s: V_x3(0) = -V03: the base moves up with the quasi-solid body.
        surface_velocity_m_s: V_x3(h) = V_x3max (step 25).
        zero_velocity_height_m: y* = V03^2/(k W), where V_x3 changes sign.
        w_m_s2: W of eq 15 ("conditional total vertical acceleration").
        k: 2 sin(alpha3) cos(phi)/(1 - sin(phi)) of eq 14.
        cubic: q, m, L, f of eqs 16-19 and d, c.
        base_speed_m_s: V03 = omega R03 (eq 21).
        wall_speed_m_s: Vs = omega R (eq 22).
        quasi_solid_r_m, quasi_solid_velocity_m_s: the linear profile from V03 at R03 to Vs at R
            along the radius through O3 (step 28); the velocity is tangential (counter-clockwise).
        base_point_xy: O3.
        surface_point_xy: O3 + h * normal_direction.
        flow_direction: unit vector x3 (down the layer base, inclined at alpha3).
        normal_direction: unit vector y3 (from O3 towards the free surface).
        radial_direction: unit vector from the axis through O3 (towards the wall).
        tangential_direction: unit vector of the quasi-solid velocity at O3 (counter-clockwise).
        position_m: coordinate of O3 along the free surface (see FlowPattern.surface_frame).
    """

    section: LayerSection
    y3_m: np.ndarray
    velocity_m_s: np.ndarray
    mean_velocity_m_s: float
    profile_mean_m_s: float
    base_velocity_m_s: float
    surface_velocity_m_s: float
    zero_velocity_height_m: float
    w_m_s2: float
    k: float
    cubic: Mapping[str, float]
    base_speed_m_s: float
    wall_speed_m_s: float
    quasi_solid_r_m: np.ndarray
    quasi_solid_velocity_m_s: np.ndarray
    base_point_xy: np.ndarray
    surface_point_xy: np.ndarray
    flow_direction: np.ndarray
    normal_direction: np.ndarray
    radial_direction: np.ndarray
    tangential_direction: np.ndarray
    position_m: float

    @property
    def layer_flux_m2_s(self) -> float:
        """Volume flux per unit drum length through the section, int_0^h V_x3 dy3 (= V_x3a h)."""
        return self.profile_mean_m_s * self.section.thickness_m

    @property
    def quasi_solid_flux_m2_s(self) -> float:
        """int_{R03}^{R} omega r dr of the linear quasi-solid profile (trapezoidal rule, exact)."""
        r, v = self.quasi_solid_r_m, self.quasi_solid_velocity_m_s
        return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(r)))


@dataclass(frozen=True)
class EstimatedInputs:
    """Estimated lifting angle and layer sections (000 steps 3 and 19 without a photograph).

    Attributes:
        lifting_angle_rad: alpha_l.
        sections: estimated normal sections, ordered from A down the layer.
        surface_angle_rad: the free-surface angle used (the dynamic angle of repose).
        flowing_depth_m: the mid-layer thickness used.
        estimated: always True; the values are estimates, not measurements.
        notes: how each value was obtained.
    """

    lifting_angle_rad: float
    sections: tuple[LayerSection, ...]
    surface_angle_rad: float
    flowing_depth_m: float
    estimated: bool = True
    notes: tuple[str, ...] = ()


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
        """JSON-safe metrics: SI units, angles in degrees (keys ending in ``_deg``)."""
        sections = []
        for sp in self.sections:
            s = sp.section
            sections.append(
                {
                    "radius_m": float(s.radius_m),
                    "thickness_m": float(s.thickness_m),
                    "angle_deg": _deg(s.angle_rad),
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
            "internal_friction_angle_deg": _deg(self.internal_friction_angle_rad),
            "beta_deg": _deg(self.beta_rad),
            "lifting_angle_deg": _deg(self.alpha_l_rad),
            "alpha1_deg": _deg(self.alpha1_rad),
            "delta_deg": _deg(self.delta_rad),
            "surface_pressure_pa": float(self.p_pa),
            "surface_band_width_m": float(self.a_m),
            "submerged_band_width_m": float(self.b_m),
            "angle_of_repose_deg": _deg(self.surface_angle_rad),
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
# eqs 10-13
# ----------------------------------------------------------------------------------------------
def solve_beta(fill: float) -> float:
    """Half central angle beta of the bed segment at rest (000 eq 13).

    2 beta - sin(2 beta) = 2 pi kappa: the segment of half-angle beta has area
    R^2 (2 beta - sin 2 beta)/2 = kappa pi R^2. The left side grows monotonically on [0, pi]
    (derivative 4 sin^2 beta); the root is :func:`drumflow.models.analytic.scaling.segment_half_angle_rad`
    (Newton, shared with the regime and scaling models); beta -> 0 as kappa -> 0, beta = pi/2 at kappa = 1/2, beta -> pi as kappa -> 1.
    """
    kappa = _open_interval("fill", fill, 0.0, 1.0)
    return float(segment_half_angle_rad(kappa))


def relative_speed(omega_rad_s: float, radius_m: float, g: float = 9.81) -> float:
    """Relative rotation velocity psi_omega = omega / sqrt(g/R) (000 sec. 5)."""
    return _finite("omega_rad_s", omega_rad_s) / math.sqrt(_positive("g", g) / _positive("radius_m", radius_m))


def free_surface_tilt(lifting_angle_rad: float, beta_rad: float) -> float:
    """alpha1 = alpha_l - beta + pi/2 (000 eq 11): tilt to the horizontal of the free surface of the
    bed segment turned rigidly until its upper end reaches A at elevation alpha_l (at rest that end
    sits at elevation beta - pi/2, so alpha1 = 0 there)."""
    return lifting_angle_rad - beta_rad + 0.5 * math.pi


def pressure_tilt(lifting_angle_rad: float, beta_rad: float) -> float:
    """delta = alpha_l/2 - beta (000 eq 12): tilt of the reduced surface pressure to the normal of
    the rest surface."""
    return 0.5 * lifting_angle_rad - beta_rad


def surface_pressure(
    specific_weight_n_m3: float,
    omega_rad_s: float,
    radius_m: float,
    beta_rad: float,
    lifting_angle_rad: float,
    g: float = 9.81,
) -> float:
    """Reduced surface pressure p of the centrifugal forces near S (000 eq 10), Pa.

    p = gamma omega^2 R^2 / (2 g) {1 - cos^2 beta / cos^2(beta - alpha_l/2)}: with rho = gamma/g it is
    the centrifugal pressure rho omega^2 (R^2 - r_S^2)/2 of a rigidly turning fill at the point S of
    the rest surface whose radius makes the angle delta (eq 12) with the surface normal,
    r_S = R cos(beta)/cos(delta). Positive only for cos^2(delta) > cos^2(beta); the caller checks.
    """
    ratio = math.cos(beta_rad) ** 2 / math.cos(beta_rad - 0.5 * lifting_angle_rad) ** 2
    return specific_weight_n_m3 * omega_rad_s**2 * radius_m**2 / (2.0 * g) * (1.0 - ratio)


def band_widths(
    p_pa: float,
    specific_weight_n_m3: float,
    alpha1_rad: float,
    delta_rad: float,
    internal_friction_angle_rad: float,
) -> tuple[float, float]:
    """Widths (m) of the surface band a (000 eq 8) and the submerged band b (000 eq 9).

    a = -p sin(delta) / (gamma sin alpha1);
    b = p sin(phi) sin(alpha1 - delta) / (gamma sin(alpha1) sin(alpha1 - phi)).
    The ``sin alpha`` printed in the denominator of eq 9 is read as sin(alpha1) (SPEC.md trap).
    gamma is a specific weight (N/m^3), so p/gamma and a, b are lengths.
    """
    phi = internal_friction_angle_rad
    s1 = math.sin(alpha1_rad)
    a = -p_pa * math.sin(delta_rad) / (specific_weight_n_m3 * s1)
    b = p_pa * math.sin(phi) * math.sin(alpha1_rad - delta_rad) / (specific_weight_n_m3 * s1 * math.sin(alpha1_rad - phi))
    return a, b


# ----------------------------------------------------------------------------------------------
# eqs 6-7: sliding lines
# ----------------------------------------------------------------------------------------------
def _sign_value(sign: str | int) -> int:
    if sign in ("upper", "+", 1, +1):
        return 1
    if sign in ("lower", "-", -1):
        return -1
    raise ValueError(f"sign={sign!r} must be 'upper' or 'lower'")


def sliding_line_end(sign: str | int, internal_friction_angle_rad: float) -> float:
    """Omega at which a family of eq 6 reaches its deepest point: pi/4 -+ phi/2."""
    return 0.25 * math.pi - _sign_value(sign) * 0.5 * internal_friction_angle_rad


def sliding_line_local(
    sign: str | int,
    alpha1_rad: float,
    internal_friction_angle_rad: float,
    width_m: float,
    omega_param: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates (x1, y1) of a sliding line (000 eqs 6, 7); upper sign = "upper" family.

    Frame 0x1y1: origin at the start of the line (A, or H for the submerged band), x1 along the
    free surface before sliding (tilt alpha1) pointing down the slope, y1 normal to it into the bed.
    Omega is the angle between sigma_max and x1 (the curve parameter); with s = +1 (upper) or -1:

    y1 = b sin(alpha1-phi) sin(2 Omega) / (sin alpha1 - s sin phi sin(2 Omega + alpha1))       (eq 6)
    x1 = 2 b sin(alpha1) sin(alpha1-phi)/(sin^2 alpha1 - sin^2 phi) * {F(Omega) - F(0)}        (eq 7)
    F  = [-cos phi sin phi - sin alpha1] cos(2 Omega + alpha1) / (2 den)
         + s [cos phi sin alpha1 + sin phi]/sqrt(sin^2 alpha1 - sin^2 phi)
           * arctan[(sin alpha1 tan(Omega + alpha1/2) - s sin phi)/sqrt(sin^2 alpha1 - sin^2 phi)]

    ([+-cos phi (-+ sin phi) - sin alpha1] = -cos phi sin phi - sin alpha1 for both signs.) The
    arctan is taken on its continuous branch, atan2(sin alpha1 sin v - s sin phi cos v,
    sqrt(.) cos v) with v = Omega + alpha1/2, so the line has no jump where v passes pi/2.
    Requires alpha1 > phi (the square root) and alpha1 < pi.
    """
    s = _sign_value(sign)
    phi = internal_friction_angle_rad
    a1 = alpha1_rad
    if not (phi < a1 < math.pi):
        raise ValueError(
            f"alpha1={_deg(a1):.3f} deg must exceed the internal friction angle "
            f"phi={_deg(phi):.3f} deg (and stay below 180 deg) for eqs 6-7"
        )
    om = np.asarray(omega_param, dtype=float)
    A = math.sin(a1)
    B = -s * math.sin(phi)
    D = A * A - B * B
    sq = math.sqrt(D)
    u = 2.0 * om + a1
    den = A + B * np.sin(u)
    y1 = width_m * math.sin(a1 - phi) * np.sin(2.0 * om) / den
    X = -math.sin(phi) * math.cos(phi) - A
    Y = s * (math.cos(phi) * A + math.sin(phi))

    def branch(uu):
        v = 0.5 * uu
        return np.arctan2(A * np.sin(v) + B * np.cos(v), sq * np.cos(v))

    den0 = A + B * A
    pref = 2.0 * width_m * A * math.sin(a1 - phi) / D
    x1 = pref * (
        X * np.cos(u) / (2.0 * den)
        + Y / sq * branch(u)
        - X * math.cos(a1) / (2.0 * den0)
        - Y / sq * branch(np.float64(a1))
    )
    return x1, y1


def _omega_grid(end: float, n: int) -> np.ndarray:
    # clustered towards the end, where the line turns parallel to x1 and x1 grows fastest
    xi = np.linspace(0.0, 1.0, n)
    return end * np.sin(0.5 * math.pi * xi)


def _omega_at_depth(s: int, alpha1: float, phi: float, width: float, depth: float) -> float:
    """Omega in [0, pi/4 - s phi/2] where eq 6 reaches y1 = depth (monotone there)."""
    end = sliding_line_end(s, phi)

    def f(om):
        return float(sliding_line_local(s, alpha1, phi, width, np.array([om]))[1][0]) - depth

    return float(brentq(f, 0.0, end, xtol=1e-14, rtol=1e-14))


# ----------------------------------------------------------------------------------------------
# eqs 14-22: velocity profiles
# ----------------------------------------------------------------------------------------------
def layer_profile_constants(
    section_angle_rad: float, internal_friction_angle_rad: float, thickness_m: float
) -> tuple[float, float, float]:
    """k = 2 sin(alpha3) cos(phi)/(1 - sin phi) of eq 14, d = k h and c = -2/(3 d) of eqs 17-19."""
    phi = internal_friction_angle_rad
    k = 2.0 * math.sin(section_angle_rad) * math.cos(phi) / (1.0 - math.sin(phi))
    d = k * thickness_m
    return k, d, -2.0 / (3.0 * d)


def cubic_largest_real_root(q: float, m: float, n: float) -> tuple[float, float, float]:
    """Largest real root of W^3 + q W^2 + m W + n = 0 by Cardano's formula (000 eqs 15-17).

    L = 2 (q/3)^3 - q m/3 + n, f = (-q^2/9 + m/3)^3 + (L/2)^2;
    f >= 0: W = cbrt(-L/2 + sqrt f) + cbrt(-L/2 - sqrt f) - q/3 (one real root, or a double root);
    f < 0: three real roots, W = 2 sqrt(-P/3) cos(acos((-L/2)/(-P/3)^{3/2})/3) - q/3, P = m - q^2/3.
    Returns (W, L, f).
    """
    L = 2.0 * (q / 3.0) ** 3 - q * m / 3.0 + n  # eq 17
    P = m - q * q / 3.0
    f = (-(q * q) / 9.0 + m / 3.0) ** 3 + (L / 2.0) ** 2  # eq 16
    if f >= 0.0:
        sf = math.sqrt(f)
        w = float(np.cbrt(-L / 2.0 + sf) + np.cbrt(-L / 2.0 - sf)) - q / 3.0  # eq 15
    else:
        r = math.sqrt(-P / 3.0)
        arg = max(-1.0, min(1.0, (-L / 2.0) / r**3))
        w = 2.0 * r * math.cos(math.acos(arg) / 3.0) - q / 3.0
    return w, L, f


def solve_w(base_speed_m_s: float, mean_velocity_m_s: float, d_m: float) -> tuple[float, dict]:
    """W of eq 15, the real root of the cubic of eqs 16-19 that fits the un-squared mean condition.

    The mean of profile (14) over 0..h, (2/(3 Z)) [(Z - V03^2)^{3/2} - V03^3] with Z = k W h = d W,
    must equal V_x3a (eq 20). Squaring (Z - V03^2)^{3/2} = 1.5 V_x3a Z + V03^3 gives
    W^3 + q W^2 + m W + n = 0 with

      q = -(1/d^3)(V_x3a^2/c^2 + 3 d^2 V03^2),  m = (1/d^3)(2 (V_x3a/c)|V03^3| + 3 d V03^4),
      n = -2 V03^6/d^3,  c = -2/(3 d)                                              (eqs 17-19)

    and Cardano's formula (eqs 15-16): L = 2(q/3)^3 - q m/3 + n, f = (-q^2/9 + m/3)^3 + (L/2)^2,
    W = cbrt(-L/2 + sqrt f) + cbrt(-L/2 - sqrt f) - q/3 (the -q/3 outside both cube roots). When
    f < 0 (three real roots) the trigonometric form gives the largest root (for V03 > 0 and
    V_x3a > 0 f came out positive in every case tried; f = 0 at V03 = 0). On Z > V03^2 the cubic
    has the sign of the un-squared condition, which is convex there, so exactly one root lies above
    V03^2/d and it is the largest real root: the physical W. Up to three Newton steps on the
    un-squared condition remove the rounding of the closed form.

    Returns (W, {"q", "m", "L", "f", "d", "c"}).
    """
    v = float(base_speed_m_s)
    U = float(mean_velocity_m_s)
    d = float(d_m)
    if not (v >= 0.0 and U > 0.0 and d > 0.0):
        raise ValueError(
            f"solve_w needs V03 >= 0, V_x3a > 0 and d > 0; got V03={v!r}, V_x3a={U!r}, d={d!r}"
        )
    c = -2.0 / (3.0 * d)
    q = -(1.0 / d**3) * (U**2 / c**2 + 3.0 * d**2 * v**2)  # eq 18
    m = (1.0 / d**3) * (2.0 * (U / c) * abs(v**3) + 3.0 * d * v**4)  # eq 19
    n = -2.0 * v**6 / d**3
    w, L, f = cubic_largest_real_root(q, m, n)
    # polish on the un-squared mean condition g(Z) = (Z - v^2)^{3/2} - 1.5 U Z - v^3 (convex)
    z = d * w
    for _ in range(3):
        e = z - v * v
        if e <= 0.0:
            break
        gz = e**1.5 - 1.5 * U * z - v**3
        dg = 1.5 * math.sqrt(e) - 1.5 * U
        if dg <= 0.0:
            break
        z_new = z - gz / dg
        if not z_new > v * v:
            break
        z = z_new
    w = z / d
    if not d * w > v * v:
        raise ValueError(
            f"no physical root of the eq 15-19 cubic (Z = d W = {d * w!r} <= V03^2 = {v * v!r})"
        )
    return w, {"q": q, "m": m, "L": L, "f": f, "d": d, "c": c}


def layer_velocity(y3_m, w_m_s2: float, k: float, base_speed_m_s: float) -> np.ndarray:
    """V_x3(y3) of eq 14 as a signed square root: sign(A) sqrt|A|, A = k W y3 - V03^2.

    V_x3 <= 0 where A <= 0 (near the base, moving up with the drum) and >= 0 above; V_x3(0) = -V03.
    """
    A = k * w_m_s2 * np.asarray(y3_m, dtype=float) - base_speed_m_s**2
    return np.sign(A) * np.sqrt(np.abs(A))


def layer_mean_velocity(w_m_s2: float, k: float, base_speed_m_s: float, thickness_m: float) -> float:
    """Mean of eq 14 over 0..h: (2/(3 k W h)) [(k W h - V03^2)^{3/2} - V03^3] (needs k W h >= V03^2)."""
    z = k * w_m_s2 * thickness_m
    e = z - base_speed_m_s**2
    if e < 0.0:
        raise ValueError(f"k W h = {z!r} < V03^2: the profile never turns down the slope")
    return 2.0 / (3.0 * z) * (e**1.5 - base_speed_m_s**3)


def section_profile(
    section: LayerSection,
    radius_m: float,
    omega_rad_s: float,
    internal_friction_angle_rad: float,
    base_point_xy: np.ndarray | None = None,
    position_m: float = float("nan"),
) -> SectionProfile:
    """Steps 20-28 for one section: V03 (eq 21), V_x3a (eq 20), W (eqs 15-19), V_x3(y3) (eq 14),
    Vs (eq 22) and the linear quasi-solid profile from V03 at R03 to Vs at R (step 28).

    base_point_xy places the section (O3); without it O3 is put at radius R03 straight below the
    axis (only the drawing directions depend on it).
    """
    R = radius_m
    r03 = section.radius_m
    h = section.thickness_m
    a3 = section.angle_rad
    phi = internal_friction_angle_rad
    omega = omega_rad_s
    v03 = omega * r03  # eq 21
    vmean = omega * (R * R - r03 * r03) / (2.0 * h)  # eq 20
    vs = omega * R  # eq 22
    k, d, _c = layer_profile_constants(a3, phi, h)
    w, cubic = solve_w(v03, vmean, d)
    y_star = v03 * v03 / (k * w)
    y3 = np.linspace(0.0, h, _N_PROFILE)
    if 0.0 < y_star < h:
        y3 = np.sort(np.append(y3, y_star))
    vel = layer_velocity(y3, w, k, v03)
    if 0.0 < y_star < h:
        vel[np.searchsorted(y3, y_star)] = 0.0
    pmean = layer_mean_velocity(w, k, v03, h)
    if base_point_xy is None:
        base = np.array([0.0, -r03])
    else:
        base = np.asarray(base_point_xy, dtype=float).copy()
    radial = base / np.hypot(*base)
    tangential = np.array([-radial[1], radial[0]])
    flow = np.array([-math.cos(a3), -math.sin(a3)])
    normal = np.array([-math.sin(a3), math.cos(a3)])
    r_qs = np.linspace(r03, R, 33)
    v_qs = v03 + (vs - v03) * (r_qs - r03) / (R - r03)  # linear, equal to omega r
    return SectionProfile(
        section=section,
        y3_m=y3,
        velocity_m_s=vel,
        mean_velocity_m_s=vmean,
        profile_mean_m_s=pmean,
        base_velocity_m_s=float(layer_velocity(0.0, w, k, v03)),
        surface_velocity_m_s=float(layer_velocity(h, w, k, v03)),
        zero_velocity_height_m=y_star,
        w_m_s2=w,
        k=k,
        cubic=cubic,
        base_speed_m_s=v03,
        wall_speed_m_s=vs,
        quasi_solid_r_m=r_qs,
        quasi_solid_velocity_m_s=v_qs,
        base_point_xy=base,
        surface_point_xy=base + h * normal,
        flow_direction=flow,
        normal_direction=normal,
        radial_direction=radial,
        tangential_direction=tangential,
        position_m=float(position_m),
    )


# ----------------------------------------------------------------------------------------------
# polygons
# ----------------------------------------------------------------------------------------------
def polygon_area(xy: np.ndarray) -> float:
    """Signed shoelace area of a polygon (N, 2); counter-clockwise is positive. A repeated last
    vertex is harmless."""
    xy = np.asarray(xy, dtype=float)
    if len(xy) < 3:
        return 0.0
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _ring_area(ring: np.ndarray, arc: np.ndarray, radius: float) -> float:
    """Exact area of a ring whose flagged edges follow the wall circle counter-clockwise:
    shoelace plus the circular segment R^2 (t - sin t)/2 between each wall edge and its chord."""
    area = polygon_area(ring)
    if np.any(arc):
        p = ring[arc]
        q = np.roll(ring, -1, axis=0)[arc]
        t = np.arctan2(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0], np.sum(p * q, axis=1))
        area += 0.5 * radius * radius * float(np.sum(t - np.sin(t)))
    return area


def _point_in_ring(pt: np.ndarray, ring: np.ndarray) -> bool:
    x, y = float(pt[0]), float(pt[1])
    xi, yi = ring[:, 0], ring[:, 1]
    xj, yj = np.roll(xi, -1), np.roll(yi, -1)
    cond = (yi > y) != (yj > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = xi + (y - yi) * (xj - xi) / (yj - yi)
    return bool(np.count_nonzero(cond & (x < xc)) % 2 == 1)


def _first_hit(path: np.ndarray, ring: np.ndarray, skip_start: bool = True):
    """First crossing of a polyline with a ring's edges: (segment k, t, edge i, u, point) or None."""
    p = path[:-1]
    r = path[1:] - p
    q = ring
    sv = np.roll(ring, -1, axis=0) - ring
    qp = q[None, :, :] - p[:, None, :]
    den = r[:, None, 0] * sv[None, :, 1] - r[:, None, 1] * sv[None, :, 0]
    scale = np.hypot(r[:, 0], r[:, 1])[:, None] * np.hypot(sv[:, 0], sv[:, 1])[None, :]
    good = np.abs(den) > 1e-13 * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * sv[None, :, 1] - qp[..., 1] * sv[None, :, 0]) / den
        u = (qp[..., 0] * r[:, None, 1] - qp[..., 1] * r[:, None, 0]) / den
    eps = 1e-12
    ok = good & (t >= -eps) & (t <= 1 + eps) & (u >= -eps) & (u <= 1 + eps)
    if skip_start:
        ok[0] &= t[0] > 1e-9
    if not np.any(ok):
        return None
    key = np.where(ok, np.arange(len(p))[:, None] + np.clip(t, 0.0, 1.0), np.inf)
    kk, ii = np.unravel_index(int(np.argmin(key)), key.shape)
    tt = float(np.clip(t[kk, ii], 0.0, 1.0))
    uu = float(np.clip(u[kk, ii], 0.0, 1.0))
    point = ring[ii] + uu * sv[ii]
    return int(kk), tt, int(ii), uu, point


def _insert(ring: np.ndarray, arc: np.ndarray, edge: int, u: float, point: np.ndarray, radius: float):
    """Insert a boundary point on edge ``edge`` at fraction u.

    Returns (ring, arc, index, inserted). A point within 1e-10 of an edge end reuses that vertex;
    a point on a wall edge is put onto the circle so the exact (arc-corrected) areas stay additive.
    """
    n = len(ring)
    tol = 1e-10
    if u <= tol:
        return ring, arc, edge, False
    if u >= 1.0 - tol:
        return ring, arc, (edge + 1) % n, False
    pt = np.asarray(point, dtype=float)
    if arc[edge]:
        pt = pt * (radius / math.hypot(pt[0], pt[1]))
    ring = np.insert(ring, edge + 1, pt, axis=0)
    arc = np.insert(arc, edge + 1, arc[edge])
    return ring, arc, edge + 1, True


def _split(ring, arc, cut, start_pos, end_pos, radius):
    """Split a counter-clockwise ring by a cut polyline running inside it from one boundary point
    to another.

    start_pos / end_pos are (edge, u) of the cut's first and last point. Returns
    ((fw_ring, fw_arc), (bk_ring, bk_arc), cut): the "forward" piece walks the boundary forward
    (counter-clockwise) from the cut's start to its end and comes back along the reversed cut; the
    "back" piece walks from the end forward to the start and follows the cut. Both pieces are
    counter-clockwise; the cut edges appear in both with opposite directions, so the two areas add
    up to the ring's area. The returned cut has its end points replaced by the ring vertices used.
    """
    items = [("s", start_pos[0], start_pos[1], cut[0]), ("e", end_pos[0], end_pos[1], cut[-1])]
    items.sort(key=lambda it: (it[1], it[2]), reverse=True)
    idx: dict[str, int] = {}
    for tag, e, u, pt in items:
        ring, arc, i, inserted = _insert(ring, arc, e, u, pt, radius)
        if inserted:
            for key in idx:
                if idx[key] >= i:
                    idx[key] += 1
        idx[tag] = i
    i_s, i_e = idx["s"], idx["e"]
    cut = np.array(cut, dtype=float)
    cut[0] = ring[i_s]
    cut[-1] = ring[i_e]
    n = len(ring)
    inner = cut[1:-1]

    def walk(i0, i1):
        steps = (i1 - i0) % n
        return (i0 + np.arange(steps + 1)) % n

    fw = walk(i_s, i_e)
    bk = walk(i_e, i_s)
    fw_ring = np.vstack([ring[fw], inner[::-1]])
    fw_arc = np.concatenate([arc[fw[:-1]], np.zeros(len(inner) + 1, dtype=bool)])
    bk_ring = np.vstack([ring[bk], inner])
    bk_arc = np.concatenate([arc[bk[:-1]], np.zeros(len(inner) + 1, dtype=bool)])
    return (fw_ring, fw_arc), (bk_ring, bk_arc), cut


def _close(ring: np.ndarray) -> np.ndarray:
    if len(ring) == 0:
        return np.zeros((0, 2))
    return np.vstack([ring, ring[:1]])


def _clip_to_drum(xy: np.ndarray, radius: float) -> np.ndarray:
    """The part of a polyline from its start up to where it first leaves the disc r <= R."""
    r2 = np.sum(xy * xy, axis=1)
    out = np.nonzero(r2 > radius * radius * (1.0 + 1e-12))[0]
    out = out[out > 0]
    if len(out) == 0:
        return xy.copy()
    j = int(out[0])
    p, q = xy[j - 1], xy[j]
    dvec = q - p
    aa = float(dvec @ dvec)
    bb = 2.0 * float(p @ dvec)
    cc = float(p @ p) - radius * radius
    disc = max(bb * bb - 4.0 * aa * cc, 0.0)
    t = (-bb + math.sqrt(disc)) / (2.0 * aa) if aa > 0 else 0.0
    t = min(max(t, 0.0), 1.0)
    pt = p + t * dvec
    pt = pt * (radius / max(math.hypot(pt[0], pt[1]), 1e-300)) if t > 0 else pt
    return np.vstack([xy[:j], pt[None, :]])


# ----------------------------------------------------------------------------------------------
# the free surface: straight layer surface CD and parabola AC of zone II, area kappa pi R^2
# ----------------------------------------------------------------------------------------------
@dataclass
class _Surface:
    radius: float
    theta: float  # angle of the straight surface CD
    alpha_l: float
    speed: float  # speed of the stream leaving A
    g: float
    c: float  # n_in . X = c on the line CD
    n_in: np.ndarray  # unit normal of CD into the bed
    tau: np.ndarray  # unit vector along CD, down the slope
    A: np.ndarray
    C: np.ndarray
    D: np.ndarray
    s_c: float
    s_d: float
    theta_d: float  # polar angle of D
    trajectory: np.ndarray  # A ... C
    valid: bool


def stream_speed(omega_rad_s: float, radius_m: float, lifting_angle_rad: float, g: float = 9.81) -> float:
    """Horizontal speed of the stream leaving A (the free surface AC of zone II, step 15), m/s.

    The stream keeps a fraction STREAM_SPEED_FRACTION of the horizontal component of the wall
    velocity at A, omega R sin(alpha_l), and falls from A under gravity; the vertical component of
    the wall velocity is taken up by the bed behind it (a non-free fall). AC is then the parabola
    y2 = g x2^2 / (2 v^2) in the frame 0x2y2 (origin A, x2 horizontal towards the drum's inside,
    y2 downwards).
    """
    return STREAM_SPEED_FRACTION * omega_rad_s * radius_m * math.sin(lifting_angle_rad)


def _surface_at(R, theta, alpha_l, speed, g, c):
    n_in = np.array([math.sin(theta), -math.cos(theta)])
    tau = np.array([-math.cos(theta), -math.sin(theta)])
    A = R * np.array([math.cos(alpha_l), math.sin(alpha_l)])
    ac = math.acos(max(-1.0, min(1.0, c / R)))
    theta_d = theta - 0.5 * math.pi - ac
    s_d = math.sqrt(max(R * R - c * c, 0.0))
    D = c * n_in + s_d * tau
    vdir = np.array([-1.0, 0.0])
    # n_in . X(t) = c with X(t) = A + v t vdir - g t^2/2 e_y  ->  (g cos theta/2) t^2 + v (n.vdir) t + (n.A - c) = 0
    qa = 0.5 * g * math.cos(theta)
    qb = speed * float(n_in @ vdir)
    qc = float(n_in @ A) - c
    disc = qb * qb - 4.0 * qa * qc
    valid = qc <= 0.0 and disc >= 0.0
    if not valid:
        return _Surface(R, theta, alpha_l, speed, g, c, n_in, tau, A, A.copy(), D, float(tau @ A), s_d,
                        theta_d, A[None, :].copy(), False)
    t_c = (-qb + math.sqrt(disc)) / (2.0 * qa)
    t = np.linspace(0.0, t_c, _N_STREAM)[:, None]
    traj = A[None, :] + speed * t * vdir[None, :] - 0.5 * g * t * t * np.array([0.0, 1.0])[None, :]
    C = traj[-1].copy()
    # put C exactly on CD
    C = C + (c - float(n_in @ C)) * n_in
    traj[-1] = C
    s_c = float(tau @ C)
    r = np.hypot(traj[1:, 0], traj[1:, 1])
    valid = bool(np.all(r <= R * (1.0 + 1e-12))) and -s_d <= s_c < s_d
    return _Surface(R, theta, alpha_l, speed, g, c, n_in, tau, A, C, D, s_c, s_d, theta_d, traj, valid)


def _surface_area(sf: _Surface) -> float:
    ring = np.vstack([sf.D[None, :], sf.trajectory])  # D -> A (wall arc), A -> C (stream), C -> D
    dth = sf.alpha_l - sf.theta_d
    return polygon_area(ring) + 0.5 * sf.radius**2 * (dth - math.sin(dth))


def _build_surface(R: float, beta: float, theta: float, alpha_l: float, speed: float, g: float) -> _Surface:
    """:func:`_build_surface_at_speed`, halving the stream speed (down to a vertical drop from A)
    when the stream would overshoot the bed; the speed used is ``_Surface.speed``."""
    err = None
    for v in [speed * 0.5**i for i in range(8)] + [0.0]:
        try:
            return _build_surface_at_speed(R, beta, theta, alpha_l, v, g)
        except _Overshoot as exc:
            err = exc
    raise ValueError(str(err))


class _Overshoot(ValueError):
    pass


def _build_surface_at_speed(R: float, beta: float, theta: float, alpha_l: float, speed: float, g: float) -> _Surface:
    """Position the straight surface CD (angle theta) so that the bed below the free surface A-C-D
    has the area kappa pi R^2 exactly; AC is the trajectory of the stream leaving A along the wall
    horizontally at ``speed`` (a parabola), C where it lands on CD. The area decreases monotonically as CD is
    lowered, so the position is bracketed and found by Brent's method."""
    target = 0.5 * R * R * (2.0 * beta - math.sin(2.0 * beta))
    n_in = np.array([math.sin(theta), -math.cos(theta)])
    A = R * np.array([math.cos(alpha_l), math.sin(alpha_l)])
    c_a = float(n_in @ A)  # CD through A

    def f(c):
        sf = _surface_at(R, theta, alpha_l, speed, g, c)
        if not sf.valid:
            raise _Overshoot(
                f"the stream leaving A (lifting angle {_deg(alpha_l):.2f} deg, speed {speed:.4g} m/s) "
                f"does not land on the free surface inside the drum (surface angle {_deg(theta):.2f} deg); "
                f"at speed 0 this means A is too low on the wall for the surface angle and fill"
            )
        return _surface_area(sf) - target

    f_lo = f(c_a)
    if f_lo < 0.0:
        raise ValueError(
            f"lifting_angle_rad={alpha_l!r} ({_deg(alpha_l):.2f} deg) is too small for the surface angle "
            f"{_deg(theta):.2f} deg and fill (beta={_deg(beta):.2f} deg): A lies below the upper end "
            f"{_deg(theta + beta - 0.5 * math.pi):.2f} deg of the area-preserving free surface"
        )
    if f_lo == 0.0:
        return _surface_at(R, theta, alpha_l, speed, g, c_a)
    lo = c_a
    hi = min(max(lo, R * math.cos(beta)) + 0.01 * R, 0.5 * (lo + R))
    f_hi = f(hi)
    while f_hi > 0.0:
        lo, hi = hi, 0.5 * (hi + R) if hi + 0.05 * R >= R else hi + 0.05 * R
        if R - hi < 1e-9 * R:
            raise ValueError("cannot place the free surface so that the bed area equals kappa pi R^2")
        f_hi = f(hi)
    c = brentq(f, lo, hi, xtol=1e-15 * R, rtol=4.0 * np.finfo(float).eps, maxiter=200)
    return _surface_at(R, theta, alpha_l, speed, g, c)


def _bed_ring(sf: _Surface) -> tuple[np.ndarray, np.ndarray, dict]:
    """Bed polygon (counter-clockwise): D -> wall arc -> A -> stream AC -> C -> straight CD -> D."""
    R = sf.radius
    k0 = math.floor(sf.theta_d / _ARC_STEP_RAD) + 1
    k1 = math.ceil(sf.alpha_l / _ARC_STEP_RAD) - 1
    ang = np.arange(k0, k1 + 1) * _ARC_STEP_RAD
    ang = ang[(ang > sf.theta_d + 1e-9) & (ang < sf.alpha_l - 1e-9)]
    arc_pts = R * np.column_stack([np.cos(ang), np.sin(ang)])
    ring = np.vstack([sf.D[None, :], arc_pts, sf.trajectory])
    n_arc_edges = len(arc_pts) + 1
    arc = np.zeros(len(ring), dtype=bool)
    arc[:n_arc_edges] = True
    idx = {"D": 0, "A": n_arc_edges, "C": len(ring) - 1}
    return ring, arc, idx


# ----------------------------------------------------------------------------------------------
# estimates of the inputs the paper takes from photographs
# ----------------------------------------------------------------------------------------------
def heuristic_surface_estimate(
    radius_m: float,
    fill: float,
    internal_friction_angle_rad: float,
    omega_rad_s: float,
    particle_diameter_m: float,
    g: float = 9.81,
) -> tuple[float, float]:
    """Stand-in dynamic angle of repose and mid-layer depth when no 001 scaling is supplied.

    Not from a source; replace it with the 001 scalings (or a measurement) where available:

    * angle = phi + 12 deg * tanh(psi_omega / 0.3): rises with speed (001 Table I, ~40 deg per unit
      of psi at low speed) and saturates in the cascading range;
    * depth = 0.7 L (psi_omega^2 d / R)^{1/4}, L = R sin(beta) the half chord at rest (001's L):
      the mass balance of a layer sheared at a rate ~ sqrt(g/d) (layer flux ~ omega L^2/2 ~
      gamma_dot h^2/2), which makes a smaller d/2R give a thinner, faster layer (000 section 6).

    Returns (angle_rad, depth_m).
    """
    R = _positive("radius_m", radius_m)
    phi = _open_interval("internal_friction_angle_rad", internal_friction_angle_rad, 0.0, 0.5 * math.pi)
    om = _positive("omega_rad_s", omega_rad_s)
    d = _positive("particle_diameter_m", particle_diameter_m)
    gg = _positive("g", g)
    beta = solve_beta(fill)
    psi = om / math.sqrt(gg / R)
    angle = phi + math.radians(12.0) * math.tanh(psi / 0.3)
    depth = 0.7 * R * math.sin(beta) * (psi * psi * d / R) ** 0.25
    return angle, depth


def estimate_lifting_angle(fill: float, surface_angle_rad: float, psi_omega: float) -> float:
    """Estimated alpha_l: where the area-preserving surface at the dynamic angle meets the wall,
    e_theta = theta + beta - pi/2, raised by the lift of the quasi-solid body,

        alpha_l = e_theta + min(psi^2, 1)/2 * (pi/2 - e_theta),

    i.e. A climbs from the chord end towards the top of the drum in proportion to psi^2 = omega^2
    R/g (the kinetic-energy height of the wall speed, psi^2 R/2, relative to R), at most halfway.
    A heuristic of drumflow, not of 000; replace it by a measurement where one exists.
    """
    beta = solve_beta(fill)
    e_theta = surface_angle_rad + beta - 0.5 * math.pi
    lift = 0.5 * min(psi_omega * psi_omega, 1.0)
    return e_theta + lift * (0.5 * math.pi - e_theta)


def _semi_ellipse(frac: np.ndarray, depth: float) -> np.ndarray:
    return 2.0 * depth * np.sqrt(np.clip(frac * (1.0 - frac), 0.0, None))


def _estimate_sections(sf: _Surface, depth: float, theta: float, n_sections: int) -> tuple[LayerSection, ...]:
    R = sf.radius
    if n_sections < 1:
        raise ValueError(f"n_sections={n_sections!r} must be >= 1")
    fr = np.array([0.5]) if n_sections == 1 else np.linspace(0.25, 0.75, n_sections)
    s = sf.s_c + fr * (sf.s_d - sf.s_c)
    h = _semi_ellipse(fr, depth)
    room = np.sqrt(np.clip(R * R - s * s, 0.0, None)) - sf.c
    bad = h >= room
    if np.any(bad):
        raise ValueError(
            f"flowing_depth_m={depth!r} is too large: the layer base would leave the drum at "
            f"{int(np.count_nonzero(bad))} of the section(s) (bed depth there "
            f"{float(np.min(room)):.4g} m)"
        )
    out = []
    for si, hi in zip(s, h):
        base = (sf.c + hi) * sf.n_in + si * sf.tau
        out.append(
            LayerSection(
                radius_m=float(math.hypot(*base)),
                thickness_m=float(hi),
                angle_rad=float(theta),
                side="upper" if si < 0.0 else "lower",
            )
        )
    return tuple(out)


def _max_mid_depth(sf: _Surface, n_sections: int) -> float:
    """Largest mid-layer depth whose semi-elliptic layer keeps every estimated section's base
    inside the drum."""
    fr = np.array([0.5]) if n_sections == 1 else np.linspace(0.25, 0.75, n_sections)
    s = sf.s_c + fr * (sf.s_d - sf.s_c)
    room = np.sqrt(np.clip(sf.radius**2 - s * s, 0.0, None)) - sf.c
    return float(np.min(room / _semi_ellipse(fr, 1.0)))


def estimate_inputs(
    radius_m: float,
    fill: float,
    internal_friction_angle_rad: float,
    omega_rad_s: float,
    angle_of_repose_rad: float,
    flowing_depth_m: float,
    n_sections: int = 3,
    g: float = 9.81,
    lifting_angle_rad: float | None = None,
) -> EstimatedInputs:
    """Estimate alpha_l and the layer sections from the dynamic angle of repose and the mid-layer
    flowing depth (from the 001 scalings, a measurement or :func:`heuristic_surface_estimate`).

    * alpha_l: :func:`estimate_lifting_angle` (unless given);
    * the free surface: straight at the dynamic angle, positioned so that the bed keeps the area
      kappa pi R^2, with the parabola AC from A (see :func:`three_zone_pattern`);
    * the layer thickness along CD: a semi-ellipse with the given depth at mid-layer (the mass
      balance of a layer with uniform shear rate, h ~ sqrt(x (L - x))), zero at C and D;
    * sections at 1/4, 1/2, 3/4 of CD (n_sections points from 1/4 to 3/4), alpha3 = the dynamic
      angle, R03 the radius of the base point at depth h below CD.
    """
    R = _positive("radius_m", radius_m)
    kappa = _open_interval("fill", fill, 0.0, 1.0)
    phi = _open_interval("internal_friction_angle_rad", internal_friction_angle_rad, 0.0, 0.5 * math.pi)
    om = _positive("omega_rad_s", omega_rad_s)
    theta = _open_interval("angle_of_repose_rad", angle_of_repose_rad, 0.0, 0.5 * math.pi)
    depth = _positive("flowing_depth_m", flowing_depth_m)
    gg = _positive("g", g)
    beta = solve_beta(kappa)
    psi = om / math.sqrt(gg / R)
    notes = []
    if lifting_angle_rad is None:
        alpha_l = estimate_lifting_angle(kappa, theta, psi)
        notes.append(
            f"lifting angle estimated: chord end {_deg(theta + beta - 0.5 * math.pi):.2f} deg raised by "
            f"min(psi^2,1)/2 of the arc to the top -> {_deg(alpha_l):.2f} deg"
        )
    else:
        alpha_l = _finite("lifting_angle_rad", lifting_angle_rad)
    alpha1 = free_surface_tilt(alpha_l, beta)
    _check_geometry(R, kappa, beta, phi, alpha_l, alpha1)
    sf = _build_surface(R, beta, theta, alpha_l, stream_speed(om, R, alpha_l, gg), gg)
    sections = _estimate_sections(sf, depth, theta, int(n_sections))
    notes.append(
        f"{len(sections)} section(s) estimated on a semi-elliptic layer of mid depth {depth:.4g} m, "
        f"alpha3 = {_deg(theta):.2f} deg"
    )
    return EstimatedInputs(
        lifting_angle_rad=float(alpha_l),
        sections=sections,
        surface_angle_rad=float(theta),
        flowing_depth_m=float(depth),
        estimated=True,
        notes=tuple(notes),
    )


def _check_geometry(R, kappa, beta, phi, alpha_l, alpha1):
    if not 0.0 < alpha_l <= 0.5 * math.pi:
        raise ValueError(
            f"lifting_angle_rad={alpha_l!r} ({_deg(alpha_l):.2f} deg) must lie in (0, 90] deg: point A "
            f"must be above the horizontal through the axis for eq 10 to give a positive surface "
            f"pressure (fill={kappa:g}, beta={_deg(beta):.2f} deg)"
        )
    if not alpha_l < 2.0 * beta:
        raise ValueError(
            f"lifting_angle_rad={alpha_l!r} ({_deg(alpha_l):.2f} deg) must be below 2 beta = "
            f"{_deg(2 * beta):.2f} deg (fill={kappa:g}) so that delta < 0 and the band width a > 0"
        )
    if not alpha1 > phi:
        raise ValueError(
            f"alpha1 = alpha_l - beta + pi/2 = {_deg(alpha1):.3f} deg (lifting_angle_rad={alpha_l!r}, "
            f"fill={kappa:g}) must exceed internal_friction_angle_rad={phi!r} "
            f"({_deg(phi):.3f} deg): eqs 6-9 need sin^2(alpha1) > sin^2(phi)"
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
    _positive(f"sections[{i}].radius_m", sec.radius_m)
    _positive(f"sections[{i}].thickness_m", sec.thickness_m)
    _open_interval(f"sections[{i}].angle_rad", sec.angle_rad, 0.0, 0.5 * math.pi)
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
    g: float = 9.81,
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
        g: gravitational acceleration.
        particle_diameter_m: only for the heuristic estimate.
        n_sections: number of estimated sections.
        submerged_band_sign: family of eqs 6-7 below H: "upper" (default, spans exactly
            a <= y1 <= a + b) or "lower" (the literal "opposite family" of step 11).

    Construction of what 000 takes from photographs (docs/models.md):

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
    R = _positive("radius_m", radius_m)
    kappa = _open_interval("fill", fill, 0.0, 1.0)
    gamma = _positive("specific_weight_n_m3", specific_weight_n_m3)
    phi = _open_interval("internal_friction_angle_rad", internal_friction_angle_rad, 0.0, 0.5 * math.pi)
    om = _positive("omega_rad_s", omega_rad_s)
    gg = _positive("g", g)
    if submerged_band_sign not in ("upper", "lower"):
        raise ValueError(f"submerged_band_sign={submerged_band_sign!r} must be 'upper' or 'lower'")
    beta = solve_beta(kappa)  # eq 13, step 5
    psi = om / math.sqrt(gg / R)
    estimated: list[str] = []
    notes: list[str] = []

    user_sections = None
    if sections is not None:
        user_sections = tuple(_as_section(s, i) for i, s in enumerate(sections))
        if not user_sections:
            raise ValueError("sections=[] is empty; give at least one section or None to estimate")

    # surface angle
    heuristic = None
    if angle_of_repose_rad is not None:
        theta = _open_interval("angle_of_repose_rad", angle_of_repose_rad, 0.0, 0.5 * math.pi)
        theta_source = "given"
    elif user_sections is not None:
        theta = float(np.mean([s.angle_rad for s in user_sections]))
        theta_source = "sections"
    else:
        if particle_diameter_m is None:
            raise ValueError(
                "angle_of_repose_rad is None and no sections are given: supply angle_of_repose_rad "
                "(e.g. from the 001 scalings) or particle_diameter_m for the heuristic estimate"
            )
        heuristic = heuristic_surface_estimate(R, kappa, phi, om, particle_diameter_m, gg)
        theta = heuristic[0]
        theta_source = "estimated"
        estimated.append("angle_of_repose_rad")
        notes.append(f"surface angle {_deg(theta):.2f} deg from the heuristic phi + 12 deg tanh(psi/0.3)")

    # lifting angle (step 3)
    if lifting_angle_rad is None:
        alpha_l = estimate_lifting_angle(kappa, theta, psi)
        estimated.append("lifting_angle_rad")
        notes.append(f"lifting angle {_deg(alpha_l):.2f} deg estimated (estimate_lifting_angle)")
    else:
        alpha_l = _finite("lifting_angle_rad", lifting_angle_rad)
    alpha1 = free_surface_tilt(alpha_l, beta)  # eq 11, step 6
    delta = pressure_tilt(alpha_l, beta)  # eq 12, step 6
    if theta_source == "estimated" and alpha1 < theta:
        notes.append(f"estimated surface angle lowered from {_deg(theta):.2f} deg to alpha1")
        theta = alpha1
    _check_geometry(R, kappa, beta, phi, alpha_l, alpha1)

    p = surface_pressure(gamma, om, R, beta, alpha_l, gg)  # eq 10, step 7
    a, b = band_widths(p, gamma, alpha1, delta, phi)  # eqs 8-9, step 8
    if not (p > 0.0 and a > 0.0 and b > 0.0):
        raise ValueError(
            f"eqs 8-10 give p={p!r} Pa, a={a!r} m, b={b!r} m for lifting_angle_rad={alpha_l!r} "
            f"({_deg(alpha_l):.2f} deg), fill={kappa:g}; all must be positive: eq 10 needs "
            f"cos^2(delta) > cos^2(beta), i.e. |alpha_l/2 - beta| < min(beta, pi - beta) "
            f"(beta={_deg(beta):.2f} deg)"
        )

    # free surface and bed (steps 4, 15-17 constructed)
    v_stream = stream_speed(om, R, alpha_l, gg)
    sf = _build_surface(R, beta, theta, alpha_l, v_stream, gg)

    # sections (steps 18-19, 29)
    if user_sections is None:
        if flowing_depth_m is None:
            if heuristic is None:
                if particle_diameter_m is None:
                    raise ValueError(
                        "no sections and no flowing_depth_m: supply sections, flowing_depth_m or "
                        "particle_diameter_m for the heuristic estimate"
                    )
                heuristic = heuristic_surface_estimate(R, kappa, phi, om, particle_diameter_m, gg)
            depth = heuristic[1]
            estimated.append("flowing_depth_m")
            notes.append(f"mid-layer depth {depth:.4g} m from the heuristic 0.7 L (psi^2 d/R)^(1/4)")
            cap = 0.6 * _max_mid_depth(sf, int(n_sections))
            if depth > cap:
                notes.append(f"heuristic depth capped at {cap:.4g} m (0.6 of what the bed below CD allows)")
                depth = cap
        else:
            depth = _positive("flowing_depth_m", flowing_depth_m)
        secs = _estimate_sections(sf, depth, theta, int(n_sections))
        estimated.append("sections")
        thickness_model = ("semi-ellipse", depth)
    else:
        secs = user_sections
        thickness_model = ("linear", None)

    # place the sections on the layer: base point at depth h below CD, radius R03
    positions = []
    for i, sec in enumerate(secs):
        depth_line = sf.c + sec.thickness_m
        if sec.radius_m >= R:
            raise ValueError(f"sections[{i}].radius_m={sec.radius_m!r} must be < radius_m={R!r}")
        if sec.radius_m < abs(depth_line):
            raise ValueError(
                f"sections[{i}].radius_m={sec.radius_m!r} is smaller than the distance "
                f"{abs(depth_line):.6g} m of the line at depth h={sec.thickness_m!r} below the free "
                f"surface from the axis: no base point O3 at that radius"
            )
        s_i = math.sqrt(sec.radius_m**2 - depth_line**2) * (-1.0 if sec.side == "upper" else 1.0)
        if not sf.s_c < s_i < sf.s_d:
            raise ValueError(
                f"sections[{i}] (radius_m={sec.radius_m!r}, thickness_m={sec.thickness_m!r}, "
                f"side={sec.side!r}) lies outside the sliding layer C-D of the constructed surface"
            )
        positions.append(s_i)

    profiles = []
    for sec, s_i in zip(secs, positions):
        base = (sf.c + sec.thickness_m) * sf.n_in + s_i * sf.tau
        profiles.append(section_profile(sec, R, om, phi, base_point_xy=base, position_m=s_i))

    # layer thickness along CD and layer base C..E
    xi = np.linspace(0.0, 1.0, _N_BASE)
    frac = 0.5 * (1.0 - np.cos(math.pi * xi))
    s_base = sf.s_c + frac * (sf.s_d - sf.s_c)
    if thickness_model[0] == "semi-ellipse":
        h_base = _semi_ellipse(frac, thickness_model[1])
    else:
        order = np.argsort(positions)
        sp = np.concatenate([[sf.s_c], np.asarray(positions)[order], [sf.s_d]])
        hp = np.concatenate([[0.0], np.array([s.thickness_m for s in secs])[order], [0.0]])
        s_base = np.unique(np.concatenate([s_base, sp]))
        h_base = np.interp(s_base, sp, hp)
    # the layer cannot be deeper than the bed below CD: keep its base just inside the wall, also
    # inside the wall polygon, whose chords lie up to a sagitta R (1 - cos(step/2)) inside the circle
    room = np.clip(np.sqrt(np.clip(R * R - s_base * s_base, 0.0, None)) - sf.c, 0.0, None)
    sagitta = R * (1.0 - math.cos(0.5 * _ARC_STEP_RAD))
    h_base = np.clip(np.minimum(h_base, np.minimum(_LAYER_ROOM_FRACTION * room, room - 5.0 * sagitta)), 0.0, None)
    base_xy = (sf.c + h_base)[:, None] * sf.n_in[None, :] + s_base[:, None] * sf.tau[None, :]
    base_xy[0] = sf.C
    base_xy[-1] = sf.D

    bed, bed_arc, _idx = _bed_ring(sf)
    bed_area = _ring_area(bed, bed_arc, R)
    i_c = len(bed) - 1
    hit = _first_hit(base_xy, bed)
    if hit is None:  # cannot happen: the base ends at D on the boundary
        raise RuntimeError("layer base does not reach the bed boundary")
    k, t, edge, u, pt = hit
    cut = np.vstack([base_xy[: k + 1], pt[None, :]])
    (layer_ring, layer_arc), (rest_ring, rest_arc), layer_base = _split(
        bed, bed_arc, cut, (i_c, 0.0), (edge, u), R
    )
    point_e = layer_base[-1].copy()

    # sliding line AB (steps 9-13) in the frame of eqs 6-7 at A
    e1 = np.array([-math.cos(alpha1), -math.sin(alpha1)])
    e2 = np.array([math.sin(alpha1), -math.cos(alpha1)])
    A = sf.A

    def to_xy(loc):
        return A[None, :] + loc[:, :1] * e1[None, :] + loc[:, 1:2] * e2[None, :]

    fam_local = {}
    for name, sgn in (("upper", 1), ("lower", -1)):
        om_grid = _omega_grid(sliding_line_end(sgn, phi), _N_SLIDE)
        x1, y1 = sliding_line_local(sgn, alpha1, phi, b, om_grid)
        fam_local[name] = np.column_stack([x1, y1])
    fam_xy = {k_: _clip_to_drum(to_xy(v), R) for k_, v in fam_local.items()}

    surface_band_reached = a < b
    if surface_band_reached:  # step 9: upper sign from A down to y1 = a (point H)
        om_h = _omega_at_depth(1, alpha1, phi, b, a)
    else:
        om_h = sliding_line_end(1, phi)
        notes.append(
            f"a = {a:.4g} m >= b = {b:.4g} m: the surface-band line (upper sign of eq 6) reaches only "
            f"y1 = b, so H is put at its deepest point"
        )
    x1s, y1s = sliding_line_local(1, alpha1, phi, b, _omega_grid(om_h, _N_SLIDE))
    sub_sign = 1 if submerged_band_sign == "upper" else -1  # step 11, restarted at H
    x1b, y1b = sliding_line_local(
        sub_sign, alpha1, phi, b, _omega_grid(sliding_line_end(sub_sign, phi), _N_SLIDE)
    )
    ab_local = np.vstack(
        [np.column_stack([x1s, y1s]), np.column_stack([x1s[-1] + x1b[1:], y1s[-1] + y1b[1:]])]
    )
    ab_xy_full = to_xy(ab_local)
    point_h = ab_xy_full[len(x1s) - 1].copy()
    ab_xy = _clip_to_drum(ab_xy_full, R)

    # zone II: the part of the remaining bed on the free-surface side of AB
    free_ring = np.zeros((0, 2))
    free_arc = np.zeros(0, dtype=bool)
    quasi_ring, quasi_arc = rest_ring, rest_arc
    point_b = ab_xy[-1].copy()
    boundary_ab = np.zeros((0, 2))
    i_a = int(np.argmin(np.sum((rest_ring - A) ** 2, axis=1)))
    path = ab_xy_full
    d0 = path[1] - path[0]
    probe = path[0] + 1e-6 * R * d0 / math.hypot(*d0)
    start_pos = (i_a, 0.0) if _point_in_ring(probe, rest_ring) else None
    if start_pos is None:
        notes.append(
            "the sliding line leaves A outside the bed below the stream AC or inside the sliding "
            "layer: zone II is empty"
        )
    if start_pos is not None:
        n_ab_segments = len(path) - 1
        exit_ = _first_hit(path, rest_ring)
        if exit_ is None:  # AB ends inside the bed: close along the normal to CD
            ray = np.vstack([path, (path[-1] - 3.0 * R * sf.n_in)[None, :]])
            exit_ = _first_hit(ray, rest_ring)
            path = ray
            notes.append(
                "the sliding line ends inside the bed; zone II is closed along the normal to CD "
                "from its end B"
            )
        if exit_ is None:
            raise RuntimeError("zone II boundary does not close")
        kx, _tx, ix, ux, px = exit_
        cut_ab = np.vstack([path[: kx + 1], px[None, :]])
        (free_ring, free_arc), (quasi_ring, quasi_arc), cut_ab = _split(
            rest_ring, rest_arc, cut_ab, start_pos, (ix, ux), R
        )
        boundary_ab = cut_ab.copy()
        if kx < n_ab_segments:
            point_b = cut_ab[-1].copy()  # where AB meets the layer base, free surface or wall
        else:
            point_b = path[-2].copy()  # natural end of AB

    areas = {
        "quasi_solid": _ring_area(quasi_ring, quasi_arc, R),
        "free_fall": _ring_area(free_ring, free_arc, R) if len(free_ring) else 0.0,
        "sliding_layer": _ring_area(layer_ring, layer_arc, R),
    }
    total = sum(areas.values())
    fractions = {k_: v / total for k_, v in areas.items()}
    polys = {
        "quasi_solid": _close(quasi_ring),
        "free_fall": _close(free_ring),
        "sliding_layer": _close(layer_ring),
    }
    free_surface = np.vstack([sf.trajectory, sf.D[None, :]])
    points = {
        "A": sf.A.copy(),
        "H": point_h.copy(),
        "B": np.asarray(point_b, dtype=float),
        "C": sf.C.copy(),
        "D": sf.D.copy(),
        "E": np.asarray(point_e, dtype=float),
    }
    return FlowPattern(
        radius_m=R,
        fill=kappa,
        specific_weight_n_m3=gamma,
        internal_friction_angle_rad=phi,
        omega_rad_s=om,
        g=gg,
        psi_omega=psi,
        beta_rad=beta,
        alpha_l_rad=alpha_l,
        alpha1_rad=alpha1,
        delta_rad=delta,
        p_pa=p,
        a_m=a,
        b_m=b,
        surface_angle_rad=theta,
        surface_angle_source=theta_source,
        point_a_xy=sf.A.copy(),
        points_xy=points,
        sliding_frame={"origin": sf.A.copy(), "e1": e1, "e2": e2},
        sliding_line_xy=ab_xy,
        sliding_line_local=ab_local,
        zone_boundary_ab_xy=boundary_ab,
        sliding_families=fam_xy,
        sliding_families_local=fam_local,
        submerged_band_sign=submerged_band_sign,
        surface_band_reached=surface_band_reached,
        sections=tuple(profiles),
        free_surface_xy=free_surface,
        layer_base_xy=layer_base,
        bed_polygon_xy=_close(bed),
        zone_polygons=polys,
        zone_areas_m2=areas,
        zone_mass_fractions=fractions,
        bed_area_m2=bed_area,
        estimated_inputs=tuple(estimated),
        notes=tuple(notes),
    )
