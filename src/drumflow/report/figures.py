"""Shared figure plumbing: a matplotlib ``Figure`` without pyplot's global state, saved atomically."""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from drumflow.core.files import atomic_path


def new_figure(width_in: float = 7.0, height_in: float = 5.0) -> Figure:
    """A figure on an Agg canvas (no display, no pyplot state)."""
    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: str | Path, dpi: int = 150) -> Path:
    """Save ``fig`` as PNG to ``path`` atomically (temporary name, then :func:`os.replace`)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")
    return path
