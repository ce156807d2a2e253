"""The Python API; the command line is a thin layer over these functions.

>>> import drumflow
>>> result = drumflow.run()                      # the built-in default case  # doctest: +SKIP
>>> result.metrics["regime"]                                                   # doctest: +SKIP
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drumflow import __version__
from drumflow.case import Case, load_case
from drumflow.core.files import RunLog, atomic_write_text, write_json, write_netcdf
from drumflow.core.registry import load_model


@dataclass(frozen=True)
class RunOutput:
    """Where a run wrote its result folder, and its metrics."""

    directory: Path
    metrics: dict[str, Any]

    @property
    def metrics_path(self) -> Path:
        return self.directory / "metrics.json"


def resolve(case: Case | str | Path | None) -> Case:
    """A :class:`Case` from a case, a case-file path, or ``None`` (the built-in default)."""
    if isinstance(case, Case):
        return case
    return load_case(case)


def run(case: Case | str | Path | None = None, out: str | Path | None = None) -> RunOutput:
    """Run a case on its model and write the result folder (SPEC.md "Result folder").

    Args:
        case: a :class:`Case`, a path to a case TOML, or ``None`` for the built-in default case.
        out: the result folder; default ``case.output.directory``.

    Every file is written atomically; ``log.txt`` is written also when the model fails.
    """
    case = resolve(case)
    directory = Path(out if out is not None else case.output.directory)
    if out is not None:  # the resolved case records where it was written
        case = case.model_copy(update={"output": case.output.model_copy(update={"directory": str(directory)})})
    directory.mkdir(parents=True, exist_ok=True)
    log = RunLog()
    log.info(f"drumflow {__version__}: model {case.model.kind!r}, result folder {directory}")
    atomic_write_text(directory / "case.toml", case.to_toml())
    start = time.perf_counter()
    try:
        runner = load_model(case.model.kind)
        result = runner(case, log)
        wall_time_s = time.perf_counter() - start
        metrics = {"drumflow_version": __version__, "model": case.model.kind}
        metrics.update(result.metrics)
        if result.measurable is not None:
            from drumflow.measure.measure import measure as measure_source

            measured = measure_source(result.measurable, case=case, figures=False)
            for key, value in measured.items():
                if key not in metrics and key not in ("model", "drumflow_version", "wall_time_s"):
                    metrics[key] = value
            log.info("measured the model output with drumflow.measure")
        metrics["wall_time_s"] = wall_time_s
        log.info(f"model finished in {wall_time_s:.3f} s")

        if result.fields is not None:
            write_netcdf(directory / "fields.nc", result.fields)
            log.info("wrote fields.nc")
        written_figures: list[str] = []
        if case.output.figures:
            for stem, make in result.figures.items():
                make(directory / "figures" / f"{stem}.png", case.output.dpi)
                written_figures.append(stem)
            log.info(f"wrote figures: {', '.join(written_figures) or 'none'}")
        write_json(directory / "metrics.json", metrics)
        log.info("wrote metrics.json")

        from drumflow.report.html import render_report

        atomic_write_text(
            directory / "report.html",
            render_report(case, metrics, written_figures, result.captions, log.text()),
        )
        log.info("wrote report.html")
    except BaseException as exc:
        log.info(f"FAILED: {type(exc).__name__}: {exc}")
        raise
    finally:
        atomic_write_text(directory / "log.txt", log.text())
    return RunOutput(directory=directory, metrics=metrics)


def measure(source, out: str | Path | None = None, case: Case | str | Path | None = None, **options) -> dict[str, Any]:
    """Metrics (and with ``out`` fields and figures) of any source: a drumflow result folder, a
    LIGGGHTS/LAMMPS dump, VTK files, continuum fields or an end-view photograph
    (:func:`drumflow.measure.measure.measure`; ``drumflow measure`` is the same call)."""
    from drumflow.measure.measure import measure as measure_source

    return measure_source(source, case=None if case is None else resolve(case), out=out, **options)


def regime(case: Case | str | Path | None = None, out: str | Path | None = None) -> dict[str, Any]:
    """The regime and dimensionless groups of a case (the answer of ``drumflow regime``).

    With ``out``, also writes ``out/regime.json`` and the regime map ``out/regime_map.png``.
    """
    import math

    from drumflow.models.analytic.model import regime_summary

    case = resolve(case)
    answer = regime_summary(case)
    if out is not None:
        from drumflow.report.regime_map import draw_regime_map

        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        write_json(out / "regime.json", answer)
        m = case.material
        draw_regime_map(
            out / "regime_map.png", m.wall_friction, m.particle_diameter_m / (2 * case.drum.radius_m),
            math.atan(m.mu_d), case_point=(case.operation.fill, answer["froude"]), dpi=case.output.dpi,
        )
    return answer


def pattern(case: Case | str | Path | None = None, out: str | Path | None = None) -> dict[str, Any]:
    """The three-zone flow pattern of seed 000 for a case (the answer of ``drumflow pattern``).

    Returns the pattern metrics (SPEC.md keys plus the pattern's own); with ``out``, writes
    ``out/pattern.png`` and ``out/metrics.json``. Raises ``ValueError`` with the reason when the
    pattern cannot be built for the case (e.g. a regime without a sliding layer).
    """
    from drumflow.models.analytic.model import analytic_answers, analytic_metrics

    case = resolve(case)
    answers = analytic_answers(case)
    if answers.pattern is None:
        raise ValueError(answers.pattern_note)
    metrics = {"drumflow_version": __version__, "model": "analytic"}
    metrics.update(analytic_metrics(answers))
    if out is not None:
        from drumflow.report.pattern_figure import draw_pattern

        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        draw_pattern(answers.pattern, out / "pattern.png", dpi=case.output.dpi)
        write_json(out / "metrics.json", metrics)
    return metrics
