"""Checkpoints: every array a model needs to continue, and the run's records, in one ``.npz``.

A checkpoint describes one consistent instant: the loop (:mod:`drumflow.run.simulation`) writes it
only between whole steps, never from inside a step, and a signal (Ctrl-C, SIGTERM) only asks the
loop to stop at the next such instant. The file is written to a hidden temporary name and moved onto
``checkpoints/checkpoint.npz`` when complete, so a killed run leaves the previous checkpoint intact.

Layout: the model's arrays under their own names, plus ``meta`` (the records as UTF-8 JSON in a
uint8 array, with the format ``version``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from drumflow.core.files import atomic_path

#: format version written into every checkpoint's meta record
CHECKPOINT_VERSION = 1
#: where a result folder keeps its checkpoint
CHECKPOINT_NAME = Path("checkpoints") / "checkpoint.npz"


class CheckpointMissing(FileNotFoundError):
    """``--resume`` was asked for, but the result folder holds no checkpoint."""


def write_npz(path: Path, arrays: dict[str, np.ndarray], compressed: bool) -> None:
    """``arrays`` to ``path`` (``.npz``), atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            (np.savez_compressed if compressed else np.savez)(fh, **arrays)


def write_checkpoint(path: Path, arrays: dict[str, np.ndarray], records: dict) -> None:
    """The model's ``arrays`` and the run's ``records`` (JSON-able) to ``path``, atomically."""
    data = dict(arrays)
    data["meta"] = np.frombuffer(json.dumps(dict(records, version=CHECKPOINT_VERSION)).encode(), dtype=np.uint8)
    write_npz(path, data, compressed=False)


def read_checkpoint(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """(arrays, records) of the checkpoint at ``path``."""
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    records = json.loads(bytes(arrays.pop("meta")).decode())
    records.pop("version", None)
    return arrays, records


def checkpoint_to_resume(directory: Path) -> Path:
    """The checkpoint of result folder ``directory``, or :class:`CheckpointMissing` with one line."""
    path = Path(directory) / CHECKPOINT_NAME
    if not path.exists():
        raise CheckpointMissing(f"--resume: no checkpoint in {directory} (looked for {path}); run without --resume "
                                "to start afresh")
    return path
