"""Kinematic mass balance of a steady rolling bed in the continuum model (issue 4).

In steady rolling the passive bed turns with the no-slip wall as a rigid body, so the solid volume
it carries up through the line normal to the free surface through the drum centre, from the
zero-velocity depth ``r0`` (distance from the axis) to the wall, is ``phi_p omega (R^2 - r0^2) / 2``;
in steady state the flowing layer carries the same volume down. Per unit bulk volume (weights
``phi / phi_b``) the down-slope flux must equal

    Q = (phi_p / phi_b) omega (R^2 - r0^2) / 2   ->   omega L^2 / 2   for a thin layer,

``L`` the half chord (``R^2 - r0^2 = L^2 - 2 c delta0 - delta0^2``, ``c`` the chord's distance from
the axis, ``delta0`` the depth of the zero-velocity point). At half fill ``c = 0`` and the
correction is ``delta0^2 / L^2`` alone: about 6.5 % for this drum's 19 mm layer at 10 rpm, so the
test checks the exact form (measured on l/R = 1/20: down / Q = 1.01, down / (omega L^2/2) = 0.946;
l/R = 1/15 resolves the layer too coarsely: 1.05).
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from drumflow import api
from drumflow.measure.coarse_grain import bulk_solid_fraction
from drumflow.measure.continuum import continuum_fields
from drumflow.core.frames import DrumGeometry
from drumflow.measure.layer import measure_layer
from drumflow.measure.surface import measure_surface
from drumflow.case import build_case

R = 0.075


def _steady_run(tmp_path, rpm: float):
    case = build_case({
        "operation": {"fill": 0.5, "speed_rpm": rpm},
        "model": {"kind": "continuum", "continuum": {
            "cell_size_over_radius": 1.0 / 20.0, "duration_s": 4.0, "stop_at_steady": True,
            "steady_settle_s": 0.5, "progress": False}},
        "output": {"directory": str(tmp_path / f"rpm{rpm:g}"), "figures": False},
    })
    out = api.run(case)
    assert out.metrics["steady_state_reached"]
    return case, out


def _centre_line_fluxes(directory, t0: float, omega: float):
    """(down flux, expected passive flux, omega L^2/2, delta0) on the centre normal line of the
    steady part of the run's fields.nc (lab frame)."""
    with xr.open_dataset(directory / "fields.nc") as ds:
        ds = ds.sel(time=ds.time >= t0 - 1e-9)[["phi_s", "u_s", "v_s"]].load()
    dilute = ds["phi_s"] < 1e-3   # as the runner's own measurement: no velocity in dilute cells
    ds["u_s"] = ds["u_s"].where(~dilute)
    ds["v_s"] = ds["v_s"].where(~dilute)
    geo = DrumGeometry(radius_m=R, omega_rad_s=omega, length_m=0.03)
    f = continuum_fields(ds, geo, 0.002)
    phi_b = bulk_solid_fraction(f.solid_fraction)
    surf = measure_surface(f.solid_fraction, f.frame_solid_fraction, f.grid.centers, R, phi_b, 0.002)
    lay = measure_layer(f, surf.chord, omega, phi_b)
    c = lay.centre
    z, phi, u = c.depth, np.nan_to_num(c.phi), np.nan_to_num(c.u_t)
    dz = z[1] - z[0]
    down = float(np.sum(np.clip(phi / phi_b * u, 0, None)) * dz)   # the smeared surface included
    below = z > c.surface_depth
    # lab-frame zero-velocity depth: the first sign change of u below the surface
    k = int(np.nonzero(below & (u > 0))[0][0])
    while u[k + 1] > 0:
        k += 1
    z0 = z[k] + (z[k + 1] - z[k]) * u[k] / (u[k] - u[k + 1])
    n_in = np.asarray(surf.chord.inward_normal)
    p0 = np.asarray(surf.chord.mid)
    r0 = float(np.hypot(*(p0 + z0 * n_in)))
    passive = (z > z0) & np.isfinite(c.phi)
    phi_p = float(np.mean(c.phi[passive]))
    expected = phi_p / phi_b * omega * (R * R - r0 * r0) / 2
    L = surf.chord.half_chord_m
    return down, expected, 0.5 * omega * L * L, z0 - c.surface_depth


def test_down_slope_flux_equals_the_rigid_passive_bed_flux(tmp_path):
    """10 rpm, half fill: down-slope flux = (phi_p/phi_b) omega (R^2 - r0^2)/2 within 5 %."""
    case, out = _steady_run(tmp_path, 10.0)
    down, expected, thin, delta0 = _centre_line_fluxes(out.directory, out.metrics["averaged_from_s"],
                                                       case.operation.omega_rad_s)
    assert 0.005 < delta0 < 0.04
    assert down == pytest.approx(expected, rel=0.05)
    # the thin-layer value exceeds it by the layer-depth correction L^2 / (R^2 - r0^2)
    assert thin / expected == pytest.approx(1.0 / (1.0 - (delta0 / R) ** 2), rel=0.02)
