"""The result folder, written so that an interrupted run never leaves a half-written file under a
final name.

Every file goes to a temporary name in the same folder and is moved onto its final name with
:func:`os.replace` (atomic on POSIX and Windows) only once it is complete. A crash or Ctrl-C leaves at
most a ``*.tmp-*`` file behind, never a truncated ``metrics.json``.

Layout (SPEC.md "Result folder")::

    case.toml      the resolved case, every default filled in
    metrics.json   the SPEC.md metrics (SI; angles in degrees; keys absent when a model cannot give them)
    fields.nc      xarray dataset, CF-style names and units (when the model gives fields)
    figures/*.png
    report.html
    log.txt
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
import time
from pathlib import Path
from typing import Any, Iterator

import numpy as np


def _default_file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


_FILE_MODE = _default_file_mode()


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; when the block ends without error, move it onto
    ``path`` atomically; on error remove it and leave ``path`` as it was."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.stem}.tmp-", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        os.chmod(tmp, _FILE_MODE)  # mkstemp makes 0600; a result file is as readable as any other
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


def _finite_or_raise(obj: Any, where: str = "metrics") -> None:
    if isinstance(obj, dict):
        for key, value in obj.items():
            _finite_or_raise(value, f"{where}.{key}")
    elif isinstance(obj, (list, tuple)):
        for i, value in enumerate(obj):
            _finite_or_raise(value, f"{where}[{i}]")
    elif isinstance(obj, (float, np.floating)) and not math.isfinite(obj):
        raise ValueError(f"{where} = {obj!r}: not finite; a metric a model cannot give must be absent")


def to_json_text(obj: Any) -> str:
    """JSON text of metrics: numpy scalars converted, non-finite numbers refused (SPEC.md: a key is
    absent, not null or NaN, when a model cannot give it)."""
    _finite_or_raise(obj)
    return json.dumps(obj, indent=2, default=_json_default, allow_nan=False) + "\n"


def write_json(path: str | Path, obj: Any) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically."""
    return atomic_write_text(path, to_json_text(obj))


def write_netcdf(path: str | Path, dataset) -> Path:
    """Write an xarray dataset to NetCDF atomically."""
    with atomic_path(path) as tmp:
        dataset.to_netcdf(tmp)
    return Path(path)


class RunLog:
    """The lines of ``log.txt``: time since the start, then the message. Kept in memory and written
    atomically at the end of a run (and when it fails)."""

    def __init__(self) -> None:
        self._start = time.perf_counter()
        self.lines: list[str] = []

    def info(self, message: str) -> None:
        self.lines.append(f"[{time.perf_counter() - self._start:9.3f} s] {message}")

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"

    @property
    def elapsed_s(self) -> float:
        return time.perf_counter() - self._start
