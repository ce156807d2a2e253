"""Readers of the sources ``measure`` understands, and :func:`read_source`, which picks one by the
file's extension (or, for an unknown extension, its first bytes).

Kinds: ``lammps_dump`` (``*.dump``, ``*.lammpstrj``, ``*.liggghts``, ``dump.*``, gzip allowed),
``vtk`` (``*.vtp``, ``*.vtu``, ``*.pvd``), ``image`` (``*.png``, ``*.jpg``, ``*.jpeg``),
``drumflow`` (a result folder with ``particles/*.pvd``), ``continuum`` (``*.nc`` fields, or a result
folder with ``fields.nc`` and no particles: an xarray dataset, see :mod:`drumflow.measure.continuum`).
"""

from __future__ import annotations

import glob as globmod
import gzip
from pathlib import Path
from typing import Optional

DUMP_SUFFIXES = (".dump", ".lammpstrj", ".liggghts", ".atom")
VTK_SUFFIXES = (".vtp", ".vtu")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")
KINDS = ("lammps_dump", "vtk", "pvd", "image", "drumflow", "continuum")


def _first_path(source: str) -> Optional[Path]:
    if any(c in source for c in "*?["):
        paths = sorted(globmod.glob(source))
        return Path(paths[0]) if paths else None
    return Path(source)


def source_kind(source) -> str:
    """The kind of a source path or glob: one of :data:`KINDS`; ValueError when unknown."""
    source = str(source)
    first = _first_path(source)
    if first is None:
        raise ValueError(f"source {source!r}: no file matches")
    if first.is_dir():
        if list(first.glob("particles/*.pvd")) or list(first.glob("*.pvd")):
            return "drumflow"
        if (first / "fields.nc").is_file():
            return "continuum"
        raise ValueError(f"source {source!r}: a folder without particles/*.pvd: allowed a drumflow result "
                         "folder, a dump, a VTK file or an image")
    if not first.exists():
        raise ValueError(f"source {source!r} not found")
    name = first.name.lower()
    stem = name[:-3] if name.endswith(".gz") else name
    suffix = Path(stem).suffix
    if suffix in DUMP_SUFFIXES or stem.startswith("dump."):
        return "lammps_dump"
    if suffix in VTK_SUFFIXES:
        return "vtk"
    if suffix == ".pvd":
        return "pvd"
    if suffix in IMAGE_SUFFIXES:
        return "image"
    if suffix == ".nc":
        return "continuum"
    with open(first, "rb") as fh:
        head = fh.read(256)
    if head[:2] == b"\x1f\x8b":
        with gzip.open(first, "rb") as fh:
            head = fh.read(256)
    if head.lstrip().startswith(b"ITEM: TIME"):
        return "lammps_dump"
    if b"<VTKFile" in head:
        return "pvd" if b'type="Collection"' in head else "vtk"
    if head[:8] == b"\x89PNG\r\n\x1a\n" or head[:3] == b"\xff\xd8\xff":
        return "image"
    raise ValueError(f"source {source!r}: unknown file kind {suffix or name!r}: allowed LAMMPS/LIGGGHTS dump "
                     "(.dump, .lammpstrj, .gz), VTK (.vtp, .vtu, .pvd), image (.png, .jpg) or a drumflow result folder")


def read_source(source, timestep_s: Optional[float] = None, particle_radius_m: Optional[float] = None):
    """Read any supported source: particle kinds give :class:`~drumflow.core.frames.ParticleFrames`,
    images a :class:`~drumflow.measure.readers.image.ImageSeries`, continuum fields an ``xarray.Dataset``."""
    kind = source_kind(source)
    if kind == "lammps_dump":
        from drumflow.measure.readers.lammps_dump import read_lammps_dump

        return read_lammps_dump(source, timestep_s=timestep_s, particle_radius_m=particle_radius_m)
    if kind == "vtk":
        from drumflow.measure.readers.vtk import read_vtk_particles

        return read_vtk_particles(source, particle_radius_m=particle_radius_m)
    if kind == "pvd":
        from drumflow.measure.readers.vtk import read_pvd

        return read_pvd(source, particle_radius_m=particle_radius_m)
    if kind == "drumflow":
        from drumflow.measure.readers.vtk import read_pvd

        folder = Path(str(source))
        pvds = sorted(folder.glob("particles/*.pvd")) or sorted(folder.glob("*.pvd"))
        frames = read_pvd(pvds[0], particle_radius_m=particle_radius_m)
        from dataclasses import replace

        return replace(frames, source_kind="drumflow")
    if kind == "continuum":
        import xarray as xr

        path = Path(str(source))
        return xr.load_dataset(path / "fields.nc" if path.is_dir() else path)
    from drumflow.measure.readers.image import read_images

    return read_images(source)
