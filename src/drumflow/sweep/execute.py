"""Running a sweep's points: ordinary runs on a Dask cluster, or one vectorised batch.

Runs mode: each point is :func:`drumflow.api.run` of its case into ``points/<id>/``. A point's status
is in its own folder: the last file a point writes is ``status.json`` (atomically), so a point with
one is finished -- ``complete``, or ``failed`` with its message -- and a point without one is not done
and runs on the next run of the sweep.

What is the point's own failure and what is not:

* a case that does not validate, a run its guard stops, any error of the point's run on a working
  cluster: ``failed``, recorded, the sweep goes on;
* the sweep stopped under the point (Ctrl-C, a cancelled future, the cluster shutting down while the
  point ends): not done -- nothing is recorded, so the point is never kept as failed for it. Inside a
  point Dask's own scheduler is the synchronous one, so nothing in the point's run (xarray's NetCDF
  write lock, for one) talks to the cluster that may be closing;
* a dead worker is the scheduler's business: Dask reschedules its tasks, and after ``max_retries``
  deaths of workers running a point (Dask's ``allowed-failures``) the point is recorded as failed.

Execution is on a local Dask cluster (worker processes, ``threads_per_worker`` threads each, with
``NUMBA_NUM_THREADS`` set to match) unless a scheduler address is given. The local workers ignore
Ctrl-C: a terminal sends it to every process of the group, and the sweep alone answers it -- it
cancels the points, closes the cluster (which ends the workers) and says what it kept.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import signal
import threading
import time
from pathlib import Path
from typing import Any, Callable

from drumflow import api
from drumflow.case import CaseError, build_case
from drumflow.core.files import write_json
from drumflow.models.analytic.batch import evaluate_batch
from drumflow.sweep.spec import Point, Sweep, apply_overrides

STATUS_FILE = "status.json"
#: the point states a finished point records in its ``status.json``
FINISHED = ("complete", "failed")
#: the table's state of a point without a finished status (never run, interrupted, cancelled)
NOT_DONE = "not_done"
#: the models with a vectorised batch evaluator
BATCH_MODELS = ("analytic",)
#: how often the sweep looks for finished points and for Ctrl-C [s]
POLL_S = 0.1


def _dask():
    """The ``dask`` package with ``dask.distributed`` loaded, imported when points run (it takes a
    second or two to import, which the commands that run no point do not pay)."""
    import dask.distributed

    return dask


@contextlib.contextmanager
def _children_ignore_ctrl_c():
    """Processes started in this block ignore SIGINT (an ignored signal stays ignored across exec,
    and Python then installs no KeyboardInterrupt handler); a Ctrl-C in the block itself is lost.
    Only the main thread can change a signal's handler: elsewhere nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _quiet_cancelled_tasks() -> None:
    """On a worker: no warning per cancelled task (a sweep stopped by Ctrl-C cancels its own)."""
    logging.getLogger("distributed.worker.state_machine").setLevel(logging.ERROR)


def open_client(scheduler: str | None, n_workers: int, threads_per_worker: int):
    """(client, cluster): a client of the Dask scheduler at ``scheduler`` (cluster ``None``), or of
    a new local cluster of ``n_workers`` worker processes that ignore Ctrl-C."""
    distributed = _dask().distributed
    if scheduler is not None:
        return distributed.Client(scheduler), None
    with _children_ignore_ctrl_c():
        cluster = distributed.LocalCluster(
            n_workers=n_workers, threads_per_worker=threads_per_worker, processes=True, dashboard_address=None,
            env={"NUMBA_NUM_THREADS": str(threads_per_worker), "MPLBACKEND": "Agg"},
        )
    client = distributed.Client(cluster)
    client.run(_quiet_cancelled_tasks)
    return client, cluster


def point_directory(out: Path, point: Point) -> Path:
    return out / "points" / point.point_id


def read_status(directory: Path) -> dict[str, Any] | None:
    """The status record of a finished point, or ``None`` if it has none (never run, interrupted,
    or a record that is not a finished one)."""
    path = directory / STATUS_FILE
    if not path.is_file():
        return None
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(record, dict) or record.get("status") not in FINISHED:
        return None
    return record


def _stopping_worker() -> bool:
    """Whether this code runs on a Dask worker that is shutting down (the sweep was stopped)."""
    try:
        worker = _dask().distributed.get_worker()
    except ValueError:  # not on a worker
        return False
    return worker.status.name not in ("running", "paused")


