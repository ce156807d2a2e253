"""The bed segment at rest and lifted to A: Naumenko (2017) ("000", Eastern-European Journal of
Enterprise Technologies, doi:10.15587/1729-4061.2017.110444) eqs 8-13, steps 5-8.

From the fill kappa, the lifting angle alpha_l (the elevation of point A, where the fill leaves the
wall, above the horizontal through the axis), the specific weight gamma, the internal friction
angle phi and the drum speed omega:

* beta, the half central angle of the bed segment at rest: 2 beta - sin(2 beta) = 2 pi kappa (eq 13);
* alpha1 = alpha_l - beta + pi/2 (eq 11), the tilt of the free surface before sliding (the x1 axis
  of eqs 6-7): at rest the upper end of the bed surface sits at elevation beta - pi/2, so alpha1 is
  the tilt of the bed segment turned rigidly until its upper end reaches A;
* delta = alpha_l/2 - beta (eq 12), the tilt of the surface pressure to the normal of the rest surface;
* p = gamma omega^2 R^2/(2 g) {1 - cos^2 beta / cos^2(beta - alpha_l/2)} (eq 10), printed correctly:
  with rho = gamma/g it is rho omega^2 (R^2 - r_S^2)/2 at the point S of the rest surface at the
  distance r_S = R cos(beta)/cos(delta) from the axis; p > 0 needs 0 < alpha_l < 4 beta;
* a = -p sin(delta) / (gamma sin alpha1) (eq 8) and
  b = p sin(phi) sin(alpha1 - delta) / (gamma sin(alpha1) sin(alpha1 - phi)) (eq 9), the widths of
  the surface and submerged bands; the ``sin alpha`` of the OCR'd denominator of eq 9 is read as
  sin(alpha1).

Also psi_omega = omega / sqrt(g/R), 000's relative rotation velocity (sec. 5). SI units, radians.
"""

from __future__ import annotations

import math

from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.models.analytic.scaling import segment_half_angle_rad
from drumflow.models.analytic.three_zone.checks import deg, require_between, require_finite, require_positive

__all__ = [
    "band_widths",
    "check_geometry",
    "free_surface_tilt",
    "pressure_tilt",
    "relative_speed",
    "solve_beta",
    "surface_pressure",
]


def solve_beta(fill: float) -> float:
    """Half central angle beta of the bed segment at rest (000 eq 13).

    2 beta - sin(2 beta) = 2 pi kappa: the segment of half-angle beta has area
    R^2 (2 beta - sin 2 beta)/2 = kappa pi R^2. The left side grows monotonically on [0, pi]
    (derivative 4 sin^2 beta); the root is :func:`drumflow.models.analytic.scaling.segment_half_angle_rad`
    (Newton, shared with the regime and scaling models); beta -> 0 as kappa -> 0, beta = pi/2 at kappa = 1/2, beta -> pi as kappa -> 1.
    """
    kappa = require_between("fill", fill, 0.0, 1.0)
    return float(segment_half_angle_rad(kappa))


def relative_speed(omega_rad_s: float, radius_m: float, g: float = STANDARD_GRAVITY_M_S2) -> float:
    """Relative rotation velocity psi_omega = omega / sqrt(g/R) (000 sec. 5)."""
    return require_finite("omega_rad_s", omega_rad_s) / math.sqrt(require_positive("g", g) / require_positive("radius_m", radius_m))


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
    g: float = STANDARD_GRAVITY_M_S2,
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
    The ``sin alpha`` printed in the denominator of eq 9 is read as sin(alpha1) (the OCR'd 000 eq 9
    prints it without its subscript).
    gamma is a specific weight (N/m^3), so p/gamma and a, b are lengths.
    """
    phi = internal_friction_angle_rad
    s1 = math.sin(alpha1_rad)
    a = -p_pa * math.sin(delta_rad) / (specific_weight_n_m3 * s1)
    b = p_pa * math.sin(phi) * math.sin(alpha1_rad - delta_rad) / (specific_weight_n_m3 * s1 * math.sin(alpha1_rad - phi))
    return a, b


def check_geometry(R, kappa, beta, phi, alpha_l, alpha1):
    """ValueError unless A lies where eqs 6-10 hold: 0 < alpha_l <= pi/2 (p > 0 in eq 10),
    alpha_l < 2 beta (delta < 0, so a > 0 in eq 8) and alpha1 > phi (sin^2 alpha1 > sin^2 phi in
    eqs 6-9)."""
    if not 0.0 < alpha_l <= 0.5 * math.pi:
        raise ValueError(
            f"lifting_angle_rad={alpha_l!r} ({deg(alpha_l):.2f} deg) must lie in (0, 90] deg: point A "
            f"must be above the horizontal through the axis for eq 10 to give a positive surface "
            f"pressure (fill={kappa:g}, beta={deg(beta):.2f} deg)"
        )
    if not alpha_l < 2.0 * beta:
        raise ValueError(
            f"lifting_angle_rad={alpha_l!r} ({deg(alpha_l):.2f} deg) must be below 2 beta = "
            f"{deg(2 * beta):.2f} deg (fill={kappa:g}) so that delta < 0 and the band width a > 0"
        )
    if not alpha1 > phi:
        raise ValueError(
            f"alpha1 = alpha_l - beta + pi/2 = {deg(alpha1):.3f} deg (lifting_angle_rad={alpha_l!r}, "
            f"fill={kappa:g}) must exceed internal_friction_angle_rad={phi!r} "
            f"({deg(phi):.3f} deg): eqs 6-9 need sin^2(alpha1) > sin^2(phi)"
        )

