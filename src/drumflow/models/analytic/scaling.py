"""Scaling-law estimates of the dynamic angle of repose and the flowing-layer depth.

Source: 001 -- Chen et al. (2024), "Effects of particle density and fluid properties on
monodispersed granular flows in a rotating drum", Phys. Fluids 36, 103324.

* theta_ave = atan((mu_s + mu_d) / 2) (caption of Fig. 5), with mu_s = tan(theta_stop) and
  mu_d = tan(theta_start) of Table III (001 sec. II B; mu_d > mu_s).
* The collapse of Fig. 5(a): theta_m / theta_ave is linear in the modified Froude number
  Fr* = sqrt(rho_s omega^2 R / (g (rho_s - rho_f))) (eq 15), dry and submerged alike, in the rolling
  and cascading regimes. 001 gives the collapse as a figure, not as coefficients; drumflow fits the
  line to 001's own measured angles (Table I, :data:`CHEN2024_TABLE_I`) -- :func:`table_i_fit`.
* Fig. 5(b): h / (L tan theta) is also roughly linear in Fr*, but 001 gives no table of h, so that
  line cannot be refitted here. :func:`flowing_depth_estimate_m` instead derives h from kinematics
  and the mu(I) rheology (001 eq 14), as documented there.

Everything is SI and radians; degrees appear only in the Table I data, as 001 prints them.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from functools import lru_cache

import numpy as np

from drumflow.case.materials import DEFAULT_I0, get_fluid, get_material
from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.core.numbers import froude_modified, rpm_to_rad_s, stokes_number

#: 001's drum: 75 mm inner radius (sec. II A), 30 mm long.
CHEN2024_DRUM_RADIUS_M = 0.075
#: 001's bulk fill degree, its "solid fraction (~0.252)" (sec. III B): 195.77 g of glass beads
#: (2363 kg/m3) at the initial packing fraction 0.618 (sec. II A) fill 25.3 % of the 75 mm x 30 mm drum.
CHEN2024_FILL = 0.252

# Newton steps for the segment half-angle; 4 already reach 2e-15 over the whole fill range (checked
# on 2e5 fills), 6 leave a margin. The scalar (math) and array (numpy) paths run the same steps and
# agree to rounding (libm and numpy may differ in the last bit of sin/cos).
_SEGMENT_NEWTON_STEPS = 6


# ----------------------------------------------------------------------------------- geometry
def _segment_half_angle_scalar(fill: float) -> float:
    target = 2.0 * math.pi * fill
    flip = target > math.pi
    reduced = 2.0 * math.pi - target if flip else target
    x = math.cbrt(6.0 * reduced)  # x - sin x ~ x^3/6 for small x; Newton converges from below
    for _ in range(_SEGMENT_NEWTON_STEPS):
        slope = 1.0 - math.cos(x)
        if slope > 0.0:
            x -= (x - math.sin(x) - reduced) / slope
    if flip:
        x = 2.0 * math.pi - x
    return 0.5 * x


def _segment_half_angle_array(fill: np.ndarray) -> np.ndarray:
    target = 2.0 * np.pi * fill
    flip = target > np.pi
    reduced = np.where(flip, 2.0 * np.pi - target, target)
    x = np.cbrt(6.0 * reduced)
    for _ in range(_SEGMENT_NEWTON_STEPS):
        slope = 1.0 - np.cos(x)
        safe = slope > 0.0
        x = np.where(safe, x - (x - np.sin(x) - reduced) / np.where(safe, slope, 1.0), x)
    x = np.where(flip, 2.0 * np.pi - x, x)
    return 0.5 * x


def segment_half_angle_rad(fill):
    """Half-angle epsilon of the circular segment a bed of fill degree ``fill`` occupies at rest.

    The segment's area fraction of the circle is (2 eps - sin 2 eps) / (2 pi), so eps solves
    2 eps - sin 2 eps = 2 pi fill (Newton on x = 2 eps, started from x^3/6 ~ 2 pi fill and using the
    symmetry fill -> 1 - fill). fill in [0, 1]; eps in [0, pi]; fill = 0.5 gives pi/2.
    """
    arr = np.asarray(fill, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr < 0.0) or np.any(arr > 1.0):
        raise ValueError(f"fill must lie in [0, 1], got {fill!r}")
    if arr.ndim == 0:
        return _segment_half_angle_scalar(float(arr))
    return _segment_half_angle_array(arr)


def half_chord_m(radius_m, fill):
    """Half-length L = R sin(eps) of the flat free surface of a bed of fill degree ``fill`` at rest.

    eps from :func:`segment_half_angle_rad` (2 eps - sin 2 eps = 2 pi fill). This is 001's L of
    Fig. 5(b) ("the half length of the granular surface at the initial packing state").
    """
    if np.any(np.asarray(radius_m, dtype=float) <= 0.0) or not np.all(np.isfinite(radius_m)):
        raise ValueError(f"radius_m must be finite and > 0, got {radius_m!r}")
    return radius_m * np.sin(segment_half_angle_rad(fill))


# ---------------------------------------------------------------------------- angle of repose
def theta_ave_rad(mu_s, mu_d):
    """theta_ave = atan((mu_s + mu_d) / 2) (rad), 001 caption of Fig. 5.

    mu_s = tan(theta_stop), mu_d = tan(theta_start) (001 sec. II B, Table III). Needs
    0 <= mu_s <= mu_d (001 sec. II B: mu_d = tan(theta_start) > mu_s = tan(theta_stop)).
    """
    mu_s_arr = np.asarray(mu_s, dtype=float)
    mu_d_arr = np.asarray(mu_d, dtype=float)
    if np.any(mu_s_arr < 0.0) or not np.all(np.isfinite(mu_s_arr)):
        raise ValueError(f"mu_s must be finite and >= 0, got {mu_s!r}")
    if np.any(mu_d_arr < mu_s_arr) or not np.all(np.isfinite(mu_d_arr)):
        raise ValueError(f"mu_d ({mu_d!r}) must be finite and >= mu_s ({mu_s!r}); mu_d = tan(theta_start)")
    return np.arctan(0.5 * (mu_s + mu_d))


@dataclass(frozen=True)
class TableIEntry:
    """One measured dynamic angle of repose of 001 Table I, with the properties of its case.

    ``angle_of_repose_deg`` is 001's theta_m (the maximum angle of the free surface, averaged over
    five runs), ``scatter_pct`` the +-% Table I prints beside it. Densities, friction and diameter
    come from :mod:`drumflow.case.materials` (001 sec. II and Table III); the drum radius is 75 mm.
    """

    material: str
    condition: str  # "dry" (in air) or "submerged" (in water)
    rotation_speed_rpm: float
    angle_of_repose_deg: float
    particle_diameter_m: float
    particle_density_kg_m3: float
    fluid: str
    fluid_density_kg_m3: float
    fluid_viscosity_pa_s: float
    mu_s: float
    mu_d: float
    scatter_pct: float
    radius_m: float = CHEN2024_DRUM_RADIUS_M

    @property
    def scatter_deg(self) -> float:
        """Table I's scatter of the angle [deg]."""
        return self.angle_of_repose_deg * self.scatter_pct / 100.0

    @property
    def omega_rad_s(self) -> float:
        return rpm_to_rad_s(self.rotation_speed_rpm)

    @property
    def angle_of_repose_rad(self) -> float:
        return math.radians(self.angle_of_repose_deg)

    @property
    def froude_modified(self) -> float:
        """Fr* of 001 eq 15 for this case."""
        return float(
            froude_modified(self.omega_rad_s, self.radius_m, self.particle_density_kg_m3, self.fluid_density_kg_m3)
        )

    @property
    def theta_ave_rad(self) -> float:
        return float(theta_ave_rad(self.mu_s, self.mu_d))

    @property
    def stokes(self) -> float:
        """St of 001 Fig. 5 for this case."""
        return float(
            stokes_number(
                self.particle_diameter_m, self.particle_density_kg_m3, self.fluid_density_kg_m3, self.fluid_viscosity_pa_s
            )
        )


