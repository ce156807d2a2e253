"""Reader of VTK XML particle files: ``.vtp`` / ``.vtu`` point data and ``.pvd`` series.

The data arrays are decoded by meshio's VTU reader (ascii, inline base64, appended raw or base64,
UInt32 or UInt64 headers, zlib or lzma compression, either byte order). Two measured gaps of
meshio 5.3 are bridged here, in memory, before meshio reads the file:

* meshio has no PolyData reader (``meshio.read("a.vtp")``: "Could not deduce file format"; with
  ``file_format="vtu"``: "Expected type UnstructuredGrid"): a ``.vtp``'s header is rewritten as an
  UnstructuredGrid -- PolyData and UnstructuredGrid share ``Piece``, ``PointData``, ``Points`` and
  ``FieldData``; its ``Verts``/``Lines``/``Strips``/``Polys`` are replaced by one vertex cell per
  point (particles need no connectivity);
* meshio's appended-raw decoder walks the appended blocks one after the other and fails on a block
  that no kept DataArray refers to (VTK's own ``appended_raw.vtp`` in tests/data/vtk_written: the
  empty ``Lines``/``Strips``/``Polys`` arrays; "Could not find .//DataArray[@offset='3716']"):
  raw appended data is re-encoded as appended base64, each array at its own offset.

Point arrays are found by name, case-insensitively, with the names other codes use: id (``id``,
``ID``, ``particle_id``), type (``type``, ``species``, ``tag``), radius (``radius``, ``r``) or diameter
(``diameter``, ``d``), velocity (``velocity``, ``v``, ``vel``, ``U``), angular velocity (``omega``,
``angular_velocity``). The time comes from the pvd ``timestep`` or the ``TimeValue`` field data, else
the file's index in the series.
"""

from __future__ import annotations

import base64
import glob as globmod
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Optional

import numpy as np

from drumflow.core.frames import Frame, ParticleFrames, make_frame

ALIASES = {
    "id": ("id", "particle_id", "ids"),
    "type": ("type", "species", "tag", "types"),
    "radius": ("radius", "r", "radii"),
    "diameter": ("diameter", "d", "diam"),
    "velocity": ("velocity", "v", "vel", "u"),
    "omega": ("omega", "angular_velocity", "angularvelocity"),
}
HEADER_TYPES = {"UInt32": np.dtype("<u4"), "UInt64": np.dtype("<u8")}
POLYDATA_CELLS = ("Verts", "Lines", "Strips", "Polys")


def _find(arrays: dict, key: str):
    lower = {k.lower(): v for k, v in arrays.items()}
    for name in ALIASES[key]:
        if name in lower:
            return lower[name]
    return None


def _raw_as_base64(root: ET.Element, raw: bytes) -> bytes:
    """Appended raw blocks -> appended base64 text (header and data encoded apart, as VTK does);
    the DataArrays' offsets are moved to the new text."""
    header = HEADER_TYPES[root.get("header_type", "UInt32")]
    if root.get("byte_order", "LittleEndian") != "LittleEndian":
        header = header.newbyteorder(">")
    hs = header.itemsize
    compressed = root.get("compressor") is not None
    text, position = [], 0
    for el in (e for e in root.iter("DataArray") if e.get("format") == "appended"):
        start = int(el.get("offset", "0"))
        if compressed:
            n_head = hs * (3 + int(np.frombuffer(raw[start:start + hs], header)[0]))
            n_body = int(np.frombuffer(raw[start:start + n_head], header)[3:].sum())
        else:
            n_head = hs
            n_body = int(np.frombuffer(raw[start:start + hs], header)[0])
        if start + n_head + n_body > len(raw):
            raise ValueError(f"appended data array {el.get('Name')!r} is cut short (truncated file?)")
        chunk = base64.b64encode(raw[start:start + n_head]) + base64.b64encode(raw[start + n_head:start + n_head + n_body])
        el.set("offset", str(position))
        text.append(chunk)
        position += len(chunk)
    return b"".join(text)


def _polydata_as_grid(root: ET.Element) -> None:
    """A PolyData header -> an UnstructuredGrid of one vertex cell per point (in place)."""
    root.set("type", "UnstructuredGrid")
    grid = root.find("PolyData")
    grid.tag = "UnstructuredGrid"
    for piece in grid.findall("Piece"):
        n = int(piece.get("NumberOfPoints", "0"))
        for name in POLYDATA_CELLS:
            for el in piece.findall(name):
                piece.remove(el)
            piece.attrib.pop(f"NumberOf{name}", None)
        piece.set("NumberOfCells", str(n))
        cells = ET.SubElement(piece, "Cells")
        for name, vtype, values in (("connectivity", "Int64", range(n)), ("offsets", "Int64", range(1, n + 1)),
                                    ("types", "UInt8", [1] * n)):
            ET.SubElement(cells, "DataArray", type=vtype, Name=name, format="ascii").text = " ".join(map(str, values))


