"""Figures of a ``continuum`` run: the time-mean solid fraction and speed with the free surface and
the active/passive interface, and the velocity profile through the drum centre."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.patches import Circle

from drumflow.report.figures import new_figure, save_figure


def draw_field(path, dpi, field, label, cmap, *, x, y, phi, upar, R, threshold, angle, avg_from):
    """A time-mean field, one colour a cell, clipped to the drum wall so that the cut cells draw the
    drum's shape; the colour scale ends at the 99.5th percentile of the field (a sliver cut cell
    can lie far above the rest; the colour bar's arrow marks it)."""
    fig = new_figure(6.0, 5.2)
    ax = fig.add_subplot(1, 1, 1)
    finite = np.asarray(field, float)[np.isfinite(field)]
    top = float(np.percentile(finite, 99.5)) if finite.size else 1.0
    mesh = ax.pcolormesh(1e3 * x, 1e3 * y, field, cmap=cmap, shading="nearest", vmin=min(0.0, float(finite.min(initial=0.0))),
                         vmax=top if top > 0 else None)
    mesh.set_clip_path(Circle((0.0, 0.0), 1e3 * R, transform=ax.transData))
    fig.colorbar(mesh, ax=ax, label=label, extend="max" if finite.size and finite.max() > top else "neither")
    X, Y = np.meshgrid(1e3 * x, 1e3 * y)
    ph = np.ma.masked_invalid(phi)
    if ph.max() > threshold > ph.min():
        ax.contour(X, Y, ph, levels=[threshold], colors="white", linewidths=1.5)
    up = np.nan_to_num(upar, nan=np.nan)
    if np.isfinite(up).any() and np.nanmax(up) > 0 > np.nanmin(up):
        ax.contour(X, Y, np.ma.masked_invalid(up), levels=[0.0], colors="red", linewidths=1.2, linestyles="--")
    t = np.linspace(0, 2 * math.pi, 361)
    ax.plot(1e3 * R * np.cos(t), 1e3 * R * np.sin(t), color="0.3", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"continuum, mean over t >= {avg_from:.3g} s; mid-chord surface angle {angle:.1f} deg")
    save_figure(fig, path, dpi)


def draw_profile(path, dpi, prof, omega, angle):
    depth, ut, ph, s0 = prof
    fig = new_figure(5.5, 4.5)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(ut, 1e3 * depth, "o-", ms=2, label="solids (time mean)")
    rigid = omega * (depth - s0)
    ax.plot(rigid, 1e3 * depth, "--", color="0.4", label="rigid rotation")
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("velocity along the surface [m/s]")
    ax.set_ylabel("depth below the free surface [mm]")
    ax.set_title(f"profile normal to the surface ({angle:.1f} deg) through the centre")
    ax.legend()
    save_figure(fig, path, dpi)