# 001 Table I, angles in degrees as printed: material -> condition -> (5, 10, 20 rpm); and the
# +-% scatter printed beside each angle.
_TABLE_I_DEG = {
    "pom": {"dry": (32.3, 35.2, 41.3), "submerged": (34.4, 40.7, 49.9)},
    "glass": {"dry": (31.3, 33.7, 39.1), "submerged": (31.0, 36.0, 42.6)},
    "steel": {"dry": (28.6, 30.8, 35.9), "submerged": (26.9, 30.4, 35.6)},
}
_TABLE_I_SCATTER_PCT = {
    "pom": {"dry": (2.0, 1.8, 1.6), "submerged": (3.1, 3.2, 3.4)},
    "glass": {"dry": (3.9, 3.8, 3.2), "submerged": (3.5, 3.2, 3.5)},
    "steel": {"dry": (2.7, 2.5, 3.1), "submerged": (4.6, 4.1, 4.5)},
}
_TABLE_I_RPM = (5.0, 10.0, 20.0)
_CONDITION_FLUID = {"dry": "air", "submerged": "water"}


def _build_table_i() -> tuple[TableIEntry, ...]:
    rows = []
    for material_name, by_condition in _TABLE_I_DEG.items():
        material = get_material(material_name)
        for condition, angles in by_condition.items():
            fluid = get_fluid(_CONDITION_FLUID[condition])
            scatters = _TABLE_I_SCATTER_PCT[material_name][condition]
            for rpm, angle, scatter in zip(_TABLE_I_RPM, angles, scatters):
                rows.append(
                    TableIEntry(
                        material=material_name,
                        condition=condition,
                        rotation_speed_rpm=rpm,
                        angle_of_repose_deg=angle,
                        particle_diameter_m=material.particle_diameter_m,
                        particle_density_kg_m3=material.particle_density_kg_m3,
                        fluid=fluid.name,
                        fluid_density_kg_m3=fluid.density_kg_m3,
                        fluid_viscosity_pa_s=fluid.viscosity_pa_s,
                        mu_s=material.mu_s,
                        mu_d=material.mu_d,
                        scatter_pct=scatter,
                    )
                )
    return tuple(rows)