def as_unstructured_grid(raw: bytes) -> bytes:
    """The bytes of a VTK XML PolyData or UnstructuredGrid file as an UnstructuredGrid that
    meshio's VTU reader decodes (module docstring); ValueError when it is not VTK XML."""
    cut = raw.find(b"<AppendedData")
    try:
        root = ET.fromstring(raw[:cut] + b"</VTKFile>" if cut >= 0 else raw)
    except ET.ParseError as exc:
        raise ValueError(f"not a VTK XML file ({exc})") from None
    if root.tag != "VTKFile":
        raise ValueError(f"root element {root.tag!r}: expected VTKFile")
    kind = root.get("type", "")
    if kind not in ("PolyData", "UnstructuredGrid"):
        raise ValueError(f"VTK type {kind!r}: particle files must be PolyData or UnstructuredGrid")
    appended = None
    if cut >= 0:
        tag_end = raw.find(b">", cut)
        start = raw.find(b"_", tag_end) + 1
        end = raw.rfind(b"</AppendedData>")
        if tag_end < 0 or start <= 0 or end < start:
            raise ValueError("AppendedData is cut short (truncated file?)")
        appended = raw[start:end]
        if b'encoding="base64"' not in raw[cut:tag_end]:
            appended = _raw_as_base64(root, appended)
    if kind == "PolyData":
        _polydata_as_grid(root)
    text = ET.tostring(root)
    if appended is None:
        return text
    return text.replace(b"</VTKFile>", b'<AppendedData encoding="base64">_' + appended + b"</AppendedData></VTKFile>")


def read_vtk_arrays(path) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, np.ndarray]]:
    """(points (n, 3), point arrays, field arrays) of a ``.vtp`` or ``.vtu`` file; ValueError
    naming the file and what is wrong when it cannot be read."""
    import meshio

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"VTK file {str(path)!r} not found")
    raw = path.read_bytes()
    if not raw.strip():
        raise ValueError(f"{path}: empty file: a VTK XML particle file (.vtp, .vtu) was expected")
    try:
        grid = as_unstructured_grid(raw)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
    fd, tmp = tempfile.mkstemp(suffix=".vtu")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(grid)
        mesh = meshio.read(tmp, file_format="vtu")
    except Exception as exc:  # noqa: BLE001 - any decoding fault of a damaged file is the user's input
        raise ValueError(f"{path}: VTK data cannot be decoded ({type(exc).__name__}: {exc})") from None
    finally:
        os.remove(tmp)
    point_data = {k: v[:, 0] if v.ndim == 2 and v.shape[1] == 1 else v for k, v in mesh.point_data.items()}
    return np.asarray(mesh.points, dtype=np.float64).reshape(-1, 3), point_data, dict(mesh.field_data)


def read_vtk_frame(path, time: Optional[float] = None, particle_radius_m: Optional[float] = None) -> Frame:
    """One particle frame from a ``.vtp`` or ``.vtu`` file (its points and point data)."""
    position, arrays, field = read_vtk_arrays(path)
    n = len(position)
    radius = _find(arrays, "radius")
    if radius is None:
        diameter = _find(arrays, "diameter")
        if diameter is not None:
            radius = 0.5 * np.asarray(diameter, dtype=np.float64)
        elif particle_radius_m is not None:
            radius = np.full(n, float(particle_radius_m))
        else:
            raise ValueError(f"{path}: no radius or diameter point array (arrays: {', '.join(arrays) or 'none'}); "
                             "add one or give the particle size")
    if time is None:
        time = float(np.ravel(field["TimeValue"])[0]) if "TimeValue" in field else 0.0
    return make_frame(time, _find(arrays, "id"), position, _find(arrays, "velocity"), radius,
                      _find(arrays, "type"), _find(arrays, "omega"))


def read_pvd(path, particle_radius_m: Optional[float] = None) -> ParticleFrames:
    """A ``.pvd`` collection of particle files as a time series."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"pvd file {str(path)!r} not found")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"{path}: not a pvd (VTK Collection) file ({exc})") from None
    sets = root.findall("./Collection/DataSet")
    if not sets:
        raise ValueError(f"{path}: Collection has no DataSet entries")
    frames = [read_vtk_frame(path.parent / ds.get("file", ""), float(ds.get("timestep", k)), particle_radius_m)
              for k, ds in enumerate(sets)]
    return ParticleFrames(tuple(frames), source_kind="vtk").sorted_by_time()


def read_vtk_particles(pattern, particle_radius_m: Optional[float] = None) -> ParticleFrames:
    """One ``.vtp``/``.vtu`` file, or a glob of them (ordered by their TimeValue), as frames."""
    paths = sorted(globmod.glob(str(pattern))) if any(c in str(pattern) for c in "*?[") else [str(pattern)]
    if not paths:
        raise ValueError(f"no VTK files match {str(pattern)!r}")
    frames = [read_vtk_frame(p, None, particle_radius_m) for p in paths]
    if len(frames) > 1 and len({f.time for f in frames}) == 1:  # no times stored: use the order
        frames = [Frame(float(k), f.id, f.position, f.velocity, f.radius, f.type, f.omega) for k, f in enumerate(frames)]
    return ParticleFrames(tuple(frames), source_kind="vtk").sorted_by_time()
