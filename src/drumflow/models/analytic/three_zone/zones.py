"""The zones of the three-zone pattern of Naumenko (2017) ("000", Fig. 1): the bed below the free
surface A-C-D is cut by the base of the sliding layer into zone III and the rest, and the rest by
the sliding line AB into the non-free-fall zone II and the quasi-solid zone I.

000 takes the layer from photographs of its sections (steps 18-19); drumflow builds the layer base
from them (docs/models/analytic-pattern.md):

* zone III is the band between CD and the layer base, whose depth below CD is interpolated through
  the sections (piecewise linear, zero at C and D) or, for estimated sections, a semi-ellipse, kept
  above :data:`LAYER_ROOM_FRACTION` of the bed depth below CD so that the base ends at D (= E);
* zone II is the part of the remaining bed above the sliding line AB, from A to where AB first meets
  the layer base, the free surface or the wall (B); if AB ends inside the bed, it is closed along the
  normal to CD from its end up to the layer base or free surface; zone II is empty when AB leaves A
  outside the bed (below a steep stream AC) or inside the layer;
* zone I is the rest. The three zones tile the bed exactly; areas are exact for the circular wall
  (:mod:`.polygons`), and the mass fractions are area fractions (one bulk density for the bed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from drumflow.models.analytic.three_zone.estimates import semi_ellipse
from drumflow.models.analytic.three_zone.free_surface import FreeSurface, bed_ring
from drumflow.models.analytic.three_zone.layer import LayerSection
from drumflow.models.analytic.three_zone.polygons import (
    ARC_STEP_RAD,
    close_ring,
    first_hit,
    point_in_ring,
    ring_area,
    split_ring,
)
from drumflow.models.analytic.three_zone.sliding_line import SlidingLineAB

__all__ = [
    "LAYER_ROOM_FRACTION",
    "N_BASE",
    "ZONE_NAMES",
    "LayerCut",
    "ZoneIICut",
    "cut_layer",
    "cut_zone_ii",
    "layer_base_xy",
    "section_positions",
    "zone_areas",
    "zone_polygons",
]

#: Zone keys, in the order of 000: I quasi-solid, II non-free fall, III sliding layer.
ZONE_NAMES = ("quasi_solid", "free_fall", "sliding_layer")

#: Points of the layer base.
N_BASE = 121
#: The layer base is kept above this fraction of the bed depth below CD (so it ends at D).
LAYER_ROOM_FRACTION = 0.995


def section_positions(sf: FreeSurface, sections: Sequence[LayerSection], radius: float) -> list[float]:
    """The coordinate along CD of each section's base O3: at depth h below CD and at radius R03
    from the axis, on the side of the foot of the perpendicular from the axis that ``side`` names.
    ValueError when no such point exists or it lies outside the layer C-D."""
    positions = []
    for i, sec in enumerate(sections):
        depth_line = sf.c + sec.thickness_m
        if sec.radius_m >= radius:
            raise ValueError(f"sections[{i}].radius_m={sec.radius_m!r} must be < radius_m={radius!r}")
        if sec.radius_m < abs(depth_line):
            raise ValueError(
                f"sections[{i}].radius_m={sec.radius_m!r} is smaller than the distance "
                f"{abs(depth_line):.6g} m of the line at depth h={sec.thickness_m!r} below the free "
                f"surface from the axis: no base point O3 at that radius"
            )
        s_i = math.sqrt(sec.radius_m**2 - depth_line**2) * (-1.0 if sec.side == "upper" else 1.0)
        if not sf.s_c < s_i < sf.s_d:
            raise ValueError(
                f"sections[{i}] (radius_m={sec.radius_m!r}, thickness_m={sec.thickness_m!r}, "
                f"side={sec.side!r}) lies outside the sliding layer C-D of the constructed surface"
            )
        positions.append(s_i)
    return positions


def layer_base_xy(
    sf: FreeSurface,
    sections: Sequence[LayerSection],
    positions: Sequence[float],
    semi_ellipse_depth: float | None,
    radius: float,
) -> np.ndarray:
    """The base of the sliding layer from C to D: its depth below CD a semi-ellipse of mid depth
    ``semi_ellipse_depth`` (estimated sections) or, when that is None, piecewise linear through the
    sections and zero at C and D; kept inside the wall."""
    R = radius
    xi = np.linspace(0.0, 1.0, N_BASE)
    frac = 0.5 * (1.0 - np.cos(math.pi * xi))
    s_base = sf.s_c + frac * (sf.s_d - sf.s_c)
    if semi_ellipse_depth is not None:
        h_base = semi_ellipse(frac, semi_ellipse_depth)
    else:
        order = np.argsort(positions)
        sp = np.concatenate([[sf.s_c], np.asarray(positions)[order], [sf.s_d]])
        hp = np.concatenate([[0.0], np.array([s.thickness_m for s in sections])[order], [0.0]])
        s_base = np.unique(np.concatenate([s_base, sp]))
        h_base = np.interp(s_base, sp, hp)
    # the layer cannot be deeper than the bed below CD: keep its base just inside the wall, also
    # inside the wall polygon, whose chords lie up to a sagitta R (1 - cos(step/2)) inside the circle.
    # That clearance is radial; along n_in it is 5 sagittas over the cosine between n_in and the
    # wall's normal where n_in meets the wall (a base that grazes the wall next to C or D, where
    # CD itself meets the wall, would otherwise leave the wall polygon there)
    room = np.clip(np.sqrt(np.clip(R * R - s_base * s_base, 0.0, None)) - sf.c, 0.0, None)
    sagitta = R * (1.0 - math.cos(0.5 * ARC_STEP_RAD))
    wall_cos = np.clip((sf.c + room) / R, 1e-6, 1.0)  # n_in . (wall point / R)
    guard = 5.0 * sagitta / wall_cos
    h_base = np.clip(np.minimum(h_base, np.minimum(LAYER_ROOM_FRACTION * room, room - guard)), 0.0, None)
    base_xy = (sf.c + h_base)[:, None] * sf.n_in[None, :] + s_base[:, None] * sf.tau[None, :]
    base_xy[0] = sf.C
    base_xy[-1] = sf.D
    return base_xy


@dataclass(frozen=True)
class LayerCut:
    """The bed and its cut by the layer base into zone III and the rest (zones I and II).

    Rings are counter-clockwise (N, 2) vertex arrays, not closed; ``*_arc`` flag the wall edges.
    """

    bed_ring: np.ndarray
    bed_area_m2: float
    layer_ring: np.ndarray
    layer_arc: np.ndarray
    rest_ring: np.ndarray
    rest_arc: np.ndarray
    layer_base_xy: np.ndarray  # C ... E, E where the base meets the bed boundary
    point_e: np.ndarray


def cut_layer(sf: FreeSurface, base_xy: np.ndarray, radius: float) -> LayerCut:
    """Cut the bed below A-C-D along the layer base from C to where it first meets the boundary (E)."""
    bed, bed_arc, _idx = bed_ring(sf)
    bed_area = ring_area(bed, bed_arc, radius)
    i_c = len(bed) - 1
    hit = first_hit(base_xy, bed)
    if hit is None:  # cannot happen: the base ends at D on the boundary
        raise RuntimeError("layer base does not reach the bed boundary")
    k, _t, edge, u, pt = hit
    cut = np.vstack([base_xy[: k + 1], pt[None, :]])
    (layer_ring, layer_arc), (rest_ring, rest_arc), layer_base = split_ring(
        bed, bed_arc, cut, (i_c, 0.0), (edge, u), radius
    )
    return LayerCut(bed, bed_area, layer_ring, layer_arc, rest_ring, rest_arc, layer_base, layer_base[-1].copy())


@dataclass(frozen=True)
class ZoneIICut:
    """The rest of the bed (below zone III) cut by the sliding line AB into zone II and zone I.

    ``free_ring`` is empty ((0, 2)) when zone II is; ``boundary_ab`` is the part of AB (with its
    closing normal to CD) that bounds zone II; ``point_b`` is where AB meets the layer base, the free
    surface or the wall, or its natural end; ``notes`` remark on the construction.
    """

    free_ring: np.ndarray
    free_arc: np.ndarray
    quasi_ring: np.ndarray
    quasi_arc: np.ndarray
    boundary_ab: np.ndarray
    point_b: np.ndarray
    notes: tuple[str, ...]


def cut_zone_ii(layer: LayerCut, line: SlidingLineAB, sf: FreeSurface, radius: float) -> ZoneIICut:
    """Zone II: the part of the bed below zone III on the free-surface side of AB."""
    R = radius
    rest_ring, rest_arc = layer.rest_ring, layer.rest_arc
    notes: list[str] = []
    free_ring = np.zeros((0, 2))
    free_arc = np.zeros(0, dtype=bool)
    quasi_ring, quasi_arc = rest_ring, rest_arc
    point_b = line.ab_xy[-1].copy()
    boundary_ab = np.zeros((0, 2))
    i_a = int(np.argmin(np.sum((rest_ring - sf.A) ** 2, axis=1)))
    path = line.ab_xy_full
    d0 = path[1] - path[0]
    probe = path[0] + 1e-6 * R * d0 / math.hypot(*d0)
    start_pos = (i_a, 0.0) if point_in_ring(probe, rest_ring) else None
    if start_pos is None:
        notes.append(
            "the sliding line leaves A outside the bed below the stream AC or inside the sliding "
            "layer: zone II is empty"
        )
    if start_pos is not None:
        n_ab_segments = len(path) - 1
        exit_ = first_hit(path, rest_ring)
        if exit_ is None:  # AB ends inside the bed: close along the normal to CD
            ray = np.vstack([path, (path[-1] - 3.0 * R * sf.n_in)[None, :]])
            exit_ = first_hit(ray, rest_ring)
            path = ray
            notes.append(
                "the sliding line ends inside the bed; zone II is closed along the normal to CD "
                "from its end B"
            )
        if exit_ is None:
            raise RuntimeError("zone II boundary does not close")
        kx, _tx, ix, ux, px = exit_
        cut_ab = np.vstack([path[: kx + 1], px[None, :]])
        (free_ring, free_arc), (quasi_ring, quasi_arc), cut_ab = split_ring(
            rest_ring, rest_arc, cut_ab, start_pos, (ix, ux), R
        )
        boundary_ab = cut_ab.copy()
        if kx < n_ab_segments:
            point_b = cut_ab[-1].copy()  # where AB meets the layer base, free surface or wall
        else:
            point_b = path[-2].copy()  # natural end of AB
    return ZoneIICut(free_ring, free_arc, quasi_ring, quasi_arc, boundary_ab, point_b, tuple(notes))


def zone_areas(layer: LayerCut, zone_ii: ZoneIICut, radius: float) -> dict[str, float]:
    """Exact areas (m^2) of zones I, II and III, keyed as :data:`ZONE_NAMES`; they add up to the bed."""
    return {
        "quasi_solid": ring_area(zone_ii.quasi_ring, zone_ii.quasi_arc, radius),
        "free_fall": ring_area(zone_ii.free_ring, zone_ii.free_arc, radius) if len(zone_ii.free_ring) else 0.0,
        "sliding_layer": ring_area(layer.layer_ring, layer.layer_arc, radius),
    }


def zone_polygons(layer: LayerCut, zone_ii: ZoneIICut) -> dict[str, np.ndarray]:
    """Closed polygons of zones I, II and III, keyed as :data:`ZONE_NAMES`; an empty zone is (0, 2)."""
    return {
        "quasi_solid": close_ring(zone_ii.quasi_ring),
        "free_fall": close_ring(zone_ii.free_ring),
        "sliding_layer": close_ring(layer.layer_ring),
    }
