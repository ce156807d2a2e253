"""The free surface of the bed in the three-zone pattern of Naumenko (2017) ("000"): the stream AC
that bounds the non-free-fall zone II from above (step 15) and the straight surface CD of the sliding
layer, placed so that the bed keeps its area kappa pi R^2.

000 takes the free surface from a photograph; drumflow constructs it
(docs/models/analytic-pattern.md):

* the stream leaves A (elevation alpha_l on the wall) horizontally with a fraction
  :data:`STREAM_SPEED_FRACTION` of the horizontal wall speed there, v = f omega R sin(alpha_l)
  (drumflow's choice: the vertical component of the wall velocity is taken up by the bed behind
  it, a non-free fall), and falls under gravity: AC is the parabola y2 = g x2^2 / (2 v^2) in the
  frame 0x2y2 (origin A, x2 horizontal towards the drum's inside, y2 downwards);
* C is where it lands on the straight surface CD at the surface angle theta; CD is lowered until the
  area below A-C-D is the segment area R^2 (2 beta - sin 2 beta)/2 = kappa pi R^2 (eq 13), found by
  Brent's method (the area falls monotonically as CD is lowered);
* a stream that overshoots the bed is slowed by halves, down to a vertical drop from A.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.models.analytic.three_zone.checks import deg
from drumflow.models.analytic.three_zone.polygons import ARC_STEP_RAD, polygon_area

__all__ = [
    "N_STREAM",
    "STREAM_SPEED_FRACTION",
    "FreeSurface",
    "bed_ring",
    "build_surface",
    "build_surface_at_speed",
    "stream_speed",
    "surface_area",
    "surface_at",
]

#: Points of the free surface AC of zone II.
N_STREAM = 41
#: Fraction of the horizontal wall speed at A kept by the stream AC of zone II (drumflow's choice).
STREAM_SPEED_FRACTION = 0.25


@dataclass
class FreeSurface:
    """The free surface A-C-D of one pattern: the stream AC (a parabola) and the straight CD.

    ``valid`` is False when the stream does not land on CD inside the drum; then C = A and the
    trajectory is the point A alone.
    """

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


def stream_speed(omega_rad_s: float, radius_m: float, lifting_angle_rad: float, g: float = STANDARD_GRAVITY_M_S2) -> float:
    """Horizontal speed of the stream leaving A (the free surface AC of zone II, step 15), m/s.

    The stream keeps a fraction STREAM_SPEED_FRACTION of the horizontal component of the wall
    velocity at A, omega R sin(alpha_l), and falls from A under gravity; the vertical component of
    the wall velocity is taken up by the bed behind it (a non-free fall). AC is then the parabola
    y2 = g x2^2 / (2 v^2) in the frame 0x2y2 (origin A, x2 horizontal towards the drum's inside,
    y2 downwards).
    """
    return STREAM_SPEED_FRACTION * omega_rad_s * radius_m * math.sin(lifting_angle_rad)


def surface_at(R, theta, alpha_l, speed, g, c):
    """The free surface with CD at n_in . X = c (angle theta) and the stream from A at ``speed``."""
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
        return FreeSurface(R, theta, alpha_l, speed, g, c, n_in, tau, A, A.copy(), D, float(tau @ A), s_d,
                        theta_d, A[None, :].copy(), False)
    t_c = (-qb + math.sqrt(disc)) / (2.0 * qa)
    t = np.linspace(0.0, t_c, N_STREAM)[:, None]
    traj = A[None, :] + speed * t * vdir[None, :] - 0.5 * g * t * t * np.array([0.0, 1.0])[None, :]
    C = traj[-1].copy()
    # put C exactly on CD
    C = C + (c - float(n_in @ C)) * n_in
    traj[-1] = C
    s_c = float(tau @ C)
    r = np.hypot(traj[1:, 0], traj[1:, 1])
    valid = bool(np.all(r <= R * (1.0 + 1e-12))) and -s_d <= s_c < s_d
    return FreeSurface(R, theta, alpha_l, speed, g, c, n_in, tau, A, C, D, s_c, s_d, theta_d, traj, valid)


def surface_area(sf: FreeSurface) -> float:
    """Area of the bed below the free surface: D -> wall arc -> A -> stream AC -> C -> D."""
    ring = np.vstack([sf.D[None, :], sf.trajectory])  # D -> A (wall arc), A -> C (stream), C -> D
    dth = sf.alpha_l - sf.theta_d
    return polygon_area(ring) + 0.5 * sf.radius**2 * (dth - math.sin(dth))


class _Overshoot(ValueError):
    """The stream leaving A does not land on the straight surface inside the drum."""


def build_surface(R: float, beta: float, theta: float, alpha_l: float, speed: float, g: float) -> FreeSurface:
    """:func:`build_surface_at_speed`, halving the stream speed (down to a vertical drop from A)
    when the stream would overshoot the bed; the speed used is ``FreeSurface.speed``."""
    err = None
    for v in [speed * 0.5**i for i in range(8)] + [0.0]:
        try:
            return build_surface_at_speed(R, beta, theta, alpha_l, v, g)
        except _Overshoot as exc:
            err = exc
    raise ValueError(str(err))


def build_surface_at_speed(R: float, beta: float, theta: float, alpha_l: float, speed: float, g: float) -> FreeSurface:
    """Position the straight surface CD (angle theta) so that the bed below the free surface A-C-D
    has the area kappa pi R^2 exactly; AC is the trajectory of the stream leaving A along the wall
    horizontally at ``speed`` (a parabola), C where it lands on CD. The area decreases monotonically as CD is
    lowered, so the position is bracketed and found by Brent's method."""
    target = 0.5 * R * R * (2.0 * beta - math.sin(2.0 * beta))
    n_in = np.array([math.sin(theta), -math.cos(theta)])
    A = R * np.array([math.cos(alpha_l), math.sin(alpha_l)])
    c_a = float(n_in @ A)  # CD through A

    def f(c):
        sf = surface_at(R, theta, alpha_l, speed, g, c)
        if not sf.valid:
            raise _Overshoot(
                f"the stream leaving A (lifting angle {deg(alpha_l):.2f} deg, speed {speed:.4g} m/s) "
                f"does not land on the free surface inside the drum (surface angle {deg(theta):.2f} deg); "
                f"at speed 0 this means A is too low on the wall for the surface angle and fill"
            )
        return surface_area(sf) - target

    f_lo = f(c_a)
    if f_lo < 0.0:
        raise ValueError(
            f"lifting_angle_rad={alpha_l!r} ({deg(alpha_l):.2f} deg) is too small for the surface angle "
            f"{deg(theta):.2f} deg and fill (beta={deg(beta):.2f} deg): A lies below the upper end "
            f"{deg(theta + beta - 0.5 * math.pi):.2f} deg of the area-preserving free surface"
        )
    if f_lo == 0.0:
        return surface_at(R, theta, alpha_l, speed, g, c_a)
    lo = c_a
    hi = min(max(lo, R * math.cos(beta)) + 0.01 * R, 0.5 * (lo + R))
    f_hi = f(hi)
    while f_hi > 0.0:
        lo, hi = hi, 0.5 * (hi + R) if hi + 0.05 * R >= R else hi + 0.05 * R
        if R - hi < 1e-9 * R:
            raise ValueError("cannot place the free surface so that the bed area equals kappa pi R^2")
        f_hi = f(hi)
    c = brentq(f, lo, hi, xtol=1e-15 * R, rtol=4.0 * np.finfo(float).eps, maxiter=200)
    return surface_at(R, theta, alpha_l, speed, g, c)


def bed_ring(sf: FreeSurface) -> tuple[np.ndarray, np.ndarray, dict]:
    """Bed polygon (counter-clockwise): D -> wall arc -> A -> stream AC -> C -> straight CD -> D."""
    R = sf.radius
    k0 = math.floor(sf.theta_d / ARC_STEP_RAD) + 1
    k1 = math.ceil(sf.alpha_l / ARC_STEP_RAD) - 1
    ang = np.arange(k0, k1 + 1) * ARC_STEP_RAD
    ang = ang[(ang > sf.theta_d + 1e-9) & (ang < sf.alpha_l - 1e-9)]
    arc_pts = R * np.column_stack([np.cos(ang), np.sin(ang)])
    ring = np.vstack([sf.D[None, :], arc_pts, sf.trajectory])
    n_arc_edges = len(arc_pts) + 1
    arc = np.zeros(len(ring), dtype=bool)
    arc[:n_arc_edges] = True
    idx = {"D": 0, "A": n_arc_edges, "C": len(ring) - 1}
    return ring, arc, idx


