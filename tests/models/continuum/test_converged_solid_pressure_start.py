"""The implicit solid pressure iterated to its tolerance starts seed 004's drum at its running
time step (docs/models/continuum.md, "Implicit solid pressure").

004's soybean drum (D = 215 mm, fill 18.81 %, 6.2 mm beans, e = 0.85, 1.45 rad/s, no end walls,
packing limit 0.6, the JJ frictional pressure from phi = 0.59, Theta transported), l/R = 1/15,
from rest at the acoustic factor 6 of kinetic theory. With the pressure solved to the default
tolerance the bed rolls steadily (measured: 42.83 deg, frame std 0.15 deg; 42.85 deg when it was
started at factor 4 for its first 0.5 s with two solves a step); with one (linearised) solve a
step the dense bed bursts under the turning wall and slumps in cycles.
"""

from __future__ import annotations

import math

import pytest

from drumflow import api
from drumflow.case import build_case
from drumflow.core.result import RunStopped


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


def test_004s_bed_rolls_from_rest_at_factor_6_with_the_converged_pressure_and_slumps_with_one_solve(tmp_path):
    rolled = _run(tmp_path, "converged")
    assert rolled["steady_state_reached"]
    assert rolled["angle_of_repose_deg"] == pytest.approx(42.83, abs=0.5)
    assert rolled["angle_of_repose_frame_std_deg"] < 0.5
    assert rolled["solid_pressure_solves_per_step"] > 1.5
    burst = _run(tmp_path, "one_solve", numerics={"implicit_pressure_iterations": 1})
    assert burst["angle_of_repose_frame_std_deg"] > 5.0 or burst["angle_of_repose_deg"] < 35.0


def test_001s_20_rpm_start_that_bursts_with_one_solve_runs_with_the_converged_pressure(tmp_path):
    """001's drum (dry glass, 20 rpm, l/R = 1/37.5) from rest with the end-wall friction at 0.3219,
    a point `drumflow calibrate` once probed. With one linearised solve of the implicit pressure a
    step the start bursts (measured: solid speed 47.5 m/s at t = 0.028 s, above the guard's bound of
    18.7 m/s, next to a sliver cut cell packed to phi = 0.632); solved to the tolerance it runs
    (measured: steady at 38.00 deg). The one-solve burst depends on the step sequence: with outputs
    every 0.02 s instead of 0.1 s (steps shortened to land on them) that start runs through, so the
    converged start is the claim and the burst the evidence that this start is a hard one."""
    def start(name, **numerics):
        case = build_case({"material": {"name": "glass"}, "operation": {"speed_rpm": 20.0, "fill": 0.25},
                           "model": {"kind": "continuum", "continuum": {
                               "cell_size_over_radius": 1 / 37.5, "end_wall_friction": 0.3219, "duration_s": 0.1,
                               "output_interval_s": 0.1,
                               "progress": False, "numerics": numerics}},
                           "output": {"directory": str(tmp_path / name), "figures": False}})
        return api.run(case).metrics

    assert start("converged")["simulated_time_s"] == pytest.approx(0.1)
    with pytest.raises(RunStopped, match="solid speed"):
        start("one_solve", implicit_pressure_iterations=1)
