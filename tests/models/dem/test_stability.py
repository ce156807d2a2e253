"""The DEM's stability: soft contacts run, a step above the stable limit is refused before any step,
the guard stops only on signs of instability, and the overlaps are reported."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drumflow.case import build_case
from drumflow.case.dem import DemSettings
from drumflow.case.schema import CaseError
from drumflow.core.files import RunLog
from drumflow.models.dem.contact.time_scales import rayleigh_time
from drumflow.models.dem.stability import (OVERLAP_WARNING_RATIO, instability, linear_time_step_limit,
                                           record_overlaps, verlet_limit)
from drumflow.run.driver import run_model

R, L, D = 0.03, 0.006, 0.002


def soft_slice(tmp_path, youngs=5e6):
    """A periodic 6 mm slice of a 30 mm drum, fill 0.3 of 2 mm glass (about 730 spheres), 20 rpm."""
    return build_case({
        "drum": {"radius_m": R, "length_m": L, "end_walls": "periodic"},
        "material": {"name": "glass", "particle_diameter_m": D, "particle_density_kg_m3": 2363.0,
                     "youngs_modulus_pa": youngs, "poisson_ratio": 0.3, "restitution_coefficient": 0.9,
                     "sliding_friction": 0.5, "wall_friction": 0.6, "rolling_friction": 0.1},
        "operation": {"speed_rpm": 20.0, "fill": 0.3},
        "output": {"directory": str(tmp_path), "figures": False},
    })


def settings(**kw):
    base = dict(duration_s=0.3, time_step_s=2e-5, snapshot_interval_s=0.05, checkpoint_interval_s=0.3,
                settle_max_time_s=0.3, settle_kinetic_energy_ratio=1e-3, progress=False, threads=1)
    base.update(kw)
    return DemSettings(**base)


def test_a_soft_contact_drum_runs_to_the_end_and_reports_its_overlaps(tmp_path):
    """E = 2 MPa, dt = 2e-5 s (0.11 of the Rayleigh time): overlaps of several per cent of a radius,
    stable; the run reaches its end (the former fixed 5 % overlap limit stopped such runs) and its
    metrics give the largest and mean overlap and the filling's largest impact speed."""
    log = RunLog()
    res = run_model(soft_slice(tmp_path, youngs=2e6), log, settings(), kind="dem")
    m = res.metrics
    assert m["simulated_time_s"] == pytest.approx(0.3, abs=2e-5)
    assert 0.05 < m["overlap_largest_ratio"] < 0.5
    assert 0.0 < m["overlap_mean_ratio"] < m["overlap_largest_ratio"]
    assert m["overlap_warning"] == (m["overlap_largest_ratio"] > OVERLAP_WARNING_RATIO)
    # the settling caps speeds at sqrt(2 g d) every 200 steps: impacts below a fall through 3 d
    assert 0.0 < m["fill_largest_impact_speed_m_s"] < math.sqrt(2 * 9.80665 * 3 * D)
    assert "STOPPED" not in log.text()


def test_a_time_step_above_the_stable_limit_is_refused_before_any_step(tmp_path):
    """dt = 10 Rayleigh times: one line naming the field, the value and the limit; nothing written."""
    case = soft_slice(tmp_path)
    t_r = rayleigh_time(0.5 * D, 2363.0, 5e6 / 2.6, 0.3)
    with pytest.raises(CaseError, match=r"model\.dem\.time_step_s = .* above the stable limit") as err:
        run_model(case, RunLog(), settings(time_step_s=10 * t_r), kind="dem")
    assert "\n" not in str(err.value)
    assert f"{t_r:.3g} s" in str(err.value)
    assert not (tmp_path / "checkpoints").exists()


def test_velocity_verlet_limit_of_a_linear_oscillator():
    """2 (sqrt(1 + zeta^2) - zeta) / omega_0: velocity Verlet on x'' = -omega^2 x - 2 zeta omega x'
    stays bounded 1 % below the limit and grows 1 % above it (zeta = 0 and 0.2)."""
    for zeta in (0.0, 0.2):
        limit = verlet_limit(1.0, zeta)

        def amplitude(dt, zeta=zeta):
            x, v = 1.0, 0.0
            a = -x - 2 * zeta * v
            for _ in range(4000):
                v_half = v + 0.5 * dt * a
                x += dt * v_half
                # the damping force with the half-step velocity, as the engine's kick does
                a = -x - 2 * zeta * v_half
                v = v_half + 0.5 * dt * a
            return abs(x) + abs(v)

        assert amplitude(0.99 * limit) < 10.0
        assert not amplitude(1.01 * limit) < 1e3  # grows without bound (to inf or nan)


def test_the_linear_limit_takes_the_stiffest_mode():
    """Latching spring: the unloading branch k/e^2; linear history: the tangential spring on (2/7) m*."""
    k, m = 400.0, 3.5e-5
    plain = linear_time_step_limit(k, m, 0.0, False, 0.85, None)
    assert plain == pytest.approx(2 * math.sqrt(m / k))
    latching = linear_time_step_limit(k, m, 0.0, True, 0.85, None)
    assert latching == pytest.approx(2 * math.sqrt(m * 0.85**2 / k))
    tangential = linear_time_step_limit(k, m, 0.0, True, 0.85, 0.7)
    assert tangential == pytest.approx(2 * math.sqrt(2 / 7 * m / (0.7 * k)))


def test_the_guard_stops_on_instability_not_on_softness():
    pos = np.zeros((3, 3))
    vel = np.zeros((3, 3))
    assert instability(1.0, pos, vel, 0.3, 1.0, 10.0, "hint") is None  # a soft, stable contact
    nan = vel.copy()
    nan[1, 2] = np.nan
    assert "NaN" in instability(1.0, pos, nan, 0.0, 1.0, 10.0, "hint")
    assert "passing through" in instability(1.0, pos, vel, 0.6, 1.0, 10.0, "hint")
    assert "runaway kinetic energy" in instability(1.0, pos, vel, 0.0, 11.0, 10.0, "hint")


def test_overlap_statistics_keep_the_largest_and_average_the_means():
    records: dict = {}
    log = RunLog()
    record_overlaps(records, 0.1, np.array([0.0, 0.02, 0.04]), log)
    record_overlaps(records, 0.2, np.array([0.12, 0.0, 0.0]), log)
    record_overlaps(records, 0.3, np.array([0.2, 0.0, 0.0]), log)
    assert records["overlap_largest_ratio"] == 0.2 and records["overlap_largest_time_s"] == 0.3
    assert records["overlap_mean_ratio"] == pytest.approx((0.03 + 0.12 + 0.2) / 3)
    assert records["overlap_warning"] is True
    assert log.text().count("WARNING") == 1  # once