def run_point(base_data: dict[str, Any], point: Point, directory: str, point_figures: bool) -> dict[str, Any]:
    """Run one point as an ordinary run and record its status; never raises for the point's own
    failure (the record says ``failed`` with the message). An error while the worker shuts down,
    and an interrupt, are raised unrecorded: the point is not done."""
    directory = Path(directory)
    record: dict[str, Any] = {"point": point.point_id, "overrides": point.overrides}
    try:
        with _dask().config.set(scheduler="synchronous"):  # nothing in the run uses the cluster
            data = apply_overrides(base_data, point.overrides)
            if not point_figures:
                data.setdefault("output", {})["figures"] = False
            case = build_case(data)
            output = api.run(case, out=directory)
        record.update(status="complete", metrics=output.metrics)
    except CaseError as exc:
        record.update(status="failed", message=f"invalid case: {exc}")
    except Exception as exc:  # the point's own failure: recorded, the sweep goes on
        if _stopping_worker():
            raise
        record.update(status="failed", message=f"{type(exc).__name__}: {exc}")
    directory.mkdir(parents=True, exist_ok=True)
    write_json(directory / STATUS_FILE, record)
    return record


def _killed_record(point: Point, out: Path, max_retries: int) -> dict[str, Any]:
    """Record (in the point's folder) a point whose workers died ``max_retries + 1`` times."""
    record = {
        "point": point.point_id,
        "overrides": point.overrides,
        "status": "failed",
        "message": f"the workers running this point died {max_retries + 1} times",
    }
    directory = point_directory(out, point)
    directory.mkdir(parents=True, exist_ok=True)
    write_json(directory / STATUS_FILE, record)
    return record


class _StopRequests:
    """While the sweep waits for its points, SIGINT and SIGTERM (main thread only) just set
    :attr:`signal`: an interrupt raised inside Dask's blocking calls leaves tracebacks of its event
    loop behind. A second signal stops at once."""

    def __init__(self) -> None:
        self.signal: int | None = None
        self._previous: dict[int, Any] = {}

    def __enter__(self) -> "_StopRequests":
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._on_signal)
        return self

    def _on_signal(self, signum, frame) -> None:
        if self.signal is not None:
            raise KeyboardInterrupt(f"stopped by a second {signal.Signals(signum).name}")
        self.signal = signum

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


def run_points(
    sweep: Sweep,
    out: Path,
    todo: list[Point],
    scheduler: str | None = None,
    workers: int | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, str]:
    """Run ``todo`` on Dask; each finished point writes its own ``status.json``. Returns, for the
    points that did not finish, why (a cancelled task, an error of the cluster). Ctrl-C (or
    SIGTERM) cancels the points still queued or running and raises :class:`KeyboardInterrupt` once
    the cluster is closed."""
    execution = sweep.spec.execution
    not_done: dict[str, str] = {}
    if not todo:
        return not_done
    n_workers = workers or max(1, min(len(todo), (os.cpu_count() or 1) // execution.threads_per_worker))
    retries = {"distributed.scheduler.allowed-failures": execution.max_retries}
    with _StopRequests() as stop, _dask().config.set(retries):
        client, cluster = open_client(scheduler, n_workers, execution.threads_per_worker)
        futures = {}
        try:
            for point in todo:
                future = client.submit(
                    run_point, sweep.base_data, point, str(point_directory(out, point)), execution.point_figures,
                    key=f"drumflow-point-{out.resolve()}-{point.point_id}", pure=False,
                )
                futures[future] = point
            _collect(futures, out, execution.max_retries, stop, not_done, on_done)
        except BaseException:  # Ctrl-C: the points still queued or running are not done
            with contextlib.suppress(Exception):
                client.cancel(list(futures))
            raise
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return not_done


def _collect(futures: dict, out: Path, max_retries: int, stop: _StopRequests, not_done: dict[str, str],
             on_done: Callable[[dict[str, Any]], None] | None) -> None:
    """Wait for the points' futures as they finish, polling for a stop request."""
    distributed = _dask().distributed
    finished = distributed.as_completed(futures)
    while not finished.is_empty():
        if stop.signal is not None:
            raise KeyboardInterrupt(f"stopped by {signal.Signals(stop.signal).name}")
        for future in finished.next_batch(block=False):
            point = futures[future]
            try:
                record = future.result()
            except distributed.KilledWorker:
                record = _killed_record(point, out, max_retries)
            except Exception as exc:  # cancelled, or stopped under it: not done, runs next time
                not_done[point.point_id] = f"{type(exc).__name__}: {exc}"
                continue
            if on_done is not None:
                on_done(record)
        time.sleep(POLL_S)


def run_batch(sweep: Sweep) -> list[dict[str, Any]]:
    """All points in one vectorised evaluation (models with a batch evaluator: analytic)."""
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
