"""Readers and writers: LAMMPS dump (plain, gzip, many steps, a glob), VTK .vtp/.vtu/.pvd (appended
raw, ascii, inline base64 in both header encodings, zlib-compressed), the dispatcher and the
drum-geometry checks. Each round trip must give back the exact arrays written."""

from __future__ import annotations

import base64
from pathlib import Path
import struct
import zlib

import numpy as np
import pytest

from drumflow.core.frames import DrumGeometry, ParticleFrames, make_frame, prepare_frames
from drumflow.measure.readers import read_source, source_kind
from drumflow.measure.readers.lammps_dump import read_lammps_dump, write_lammps_dump
from drumflow.measure.readers.vtk import read_pvd, read_vtk_frame
import xml.etree.ElementTree as ET

from drumflow.run.vtk import write_particle_series, write_vtp, write_vtu


def _frames(n=50, T=3, omega=True, seed=0):
    rng = np.random.default_rng(seed)
    out = []
    for k in range(T):
        r = 0.05 * np.sqrt(rng.uniform(0, 1, n))
        a = rng.uniform(0, 2 * np.pi, n)
        pos = np.stack([r * np.cos(a), r * np.sin(a), rng.uniform(-0.01, 0.01, n)], 1)
        out.append(make_frame(0.1 * k, np.arange(1, n + 1), pos, rng.normal(size=(n, 3)), rng.uniform(1e-3, 2e-3, n),
                              rng.integers(1, 3, n), rng.normal(size=(n, 3)) if omega else None))
    return ParticleFrames(tuple(out), "synthetic")


def _same(a, b):
    assert len(a) == len(b)
    for f, g in zip(a.frames, b.frames):
        assert f.time == g.time
        np.testing.assert_array_equal(f.id, g.id)
        np.testing.assert_array_equal(f.type, g.type)
        np.testing.assert_array_equal(f.position, g.position)
        np.testing.assert_array_equal(f.velocity, g.velocity)
        np.testing.assert_array_equal(f.radius, g.radius)
        if f.omega is not None:
            np.testing.assert_array_equal(f.omega, g.omega)


@pytest.mark.parametrize("name", ["a.dump", "a.dump.gz"])
def test_dump_round_trip_is_exact(tmp_path, name):
    fr = _frames()
    write_lammps_dump(tmp_path / name, fr)
    back = read_lammps_dump(tmp_path / name)
    _same(fr, back)
    assert back.source_kind == "lammps_dump" and back.time_unit_note == "s"


