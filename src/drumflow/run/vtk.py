"""VTK XML writer and decoder for particle data: ``.vtp`` PolyData, ``.vtu`` UnstructuredGrid and
``.pvd`` collections, following the VTK file-format specification ("VTK XML formats", VTK User's
Guide / kitware.com/vtk-file-formats): version 1.0, ``header_type="UInt64"``, little endian.

Written files (ParaView opens them directly):

* ``.vtp`` PolyData: ``Points`` (Float64 x 3), one ``Verts`` cell per particle (so ParaView draws
  them; use the Glyph filter with ``radius`` for spheres), point arrays ``id`` (Int64), ``type``
  (Int32), ``radius`` (Float64), ``velocity`` (Float64 x 3), ``omega`` when present, and the time as
  field data ``TimeValue``;
* ``.vtu`` UnstructuredGrid with ``VTK_VERTEX`` (type 1) cells, the same arrays;
* ``.pvd`` Collection: ``<DataSet timestep=.. file=..>`` per snapshot.

Data are written ``appended`` raw binary (the VTK default: ``_`` then, per array, a UInt64 byte
count followed by the bytes) or ``ascii``. The decoder reads ascii, inline base64 ``binary``
(header and data encoded together or separately), appended raw or base64, and zlib-compressed
blocks (``vtkZLibDataCompressor``).
"""

from __future__ import annotations

import base64
import struct
import xml.etree.ElementTree as ET
import zlib
from pathlib import Path
from typing import Iterable, Optional
from xml.sax.saxutils import quoteattr

import numpy as np

from drumflow.core.files import atomic_path, atomic_write_text

VTK_TYPES = {
    "Int8": np.int8, "UInt8": np.uint8, "Int16": np.int16, "UInt16": np.uint16,
    "Int32": np.int32, "UInt32": np.uint32, "Int64": np.int64, "UInt64": np.uint64,
    "Float32": np.float32, "Float64": np.float64,
}
_NAME_OF = {np.dtype(v).str: k for k, v in VTK_TYPES.items()}
VTK_VERTEX = 1


def _vtk_type(arr: np.ndarray) -> str:
    return _NAME_OF[np.dtype(arr.dtype).newbyteorder("<").str]


class _Arrays:
    """Collects data arrays and renders their XML elements and the appended block."""

    def __init__(self, fmt: str):
        if fmt not in ("appended", "ascii"):
            raise ValueError(f"VTK format {fmt!r}: must be 'appended' or 'ascii'")
        self.fmt = fmt
        self.blocks: list[bytes] = []
        self.offset = 0

    def element(self, name: str, arr: np.ndarray, indent: str) -> str:
        arr = np.ascontiguousarray(arr)
        arr = arr.astype(arr.dtype.newbyteorder("<"), copy=False)
        ncomp = 1 if arr.ndim == 1 else arr.shape[1]
        attrs = f'type="{_vtk_type(arr)}" Name={quoteattr(name)} NumberOfComponents="{ncomp}"'
        if self.fmt == "ascii":
            flat = arr.ravel()
            body = " ".join(repr(float(v)) if arr.dtype.kind == "f" else str(int(v)) for v in flat)
            return f'{indent}<DataArray {attrs} format="ascii">{body}</DataArray>\n'
        raw = arr.tobytes()
        block = struct.pack("<Q", len(raw)) + raw
        el = f'{indent}<DataArray {attrs} format="appended" offset="{self.offset}"/>\n'
        self.blocks.append(block)
        self.offset += len(block)
        return el


def _point_data_xml(arrays: _Arrays, data: dict, indent: str) -> str:
    names = list(data)
    scal = next((n for n in names if np.asarray(data[n]).ndim == 1), None)
    vec = next((n for n in names if np.asarray(data[n]).ndim == 2), None)
    head = "<PointData" + (f' Scalars="{scal}"' if scal else "") + (f' Vectors="{vec}"' if vec else "") + ">\n"
    body = "".join(arrays.element(n, np.asarray(data[n]), indent + "  ") for n in names)
    return indent + head + body + indent + "</PointData>\n"


def particle_point_data(frame) -> dict:
    """The point arrays written for a :class:`drumflow.core.frames.Frame`."""
    data = {"id": frame.id.astype(np.int64), "type": frame.type.astype(np.int32),
            "radius": frame.radius.astype(np.float64), "velocity": frame.velocity.astype(np.float64)}
    if frame.omega is not None:
        data["omega"] = frame.omega.astype(np.float64)
    return data


def _finish(path: Path, xml_head: str, arrays: _Arrays) -> Path:
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(xml_head.encode("utf-8"))
            if arrays.fmt == "appended":
                fh.write(b'  <AppendedData encoding="raw">\n   _')
                for block in arrays.blocks:
                    fh.write(block)
                fh.write(b"\n  </AppendedData>\n")
            fh.write(b"</VTKFile>\n")
    return path


