"""A binary mixture in the DEM: each species' volume share of the charge, its size and density per
particle, tags by species, and the layered pour (the first species at the bottom)."""

from __future__ import annotations

import math

import numpy as np

from drumflow.case import build_case
from drumflow.case.dem import DemSettings
from drumflow.models.dem.model import filled_engine


class _Quiet:
    def info(self, *_args, **_kw):
        pass


def _case(initial_state: str):
    species = [{"name": "glass", "particle_diameter_m": 2e-3, "volume_fraction": 0.4, "youngs_modulus_pa": 5e6},
               {"name": "steel", "particle_diameter_m": 3e-3, "volume_fraction": 0.6, "youngs_modulus_pa": 5e6}]
    return build_case({"drum": {"radius_m": 0.025, "length_m": 0.012}, "operation": {"speed_rpm": 20.0, "fill": 0.25},
                       "mixture": {"species": species, "initial_state": initial_state},
                       "model": {"kind": "dem"}, "output": {"figures": False}})


def _settings():
    return DemSettings(duration_s=0.05, settle_max_time_s=0.4, settle_kinetic_energy_ratio=1e-3, progress=False)


def test_each_particle_has_its_species_size_density_and_tag():
    """Glass 2 mm (2363 kg/m3, 40 % of the solids' volume) with steel 3 mm (7803, 60 %): every
    particle of tag 0 is a 2 mm glass sphere, of tag 1 a 3 mm steel one, and the volume shares are
    0.4 / 0.6 to within one particle."""
    eng, _, _ = filled_engine(_case("mixed"), _settings(), _Quiet())
    st = eng.state
    volume = 4.0 / 3.0 * math.pi * st.radius**3
    for tag, d, rho in ((0, 2e-3, 2363.0), (1, 3e-3, 7803.0)):
        sel = st.tag == tag
        assert sel.any()
        np.testing.assert_allclose(2 * st.radius[sel], d, rtol=1e-12)
        np.testing.assert_allclose(st.mass[sel] / volume[sel], rho, rtol=1e-12)
    share = volume[st.tag == 0].sum() / volume.sum()
    assert abs(share - 0.4) < 4.0 / 3.0 * math.pi * 1.5e-3**3 / volume.sum() + 1e-12


def test_a_layered_mixture_is_poured_first_species_first():
    """Layered: the first species settles first, the second on top, so the first's centroid lies
    lower by more than a large diameter; mixed: the two centroids within a diameter."""
    layered, _, _ = filled_engine(_case("layered"), _settings(), _Quiet())
    y, tag = layered.state.position[:, 1], layered.state.tag
    assert y[tag == 1].mean() - y[tag == 0].mean() > 3e-3
    mixed, _, _ = filled_engine(_case("mixed"), _settings(), _Quiet())
    y, tag = mixed.state.position[:, 1], mixed.state.tag
    assert abs(y[tag == 1].mean() - y[tag == 0].mean()) < 3e-3