def test_dump_glob_is_one_time_series_and_steps_give_time_with_dt(tmp_path):
    fr = _frames(T=4)
    for k, f in enumerate(fr.frames):
        text = (f"ITEM: TIMESTEP\n{1000 * k}\nITEM: NUMBER OF ATOMS\n{f.n}\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                "ITEM: ATOMS id type x y z diameter\n")
        rows = "\n".join(f"{i} {t} {float(p[0])!r} {float(p[1])!r} {float(p[2])!r} {float(2 * r)!r}" for i, t, p, r in zip(f.id, f.type, f.position, f.radius))
        (tmp_path / f"dump.{k:03d}.liggghts").write_text(text + rows + "\n")
    back = read_source(str(tmp_path / "dump.*.liggghts"), timestep_s=1e-5)
    assert len(back) == 4
    np.testing.assert_allclose(back.times, [0.0, 0.01, 0.02, 0.03])  # step * dt
    np.testing.assert_allclose(back.frames[2].radius, fr.frames[2].radius)  # diameter / 2
    assert np.all(back.frames[0].velocity == 0)  # no velocity columns: zero
    nodt = read_lammps_dump(str(tmp_path / "dump.*.liggghts"))
    assert "timestep" in nodt.time_unit_note and nodt.times[1] == 1000.0


def test_dump_scaled_coordinates_use_the_box(tmp_path):
    text = ("ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-1 1\n0 2\n0 10\n"
            "ITEM: ATOMS id xs ys zs radius\n1 0.5 0.5 0.5 0.1\n2 0.0 1.0 0.25 0.1\n")
    (tmp_path / "s.dump").write_text(text)
    f = read_lammps_dump(tmp_path / "s.dump").frames[0]
    np.testing.assert_allclose(f.position, [[0.0, 1.0, 5.0], [-1.0, 2.0, 2.5]])


@pytest.mark.parametrize("header,missing", [("id x y z vx vy vz", "radius"), ("type x y z radius", "'id'"),
                                            ("id type vx vy vz radius", "position")])
def test_dump_missing_columns_are_one_line_errors(tmp_path, header, missing):
    ncol = len(header.split())
    text = f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ATOMS {header}\n" + " ".join(["1"] * ncol) + "\n"
    (tmp_path / "m.dump").write_text(text)
    with pytest.raises(ValueError, match=missing) as exc:
        read_lammps_dump(tmp_path / "m.dump")
    assert "\n" not in str(exc.value)


def test_dump_with_wrong_value_count_names_the_step(tmp_path):
    text = "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n1 0 0 0 1\n"
    (tmp_path / "w.dump").write_text(text)
    with pytest.raises(ValueError, match="time step 7"):
        read_lammps_dump(tmp_path / "w.dump")


@pytest.mark.parametrize("writer", [write_vtp, write_vtu])
def test_vtk_round_trip(tmp_path, writer):
    fr = _frames(T=1)
    f = fr.frames[0]
    p = writer(tmp_path / ("a." + writer.__name__[-3:]), f)
    g = read_vtk_frame(p)
    _same(ParticleFrames((f,)), ParticleFrames((g,)))
    root = ET.parse(p).getroot()
    assert root.get("version") == "1.0" and root.get("header_type") == "UInt64"
    kind = {"write_vtp": "PolyData", "write_vtu": "UnstructuredGrid"}[writer.__name__]
    piece = root.find(f"{kind}/Piece")
    assert root.get("type") == kind and piece.get("NumberOfPoints") == str(f.n)
    if kind == "PolyData":  # one vertex per particle, so ParaView draws the points
        assert piece.get("NumberOfVerts") == str(f.n) and piece.find("Verts/DataArray[@Name='connectivity']") is not None
    assert root.find(f"{kind}/FieldData/DataArray[@Name='TimeValue']").get("NumberOfTuples") == "1"


def test_pvd_series_round_trip(tmp_path):
    fr = _frames(T=3)
    pvd = write_particle_series(tmp_path, fr, kind="vtp")
    assert source_kind(pvd) == "pvd"
    _same(fr, read_pvd(pvd))
    _same(fr, read_source(str(tmp_path / "particles_*.vtp")))  # a glob of vtp, ordered by TimeValue


def _inline_vtp(arrays: dict, points: np.ndarray, encode, compressor=None) -> str:
    def el(name, a, ncomp):
        return f'<DataArray type="Float64" Name="{name}" NumberOfComponents="{ncomp}" format="binary">{encode(a.astype("<f8").tobytes())}</DataArray>'
    comp = f' compressor="{compressor}"' if compressor else ""
    pd = "".join(el(k, v, 1 if v.ndim == 1 else v.shape[1]) for k, v in arrays.items())
    return (f'<?xml version="1.0"?><VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt32"{comp}>'
            f'<PolyData><Piece NumberOfPoints="{len(points)}"><PointData>{pd}</PointData><Points>{el("Points", points, 3)}</Points>'
            "</Piece></PolyData></VTKFile>")


@pytest.mark.parametrize("style", ["joint", "separate", "zlib"])
def test_inline_base64_binary_variants_decode(tmp_path, style):
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(7, 3))
    radius = rng.uniform(1, 2, 7)

    def joint(raw):
        return base64.b64encode(struct.pack("<I", len(raw)) + raw).decode()

    def separate(raw):
        return base64.b64encode(struct.pack("<I", len(raw))).decode() + base64.b64encode(raw).decode()

    def zl(raw):
        c = zlib.compress(raw)
        return base64.b64encode(struct.pack("<4I", 1, len(raw), len(raw), len(c))).decode() + base64.b64encode(c).decode()

    enc = {"joint": joint, "separate": separate, "zlib": zl}[style]
    text = _inline_vtp({"radius": radius}, pts, enc, "vtkZLibDataCompressor" if style == "zlib" else None)
    (tmp_path / "i.vtp").write_text(text)
    f = read_vtk_frame(tmp_path / "i.vtp")
    np.testing.assert_array_equal(f.position, pts)
    np.testing.assert_array_equal(f.radius, radius)


