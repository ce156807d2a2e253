"""Kinetic theory's start-up factor on seed 004's drum (issue 4; docs/models/continuum.md, "Start-up factor").

004's soybean drum (D = 215 mm, fill 18.81 %, 6.2 mm beans, e = 0.85, 1.45 rad/s, no end walls,
packing limit 0.6, the JJ frictional pressure from phi = 0.59, Theta transported), l/R = 1/15,
from rest. Started at the acoustic factor 6 the dense bed bursts under the turning wall and then
slumps in cycles (measured: 30.8 deg with a frame std of 31 deg over 4 s); with the default start-up
(factor 4 for the first 0.5 s, then 6) it rolls steadily at 42.8 deg, as at factor 4 throughout
(42.9 deg).
"""

from __future__ import annotations

import math

import pytest

from drumflow import api
from drumflow.case import build_case



def _run(tmp_path, name, **over):
    cont = {"solid_stress": "kinetic_theory", "frictional": "schaeffer", "granular_temperature": "transport",
            "wall": "no_slip", "end_walls": "none", "packing_limit": 0.6, "phi_min_friction": 0.59,
            "restitution_coefficient": 0.85, "cell_size_over_radius": 1 / 15, "duration_s": 4.0,
            "stop_at_steady": True, "steady_settle_s": 1.0, "progress": False, **over}
    case = build_case({"drum": {"radius_m": 0.1075}, "material": {"name": "soybean"},
                       "operation": {"speed_rpm": 1.45 * 60 / (2 * math.pi), "fill": 0.1881},
                       "model": {"kind": "continuum", "continuum": cont},
                       "output": {"directory": str(tmp_path / name), "figures": False}})
    return api.run(case).metrics


def test_004s_bed_rolls_at_factor_6_after_the_start_up_and_slumps_without_it(tmp_path):
    rolled = _run(tmp_path, "start_up")
    assert rolled["steady_state_reached"]
    assert rolled["angle_of_repose_deg"] == pytest.approx(42.85, abs=0.5)
    assert rolled["angle_of_repose_frame_std_deg"] < 0.5
    burst = _run(tmp_path, "no_start_up", numerics={"acoustic_courant_start_up": 6.0})
    assert burst["angle_of_repose_frame_std_deg"] > 5.0 or burst["angle_of_repose_deg"] < 35.0