def _header(kind: str) -> str:
    return (f'<?xml version="1.0"?>\n<VTKFile type="{kind}" version="1.0" byte_order="LittleEndian" '
            'header_type="UInt64">\n')


def _time_field(arrays: _Arrays, time: float) -> str:
    # FieldData arrays need NumberOfTuples; written ascii so they stay readable
    return ('    <FieldData>\n      <DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" '
            f'format="ascii">{float(time)!r}</DataArray>\n    </FieldData>\n')


def write_vtp(path, frame, fmt: str = "appended") -> Path:
    """Write one particle frame as VTK XML PolyData (``.vtp``), atomically."""
    path = Path(path)
    n = frame.n
    a = _Arrays(fmt)
    xml = _header("PolyData") + "  <PolyData>\n" + _time_field(a, frame.time)
    xml += (f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" '
            'NumberOfStrips="0" NumberOfPolys="0">\n')
    xml += _point_data_xml(a, particle_point_data(frame), "      ")
    xml += "      <Points>\n" + a.element("Points", frame.position.astype(np.float64), "        ") + "      </Points>\n"
    xml += ("      <Verts>\n" + a.element("connectivity", np.arange(n, dtype=np.int64), "        ")
            + a.element("offsets", np.arange(1, n + 1, dtype=np.int64), "        ") + "      </Verts>\n")
    xml += "    </Piece>\n  </PolyData>\n"
    return _finish(path, xml, a)


def write_vtu(path, frame, fmt: str = "appended") -> Path:
    """Write one particle frame as VTK XML UnstructuredGrid (``.vtu``) of vertex cells, atomically."""
    path = Path(path)
    n = frame.n
    a = _Arrays(fmt)
    xml = _header("UnstructuredGrid") + "  <UnstructuredGrid>\n" + _time_field(a, frame.time)
    xml += f'    <Piece NumberOfPoints="{n}" NumberOfCells="{n}">\n'
    xml += _point_data_xml(a, particle_point_data(frame), "      ")
    xml += "      <Points>\n" + a.element("Points", frame.position.astype(np.float64), "        ") + "      </Points>\n"
    xml += ("      <Cells>\n" + a.element("connectivity", np.arange(n, dtype=np.int64), "        ")
            + a.element("offsets", np.arange(1, n + 1, dtype=np.int64), "        ")
            + a.element("types", np.full(n, VTK_VERTEX, dtype=np.uint8), "        ") + "      </Cells>\n")
    xml += "    </Piece>\n  </UnstructuredGrid>\n"
    return _finish(path, xml, a)


