"""Reader of VTK XML particle files: ``.vtp`` / ``.vtu`` point data and ``.pvd`` series.

Point arrays are found by name, case-insensitively, with the names other codes use: id (``id``,
``ID``, ``particle_id``), type (``type``, ``species``, ``tag``), radius (``radius``, ``r``) or diameter
(``diameter``, ``d``), velocity (``velocity``, ``v``, ``vel``, ``U``), angular velocity (``omega``,
``angular_velocity``). The time comes from the pvd ``timestep`` or the ``TimeValue`` field data, else
the file's index in the series.
"""

from __future__ import annotations

import glob as globmod
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Optional

import numpy as np

from drumflow.core.frames import Frame, ParticleFrames, make_frame
from drumflow.run.vtk import VTKDocument

ALIASES = {
    "id": ("id", "particle_id", "ids"),
    "type": ("type", "species", "tag", "types"),
    "radius": ("radius", "r", "radii"),
    "diameter": ("diameter", "d", "diam"),
    "velocity": ("velocity", "v", "vel", "u"),
    "omega": ("omega", "angular_velocity", "angularvelocity"),
}


def _find(arrays: dict, key: str):
    lower = {k.lower(): v for k, v in arrays.items()}
    for name in ALIASES[key]:
        if name in lower:
            return lower[name]
    return None


def read_vtk_frame(path, time: Optional[float] = None, particle_radius_m: Optional[float] = None) -> Frame:
    """One particle frame from a ``.vtp`` or ``.vtu`` file (its points and point data)."""
    doc = VTKDocument(path)
    if doc.kind not in ("PolyData", "UnstructuredGrid"):
        raise ValueError(f"{path}: VTK type {doc.kind!r}: particle files must be PolyData or UnstructuredGrid")
    piece = doc.root.find(f"./{doc.kind}/Piece")
    if piece is None:
        raise ValueError(f"{path}: no Piece element")
    pts_el = piece.find("./Points/DataArray")
    if pts_el is None:
        raise ValueError(f"{path}: no Points")
    position = doc.array(pts_el).astype(np.float64).reshape(-1, 3)
    arrays = {el.get("Name", ""): doc.array(el) for el in piece.findall("./PointData/DataArray")}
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
        tv = doc.root.find(f"./{doc.kind}/FieldData/DataArray[@Name='TimeValue']")
        time = float(doc.array(tv).ravel()[0]) if tv is not None else 0.0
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
    frames = [read_vtk_frame(path.parent / ds.get("file"), float(ds.get("timestep", k)), particle_radius_m)
              for k, ds in enumerate(sets)]
    return ParticleFrames(tuple(frames), source_kind="vtk").sorted_by_time()


def read_vtk_particles(pattern, particle_radius_m: Optional[float] = None) -> ParticleFrames:
    """One ``.vtp``/``.vtu`` file, or a glob of them (ordered by their TimeValue), as frames."""
    paths = sorted(globmod.glob(str(pattern))) if any(c in str(pattern) for c in "*?[") else [str(pattern)]
    if not paths:
        raise ValueError(f"no VTK files match {str(pattern)!r}")
    frames = []
    for k, p in enumerate(paths):
        f = read_vtk_frame(p, None, particle_radius_m)
        frames.append(f)
    if len(frames) > 1 and len({f.time for f in frames}) == 1:  # no times stored: use the order
        frames = [Frame(float(k), f.id, f.position, f.velocity, f.radius, f.type, f.omega) for k, f in enumerate(frames)]
    return ParticleFrames(tuple(frames), source_kind="vtk").sorted_by_time()
