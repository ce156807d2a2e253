"""The calibrations of the continuum model are declared once (drumflow.case.calibration): the case
schema's defaults are those values, the docs page lists each one, and the fitted rows are real 001
Table I rows that the validation holds out from its prediction errors."""

from __future__ import annotations

from pathlib import Path

from drumflow.case.calibration import CALIBRATIONS, FITTED_ROWS, calibrated
from drumflow.case.continuum import ContinuumNumerics, ContinuumSettings
from drumflow.models.analytic.scaling import CHEN2024_TABLE_I

DOCS = Path(__file__).resolve().parents[1] / "docs" / "models" / "continuum-calibration.md"


def _schema_default(key: str):
    parts = key.split(".")
    assert parts[:2] == ["model", "continuum"], key
    if parts[2] == "numerics":
        return ContinuumNumerics().model_dump()[parts[3]]
    settings = ContinuumSettings()
    value = getattr(settings, parts[2])
    if parts[2] == "dilatancy_phi_c" and value is None:  # None: phi_c = phi_max_eq11
        return settings.phi_max_eq11
    return value


def test_every_calibrated_default_of_the_schema_is_its_declared_value():
    assert len({c.key for c in CALIBRATIONS}) == len(CALIBRATIONS)
    for c in CALIBRATIONS:
        assert _schema_default(c.key) == calibrated(c.key) == c.value, c.key


def test_the_calibration_page_lists_every_declared_key_with_its_value():
    text = DOCS.read_text(encoding="utf-8")
    for c in CALIBRATIONS:
        assert f"`{c.key}`" in text, c.key
        assert f"| {c.value:g} |" in text, (c.key, c.value)


def test_fitted_rows_are_at_most_three_rows_of_001_table_i():
    table = {(e.material, e.condition, e.rotation_speed_rpm) for e in CHEN2024_TABLE_I}
    assert 1 <= len(FITTED_ROWS) <= 3
    assert set(FITTED_ROWS) <= table
