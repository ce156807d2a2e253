"""Parameter sweeps: a base case, axes, a design; every point an ordinary run (or, for the analytic
model, one vectorised batch), gathered into one table and the figures a user looks for first.

Output folder::

    sweep.json       the sweep as read: its spec and the base case data
    points/<id>/     each point's result folder (runs mode) with its status.json, written last
    sweep.csv        one row per point: status (complete, failed, not_done), axis values, metrics, message
    sweep.nc         the same as an xarray dataset, axes as dimensions for factorial designs
    figures/         metrics against each axis; the regime map
    sweep_state.json the spec's hash and the completed state (a rerun of a finished sweep does nothing)

A point's status comes from its own folder (:mod:`drumflow.sweep.execute`): a rerun of the same sweep
into the same folder runs the points without a finished ``status.json`` -- never run, or stopped by
Ctrl-C -- and keeps the others. An interrupted point is never recorded as failed.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from drumflow.case import build_case
from drumflow.core.files import atomic_write_text, clean_stale_temporaries, write_json
from drumflow.sweep import execute, figures, gather
from drumflow.sweep.execute import BATCH_MODELS, NOT_DONE
from drumflow.sweep.spec import Sweep, SweepSpec, load_sweep, sweep_from_data

__all__ = ["BATCH_MODELS", "Sweep", "SweepInterrupted", "SweepOutput", "SweepSpec", "load_sweep", "run_sweep",
           "sweep_from_data"]


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a sweep: the finished points are kept, the others run on the next run of the
    same sweep; the message says how many of each."""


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


def _sweep_data(sweep: Sweep) -> dict[str, Any]:
    return {"spec": sweep.spec.model_dump(mode="json"), "base": sweep.base_data}


def _spec_hash(sweep: Sweep) -> str:
    text = json.dumps(_sweep_data(sweep), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def choose_mode(sweep: Sweep) -> str:
    """``runs`` or ``batch`` for a sweep (see :class:`drumflow.sweep.spec.Execution`)."""
    mode = sweep.spec.execution.mode
    kind = build_case(sweep.base_data).model.kind
    if mode == "batch" and kind not in BATCH_MODELS:
        raise ValueError(f"execution.mode = 'batch': the {kind!r} model has no batch evaluator (only {BATCH_MODELS})")
    if mode == "auto":
        batchable = kind in BATCH_MODELS and len(sweep.points) > sweep.spec.execution.batch_threshold
        return "batch" if batchable else "runs"
    return mode


def point_records(sweep: Sweep, out: Path, not_done: dict[str, str] | None = None) -> dict[str, dict[str, Any]]:
    """Every point's record, read from its own folder: its ``status.json`` when it finished, else
    ``not_done`` with the reason when one is known (``not_done`` maps point ids to reasons)."""
    not_done = not_done or {}
    records: dict[str, dict[str, Any]] = {}
    for point in sweep.points:
        status = execute.read_status(execute.point_directory(out, point))
        if status is None:
            reason = not_done.get(point.point_id, "not run yet")
            status = {"point": point.point_id, "status": NOT_DONE, "message": f"not done ({reason}); "
                      "runs on the next run of the sweep"}
        records[point.point_id] = status
    return records


def run_sweep(
    sweep: Sweep | str | Path,
    out: str | Path,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool = True,
    retry_failed: bool = False,
) -> SweepOutput:
    """Run (or resume) a sweep into ``out`` and gather its table and figures.

    Runs mode: the points with a finished ``status.json`` in their folder are kept (those that
    failed run again with ``retry_failed``), the others run. Ctrl-C raises :class:`SweepInterrupted`
    after the table of the points finished so far is written.
    """
    start = time.perf_counter()
    if not isinstance(sweep, Sweep):
        sweep = load_sweep(Path(sweep))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for folder in (out, out / "figures"):  # what a killed earlier run of this sweep left
        clean_stale_temporaries(folder, recursive=False)
    mode = choose_mode(sweep)
    digest = _spec_hash(sweep)
    state_path = out / "sweep_state.json"
    state = json.loads(state_path.read_text()) if state_path.is_file() else {}
    if state.get("hash") not in (None, digest):
        raise ValueError(
            f"{out}: holds a different sweep (hash {state.get('hash')}, this one {digest}); choose another --out"
        )
    atomic_write_text(out / "sweep.json", json.dumps(_sweep_data(sweep), indent=2, default=str) + "\n")

    if mode == "batch":
        if state.get("complete") and state.get("mode") == "batch" and (out / "sweep.csv").is_file():
            frame = gather.read_table(out / "sweep.csv")
            return SweepOutput(out, frame, mode, 0, time.perf_counter() - start)
        records = {record["point"]: record for record in execute.run_batch(sweep)}
        points_run = len(sweep.points)
    else:
        records, points_run = _run_the_points_not_done(sweep, out, scheduler, workers, progress, retry_failed,
                                                      state_path, digest)
    frame = gather.write_tables(sweep, records, out)
    _figures(sweep, frame, out / "figures")
    write_json(state_path, {"hash": digest, "mode": mode, "points": len(sweep.points),
                            "complete": bool((frame["status"] != NOT_DONE).all())})
    return SweepOutput(out, frame, mode, points_run, time.perf_counter() - start)


def _run_the_points_not_done(sweep: Sweep, out: Path, scheduler, workers, progress: bool, retry_failed: bool,
                             state_path: Path, digest: str) -> tuple[dict[str, dict[str, Any]], int]:
    """Runs mode: run the points without a finished status (and the failed ones with
    ``retry_failed``); the records are then read from the points' folders."""
    records = point_records(sweep, out)
    again = (NOT_DONE, "failed") if retry_failed else (NOT_DONE,)
    todo = [p for p in sweep.points if records[p.point_id]["status"] in again]
    not_done: dict[str, str] = {}
    if todo:
        bar, task = _progress(progress, len(sweep.points), len(sweep.points) - len(todo))
        try:
            not_done = execute.run_points(
                sweep, out, todo, scheduler=scheduler, workers=workers,
                on_done=(lambda r: bar.advance(task)) if bar is not None else None,
            )
        except KeyboardInterrupt:
            records = point_records(sweep, out, {p.point_id: "interrupted" for p in todo})
            frame = gather.write_tables(sweep, records, out)
            write_json(state_path, {"hash": digest, "mode": "runs", "points": len(sweep.points), "complete": False})
            left = int((frame["status"] == NOT_DONE).sum())
            raise SweepInterrupted(
                f"sweep interrupted: {len(sweep.points) - left} of {len(sweep.points)} points finished and kept, "
                f"{left} not done; the same command runs them (table so far: {out / 'sweep.csv'})"
            ) from None
        finally:
            if bar is not None:
                bar.stop()
    return point_records(sweep, out, not_done), len(todo)


def _figures(sweep: Sweep, frame, directory: Path) -> None:
    """The sweep's figures: each metric against each axis, and the regime map."""
    figures.metrics_against_axes(frame, sweep.fields, directory)
    figures.regime_map(frame, build_case(sweep.base_data), directory)


def _progress(enabled: bool, total: int, completed: int):
    if not enabled:
        return None, None
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(), transient=False)
    bar.start()
    task = bar.add_task("points", total=total, completed=completed)
    return bar, task
