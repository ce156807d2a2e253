"""Meshes of the continuum solver: a Cartesian cut-cell grid of the drum cross-section and a
periodic strip for canonical tests.

Layout (structure of arrays, float64, shape ``(ny, nx)``, row ``j`` = y index, column ``i`` = x):

* cell ``(j, i)`` has its nominal centre at ``(x0 + (i + 1/2) h, y0 + (j + 1/2) h)``;
* ``alpha[j, i]``: the fraction of the square cell inside the domain (cell volume ``alpha h^2``
  per unit depth); a cell is *active* when ``alpha > 0``;
* ``ax[j, i]``: aperture (open fraction, 0..1) of the x-face on the LEFT of cell ``(j, i)``, the
  face between ``(j, i-1 mod nx)`` and ``(j, i)``; ``ay[j, i]``: aperture of the y-face BELOW cell
  ``(j, i)``, between ``(j-1 mod ny, i)`` and ``(j, i)``. Indices wrap, so a periodic direction needs
  nothing special and a bounded one has closed (zero-aperture) faces on its wrap-around;
* wall per cell: ``wall_area`` (wall length inside the cell [m per m depth]), ``wall_nx, wall_ny``
  (outward unit normal of the wall, out of the fluid domain), ``wall_x, wall_y`` (a point on the
  wall), ``wall_dist`` (distance from the cell centroid to the wall [m], used by the no-slip
  viscous flux), ``wall_noslip`` (1 = no-slip, 0 = free slip);
* ``cx, cy``: cell centroids (exact for cut cells).

Circle geometry (exact, no sub-sampling): a face aperture is the length of a segment inside the
disc; a cut-cell area follows from Green's theorem, ``A = 1/2 oint (x dy - y dx)``, over the wet
parts of its four faces plus the arc(s) inside the cell, which contribute ``R^2 dtheta / 2`` each.
The wall area vector is ``-sum_faces a h n`` so that ``sum_faces a h n + A_w n_w = 0`` holds to
round-off in every cell (a uniform pressure exerts no force: discrete geometric conservation).
Cells with ``alpha < alpha_min`` (default 1e-6 of a cell) are dropped, with their faces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Grid:
    """A Cartesian (cut-cell) grid; see the module docstring for the layout."""

    nx: int
    ny: int
    h: float
    x0: float
    y0: float
    alpha: np.ndarray
    ax: np.ndarray
    ay: np.ndarray
    cx: np.ndarray
    cy: np.ndarray
    wall_area: np.ndarray
    wall_nx: np.ndarray
    wall_ny: np.ndarray
    wall_x: np.ndarray
    wall_y: np.ndarray
    wall_dist: np.ndarray
    wall_noslip: np.ndarray
    kind: str = "box"
    radius: float = math.nan
    group: np.ndarray = field(default=None)  # merged-cell master index (flat), see merge_small_cells

    # --- derived --------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        return (self.ny, self.nx)

    @property
    def xc(self) -> np.ndarray:
        """Nominal cell-centre x of each column [m]."""
        return self.x0 + (np.arange(self.nx) + 0.5) * self.h

    @property
    def yc(self) -> np.ndarray:
        return self.y0 + (np.arange(self.ny) + 0.5) * self.h

    @property
    def volume(self) -> np.ndarray:
        """Cell volume per unit depth ``alpha h^2`` [m^2]."""
        return self.alpha * self.h * self.h

    @property
    def active(self) -> np.ndarray:
        return self.alpha > 0.0

    @property
    def n_active(self) -> int:
        return int(self.active.sum())

    def closure_residual(self) -> float:
        """max over active cells of |sum_faces a h n + A_w n_w| / h (0 to round-off)."""
        h = self.h
        rx = (np.roll(self.ax, -1, axis=1) - self.ax) * h + self.wall_area * self.wall_nx
        ry = (np.roll(self.ay, -1, axis=0) - self.ay) * h + self.wall_area * self.wall_ny
        r = np.hypot(rx, ry)[self.active]
        return float(r.max() / h) if r.size else 0.0


# ------------------------------------------------------------------------------------------------
# circle geometry
# ------------------------------------------------------------------------------------------------


def _segment_in_disc(c: float, a: float, b: float, radius: float) -> tuple[float, float]:
    """Interval of ``t in [a, b]`` on the line ``s = c`` with ``c^2 + t^2 <= R^2``."""
    if abs(c) >= radius:
        return (0.0, 0.0)
    w = math.sqrt(radius * radius - c * c)
    lo, hi = max(a, -w), min(b, w)
    return (lo, hi) if hi > lo else (0.0, 0.0)


def _arcs_in_box(x0, x1, y0, y1, radius):
    """Angular intervals of the circle ``r = R`` inside the box, as a list of (theta1, theta2)."""
    angles = []
    for xv in (x0, x1):
        if abs(xv) <= radius:
            w = math.sqrt(radius * radius - xv * xv)
            for yv in (w, -w):
                if y0 <= yv <= y1:
                    angles.append(math.atan2(yv, xv) % (2 * math.pi))
    for yv in (y0, y1):
        if abs(yv) <= radius:
            w = math.sqrt(radius * radius - yv * yv)
            for xv in (w, -w):
                if x0 <= xv <= x1:
                    angles.append(math.atan2(yv, xv) % (2 * math.pi))
    angles = sorted(set(round(a, 15) for a in angles))
    arcs = []
    if not angles:
        return arcs
    n = len(angles)
    for k in range(n):
        t1 = angles[k]
        t2 = angles[(k + 1) % n] + (2 * math.pi if k == n - 1 else 0.0)
        if t2 - t1 < 1e-15:
            continue
        tm = 0.5 * (t1 + t2)
        xm, ym = radius * math.cos(tm), radius * math.sin(tm)
        if x0 < xm < x1 and y0 < ym < y1:
            arcs.append((t1, t2))
    return arcs


def drum_grid(radius: float, cell_size_over_radius: float = 1.0 / 37.5, alpha_min: float = 1e-6,
              merge_threshold: float = 0.0) -> Grid:
    """Cut-cell grid of the disc ``x^2 + y^2 <= R^2`` (drum axis at the origin), square cells of side
    ``h ~ l R`` (adjusted so that ``2R/h`` is an integer), one closed ring of cells outside.

    ``merge_threshold``: cut cells below this volume fraction are merged with a neighbour for the
    advection (:func:`merge_small_cells`). Default 0: none. The runner merges the slivers (1 %) with
    kinetic theory: a sliver of 1e-3 of a cell has faces of about 0.03 h, so a few per cent
    imbalance of its face fluxes changes its phi by 0.02 a step (its own Courant number is ~60 times
    the cell's), more than the implicit solid pressure of a soft (kinetic + frictional) p_s takes
    back, and it is packed to phi_max. A larger threshold is not better: merged cells share one
    solid fraction, hence one solid pressure, which breaks the hydrostatic balance of a bed at rest
    across rows; the bounded flux limiter of :func:`.operators.bounded_update` keeps the cells above
    the threshold in bounds (it may throttle the fluxes of the smallest cells)."""
    n_in = max(4, int(math.ceil(2.0 / cell_size_over_radius)))
    h = 2.0 * radius / n_in
    n = n_in + 2
    x0 = y0 = -radius - h
    R = radius
    ax = np.zeros((n, n))
    ay = np.zeros((n, n))
    # apertures (exact): x-face at x = x0 + i h spans y in [y0 + j h, y0 + (j+1) h]
    for j in range(n):
        for i in range(n):
            xf = x0 + i * h
            lo, hi = _segment_in_disc(xf, y0 + j * h, y0 + (j + 1) * h, R)
            ax[j, i] = (hi - lo) / h
            yf = y0 + j * h
            lo, hi = _segment_in_disc(yf, x0 + i * h, x0 + (i + 1) * h, R)
            ay[j, i] = (hi - lo) / h
    alpha = np.zeros((n, n))
    cx = np.zeros((n, n))
    cy = np.zeros((n, n))
    wall_area = np.zeros((n, n))
    for j in range(n):
        for i in range(n):
            xa, xb = x0 + i * h, x0 + (i + 1) * h
            ya, yb = y0 + j * h, y0 + (j + 1) * h
            xcn, ycn = 0.5 * (xa + xb), 0.5 * (ya + yb)
            corners_in = sum((xv * xv + yv * yv) <= R * R * (1.0 + 1e-12) for xv in (xa, xb) for yv in (ya, yb))
            if corners_in == 4:
                alpha[j, i] = 1.0
                cx[j, i], cy[j, i] = xcn, ycn
                continue
            arcs = _arcs_in_box(xa, xb, ya, yb, R)
            if not arcs:
                continue
            # Green's theorem over the wet face parts (counter-clockwise) and the arcs
            l_r = ax[j, (i + 1) % n] * h if i + 1 < n else 0.0
            l_l = ax[j, i] * h
            l_t = ay[(j + 1) % n, i] * h if j + 1 < n else 0.0
            l_b = ay[j, i] * h
            area = 0.5 * (xb * l_r - xa * l_l + yb * l_t - ya * l_b)
            # first moments: Mx = oint x^2/2 dy, My = -oint y^2/2 dx
            mx = 0.0
            my = 0.0
            seg = _segment_in_disc(xb, ya, yb, R)
            mx += 0.5 * xb * xb * (seg[1] - seg[0])
            seg = _segment_in_disc(xa, ya, yb, R)
            mx -= 0.5 * xa * xa * (seg[1] - seg[0])
            seg = _segment_in_disc(yb, xa, xb, R)
            my += 0.5 * yb * yb * (seg[1] - seg[0])
            seg = _segment_in_disc(ya, xa, xb, R)
            my -= 0.5 * ya * ya * (seg[1] - seg[0])
            # x-face/y-face parts of the other coordinate vanish (dy = 0 on y-faces etc.)
            arc_len = 0.0
            for t1, t2 in arcs:
                area += 0.5 * R * R * (t2 - t1)
                # int x^2/2 dy with x = R cos t, dy = R cos t dt: R^3/2 int cos^3 t dt
                mx += 0.5 * R**3 * ((math.sin(t2) - math.sin(t2)**3 / 3) - (math.sin(t1) - math.sin(t1)**3 / 3))
                # -int y^2/2 dx, y = R sin t, dx = -R sin t dt: +R^3/2 int sin^3 t dt
                # int sin^3 = -cos t + cos^3 t / 3
                my += 0.5 * R**3 * ((-math.cos(t2) + math.cos(t2)**3 / 3) - (-math.cos(t1) + math.cos(t1)**3 / 3))
                arc_len += R * (t2 - t1)
            if area <= 0.0:
                continue
            alpha[j, i] = area / (h * h)
            cx[j, i] = mx / area
            cy[j, i] = my / area
            wall_area[j, i] = arc_len
    # drop slivers and their faces
    small = (alpha > 0) & (alpha < alpha_min)
    alpha[small] = 0.0
    dead = alpha <= 0.0
    ax[dead | np.roll(dead, 1, axis=1)] = 0.0
    ay[dead | np.roll(dead, 1, axis=0)] = 0.0
    # wall area vector from the discrete closure: A_w n_w = -sum_faces a h n
    wx = -(np.roll(ax, -1, axis=1) - ax) * h
    wy = -(np.roll(ay, -1, axis=0) - ay) * h
    wlen = np.hypot(wx, wy)
    wall_area = np.where(dead, 0.0, wlen)
    with np.errstate(invalid="ignore", divide="ignore"):
        wnx = np.where(wall_area > 0, wx / np.where(wlen > 0, wlen, 1.0), 0.0)
        wny = np.where(wall_area > 0, wy / np.where(wlen > 0, wlen, 1.0), 0.0)
    # wall point: on the circle along the centroid's radius
    rc = np.hypot(cx, cy)
    has_wall = wall_area > 0
    wall_x = np.where(has_wall, R * cx / np.where(rc > 0, rc, 1.0), 0.0)
    wall_y = np.where(has_wall, R * cy / np.where(rc > 0, rc, 1.0), 0.0)
    wall_dist = np.where(has_wall, np.maximum(R - rc, 0.05 * h), 0.0)
    g = Grid(
        nx=n, ny=n, h=h, x0=x0, y0=y0, alpha=alpha, ax=ax, ay=ay, cx=cx, cy=cy,
        wall_area=wall_area, wall_nx=wnx, wall_ny=wny, wall_x=wall_x, wall_y=wall_y,
        wall_dist=wall_dist, wall_noslip=has_wall.astype(float), kind="drum", radius=radius,
    )
    merge_small_cells(g, merge_threshold)
    return g


def strip_grid(nx: int, ny: int, h: float, top: str = "no_slip", bottom: str = "no_slip") -> Grid:
    """A strip ``[0, nx h) x [0, ny h]``, periodic in x, walls at ``y = 0`` and ``y = ny h``;
    ``top``/``bottom`` are ``"no_slip"`` or ``"free_slip"``."""
    for name, value in (("top", top), ("bottom", bottom)):
        if value not in ("no_slip", "free_slip"):
            raise ValueError(f"strip_grid {name}={value!r}; allowed: no_slip, free_slip")
    if ny < 2 or nx < 1:
        raise ValueError("strip_grid needs nx >= 1 and ny >= 2")
    shape = (ny, nx)
    alpha = np.ones(shape)
    ax = np.ones(shape)
    ay = np.ones(shape)
    ay[0, :] = 0.0
    xc = (np.arange(nx) + 0.5) * h
    yc = (np.arange(ny) + 0.5) * h
    cx, cy = np.meshgrid(xc, yc)
    wall_area = np.zeros(shape)
    wnx = np.zeros(shape)
    wny = np.zeros(shape)
    wall_x = np.zeros(shape)
    wall_y = np.zeros(shape)
    wall_dist = np.zeros(shape)
    noslip = np.zeros(shape)
    wall_area[0, :] = h
    wny[0, :] = -1.0
    wall_x[0, :] = xc
    wall_y[0, :] = 0.0
    wall_dist[0, :] = 0.5 * h
    noslip[0, :] = 1.0 if bottom == "no_slip" else 0.0
    wall_area[-1, :] = h
    wny[-1, :] = 1.0
    wall_x[-1, :] = xc
    wall_y[-1, :] = ny * h
    wall_dist[-1, :] = 0.5 * h
    noslip[-1, :] = 1.0 if top == "no_slip" else 0.0
    g = Grid(
        nx=nx, ny=ny, h=h, x0=0.0, y0=0.0, alpha=alpha, ax=ax, ay=ay, cx=cx, cy=cy,
        wall_area=wall_area, wall_nx=wnx, wall_ny=wny, wall_x=wall_x, wall_y=wall_y,
        wall_dist=wall_dist, wall_noslip=noslip, kind="strip",
    )
    merge_small_cells(g)
    return g


def merge_small_cells(grid: Grid, threshold: float = 0.0) -> None:
    """Cell merging for the explicit advection: ``grid.group`` becomes
    :func:`small_cell_groups` of ``threshold``."""
    grid.group = small_cell_groups(grid, threshold)


def small_cell_groups(grid: Grid, threshold: float) -> np.ndarray:
    """Every active cell with ``alpha < threshold`` is linked to the open neighbour (through its
    widest face) with the largest ``alpha``; chains are followed to a master with
    ``alpha >= threshold``. Returns, per flat cell index, the flat index of its master (itself for
    ordinary cells, -1 for inactive cells)."""
    ny, nx = grid.shape
    flat = grid.alpha.ravel()
    group = np.where(flat > 0, np.arange(flat.size), -1)
    link = group.copy()
    for j in range(ny):
        for i in range(nx):
            a = grid.alpha[j, i]
            if a <= 0 or a >= threshold:
                continue
            cands = [
                (grid.ax[j, i], j, (i - 1) % nx),
                (grid.ax[j, (i + 1) % nx], j, (i + 1) % nx),
                (grid.ay[j, i], (j - 1) % ny, i),
                (grid.ay[(j + 1) % ny, i], (j + 1) % ny, i),
            ]
            best = max((c for c in cands if c[0] > 0), key=lambda c: (grid.alpha[c[1], c[2]], c[0]), default=None)
            if best is not None:
                link[j * nx + i] = best[1] * nx + best[2]
    for k in range(flat.size):
        if group[k] < 0:
            continue
        m = k
        for _ in range(16):
            nxt = link[m]
            if nxt == m or flat[m] >= threshold:
                break
            m = nxt
        group[k] = m
    return group
