"""The three zones of seed 000 measured from the flow: I quasi-solid body, II non-free fall, III
sliding layer, and their mass fractions.

Cell classification of the coarse-grained time-averaged fields (cells holding material, phi >= 1e-3):

* III sliding layer: cells between the free surface and the zero-velocity interface, i.e. cells
  where the lab-frame velocity component along the surface is downhill (u . t > 0) and that do not
  move with the drum (|u - omega x r| > 0.25 |omega| r) -- the active layer of 001/004 -- and that
  are not detached (below);
* II non-free fall: material that has left the bed -- grains detached from it and falling (000's
  region between the shoulder where the stream leaves the wall and where it lands, AC): cells not
  moving with the drum whose centre lies more than 3 particle diameters above the fitted free
  surface (the regime's definition of detached grains, :mod:`.regime`). A rolling bed has none;
* I quasi-solid body: the rest of the bed, carried up with the drum below the zero-velocity
  interface (000: "without a relative displacement of the fill's elements and sliding along the
  surface of the chamber"), including its slow transition to the layer, where it moves up more
  slowly than the drum.

The zones are defined by the motion and the fitted surface alone (kinematically), the same way in
every regime. Mass fractions weight each cell by its solid fraction (one material density).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from drumflow.measure.coarse_grain import EMPTY_SOLID_FRACTION
from drumflow.measure.surface import DETACHED_HEIGHT_DIAMETERS

SOLID_BODY_TOLERANCE = 0.25
ZONE_CODES = {"quasi_solid": 1, "free_fall": 2, "sliding_layer": 3}


@dataclass(frozen=True)
class ZoneResult:
    codes: np.ndarray  # 0 empty, 1 quasi-solid, 2 non-free fall, 3 sliding layer
    mass_fractions: dict


def classify_zones(phi, ux, uy, X, Y, omega, chord, particle_diameter_m: float,
                   tolerance=SOLID_BODY_TOLERANCE) -> np.ndarray:
    """Zone code per cell (module docstring); ``chord`` the fitted free surface
    (:class:`drumflow.core.surface.ChordFit`)."""
    has = phi >= EMPTY_SOLID_FRACTION
    ux0, uy0 = np.nan_to_num(ux), np.nan_to_num(uy)
    downhill = chord.downhill
    ut = ux0 * downhill[0] + uy0 * downhill[1]
    dev = np.hypot(ux0 + omega * Y, uy0 - omega * X)
    moves_with_drum = dev <= tolerance * abs(omega) * np.maximum(np.hypot(X, Y), 1e-12)
    detached = has & ~moves_with_drum & (chord.height_above(X, Y) > DETACHED_HEIGHT_DIAMETERS * particle_diameter_m)
    codes = np.zeros(phi.shape, np.int8)
    codes[has] = 1
    codes[detached] = 2
    codes[has & ~detached & ~moves_with_drum & (ut > 0)] = 3
    return codes


def measure_zones(meas) -> ZoneResult | None:
    """Zones of a :class:`~drumflow.measure.measure.Measurement` (None without a surface)."""
    if meas.surface is None:
        return None
    f = meas.fields
    c = f.grid.centers
    X, Y = np.meshgrid(c, c, indexing="ij")
    codes = classify_zones(f.solid_fraction, f.velocity[0], f.velocity[1], X, Y, meas.omega_rad_s,
                           meas.surface.chord, f.particle_diameter_m)
    phi = np.where(codes > 0, f.solid_fraction, 0.0)
    total = phi.sum()
    fr = {name: float(phi[codes == k].sum() / total) if total > 0 else 0.0 for name, k in ZONE_CODES.items()}
    return ZoneResult(codes, fr)


# ---------------------------------------------------------------------- inputs of the analytic pattern
def layer_base_points(meas, codes: np.ndarray) -> list[tuple[float, float, float, float]]:
    """Base of the sliding layer on each station normal (000's O3: where the layer joins the
    quasi-solid body, its base moving up with the drum): the first point below the measured surface
    whose cell is zone I. Returns (s, x, y, h) per station, h the distance from the surface."""
    out = []
    f = meas.fields
    for st in meas.layer.stations:
        if st.surface_depth is None:
            continue
        ix, iy = f.grid.to_index(st.x, st.y)
        code = ndimage.map_coordinates(codes.astype(float), [ix, iy], order=0, mode="constant", cval=0.0)
        below = np.nonzero((st.depth > st.surface_depth) & (code == 1))[0]
        if len(below):
            k = int(below[0])
            out.append((st.s, float(st.x[k]), float(st.y[k]), float(st.depth[k] - st.surface_depth)))
    return out


def pattern_inputs(meas, codes: np.ndarray, n_sections: int = 2):
    """The inputs 000 takes from photographs, measured: the lifting angle alpha_l (elevation above
    the horizontal through the axis of point A, the upper end of the free surface at the wall, i.e.
    the fitted chord's end on the rising side) and ``n_sections`` normal sections (R03 = |O3|,
    h = distance from O3 to the surface, alpha3 = inclination of the layer base at O3 from a
    straight fit through the neighbouring base points) as dicts (radius_m, thickness_m, angle_rad,
    side), at s = -L/2 .. +L/2 (two by default: the
    section through the centre normal sits where the pattern, which places its own surface CD from
    the fill, often finds no base point)."""
    ch = meas.surface.chord
    xe = ch.x_ends[1] if ch.slope > 0 else ch.x_ends[0]
    ya = ch.intercept + ch.slope * xe
    # drumflow's pattern is built for omega > 0 (A on +x); mirror for omega < 0
    alpha_l = math.atan2(ya, abs(xe))
    base = layer_base_points(meas, codes)
    if len(base) < 5:
        return alpha_l, ()
    s = np.array([b[0] for b in base])
    xs = np.array([b[1] for b in base])
    ys = np.array([b[2] for b in base])
    hs = np.array([b[3] for b in base])
    L = ch.half_chord_m
    sections = []
    for target in np.linspace(-0.5 * L, 0.5 * L, n_sections) if n_sections > 1 else [0.0]:
        k = int(np.argmin(np.abs(s - target)))
        near = np.abs(s - s[k]) <= 0.15 * L
        if near.sum() >= 2:
            slope = np.polyfit(xs[near], ys[near], 1)[0]
        else:
            slope = ch.slope
        a3 = math.atan(abs(slope))
        if not 0 < a3 < 0.5 * math.pi:
            continue
        side = "upper" if s[k] * (1 if ch.slope > 0 else -1) >= 0 else "lower"
        sections.append({"radius_m": float(math.hypot(xs[k], ys[k])), "thickness_m": float(hs[k]),
                         "angle_rad": a3, "side": side})
    return alpha_l, tuple(sections)
