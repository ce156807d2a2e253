"""Analytic checks of the contact laws: restitution, Hertz contact time, energy conservation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drumflow.models.dem.contact.damping.hertz_restitution import hertz_rebound_exact, liggghts_beta
from drumflow.models.dem.contact.layout import P_E_STAR
from drumflow.models.dem.contact.time_scales import hertz_contact_time
from drumflow.models.dem.engine import elastic_energy

from dem_helpers import A, make_engine

LAWS = [("hertz", False), ("linear", False), ("linear", True)]


@pytest.mark.parametrize("beta", [0.05, 0.2, 0.5])
def test_hertz_damping_mapping_is_exact(beta):
    e_formula = math.exp(-math.pi * beta / math.sqrt(1 - beta * beta))
    assert hertz_rebound_exact(beta) == pytest.approx(e_formula, rel=1e-7)
    assert liggghts_beta(e_formula) == pytest.approx(beta, rel=1e-9)


@pytest.mark.parametrize("law,latching", LAWS)
@pytest.mark.parametrize("e", [0.5, 0.9])
def test_particle_particle_restitution(law, latching, e):
    v = 0.3
    eng = make_engine([[0.0, 0.0, 0.01], [2 * A + 1e-5, 0.0, 0.01]], [[v, 0, 0], [-v, 0, 0]], normal=law,
                      latching=latching, restitution=e, dt_fraction=0.02)
    for _ in range(200):
        eng.advance(50)
        if eng.state.velocity[0, 0] < 0 and not eng.active.any():
            break
    rebound = (eng.state.velocity[1, 0] - eng.state.velocity[0, 0]) / (2 * v)
    assert rebound == pytest.approx(e, rel=0.01)


@pytest.mark.parametrize("law,latching", LAWS)
@pytest.mark.parametrize("e", [0.5, 0.9])
def test_particle_wall_restitution(law, latching, e):
    v = 0.3
    eng = make_engine([[0.0, 0.0, A + 1e-5]], [[0, 0, -v]], normal=law, latching=latching, restitution=e,
                      dt_fraction=0.02)
    for _ in range(200):
        eng.advance(50)
        if eng.state.velocity[0, 2] > 0 and eng.state.position[0, 2] > A:
            break
    assert eng.state.velocity[0, 2] / v == pytest.approx(e, rel=0.01)


def test_hertz_contact_duration():
    v = 0.5  # each, so the relative speed is 1 m/s
    eng = make_engine([[0.0, 0.0, 0.01], [2 * A + 1e-7, 0.0, 0.01]], [[v, 0, 0], [-v, 0, 0]], restitution=1.0,
                      friction=0.0)
    m_eff = 0.5 * float(eng.state.mass[0])
    tc = hertz_contact_time(m_eff, 0.5 * A, eng.config.params_pp[P_E_STAR], 2 * v)
    eng.config.dt_s = tc / 400
    eng.geom = eng.config.geometry_vector()
    in_contact = 0
    t_first = t_last = None
    for _ in range(2000):
        eng.advance(1)
        d = np.linalg.norm(eng.state.position[0] - eng.state.position[1])
        if d < 2 * A:
            in_contact += 1
            t_first = eng.time if t_first is None else t_first
            t_last = eng.time
        elif t_first is not None:
            break
    assert in_contact * eng.config.dt_s == pytest.approx(tc, rel=0.02)
    assert (t_last - t_first) == pytest.approx(tc, rel=0.02)


def dense_gas(n_side=5, speed=0.2, seed=1):
    rng = np.random.default_rng(seed)
    g = (np.arange(n_side) - (n_side - 1) / 2) * 2.15 * A
    x, y, z = np.meshgrid(g, g, g + 0.006, indexing="ij")
    pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    vel = rng.normal(0, speed, pos.shape)
    vel -= vel.mean(axis=0)
    return pos, vel


def test_energy_conserved_dense_gas():
    """e = 1, no friction, no gravity: 125 spheres in a small static drum with end walls; total energy
    (kinetic + Hertz elastic) drifts by less than 0.1 % over 10^4 steps."""
    pos, vel = dense_gas()
    eng = make_engine(pos, vel, restitution=1.0, friction=0.0, rolling=0.0, drum_radius=0.008,
                      drum_length=0.012, dt_fraction=0.1)
    e0 = eng.kinetic_energy() + elastic_energy(eng)
    collisions = 0
    for _ in range(100):
        eng.advance(100)
        collisions += int(eng.active.sum())
    e1 = eng.kinetic_energy() + elastic_energy(eng)
    assert eng.step == 10_000
    assert collisions > 100  # a gas that collides, not free flight
    assert abs(e1 - e0) / e0 < 1e-3
