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


#: the most memory the frames read back for a run's result may take [bytes]
RESULT_FRAMES_BYTES = 256e6
#: the most frames read back for a run's result
RESULT_FRAMES_MAX = 60


def load_particle_snapshots(directory: Path, since_s: float | None = None, max_frames: int | None = None,
                            max_bytes: float | None = None) -> ParticleFrames:
    """The particle snapshots of ``directory`` as :class:`ParticleFrames`: all of them, or those
    from ``since_s`` on, thinned to an even stride so that at most ``max_frames`` frames and
    ``max_bytes`` of arrays are held (at least the last two; the last one always)."""
    paths = particle_snapshot_paths(directory)
    if since_s is not None:
        times = []
        for p in paths:
            with np.load(p) as z:
                times.append(float(z["time"]))
        paths = [p for p, t in zip(paths, times) if t >= since_s - 1e-9] or paths[-1:]
    limit = len(paths) if max_frames is None else max_frames
    if max_bytes is not None and paths:
        with np.load(paths[-1]) as z:
            per_frame = sum(z[k].nbytes for k in z.files)
        limit = min(limit, max(2, int(max_bytes // max(per_frame, 1))))
    if len(paths) > limit:
        stride = -(-len(paths) // limit)
        paths = paths[::-1][::stride][::-1]
    frames = []
    for p in paths:
        with np.load(p) as z:
            frames.append(_frame({k: z[k] for k in z.files}))
    return ParticleFrames(tuple(frames), source_kind="drumflow")
