"""Filling, the centrifuging bed, and the runner: snapshots, resume, guard."""

from __future__ import annotations

import math
import os
import signal

import numpy as np
import pytest

from drumflow.case import build_case
from drumflow.models.dem.fill import FillError, particle_diameters, place_in_lower_drum
from drumflow.run.driver import run_model
from drumflow.run.snapshots import load_particle_snapshots as load_snapshots
from drumflow.case.dem import DemSettings, SizeDistribution
from drumflow.core.files import RunLog


def run_dem(case, log, settings):
    """The DEM model on ``case`` with ``settings``, through the run loop."""
    return run_model(case, log, settings, kind="dem")

R, L, D = 0.025, 0.012, 0.003


def small_case(tmp_path, rpm=30.0, fill=0.2, end_walls="rotating", youngs=5e6, rolling=0.05):
    return build_case({
        "drum": {"radius_m": R, "length_m": L, "end_walls": end_walls},
        "material": {"name": "glass", "particle_diameter_m": D, "youngs_modulus_pa": youngs, "poisson_ratio": 0.3,
                     "restitution_coefficient": 0.5, "sliding_friction": 0.5, "wall_friction": 0.6,
                     "rolling_friction": rolling},
        "operation": {"speed_rpm": rpm, "fill": fill},
        "output": {"directory": str(tmp_path), "figures": False},
    })


def quick(**kw):
    base = dict(duration_s=0.1, snapshot_interval_s=0.05, checkpoint_interval_s=0.05, settle_max_time_s=0.4,
                settle_kinetic_energy_ratio=1e-3, progress=False)
    base.update(kw)
    return DemSettings(**base)


def test_placement_is_non_overlapping_and_inside():
    rng = np.random.default_rng(0)
    diam = particle_diameters(SizeDistribution(kind="binary", size_ratio=1.5), D, rng, count=60)
    pos = place_in_lower_drum(diam, R, L, rng)
    a = 0.5 * diam
    d = np.linalg.norm(pos[:, None] - pos[None], axis=2) - (a[:, None] + a[None])
    np.fill_diagonal(d, 1.0)
    assert d.min() > 0
    assert np.all(np.hypot(pos[:, 0], pos[:, 1]) + a < R)
    assert np.all(pos[:, 2] - a > 0) and np.all(pos[:, 2] + a < L)
    assert pos[:, 1].mean() < 0  # the lower drum


def test_placement_fails_with_a_message_when_full():
    rng = np.random.default_rng(0)
    with pytest.raises(FillError, match="cannot place 5000 particles"):
        place_in_lower_drum(np.full(5000, D), R, L, rng)


def test_fill_count_from_fill_degree_and_tags(tmp_path):
    case = small_case(tmp_path)
    res = run_dem(case, RunLog(), quick(duration_s=0.02))
    frames = load_snapshots(tmp_path / "particles")
    f0 = frames.frames[0]
    expected = 0.2 * math.pi * R**2 * L * case.material.packing_fraction / (math.pi / 6 * D**3)
    assert f0.n == int(round(expected))
    # side by side: type 2 (tag 1) on the +x side at t = 0
    assert np.all((f0.type == 2) == (f0.position[:, 0] > 0))
    assert abs(res.metrics["simulated_time_s"] - 0.02) <= res.fields.attrs["time_step_s"]  # whole steps
    assert (tmp_path / "particles" / "particles.pvd").exists()


def ring_fraction_and_spin(tmp_path, froude, duration):
    omega = math.sqrt(froude * 9.80665 / R)
    # stiffer than the other tests: the spin-up impacts at omega R ~ 0.7 m/s would overlap > 5 % at 5 MPa
    case = small_case(tmp_path, rpm=omega * 60 / (2 * math.pi), fill=0.2, youngs=5e7, rolling=0.2)
    run_dem(case, RunLog(), quick(duration_s=duration, snapshot_interval_s=0.25, checkpoint_interval_s=duration))
    f = load_snapshots(tmp_path / "particles").frames[-1]
    r = np.hypot(f.position[:, 0], f.position[:, 1])
    w = (f.position[:, 0] * f.velocity[:, 1] - f.position[:, 1] * f.velocity[:, 0]) / r**2
    return float(np.mean(r > R - 2.5 * D)), float(np.median(w) / omega)


def test_bed_centrifuges_at_froude_two(tmp_path):
    """Fr = 2, fill 0.2 (206 spheres of 3 mm, R = 25 mm): after 2 s (7 revolutions) the charge is a ring
    on the wall (a ring of 206 spheres is about 1.2 diameters thick) turning with the drum. A few
    stray spheres take long to be caught (e = 0.5): at least 97 % must be in the ring; 99.5 % were
    when this test was written."""
    ring, spin = ring_fraction_and_spin(tmp_path / "fr2", 2.0, 2.0)
    assert ring >= 0.97
    assert spin == pytest.approx(1.0, abs=0.02)
    # control: at Fr = 0.05 the bed stays a rolling bed at the bottom, not a ring
    ring_low, _ = ring_fraction_and_spin(tmp_path / "fr005", 0.05, 0.3)
    assert ring_low < 0.8


