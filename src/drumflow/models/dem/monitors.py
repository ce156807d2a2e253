"""What the DEM's steady-state test watches (:mod:`drumflow.run.steady`), with the definition the
continuum model uses: the mid-chord surface angle of the end view and the kinetic energy of the
charge.

The end view's solid fraction: each sphere's volume binned by its centre (x, y) on square cells of
side ``MONITOR_CELL_DIAMETERS`` particle diameters over the drum, divided by the cell volume (cell
area times the drum length); the bulk solid fraction is the 90th percentile of the cells that hold
any solid; the surface points are the crossings of half of it per column
(:func:`~drumflow.core.surface.column_crossings`, cells inside the drum) and the angle is that of
:func:`~drumflow.core.surface.mid_chord_line` through them, as for the continuum's field.
"""

from __future__ import annotations

import math

import numpy as np

from drumflow.core.surface import column_crossings, mid_chord_line

#: the monitor's cell side, in mean particle diameters
MONITOR_CELL_DIAMETERS = 2.0


def surface_angle_deg(position: np.ndarray, radius: np.ndarray, drum_radius_m: float, drum_length_m: float) -> float:
    """The mid-chord surface angle [deg] of the end view (module docstring); nan without a surface."""
    h = MONITOR_CELL_DIAMETERS * 2.0 * float(np.mean(radius))
    n = max(4, int(math.ceil(2.0 * drum_radius_m / h)))
    edges = -0.5 * n * h + h * np.arange(n + 1)
    volume = 4.0 / 3.0 * math.pi * radius**3
    solid, _, _ = np.histogram2d(position[:, 1], position[:, 0], bins=(edges, edges), weights=volume)
    phi = solid / (h * h * drum_length_m)
    centres = 0.5 * (edges[:-1] + edges[1:])
    X, Y = np.meshgrid(centres, centres)
    inside = X**2 + Y**2 <= drum_radius_m**2
    filled = phi[phi > 0]
    if filled.size < 4:
        return math.nan
    bulk = float(np.percentile(filled, 90))
    xs, ys = column_crossings(centres, centres, h, phi, 0.5 * bulk, inside)
    slope, _ = mid_chord_line(xs, ys)
    return math.degrees(math.atan(slope)) if math.isfinite(slope) else math.nan
