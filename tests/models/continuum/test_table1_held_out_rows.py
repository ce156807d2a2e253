"""Two rows of 001 Table I that no calibration was fitted on, at the case defaults on 001's mesh
(l/R = 1/37.5): the model's theta_m (001's definition, the largest local surface angle) lands within
1 deg of what 001 measured. ``validation/continuum_table1/`` runs all 18 rows; these two are its
guard in the default test run: one material, neither fitted, in both fluids at 10 rpm -- steel, the
densest grain, dry (the gas value of the end walls' friction, fitted on glass) and submerged (the
liquid value, fitted on glass at 5 rpm, with the fluid's drag at twice that speed). The validation
gives -0.08 and -0.72 deg. Each run is 20-30 s on one core."""

from __future__ import annotations

import pytest

from drumflow import api
from drumflow.case import build_case
from drumflow.case.calibration import FITTED_ROWS
from drumflow.models.analytic.scaling import table_i_entry

#: (material, condition, rpm) of the two held-out rows
HELD_OUT_ROWS = (("steel", "dry", 10.0), ("steel", "submerged", 10.0))


@pytest.mark.parametrize("material, condition, rpm", HELD_OUT_ROWS)
def test_a_held_out_table_i_row_lands_within_one_degree_of_001(material, condition, rpm, tmp_path):
    assert (material, condition, rpm) not in FITTED_ROWS
    row = table_i_entry(material, condition, rpm)
    case = build_case({
        "material": {"name": material}, "fluid": {"name": row.fluid},
        "operation": {"speed_rpm": rpm, "fill": 0.25},
        "model": {"kind": "continuum", "continuum": {"duration_s": 4.0, "stop_at_steady": True,
                                                     "steady_settle_s": 0.5, "progress": False}},
        "output": {"directory": str(tmp_path / "res"), "figures": False},
    })
    metrics = api.run(case).metrics
    assert metrics["steady_state_reached"]
    assert abs(metrics["angle_of_repose_max_local_deg"] - row.angle_of_repose_deg) <= 1.0, \
        metrics["angle_of_repose_max_local_deg"]
