"""Particle snapshots for ParaView: VTK XML ``.vtp`` PolyData and ``.vtu`` UnstructuredGrid files
and ``.pvd`` collections ("VTK XML formats", VTK User's Guide, kitware.com/vtk-file-formats).

Written files: the particle centres as ``Points`` (Float64 x 3), one vertex cell per particle (a
``Verts`` cell in a ``.vtp``, a ``VTK_VERTEX`` cell in a ``.vtu``: ParaView draws them; its Glyph
filter with ``radius`` gives spheres), the point arrays ``id`` (Int64), ``type`` (Int32), ``radius``
(Float64), ``velocity`` (Float64 x 3), ``omega`` (the angular velocity, Float64 x 3) when present,
and the time as the field array ``TimeValue``; a ``.pvd`` lists (time, file) pairs.

The arrays are encoded by meshio's VTU writer (``header_type="UInt64"``, inline base64 binary,
not compressed: zlib took 0.7 s of a 20,000-particle snapshot and saved 10 % of its size; the
whole write takes about 0.25 s). meshio (5.3) writes neither PolyData nor field data, so a
``.vtp`` is meshio's UnstructuredGrid with its ``Cells`` renamed ``Verts`` (the same connectivity
and offsets, without the cell types) and ``TimeValue`` is added as an ascii FieldData array; the
``.pvd`` index is written with :mod:`xml.etree`. Every file is written atomically.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Iterable

import numpy as np

from drumflow.core.files import atomic_path, atomic_write_text

GRIDS = {"vtp": "PolyData", "vtu": "UnstructuredGrid"}


def particle_point_data(frame) -> dict[str, np.ndarray]:
    """The point arrays written for a :class:`drumflow.core.frames.Frame`."""
    data = {"id": frame.id.astype(np.int64), "type": frame.type.astype(np.int32),
            "radius": frame.radius.astype(np.float64), "velocity": frame.velocity.astype(np.float64)}
    if frame.omega is not None:
        data["omega"] = frame.omega.astype(np.float64)
    return data


def _as_polydata(root: ET.Element, n: int) -> None:
    """meshio's UnstructuredGrid of ``n`` vertex cells -> PolyData with ``n`` Verts (in place)."""
    root.set("type", "PolyData")
    grid = root.find("UnstructuredGrid")
    grid.tag = "PolyData"
    piece = grid.find("Piece")
    del piece.attrib["NumberOfCells"]
    piece.attrib.update(NumberOfVerts=str(n), NumberOfLines="0", NumberOfStrips="0", NumberOfPolys="0")
    cells = piece.find("Cells")
    cells.tag = "Verts"
    cells.remove(cells.find("DataArray[@Name='types']"))


def write_particles(path, frame, kind: str) -> Path:
    """Write one particle frame as a ``kind`` ("vtp" or "vtu") VTK XML file, atomically."""
    import meshio

    if kind not in GRIDS:
        raise ValueError(f"VTK particle kind {kind!r}: must be one of {', '.join(GRIDS)}")
    path = Path(path)
    n = frame.n
    mesh = meshio.Mesh(frame.position.astype(np.float64), [("vertex", np.arange(n, dtype=np.int64)[:, None])],
                       point_data=particle_point_data(frame))
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu", binary=True, compression=None, header_type="UInt64")
        tree = ET.parse(tmp)
        root = tree.getroot()
        root.set("version", "1.0")
        if kind == "vtp":
            _as_polydata(root, n)
        field = ET.Element("FieldData")  # FieldData arrays need NumberOfTuples
        ET.SubElement(field, "DataArray", type="Float64", Name="TimeValue", NumberOfTuples="1",
                      format="ascii").text = repr(float(frame.time))
        root.find(GRIDS[kind]).insert(0, field)
        tree.write(tmp, encoding="utf-8", xml_declaration=True)
    return path


def write_vtp(path, frame) -> Path:
    """Write one particle frame as VTK XML PolyData (``.vtp``), atomically."""
    return write_particles(path, frame, "vtp")


def write_vtu(path, frame) -> Path:
    """Write one particle frame as VTK XML UnstructuredGrid (``.vtu``) of vertex cells, atomically."""
    return write_particles(path, frame, "vtu")


def write_pvd(path, entries: Iterable[tuple[float, str]]) -> Path:
    """Write a ParaView ``.pvd`` collection: ``entries`` are (time, file name relative to the pvd)."""
    root = ET.Element("VTKFile", type="Collection", version="1.0", byte_order="LittleEndian")
    collection = ET.SubElement(root, "Collection")
    for t, name in entries:
        ET.SubElement(collection, "DataSet", timestep=repr(float(t)), group="", part="0", file=str(name))
    ET.indent(root)
    return atomic_write_text(path, '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n")


def write_particle_series(directory, frames, stem: str = "particles", kind: str = "vtp") -> Path:
    """Write every frame as ``stem_0000.vtp`` (or ``.vtu``) and ``stem.pvd`` in ``directory``."""
    directory = Path(directory)
    entries = []
    for k, frame in enumerate(frames.frames):
        name = f"{stem}_{k:04d}.{kind}"
        write_particles(directory / name, frame, kind)
        entries.append((frame.time, name))
    return write_pvd(directory / f"{stem}.pvd", entries)