#: 001 Table I: 18 measured dynamic angles of repose (3 materials x dry/submerged x 5/10/20 rpm).
CHEN2024_TABLE_I: tuple[TableIEntry, ...] = _build_table_i()


def table_i_entry(material: str, condition: str, rotation_speed_rpm: float) -> TableIEntry:
    """The Table I row of ``material`` ("pom", "glass", "steel"), ``condition`` ("dry",
    "submerged") and speed (5, 10 or 20 rpm)."""
    for entry in CHEN2024_TABLE_I:
        if (entry.material, entry.condition, entry.rotation_speed_rpm) == (material, condition, float(rotation_speed_rpm)):
            return entry
    raise KeyError(f"001 Table I has no row ({material!r}, {condition!r}, {rotation_speed_rpm!r} rpm)")


@dataclass(frozen=True)
class AngleScalingFit:
    """Least-squares line theta_m / theta_ave = intercept + slope * Fr* and its statistics.

    Standard errors are the usual ordinary-least-squares ones, sqrt(diag(s^2 (X^T X)^-1)) with
    s^2 = SSR / (n - 2); ``residuals`` are y_i - (intercept + slope x_i) in the order given.
    """

    intercept: float
    slope: float
    intercept_stderr: float
    slope_stderr: float
    r_squared: float
    residuals: tuple[float, ...]
    n_points: int

    def predict_ratio(self, froude_modified_value):
        """theta_m / theta_ave at the given Fr*."""
        return self.intercept + self.slope * np.asarray(froude_modified_value, dtype=float)

    def to_dict(self) -> dict:
        out = asdict(self)
        out["residuals"] = list(self.residuals)
        return out


def fit_angle_scaling(froude_modified_values, theta_m_rad, theta_ave_rad_values) -> AngleScalingFit:
    """Fit theta_m / theta_ave = a + b Fr* by ordinary least squares (001 Fig. 5a).

    froude_modified_values: Fr* of each point (001 eq 15); theta_m_rad: measured dynamic angles
    (rad); theta_ave_rad_values: theta_ave of each point (rad; a scalar applies to all). Needs at
    least three points (for the standard errors) and two distinct Fr*.
    """
    x = np.asarray(froude_modified_values, dtype=float).ravel()
    theta_m = np.asarray(theta_m_rad, dtype=float).ravel()
    theta_ave = np.broadcast_to(np.asarray(theta_ave_rad_values, dtype=float), np.shape(theta_m_rad)).ravel()
    if x.shape != theta_m.shape:
        raise ValueError(
            f"froude_modified_values ({x.size} values) and theta_m_rad ({theta_m.size}) must have the same length"
        )
    if x.size < 3:
        raise ValueError(f"froude_modified_values needs at least 3 points for a fit with errors, got {x.size}")
    for name, arr in (("froude_modified_values", x), ("theta_m_rad", theta_m), ("theta_ave_rad_values", theta_ave)):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite")
    if np.any(theta_ave <= 0.0):
        raise ValueError("theta_ave_rad_values must be > 0")
    if np.ptp(x) == 0.0:
        raise ValueError("froude_modified_values must not all be equal: the slope is undetermined")
    y = theta_m / theta_ave
    design = np.column_stack([np.ones_like(x), x])
    (intercept, slope), *_ = np.linalg.lstsq(design, y, rcond=None)
    residuals = y - (intercept + slope * x)
    ssr = float(residuals @ residuals)
    sst = float(((y - y.mean()) ** 2).sum())
    r_squared = 1.0 - ssr / sst if sst > 0.0 else 1.0
    variance = ssr / (x.size - 2)
    covariance = variance * np.linalg.inv(design.T @ design)
    return AngleScalingFit(
        intercept=float(intercept),
        slope=float(slope),
        intercept_stderr=float(math.sqrt(covariance[0, 0])),
        slope_stderr=float(math.sqrt(covariance[1, 1])),
        r_squared=float(r_squared),
        residuals=tuple(float(r) for r in residuals),
        n_points=int(x.size),
    )


