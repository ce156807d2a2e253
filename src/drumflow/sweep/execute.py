"""Running a sweep's points: ordinary runs on a Dask cluster, or one vectorised batch.

Runs mode: each point is :func:`drumflow.api.run` of its case into ``points/<id>/``; the last file a
point writes is ``status.json`` (atomically), so a point with one is finished -- ``complete`` or
``failed`` with its message -- and a point without one was interrupted and is run again. A point's
own failure (invalid combination, unstable run) is caught inside the task and recorded; a dead worker
is the scheduler's business: Dask reschedules its tasks, and after ``max_retries`` deaths of workers
running a point (Dask's ``allowed-failures``) the point is recorded as failed.

Execution is on a local Dask cluster (worker processes, ``threads_per_worker`` threads each, with
``NUMBA_NUM_THREADS`` set to match) unless a scheduler address is given.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Callable

from drumflow.case import CaseError, build_case
from drumflow.core.files import write_json
from drumflow.sweep.spec import Point, Sweep, apply_overrides

STATUS_FILE = "status.json"


def point_directory(out: Path, point: Point) -> Path:
    return out / "points" / point.point_id


def read_status(directory: Path) -> dict[str, Any] | None:
    """The status record of a finished point, or ``None`` if it has none (never run, or interrupted)."""
    path = directory / STATUS_FILE
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return None


def run_point(base_data: dict[str, Any], point: Point, directory: str, point_figures: bool) -> dict[str, Any]:
    """Run one point as an ordinary run and record its status; never raises for the point's own
    failure (the record says ``failed`` with the message)."""
    from drumflow import api

    directory = Path(directory)
    record: dict[str, Any] = {"point": point.point_id, "overrides": point.overrides}
    try:
        data = apply_overrides(base_data, point.overrides)
        if not point_figures:
            data.setdefault("output", {})["figures"] = False
        case = build_case(data)
        output = api.run(case, out=directory)
        record.update(status="complete", metrics=output.metrics)
    except CaseError as exc:
        record.update(status="failed", message=f"invalid case: {exc}")
    except Exception as exc:  # the point's own failure: recorded, the sweep goes on
        record.update(status="failed", message=f"{type(exc).__name__}: {exc}")
    directory.mkdir(parents=True, exist_ok=True)
    write_json(directory / STATUS_FILE, record)
    return record


def run_points(
    sweep: Sweep,
    out: Path,
    todo: list[Point],
    scheduler: str | None = None,
    workers: int | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
) -> list[dict[str, Any]]:
    """Run ``todo`` on Dask; returns their records (in completion order)."""
    import dask
    from dask.distributed import Client, LocalCluster, as_completed
    from distributed.scheduler import KilledWorker

    execution = sweep.spec.execution
    records: list[dict[str, Any]] = []
    if not todo:
        return records
    with dask.config.set({"distributed.scheduler.allowed-failures": execution.max_retries}):
        if scheduler is not None:
            cluster = None
            client = Client(scheduler)
        else:
            n_workers = workers or max(1, min(len(todo), (os.cpu_count() or 1) // execution.threads_per_worker))
            cluster = LocalCluster(
                n_workers=n_workers,
                threads_per_worker=execution.threads_per_worker,
                processes=True,
                dashboard_address=None,
                env={"NUMBA_NUM_THREADS": str(execution.threads_per_worker), "MPLBACKEND": "Agg"},
            )
            client = Client(cluster)
        try:
            futures = {}
            for point in todo:
                directory = str(point_directory(out, point))
                future = client.submit(
                    run_point, sweep.base_data, point, directory, execution.point_figures,
                    key=f"drumflow-point-{out.resolve()}-{point.point_id}", pure=False,
                )
                futures[future] = point
            for future in as_completed(futures):
                point = futures[future]
                try:
                    record = future.result()
                except KilledWorker:
                    record = {
                        "point": point.point_id,
                        "overrides": point.overrides,
                        "status": "failed",
                        "message": f"the workers running this point died {execution.max_retries + 1} times",
                    }
                    directory = point_directory(out, point)
                    directory.mkdir(parents=True, exist_ok=True)
                    write_json(directory / STATUS_FILE, record)
                records.append(record)
                if on_done is not None:
                    on_done(record)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return records


def run_batch(sweep: Sweep) -> list[dict[str, Any]]:
    """All points in one vectorised evaluation (models with a batch evaluator: analytic)."""
    from drumflow.models.analytic.batch import evaluate_batch

    records: list[dict[str, Any]] = [None] * len(sweep.points)  # type: ignore[list-item]
    valid_index, valid_cases = [], []
    for i, point in enumerate(sweep.points):
        try:
            valid_cases.append(build_case(apply_overrides(sweep.base_data, point.overrides)))
            valid_index.append(i)
        except CaseError as exc:
            records[i] = {"point": point.point_id, "overrides": point.overrides, "status": "failed",
                          "message": f"invalid case: {exc}"}
    for i, metrics in zip(valid_index, evaluate_batch(valid_cases)):
        point = sweep.points[i]
        metrics = {"model": "analytic", **metrics}
        records[i] = {"point": point.point_id, "overrides": point.overrides, "status": "complete", "metrics": metrics}
    return records
