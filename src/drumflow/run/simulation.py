"""The one time loop of every stepping model (continuum, DEM), in the shape of Oceananigans'
``Simulation``: the model knows its state and how to advance; the simulation owns the loop and
everything around it -- outputs, checkpoints, the guard, progress, stopping and signals.

A model given to :class:`Simulation` offers (:class:`SteppingModel`):

- ``label`` ("continuum", "dem"), ``time`` [s], ``steps``, ``stop_time_s`` (for the progress bar);
- ``advance(until_time_s, until_step)``: one chunk of whole steps that passes neither the instant
  nor the step count (the continuum: one step, shortened to land on ``until_time_s``; the DEM: whole
  steps up to ``until_step``); returns nothing;
- ``check()``: None when the state is sound, else the reason to stop with its likely cause;
- ``done()``: whether the run has reached its end;
- ``checkpoint_arrays()``: every array needed to continue (the records are added by the loop);
- ``rate_text(steps, wall_s)``: the progress bar's rate.

The driver (:mod:`drumflow.run.driver`) also uses: ``settings`` (with ``resume``, ``threads``,
``progress``), ``start_fresh(log)``, ``resume(arrays, records, source)``,
``schedules()`` (the snapshot and checkpoint intervals, in simulated time or in steps),
``snapshot_kind`` ("fields" or "particles") with ``snapshot()`` and, for fields, ``monitors()`` (the
steady-state test's series) or, for particles, ``snapshot_index()``, and ``finish_log(log, steps,
wall_s)``.

Callbacks (:class:`Callback`) have a schedule: an interval of simulated time (the continuum's field
outputs, whose instants the steps land on, and its checkpoints) or of steps (the DEM's snapshots and
checkpoints). After every chunk the loop runs the callbacks that are due, in order.

Signals: while the loop runs, SIGINT (Ctrl-C) and SIGTERM only set a flag. The loop stops at the next
end of a chunk -- a consistent instant, never inside a step -- writes the checkpoint there and raises
:class:`RunInterrupted`, so a resume continues exactly (bit-identically for the DEM with the same
seed and thread count). A second Ctrl-C during that wait stops at once, keeping the last checkpoint.
"""

from __future__ import annotations

import math
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Protocol

from drumflow.core.result import RunStopped
from drumflow.run.checkpoint import write_checkpoint
from drumflow.run.progress import simulated_time_progress

#: largest number of steps in one chunk of a step-scheduled model (the guard runs after each chunk)
MAX_CHUNK_STEPS = 2000


class RunInterrupted(KeyboardInterrupt):
    """A signal stopped the run at a consistent instant; the message says where the checkpoint is."""


class SteppingModel(Protocol):
    label: str
    time: float
    steps: int
    stop_time_s: float
    records: dict
    stop_error: type[RunStopped]

    def advance(self, until_time_s: float, until_step: int) -> None: ...

    def check(self) -> str | None: ...

    def done(self) -> bool: ...

    def checkpoint_arrays(self) -> dict: ...

    def rate_text(self, steps: int, wall_s: float) -> str: ...


@dataclass
class TimeInterval:
    """Due every ``interval_s`` of simulated time; ``aligned``: the steps land on its instants."""

    interval_s: float
    aligned: bool = False
    count_key: str | None = None  # records key counting the instants done (aligned schedules)
    stop_time_s: float = math.inf

    def eps(self) -> float:
        return 1e-9 * self.interval_s

    def next_instant(self, sim: "Simulation") -> float:
        if self.count_key is not None:
            return min(sim.records[self.count_key] * self.interval_s, self.stop_time_s)
        return (math.floor(sim.model.time / self.interval_s + 1e-9) + 1) * self.interval_s


