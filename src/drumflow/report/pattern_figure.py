"""End-view drawing of a three-zone flow pattern, in the manner of 000 Fig. 4a.

The drum is drawn in drumflow's frame (gravity along -y, counter-clockwise rotation, A on the +x
side); Naumenko's figures are the mirror image. Only the object API of matplotlib is used
(:class:`matplotlib.figure.Figure` with the Agg canvas), so drawing never selects or changes the
global pyplot backend and works without a display.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, Patch, Polygon

from drumflow.models.analytic.pattern import FlowPattern
from drumflow.report.figures import save_figure

__all__ = ["draw_pattern", "default_velocity_scale"]

ZONE_STYLE = {
    "quasi_solid": ("#c7d3e0", "I quasi-solid body"),
    "free_fall": ("#f3b27a", "II non-free fall"),
    "sliding_layer": ("#a8d08d", "III sliding layer"),
}


def _nice(x: float) -> float:
    """A round number (1, 2 or 5 times a power of ten) not larger than x."""
    if x <= 0 or not math.isfinite(x):
        return 1.0
    e = math.floor(math.log10(x))
    for m in (5.0, 2.0, 1.0):
        if m * 10**e <= x:
            return m * 10**e
    return 10**e


def default_velocity_scale(pattern: FlowPattern) -> float:
    """Metres of drawing per m/s so that the wall speed omega R is drawn as 0.3 R."""
    return 0.3 * pattern.radius_m / (pattern.omega_rad_s * pattern.radius_m)


def draw_pattern(
    pattern: FlowPattern,
    path: "str | Path",
    title: str | None = None,
    velocity_scale_m_per_m_s: float | None = None,
    dpi: int = 150,
) -> Path:
    """Write a PNG of the flow pattern: drum, bed, free surface, sliding line AB (and both families
    of eqs 6-7 from A), the three zones, the layer profiles V_x3(y3) of every section and the
    linear quasi-solid profiles from V03 to Vs along the radius below each base O3, all to one
    velocity scale, with a legend and a velocity scale bar.

    Args:
        pattern: a :class:`~drumflow.models.analytic.pattern.FlowPattern`.
        path: output file; written atomically (``<name>.tmp.png`` in the same folder, then renamed).
        title: figure title; a default naming psi_omega and kappa is used when None.
        velocity_scale_m_per_m_s: drawing length per unit velocity; pass the same value to several
            calls to compare patterns on one scale (000 section 5). Default:
            :func:`default_velocity_scale`.
        dpi: resolution.

    Returns the path written.
    """
    path = Path(path)
    R = pattern.radius_m
    kv = default_velocity_scale(pattern) if velocity_scale_m_per_m_s is None else float(velocity_scale_m_per_m_s)
    if not (kv > 0 and math.isfinite(kv)):
        raise ValueError(f"velocity_scale_m_per_m_s={velocity_scale_m_per_m_s!r} must be a positive number")

    fig = Figure(figsize=(7.2, 8.0))
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0.04, 0.16, 0.92, 0.76])
    ax.set_aspect("equal")
    ax.set_axis_off()
    _draw_zones(ax, pattern, R)
    _draw_lines(ax, pattern, R)
    vmax = _draw_profiles(ax, pattern, R, kv)
    _draw_points(ax, pattern)
    _draw_rotation_and_gravity(ax, R)
    _draw_scale_bars(ax, R, kv, vmax)
    lim = 1.2 * R
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-1.2 * R, lim)
    _draw_legend(fig, pattern, R)
    _draw_titles(fig, pattern, R, title)
    return save_figure(fig, path, dpi)


def _draw_zones(ax, pattern: FlowPattern, R: float) -> None:
    # zones
    for key, (color, _label) in ZONE_STYLE.items():
        poly = pattern.zone_polygons[key]
        if len(poly) >= 3:
            ax.add_patch(Polygon(poly, closed=True, facecolor=color, edgecolor="none", zorder=1))
    ax.add_patch(Circle((0.0, 0.0), R, fill=False, lw=2.0, color="k", zorder=5))
    ax.plot([0], [0], marker="+", color="k", ms=8, zorder=5)



def _draw_lines(ax, pattern: FlowPattern, R: float) -> None:
    # free surface, layer base
    fs = pattern.free_surface_xy
    ax.plot(fs[:, 0], fs[:, 1], color="k", lw=1.4, zorder=4)
    lb = pattern.layer_base_xy
    ax.plot(lb[:, 0], lb[:, 1], color="#3b7a2a", lw=1.0, ls="--", zorder=4)

    # sliding lines
    for key, ls in (("upper", ":"), ("lower", "-.")):
        fam = pattern.sliding_families[key]
        if _length(fam) > 1e-3 * R:
            ax.plot(fam[:, 0], fam[:, 1], color="#b22222", lw=0.8, ls=ls, zorder=4)
    ab = pattern.sliding_line_xy
    ax.plot(ab[:, 0], ab[:, 1], color="#b22222", lw=0.9, zorder=6)
    zb = pattern.zone_boundary_ab_xy
    if len(zb) > 1:
        ax.plot(zb[:, 0], zb[:, 1], color="#b22222", lw=2.2, zorder=6)



def _draw_profiles(ax, pattern: FlowPattern, R: float, kv: float) -> float:
    """The layer and quasi-solid velocity profiles to one scale; returns the largest speed drawn."""
    # velocity profiles (000 steps 24-28), one scale
    vmax = pattern.omega_rad_s * R
    for sp in pattern.sections:
        o3 = sp.base_point_xy
        n3 = sp.normal_direction
        x3 = sp.flow_direction
        pts = o3[None, :] + sp.y3_m[:, None] * n3[None, :]
        tips = pts + (kv * sp.velocity_m_s)[:, None] * x3[None, :]
        ax.plot(pts[[0, -1], 0], pts[[0, -1], 1], color="k", lw=0.9, zorder=7)
        ax.plot(tips[:, 0], tips[:, 1], color="#1f4e99", lw=1.4, zorder=7)
        idx = np.unique(np.linspace(0, len(pts) - 1, 7).round().astype(int))
        for i in idx:
            _arrow(ax, pts[i], tips[i], "#1f4e99", lw=0.6)
        rr = sp.quasi_solid_r_m
        qpts = rr[:, None] * sp.radial_direction[None, :]
        qtips = qpts + (kv * sp.quasi_solid_velocity_m_s)[:, None] * sp.tangential_direction[None, :]
        ax.plot(qpts[[0, -1], 0], qpts[[0, -1], 1], color="k", lw=0.9, zorder=7)
        ax.plot(qtips[:, 0], qtips[:, 1], color="#6a3d9a", lw=1.2, zorder=7)
        for i in np.unique(np.linspace(0, len(qpts) - 1, 6).round().astype(int)):
            _arrow(ax, qpts[i], qtips[i], "#6a3d9a", lw=0.6)
        ax.plot([o3[0]], [o3[1]], "o", color="k", ms=3, zorder=8)
        vmax = max(vmax, float(np.max(np.abs(sp.velocity_m_s))))

    return vmax


def _draw_points(ax, pattern: FlowPattern) -> None:
    # named points
    offsets = {"A": (6, 4), "H": (6, -8), "B": (6, -10), "C": (-12, 6), "D": (-12, 4), "E": (-4, -14)}
    for name, (dx, dy) in offsets.items():
        p = pattern.points_xy.get(name)
        if p is None:
            continue
        ax.plot([p[0]], [p[1]], "o", color="k", ms=3.5, zorder=9)
        ax.annotate(name, p, xytext=(dx, dy), textcoords="offset points", fontsize=10, zorder=9)



def _draw_rotation_and_gravity(ax, R: float) -> None:
    # rotation and gravity
    ang0, ang1 = math.radians(100), math.radians(140)
    rr = 1.08 * R
    ax.add_patch(
        FancyArrowPatch(
            (rr * math.cos(ang0), rr * math.sin(ang0)),
            (rr * math.cos(ang1), rr * math.sin(ang1)),
            connectionstyle="arc3,rad=0.2",
            arrowstyle="-|>",
            mutation_scale=12,
            color="k",
            lw=1.2,
        )
    )
    ax.annotate("ω", (1.13 * R * math.cos(math.radians(120)), 1.13 * R * math.sin(math.radians(120))),
                fontsize=12, ha="center", va="center")
    ax.add_patch(FancyArrowPatch((-1.05 * R, 0.95 * R), (-1.05 * R, 0.72 * R), arrowstyle="-|>",
                                 mutation_scale=12, color="k", lw=1.2))
    ax.annotate("g", (-1.0 * R, 0.83 * R), fontsize=12)



def _draw_scale_bars(ax, R: float, kv: float, vmax: float) -> None:
    # scale bar
    vref = _nice(0.5 * vmax)
    x0, y0 = -R, -1.13 * R
    _arrow(ax, np.array([x0, y0]), np.array([x0 + kv * vref, y0]), "k", lw=1.5)
    ax.annotate(f"{vref:g} m/s", (x0 + 0.5 * kv * vref, y0), xytext=(0, 5), textcoords="offset points",
                ha="center", fontsize=9)
    lref = _nice(0.5 * R)
    xb = 0.35 * R
    ax.plot([xb, xb + lref], [y0, y0], color="k", lw=3, solid_capstyle="butt")
    ax.annotate(f"{lref * 100:g} cm", (xb + 0.5 * lref, y0), xytext=(0, 5), textcoords="offset points",
                ha="center", fontsize=9)



def _draw_legend(fig, pattern: FlowPattern, R: float) -> None:
    handles = [Patch(facecolor=c, label=lab) for c, lab in ZONE_STYLE.values()]
    handles += [
        Line2D([], [], color="#b22222", lw=2.2, label="sliding line AB, boundary of zone II"),
        Line2D([], [], color="#b22222", lw=0.9, label="sliding line beyond B (eqs 6-7)"),
    ]
    for key, ls in (("upper", ":"), ("lower", "-.")):
        if _length(pattern.sliding_families[key]) > 1e-3 * R:
            handles.append(Line2D([], [], color="#b22222", lw=0.8, ls=ls, label=f"{key}-sign family from A"))
    handles += [
        Line2D([], [], color="k", lw=1.4, label="free surface A-C-D"),
        Line2D([], [], color="#3b7a2a", lw=1.0, ls="--", label="layer base C-B-E"),
        Line2D([], [], color="#1f4e99", lw=1.4, label="layer profile $V_{x3}(y_3)$ (eq 14)"),
        Line2D([], [], color="#6a3d9a", lw=1.2, label="quasi-solid profile $V_{03}$..$V_s$"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=8, frameon=False)



def _draw_titles(fig, pattern: FlowPattern, R: float, title: str | None) -> None:
    if title is None:
        title = (
            f"Three-zone flow pattern (000): ψω = {pattern.psi_omega:.2f}, κ = {pattern.fill:.2f}, "
            f"R = {R * 100:g} cm"
        )
    sub = (
        f"αl = {math.degrees(pattern.alpha_l_rad):.1f}°, α1 = {math.degrees(pattern.alpha1_rad):.1f}°, "
        f"surface {math.degrees(pattern.surface_angle_rad):.1f}°, φ = "
        f"{math.degrees(pattern.internal_friction_angle_rad):.0f}°; zones I/II/III = "
        + "/".join(f"{100 * pattern.zone_mass_fractions[k]:.0f}%" for k in ZONE_STYLE)
    )
    if pattern.estimated_inputs:
        sub += "\nestimated: " + ", ".join(pattern.estimated_inputs)
    fig.suptitle(title, fontsize=11, y=0.985)
    fig.text(0.5, 0.935, sub, ha="center", va="top", fontsize=8.5)


def _arrow(ax, p, q, color, lw=0.8):
    d = q - p
    if math.hypot(d[0], d[1]) <= 0.0:
        return
    ax.add_patch(
        FancyArrowPatch(tuple(p), tuple(q), arrowstyle="-|>", mutation_scale=6, color=color, lw=lw,
                        shrinkA=0, shrinkB=0, zorder=7)
    )


def _length(xy: np.ndarray) -> float:
    if len(xy) < 2:
        return 0.0
    return float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))
