"""Figures of a DEM run (the drawings its FigureRequests ask for, :mod:`drumflow.report.model_figures`).

* ``dem_end_view``: the last snapshot seen along the drum axis (from +z): particle centres on the
  x-y plane coloured by speed |v| [m/s], the drum circle, the lifters at that time, and the
  measured mid-chord free-surface line with its dynamic angle when the measurement gives one.
* ``dem_time_series``: the torque the charge exerts on the drum [N m] (the chunk means the engine
  records; the power draw is -torque * omega) and the kinetic energy of the charge [J] at the
  snapshots, the averaged part (steady, or the second half) shaded.

Both are cheap: one scatter of at most ``MAX_POINTS`` particles (a random subset beyond that), drawn
back to front (increasing z), and two line plots.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.patches import Circle, Polygon

from drumflow.report.figures import new_figure, save_figure

#: most particles drawn in the end view
MAX_POINTS = 50_000


def draw_end_view(path: Path, dpi: int, frame, radius_m: float, omega_rad_s: float, speed_rpm: float,
                  chord=None, angle_deg: float | None = None, lifters=None) -> None:
    """The end-view figure (module docstring) of ``frame`` (a :class:`drumflow.core.frames.Frame`);
    ``chord`` a :class:`drumflow.measure.surface.ChordFit` in drum coordinates (x, y about the
    axis), ``lifters`` (count, height, thickness) or None."""
    pos, vel, rad, t = frame.position, frame.velocity, frame.radius, float(frame.time)
    if pos.shape[0] > MAX_POINTS:
        keep = np.random.default_rng(0).choice(pos.shape[0], MAX_POINTS, replace=False)
        pos, vel, rad = pos[keep], vel[keep], rad[keep]
    order = np.argsort(pos[:, 2], kind="stable")
    pos, vel, rad = pos[order], vel[order], rad[order]
    speed = np.linalg.norm(vel, axis=1)
    fig = new_figure(6.4, 5.6)
    ax = fig.add_subplot(1, 1, 1)
    R = radius_m
    vmax = float(np.percentile(speed, 99.5)) if speed.size else 1.0
    sc = ax.scatter(pos[:, 0], pos[:, 1], s=1.0, c=speed, cmap="viridis", vmin=0.0, vmax=max(vmax, 1e-12),
                    linewidths=0.0, rasterized=True)
    fig.colorbar(sc, ax=ax, label="speed |v| [m/s]", shrink=0.85)
    ax.add_patch(Circle((0.0, 0.0), R, fill=False, color="k", lw=1.2))
    if lifters is not None and lifters[0] > 0:
        n, h, th = lifters
        for k in range(n):
            a = 2.0 * math.pi * k / n + omega_rad_s * t
            er = np.array([math.cos(a), math.sin(a)])
            et = np.array([-math.sin(a), math.cos(a)])
            corners = [(R - h) * er - 0.5 * th * et, R * er - 0.5 * th * et, R * er + 0.5 * th * et,
                       (R - h) * er + 0.5 * th * et]
            ax.add_patch(Polygon(corners, closed=True, color="0.3"))
    title = f"end view at t = {t:.3g} s, {speed_rpm:.3g} rpm"
    if chord is not None:
        x0, x1 = chord.x_ends
        ax.plot([x0, x1], [chord.intercept + chord.slope * x0, chord.intercept + chord.slope * x1], "r--", lw=1.2,
                label="free surface (mid-chord fit)")
        ax.legend(loc="upper right", fontsize=8)
    if angle_deg is not None and math.isfinite(angle_deg):
        title += f", dynamic angle {angle_deg:.1f} deg"
    ax.set_title(title, fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlim(-1.1 * R, 1.1 * R)
    ax.set_ylim(-1.1 * R, 1.1 * R)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    # marker area [points^2] from the particle diameter at the laid-out axes' scale
    fig.canvas.draw()
    pts_per_m = ax.get_window_extent().width / fig.dpi * 72.0 / (2.2 * R)
    sc.set_sizes((2.0 * rad * pts_per_m) ** 2)
    save_figure(fig, path, dpi=dpi)


def draw_time_series(path: Path, dpi: int, torque_t: np.ndarray, torque: np.ndarray, ke_t: np.ndarray,
                     ke: np.ndarray, omega_rad_s: float, averaged_from_s: float, steady: bool) -> None:
    """Torque on the drum and kinetic energy against time, the averaged part shaded (module docstring)."""
    fig = new_figure(7.0, 5.0)
    ax1 = fig.add_subplot(2, 1, 1)
    ax1.plot(torque_t, torque, lw=1.0)
    ax1.axhline(0.0, color="0.6", lw=0.6)
    ax1.set_ylabel("torque on drum [N m]")
    part = "steady part" if steady else "second half (never steady)"
    if torque.size:
        sel = torque_t >= averaged_from_s
        mean = float(np.mean(torque[sel])) if sel.any() else float(np.mean(torque))
        ax1.set_title(f"mean over the {part} {mean:.3g} N m (power draw {-mean * omega_rad_s:.3g} W)", fontsize=10)
    ax2 = fig.add_subplot(2, 1, 2, sharex=ax1)
    ax2.plot(ke_t, ke, "o-", ms=3, lw=1.0, color="C1")
    ax2.set_ylabel("kinetic energy [J]")
    end = max(float(torque_t.max()) if torque_t.size else 0.0, float(ke_t.max()) if ke_t.size else 0.0)
    for ax in (ax1, ax2):
        ax.axvspan(averaged_from_s, end, color="0.9", zorder=0)
    ax2.set_xlabel("time [s]")
    save_figure(fig, path, dpi=dpi)
