"""Kinematic mass balance through the centre line of a steady rolling bed
(:mod:`drumflow.models.dem.kinematics`; derivation in docs/models/dem.md, DEM kinematics).

Analytic answers: Q_down = Q_up (steady state, no accumulation on either side of the line);
Q_up = int phi omega_b r dr over the passive column (solid-body rotation); in the thin-layer,
uniform-packing, no-slip limit both equal phi_b omega L^2 / 2."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from drumflow.case import build_case
from drumflow.case.dem import DemSettings
from drumflow.core.files import RunLog
from drumflow.core.frames import DrumGeometry, ParticleFrames
from drumflow.measure.measure import analyse_particles
from drumflow.models.dem.kinematics import CentreLineFlux, centre_line_flux
from drumflow.run.driver import run_model
from drumflow.run.snapshots import load_particle_snapshots


def run_dem(case, log, settings):
    """The DEM model on ``case`` with ``settings``, through the run loop."""
    return run_model(case, log, settings, kind="dem")


def measure_result_folder(directory, radius_m: float, omega_rad_s: float, length_m: float,
                          t_from: float = 0.0, **kw) -> CentreLineFlux:
    """:func:`centre_line_flux` of the snapshots of a DEM result folder with time >= ``t_from``, the
    surface line from :mod:`drumflow.measure` on the same snapshots."""
    frames = load_particle_snapshots(Path(directory) / "particles")
    keep = tuple(f for f in frames.frames if f.time >= t_from)
    meas = analyse_particles(ParticleFrames(keep, source_kind="drumflow"),
                             DrumGeometry(radius_m=radius_m, length_m=length_m, omega_rad_s=omega_rad_s), tags=False)
    if meas.surface is None:
        raise ValueError("no free surface measured in the snapshots")
    snaps = []
    for p in sorted((Path(directory) / "particles").glob("snapshot_*.npz")):
        with np.load(p) as z:
            if float(z["time"]) >= t_from:
                snaps.append((np.array(z["position"]), np.array(z["velocity"]), np.array(z["radius"])))
    return centre_line_flux(snaps, meas.surface.chord, radius_m, omega_rad_s, length_m, **kw)


class _Chord:
    """A horizontal surface line y = y0 (slope 0, a ChordFit look-alike)."""

    def __init__(self, y0, R):
        self.slope, self.intercept = 0.0, y0
        self.direction = np.array([1.0, 0.0])
        self.downhill = np.array([1.0, 0.0])
        self.inward_normal = np.array([0.0, -1.0])
        self.centre_distance_m = -y0


def test_flux_of_a_rigidly_rotating_packed_column():
    """A lattice of spheres below y = 0 turning rigidly at omega (u = omega (-y, x)): the flux
    through the centre line (x = 0, y from 0 to -R) is phi omega R^2 / 2 uphill (downhill u_t =
    -omega y ... here +x is 'downhill', u_x = -omega y > 0), and no sign change."""
    R, a, omega, Lz = 0.03, 0.0005, 2.0, 0.004
    g = np.arange(-40, 41) * 2 * a
    X, Y, Z = np.meshgrid(g, g, np.arange(4) * 2 * a + a, indexing="ij")
    pos = np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
    pos = pos[(pos[:, 1] < 0) & (np.hypot(pos[:, 0], pos[:, 1]) < R - a)]
    vel = np.stack([-omega * pos[:, 1], omega * pos[:, 0], 0 * pos[:, 0]], 1)
    rad = np.full(len(pos), a)
    res = centre_line_flux([(pos, vel, rad)], _Chord(0.0, R), R, omega, Lz, band_m=3 * 2 * a)
    phi = math.pi / 6  # simple cubic
    assert res.flux_down_m2_s == pytest.approx(0.5 * phi * omega * (R - a) ** 2, rel=0.03)
    assert res.flux_up_m2_s == pytest.approx(0.0, abs=1e-12)


@pytest.mark.slow
def test_centre_line_mass_balance_of_a_rolling_bed(tmp_path):
    """A periodic half-full rolling bed, R/d = 15, 10 rpm (Fr = 0.0034), 4 s (the steady part:
    t >= 1 s, 61 snapshots; with 2.5 s and 31 snapshots down/up was 0.96, sampling noise).
    Measured (this machine, 2026-12-14): down/up = 0.986, up / column solid body = 0.967, but
    down / (phi_b omega L^2 / 2) = 0.877: the thin-layer formula is 12 % high here because of the
    layer depth (R^2 - r_0^2 = 0.965 L^2), the loose wall layer (column mean phi below phi_b) and
    wall slip (omega_b = 0.965 omega); see docs/models/dem.md (DEM, kinematics)."""
    R, Lz, d, rpm = 0.03, 0.008, 0.002, 10.0
    case = build_case({
        "drum": {"radius_m": R, "length_m": Lz, "end_walls": "periodic"},
        "material": {"name": "glass", "particle_diameter_m": d, "youngs_modulus_pa": 5e6, "poisson_ratio": 0.3,
                     "restitution_coefficient": 0.5, "sliding_friction": 0.5, "wall_friction": 0.8,
                     "rolling_friction": 0.1},
        "operation": {"speed_rpm": rpm, "fill": 0.5},
        "output": {"directory": str(tmp_path), "figures": False},
    })
    s = DemSettings(duration_s=4.0, snapshot_interval_s=0.05, checkpoint_interval_s=10.0, settle_max_time_s=0.5,
                    settle_kinetic_energy_ratio=1e-3, progress=False)
    run_dem(case, RunLog(), s)
    omega = rpm * math.pi / 30
    res = measure_result_folder(tmp_path, R, omega, Lz, t_from=1.0)
    summ = res.summary()
    print({k: round(float(v), 4) for k, v in summ.items()})
    assert res.flux_down_m2_s == pytest.approx(res.flux_up_m2_s, rel=0.05)
    assert res.flux_up_m2_s == pytest.approx(res.column_solid_body_m2_s, rel=0.05)
    # the thin-layer answer, corrected for the three measured effects, within 5 %
    factors = (res.solid_body_m2_s / res.thin_layer_m2_s) * summ["omega_bed_over_omega"]
    col_phi = res.column_solid_body_m2_s / (res.solid_body_m2_s * summ["omega_bed_over_omega"])
    assert res.flux_down_m2_s == pytest.approx(res.thin_layer_m2_s * factors * col_phi, rel=0.05)
    assert 0.8 < summ["down_over_thin_layer"] < 1.0
