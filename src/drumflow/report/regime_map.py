"""The regime map: Froude number (log axis) against fill degree, regions coloured by regime.

Uses :func:`drumflow.models.analytic.regimes.classify_regime_grid` on a fine grid, so the map shows exactly
what the classifier answers; the analytic boundaries of :func:`~drumflow.models.analytic.regimes.regime_boundaries`
are drawn over it as lines. Regions where ``transition`` is true (two bands or criteria overlap) are
drawn lighter and hatched. Matplotlib's object API only (no pyplot, no global state); the file is
written atomically (temporary name in the same folder, then ``os.replace``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap, to_rgb
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from drumflow.report.figures import new_figure, save_figure
from drumflow.models.analytic.regimes import (
    DEFAULT_BED_FRICTION_ANGLE_RAD,
    HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO,
    REGIMES,
    classify_regime_grid,
    critical_wall_friction,
    regime_boundaries,
)

#: Axis ranges of the map.
FROUDE_RANGE = (1e-6, 10.0)
FILL_RANGE = (0.0, 1.0)

#: One colour per regime, in :data:`REGIMES` order.
REGIME_COLOURS = {
    "slipping": "#8c8c8c",
    "slumping": "#4c72b0",
    "rolling": "#55a868",
    "cascading": "#dd8452",
    "cataracting": "#c44e52",
    "centrifuging": "#8172b2",
}

_FILL_CELLS = 240
_FROUDE_CELLS_PER_DECADE = 60


def _lighter(colour: str, amount: float = 0.55) -> tuple[float, float, float]:
    rgb = np.asarray(to_rgb(colour))
    return tuple(rgb + (1.0 - rgb) * amount)


def draw_regime_map(
    path,
    wall_friction: float,
    particle_to_drum_diameter_ratio: float,
    bed_friction_angle_rad: float = DEFAULT_BED_FRICTION_ANGLE_RAD,
    case_point: tuple[float, float] | None = None,
    title: str | None = None,
    henein_reference_ratio: float | None = HENEIN_REFERENCE_PARTICLE_TO_DRUM_RATIO,
    dpi: int = 120,
) -> Path:
    """Draw the regime map of one wall friction, d/D and bed angle to ``path`` (format from its suffix).

    case_point: ``(fill, froude)`` of the case, marked with a star (clamped to the axes, with a note,
    when it lies outside them); title: the figure title (a default names the parameters).
    Returns the path written. The folder must exist.
    """
    path = Path(path)
    fill_edges = np.linspace(*FILL_RANGE, _FILL_CELLS + 1)
    decades = np.log10(FROUDE_RANGE[1]) - np.log10(FROUDE_RANGE[0])
    froude_edges = np.logspace(
        np.log10(FROUDE_RANGE[0]), np.log10(FROUDE_RANGE[1]), int(round(decades * _FROUDE_CELLS_PER_DECADE)) + 1
    )
    fill_centres = 0.5 * (fill_edges[:-1] + fill_edges[1:])
    froude_centres = np.sqrt(froude_edges[:-1] * froude_edges[1:])
    codes, transition = classify_regime_grid(
        froude_centres[:, None],
        fill_centres[None, :],
        wall_friction,
        particle_to_drum_diameter_ratio,
        bed_friction_angle_rad,
        henein_reference_ratio=henein_reference_ratio,
        return_transition=True,
    )
    n = len(REGIMES)
    colours = [REGIME_COLOURS[name] for name in REGIMES] + [_lighter(REGIME_COLOURS[name]) for name in REGIMES]
    cmap = ListedColormap(colours)
    norm = BoundaryNorm(np.arange(-0.5, 2 * n + 0.5), cmap.N)
    colour_index = codes.astype(int) + n * transition.astype(int)

    fig = new_figure(9.0, 6.0)
    ax = fig.add_subplot()
    ax.pcolormesh(fill_edges, froude_edges, colour_index, cmap=cmap, norm=norm, shading="flat", rasterized=True)
    if transition.any():
        ax.contourf(
            fill_centres, froude_centres, transition.astype(float), levels=[0.5, 1.5], colors="none", hatches=["///"]
        )

    bounds = regime_boundaries(
        fill_centres, wall_friction, particle_to_drum_diameter_ratio, bed_friction_angle_rad, henein_reference_ratio
    )
    line_handles = []

    def _line(key, label, **style):
        values = np.asarray(bounds[key], dtype=float)
        shown = np.where(np.isfinite(values) & (values > 0.0), values, np.nan)
        if np.all(np.isnan(shown)):
            return
        (handle,) = ax.plot(fill_centres, shown, label=label, **style)
        line_handles.append(handle)

    # The slipping limit is where wall_friction equals the critical wall friction, a function of fill
    # and Fr: drawn as its zero contour (it turns vertical where the centrifugal grip stops mattering).
    # Centrifuging overrides slipping, so the contours stop at the centrifuging line.
    mu_low, mu_mid, mu_high = critical_wall_friction(fill_centres[None, :], bed_friction_angle_rad, froude_centres[:, None])
    above_centrifuging = froude_centres[:, None] >= bounds["centrifuging"][None, :]
    if np.any(mu_mid > wall_friction) and np.any(mu_mid <= wall_friction):
        field = np.ma.masked_where(above_centrifuging, mu_mid - wall_friction)
        ax.contour(fill_centres, froude_centres, field, levels=[0.0], colors="black", linewidths=1.8)
        line_handles.append(Line2D([], [], color="black", lw=1.8, label="slipping limit (wall friction balance)"))
    for estimate in (mu_low, mu_high):
        if np.any(estimate > wall_friction) and np.any(estimate <= wall_friction):
            field = np.ma.masked_where(above_centrifuging, estimate - wall_friction)
            ax.contour(fill_centres, froude_centres, field, levels=[0.0], colors="black", linewidths=0.6, linestyles=":")
    _line("slumping|rolling", "Mellmann band boundaries (overlap midpoints)", color="black", lw=1.0, ls="--")
    for key in ("rolling|cascading", "cascading|cataracting"):
        values = bounds[key]
        ax.plot(fill_centres, values, color="black", lw=1.0, ls="--")
    for key in ("slumping|rolling_low", "slumping|rolling_high", "rolling|cascading_low", "rolling|cascading_high"):
        ax.plot(fill_centres, bounds[key], color="black", lw=0.6, ls=":")
    line_handles.append(Line2D([], [], color="black", lw=0.6, ls=":", label="band overlap edges"))
    _line("single_grain_centrifuging", "single grain centrifuges, R/(R - d/2)", color="#333333", lw=1.0, ls="-.")
    _line("centrifuging", "centrifuging, Juarez et al. 2011", color="black", lw=1.8, ls="-.")

    if case_point is not None:
        case_fill, case_froude = (float(v) for v in case_point)
        shown_fill = min(max(case_fill, FILL_RANGE[0]), FILL_RANGE[1])
        shown_froude = min(max(case_froude, FROUDE_RANGE[0]), FROUDE_RANGE[1])
        (star,) = ax.plot(
            shown_fill, shown_froude, marker="*", markersize=18, color="gold", markeredgecolor="black",
            linestyle="none", label=f"case: fill {case_fill:.3g}, Fr {case_froude:.3g}",
        )
        line_handles.append(star)
        if (shown_fill, shown_froude) != (case_fill, case_froude):
            ax.annotate("case off scale", (shown_fill, shown_froude), textcoords="offset points", xytext=(10, -16))

    ax.set_yscale("log")
    ax.set_xlim(*FILL_RANGE)
    ax.set_ylim(*FROUDE_RANGE)
    ax.set_xlabel("fill degree at rest (-)")
    ax.set_ylabel(r"Froude number Fr = $\omega^2 R / g$")
    if title is None:
        title = (
            f"Regime map: wall friction {wall_friction:g}, d/D = {particle_to_drum_diameter_ratio:.3g}, "
            f"bed angle {np.degrees(bed_friction_angle_rad):.1f} deg"
        )
    ax.set_title(title)
    regime_handles = [Patch(facecolor=REGIME_COLOURS[name], label=name) for name in REGIMES]
    regime_handles.append(
        Patch(facecolor=_lighter("#777777"), hatch="///", label="transition (bands overlap)")
    )
    ax.legend(handles=regime_handles + line_handles, loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
    save_figure(fig, path, dpi)
    return path


__all__ = ["FILL_RANGE", "FROUDE_RANGE", "REGIME_COLOURS", "draw_regime_map"]
