"""Slow physics checks on a rolling bed (run with -m slow): Froude similarity and the kinematic
mid-chord flux balance, measured by drumflow.measure on the DEM snapshots."""

from __future__ import annotations

import math

import pytest

from drumflow.case import build_case
from drumflow import api
from drumflow.case.dem import DemSettings

pytestmark = pytest.mark.slow

R, L, D = 0.025, 0.010, 0.002


RPM = 16.0  # Fr = 0.0072: rolling
REVOLUTIONS = 1.25  # measured over the second half (drumflow.models.dem.model measures t >= t_end / 2)


def rolling_bed(tmp_path, g=9.80665, rpm=RPM):
    case = build_case({
        "drum": {"radius_m": R, "length_m": L, "end_walls": "periodic"},
        "material": {"name": "glass", "particle_diameter_m": D, "youngs_modulus_pa": 5e6, "poisson_ratio": 0.3,
                     "restitution_coefficient": 0.6, "sliding_friction": 0.5, "wall_friction": 0.8,
                     "rolling_friction": 0.1},
        "operation": {"speed_rpm": rpm, "fill": 0.35, "gravity_m_s2": g},
        "output": {"directory": str(tmp_path), "figures": False},
    })
    duration = REVOLUTIONS * 60.0 / rpm  # the same number of revolutions for both gravities
    s = DemSettings(duration_s=duration, snapshot_interval_s=0.05, checkpoint_interval_s=duration, settle_max_time_s=0.5,
                    settle_kinetic_energy_ratio=1e-3, progress=False)
    return api.run(case.model_copy(update={"model": case.model.model_copy(update={"kind": "dem", "dem": s})})).metrics


def test_froude_similarity(tmp_path):
    """Halving g and scaling omega by 1/sqrt(2) keeps Fr = omega^2 R / g: the dynamic angle of repose
    must not change (within 2 deg, the frame-to-frame scatter of this small bed)."""
    base = rolling_bed(tmp_path / "g")
    half = rolling_bed(tmp_path / "g2", g=9.80665 / 2, rpm=RPM / math.sqrt(2))
    assert "angle_of_repose_deg" in base and "angle_of_repose_deg" in half
    print(f"dynamic angle: g {base['angle_of_repose_deg']:.2f} deg, g/2 {half['angle_of_repose_deg']:.2f} deg")
    assert 15 < base["angle_of_repose_deg"] < 45
    assert half["angle_of_repose_deg"] == pytest.approx(base["angle_of_repose_deg"], abs=2.0)