@lru_cache(maxsize=1)
def table_i_fit() -> AngleScalingFit:
    """The 001 Fig. 5(a) collapse refitted on 001 Table I: all 18 angles, dry and submerged together.

    x = Fr* (eq 15) with drumflow's library densities (air 1.19, water 997.8 kg/m3), y = theta_m /
    theta_ave with 001 Table III's mu_s, mu_d. The numbers are in docs/models/analytic.md.
    """
    rows = CHEN2024_TABLE_I
    return fit_angle_scaling(
        [row.froude_modified for row in rows],
        [row.angle_of_repose_rad for row in rows],
        [row.theta_ave_rad for row in rows],
    )


def _coefficients(coefficients) -> tuple[float, float]:
    if coefficients is None:
        fit = table_i_fit()
        return fit.intercept, fit.slope
    if isinstance(coefficients, AngleScalingFit):
        return coefficients.intercept, coefficients.slope
    intercept, slope = coefficients
    return float(intercept), float(slope)


def angle_of_repose_estimate_rad(
    omega_rad_s, radius_m, particle_density, fluid_density, mu_s, mu_d, coefficients=None, g=STANDARD_GRAVITY_M_S2
):
    """Dynamic angle of repose theta_m = theta_ave (a + b Fr*) (rad), the 001 Fig. 5(a) scaling.

    theta_ave from :func:`theta_ave_rad`, Fr* from 001 eq 15. ``coefficients``: (a, b) or an
    :class:`AngleScalingFit`; ``None`` uses :func:`table_i_fit` (001 Table I). 001 establishes the
    line for rolling and cascading flows with Fr* in about [0.06, 0.6]; outside it this is an
    extrapolation, and 001 notes the angle falls below the line once the flow cataracts.
    theta_m is 001's *maximum* surface angle, steeper than the mid-chord angle of an S-shaped
    cascading surface.
    """
    intercept, slope = _coefficients(coefficients)
    fr_star = froude_modified(omega_rad_s, radius_m, particle_density, fluid_density, g)
    return theta_ave_rad(mu_s, mu_d) * (intercept + slope * fr_star)


# ---------------------------------------------------------------------------- flowing layer
def inertial_number_from_angle(angle_rad, mu_s, mu_d, inertial_number_i0=DEFAULT_I0):
    """Inertial number I at which mu(I) (001 eq 14) equals tan(angle): I = I0 (t - mu_s)/(mu_d - t).

    mu(I) = mu_s + (mu_d - mu_s) / (I0 / I + 1) is a monotone map of (0, inf) onto (mu_s, mu_d),
    so a steady mu(I) layer inclined at ``angle_rad`` exists only for mu_s < tan(angle) < mu_d;
    outside that range this raises ValueError naming ``angle_rad``. I0 defaults to 0.279 (Jop,
    Forterre & Pouliquen 2006; 001 does not give it).
    """
    tan_angle = np.tan(angle_rad)
    if np.any(tan_angle <= mu_s) or np.any(tan_angle >= mu_d):
        raise ValueError(
            f"angle_rad ({np.degrees(angle_rad)!r} deg) must have mu_s < tan(angle) < mu_d, i.e. lie between "
            f"{math.degrees(math.atan(mu_s)):.2f} and {math.degrees(math.atan(mu_d)):.2f} deg for "
            f"mu_s = {mu_s}, mu_d = {mu_d}: no steady mu(I) layer exists outside"
        )
    if np.any(np.asarray(inertial_number_i0) <= 0.0):
        raise ValueError(f"inertial_number_i0 must be > 0, got {inertial_number_i0!r}")
    return inertial_number_i0 * (tan_angle - mu_s) / (mu_d - tan_angle)