@dataclass
class IterationInterval:
    """Due every ``every`` steps and at the last step ``last_step``."""

    every: int
    last_step: int

    def due(self, steps: int) -> bool:
        return steps % self.every == 0 or steps == self.last_step

    def next_step(self, steps: int) -> int:
        return min(self.last_step, (steps // self.every + 1) * self.every)


@dataclass
class Callback:
    """``action(sim)`` on a schedule; ``when_finished``: also at the step that ends the run."""

    name: str
    schedule: TimeInterval | IterationInterval
    action: Callable[["Simulation"], None]
    when_finished: bool = True
    _next_time: float = field(default=math.nan, init=False)

    def due(self, sim: "Simulation") -> bool:
        if not self.when_finished and sim.model.done():
            return False
        s = self.schedule
        if isinstance(s, IterationInterval):
            return s.due(sim.model.steps)
        if s.count_key is not None:
            return sim.model.time >= s.next_instant(sim) - s.eps()
        if math.isnan(self._next_time):
            self._next_time = s.next_instant(sim)
        return sim.model.time >= self._next_time - s.eps()

    def run(self, sim: "Simulation") -> None:
        self.action(sim)
        s = self.schedule
        if isinstance(s, TimeInterval) and s.count_key is None:
            self._next_time = s.next_instant(sim)


class Simulation:
    """Runs ``model`` to its end with ``callbacks``; ``checkpoint_path`` keeps the last good state.

    ``model.records`` is the run's JSON-able record (series the callbacks append to, counters); it
    is saved with every checkpoint and restored from it on resume. The guard's stop raises
    ``model.stop_error`` (a :class:`RunStopped`).
    """

    def __init__(self, model: SteppingModel, callbacks: list[Callback], checkpoint_path: Path, log,
                 progress: bool = True):
        self.model = model
        self.records = model.records
        self.callbacks = callbacks
        self.checkpoint_path = Path(checkpoint_path)
        self.log = log
        self.progress = progress
        self._signal: int | None = None
        self._wall0 = 0.0
        self._wall_before = float(self.records.get("wall_s", 0.0))

    # -------------------------------------------------------------- checkpoints
    def save_checkpoint(self) -> None:
        """The model's arrays and the records, atomically, at the current (consistent) instant."""
        self.records["wall_s"] = self._wall_before + time.perf_counter() - self._wall0
        write_checkpoint(self.checkpoint_path, self.model.checkpoint_arrays(), self.records)

    def start_fresh(self) -> None:
        """At the first instant of a new run: the outputs due now, then the first checkpoint."""
        self._wall0 = time.perf_counter()
        self._run_due([cb for cb in self.callbacks if cb.name != "checkpoint"])
        self.save_checkpoint()

    # -------------------------------------------------------------- signals
    def _on_signal(self, signum, frame) -> None:
        if self._signal is not None:  # a second signal: stop now, the last checkpoint is kept
            raise RunInterrupted(f"{self.model.label}: stopped by a second signal; the last checkpoint "
                                 f"{self.checkpoint_path} is kept")
        self._signal = signum

    def _install_signals(self) -> dict:
        previous = {}
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                previous[sig] = signal.signal(sig, self._on_signal)
            except ValueError:  # not the main thread (e.g. a Dask worker thread): signals stay as they are
                pass
        return previous

    # -------------------------------------------------------------- the loop
    def _targets(self) -> tuple[float, int]:
        until_time, until_step = math.inf, self.model.steps + MAX_CHUNK_STEPS
        for cb in self.callbacks:
            s = cb.schedule
            if isinstance(s, TimeInterval) and s.aligned:
                until_time = min(until_time, s.next_instant(self))
            elif isinstance(s, IterationInterval):
                until_step = min(until_step, s.next_step(self.model.steps))
        return until_time, until_step

    def _run_due(self, callbacks) -> None:
        for cb in callbacks:
            if cb.due(self):
                cb.run(self)

    def run(self) -> None:
        """Advance to the end; raises the model's stop error (guard) or :class:`RunInterrupted`."""
        model = self.model
        self._wall0 = time.perf_counter()
        step0 = model.steps
        previous = self._install_signals()
        aligned = [cb for cb in self.callbacks if isinstance(cb.schedule, TimeInterval) and cb.schedule.aligned]
        try:
            with simulated_time_progress(self.progress, model.label) as bar:
                task = bar.add_task(model.label, total=model.stop_time_s, completed=model.time, rate="")
                last_update = 0.0
                while not model.done():
                    if any(cb.due(self) for cb in aligned):  # an instant reached without a step (resume)
                        self._run_due(aligned)
                        continue
                    until_time, until_step = self._targets()
                    model.advance(until_time, until_step)
                    reason = model.check()
                    if reason is not None:
                        self.log.info(f"{model.label}: STOPPED: {reason}; the last good checkpoint "
                                      f"{self.checkpoint_path} is kept")
                        raise model.stop_error(reason + f" (the last good checkpoint {self.checkpoint_path} is kept)")
                    self._run_due(self.callbacks)
                    if self._signal is not None:
                        self._stop_on_signal()
                    now = time.perf_counter()
                    if now - last_update > 0.25 or model.done():
                        last_update = now
                        bar.update(task, completed=min(model.time, model.stop_time_s),
                                   rate=model.rate_text(model.steps - step0, now - self._wall0))
            self.save_checkpoint()
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)
        self.wall_s = time.perf_counter() - self._wall0
        self.steps_run = model.steps - step0

    def _stop_on_signal(self) -> None:
        self.save_checkpoint()
        name = signal.Signals(self._signal).name
        message = (f"{self.model.label}: {name} at t = {self.model.time:.6g} s (step {self.model.steps}); "
                   f"checkpoint written to {self.checkpoint_path}; continue with --resume")
        self.log.info(message)
        raise RunInterrupted(message)

