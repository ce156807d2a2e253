"""The command line: the result folder of ``drumflow run``, the analytic commands, and one-line
errors with a non-zero exit status on bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from drumflow.cli import app

SPEC_KEYS = {"drumflow_version", "model", "regime", "froude", "froude_modified", "psi_omega",
             "angle_of_repose_deg", "flowing_depth_m", "surface_velocity_max_m_s", "zone_mass_fractions",
             "wall_time_s"}

runner = CliRunner()


def _full_result_folder(out):
    """The result folder's files (no half-written ones) and the SPEC keys; returns metrics.json."""
    names = {p.name for p in out.iterdir()}
    assert {"case.toml", "metrics.json", "fields.nc", "report.html", "log.txt", "figures"} <= names
    assert not [n for n in names if ".tmp-" in n]
    metrics = json.loads((out / "metrics.json").read_text())
    assert SPEC_KEYS <= set(metrics)
    return metrics


def test_run_default_case_is_the_continuum_drum_and_writes_the_full_result_folder(tmp_path):
    """`drumflow run` without a case: the continuum model on the 001 glass drum, on 001's mesh."""
    out = tmp_path / "res"
    result = runner.invoke(app, ["run", "--out", str(out)])
    assert result.exit_code == 0, result.output
    metrics = _full_result_folder(out)
    assert metrics["model"] == "continuum" and metrics["steady_state_reached"]
    assert metrics["froude"] == pytest.approx((10 * 2 * 3.141592653589793 / 60) ** 2 * 0.075 / 9.80665)
    assert 20.0 < metrics["angle_of_repose_deg"] < 45.0
    assert {"solid_fraction.png", "speed.png", "velocity_profile.png"} <= {p.name for p in (out / "figures").iterdir()}
    log = (out / "log.txt").read_text()
    assert "(1/37.5;" in log and "NOT 001's converged mesh" not in log


def test_run_analytic_case_writes_the_full_result_folder(tmp_path):
    case = tmp_path / "analytic.toml"
    case.write_text('[model]\nkind = "analytic"\n')
    out = tmp_path / "res"
    result = runner.invoke(app, ["run", str(case), "--out", str(out)])
    assert result.exit_code == 0, result.output
    metrics = _full_result_folder(out)
    assert metrics["model"] == "analytic"
    # the glass drum of 001 at 10 rpm, fill 0.25: Fr = omega^2 R / g
    assert metrics["froude"] == pytest.approx((10 * 2 * 3.141592653589793 / 60) ** 2 * 0.075 / 9.80665)
    fractions = metrics["zone_mass_fractions"]
    assert set(fractions) == {"quasi_solid", "free_fall", "sliding_layer"}
    assert sum(fractions.values()) == pytest.approx(1.0, abs=1e-9)
    assert {p.name for p in (out / "figures").iterdir()} == {"pattern.png", "regime_map.png"}
    report = (out / "report.html").read_text()
    assert "figures/pattern.png" in report and "angle_of_repose_deg" in report
    # the resolved case in the folder reads back and names the folder it was written to
    from drumflow.case import load_case

    assert load_case(out / "case.toml").output.directory == str(out)


def test_run_reads_a_case_file(tmp_path):
    case = tmp_path / "steel.toml"
    case.write_text('[material]\nname = "steel"\n[operation]\nspeed_rpm = 20\n[output]\nfigures = false\n')
    result = runner.invoke(app, ["run", str(case), "--out", str(tmp_path / "r")])
    assert result.exit_code == 0, result.output
    metrics = json.loads((tmp_path / "r" / "metrics.json").read_text())
    assert metrics["regime"] in {"rolling", "cascading"}
    assert not (tmp_path / "r" / "figures").exists()


def test_regime_json_has_the_promised_keys():
    result = runner.invoke(app, ["regime", "--radius", "0.075", "--rpm", "10", "--fill", "0.25",
                                 "--material", "glass", "--fluid", "water", "--json"])
    assert result.exit_code == 0, result.output
    answer = json.loads(result.output)
    assert {"regime", "transition", "froude", "froude_modified", "psi_omega", "critical_rpm"} <= set(answer)
    # submerged: Fr* = sqrt(rho_s Fr / (rho_s - rho_f)) > sqrt(Fr)
    assert answer["froude_modified"] > answer["psi_omega"]


