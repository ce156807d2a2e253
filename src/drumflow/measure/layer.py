"""Flowing layer: depth, zero-velocity interface, the centre-normal velocity profile, surface
velocity and the kinematic balance.

Along normals to the fitted surface line (stations s along the chord, |s| <= 0.8 L), the coarse-
grained fields are sampled (bilinear) at depths zeta measured from the line into the bed. On each
normal the measured surface is the zeta where phi crosses half the bulk value, and the velocity
component along the surface, u_t = u . t (t the downhill unit vector), is followed downwards.

* Zero-velocity interface (the active/passive interface of 001): the first depth below the surface
  where u_t changes sign from downhill (> 0) to uphill (<= 0), interpolated. In the **lab frame**,
  because there the passive bed below a surface that lies below the drum axis moves uphill
  (u_t = omega r.n < 0) while the layer flows downhill, so u_t has exactly one sign change on each
  normal; in the drum's rotating frame the whole passive region has u ~ 0 and no sign change exists.
  When the surface lies above the axis (fill > 1/2) part of the passive bed moves downhill in the lab
  frame; there the drum-frame tangential velocity u_t - (omega x r).t is used instead (the first
  depth where it falls to zero), and the result records ``frame = "drum"``.
* Flowing-layer depth (001): the largest distance from the free surface to that interface over the
  stations.
* Velocity profile along the line through the drum centre normal to the surface (003 Fig. 5): the
  normal at the chord midpoint (the foot of the perpendicular from the axis), from above the surface
  to the wall: u_t, u_n, phi, theta.
* Surface velocity: u_t at the measured surface point of each station; the maximum is
  ``surface_velocity_max_m_s``.
* Kinematic balance (mass conservation): below the layer the bed turns as a solid body, so the flux
  through the mid-chord normal, per unit axial length and in bulk-equivalent volume, is
  Q_down = int (phi / phi_b) max(u_t, 0) dzeta, which must equal Q_up = int (phi / phi_b)
  max(-u_t, 0) dzeta, and both are close to omega L^2 / 2 (exact for a thin layer:
  Q_up = omega (R^2 - r_0^2) / 2 with r_0 the interface's distance from the axis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np
from scipy import ndimage

from drumflow.measure.coarse_grain import CrossSectionFields
from drumflow.measure.surface import ChordFit

STATION_FRACTION = 0.8


def _sample(field: np.ndarray, fields: CrossSectionFields, x, y) -> np.ndarray:
    ix, iy = fields.grid.to_index(x, y)
    return ndimage.map_coordinates(np.nan_to_num(field), [ix, iy], order=1, mode="constant", cval=0.0)


def _first_crossing(z: np.ndarray, v: np.ndarray, start: int) -> Optional[float]:
    """First depth z > z[start] where v goes from > 0 to <= 0 (linear interpolation)."""
    pos = False
    for k in range(start, len(v)):
        if v[k] > 0:
            pos = True
        elif pos:
            a, b = v[k - 1], v[k]
            return float(z[k - 1] + (z[k] - z[k - 1]) * a / (a - b))
    return None


@dataclass(frozen=True)
class NormalLine:
    s: float
    depth: np.ndarray  # zeta from the fitted line [m], positive into the bed
    x: np.ndarray
    y: np.ndarray
    phi: np.ndarray
    u_t: np.ndarray
    u_n: np.ndarray
    theta: np.ndarray
    surface_depth: Optional[float]
    zero_depth: Optional[float]
    surface_velocity: Optional[float]


def _normal_line(fields, chord: ChordFit, s: float, omega: float, phi_bulk: float, frame: str, dz: float):
    R = fields.grid.radius_m
    e, t, n_in = chord.direction, chord.downhill, chord.inward_normal
    p0 = np.array(chord.mid) + s * e
    # from 4 kernel widths above the line to the wall
    b = float(p0 @ n_in)
    c2 = float(p0 @ p0) - R * R
    zmax = -b + math.sqrt(max(b * b - c2, 0.0))
    z = np.arange(-4.0 * fields.kernel_width_m, zmax, dz)
    x, y = p0[0] + z * n_in[0], p0[1] + z * n_in[1]
    phi = _sample(fields.solid_fraction, fields, x, y)
    ux = _sample(fields.velocity[0], fields, x, y)
    uy = _sample(fields.velocity[1], fields, x, y)
    theta = _sample(fields.granular_temperature, fields, x, y)
    u_t = ux * t[0] + uy * t[1]
    u_n = ux * n_in[0] + uy * n_in[1]
    level = 0.5 * phi_bulk
    above = np.nonzero(phi >= level)[0]
    if len(above) == 0:
        return NormalLine(s, z, x, y, phi, u_t, u_n, theta, None, None, None)
    k0 = int(above[0])
    if k0 > 0:
        zs = float(z[k0 - 1] + (z[k0] - z[k0 - 1]) * (level - phi[k0 - 1]) / (phi[k0] - phi[k0 - 1]))
    else:
        zs = float(z[0])
    v = u_t
    if frame == "drum":
        # drum-frame velocity: subtract omega x r, tangential part
        v = u_t - omega * (-y * t[0] + x * t[1])
    z0 = _first_crossing(z, np.where(phi >= 0.25 * phi_bulk, v, 0.0), k0)
    us = float(np.interp(zs, z, u_t))
    return NormalLine(s, z, x, y, phi, u_t, u_n, theta, zs, z0, us)


@dataclass(frozen=True)
class LayerResult:
    frame: str
    stations: tuple[NormalLine, ...]
    centre: NormalLine
    flowing_depth_max_m: Optional[float]
    flowing_depth_centre_m: Optional[float]
    zero_line_x: np.ndarray
    zero_line_y: np.ndarray
    surface_velocity_max_m_s: Optional[float]
    flux_down_m2_s: float
    flux_up_m2_s: float
    flux_expected_m2_s: float

    @property
    def balance_ratio(self) -> float:
        return self.flux_down_m2_s / self.flux_expected_m2_s if self.flux_expected_m2_s else float("nan")


def measure_layer(fields: CrossSectionFields, chord: ChordFit, omega_rad_s: float, phi_bulk: float,
                  n_stations: int = 33) -> LayerResult:
    """The flowing layer of the coarse-grained ``fields`` under the fitted surface ``chord``."""
    frame = "lab" if chord.centre_distance_m >= 0 else "drum"
    dz = 0.25 * fields.grid.cell_m
    L = chord.half_chord_m
    stations = tuple(
        _normal_line(fields, chord, s, omega_rad_s, phi_bulk, frame, dz)
        for s in np.linspace(-STATION_FRACTION * L, STATION_FRACTION * L, n_stations)
    )
    centre = _normal_line(fields, chord, 0.0, omega_rad_s, phi_bulk, frame, dz)
    depths = [st.zero_depth - st.surface_depth for st in stations if st.zero_depth is not None]
    zl = [(st.x, st.y, st.depth, st.zero_depth) for st in stations if st.zero_depth is not None]
    zx = np.array([np.interp(z0, dep, xx) for xx, _, dep, z0 in zl])
    zy = np.array([np.interp(z0, dep, yy) for _, yy, dep, z0 in zl])
    us = [st.surface_velocity for st in stations if st.surface_velocity is not None]
    w = centre.phi / phi_bulk if phi_bulk > 0 else centre.phi
    q = w * centre.u_t
    dz_c = centre.depth[1] - centre.depth[0]
    return LayerResult(
        frame=frame, stations=stations, centre=centre,
        flowing_depth_max_m=max(depths) if depths else None,
        flowing_depth_centre_m=(centre.zero_depth - centre.surface_depth) if centre.zero_depth is not None else None,
        zero_line_x=zx, zero_line_y=zy,
        surface_velocity_max_m_s=max(us) if us else None,
        flux_down_m2_s=float(np.sum(np.clip(q, 0, None)) * dz_c),
        flux_up_m2_s=float(np.sum(np.clip(-q, 0, None)) * dz_c),
        flux_expected_m2_s=0.5 * abs(omega_rad_s) * L * L,
    )
