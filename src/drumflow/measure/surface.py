"""Free surface, dynamic angle of repose and S-shape (cascading) detection.

Free surface: in every grid column x, the highest height y at which the coarse-grained solid
fraction crosses half the bed's bulk value (linear interpolation between cells). For a bed whose
solid fraction steps from phi_b to 0, a symmetric kernel puts the half-value contour exactly on the
step, so the surface is unbiased by the kernel width.

Dynamic angle of repose, both definitions of SPEC.md:

* ``fit``: the mid-chord straight-line fit -- a least-squares line y = a + b x through the surface
  points whose projection on the chord lies within the central half of the chord (|s| <= L/2, L the
  half-chord where the fitted line meets the drum wall), iterated until the chord is stable;
  angle = atan|b|.
* ``max_local`` (001: "the maximum angle between the local free-surface plane and the horizontal once
  the flow is steady"): local straight-line fits over windows of width 2 W (W = max(3 d, L/5)) slid
  along the chord within |s| <= 0.8 L; the largest local angle.

Both are positive angles. The uncertainty comes from the time series: each frame's surface gives
its own fitted angle; the standard error is std / sqrt(n_eff), n_eff = T / (1 + 2 sum of positive
autocorrelations) (the integrated autocorrelation time of the frame angles).

S-shape: in the chord coordinate u = s / L the surface is fitted by a cubic; the S-index is the
local angle at the middle (u = 0) minus the mean local angle at u = +-0.8. A flat (rolling) surface
has S ~ 0; the S-shaped cascading surface, steep in its middle and flattening at both ends, has S
larger than :data:`S_SHAPE_THRESHOLD_DEG`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: an S-index above this marks an S-shaped (cascading) surface [deg]
S_SHAPE_THRESHOLD_DEG = 5.0
MID_CHORD_FRACTION = 0.5
LOCAL_RANGE_FRACTION = 0.8


def surface_heights(phi: np.ndarray, centers: np.ndarray, level: float) -> np.ndarray:
    """Surface height y_s [m] of every column of ``phi`` [i_x, j_y]: the highest y at which phi
    crosses ``level`` (interpolated); NaN where a column never reaches it."""
    n = phi.shape[1]
    above = phi >= level
    has = above.any(axis=1)
    # highest index j with phi >= level in each column
    j_top = n - 1 - np.argmax(above[:, ::-1], axis=1)
    j_up = np.minimum(j_top + 1, n - 1)
    cols = np.arange(phi.shape[0])
    p0 = phi[cols, j_top]
    p1 = phi[cols, j_up]
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.where(j_up > j_top, (p0 - level) / (p0 - p1), 0.0)
    h = centers[1] - centers[0]
    y = centers[j_top] + np.clip(frac, 0.0, 1.0) * h
    return np.where(has, y, np.nan)


@dataclass(frozen=True)
class ChordFit:
    """A straight surface line y = intercept + slope x and its chord in a drum of radius R."""

    slope: float
    intercept: float
    x_ends: tuple[float, float]
    half_chord_m: float
    mid: tuple[float, float]

    @property
    def angle_rad(self) -> float:
        return math.atan(abs(self.slope))

    @property
    def direction(self) -> np.ndarray:
        """Unit vector along the line, pointing towards +x."""
        return np.array([1.0, self.slope]) / math.hypot(1.0, self.slope)

    @property
    def downhill(self) -> np.ndarray:
        e = self.direction
        return -e if self.slope > 0 else e

    @property
    def inward_normal(self) -> np.ndarray:
        """Unit normal to the line pointing down into the bed."""
        e = self.direction
        return np.array([e[1], -e[0]])

    @property
    def centre_distance_m(self) -> float:
        """Signed distance of the drum axis above the line (positive: axis above the surface)."""
        return -self.intercept / math.hypot(1.0, self.slope)

    def chord_coordinate(self, x: np.ndarray) -> np.ndarray:
        """s [m] along the chord from its midpoint, for a point of the line at abscissa x."""
        return (x - self.mid[0]) * math.hypot(1.0, self.slope)


def _line_circle(slope: float, intercept: float, R: float):
    # (1 + b^2) x^2 + 2 a b x + a^2 - R^2 = 0
    A, B, C = 1.0 + slope * slope, 2.0 * intercept * slope, intercept * intercept - R * R
    disc = B * B - 4 * A * C
    if disc <= 0:
        return None
    r = math.sqrt(disc)
    return (-B - r) / (2 * A), (-B + r) / (2 * A)


def _chord(slope, intercept, R) -> ChordFit | None:
    ends = _line_circle(slope, intercept, R)
    if ends is None:
        return None
    xm = 0.5 * (ends[0] + ends[1])
    half = 0.5 * (ends[1] - ends[0]) * math.hypot(1.0, slope)
    return ChordFit(slope, intercept, ends, half, (xm, intercept + slope * xm))


def fit_chord(x: np.ndarray, ys: np.ndarray, radius_m: float, fraction: float = MID_CHORD_FRACTION,
              iterations: int = 6) -> ChordFit | None:
    """The mid-chord straight-line fit of surface points (x, ys) (module docstring); None when fewer
    than three valid points or the line misses the drum."""
    ok = np.isfinite(ys)
    x, ys = x[ok], ys[ok]
    if len(x) < 3:
        return None
    sel = np.ones(len(x), bool)
    fit = None
    for _ in range(iterations):
        if sel.sum() < 3:
            break
        b, a = np.polyfit(x[sel], ys[sel], 1)
        new = _chord(b, a, radius_m)
        if new is None:
            return fit
        fit = new
        s = fit.chord_coordinate(x)
        new_sel = np.abs(s) <= fraction * fit.half_chord_m
        if np.array_equal(new_sel, sel):
            break
        sel = new_sel
    return fit


def max_local_angle(x: np.ndarray, ys: np.ndarray, chord: ChordFit, window_m: float,
                    fraction: float = LOCAL_RANGE_FRACTION) -> float:
    """Largest local surface angle [rad]: straight-line fits over windows of half-width
    ``window_m`` (along the chord) centred every half window within |s| <= fraction L."""
    ok = np.isfinite(ys)
    x, ys = x[ok], ys[ok]
    s = chord.chord_coordinate(x)
    lim = fraction * chord.half_chord_m
    best = 0.0
    for c in np.arange(-lim + window_m, lim - window_m + 1e-12, 0.5 * window_m):
        sel = np.abs(s - c) <= window_m
        if sel.sum() >= 3:
            b = np.polyfit(x[sel], ys[sel], 1)[0]
            best = max(best, math.atan(abs(b)))
    return best if best > 0 else chord.angle_rad


def s_shape_index_deg(x: np.ndarray, ys: np.ndarray, chord: ChordFit) -> float:
    """S-index [deg]: local angle of a cubic fit at the chord middle minus the mean at u = +-0.8."""
    ok = np.isfinite(ys)
    x, ys = x[ok], ys[ok]
    xm = chord.mid[0]
    xl = 0.5 * (chord.x_ends[1] - chord.x_ends[0])
    u = (x - xm) / xl
    sel = np.abs(u) <= 0.9
    if sel.sum() < 6:
        return 0.0
    c = np.polyfit(u[sel], ys[sel], 3)
    dc = np.polyder(c)
    sign = 1.0 if chord.slope >= 0 else -1.0

    def ang(uu):
        return math.degrees(math.atan(sign * np.polyval(dc, uu) / xl))

    return ang(0.0) - 0.5 * (ang(-0.8) + ang(0.8))


def autocorrelation_n_eff(values: np.ndarray) -> float:
    """Effective number of independent samples T / (1 + 2 sum_k rho_k), summing the positive
    autocorrelations rho_k until the first non-positive one."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    T = len(v)
    if T < 3 or np.var(v) == 0:
        return float(T)
    d = v - v.mean()
    tau = 1.0
    for k in range(1, T // 2):
        rho = float(np.dot(d[:-k], d[k:]) / np.dot(d, d))
        if rho <= 0:
            break
        tau += 2.0 * rho
    return max(1.0, T / tau)


@dataclass(frozen=True)
class SurfaceResult:
    x: np.ndarray
    heights: np.ndarray
    chord: ChordFit
    angle_fit_deg: float
    angle_max_local_deg: float
    s_index_deg: float
    frame_angles_deg: np.ndarray
    angle_std_deg: float
    angle_stderr_deg: float
    n_eff: float
    rises_towards_positive_x: bool

    @property
    def s_shaped(self) -> bool:
        return self.s_index_deg > S_SHAPE_THRESHOLD_DEG


def measure_surface(phi: np.ndarray, frame_phi: np.ndarray, centers: np.ndarray, radius_m: float,
                    phi_bulk: float, particle_diameter_m: float) -> SurfaceResult | None:
    """Surface, both angles, S-index and the time-series uncertainty of the fitted angle."""
    level = 0.5 * phi_bulk
    ys = surface_heights(phi, centers, level)
    chord = fit_chord(centers, ys, radius_m)
    if chord is None:
        return None
    window = max(3.0 * particle_diameter_m, chord.half_chord_m / 5.0)
    ang_local = max_local_angle(centers, ys, chord, window)
    frame_angles = []
    for fp in frame_phi:
        c = fit_chord(centers, surface_heights(fp, centers, level), radius_m)
        frame_angles.append(math.degrees(c.angle_rad) if c is not None else np.nan)
    fa = np.array(frame_angles)
    good = fa[np.isfinite(fa)]
    std = float(np.std(good, ddof=1)) if len(good) > 1 else 0.0
    n_eff = autocorrelation_n_eff(good)
    return SurfaceResult(
        x=centers, heights=ys, chord=chord, angle_fit_deg=math.degrees(chord.angle_rad),
        angle_max_local_deg=math.degrees(ang_local), s_index_deg=s_shape_index_deg(centers, ys, chord),
        frame_angles_deg=fa, angle_std_deg=std, angle_stderr_deg=std / math.sqrt(n_eff) if len(good) > 1 else 0.0,
        n_eff=n_eff, rises_towards_positive_x=chord.slope > 0,
    )
