"""The sliding layer, zone III of Naumenko (2017) ("000"): its normal sections and the velocity
profiles across them and along the radius below them, eqs 14-22 and steps 18-28.

For a section with base O3 at the radius R03 from the axis, thickness h and base inclination alpha3:

* V03 = omega R03 (eq 21), the speed of the quasi-solid body at O3; Vs = omega R (eq 22) at the wall;
* V_x3a = omega (R^2 - R03^2)/(2 h) (eq 20), the mean layer velocity (the flux of the quasi-solid
  body below the section, int_{R03}^{R} omega r dr, passes through the layer);
* V_x3(y3) = sign(A) sqrt|A|, A = k W y3 - V03^2, k = 2 sin(alpha3) cos(phi)/(1 - sin(phi)) (eq 14),
  read as a signed square root: the base moves up with the drum (V_x3(0) = -V03), the surface down
  the slope;
* W, the "conditional total vertical acceleration", is the largest real root of the cubic
  W^3 + q W^2 + m W + n = 0 obtained from "mean of (14) over 0..h equals V_x3a" (eq 20), with
  d = k h, c = -2/(3 d) and q, m, n of eqs 17-19, solved by Cardano's formula (eqs 15-16); in eq 15
  the -q/3 stands outside both cube roots;
* below O3, along the radius, the quasi-solid profile is linear from V03 at R03 to Vs at R (step 28).

Velocities along the layer are positive down the slope (the flow direction x3). SI units, radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, Mapping

import numpy as np

__all__ = [
    "N_PROFILE",
    "LayerSection",
    "SectionProfile",
    "cubic_largest_real_root",
    "layer_mean_velocity",
    "layer_profile_constants",
    "layer_velocity",
    "section_profile",
    "solve_w",
]

#: Points of each velocity profile across the layer.
N_PROFILE = 65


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
    y3 = np.linspace(0.0, h, N_PROFILE)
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

