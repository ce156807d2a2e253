"""Cut-cell drum grid and periodic strip (drumflow.models.continuum.grid): exact circle geometry."""

import math

import numpy as np
import pytest

from drumflow.models.continuum.grid import drum_grid, strip_grid

R = 0.075


@pytest.mark.parametrize("l", [1 / 5, 1 / 15, 1 / 37.5])
def test_drum_area_is_the_disc_to_round_off(l):
    g = drum_grid(R, l)
    assert g.volume.sum() == pytest.approx(math.pi * R * R, rel=1e-13)
    # first moments vanish by symmetry (exact centroids)
    assert abs((g.volume * g.cx).sum()) < 1e-16 and abs((g.volume * g.cy).sum()) < 1e-16


def test_default_mesh_is_001s_converged_mesh():
    g = drum_grid(R)  # l/R = 1/37.5 -> 75 cells across the diameter
    assert g.h == pytest.approx(2 * R / 75)
    assert 4400 < g.n_active < 4700


def test_geometric_conservation_in_every_cut_cell():
    """sum_faces a h n + A_w n_w = 0: a uniform pressure exerts no force on any cell."""
    g = drum_grid(R, 1 / 15)
    assert g.closure_residual() < 1e-12
    # the wall is the circle: its length is 2 pi R up to the chord error O(h^2)
    assert g.wall_area.sum() == pytest.approx(2 * math.pi * R, rel=2e-3)
    # wall normals point outwards (away from the axis)
    m = g.wall_area > 0
    assert np.all(g.wall_nx[m] * g.cx[m] + g.wall_ny[m] * g.cy[m] > 0)


def test_apertures_are_exact_chords():
    """x-face at x_f spanning [ya, yb]: wet length |[-w, w] cap [ya, yb]|, w = sqrt(R^2 - x_f^2),
    on every face between two kept cells (faces of dropped slivers, alpha < 1e-6, are closed)."""
    g = drum_grid(R, 1 / 10)
    n_cut = 0
    for j in range(g.ny):
        for i in range(1, g.nx):
            if not (g.alpha[j, i] > 0 and g.alpha[j, i - 1] > 0):
                assert g.ax[j, i] == 0.0
                continue
            xf = g.x0 + i * g.h
            ya, yb = g.y0 + j * g.h, g.y0 + (j + 1) * g.h
            w = math.sqrt(max(R * R - xf * xf, 0.0))
            wet = max(0.0, min(yb, w) - max(ya, -w))
            assert g.ax[j, i] == pytest.approx(wet / g.h, abs=1e-14)
            n_cut += 0.0 < wet < g.h
    assert n_cut > 20


def test_cut_cell_fraction_and_centroid_against_fine_sampling():
    g = drum_grid(R, 1 / 10)
    js, is_ = np.nonzero((g.alpha > 0.05) & (g.alpha < 0.95))
    n = 400
    s = (np.arange(n) + 0.5) / n
    for j, i in list(zip(js, is_))[:6]:
        X, Y = np.meshgrid(g.x0 + (i + s) * g.h, g.y0 + (j + s) * g.h)
        inside = X**2 + Y**2 <= R * R
        assert inside.mean() == pytest.approx(g.alpha[j, i], abs=3e-3)
        assert X[inside].mean() == pytest.approx(g.cx[j, i], abs=2e-3 * g.h)
        assert Y[inside].mean() == pytest.approx(g.cy[j, i], abs=2e-3 * g.h)


def test_strip_grid_periodic_in_x_walls_in_y():
    g = strip_grid(4, 6, 0.01, top="free_slip")
    assert g.ax.min() == 1.0  # every x-face open (periodic wrap included)
    assert np.all(g.ay[0] == 0.0) and np.all(g.ay[1:] == 1.0)  # y wrap closed
    assert np.all(g.wall_ny[0] == -1) and np.all(g.wall_ny[-1] == 1)
    assert np.all(g.wall_noslip[0] == 1) and np.all(g.wall_noslip[-1] == 0)
    assert g.closure_residual() < 1e-15
    with pytest.raises(ValueError):
        strip_grid(4, 6, 0.01, top="sticky")
