"""The sliding lines of Naumenko (2017) ("000") eqs 6-7 and the composed sliding line AB of steps
9-13, which bounds the non-free-fall zone II from below.

Frame 0x1y1 (eqs 6-7): origin at the start of the line (A, or H for the submerged band), x1 along
the free surface before sliding (tilt alpha1, eq 11) pointing down the slope, y1 normal to it into
the bed; Omega, the angle between sigma_max and x1, is the curve parameter; s = +1 is the upper
sign of the printed equations, s = -1 the lower:

    y1 = b sin(alpha1 - phi) sin(2 Omega) / (sin alpha1 - s sin phi sin(2 Omega + alpha1))      (eq 6)
    x1 = 2 b sin(alpha1) sin(alpha1 - phi)/(sin^2 alpha1 - sin^2 phi) {F(Omega) - F(0)}         (eq 7)

Interpretations of the OCR'd text:

* eq 7 is printed correctly: it is the integral of
  dx1/dOmega = 2 b sin(alpha1) sin(alpha1 - phi) (+-cos(phi) + sin(2 Omega + alpha1)) / den^2,
  den = sin(alpha1) -+ sin(phi) sin(2 Omega + alpha1), the same prefactor as dy1/dOmega from eq 6.
  The arctan is evaluated on its continuous branch (atan2 form).
* Families: with the upper sign, eq 6 runs from y1 = 0 to exactly y1 = b (where the line turns
  parallel to x1, at Omega = pi/4 - phi/2); with the lower sign only to
  b sin(alpha1 - phi)/sin(alpha1 + phi) < b, and it runs back towards the wall: it leaves A at the
  angle atan2(1 + sin phi, sin alpha1 - cos phi) (about 85-100 deg) to x1, more than the angle beta
  between x1 and the wall, so it leaves the drum at A unless the fill is about one half or more.
  So the surface band (step 9, 0 <= y1 <= a) is the upper-sign line from A, and by default the
  submerged band (step 11, a <= y1 <= a + b) is the upper-sign expression restarted at H (the only
  one that spans exactly the band width b); the literal "opposite family" reading (lower sign from
  H) is available with ``submerged_band_sign="lower"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from drumflow.models.analytic.three_zone.checks import deg
from drumflow.models.analytic.three_zone.polygons import clip_to_drum

__all__ = [
    "N_SLIDE",
    "SlidingLineAB",
    "omega_at_depth",
    "omega_grid",
    "sign_value",
    "sliding_line_ab",
    "sliding_line_end",
    "sliding_line_local",
]

#: Points of each section (surface band, submerged band) of the sliding line.
N_SLIDE = 161


def sign_value(sign: str | int) -> int:
    """+1 for the upper family ("upper", "+", 1), -1 for the lower ("lower", "-", -1)."""
    if sign in ("upper", "+", 1, +1):
        return 1
    if sign in ("lower", "-", -1):
        return -1
    raise ValueError(f"sign={sign!r} must be 'upper' or 'lower'")


def sliding_line_end(sign: str | int, internal_friction_angle_rad: float) -> float:
    """Omega at which a family of eq 6 reaches its deepest point: pi/4 -+ phi/2."""
    return 0.25 * math.pi - sign_value(sign) * 0.5 * internal_friction_angle_rad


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
    s = sign_value(sign)
    phi = internal_friction_angle_rad
    a1 = alpha1_rad
    if not (phi < a1 < math.pi):
        raise ValueError(
            f"alpha1={deg(a1):.3f} deg must exceed the internal friction angle "
            f"phi={deg(phi):.3f} deg (and stay below 180 deg) for eqs 6-7"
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


def omega_grid(end: float, n: int) -> np.ndarray:
    """n values of Omega from 0 to ``end``, clustered towards the end, where the line turns
    parallel to x1 and x1 grows fastest."""
    xi = np.linspace(0.0, 1.0, n)
    return end * np.sin(0.5 * math.pi * xi)


def omega_at_depth(s: int, alpha1: float, phi: float, width: float, depth: float) -> float:
    """Omega in [0, pi/4 - s phi/2] where eq 6 reaches y1 = depth (monotone there)."""
    end = sliding_line_end(s, phi)

    def f(om):
        return float(sliding_line_local(s, alpha1, phi, width, np.array([om]))[1][0]) - depth

    return float(brentq(f, 0.0, end, xtol=1e-14, rtol=1e-14))



@dataclass(frozen=True)
class SlidingLineAB:
    """The sliding lines of one pattern, in the frame of eqs 6-7 at A and in drum coordinates.

    Attributes:
        e1, e2: unit vectors of x1 (down the free surface before sliding) and y1 (into the bed).
        families_local: {"upper", "lower"}: each family of eqs 6-7 from A over its monotone range,
            in (x1, y1).
        families_xy: the same in drum coordinates, cut where they first leave the drum.
        ab_local: the composed line A-H-B (steps 9-13) in (x1, y1).
        ab_xy_full: the same in drum coordinates, not cut at the wall.
        ab_xy: the same, cut where it first leaves the drum.
        point_h: H, where the surface-band line reaches depth a (or its deepest point).
        surface_band_reached: False when a >= b, so the surface-band line cannot reach depth a.
        note: a remark on the construction, or None.
    """

    e1: np.ndarray
    e2: np.ndarray
    families_local: dict
    families_xy: dict
    ab_local: np.ndarray
    ab_xy_full: np.ndarray
    ab_xy: np.ndarray
    point_h: np.ndarray
    surface_band_reached: bool
    note: str | None


def sliding_line_ab(
    point_a: np.ndarray,
    alpha1: float,
    phi: float,
    a: float,
    b: float,
    radius: float,
    submerged_band_sign: str,
) -> SlidingLineAB:
    """Steps 9-13: the upper-sign line of eq 6 from A down to y1 = a (point H), then the
    ``submerged_band_sign`` family restarted at H over its whole range; both families from A for
    the drawing. ``a``, ``b``: the band widths of eqs 8-9."""
    A = point_a
    e1 = np.array([-math.cos(alpha1), -math.sin(alpha1)])
    e2 = np.array([math.sin(alpha1), -math.cos(alpha1)])

    def to_xy(loc):
        return A[None, :] + loc[:, :1] * e1[None, :] + loc[:, 1:2] * e2[None, :]

    fam_local = {}
    for name, sgn in (("upper", 1), ("lower", -1)):
        om_grid = omega_grid(sliding_line_end(sgn, phi), N_SLIDE)
        x1, y1 = sliding_line_local(sgn, alpha1, phi, b, om_grid)
        fam_local[name] = np.column_stack([x1, y1])
    fam_xy = {k_: clip_to_drum(to_xy(v), radius) for k_, v in fam_local.items()}

    note = None
    surface_band_reached = a < b
    if surface_band_reached:  # step 9: upper sign from A down to y1 = a (point H)
        om_h = omega_at_depth(1, alpha1, phi, b, a)
    else:
        om_h = sliding_line_end(1, phi)
        note = (
            f"a = {a:.4g} m >= b = {b:.4g} m: the surface-band line (upper sign of eq 6) reaches only "
            f"y1 = b, so H is put at its deepest point"
        )
    x1s, y1s = sliding_line_local(1, alpha1, phi, b, omega_grid(om_h, N_SLIDE))
    sub_sign = 1 if submerged_band_sign == "upper" else -1  # step 11, restarted at H
    x1b, y1b = sliding_line_local(
        sub_sign, alpha1, phi, b, omega_grid(sliding_line_end(sub_sign, phi), N_SLIDE)
    )
    ab_local = np.vstack(
        [np.column_stack([x1s, y1s]), np.column_stack([x1s[-1] + x1b[1:], y1s[-1] + y1b[1:]])]
    )
    ab_xy_full = to_xy(ab_local)
    point_h = ab_xy_full[len(x1s) - 1].copy()
    return SlidingLineAB(
        e1=e1,
        e2=e2,
        families_local=fam_local,
        families_xy=fam_xy,
        ab_local=ab_local,
        ab_xy_full=ab_xy_full,
        ab_xy=clip_to_drum(ab_xy_full, radius),
        point_h=point_h,
        surface_band_reached=surface_band_reached,
        note=note,
    )
