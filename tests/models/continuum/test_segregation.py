"""The segregation equation of a binary mixture (drumflow.models.continuum.segregation): each
species' volume conserved to round-off, a mixture of identical species never segregating, the
segregation length's sign (small and heavy grains sink) and the small grains gathering in the core
of a rolling drum, as the radial cores of 002's studies."""

import numpy as np
import pytest

from drumflow.case import build_case
from drumflow.measure.mixing import radial_segregation_index
from drumflow.models.continuum.model import ContinuumModel
from drumflow.models.continuum.segregation import segregation_length_m


class _Quiet:
    def info(self, *_args, **_kw):
        pass


def _mixture_model(d_a=1.5e-3, d_b=3e-3, rho_a=2363.0, rho_b=2363.0, initial_state="mixed", mesh=0.1, **cont):
    species = [{"name": "glass", "particle_diameter_m": d_a, "particle_density_kg_m3": rho_a, "volume_fraction": 0.5},
               {"name": "glass", "particle_diameter_m": d_b, "particle_density_kg_m3": rho_b, "volume_fraction": 0.5}]
    case = build_case({"operation": {"speed_rpm": 10.0, "fill": 0.3},
                       "mixture": {"species": species, "initial_state": initial_state},
                       "model": {"kind": "continuum", "continuum": {"cell_size_over_radius": mesh, "progress": False,
                                                                    **cont}},
                       "output": {"figures": False}})
    model = ContinuumModel(case)
    model.start_fresh(_Quiet())
    return model


def _run(model, seconds: float):
    solver = model.solver
    t_end = solver.state.time + seconds
    while solver.state.time < t_end - 1e-12:
        solver.refresh()
        solver.step(min(solver.time_step(), t_end - solver.state.time), refreshed=True)


def _species_volumes(model):
    s, g = model.solver.state, model.grid
    V = np.where(g.active, g.volume, 0.0)
    return float(np.sum(s.phi_a * V)), float(np.sum((s.phi - s.phi_a) * V))


def _radial_index(model):
    s, g = model.solver.state, model.grid
    bed = g.active & (s.phi > 0.05)
    xy = np.stack([np.broadcast_to(g.cx, s.phi.shape)[bed], np.broadcast_to(g.cy, s.phi.shape)[bed]], 1)
    return radial_segregation_index(xy, s.phi_a[bed] / s.phi[bed], (s.phi * g.volume)[bed])


def test_segregation_length_sign_small_and_heavy_grains_sink():
    """S > 0 (species a moves along gravity's normal component) when a is the smaller or the
    heavier; S_d = 0.26 d_s ln 2 for a size ratio of 2 (Schlick et al. 2015); 0 for identical grains."""
    s = segregation_length_m(1.5e-3, 3e-3, 2500.0, 2500.0, 0.26, 0.081)
    assert s == pytest.approx(0.26 * 1.5e-3 * np.log(2.0), rel=1e-12)
    assert segregation_length_m(3e-3, 1.5e-3, 2500.0, 2500.0, 0.26, 0.081) == pytest.approx(-s, rel=1e-12)
    heavy = segregation_length_m(2e-3, 2e-3, 7800.0, 2500.0, 0.26, 0.081)
    assert heavy == pytest.approx(0.081 * 2e-3 * np.log(7800.0 / 2500.0), rel=1e-12)
    assert segregation_length_m(2e-3, 2e-3, 2500.0, 7800.0, 0.26, 0.081) == pytest.approx(-heavy, rel=1e-12)
    assert segregation_length_m(2e-3, 2e-3, 2500.0, 2500.0, 0.26, 0.081) == 0.0


def test_each_species_volume_is_conserved_to_round_off():
    """A layered load turning for 1.5 s (segregating, diffusing, carried by the flow): the volume
    of each species changes by less than 1e-12 of itself."""
    model = _mixture_model(initial_state="layered")
    a0, b0 = _species_volumes(model)
    _run(model, 1.5)
    a1, b1 = _species_volumes(model)
    assert abs(a1 / a0 - 1.0) < 1e-12
    assert abs(b1 / b0 - 1.0) < 1e-12
    assert model.solver.species.last_substeps >= 1


def test_a_mixture_of_identical_species_never_segregates():
    """Two identical species loaded mixed 50/50: the share of the first stays 0.5 in every cell
    holding solids to round-off (the segregation length is 0, the diffusion of a uniform share is 0
    and the species follows the solids' own fluxes), and the radial index stays 0."""
    model = _mixture_model(d_a=2e-3, d_b=2e-3)
    _run(model, 1.5)
    s = model.solver.state
    bed = model.grid.active & (s.phi > 1e-6)
    assert np.max(np.abs(s.phi_a[bed] / s.phi[bed] - 0.5)) < 1e-9
    assert abs(_radial_index(model)) < 1e-9


def test_small_grains_gather_in_the_core_of_a_rolling_drum():
    """A 50/50 mixture of 1.5 and 3 mm glass loaded mixed, 3 s at 10 rpm (l/R = 1/15): the small
    grains sink through the flowing layer and collect in the core (radial index 0.058 measured; above
    0.03 asserted), and the same mixture with the large grains listed first gives the opposite index
    to round-off (the equation is symmetric under c -> 1 - c, S -> -S)."""
    small_first = _mixture_model(mesh=1.0 / 15.0)
    _run(small_first, 3.0)
    large_first = _mixture_model(d_a=3e-3, d_b=1.5e-3, mesh=1.0 / 15.0)
    _run(large_first, 3.0)
    assert _radial_index(small_first) > 0.03
    assert _radial_index(large_first) == pytest.approx(-_radial_index(small_first), abs=1e-6)


def test_a_rejected_step_is_redone_as_half_steps_that_cover_it():
    """With the rejection threshold below any residual every step is rejected down to the retry
    limit: a step of dt advances the time by dt exactly in 2^6 sub-steps, counts 2^6 - 1 rejections,
    and keeps each species' volume; with the rejection off (the default) no step is rejected."""
    model = _mixture_model(initial_state="layered")
    solver = model.solver
    _run(model, 0.2)
    a0, b0 = _species_volumes(model)
    solver.opt.implicit_pressure_reject_residual = 1e-300
    solver.take_guard_counts()
    t0, steps0 = solver.state.time, solver.state.steps
    solver.refresh()
    dt = solver.time_step()
    solver.step(dt, refreshed=True)
    counts = solver.take_guard_counts()
    assert solver.state.time == pytest.approx(t0 + dt, rel=1e-12)
    assert solver.state.steps - steps0 == 2 ** solver.opt.step_retries
    assert counts["rejected_steps"] == 2 ** solver.opt.step_retries - 1
    a1, b1 = _species_volumes(model)
    assert abs(a1 / a0 - 1.0) < 1e-12 and abs(b1 / b0 - 1.0) < 1e-12
    solver.opt.implicit_pressure_reject_residual = 0.0
    _run(model, 0.1)
    assert solver.take_guard_counts()["rejected_steps"] == 0
