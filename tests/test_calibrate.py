"""Calibration: known parameters recovered from targets the model itself made; runs and batch agree."""

from __future__ import annotations

import json

import pytest

from drumflow.models.analytic.batch import evaluate_batch
from drumflow.case import CaseError, build_case
from drumflow.sweep.calibrate import calibrate

TRUE = {"material.mu_d": 0.71, "material.inertial_number_i0": 0.42}
SPEEDS = (5.0, 10.0, 20.0)


def synthetic_targets():
    """Angles and depths of the analytic model at the TRUE parameters, at three speeds."""
    cases = [build_case({"material": {"mu_d": TRUE["material.mu_d"], "inertial_number_i0": TRUE["material.inertial_number_i0"]},
                         "operation": {"speed_rpm": rpm}}) for rpm in SPEEDS]
    targets = []
    for rpm, metrics in zip(SPEEDS, evaluate_batch(cases)):
        targets.append({"metric": "angle_of_repose_deg", "value": metrics["angle_of_repose_deg"], "sigma": 0.5,
                        "set": {"operation.speed_rpm": rpm}})
        targets.append({"metric": "flowing_depth_m", "value": metrics["flowing_depth_m"], "sigma": 5e-4,
                        "set": {"operation.speed_rpm": rpm}})
    return targets


def spec(**extra):
    return {
        "base": {"model": {"kind": "analytic"}},
        "parameter": [{"field": "material.mu_d", "lower": 0.45, "upper": 0.95},
                      {"field": "material.inertial_number_i0", "lower": 0.1, "upper": 1.0}],
        "target": synthetic_targets(),
        **extra,
    }


def test_calibration_recovers_the_parameters_that_made_its_targets(tmp_path):
    result = calibrate(spec(optimiser={"population": 15, "max_generations": 200, "seed": 1}), tmp_path)
    # tolerance: 0.2 % of each parameter (the targets are exact, so chi^2 -> 0 at the truth)
    for field, true in TRUE.items():
        assert result.parameters[field] == pytest.approx(true, rel=2e-3), field
    assert result.misfit < 1e-3
    # the angle depends on mu_d (theta_ave) and not on I0; the depth on both
    norm = result.sensitivity_normalised
    assert abs(norm["material.inertial_number_i0"]["angle_of_repose_deg (speed_rpm=10.0)"]) < 1e-9
    assert abs(norm["material.mu_d"]["angle_of_repose_deg (speed_rpm=10.0)"]) > 1.0
    assert abs(norm["material.inertial_number_i0"]["flowing_depth_m (speed_rpm=10.0)"]) > 1.0
    saved = json.loads((tmp_path / "calibration.json").read_text())
    assert saved["parameters"] == result.parameters
    assert build_case(__import__("tomllib").loads((tmp_path / "calibrated_case.toml").read_text())).material.mu_d == \
        pytest.approx(result.parameters["material.mu_d"])
    assert (tmp_path / "figures" / "targets.png").is_file()


def test_an_absolute_tolerance_stops_the_search_once_the_population_agrees_to_it(tmp_path):
    """The same synthetic search with a tight relative tolerance: with absolute_tolerance 0 it runs
    to max_generations unconverged; with an absolute chi^2 spread of 1 it stops earlier, converged,
    at chi^2 within a few units of the truth's 0."""
    tight = {"population": 6, "max_generations": 12, "seed": 2, "tolerance": 1e-12}
    free = calibrate(spec(optimiser=tight), tmp_path / "free")
    stopped = calibrate(spec(optimiser={**tight, "absolute_tolerance": 1.0}), tmp_path / "stopped")
    assert not free.converged and free.generations == 12
    assert stopped.converged and stopped.generations < free.generations
    assert stopped.misfit < 5.0


def test_a_measure_result_folder_can_be_the_target(tmp_path):
    folder = tmp_path / "photo"
    folder.mkdir()
    (folder / "metrics.json").write_text(json.dumps({"model": "measured", "angle_of_repose_deg": 33.7}))
    data = {"base": {}, "parameter": [{"field": "material.mu_d", "lower": 0.45, "upper": 0.95}],
            "target": [{"measured": "photo", "metrics": ["angle_of_repose_deg"], "sigma": 1.0,
                        "set": {"operation.speed_rpm": 10}}],
            "optimiser": {"population": 8, "max_generations": 60}}
    result = calibrate(data, tmp_path / "out", directory=tmp_path)
    assert result.targets[0]["model"] == pytest.approx(33.7, abs=0.01)


def test_runs_on_dask_give_the_same_search_as_the_batch(tmp_path):
    small = spec(optimiser={"population": 4, "max_generations": 2, "seed": 5})
    small["parameter"] = small["parameter"][:1]
    small["target"] = small["target"][:2]
    batch = calibrate({**small, "execution": {"mode": "batch"}}, tmp_path / "batch")
    runs = calibrate({**small, "execution": {"mode": "runs"}}, tmp_path / "runs", workers=2)
    assert runs.parameters == pytest.approx(batch.parameters, rel=1e-12)
    assert runs.evaluations == batch.evaluations
    assert len(list((tmp_path / "runs" / "evaluations").glob("*/metrics.json"))) == runs.evaluations


@pytest.mark.parametrize("mutate, needle", [
    (lambda d: d["parameter"].__setitem__(0, {"field": "material.mu_d", "lower": 0.9, "upper": 0.5}), "must exceed lower"),
    (lambda d: d["parameter"].__setitem__(0, {"field": "material.mu_x", "lower": 0.5, "upper": 0.9}), "unknown key"),
    (lambda d: d["target"].__setitem__(0, {"metric": "angle_of_repose_deg"}), "either metric and value"),
])
def test_invalid_calibration_stops_before_any_work(tmp_path, mutate, needle):
    data = spec()
    mutate(data)
    with pytest.raises(CaseError, match=needle):
        calibrate(data, tmp_path)
