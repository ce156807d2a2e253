"""The calibrations of the continuum model are declared once (drumflow.case.calibration): the case
schema's defaults are those values, the docs page lists each one, and the fitted rows are real 001
Table I rows that the validation holds out from its prediction errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from drumflow.case.calibration import CALIBRATIONS, FITTED_ROWS, calibrated
from drumflow.case.continuum import ContinuumNumerics, ContinuumSettings
from drumflow.case.materials import FLUIDS, get_material
from drumflow.models.continuum.closures.registry import build_closures
from drumflow.models.analytic.scaling import CHEN2024_TABLE_I

DOCS = Path(__file__).resolve().parents[1] / "docs" / "models" / "continuum-calibration.md"


def _schema_default(key: str, fluid_state: str | None):
    """The value a case with default settings runs with: the schema's default, or for a key
    calibrated per fluid state, what the closures resolve for a library fluid of that state."""
    parts = key.split(".")
    assert parts[:2] == ["model", "continuum"], key
    if parts[2] == "numerics":
        return ContinuumNumerics().model_dump()[parts[3]]
    settings = ContinuumSettings()
    value = getattr(settings, parts[2])
    if parts[2] == "dilatancy_phi_c" and value is None:  # None: phi_c = phi_max_eq11
        return settings.phi_max_eq11
    if parts[2] == "end_wall_friction" and value is None:  # None: the value for the fluid's state
        fluid = next(f for f in FLUIDS.values() if f.state == fluid_state)
        closures = build_closures(settings, get_material("glass"), fluid, drum_length_m=0.03)
        return closures.end_walls.friction
    return value


def test_every_calibrated_default_of_the_schema_is_its_declared_value():
    assert len({(c.key, c.fluid_state) for c in CALIBRATIONS}) == len(CALIBRATIONS)
    for c in CALIBRATIONS:
        assert _schema_default(c.key, c.fluid_state) == calibrated(c.key, c.fluid_state) == c.value, c.label


def test_a_key_calibrated_per_fluid_state_refuses_a_lookup_without_the_state():
    with pytest.raises(KeyError, match="per fluid state"):
        calibrated("model.continuum.end_wall_friction")


def test_the_calibration_page_lists_every_declared_key_with_its_value():
    text = DOCS.read_text(encoding="utf-8")
    for c in CALIBRATIONS:
        assert f"`{c.key}`" in text, c.key
        assert f"| {c.value:g} |" in text, (c.label, c.value)


def test_fitted_rows_are_at_most_three_rows_of_001_table_i_and_each_fit_names_its_rows():
    table = {(e.material, e.condition, e.rotation_speed_rpm) for e in CHEN2024_TABLE_I}
    assert 1 <= len(FITTED_ROWS) <= 3
    assert len(set(FITTED_ROWS)) == len(FITTED_ROWS)
    assert set(FITTED_ROWS) <= table
    for c in CALIBRATIONS:
        assert bool(c.rows) == (c.kind == "fitted"), c.label
        if c.fluid_state is not None:  # a per-state value is fitted on rows of that state only
            condition = {"gas": "dry", "liquid": "submerged"}[c.fluid_state]
            assert {row[1] for row in c.rows} == {condition}, c.label
