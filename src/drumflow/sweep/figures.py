"""The figures a sweep user looks for first: each metric against each axis, and the regime map
(Froude number against fill) coloured by the regime each point gave, with the analytic boundaries of
:func:`drumflow.models.analytic.regimes.regime_boundaries` drawn over it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from drumflow.models.analytic import regimes
from drumflow.report.figures import new_figure, save_figure
from drumflow.report.regime_map import REGIME_COLOURS

#: metrics drawn against each axis, when the sweep has them
METRICS_DRAWN = ("angle_of_repose_deg", "flowing_depth_m", "surface_velocity_max_m_s", "froude", "froude_modified")


def metrics_against_axes(frame, fields: list[str], directory: Path, dpi: int = 120) -> list[Path]:
    """One figure per axis, ``metrics_vs_<field>.png``: a panel per metric, a point per sweep point."""
    done = frame[frame["status"] == "complete"]
    metrics = [m for m in METRICS_DRAWN if m in done.columns and done[m].notna().any()]
    written = []
    for field in fields:
        if not metrics:
            break
        fig = new_figure(4.0 * len(metrics), 3.4)
        axes = fig.subplots(1, len(metrics), squeeze=False)[0]
        for ax, metric in zip(axes, metrics):
            colours = [REGIME_COLOURS.get(r, "#333333") for r in done.get("regime", [])] if "regime" in done else "#333333"
            ax.scatter(done[field], done[metric], s=12, c=colours, edgecolors="none")
            ax.set_xlabel(field)
            ax.set_ylabel(metric)
            if field.endswith("speed_rpm") or metric in ("froude",):
                ax.set_xscale("linear")
            ax.grid(alpha=0.3)
        fig.suptitle(f"sweep metrics against {field} (points coloured by regime)")
        path = directory / f"metrics_vs_{field.replace('.', '_')}.png"
        save_figure(fig, path, dpi)
        written.append(path)
    return written


def regime_map(frame, base_case, directory: Path, dpi: int = 120) -> Path | None:
    """``regime_map.png`` when the sweep gives Fr and fill: points coloured by their regime, with the
    analytic boundaries for the base case's wall friction, d/D and bed angle."""
    done = frame[frame["status"] == "complete"]
    if "froude" not in done or "regime" not in done or done.empty:
        return None
    fill = done["operation.fill"] if "operation.fill" in done else np.full(len(done), base_case.operation.fill)
    fig = new_figure(8.5, 6.0)
    ax = fig.subplots()
    for name in regimes.REGIMES:
        mask = (done["regime"] == name).to_numpy()
        if mask.any():
            ax.scatter(np.asarray(fill)[mask], done["froude"].to_numpy()[mask], s=14, c=REGIME_COLOURS[name],
                       label=f"{name} ({int(mask.sum())})", edgecolors="none")
    m = base_case.material
    fills = np.linspace(0.005, 0.995, 300)
    bounds = regimes.regime_boundaries(fills, m.wall_friction, m.particle_diameter_m / (2 * base_case.drum.radius_m),
                                       math.atan(m.mu_d))
    for key, style in (("slipping", "-"), ("slumping|rolling", "--"), ("rolling|cascading", "--"),
                       ("cascading|cataracting", "--"), ("centrifuging", "-.")):
        line = np.where(bounds[key] > 0, bounds[key], np.nan)
        ax.plot(fills, line, "k" + style, lw=1.2)
    ax.set_yscale("log")
    ax.set_xlim(0, 1)
    ax.set_xlabel("fill degree at rest (-)")
    ax.set_ylabel(r"Froude number Fr = $\omega^2 R / g$")
    ax.set_title("Sweep regime map: each point coloured by the regime it gave; lines: analytic boundaries")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
    path = directory / "regime_map.png"
    save_figure(fig, path, dpi)
    return path