def write_pvd(path, entries: Iterable[tuple[float, str]]) -> Path:
    """Write a ParaView ``.pvd`` collection: ``entries`` are (time, file name relative to the pvd)."""
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">',
             "  <Collection>"]
    for t, name in entries:
        lines.append(f'    <DataSet timestep="{float(t)!r}" group="" part="0" file={quoteattr(str(name))}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    return atomic_write_text(path, "\n".join(lines))


def write_particle_series(directory, frames, stem: str = "particles", kind: str = "vtp",
                          fmt: str = "appended") -> Path:
    """Write every frame as ``stem_0000.vtp`` (or ``.vtu``) and ``stem.pvd`` in ``directory``."""
    directory = Path(directory)
    writer = {"vtp": write_vtp, "vtu": write_vtu}.get(kind)
    if writer is None:
        raise ValueError(f"VTK particle kind {kind!r}: must be 'vtp' or 'vtu'")
    entries = []
    for k, frame in enumerate(frames.frames):
        name = f"{stem}_{k:04d}.{kind}"
        writer(directory / name, frame, fmt=fmt)
        entries.append((frame.time, name))
    return write_pvd(directory / f"{stem}.pvd", entries)


# ---------------------------------------------------------------------- decoding
class VTKDocument:
    """A parsed VTK XML file: ``root`` (ElementTree element), and :meth:`array` to decode a
    DataArray element to numpy."""

    def __init__(self, path):
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"VTK file {str(path)!r} not found")
        raw = path.read_bytes()
        self.path = path
        self.appended: Optional[bytes] = None
        self.appended_encoding = "raw"
        cut = raw.find(b"<AppendedData")
        if cut >= 0:
            head_end = raw.index(b">", cut)
            tag = raw[cut : head_end + 1].decode("ascii", "replace")
            self.appended_encoding = "base64" if 'encoding="base64"' in tag else "raw"
            start = raw.index(b"_", head_end) + 1
            end = raw.rfind(b"</AppendedData>")
            self.appended = raw[start:end]
            xml_text = raw[:cut] + b"</VTKFile>"
        else:
            xml_text = raw
        try:
            self.root = ET.fromstring(xml_text)
        except ET.ParseError as exc:
            raise ValueError(f"{path}: not a VTK XML file ({exc})") from None
        if self.root.tag != "VTKFile":
            raise ValueError(f"{path}: root element {self.root.tag!r}: expected VTKFile")
        self.kind = self.root.get("type", "")
        if self.root.get("byte_order", "LittleEndian") != "LittleEndian":
            self.endian = ">"
        else:
            self.endian = "<"
        self.header = np.dtype(VTK_TYPES[self.root.get("header_type", "UInt32")]).newbyteorder(self.endian)
        self.compressed = self.root.get("compressor") is not None
        comp = self.root.get("compressor")
        if comp is not None and comp != "vtkZLibDataCompressor":
            raise ValueError(f"{path}: compressor {comp!r} not supported: allowed vtkZLibDataCompressor or none")

    def _decode_block(self, data: bytes) -> tuple[bytes, int]:
        """One array's bytes from a binary stream starting at a header; return (bytes, consumed)."""
        hs = self.header.itemsize
        if not self.compressed:
            nbytes = int(np.frombuffer(data[:hs], self.header)[0])
            return data[hs : hs + nbytes], hs + nbytes
        nblocks = int(np.frombuffer(data[:hs], self.header)[0])
        head = np.frombuffer(data[: hs * (3 + nblocks)], self.header)
        sizes = head[3:].astype(np.int64)
        pos = hs * (3 + nblocks)
        out = []
        for s in sizes:
            out.append(zlib.decompress(data[pos : pos + s]))
            pos += int(s)
        return b"".join(out), pos

    def _decode_inline_base64(self, text: str) -> bytes:
        """Bytes of one base64 array stream (header then data), whether the writer encoded header
        and data together (one base64 stream) or separately (the header padded on its own)."""
        text = "".join(text.split())
        hs = self.header.itemsize

        def b64(chars: str) -> bytes:
            return base64.b64decode(chars + "=" * (-len(chars) % 4))

        def take(nhead: int) -> tuple[bytes, str]:
            # decode the first nhead bytes; return them and the text after the header's quantum
            hl = 4 * ((nhead + 2) // 3)
            head = b64(text[:hl])[:nhead]
            separate = nhead % 3 != 0 and text[hl - 1] == "="
            return head, ("sep", hl) if separate else ("joint", nhead)

        nfirst = hs
        head, mode = take(nfirst)
        if self.compressed:
            nblocks = int(np.frombuffer(head, self.header)[0])
            nhead = hs * (3 + nblocks)
            head, mode = take(nhead)
            sizes = np.frombuffer(head, self.header)[3:].astype(np.int64)
            nbody = int(sizes.sum())
        else:
            nhead = hs
            nbody = int(np.frombuffer(head, self.header)[0])
        if mode[0] == "sep":
            body = b64(text[mode[1] : mode[1] + 4 * ((nbody + 2) // 3)])[:nbody]
        else:
            total = nhead + nbody
            body = b64(text[: 4 * ((total + 2) // 3)])[nhead:total]
        if not self.compressed:
            return body
        out, pos = [], 0
        for s in sizes:
            out.append(zlib.decompress(body[pos : pos + int(s)]))
            pos += int(s)
        return b"".join(out)

    def array(self, el: ET.Element) -> np.ndarray:
        """Decode a DataArray element: (n,) or (n, NumberOfComponents)."""
        vtype = el.get("type")
        if vtype not in VTK_TYPES:
            raise ValueError(f"{self.path}: DataArray type {vtype!r} not supported: allowed {', '.join(VTK_TYPES)}")
        dtype = np.dtype(VTK_TYPES[vtype]).newbyteorder(self.endian)
        fmt = el.get("format", "ascii")
        if fmt == "ascii":
            arr = np.array((el.text or "").split(), dtype=np.float64).astype(dtype)
        elif fmt == "binary":
            arr = np.frombuffer(self._decode_inline_base64(el.text or ""), dtype=dtype)
        elif fmt == "appended":
            if self.appended is None:
                raise ValueError(f"{self.path}: appended DataArray {el.get('Name')!r} but no AppendedData")
            offset = int(el.get("offset", "0"))
            if self.appended_encoding == "raw":
                data, _ = self._decode_block(self.appended[offset:])
            else:
                data = self._decode_inline_base64(self.appended[offset:].decode("ascii", "replace"))
            arr = np.frombuffer(data, dtype=dtype)
        else:
            raise ValueError(f"{self.path}: DataArray format {fmt!r}: allowed ascii, binary, appended")
        ncomp = int(el.get("NumberOfComponents", "1"))
        arr = arr.astype(dtype.newbyteorder("="))
        return arr.reshape(-1, ncomp) if ncomp > 1 else arr
