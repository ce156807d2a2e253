"""Free surface, dynamic angle of repose and S-shape (cascading) detection: the one surface and
angle module of every source (particles, continuum fields, images); the line fits and the local
angle themselves are the array primitives of :mod:`drumflow.core.surface`.

Free surface: in every grid column x, the highest height y at which the coarse-grained solid
fraction crosses half the bed's bulk value (linear interpolation between cells). For a bed whose
solid fraction steps from phi_b to 0, a symmetric kernel puts the half-value contour exactly on the
step, so the surface is unbiased by the kernel width.

Dynamic angle of repose, both definitions (Chen et al. (2024), 001):

* ``fit``: the mid-chord straight-line fit -- a least-squares line y = a + b x through the surface
  points whose projection on the chord lies within the central half of the chord (|s| <= L/2, L the
  half-chord where the fitted line meets the drum wall), iterated until the chord is stable;
  angle = atan|b|.
* ``max_local`` (Chen et al. (2024): "the maximum angle between the local free-surface plane and
  the horizontal once the flow is steady"): local straight-line fits over windows of width 2 W (W = max(3 d, L/5)) slid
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

from drumflow.core.statistics import autocorrelation_n_eff
from drumflow.core.surface import ChordFit, fit_chord, max_local_angle, s_shape_index_deg

#: an S-index above this marks an S-shaped (cascading) surface [deg]
S_SHAPE_THRESHOLD_DEG = 5.0
#: grains (cells) more than this many particle diameters above the fitted free surface are
#: detached from the bed: the regime's cataracting test and zone II of :mod:`.zones`
DETACHED_HEIGHT_DIAMETERS = 3.0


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


__all__ = ["ChordFit", "S_SHAPE_THRESHOLD_DEG", "SurfaceResult", "autocorrelation_n_eff", "fit_chord",
           "max_local_angle", "measure_surface", "s_shape_index_deg", "surface_heights"]
