"""The binary mixture of the case schema (``[mixture]``): its mean material, its round trip, and
the one-line refusals of what no model can run."""

from __future__ import annotations

import math

import pytest

from drumflow.case import CaseError, build_case, load_case_text


def _species(d_a=1.5e-3, d_b=3e-3, x_a=0.5, **a):
    return [{"name": "glass", "particle_diameter_m": d_a, "volume_fraction": x_a, **a},
            {"name": "steel", "particle_diameter_m": d_b, "volume_fraction": 1.0 - x_a}]


def test_the_mixture_material_is_the_volume_weighted_mean_of_its_species():
    """25 % glass 1.5 mm (2363 kg/m3, mu_s 0.38) with 75 % steel 3 mm (7803, 0.33): d = 2.625 mm,
    rho = 6443 kg/m3, mu_s = 0.3425, phi = atan of the mean (mu_s + mu_d)/2."""
    case = build_case({"mixture": {"species": _species(x_a=0.25)}})
    m = case.material
    assert m.particle_diameter_m == pytest.approx(0.25 * 1.5e-3 + 0.75 * 3e-3, rel=1e-12)
    assert m.particle_density_kg_m3 == pytest.approx(0.25 * 2363.0 + 0.75 * 7803.0, rel=1e-12)
    assert m.mu_s == pytest.approx(0.25 * 0.38 + 0.75 * 0.33, rel=1e-12)
    assert m.internal_friction_angle_deg == pytest.approx(math.degrees(math.atan(0.5 * (m.mu_s + m.mu_d))))


def test_a_mixture_case_round_trips_without_a_material_section():
    case = build_case({"mixture": {"species": _species(), "initial_state": "layered"},
                       "model": {"kind": "continuum"}})
    text = case.to_toml()
    assert "[material]" not in text and "[[mixture.species]]" in text
    again = load_case_text(text)
    assert again.to_toml() == text
    assert again.material == case.material and again.mixture.initial_state == "layered"


@pytest.mark.parametrize("data, message", [
    ({"mixture": {"species": _species()[:1]}}, "mixture.species: 1 species given; a mixture has exactly 2"),
    ({"mixture": {"species": [{"volume_fraction": 0.5}, {"volume_fraction": 0.6}]}},
     "mixture.species[*].volume_fraction = 0.5 + 0.6 = 1.1: must add up to 1"),
    ({"material": {"name": "glass"}, "mixture": {"species": _species()}}, "material: given beside [mixture]"),
    ({"model": {"kind": "continuum", "continuum": {"mixture_model": "two_fluid"}},
      "mixture": {"species": _species()}}, "mixture_model = 'two_fluid' needs solid_stress = 'kinetic_theory'"),
    ({"model": {"kind": "dem"}, "mixture": {"species": _species(), "initial_state": "side_by_side"}},
     "mixture.initial_state = 'side_by_side': the DEM pours a mixture 'mixed' or 'layered'"),
    ({"model": {"kind": "dem", "dem": {"size_distribution": {"kind": "binary"}}},
      "mixture": {"species": _species()}}, "model.dem.size_distribution.kind = 'binary': a [mixture] gives"),
    ({"fluid": {"name": "water", "density_kg_m3": 2400.0}, "mixture": {"species": _species()}},
     "mixture.species[0].particle_density_kg_m3 = 2363.0: must be above fluid.density_kg_m3 = 2400.0"),
    ({"mixture": {"species": _species(), "initial_state": "stacked"}}, "mixture.initial_state = 'stacked'"),
    ({"mixture": {"species": [{"name": "glass", "volume_fraction": 0.5}, {"name": "stel", "volume_fraction": 0.5}]}},
     "mixture.species[1].name = 'stel': unknown material"),
])
def test_a_mixture_no_model_can_run_stops_with_one_line(data, message):
    with pytest.raises(CaseError) as err:
        build_case(data)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_the_analytic_model_says_it_answers_for_the_mean_material(tmp_path):
    from drumflow.api import run

    case = build_case({"mixture": {"species": _species()}, "output": {"figures": False}})
    result = run(case, out=tmp_path / "r")
    assert "mean material" in result.metrics["mixture"]