def test_unknown_kind_and_missing_source_are_errors(tmp_path):
    (tmp_path / "x.csv").write_text("1,2,3\n")
    with pytest.raises(ValueError, match="unknown file kind"):
        read_source(tmp_path / "x.csv")
    with pytest.raises(ValueError, match="not found"):
        read_source(tmp_path / "nothing.dump")


def test_particles_outside_the_drum_are_counted():
    # 50 particles within r <= 0.05 m: a 0.04 m drum must refuse those beyond 0.04 m + r/2
    fr = _frames(T=1)
    r = np.hypot(fr.frames[0].position[:, 0], fr.frames[0].position[:, 1])
    expected = int(np.sum(r > 0.04 + 0.5 * fr.frames[0].radius.max()))
    assert expected > 0
    with pytest.raises(ValueError, match=f"^{expected} particle positions lie outside the drum radius"):
        prepare_frames(fr, DrumGeometry(0.04))
    with pytest.raises(ValueError, match="outside the drum length"):
        prepare_frames(fr, DrumGeometry(0.06, length_m=0.01))


def test_axis_x_maps_to_a_right_handed_drum_frame():
    # a drum along x: source (x, y, z) -> drum (-z, y, x); centre given as (z, y)
    f = make_frame(0.0, [1], [[0.3, 0.1, 0.2]], [[0.0, 0.0, 1.0]], 0.001)
    d = prepare_frames(ParticleFrames((f,)), DrumGeometry(1.0, center=(0.2, 0.0), axis="x", axial_center_m=0.0, length_m=1.0))
    np.testing.assert_allclose(d.frames[0].position, [[0.0, 0.1, 0.3]])
    np.testing.assert_allclose(d.frames[0].velocity, [[-1.0, 0.0, 0.0]])


VTK_WRITTEN = Path(__file__).resolve().parents[1] / "data" / "vtk_written"


@pytest.mark.parametrize("name", ["inline_zlib.vtp", "inline_raw.vtp", "inline_raw_uint64.vtp", "appended_raw.vtp",
                                  "appended_b64_zlib.vtp", "ascii.vtp", "appended_zlib.vtu"])
def test_files_written_by_vtk_itself_decode(name):
    # tests/data/vtk_written: 40 LIGGGHTS particles written by drumflow, read and rewritten by
    # VTK 9.7.2's vtkXMLPolyDataWriter / vtkXMLUnstructuredGridWriter in each data mode (VTK's
    # reader also read drumflow's .vtp/.vtu back bit-identically when they were made)
    ref = read_lammps_dump(VTK_WRITTEN / "reference.dump").frames[0]
    f = read_vtk_frame(VTK_WRITTEN / name)
    tol = dict(rtol=1e-10, atol=0) if name.startswith("ascii") else dict(rtol=0, atol=0)
    np.testing.assert_allclose(f.position, ref.position, **tol)
    np.testing.assert_allclose(f.velocity, ref.velocity, **tol)
    np.testing.assert_allclose(f.omega, ref.omega, **tol)
    np.testing.assert_array_equal(f.id, ref.id)
    np.testing.assert_array_equal(f.type, ref.type)
    assert f.time == pytest.approx(ref.time)
