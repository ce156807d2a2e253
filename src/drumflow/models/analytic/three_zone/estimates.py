"""Estimates of what Naumenko (2017) ("000") takes from photographs of the drum (step 3: the lifting
angle alpha_l; step 19: the normal sections R03, h, alpha3 of the sliding layer), and a stand-in
dynamic angle of repose and flowing depth when no 001 scaling is supplied.

None of these is from a source; each says so in its docstring and in the pattern's
``estimated_inputs``. Replace them by measurements (or, for the angle and depth, by the scalings of
Chen et al. (2024), "001", :mod:`drumflow.models.analytic.scaling`) where available.

* lifting angle: alpha_l = e_theta + min(psi^2, 1)/2 (pi/2 - e_theta), e_theta = theta + beta - pi/2
  the end of the area-preserving chord at the dynamic angle theta on the wall;
* sections: on a semi-elliptic layer h(x) = 2 h_mid sqrt(f (1 - f)) under the straight surface CD;
* heuristic angle phi + 12 deg tanh(psi/0.3) and depth 0.7 L (psi^2 d/R)^(1/4), L = R sin(beta).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.models.analytic.three_zone.bed import check_geometry, free_surface_tilt, solve_beta
from drumflow.models.analytic.three_zone.checks import deg, require_between, require_finite, require_positive
from drumflow.models.analytic.three_zone.free_surface import FreeSurface, build_surface, stream_speed
from drumflow.models.analytic.three_zone.layer import LayerSection

__all__ = [
    "EstimatedInputs",
    "estimate_inputs",
    "estimate_lifting_angle",
    "estimate_sections",
    "heuristic_surface_estimate",
    "max_mid_depth",
    "semi_ellipse",
]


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




def heuristic_surface_estimate(
    radius_m: float,
    fill: float,
    internal_friction_angle_rad: float,
    omega_rad_s: float,
    particle_diameter_m: float,
    g: float = STANDARD_GRAVITY_M_S2,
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
    R = require_positive("radius_m", radius_m)
    phi = require_between("internal_friction_angle_rad", internal_friction_angle_rad, 0.0, 0.5 * math.pi)
    om = require_positive("omega_rad_s", omega_rad_s)
    d = require_positive("particle_diameter_m", particle_diameter_m)
    gg = require_positive("g", g)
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


def semi_ellipse(frac: np.ndarray, depth: float) -> np.ndarray:
    """Layer thickness 2 depth sqrt(f (1 - f)) at the fraction f of CD: ``depth`` at mid-layer,
    zero at C and D (the mass balance of a layer with uniform shear rate, h ~ sqrt(x (L - x)))."""
    return 2.0 * depth * np.sqrt(np.clip(frac * (1.0 - frac), 0.0, None))


def estimate_sections(sf: FreeSurface, depth: float, theta: float, n_sections: int) -> tuple[LayerSection, ...]:
    """``n_sections`` sections of a semi-elliptic layer of mid depth ``depth`` under CD, from 1/4 to
    3/4 of CD (one at 1/2), each inclined at theta with its base O3 at depth h below CD."""
    R = sf.radius
    if n_sections < 1:
        raise ValueError(f"n_sections={n_sections!r} must be >= 1")
    fr = np.array([0.5]) if n_sections == 1 else np.linspace(0.25, 0.75, n_sections)
    s = sf.s_c + fr * (sf.s_d - sf.s_c)
    h = semi_ellipse(fr, depth)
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


def max_mid_depth(sf: FreeSurface, n_sections: int) -> float:
    """Largest mid-layer depth whose semi-elliptic layer keeps every estimated section's base
    inside the drum."""
    fr = np.array([0.5]) if n_sections == 1 else np.linspace(0.25, 0.75, n_sections)
    s = sf.s_c + fr * (sf.s_d - sf.s_c)
    room = np.sqrt(np.clip(sf.radius**2 - s * s, 0.0, None)) - sf.c
    return float(np.min(room / semi_ellipse(fr, 1.0)))


def estimate_inputs(
    radius_m: float,
    fill: float,
    internal_friction_angle_rad: float,
    omega_rad_s: float,
    angle_of_repose_rad: float,
    flowing_depth_m: float,
    n_sections: int = 3,
    g: float = STANDARD_GRAVITY_M_S2,
    lifting_angle_rad: float | None = None,
) -> EstimatedInputs:
    """Estimate alpha_l and the layer sections from the dynamic angle of repose and the mid-layer
    flowing depth (from the 001 scalings, a measurement or :func:`heuristic_surface_estimate`).

    * alpha_l: :func:`estimate_lifting_angle` (unless given);
    * the free surface: straight at the dynamic angle, positioned so that the bed keeps the area
      kappa pi R^2, with the parabola AC from A (see :mod:`.free_surface`);
    * the layer thickness along CD: a semi-ellipse with the given depth at mid-layer (the mass
      balance of a layer with uniform shear rate, h ~ sqrt(x (L - x))), zero at C and D;
    * sections at 1/4, 1/2, 3/4 of CD (n_sections points from 1/4 to 3/4), alpha3 = the dynamic
      angle, R03 the radius of the base point at depth h below CD.
    """
    R = require_positive("radius_m", radius_m)
    kappa = require_between("fill", fill, 0.0, 1.0)
    phi = require_between("internal_friction_angle_rad", internal_friction_angle_rad, 0.0, 0.5 * math.pi)
    om = require_positive("omega_rad_s", omega_rad_s)
    theta = require_between("angle_of_repose_rad", angle_of_repose_rad, 0.0, 0.5 * math.pi)
    depth = require_positive("flowing_depth_m", flowing_depth_m)
    gg = require_positive("g", g)
    beta = solve_beta(kappa)
    psi = om / math.sqrt(gg / R)
    notes = []
    if lifting_angle_rad is None:
        alpha_l = estimate_lifting_angle(kappa, theta, psi)
        notes.append(
            f"lifting angle estimated: chord end {deg(theta + beta - 0.5 * math.pi):.2f} deg raised by "
            f"min(psi^2,1)/2 of the arc to the top -> {deg(alpha_l):.2f} deg"
        )
    else:
        alpha_l = require_finite("lifting_angle_rad", lifting_angle_rad)
    alpha1 = free_surface_tilt(alpha_l, beta)
    check_geometry(R, kappa, beta, phi, alpha_l, alpha1)
    sf = build_surface(R, beta, theta, alpha_l, stream_speed(om, R, alpha_l, gg), gg)
    sections = estimate_sections(sf, depth, theta, int(n_sections))
    notes.append(
        f"{len(sections)} section(s) estimated on a semi-elliptic layer of mid depth {depth:.4g} m, "
        f"alpha3 = {deg(theta):.2f} deg"
    )
    return EstimatedInputs(
        lifting_angle_rad=float(alpha_l),
        sections=sections,
        surface_angle_rad=float(theta),
        flowing_depth_m=float(depth),
        estimated=True,
        notes=tuple(notes),
    )


