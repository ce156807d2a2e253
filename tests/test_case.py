"""The case schema: resolution, exact round trips, and validation before any work.

The allowed ranges below are written out independently of the schema (from the issue's list), so a
schema that drifts from them fails here."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drumflow.case import CaseError, build_case, default_case, load_case, load_case_text
from drumflow.case.materials import MATERIALS, get_material


def test_default_case_is_the_001_glass_drum_at_10_rpm():
    case = default_case()
    assert case.drum.radius_m == 0.075 and case.drum.length_m == 0.030
    assert case.material.name == "glass" and case.material.particle_density_kg_m3 == 2363.0
    assert (case.material.mu_s, case.material.mu_d) == (0.38, 0.64)  # 001 Table III
    assert case.operation.speed_rpm == 10.0 and case.operation.fill == 0.25
    assert case.fluid.name == "air"
    assert case.operation.omega_rad_s == pytest.approx(10 * 2 * math.pi / 60)


def test_resolved_case_fills_every_library_field():
    case = build_case({"material": {"name": "steel", "particle_diameter_m": 0.003}})
    steel = get_material("steel")
    assert case.material.particle_diameter_m == 0.003  # the override
    assert case.material.particle_density_kg_m3 == steel.particle_density_kg_m3  # the library
    # phi defaults to 001's theta_ave = atan((mu_s + mu_d)/2)
    assert case.material.internal_friction_angle_deg == pytest.approx(math.degrees(math.atan((0.33 + 0.54) / 2)))


def test_the_fluid_state_comes_from_the_library_and_a_given_one_is_kept():
    """Air is a gas and water a liquid (the state picks the calibrations that differ between them);
    a fluid made from a library one by overriding its properties keeps the state unless it is given."""
    assert (build_case({}).fluid.state, build_case({"fluid": {"name": "water"}}).fluid.state) == ("gas", "liquid")
    oil = build_case({"fluid": {"name": "water", "density_kg_m3": 870.0, "viscosity_pa_s": 0.03}}).fluid
    assert (oil.density_kg_m3, oil.state) == (870.0, "liquid")
    assert build_case({"fluid": {"name": "air", "density_kg_m3": 5.0, "state": "gas"}}).fluid.state == "gas"


def test_resolved_case_round_trips_exactly():
    case = build_case(
        {
            "drum": {"radius_m": 0.2, "end_walls": "periodic"},
            "material": {"name": "pom", "mu_d": 0.8},
            "fluid": {"name": "water"},
            "operation": {"speed_rpm": 17.3, "fill": 0.31},
            "model": {"analytic": {"lifting_angle_deg": 20.0, "sections": [{"radius_m": 0.1, "thickness_m": 0.02, "angle_deg": 35.0}]}},
        }
    )
    text = case.to_toml()
    again = load_case_text(text)
    assert again == case
    assert again.to_toml() == text


def test_load_case_reads_a_file_and_reports_a_missing_one(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[operation]\nspeed_rpm = 20\n[material]\nname = "steel"\n')
    assert load_case(path).operation.speed_rpm == 20
    with pytest.raises(CaseError, match="not found"):
        load_case(tmp_path / "missing.toml")


@pytest.mark.parametrize(
    "data, field, value",
    [
        ({"drum": {"radius_m": 0.0}}, "drum.radius_m", "0.0"),
        ({"drum": {"radius_m": -0.1}}, "drum.radius_m", "-0.1"),
        ({"operation": {"fill": 1.0}}, "operation.fill", "1.0"),
        ({"operation": {"fill": 0.0}}, "operation.fill", "0.0"),
        ({"operation": {"speed_rpm": -5}}, "operation.speed_rpm", "-5"),
        ({"material": {"restitution_coefficient": 0.0}}, "material.restitution_coefficient", "0.0"),
        ({"material": {"restitution_coefficient": 1.01}}, "material.restitution_coefficient", "1.01"),
        ({"material": {"internal_friction_angle_deg": 90}}, "material.internal_friction_angle_deg", "90"),
        ({"material": {"internal_friction_angle_deg": 0}}, "material.internal_friction_angle_deg", "0"),
        ({"material": {"packing_fraction": 0.75}}, "material.packing_fraction", "0.75"),
        ({"material": {"particle_diameter_m": 0.016}}, "material.particle_diameter_m", "0.016"),
        ({"material": {"mu_d": 0.3}}, "material.mu_d", "0.3"),
        ({"fluid": {"density_kg_m3": 3000.0}}, "fluid.density_kg_m3", "3000.0"),
        ({"fluid": {"state": "plasma"}}, "fluid.state", "plasma"),
        ({"model": {"kind": "magic"}}, "model.kind", "magic"),
        ({"output": {"dpi": 5}}, "output.dpi", "5"),
    ],
)
def test_invalid_value_stops_with_field_value_and_allowed(data, field, value):
    with pytest.raises(CaseError) as info:
        build_case(data)
    message = str(info.value)
    assert "\n" not in message
    assert field in message and value in message
    assert any(word in message for word in ("must", "should", "greater", "less", "one of"))


def test_unknown_key_is_an_error_with_a_suggestion():
    with pytest.raises(CaseError, match=r"drum\.radus_m: unknown key; did you mean 'radius_m'"):
        build_case({"drum": {"radus_m": 0.1}})
    with pytest.raises(CaseError, match="unknown key"):
        build_case({"operations": {}})


def test_unknown_material_suggests_the_closest_names():
    with pytest.raises(CaseError, match=r"material.name = 'glas': unknown material.*did you mean 'glass'"):
        build_case({"material": {"name": "glas"}})
    with pytest.raises(CaseError, match=r"fluid.name = 'watter'.*did you mean 'water'"):
        build_case({"fluid": {"name": "watter"}})


def test_bad_toml_is_reported_with_its_source():
    with pytest.raises(CaseError, match="not valid TOML"):
        load_case_text("[drum\nradius_m = 1", source="x.toml")


# --------------------------------------------------------------------------- property tests
# The allowed set, stated independently of the schema:
#   radius > 0; 0 < fill < 1; speed > 0; 0 < e <= 1; 0 < phi < 90 deg; 0 < packing <= pi/(3 sqrt 2);
#   d <= 0.1 * 2R; mu_d > mu_s > 0; rho_f < rho_s.
DENSEST = math.pi / (3 * math.sqrt(2))

radii = st.floats(1e-3, 10.0)
fills = st.floats(1e-4, 1 - 1e-4)
speeds = st.floats(1e-3, 500.0)
restitutions = st.floats(1e-3, 1.0)
angles = st.floats(0.01, 89.99)
packings = st.floats(0.05, DENSEST)


@settings(max_examples=150, deadline=None)
@given(radius=radii, fill=fills, speed=speeds, e=restitutions, phi=angles, packing=packings,
       d_frac=st.floats(1e-4, 0.1), material=st.sampled_from(sorted(MATERIALS)), fluid=st.sampled_from(["air", "water"]))
def test_no_valid_case_is_rejected(radius, fill, speed, e, phi, packing, d_frac, material, fluid):
    d = d_frac * 2 * radius * (1 - 1e-12)
    case = build_case(
        {
            "drum": {"radius_m": radius},
            "operation": {"fill": fill, "speed_rpm": speed},
            "material": {"name": material, "restitution_coefficient": e, "internal_friction_angle_deg": phi,
                         "packing_fraction": packing, "particle_diameter_m": d},
            "fluid": {"name": fluid},
        }
    )
    assert load_case_text(case.to_toml()) == case


_INVALID = st.one_of(
    st.tuples(st.just(("drum", "radius_m")), st.floats(-10, 0)),
    st.tuples(st.just(("operation", "fill")), st.one_of(st.floats(-5, 0), st.floats(1, 5))),
    st.tuples(st.just(("operation", "speed_rpm")), st.floats(-1000, 0)),
    st.tuples(st.just(("material", "restitution_coefficient")), st.one_of(st.floats(-1, 0), st.floats(1.0, 5, exclude_min=True))),
    st.tuples(st.just(("material", "internal_friction_angle_deg")), st.one_of(st.floats(-90, 0), st.floats(90, 360))),
    st.tuples(st.just(("material", "packing_fraction")), st.one_of(st.floats(-1, 0), st.floats(DENSEST, 1, exclude_min=True))),
    st.tuples(st.just(("material", "particle_diameter_m")), st.floats(0.1 * 2 * 0.075, 1.0, exclude_min=True)),
    st.tuples(st.just(("material", "mu_d")), st.floats(-1, 0.38)),
)


@settings(max_examples=150, deadline=None)
@given(bad=_INVALID)
def test_no_invalid_case_is_accepted(bad):
    (section, key), value = bad
    with pytest.raises(CaseError) as info:
        build_case({section: {key: value}})
    assert f"{section}.{key}" in str(info.value)


@pytest.mark.parametrize("field, value", [("operation.speed_rpm", math.inf), ("operation.speed_rpm", math.nan),
                                          ("drum.radius_m", math.inf), ("operation.fill", math.nan),
                                          ("material.mu_d", math.inf), ("operation.gravity_m_s2", -math.inf)])
def test_a_non_finite_number_is_refused_with_its_field(field, value):
    section, key = field.split(".")
    with pytest.raises(CaseError, match=rf"^{field} = {value!r}: input should be a finite number"):
        build_case({section: {key: value}})


def _critical_rpm(radius_m, diameter_m, g=9.80665):
    """The speed at which a grain on the wall centrifuges: omega^2 (R - d/2) = g."""
    return math.sqrt(g / (radius_m - diameter_m / 2)) * 60 / (2 * math.pi)


@pytest.mark.parametrize("kind", ["continuum", "dem"])
def test_a_stepping_model_refuses_a_speed_past_twice_the_critical_before_any_work(kind):
    d = get_material("glass").particle_diameter_m
    bound = 2 * _critical_rpm(0.075, d)
    assert build_case({"model": {"kind": kind}, "operation": {"speed_rpm": 0.999 * bound}})
    with pytest.raises(CaseError) as info:
        build_case({"model": {"kind": kind}, "operation": {"speed_rpm": 1.001 * bound}})
    message = str(info.value)
    assert "\n" not in message and message.startswith("operation.speed_rpm = ")
    assert "far past centrifuging" in message and f"{bound:.4g} rpm" in message and kind in message


def test_the_analytic_model_takes_any_finite_speed_and_calls_it_centrifuging():
    from drumflow.models.analytic.model import regime_summary

    case = build_case({"operation": {"speed_rpm": 10 * _critical_rpm(0.075, 0.002)}})
    assert regime_summary(case)["regime"] == "centrifuging"
