"""Surface-angle primitives on plain arrays, shared by the models (steady-state monitors) and the
measurement layer (:mod:`drumflow.measure.surface`): the one place where the angles of a free
surface given as points (x, y) [m] in drum coordinates (axis at the origin, y up) are computed.

Two straight-line definitions exist, for two purposes; both are kept, each with its own arithmetic:

* :func:`mid_chord_line` -- the steady-state monitor of a model: one least-squares line
  y = a + b x (``np.polyfit``, degree 1) through the points whose abscissa lies within
  ``fraction`` (0.6) of the half-extent of all the points from their midpoint,
  |x - x_c| <= 0.6 (x_max - x_min) / 2 with x_c = (x_max + x_min) / 2.
* :func:`fit_chord` -- the measured dynamic angle of repose (Chen et al. (2024)'s "mid-chord
  fit"): a least-squares line through the points whose projection on the chord lies within the
  central half of the chord, |s| <= L / 2 (L the half-chord where the line meets the drum wall of
  radius R), iterated until the selected points no longer change; angle = atan|b|.

and one local definition:

* :func:`max_local_angle` -- the maximum local angle of Chen et al. (2024) ("the maximum angle
  between the local free-surface plane and the horizontal once the flow is steady"): straight-line
  fits over windows of half-width W along the chord, centred every W / 2 within |s| <= 0.8 L; the
  largest angle atan|b|.

:func:`s_shape_index_deg` measures how S-shaped the surface is (local angle of a cubic at the chord
middle minus the mean at u = s / L = +-0.8). Nothing here reads a file, a grid or a case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: fraction of the points' half-extent used by :func:`mid_chord_line` (the models' monitor)
MONITOR_CHORD_FRACTION = 0.6
#: fraction of the half-chord L used by :func:`fit_chord` (|s| <= 0.5 L)
MID_CHORD_FRACTION = 0.5
#: the windows of :func:`max_local_angle` stay within |s| <= 0.8 L
LOCAL_RANGE_FRACTION = 0.8


def mid_chord_line(x, y, fraction: float = MONITOR_CHORD_FRACTION) -> tuple[float, float]:
    """(slope b, intercept a) of ``np.polyfit`` of degree 1 through the points (x, y) with
    |x - x_c| <= fraction * (x_max - x_min) / 2, x_c the midpoint of the points' extent (module
    docstring); (nan, nan) when fewer than 3 points are given or selected."""
    x = np.asarray(x)
    y = np.asarray(y)
    if len(x) < 3:
        return math.nan, math.nan
    centre = 0.5 * (x.max() + x.min())
    half = 0.5 * (x.max() - x.min())
    mid = np.abs(x - centre) <= fraction * half
    if mid.sum() < 3:
        return math.nan, math.nan
    slope, intercept = np.polyfit(x[mid], y[mid], 1)
    return float(slope), float(intercept)


def column_crossings(xc: np.ndarray, yc: np.ndarray, h: float, phi: np.ndarray, threshold: float,
                     active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Surface points of a solid-fraction field ``phi[j, i]`` on cell centres (xc[i], yc[j]) of
    spacing ``h``: in every column, the crossing of ``threshold`` between its highest active cell
    above the threshold and the active cell over it (linear interpolation); a column whose top
    cell above the threshold has no active cell over it gives no point. The models' monitors use
    these points with :func:`mid_chord_line`."""
    xs, ys = [], []
    ny = phi.shape[0]
    for i in range(phi.shape[1]):
        col = phi[:, i]
        js = np.nonzero(active[:, i] & (col > threshold))[0]
        if js.size == 0:
            continue
        top = int(js.max())
        if top + 1 < ny and active[top + 1, i]:
            f = (col[top] - threshold) / max(col[top] - col[top + 1], 1e-12)
            xs.append(xc[i])
            ys.append(yc[top] + f * h)
    return np.array(xs), np.array(ys)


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

    def height_above(self, x, y):
        """Signed distance [m] of the points (x, y) above the line (negative: below, in the bed)."""
        return (np.asarray(y) - (self.intercept + self.slope * np.asarray(x))) / math.hypot(1.0, self.slope)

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


def chord_of_line(slope: float, intercept: float, radius_m: float) -> ChordFit | None:
    """The chord that the line y = intercept + slope x cuts in the drum circle; None if it misses."""
    ends = _line_circle(slope, intercept, radius_m)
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
        new = chord_of_line(b, a, radius_m)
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


__all__ = ["ChordFit", "LOCAL_RANGE_FRACTION", "MID_CHORD_FRACTION", "MONITOR_CHORD_FRACTION", "chord_of_line",
           "column_crossings", "fit_chord", "max_local_angle", "mid_chord_line", "s_shape_index_deg"]