def bagnold_velocity_m_s(height_above_base_m, depth_m, inertial_number, particle_diameter_m, packing_fraction,
                         reduced_gravity_m_s2, angle_rad):
    """Bagnold velocity profile of a uniform mu(I) layer, relative to its base (m/s).

    u(z) = (2/3) (I/d) sqrt(phi g' cos(theta)) (delta^(3/2) - (delta - z)^(3/2)), 0 <= z <= delta,
    from gamma_dot = du/dz = (I/d) sqrt(p/rho_s) and the lithostatic granular pressure
    p = phi rho_s g' cos(theta) (delta - z); g' = g (rho_s - rho_f)/rho_s is the buoyancy-reduced
    gravity. gamma_dot here is du/dz (Jop et al. 2006); note 001 eq 13 writes half of it.
    """
    z = np.clip(height_above_base_m, 0.0, depth_m)
    prefactor = (inertial_number / particle_diameter_m) * np.sqrt(packing_fraction * reduced_gravity_m_s2 * np.cos(angle_rad))
    return (2.0 / 3.0) * prefactor * (depth_m**1.5 - (depth_m - z) ** 1.5)


@dataclass(frozen=True)
class FlowingLayerEstimate:
    """The mu(I) flowing-layer estimate at mid-chord, see :func:`flowing_layer_estimate`."""

    depth_m: float
    angle_rad: float
    inertial_number: float
    half_chord_m: float
    flux_m2_s: float  # omega L^2 / 2, volume per unit drum length (bulk, at the layer's packing)
    surface_velocity_m_s: float  # u(delta) relative to the layer base
    reduced_gravity_m_s2: float

    def to_dict(self) -> dict:
        return asdict(self)


