"""The drum wall mesh written for mesh-wall codes (drumflow.run.stl)."""

import math

import meshio
import numpy as np
import pytest

from drumflow.run.stl import drum_wall_triangles, write_stl

R, L = 0.075, 0.010


def test_mantle_vertices_lie_on_the_circle_and_facet_middles_inside_by_the_sagitta():
    pts, tri = drum_wall_triangles(R, L, 256)
    assert tri.shape == (512, 3)
    np.testing.assert_allclose(np.hypot(pts[:, 0], pts[:, 1]), R, rtol=1e-14)
    # the middle of a side lies R cos(pi/n) from the axis: 5.6 um inside for 256 sides
    mid = 0.5 * (pts[tri[:, 0]] + pts[tri[:, 1]])
    bottom_sides = np.isclose(pts[tri[:, 0], 2], 0) & np.isclose(pts[tri[:, 1], 2], 0)
    sag = R - np.hypot(mid[bottom_sides, 0], mid[bottom_sides, 1])
    np.testing.assert_allclose(sag, R * (1 - math.cos(math.pi / 256)), rtol=1e-9)
    assert R * (1 - math.cos(math.pi / 256)) == pytest.approx(5.65e-6, rel=1e-3)


def test_closed_drum_area_is_the_polygon_prisms_surface():
    n = 64
    pts, tri = drum_wall_triangles(R, L, n, end_discs=("start", "end"))
    a, b, c = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()
    side = 2 * R * math.sin(math.pi / n)
    expected = n * side * L + 2 * (0.5 * n * R * R * math.sin(2 * math.pi / n))
    assert area == pytest.approx(expected, rel=1e-12)
    # every edge of a closed surface is shared by exactly two triangles
    edges = np.sort(np.vstack([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert set(counts.tolist()) == {2}


def test_an_end_disc_alone_keeps_only_its_own_points():
    pts, tri = drum_wall_triangles(R, L, 32, mantle=False, end_discs=("end",))
    assert tri.shape == (32, 3) and len(pts) == 33
    np.testing.assert_allclose(pts[:, 2], L)


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")  # meshio's reader sizing an ASCII file
def test_written_file_is_ascii_stl_that_reads_back(tmp_path):
    pts, tri = drum_wall_triangles(R, L, 16)
    path = write_stl(tmp_path / "mantle.stl", pts, tri)
    assert path.read_text().startswith("solid")
    back = meshio.read(path)
    assert back.cells_dict["triangle"].shape == (32, 3)
    np.testing.assert_allclose(np.sort(np.hypot(back.points[:, 0], back.points[:, 1])), R, rtol=1e-6)
    assert [p.name for p in tmp_path.iterdir()] == ["mantle.stl"]


def test_bad_arguments_name_the_value():
    with pytest.raises(ValueError, match="segments = 2"):
        drum_wall_triangles(R, L, 2)
    with pytest.raises(ValueError, match="middle"):
        drum_wall_triangles(R, L, 8, end_discs=("middle",))