def test_regime_table_and_figure(tmp_path):
    result = runner.invoke(app, ["regime", "--rpm", "5", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "regime" in result.output
    assert (tmp_path / "regime_map.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "regime.json").read_text())["regime"]


def test_pattern_with_given_inputs_writes_figure_and_metrics(tmp_path):
    result = runner.invoke(app, ["pattern", "--radius", "0.075", "--rpm", "10", "--fill", "0.3",
                                 "--material", "glass", "--alpha-l", "40",
                                 "--section", "0.05,0.01,32", "--section", "0.045,0.008,30",
                                 "--out", str(tmp_path), "--json"])
    assert result.exit_code == 0, result.output
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert (tmp_path / "pattern.png").exists()
    assert len(metrics["pattern"]["sections"]) == 2
    assert metrics["pattern"]["lifting_angle_deg"] == pytest.approx(40.0)


@pytest.mark.parametrize(
    "args, needle",
    [
        (["regime", "--fill", "1.5"], "operation.fill = 1.5"),
        (["regime", "--rpm", "-3"], "operation.speed_rpm = -3"),
        (["regime", "--material", "glas"], "did you mean 'glass'"),
        (["regime", "--radius", "0"], "drum.radius_m = 0"),
        (["pattern", "--section", "0.05,0.01"], "expected R03,H,ALPHA3"),
        (["run", "no-such-case.toml"], "not found"),
        (["regime", "--rpm", "inf"], "operation.speed_rpm = inf: input should be a finite number"),
        (["regime", "--rpm", "nan"], "operation.speed_rpm = nan: input should be a finite number"),
        (["regime", "--radius", "-inf"], "drum.radius_m = -inf"),
        (["regime", "--rpm", "fast"], "Invalid value for '--rpm'"),
        (["regime", "--no-such-option"], "No such option: --no-such-option"),
        (["sweep"], "Missing argument"),
        (["no-such-command"], "No such command 'no-such-command'"),
    ],
)
def test_bad_input_exits_non_zero_with_one_line(args, needle):
    proc = subprocess.run([sys.executable, "-m", "drumflow", *args], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("drumflow: error: ") and needle in lines[0], proc.stderr


def _one_error_line(result, code=2):
    """The CliRunner result failed with ``code`` and printed one line, no traceback."""
    assert result.exit_code == code, result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("drumflow: error: "), result.output
    assert "Traceback" not in result.output
    return lines[0]


@pytest.mark.parametrize("text, needle", [
    ('[operation]\nfill = "half"\n', "operation.fill = 'half': input should be a valid number"),
    ('[drum]\nradius_m = -0.1\n', "drum.radius_m = -0.1: input should be greater than 0"),
    ('[operation\nspeed_rpm = 10\n', "not valid TOML"),
    ('[model]\nkind = "dem"\n[operation]\nspeed_rpm = 900\n', "far past centrifuging"),
    ('[model]\nkind = "continuum"\n[operation]\nspeed_rpm = 300\n', "far past centrifuging"),
])
@pytest.mark.parametrize("command", ["run", "check"])
def test_a_bad_case_file_is_one_line_before_any_work(tmp_path, text, needle, command):
    case = tmp_path / "case.toml"
    case.write_text(text)
    out = tmp_path / "r"
    args = [command, str(case)] + (["--out", str(out)] if command == "run" else [])
    assert needle in _one_error_line(runner.invoke(app, args))
    assert not out.exists()  # refused before any work: no result folder


def test_a_speed_past_centrifuging_is_refused_for_dem_with_the_reason_and_classified_by_regime(tmp_path):
    case = tmp_path / "fast.toml"
    case.write_text('[model]\nkind = "dem"\n[operation]\nspeed_rpm = 900\n')
    line = _one_error_line(runner.invoke(app, ["run", str(case), "--out", str(tmp_path / "r")]))
    assert "Fr = omega^2 R / g = 67.9" in line and "2 times the critical speed" in line and "dem model" in line
    answer = runner.invoke(app, ["regime", "--case", str(case), "--json"])
    assert answer.exit_code == 0, answer.output
    assert json.loads(answer.output)["regime"] == "centrifuging"


def test_a_result_folder_that_cannot_be_written_is_one_line(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    line = _one_error_line(runner.invoke(app, ["regime", "--out", str(blocker / "sub")]))
    assert str(blocker) in line


def test_case_reference_in_readme_is_current():
    from pathlib import Path

    from drumflow.case.reference import readme_with_reference

    readme = Path(__file__).resolve().parents[1] / "README.md"
    text = readme.read_text(encoding="utf-8")
    assert readme_with_reference(text) == text, "run: python -m drumflow.case.reference README.md"


GUARD_CASE = (
    '[drum]\nradius_m = 0.02\nlength_m = 0.008\n[material]\nname = "glass"\nparticle_diameter_m = 0.002\n'
    'youngs_modulus_pa = 5e6\n[operation]\nspeed_rpm = 30\nfill = 0.2\n[model]\nkind = "dem"\n'
    '[model.dem]\ntime_step_s = {dt}\nduration_s = 0.05\nsettle_max_time_s = 0.05\nprogress = false\n'
    '[output]\nfigures = false\n'
)


def test_a_time_step_above_the_stable_limit_exits_2_with_one_line(tmp_path):
    """A DEM case with a time step of ~11 Rayleigh times is refused before any step, naming the limit."""
    case = tmp_path / "bad.toml"
    case.write_text(GUARD_CASE.format(dt=2e-3))
    result = runner.invoke(app, ["run", str(case), "--out", str(tmp_path / "r")])
    assert result.exit_code == 2, result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("drumflow: error:") and "stable limit" in lines[0]


def test_a_run_stopped_by_the_guard_exits_1_with_one_line(tmp_path, monkeypatch):
    """The guard's stop (here made to fire at the first check: an instability cannot be caused
    on purpose with a step the case accepts) reaches the CLI as one line and exit status 1."""
    from drumflow.models.dem import model as dem_model

    monkeypatch.setattr(dem_model, "instability", lambda *args: "runaway kinetic energy (test)")
    case = tmp_path / "run.toml"
    case.write_text(GUARD_CASE.format(dt=2e-5))
    result = runner.invoke(app, ["run", str(case), "--out", str(tmp_path / "r")])
    assert result.exit_code == 1, result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("drumflow: error:") and "runaway kinetic energy" in lines[0]
