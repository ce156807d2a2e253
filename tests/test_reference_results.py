"""The physics of the reference cases is unchanged by refactors: the default case's angle and
flowing depth stay within their hand-written pins, and each case of
``tests/reference/reference_cases.py`` run now equals what ``make_reference.py`` recorded (metrics to
1e-9 relative, the analytic pattern to 1e-12, the DEM drum's final particle arrays bit for bit with
one thread and a fixed seed)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "reference"))

from reference_cases import assert_metrics_equal, comparable_metrics, run_reference  # noqa: E402

from drumflow.models.analytic.scaling import table_i_entry  # noqa: E402

DATA = HERE / "data" / "reference"


#: physics pins, written by hand and never re-recorded: the default case (continuum, mu(I), glass in
#: 001's 75 mm drum at 10 rpm, 001's mesh l/R = 1/37.5, deterministic) rolls with 001's theta_m (the
#: largest local surface angle) of 33.66 deg, a mid-chord fit of 33.40 deg and a flowing depth of
#: 13.6 mm (001 Table I: 33.7 deg for glass at 10 rpm, one of the two dry rows the end-wall friction
#: in a gas is fitted on). A change that moves them further than the tolerance is a change of the physics and
#: says so where it changes these numbers.
#: 001 Table I, dry glass at 10 rpm (the default case's drum, fill and speed), measured theta_m [deg]
TABLE_I_GLASS_10RPM_DEG = table_i_entry("glass", "dry", 10.0).angle_of_repose_deg
PHYSICS_PINS = {"default_continuum": {"angle_of_repose_max_local_deg": (33.66, 0.3),
                                      "angle_of_repose_deg": (33.40, 0.3), "flowing_depth_m": (0.0136, 0.001)}}


def _expected(name):
    return json.loads((DATA / f"{name}.json").read_text())


@pytest.mark.parametrize("name, rtol", [("default_continuum", 1e-9), ("table1_steel_coarse", 1e-9),
                                        ("analytic_default", 1e-12)])
def test_reference_case_metrics_are_unchanged(name, rtol, tmp_path):
    metrics, _ = run_reference(name, tmp_path)
    for key, (value, tolerance) in PHYSICS_PINS.get(name, {}).items():
        assert abs(metrics[key] - value) <= tolerance, f"{name}: {key} = {metrics[key]} (pinned {value} +- {tolerance})"
    if name == "default_continuum":  # the default case is a Table I row (glass, 10 rpm, fill 0.25): 33.7 deg measured
        assert abs(metrics["angle_of_repose_max_local_deg"] - TABLE_I_GLASS_10RPM_DEG) <= 1.0
    assert_metrics_equal(comparable_metrics(metrics), _expected(name), rtol)


def test_dem_reference_drum_is_bit_identical(tmp_path):
    metrics, arrays = run_reference("dem_small", tmp_path)
    assert_metrics_equal(comparable_metrics(metrics), _expected("dem_small"), 1e-9)
    with np.load(DATA / "dem_small.npz") as ref:
        for key in ref.files:
            np.testing.assert_array_equal(arrays[key], ref[key], err_msg=key)