def test_resume_gives_the_same_trajectory(tmp_path):
    full = tmp_path / "full"
    part = tmp_path / "part"
    run_dem(small_case(full), RunLog(), quick(duration_s=0.1))
    run_dem(small_case(part), RunLog(), quick(duration_s=0.05))  # an "interrupted" run
    run_dem(small_case(part), RunLog(), quick(duration_s=0.1, resume=True))
    a = load_snapshots(full / "particles").frames[-1]
    b = load_snapshots(part / "particles").frames[-1]
    assert a.time == b.time
    np.testing.assert_array_equal(a.position, b.position)
    np.testing.assert_array_equal(a.velocity, b.velocity)


def test_tags_front_to_back_and_by_size():
    from drumflow.models.dem.fill import tag_particles

    rng = np.random.default_rng(1)
    pos = rng.uniform([-0.01, -0.01, 0.0], [0.01, 0.0, L], (100, 3))
    diam = np.where(np.arange(100) % 3 == 0, 2 * D, D)
    np.testing.assert_array_equal(tag_particles(pos, diam, "front_to_back", L), pos[:, 2] > L / 2)
    np.testing.assert_array_equal(tag_particles(pos, diam, "by_size", L), diam > D)
    np.testing.assert_array_equal(tag_particles(pos, diam, "side_by_side", L), pos[:, 0] > 0)


def test_fill_by_mass(tmp_path):
    from drumflow.models.dem.model import initial_state

    case = small_case(tmp_path)
    st = initial_state(case, DemSettings(fill_mass_kg=0.01))
    assert st.mass.sum() == pytest.approx(0.01, rel=0.5 * st.mass[0] / 0.01 + 1e-12)


def test_ctrl_c_writes_a_checkpoint_and_resume_continues_the_trajectory(tmp_path, monkeypatch):
    from drumflow.models.dem import engine as engine_module

    full, cut = tmp_path / "full", tmp_path / "cut"
    run_dem(small_case(full), RunLog(), quick(duration_s=0.1, checkpoint_interval_s=1.0))
    original = engine_module.Engine.advance
    calls = {"n": 0}

    def interrupted(self, nsteps):
        original(self, nsteps)
        if self.config.omega_rad_s != 0.0:  # the drum turns: the time loop, not the settling
            calls["n"] += 1
            if calls["n"] == 2:  # Ctrl-C while the compiled stepper runs: the loop stops after the chunk
                os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(engine_module.Engine, "advance", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_dem(small_case(cut), RunLog(), quick(duration_s=0.1, checkpoint_interval_s=1.0))
    monkeypatch.setattr(engine_module.Engine, "advance", original)
    run_dem(small_case(cut), RunLog(), quick(duration_s=0.1, checkpoint_interval_s=1.0, resume=True))
    a = load_snapshots(full / "particles").frames[-1]
    b = load_snapshots(cut / "particles").frames[-1]
    np.testing.assert_array_equal(a.position, b.position)
    np.testing.assert_array_equal(a.omega, b.omega)


def test_a_charge_the_drum_cannot_take_as_one_gas_is_poured_in_several(tmp_path):
    """Fill 0.6 of a drum 17 diameters across needs 0.58 of the free volume as spheres, more than
    random sequential addition holds (it jams near 0.38): one pour is refused, and the filling pours
    the gas that fits, settles it and pours the rest above the bed. Every particle is in once
    (ids 0 .. N-1), inside the drum, no two overlapping by more than 5 % of a diameter, and the
    bed is settled."""
    from scipy.spatial import cKDTree

    from drumflow.models.dem.model import filled_engine, initial_state

    case = small_case(tmp_path, fill=0.6)
    s = quick()
    with pytest.raises(FillError, match="in one pour"):
        initial_state(case, s)
    eng, _, info = filled_engine(case, s, RunLog())
    st = eng.state
    expected = 0.6 * math.pi * R**2 * L * case.material.packing_fraction / (math.pi / 6 * D**3)
    assert info["fill_pours"] >= 2 and info["settled"]
    assert st.n == int(round(expected))
    assert sorted(st.ids.tolist()) == list(range(st.n))
    assert np.all(np.hypot(st.position[:, 0], st.position[:, 1]) + st.radius < R + 0.05 * D)
    assert np.all((st.position[:, 2] > 0) & (st.position[:, 2] < L))
    gaps = [np.linalg.norm(st.position[i] - st.position[j]) for i, j in cKDTree(st.position).query_pairs(D)]
    assert min(gaps) > 0.95 * D
