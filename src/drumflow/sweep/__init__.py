"""Parameter sweeps: a base case, axes, a design; every point an ordinary run (or, for the analytic
model, one vectorised batch), gathered into one table and the figures a user looks for first.

Output folder::

    sweep.toml       the sweep file as read
    points/<id>/     each point's result folder (runs mode) with its status.json
    sweep.csv        one row per point: status, axis values, metrics, message
    sweep.nc         the same as an xarray dataset, axes as dimensions for factorial designs
    figures/         metrics against each axis; the regime map
    sweep_state.json the spec's hash and the completed state (a rerun of a finished sweep does nothing)
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drumflow.core.files import atomic_write_text, write_json
from drumflow.sweep.spec import Sweep, SweepSpec, load_sweep, sweep_from_data

__all__ = ["Sweep", "SweepOutput", "SweepSpec", "load_sweep", "run_sweep", "sweep_from_data"]

BATCH_MODELS = ("analytic",)


@dataclass(frozen=True)
class SweepOutput:
    directory: Path
    frame: Any  # pandas.DataFrame
    mode: str
    points_run: int
    wall_time_s: float

    @property
    def counts(self) -> dict[str, int]:
        return {k: int(v) for k, v in self.frame["status"].value_counts().items()}


def _spec_hash(sweep: Sweep) -> str:
    text = json.dumps({"spec": sweep.spec.model_dump(mode="json"), "base": sweep.base_data}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def choose_mode(sweep: Sweep) -> str:
    """``runs`` or ``batch`` for a sweep (see :class:`drumflow.sweep.spec.Execution`)."""
    from drumflow.case import build_case

    mode = sweep.spec.execution.mode
    kind = build_case(sweep.base_data).model.kind
    if mode == "batch" and kind not in BATCH_MODELS:
        raise ValueError(f"execution.mode = 'batch': the {kind!r} model has no batch evaluator (only {BATCH_MODELS})")
    if mode == "auto":
        batchable = kind in BATCH_MODELS and len(sweep.points) > sweep.spec.execution.batch_threshold
        return "batch" if batchable else "runs"
    return mode


def run_sweep(
    sweep: Sweep | str | Path,
    out: str | Path,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool = True,
    retry_failed: bool = False,
) -> SweepOutput:
    """Run (or resume) a sweep into ``out`` and gather its table and figures."""
    from drumflow.case import build_case
    from drumflow.sweep import execute, figures, gather

    start = time.perf_counter()
    if not isinstance(sweep, Sweep):
        source = Path(sweep)
        sweep = load_sweep(source)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    mode = choose_mode(sweep)
    digest = _spec_hash(sweep)
    state_path = out / "sweep_state.json"
    state = json.loads(state_path.read_text()) if state_path.is_file() else {}
    if state.get("hash") not in (None, digest):
        raise ValueError(
            f"{out}: holds a different sweep (hash {state.get('hash')}, this one {digest}); choose another --out"
        )
    atomic_write_text(out / "sweep.json", json.dumps({"spec": sweep.spec.model_dump(mode="json"), "base": sweep.base_data}, indent=2, default=str) + "\n")

    points_run = 0
    records: dict[str, dict[str, Any]] = {}
    if mode == "batch":
        if state.get("complete") and state.get("mode") == "batch" and (out / "sweep.csv").is_file():
            import pandas as pd

            frame = pd.read_csv(out / "sweep.csv", keep_default_na=False, na_values=[""])
            return SweepOutput(out, frame, mode, 0, time.perf_counter() - start)
        for record in execute.run_batch(sweep):
            records[record["point"]] = record
        points_run = len(sweep.points)
    else:
        todo = []
        for point in sweep.points:
            status = execute.read_status(execute.point_directory(out, point))
            if status is not None and (status.get("status") == "complete" or not retry_failed):
                records[point.point_id] = status
            else:
                todo.append(point)
        points_run = len(todo)
        if todo:
            bar, task = _progress(progress, len(sweep.points), len(sweep.points) - len(todo))
            try:
                done = execute.run_points(
                    sweep, out, todo, scheduler=scheduler, workers=workers,
                    on_done=(lambda r: bar.advance(task)) if bar is not None else None,
                )
            finally:
                if bar is not None:
                    bar.stop()
            for record in done:
                records[record["point"]] = record
    frame = gather.write_tables(sweep, records, out)
    fig_dir = out / "figures"
    base_case = build_case(sweep.base_data)
    figures.metrics_against_axes(frame, sweep.fields, fig_dir)
    figures.regime_map(frame, base_case, fig_dir)
    write_json(state_path, {"hash": digest, "mode": mode, "points": len(sweep.points),
                            "complete": bool((frame["status"] != "missing").all())})
    return SweepOutput(out, frame, mode, points_run, time.perf_counter() - start)


def _progress(enabled: bool, total: int, completed: int):
    if not enabled:
        return None, None
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(), transient=False)
    bar.start()
    task = bar.add_task("points", total=total, completed=completed)
    return bar, task
