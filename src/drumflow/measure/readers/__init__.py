"""Readers of the sources ``measure`` understands, in one table (:data:`READERS`) by file kind;
:func:`source_kind` and :func:`read_source` read the table, so a new kind is one row.

Kinds: ``lammps_dump`` (``*.dump``, ``*.lammpstrj``, ``*.liggghts``, ``dump.*``, gzip allowed),
``vtk`` (``*.vtp``, ``*.vtu``), ``pvd`` (``*.pvd`` collections), ``image`` (``*.png``, ``*.jpg``,
``*.jpeg``), ``continuum`` (``*.nc`` fields: an xarray dataset, see
:mod:`drumflow.measure.continuum`), and two folder kinds: ``drumflow`` (a result folder with
``particles/*.pvd``) and ``continuum`` (a result folder with ``fields.nc`` and no particles).
A file whose name says nothing is recognised by its first bytes.
"""

from __future__ import annotations

import glob as globmod
import gzip
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Optional

from drumflow.measure.readers.image import is_image_signature, read_images
from drumflow.measure.readers.lammps_dump import read_lammps_dump
from drumflow.measure.readers.vtk import read_pvd, read_vtk_particles


def _read_dump(source, timestep_s, particle_radius_m):
    return read_lammps_dump(source, timestep_s=timestep_s, particle_radius_m=particle_radius_m)


def _read_vtk(source, timestep_s, particle_radius_m):
    return read_vtk_particles(source, particle_radius_m=particle_radius_m)


def _read_pvd(source, timestep_s, particle_radius_m):
    return read_pvd(source, particle_radius_m=particle_radius_m)


def _read_image(source, timestep_s, particle_radius_m):
    return read_images(source)


def _read_result_folder(source, timestep_s, particle_radius_m):
    folder = Path(str(source))
    pvds = sorted(folder.glob("particles/*.pvd")) or sorted(folder.glob("*.pvd"))
    return replace(read_pvd(pvds[0], particle_radius_m=particle_radius_m), source_kind="drumflow")


def _read_fields(source, timestep_s, particle_radius_m):
    import xarray as xr

    path = Path(str(source))
    path = path / "fields.nc" if path.is_dir() else path
    try:
        return xr.load_dataset(path)
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path}: not a readable NetCDF fields file ({type(exc).__name__}: {exc})") from None


def _is_dump(head: bytes) -> bool:
    return head.lstrip().startswith(b"ITEM: TIME")


def _is_vtk(head: bytes) -> bool:
    return b"<VTKFile" in head and b'type="Collection"' not in head


def _is_pvd(head: bytes) -> bool:
    return b"<VTKFile" in head and b'type="Collection"' in head


def _is_result_folder(folder: Path) -> bool:
    return bool(list(folder.glob("particles/*.pvd")) or list(folder.glob("*.pvd")))


def _is_fields_folder(folder: Path) -> bool:
    return (folder / "fields.nc").is_file()


@dataclass(frozen=True)
class SourceReader:
    """One kind of source: how it is recognised and how it is read."""

    kind: str
    read: Callable[[Any, Optional[float], Optional[float]], Any]  # (source, timestep_s, particle_radius_m)
    suffixes: tuple[str, ...] = ()  # file-name endings (after any .gz)
    signature: Optional[Callable[[bytes], bool]] = None  # recognises a file by its first 256 bytes
    folder: Optional[Callable[[Path], bool]] = None  # recognises a folder
    prefixes: tuple[str, ...] = ()  # file-name beginnings (LAMMPS's dump.*)


#: every source kind ``measure`` reads, in the order they are tried
READERS: tuple[SourceReader, ...] = (
    SourceReader("lammps_dump", _read_dump, (".dump", ".lammpstrj", ".liggghts", ".atom"), _is_dump,
                 prefixes=("dump.",)),
    SourceReader("vtk", _read_vtk, (".vtp", ".vtu"), _is_vtk),
    SourceReader("pvd", _read_pvd, (".pvd",), _is_pvd),
    SourceReader("image", _read_image, (".png", ".jpg", ".jpeg"), is_image_signature),
    SourceReader("drumflow", _read_result_folder, folder=_is_result_folder),
    SourceReader("continuum", _read_fields, (".nc",), folder=_is_fields_folder),
)
KINDS = tuple(r.kind for r in READERS)
ALLOWED = ("LAMMPS/LIGGGHTS dump (.dump, .lammpstrj, .gz), VTK (.vtp, .vtu, .pvd), image (.png, .jpg), "
           "continuum fields (.nc) or a drumflow result folder")


def _first_path(source: str) -> Optional[Path]:
    if any(c in source for c in "*?["):
        paths = sorted(globmod.glob(source))
        return Path(paths[0]) if paths else None
    return Path(source)


def _head(path: Path) -> bytes:
    with open(path, "rb") as fh:
        head = fh.read(256)
    if head[:2] == b"\x1f\x8b":
        try:
            with gzip.open(path, "rb") as fh:
                head = fh.read(256)
        except (OSError, EOFError):
            return b""
    return head


def source_reader(source) -> SourceReader:
    """The :class:`SourceReader` of a source path or glob; ValueError naming it when unknown."""
    source = str(source)
    first = _first_path(source)
    if first is None:
        raise ValueError(f"source {source!r}: no file matches")
    if first.is_dir():
        for reader in READERS:
            if reader.folder is not None and reader.folder(first):
                return reader
        what = "an empty folder" if not any(first.iterdir()) else "a folder without particles/*.pvd or fields.nc"
        raise ValueError(f"source {source!r}: {what}: allowed {ALLOWED}")
    if not first.exists():
        raise ValueError(f"source {source!r} not found")
    name = first.name.lower()
    stem = name[:-3] if name.endswith(".gz") else name
    suffix = Path(stem).suffix
    for reader in READERS:
        if suffix in reader.suffixes or any(stem.startswith(p) for p in reader.prefixes):
            return reader
    head = _head(first)
    for reader in READERS:
        if reader.signature is not None and reader.signature(head):
            return reader
    raise ValueError(f"source {source!r}: unknown file kind {suffix or name!r}: allowed {ALLOWED}")


def source_kind(source) -> str:
    """The kind of a source path or glob: one of :data:`KINDS`; ValueError when unknown."""
    return source_reader(source).kind


def read_source(source, timestep_s: Optional[float] = None, particle_radius_m: Optional[float] = None):
    """Read any supported source: particle kinds give :class:`~drumflow.core.frames.ParticleFrames`,
    images a :class:`~drumflow.measure.readers.image.ImageSeries`, continuum fields an ``xarray.Dataset``."""
    return source_reader(source).read(source, timestep_s, particle_radius_m)


__all__ = ["KINDS", "READERS", "SourceReader", "read_source", "source_kind", "source_reader"]
