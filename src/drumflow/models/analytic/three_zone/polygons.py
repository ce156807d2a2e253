"""Polygons of the three-zone pattern: exact areas of regions bounded in part by the circular drum
wall, and the cut of such a region by a polyline (how the bed is divided into the zones of Naumenko
(2017), "000", Fig. 1).

A *ring* is an (N, 2) array of vertices traversed counter-clockwise, not closed (the last vertex is
not repeated), with a boolean array ``arc`` that flags the edges (vertex i to i+1) lying on the wall.
Its exact area is the shoelace area plus, for each wall edge subtending the angle t at the axis, the
circular segment R^2 (t - sin t)/2 between the arc and its chord. The wall is drawn with a vertex
every :data:`ARC_STEP_RAD`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "ARC_STEP_RAD",
    "clip_to_drum",
    "close_ring",
    "first_hit",
    "insert_boundary_point",
    "point_in_ring",
    "polygon_area",
    "ring_area",
    "split_ring",
]

#: Vertex spacing of the wall in the zone polygons (rad).
ARC_STEP_RAD = math.radians(0.5)


def polygon_area(xy: np.ndarray) -> float:
    """Signed shoelace area of a polygon (N, 2); counter-clockwise is positive. A repeated last
    vertex is harmless."""
    xy = np.asarray(xy, dtype=float)
    if len(xy) < 3:
        return 0.0
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def ring_area(ring: np.ndarray, arc: np.ndarray, radius: float) -> float:
    """Exact area of a ring whose flagged edges follow the wall circle counter-clockwise:
    shoelace plus the circular segment R^2 (t - sin t)/2 between each wall edge and its chord."""
    area = polygon_area(ring)
    if np.any(arc):
        p = ring[arc]
        q = np.roll(ring, -1, axis=0)[arc]
        t = np.arctan2(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0], np.sum(p * q, axis=1))
        area += 0.5 * radius * radius * float(np.sum(t - np.sin(t)))
    return area


def point_in_ring(pt: np.ndarray, ring: np.ndarray) -> bool:
    """True when ``pt`` lies inside the ring (even-odd rule: a ray towards +x crosses an odd number
    of edges)."""
    x, y = float(pt[0]), float(pt[1])
    xi, yi = ring[:, 0], ring[:, 1]
    xj, yj = np.roll(xi, -1), np.roll(yi, -1)
    cond = (yi > y) != (yj > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = xi + (y - yi) * (xj - xi) / (yj - yi)
    return bool(np.count_nonzero(cond & (x < xc)) % 2 == 1)


def first_hit(path: np.ndarray, ring: np.ndarray, skip_start: bool = True):
    """First crossing of a polyline with a ring's edges: (segment k, t, edge i, u, point) or None."""
    p = path[:-1]
    r = path[1:] - p
    q = ring
    sv = np.roll(ring, -1, axis=0) - ring
    qp = q[None, :, :] - p[:, None, :]
    den = r[:, None, 0] * sv[None, :, 1] - r[:, None, 1] * sv[None, :, 0]
    scale = np.hypot(r[:, 0], r[:, 1])[:, None] * np.hypot(sv[:, 0], sv[:, 1])[None, :]
    good = np.abs(den) > 1e-13 * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * sv[None, :, 1] - qp[..., 1] * sv[None, :, 0]) / den
        u = (qp[..., 0] * r[:, None, 1] - qp[..., 1] * r[:, None, 0]) / den
    eps = 1e-12
    ok = good & (t >= -eps) & (t <= 1 + eps) & (u >= -eps) & (u <= 1 + eps)
    if skip_start:
        ok[0] &= t[0] > 1e-9
    if not np.any(ok):
        return None
    key = np.where(ok, np.arange(len(p))[:, None] + np.clip(t, 0.0, 1.0), np.inf)
    kk, ii = np.unravel_index(int(np.argmin(key)), key.shape)
    tt = float(np.clip(t[kk, ii], 0.0, 1.0))
    uu = float(np.clip(u[kk, ii], 0.0, 1.0))
    point = ring[ii] + uu * sv[ii]
    return int(kk), tt, int(ii), uu, point


