"""What a model hands back to the run pipeline: metrics, fields and figure makers.

The pipeline (:func:`drumflow.api.run`) adds the keys every result has (``drumflow_version``,
``model``, ``wall_time_s``) and writes the result folder; a model never writes files itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

@dataclass(frozen=True)
class FigureRequest:
    """A figure a model asks for: ``kind`` names the drawing in :mod:`drumflow.report.model_figures`
    (a model never draws or writes files itself), ``data`` its keyword arguments."""

    kind: str
    data: dict


@dataclass
class ModelResult:
    """The output of one model run.

    Attributes:
        metrics: the metrics.json keys the model can give (SI, angles in degrees); absent keys mean the
            model cannot give them -- never ``None`` or NaN.
        fields: an ``xarray.Dataset`` with CF-style names and units, or ``None``.
        figures: file stem (``"pattern"``) -> :class:`FigureRequest` drawn by the report layer into
            ``figures/<stem>.png``.
        captions: file stem -> one sentence for the report.
        measurable: what the shared measurement layer should measure (particle frames, a fields
            dataset, a path), or ``None``; :func:`drumflow.api.run` adds the measured metrics the
            model did not give itself, so every model is measured on the same definitions.
        measured_keys: the measured keys to add (None: every key the model did not give).
    """

    metrics: dict[str, Any]
    fields: Any = None
    figures: dict[str, FigureRequest] = field(default_factory=dict)
    captions: dict[str, str] = field(default_factory=dict)
    measurable: Any = None
    measured_keys: tuple[str, ...] | None = None


class RunStopped(RuntimeError):
    """A model run stopped before its end (guard: NaN, runaway speed or energy, overlap, mass drift;
    an unsupported option found at set-up): the message names the likely cause and the last good
    checkpoint. The CLI prints it on one line and exits with status 1."""
