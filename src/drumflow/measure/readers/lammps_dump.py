"""Reader of LAMMPS / LIGGGHTS ``dump custom`` text files (plain or gzip), one or many time steps per
file, and of a glob of such files as one time series.

A time step is the block::

    ITEM: TIMESTEP            (optionally preceded by ITEM: TIME <t> when dump_modify time yes)
    <step>
    ITEM: NUMBER OF ATOMS
    <n>
    ITEM: BOX BOUNDS ...
    <3 lines>
    ITEM: ATOMS id type x y z vx vy vz ... radius

Columns are found by name: ``id`` (required), ``type`` (default 1), positions ``x y z`` (or
unwrapped ``xu yu zu``, or scaled ``xs ys zs`` mapped with the box bounds), velocities ``vx vy vz``
(zero if absent), ``radius`` or ``diameter`` (required unless ``particle_radius_m`` is given),
optional ``omegax omegay omegaz``. The time of a step is ``ITEM: TIME`` when present, else
``step * timestep_s`` when the time step is given, else the step number itself (then
``time_unit_note`` says so).
"""

from __future__ import annotations

import glob as globmod
import gzip
import io
from pathlib import Path
from typing import Optional

import numpy as np

from drumflow.core.files import atomic_path
from drumflow.core.frames import Frame, ParticleFrames

POSITION_SETS = (("x", "y", "z"), ("xu", "yu", "zu"), ("xs", "ys", "zs"), ("xsu", "ysu", "zsu"))


