"""Snapshots of a run, written while it runs and read back to assemble its result.

Field snapshots (the continuum): ``snapshots/fields_NNNNNN.npz``, float32 arrays of every output
variable and ``time``, compressed. Particle snapshots (the DEM): ``particles/snapshot_NNNNNN.npz``
(position, velocity, angular_velocity, radius, tag, ids, time; rows in id order, compressed) and, for
ParaView, ``particles/particles_NNNNNN.vtp`` indexed by ``particles/particles.pvd``. Every file is
written atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from drumflow.core.frames import ParticleFrames, make_frame
from drumflow.run import vtk
from drumflow.run.checkpoint import write_npz

FIELD_SNAPSHOTS = "snapshots"
PARTICLE_SNAPSHOTS = "particles"


def write_field_snapshot(directory: Path, index: int, time_s: float, arrays: dict[str, np.ndarray]) -> Path:
    path = Path(directory) / f"fields_{index:06d}.npz"
    write_npz(path, dict(arrays, time=np.array(time_s)), compressed=True)
    return path


def load_field_snapshots(directory: Path, count: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(times, name -> (T, ny, nx)) of the field snapshots 0..count-1 in ``directory``."""
    times, stacks = [], {}
    for k in range(count):
        with np.load(Path(directory) / f"fields_{k:06d}.npz") as z:
            times.append(float(z["time"]))
            for name in z.files:
                if name != "time":
                    stacks.setdefault(name, []).append(z[name])
    return np.array(times), {k: np.stack(v) for k, v in stacks.items()}


def _frame(arrays: dict[str, np.ndarray]):
    return make_frame(float(arrays["time"]), arrays["ids"] + 1, arrays["position"], arrays["velocity"],
                      arrays["radius"], arrays["tag"].astype(np.int64) + 1, arrays["angular_velocity"])


def write_particle_snapshot(directory: Path, index: int, arrays: dict[str, np.ndarray],
                            vtk_entries: list | None) -> Path:
    """``snapshot_<index>.npz`` and, when ``vtk_entries`` is a list (the .pvd index, updated in
    place), ``particles_<index>.vtp`` and ``particles.pvd``."""
    directory = Path(directory)
    path = directory / f"snapshot_{index:06d}.npz"
    write_npz(path, arrays, compressed=True)
    if vtk_entries is not None:
        frame = _frame(arrays)
        name = f"particles_{index:06d}.vtp"
        vtk.write_vtp(directory / name, frame)
        vtk_entries[:] = [e for e in vtk_entries if e[1] != name] + [(frame.time, name)]
        vtk.write_pvd(directory / "particles.pvd", sorted(vtk_entries))
    return path


def particle_snapshot_paths(directory: Path) -> list[Path]:
    return sorted(Path(directory).glob("snapshot_*.npz"))


def load_particle_snapshots(directory: Path) -> ParticleFrames:
    """The particle snapshots of ``directory`` as :class:`ParticleFrames`."""
    frames = []
    for p in particle_snapshot_paths(directory):
        with np.load(p) as z:
            frames.append(_frame({k: z[k] for k in z.files}))
    return ParticleFrames(tuple(frames), source_kind="drumflow")
