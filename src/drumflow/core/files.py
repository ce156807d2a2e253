"""The result folder, written so that an interrupted run never leaves a half-written file under a
final name.

Every file goes to a temporary name in the same folder and is moved onto its final name with
:func:`os.replace` (atomic on POSIX and Windows) only once it is complete. A crash or Ctrl-C leaves at
most a hidden temporary behind, never a truncated ``metrics.json``. A temporary is named
``.<stem>.tmp-<pid>-<random><suffix>`` (``.metrics.tmp-4711-k2x9q0ab.json``): hidden, with the id
of the process writing it, and with the final name's suffix kept (matplotlib and numpy choose the
format from it). :func:`clean_stale_temporaries` removes the ones whose writer is gone; every run
calls it at the start in its folder.

Layout of a result folder::

    case.toml      the resolved case, every default filled in
    metrics.json   the metrics (SI; angles in degrees; keys absent when a model cannot give them)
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
import re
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

#: what every temporary name holds between the final stem and the writer's process id
TEMPORARY_MARK = ".tmp-"
#: ``.<stem>.tmp-<pid>-<random><suffix>``; the random part is :func:`tempfile.mkstemp`'s 8 characters
_TEMPORARY = re.compile(r"^\.(?P<stem>.+)\.tmp-(?P<pid>\d+)-[a-z0-9_]{8}(?P<suffix>\.[^.]*)?$")
#: the name of earlier drumflow versions, without the process id: ``.<stem>.tmp-<random><suffix>``
_LEGACY_TEMPORARY = re.compile(r"^\.(?P<stem>.+)\.tmp-[a-z0-9_]{8}(?P<suffix>\.[^.]*)?$")


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; when the block ends without error, move it onto
    ``path`` atomically; on error remove it and leave ``path`` as it was."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.stem}{TEMPORARY_MARK}{os.getpid()}-", suffix=path.suffix,
                                    dir=path.parent)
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


def _process_exists(pid: int) -> bool:
    """Whether a process with id ``pid`` runs on this machine (signal 0 tests without sending)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, under another user
        return True
    except OSError:  # pid out of range, or a platform without the test: treat as gone
        return False
    return True


def stale_temporary(path: Path, started_at: float) -> bool:
    """Whether ``path`` is a temporary of :func:`atomic_path` left behind: its writing process is
    gone, or it carries this process's id but is older than ``started_at`` (a process id reused
    since), or it has an earlier version's name (no process id) and is older than ``started_at``.
    A temporary of another living process is kept: it may be writing now."""
    match = _TEMPORARY.match(path.name)
    try:
        modified = path.stat().st_mtime
    except OSError:
        return False
    if match is None:
        return _LEGACY_TEMPORARY.match(path.name) is not None and modified < started_at
    pid = int(match["pid"])
    if pid == os.getpid():
        return modified < started_at
    return not _process_exists(pid)


def clean_stale_temporaries(directory: str | Path, started_at: float | None = None,
                            recursive: bool = True) -> list[Path]:
    """Remove the temporaries a killed run left in ``directory`` (and its sub-folders when
    ``recursive``): see :func:`stale_temporary`; ``started_at`` (a :func:`time.time` value, default
    now) is the start of the run that cleans. Returns the removed paths; a missing folder is empty."""
    directory = Path(directory)
    started_at = time.time() if started_at is None else started_at
    if not directory.is_dir():
        return []
    folders = (Path(root) for root, _, _ in os.walk(directory)) if recursive else iter([directory])
    removed: list[Path] = []
    for folder in folders:
        for path in folder.glob(".*" + TEMPORARY_MARK + "*"):
            if path.is_file() and not path.is_symlink() and stale_temporary(path, started_at):
                with contextlib.suppress(FileNotFoundError):
                    path.unlink()
                    removed.append(path)
    return removed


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
    """JSON text of metrics: numpy scalars converted, non-finite numbers refused (a metric a model
    cannot give is absent from ``metrics.json``, never null or NaN)."""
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
