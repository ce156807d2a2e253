"""A drum's walls as a triangle mesh, written as ASCII STL for codes that take mesh walls
(LIGGGHTS ``fix mesh/surface``, whose STL reader takes ASCII files).

The mantle is the regular polygon of ``segments`` sides inscribed in the circle of radius R, axis z
from 0 to L, each side split into two triangles; an end disc is a fan of ``segments`` triangles
about the axis. A facet's middle lies R (1 - cos(pi / segments)) inside the circle (5.6 um for
R = 75 mm and 256 sides; 0.35 um for 1,024), which is the wall's departure from drumflow's exact
cylinder. The file is written by meshio's STL writer (``binary=False``), atomically.
"""

from __future__ import annotations

from pathlib import Path

import meshio
import numpy as np

from drumflow.core.files import atomic_path

#: the end discs a mesh may close: at z = 0 and at z = L
END_DISCS = ("start", "end")


def drum_wall_triangles(radius_m: float, length_m: float, segments: int, mantle: bool = True,
                        end_discs: tuple[str, ...] = ()) -> tuple[np.ndarray, np.ndarray]:
    """(points (n, 3), triangles (m, 3) of point indices) of the mantle and the named end discs."""
    if segments < 3:
        raise ValueError(f"segments = {segments}: a polygon needs at least 3 sides")
    unknown = set(end_discs) - set(END_DISCS)
    if unknown:
        raise ValueError(f"end_discs = {sorted(unknown)}: allowed {list(END_DISCS)}")
    phi = 2.0 * np.pi * np.arange(segments) / segments
    ring = np.column_stack([radius_m * np.cos(phi), radius_m * np.sin(phi)])
    k = np.arange(segments)
    k1 = (k + 1) % segments
    bottom = np.column_stack([ring, np.zeros(segments)])       # indices 0 .. s-1
    top = np.column_stack([ring, np.full(segments, length_m)])  # indices s .. 2s-1
    axis = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, length_m]])   # indices 2s, 2s+1
    points = np.vstack([bottom, top, axis])
    blocks = []
    if mantle:
        blocks += [np.column_stack([k, k1, segments + k1]), np.column_stack([k, segments + k1, segments + k])]
    if "start" in end_discs:
        blocks.append(np.column_stack([np.full(segments, 2 * segments), k1, k]))
    if "end" in end_discs:
        blocks.append(np.column_stack([np.full(segments, 2 * segments + 1), segments + k, segments + k1]))
    triangles = np.vstack(blocks).astype(np.int64) if blocks else np.zeros((0, 3), np.int64)
    used = np.unique(triangles)
    remap = np.full(len(points), -1, np.int64)
    remap[used] = np.arange(len(used))
    return points[used], remap[triangles]


def write_stl(path: str | Path, points: np.ndarray, triangles: np.ndarray) -> Path:
    """Write the triangles as an ASCII STL file (atomically); the path."""
    path = Path(path)
    with atomic_path(path) as tmp:
        meshio.write(str(tmp), meshio.Mesh(points, [("triangle", triangles)]), file_format="stl", binary=False)
    return path
