"""Evaluating many cases at once -- the engine under sweeps and calibrations.

``batch``: one vectorised call of the model's batch evaluator (analytic). ``runs``: every case an
ordinary :func:`drumflow.api.run` into its own result folder, executed on a Dask cluster that is
started once and kept for all the evaluations of a calibration.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from drumflow.case import CaseError, build_case
from drumflow.models.analytic.batch import evaluate_batch
from drumflow.sweep.execute import open_client, run_point
from drumflow.sweep.spec import Point


class CaseEvaluator:
    """Metrics of lists of case data, in order; ``None`` where a case is invalid or its run failed
    (the reason is kept in :attr:`failures`)."""

    def __init__(self, mode: str, out: Path, scheduler: str | None = None, workers: int | None = None,
                 threads_per_worker: int = 1, point_figures: bool = False) -> None:
        if mode not in ("batch", "runs"):
            raise ValueError(f"mode {mode!r}: must be 'batch' or 'runs'")
        self.mode, self.out = mode, Path(out)
        self.scheduler, self.workers, self.threads = scheduler, workers, threads_per_worker
        self.point_figures = point_figures
        self.failures: dict[int, str] = {}
        self.evaluations = 0
        self._client = self._cluster = None

    def __enter__(self) -> "CaseEvaluator":
        if self.mode == "runs":
            n_workers = self.workers or max(1, (os.cpu_count() or 1) // self.threads)
            self._client, self._cluster = open_client(self.scheduler, n_workers, self.threads)
        return self

    def __exit__(self, *exc) -> None:
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()

    def evaluate(self, case_data: list[dict[str, Any]]) -> list[dict[str, Any] | None]:
        start = self.evaluations
        self.evaluations += len(case_data)
        if self.mode == "batch":
            results: list[dict[str, Any] | None] = [None] * len(case_data)
            cases, where = [], []
            for i, data in enumerate(case_data):
                try:
                    cases.append(build_case(data))
                    where.append(i)
                except CaseError as exc:
                    self.failures[start + i] = f"invalid case: {exc}"
            for i, metrics in zip(where, evaluate_batch(cases)):
                results[i] = metrics
            return results
        futures = []
        for i, data in enumerate(case_data):
            point = Point(start + i, {}, None)
            directory = str(self.out / "evaluations" / point.point_id)
            futures.append(self._client.submit(run_point, data, point, directory, self.point_figures, pure=False))
        results = []
        for i, record in enumerate(self._client.gather(futures)):
            if record.get("status") == "complete":
                results.append(record["metrics"])
            else:
                self.failures[start + i] = record.get("message", "failed")
                results.append(None)
        return results