def flowing_layer_estimate(
    omega_rad_s,
    radius_m,
    fill,
    particle_diameter_m,
    particle_density,
    fluid_density,
    mu_s,
    mu_d,
    packing_fraction,
    dynamic_angle_rad=None,
    inertial_number_i0=DEFAULT_I0,
    g=STANDARD_GRAVITY_M_S2,
) -> FlowingLayerEstimate:
    """Estimate the flowing-layer depth delta at mid-chord of a rolling bed -- an estimate, not a solution.

    Inputs may be numpy arrays (broadcast together); the fields are then arrays.

    What it is: a mass balance at the mid-chord plus a uniform mu(I) layer.

    1. Kinematics (mass balance): below the layer the bed turns as a solid body, so the flux
       through the mid-chord is q = |omega| L^2 / 2 per unit drum length, L the half-chord
       (:func:`half_chord_m`). This is the thin-layer form: it neglects delta against L and the
       motion of the layer's base.
    2. The layer is a steady, uniform mu(I) flow inclined at the dynamic angle theta: tau/p = tan
       theta throughout, so I is uniform, I = I0 (tan theta - mu_s)/(mu_d - tan theta) (001 eq 14
       inverted; needs mu_s < tan theta < mu_d). With p = phi rho_s g' cos(theta) (delta - z) and
       du/dz = (I/d) sqrt(p/rho_s), the Bagnold profile (:func:`bagnold_velocity_m_s`) carries
       q = (2/5) (I/d) sqrt(phi g' cos theta) delta^(5/2)
       (integral of (2/3)(delta^(3/2) - (delta - z)^(3/2)) over [0, delta] is (2/3)(3/5) delta^(5/2)).
       g' = g (rho_s - rho_f)/rho_s: the buoyant weight drives and loads a submerged layer (fluid drag
       on the layer is neglected).
    3. Solve for delta = (q / ((2/5)(I/d) sqrt(phi g' cos theta)))^(2/5).

    ``dynamic_angle_rad``: the angle of the surface at mid-chord. ``None`` takes theta_ave =
    atan((mu_s + mu_d)/2) (001 Fig. 5), at which I = I0 exactly. It does not take 001's theta_m (or
    :func:`angle_of_repose_estimate_rad`): theta_m is the *maximum* surface angle, and in 001's thin
    (15 d) drum, where side-wall friction holds the surface up, it exceeds atan(mu_d) in 12 of the 18
    Table I cases, where no mu(I) layer can exist; and as theta_m nears atan(mu_d), I diverges and
    delta would fall with speed. An explicit angle outside (atan mu_s, atan mu_d) raises ValueError.
    Not included: side-wall friction, the curvature of the surface, the variation of I through a
    real layer, the fluid's viscous stress. For 001's dry glass drum (fill 0.252, theta_ave) it gives
    9.8, 12.9 and 17.1 mm (4.9-8.5 d) at 5, 10 and 20 rpm, growing as omega^(2/5) at a fixed angle:
    read it as the thin-layer, uniform-I estimate it is.
    """
    if np.any(np.asarray(packing_fraction) <= 0.0) or np.any(np.asarray(packing_fraction) >= 1.0):
        raise ValueError(f"packing_fraction must lie in (0, 1), got {packing_fraction!r}")
    if np.any(np.asarray(particle_diameter_m) <= 0.0):
        raise ValueError(f"particle_diameter_m must be > 0, got {particle_diameter_m!r}")
    if np.any(np.asarray(fill) <= 0.0) or np.any(np.asarray(fill) >= 1.0):
        raise ValueError(f"fill must lie in (0, 1), got {fill!r}")
    if dynamic_angle_rad is None:
        angle = theta_ave_rad(mu_s, mu_d)
    else:
        angle = dynamic_angle_rad
    try:
        inertial_number = inertial_number_from_angle(angle, mu_s, mu_d, inertial_number_i0)
    except ValueError as exc:
        raise ValueError(f"dynamic_angle_rad: {exc}") from None
    # froude_modified validates rho_s > rho_f >= 0; reuse its checks through the buoyancy factor.
    froude_modified(omega_rad_s, radius_m, particle_density, fluid_density, g)
    reduced_gravity = g * (particle_density - fluid_density) / particle_density
    half_chord = half_chord_m(radius_m, fill)
    flux = 0.5 * np.abs(omega_rad_s) * half_chord**2
    carrying = 0.4 * (inertial_number / particle_diameter_m) * np.sqrt(packing_fraction * reduced_gravity * np.cos(angle))
    depth = (flux / carrying) ** 0.4
    surface_velocity = bagnold_velocity_m_s(
        depth, depth, inertial_number, particle_diameter_m, packing_fraction, reduced_gravity, angle
    )
    return FlowingLayerEstimate(
        depth_m=_float_or_array(depth),
        angle_rad=_float_or_array(angle),
        inertial_number=_float_or_array(inertial_number),
        half_chord_m=_float_or_array(half_chord),
        flux_m2_s=_float_or_array(flux),
        surface_velocity_m_s=_float_or_array(surface_velocity),
        reduced_gravity_m_s2=_float_or_array(reduced_gravity),
    )


def _float_or_array(value):
    """A Python float for scalar input, an ndarray for array input (sweeps evaluate many points)."""
    arr = np.asarray(value, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


def flowing_depth_estimate_m(
    omega_rad_s,
    radius_m,
    fill,
    particle_diameter_m,
    particle_density,
    fluid_density,
    mu_s,
    mu_d,
    packing_fraction,
    dynamic_angle_rad=None,
    inertial_number_i0=DEFAULT_I0,
    g=STANDARD_GRAVITY_M_S2,
) -> float:
    """Flowing-layer depth delta (m) of :func:`flowing_layer_estimate` -- an estimate, see there."""
    return flowing_layer_estimate(
        omega_rad_s, radius_m, fill, particle_diameter_m, particle_density, fluid_density, mu_s, mu_d,
        packing_fraction, dynamic_angle_rad, inertial_number_i0, g,
    ).depth_m


__all__ = [
    "AngleScalingFit",
    "CHEN2024_DRUM_RADIUS_M",
    "CHEN2024_FILL",
    "CHEN2024_TABLE_I",
    "FlowingLayerEstimate",
    "TableIEntry",
    "angle_of_repose_estimate_rad",
    "bagnold_velocity_m_s",
    "fit_angle_scaling",
    "flowing_depth_estimate_m",
    "flowing_layer_estimate",
    "half_chord_m",
    "inertial_number_from_angle",
    "segment_half_angle_rad",
    "table_i_entry",
    "table_i_fit",
    "theta_ave_rad",
]