def _open_text(path: Path) -> str:
    """The text of a plain or gzip dump; ValueError naming the file when it is neither."""
    with open(path, "rb") as fh:
        magic = fh.read(2)
    try:
        if magic == b"\x1f\x8b":
            with gzip.open(path, "rt", encoding="utf-8") as fh:
                return fh.read()
        return path.read_text(encoding="utf-8")
    except (OSError, EOFError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: not a text (or gzip) dump file ({type(exc).__name__}: {exc})") from None


def _parse_block(lines: list[str], start: int, path: Path, particle_radius_m: Optional[float]):
    """Parse one time step from ``lines[start]`` (the ITEM: TIMESTEP line); return (step, time or
    None, frame data dict, next index)."""
    i = start
    time_value = None
    step = None
    box = None
    n = None
    while i < len(lines):
        line = lines[i].strip()
        if line.startswith("ITEM: TIME") and not line.startswith("ITEM: TIMESTEP"):
            time_value = float(lines[i + 1].split()[0])
            i += 2
        elif line.startswith("ITEM: TIMESTEP"):
            if step is not None:
                raise ValueError(f"{path}: time step {step} has no ITEM: ATOMS block")
            step = int(lines[i + 1].split()[0])
            i += 2
        elif line.startswith("ITEM: NUMBER OF ATOMS"):
            n = int(lines[i + 1].split()[0])
            i += 2
        elif line.startswith("ITEM: BOX BOUNDS"):
            box = np.array([[float(v) for v in lines[i + k].split()[:2]] for k in (1, 2, 3)])
            i += 4
        elif line.startswith("ITEM: ATOMS"):
            columns = line.split()[2:]
            if n is None or step is None:
                raise ValueError(f"{path}: ITEM: ATOMS before TIMESTEP / NUMBER OF ATOMS at line {i + 1}")
            body = " ".join(lines[i + 1 : i + 1 + n])
            values = np.array(body.split(), dtype=np.float64)
            if values.size != n * len(columns):
                raise ValueError(
                    f"{path}: time step {step} has {values.size} values: expected {n} atoms x "
                    f"{len(columns)} columns ({' '.join(columns)})"
                )
            table = values.reshape(n, len(columns))
            return step, time_value, _columns_to_arrays(table, columns, box, path, particle_radius_m), i + 1 + n
        elif not line:
            i += 1
        else:
            raise ValueError(f"{path}: unexpected line {i + 1} {line[:40]!r}: not a LAMMPS dump custom file")
    raise ValueError(f"{path}: truncated time step {step}: no ITEM: ATOMS block")


def _columns_to_arrays(table, columns, box, path, particle_radius_m):
    col = {name: k for k, name in enumerate(columns)}
    if "id" not in col:
        raise ValueError(f"{path}: dump has no 'id' column (columns: {' '.join(columns)}); required: id, x y z")
    for names in POSITION_SETS:
        if all(c in col for c in names):
            pos = table[:, [col[c] for c in names]].copy()
            if names[0].startswith("xs"):
                if box is None:
                    raise ValueError(f"{path}: scaled positions xs ys zs need the BOX BOUNDS")
                pos = box[:, 0] + pos * (box[:, 1] - box[:, 0])
            break
    else:
        raise ValueError(
            f"{path}: dump has no position columns (columns: {' '.join(columns)}); allowed: x y z, xu yu zu, xs ys zs"
        )
    vel = (
        table[:, [col["vx"], col["vy"], col["vz"]]].copy()
        if all(c in col for c in ("vx", "vy", "vz"))
        else np.zeros_like(pos)
    )
    if "radius" in col:
        radius = table[:, col["radius"]].copy()
    elif "diameter" in col:
        radius = 0.5 * table[:, col["diameter"]]
    elif particle_radius_m is not None:
        radius = np.full(len(table), float(particle_radius_m))
    else:
        raise ValueError(
            f"{path}: dump has no 'radius' or 'diameter' column (columns: {' '.join(columns)}); "
            "add one to the dump or give the particle size"
        )
    omega = (
        table[:, [col["omegax"], col["omegay"], col["omegaz"]]].copy()
        if all(c in col for c in ("omegax", "omegay", "omegaz"))
        else None
    )
    ptype = table[:, col["type"]].astype(np.int64) if "type" in col else np.ones(len(table), np.int64)
    return dict(id=table[:, col["id"]].astype(np.int64), position=np.ascontiguousarray(pos),
                velocity=np.ascontiguousarray(vel), radius=radius, type=ptype, omega=omega)


def read_dump_file(path, timestep_s: Optional[float] = None, particle_radius_m: Optional[float] = None):
    """All time steps of one dump file as a list of (step, :class:`Frame`, time_known)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"dump file {str(path)!r} not found")
    lines = _open_text(path).splitlines()
    out = []
    i = 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        step, time_value, data, i = _parse_block(lines, i, path, particle_radius_m)
        if time_value is not None:
            t, known = time_value, True
        elif timestep_s is not None:
            t, known = step * float(timestep_s), True
        else:
            t, known = float(step), False
        out.append((step, Frame(time=float(t), **data), known))
    if not out:
        raise ValueError(f"dump file {str(path)!r} holds no time step")
    return out


def read_lammps_dump(pattern, timestep_s: Optional[float] = None,
                     particle_radius_m: Optional[float] = None) -> ParticleFrames:
    """Read a dump file, or a glob of dump files (a time series), into :class:`ParticleFrames`
    sorted by time; repeated steps (the same step in two files) are kept once."""
    paths = sorted(globmod.glob(str(pattern))) if any(c in str(pattern) for c in "*?[") else [str(pattern)]
    if not paths:
        raise ValueError(f"no dump files match {str(pattern)!r}")
    seen = {}
    known_all = True
    for p in paths:
        for step, frame, known in read_dump_file(p, timestep_s, particle_radius_m):
            seen.setdefault(step, frame)
            known_all &= known
    frames = tuple(seen[s] for s in sorted(seen))
    note = "s" if known_all else "timestep number (give timestep_s for seconds)"
    return ParticleFrames(frames, source_kind="lammps_dump", time_unit_note=note)


def write_lammps_dump(path, frames: ParticleFrames, steps=None) -> Path:
    """Write frames as a LAMMPS ``dump custom`` text file (columns id type x y z vx vy vz radius
    [omegax omegay omegaz]) with ``ITEM: TIME`` lines; gzip when the name ends in ``.gz``. Atomic."""
    path = Path(path)
    chunks = []
    for k, f in enumerate(frames.frames):
        step = k if steps is None else steps[k]
        cols = [f.id[:, None].astype(float), f.type[:, None].astype(float), f.position, f.velocity, f.radius[:, None]]
        names = "id type x y z vx vy vz radius"
        if f.omega is not None:
            cols.append(f.omega)
            names += " omegax omegay omegaz"
        lo = f.position.min(axis=0) - 1.0
        hi = f.position.max(axis=0) + 1.0
        head = (f"ITEM: TIME\n{f.time!r}\nITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{f.n}\n"
                f"ITEM: BOX BOUNDS ff ff ff\n" + "".join(f"{float(a)!r} {float(b)!r}\n" for a, b in zip(lo, hi))
                + f"ITEM: ATOMS {names}\n")
        table = np.hstack(cols)
        fmt = ["%d", "%d"] + ["%.17g"] * (table.shape[1] - 2)
        buf = io.StringIO()
        np.savetxt(buf, table, fmt=fmt)
        chunks.append(head + buf.getvalue())
    text = "".join(chunks)
    with atomic_path(path) as tmp:
        if path.suffix == ".gz":
            with gzip.open(tmp, "wt", encoding="utf-8") as fh:
                fh.write(text)
        else:
            tmp.write_text(text, encoding="utf-8")
    return path
