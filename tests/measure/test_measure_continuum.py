"""Continuum fields measured on the particle definitions: the coarse-grained fields of a synthetic
bed, handed over as an xarray dataset (as a continuum model writes them), give the same angle
(0.3 deg) and depth (one diameter); the grid mixing index on volume fractions is 0 for segregated
and 1 for uniformly mixed phases (Rose likewise); K of a pore pressure built as K0 times the
scale of 001 eq 16 is recovered as K0."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from drumflow.measure.continuum import analyse_fields, grid_mixing_index, pore_pressure_curve
from drumflow.core.frames import DrumGeometry
from drumflow.measure.measure import analyse_particles, measure
from drumflow.measure.synthetic import synthetic_bed
from drumflow import api
from drumflow.case import build_case

R = 0.075


def _dataset(angle=33.0, depth=0.01):
    geom = DrumGeometry(R, length_m=0.03, omega_rad_s=1.0)
    m = analyse_particles(synthetic_bed(R, 0.03, 0.3, angle, 0.002, 1.0, depth, 0.3, n_frames=3, seed=4), geom)
    f = m.fields
    c = f.grid.centers
    ds = xr.Dataset({"phi_s": (("x", "y"), f.solid_fraction),
                     "u_s_x": (("x", "y"), np.nan_to_num(f.velocity[0])),
                     "u_s_y": (("x", "y"), np.nan_to_num(f.velocity[1]))}, coords={"x": c, "y": c})
    return ds, geom, m


def test_continuum_fields_measure_like_particles(tmp_path):
    ds, geom, pm = _dataset()
    m = analyse_fields(ds, geom, particle_diameter_m=0.002)
    assert m["source_kind"] == "continuum"
    assert abs(m["angle_of_repose_deg"] - 33.0) < 0.3
    assert abs(m["flowing_depth_m"] - 0.01) < 0.002
    assert m["regime"] == "rolling"
    assert m["zone_mass_fractions"]["sliding_layer"] == pytest.approx(pm.metrics["zone_mass_fractions"]["sliding_layer"], abs=0.05)
    # through measure() from a file
    ds.to_netcdf(tmp_path / "fields.nc")
    m2 = api.measure(tmp_path / "fields.nc", out=tmp_path / "o", geometry=geom)
    assert m2["angle_of_repose_deg"] == pytest.approx(m["angle_of_repose_deg"])
    with pytest.raises(ValueError, match="need the drum"):
        measure(tmp_path / "fields.nc")
    with pytest.raises(ValueError, match="no phi variable"):
        analyse_fields(ds.rename({"phi_s": "density"}), geom)


def test_grid_mixing_index_segregated_and_mixed():
    x = np.linspace(-1, 1, 60)
    X, _ = np.meshgrid(x, x, indexing="ij")
    seg = grid_mixing_index(np.where(X < 0, 0.6, 0.0), np.where(X < 0, 0.0, 0.6))
    mix = grid_mixing_index(np.full_like(X, 0.3), np.full_like(X, 0.3))
    assert seg["lacey"] == pytest.approx(0.0) and seg["rose"] == pytest.approx(0.0)
    assert mix["lacey"] == pytest.approx(1.0) and mix["rose"] == pytest.approx(1.0)
    # half-way: c = 0.75 / 0.25 in the two halves, P = 1/2: s^2 = 1/16, s0^2 = 1/4 -> Lacey 3/4, Rose 1/2
    half = grid_mixing_index(np.where(X < 0, 0.45, 0.15), np.where(X < 0, 0.15, 0.45))
    assert half["lacey"] == pytest.approx(0.75) and half["rose"] == pytest.approx(0.5)


def test_pore_pressure_number_against_solid_fraction():
    case = build_case({"material": {"name": "glass"}, "fluid": {"name": "water"}})
    from drumflow.core import numbers

    omega = case.operation.omega_rad_s
    m, fl = case.material, case.fluid
    scale = float(numbers.pore_pressure_number(1.0, omega, case.drum.radius_m, m.particle_diameter_m,
                                               m.particle_density_kg_m3, fl.density_kg_m3, fl.viscosity_pa_s))
    phi = np.linspace(0.0, 0.6, 400).reshape(20, 20)
    k_true = phi**2 / (1 - phi) ** 3  # the Kozeny-Carman shape of 001 Fig. 8
    centres, K = pore_pressure_curve(phi, k_true / scale, case, omega, bin_width=0.01)
    np.testing.assert_allclose(K, centres**2 / (1 - centres) ** 3, rtol=0.08)
