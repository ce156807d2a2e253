"""The progress bar of long runs (DEM, continuum): simulated time, rate and ETA on stderr (rich), or a
silent stand-in with the same interface when progress is off."""

from __future__ import annotations

import contextlib


class _Quiet:
    def add_task(self, *args, **kwargs):
        return 0

    def update(self, *args, **kwargs):
        pass


def simulated_time_progress(enabled: bool, label: str):
    """A context manager yielding a ``rich.progress.Progress`` (``label t = done / total s``, the
    task field ``rate``, ETA) or, when not ``enabled``, an object whose ``add_task``/``update`` do
    nothing."""
    if not enabled:
        return contextlib.nullcontext(_Quiet())
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    return Progress(TextColumn(label + " t = {task.completed:.3f} / {task.total:.3f} s"), BarColumn(),
                    TextColumn("{task.fields[rate]}"), TextColumn("ETA"), TimeRemainingColumn(),
                    console=Console(stderr=True), transient=False)