def insert_boundary_point(ring: np.ndarray, arc: np.ndarray, edge: int, u: float, point: np.ndarray, radius: float):
    """Insert a boundary point on edge ``edge`` at fraction u.

    Returns (ring, arc, index, inserted). A point within 1e-10 of an edge end reuses that vertex;
    a point on a wall edge is put onto the circle so the exact (arc-corrected) areas stay additive.
    """
    n = len(ring)
    tol = 1e-10
    if u <= tol:
        return ring, arc, edge, False
    if u >= 1.0 - tol:
        return ring, arc, (edge + 1) % n, False
    pt = np.asarray(point, dtype=float)
    if arc[edge]:
        pt = pt * (radius / math.hypot(pt[0], pt[1]))
    ring = np.insert(ring, edge + 1, pt, axis=0)
    arc = np.insert(arc, edge + 1, arc[edge])
    return ring, arc, edge + 1, True


def split_ring(ring, arc, cut, start_pos, end_pos, radius):
    """Split a counter-clockwise ring by a cut polyline running inside it from one boundary point
    to another.

    start_pos / end_pos are (edge, u) of the cut's first and last point. Returns
    ((fw_ring, fw_arc), (bk_ring, bk_arc), cut): the "forward" piece walks the boundary forward
    (counter-clockwise) from the cut's start to its end and comes back along the reversed cut; the
    "back" piece walks from the end forward to the start and follows the cut. Both pieces are
    counter-clockwise; the cut edges appear in both with opposite directions, so the two areas add
    up to the ring's area. The returned cut has its end points replaced by the ring vertices used.
    """
    items = [("s", start_pos[0], start_pos[1], cut[0]), ("e", end_pos[0], end_pos[1], cut[-1])]
    items.sort(key=lambda it: (it[1], it[2]), reverse=True)
    idx: dict[str, int] = {}
    for tag, e, u, pt in items:
        ring, arc, i, inserted = insert_boundary_point(ring, arc, e, u, pt, radius)
        if inserted:
            for key in idx:
                if idx[key] >= i:
                    idx[key] += 1
        idx[tag] = i
    i_s, i_e = idx["s"], idx["e"]
    cut = np.array(cut, dtype=float)
    cut[0] = ring[i_s]
    cut[-1] = ring[i_e]
    n = len(ring)
    inner = cut[1:-1]

    def walk(i0, i1):
        steps = (i1 - i0) % n
        return (i0 + np.arange(steps + 1)) % n

    fw = walk(i_s, i_e)
    bk = walk(i_e, i_s)
    fw_ring = np.vstack([ring[fw], inner[::-1]])
    fw_arc = np.concatenate([arc[fw[:-1]], np.zeros(len(inner) + 1, dtype=bool)])
    bk_ring = np.vstack([ring[bk], inner])
    bk_arc = np.concatenate([arc[bk[:-1]], np.zeros(len(inner) + 1, dtype=bool)])
    return (fw_ring, fw_arc), (bk_ring, bk_arc), cut


def close_ring(ring: np.ndarray) -> np.ndarray:
    """The ring as a closed polygon (first vertex repeated at the end); (0, 2) for an empty ring."""
    if len(ring) == 0:
        return np.zeros((0, 2))
    return np.vstack([ring, ring[:1]])


def clip_to_drum(xy: np.ndarray, radius: float) -> np.ndarray:
    """The part of a polyline from its start up to where it first leaves the disc r <= R."""
    r2 = np.sum(xy * xy, axis=1)
    out = np.nonzero(r2 > radius * radius * (1.0 + 1e-12))[0]
    out = out[out > 0]
    if len(out) == 0:
        return xy.copy()
    j = int(out[0])
    p, q = xy[j - 1], xy[j]
    dvec = q - p
    aa = float(dvec @ dvec)
    bb = 2.0 * float(p @ dvec)
    cc = float(p @ p) - radius * radius
    disc = max(bb * bb - 4.0 * aa * cc, 0.0)
    t = (-bb + math.sqrt(disc)) / (2.0 * aa) if aa > 0 else 0.0
    t = min(max(t, 0.0), 1.0)
    pt = p + t * dvec
    pt = pt * (radius / max(math.hypot(pt[0], pt[1]), 1e-300)) if t > 0 else pt
    return np.vstack([xy[:j], pt[None, :]])

