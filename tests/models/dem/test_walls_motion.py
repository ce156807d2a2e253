"""The drum as moving bodies: a particle carried up by the rotating wall, the torque it exerts, the
rocking gravity of 003 Fig. 2."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dem_helpers import A, make_engine

from drumflow.models.dem.walls.motion import gravity_series, rock_frequency_hz, rocking_angle

G = 9.81


def test_particle_on_wall_is_carried_up_and_loads_the_drum():
    R, omega, mu = 0.02, 1.0, 0.5
    eng = make_engine([[0.0, -(R - A), 0.01]], friction=mu, wall_friction=mu, restitution=0.5, drum_radius=R,
                      drum_length=0.02, omega=omega, gravity=(0.0, -G, 0.0), end_mode=0)
    eng.state.inv_inertia[:] = 0.0  # no rolling: the sphere can only stick or slide
    eng.advance(int(0.01 / eng.config.dt_s))  # settle on the wall
    x, y = eng.state.position[0, :2]
    th0 = math.atan2(x, -y)
    t0 = eng.time
    eng.advance(int(0.2 / eng.config.dt_s))
    x, y = eng.state.position[0, :2]
    th = math.atan2(x, -y)  # angle from the bottom, positive towards +x (carried up on the +x side)
    assert th > 0
    # stuck to the wall without spinning, the centre moves with the contact point at omega R, so its
    # angle advances at omega R / (R - a)
    assert th - th0 == pytest.approx(omega * R / (R - A) * (eng.time - t0), rel=0.01)
    v = eng.state.velocity[0]
    r = math.hypot(x, y)
    assert (-v[0] * y + v[1] * x) / r == pytest.approx(omega * R, rel=0.01)  # carried with the wall
    # the charge's torque on the drum: the tangential wall force m g sin(theta) at the wall radius R,
    # -m g sin(theta) R = -m g x R / (R - a) (resisting the rotation)
    m = float(eng.state.mass[0])
    assert eng.drum_torque_now() == pytest.approx(-m * G * x * R / (R - A), rel=0.01)
    assert eng.torque_log and all(tq < 0 for _, tq in eng.torque_log[1:])
    # beyond the friction angle it slips back: it never climbs past atan(mu) by much
    eng.advance(int(1.0 / eng.config.dt_s))
    x, y = eng.state.position[0, :2]
    assert math.atan2(x, -y) < math.atan(mu) + 0.05


def test_rocking_gravity_function():
    omega, cycles, amp = 1.57, 2.0, -10.0
    f = rock_frequency_hz(omega, cycles)
    period_rev = 2 * math.pi / omega
    assert f == pytest.approx(cycles / period_rev)
    t = np.linspace(0.0, period_rev, 401)
    g = gravity_series(t, G, amp, omega, cycles)
    beta = 0.5 * math.radians(amp) * (1 - np.cos(2 * math.pi * f * t))
    np.testing.assert_allclose(np.linalg.norm(g, axis=1), G, rtol=1e-12)
    np.testing.assert_allclose(g[:, 0], 0.0, atol=1e-15)
    np.testing.assert_allclose(g[:, 1], -G * np.cos(beta), rtol=1e-12)
    np.testing.assert_allclose(g[:, 2], -G * np.sin(beta), atol=1e-12)
    # one rocking cycle: horizontal -> beta_amp -> horizontal, Omega cycles per revolution
    half = 1.0 / (2 * f)
    assert rocking_angle(half, math.radians(amp), f) == pytest.approx(math.radians(amp))
    assert rocking_angle(2 * half, math.radians(amp), f) == pytest.approx(0.0, abs=1e-12)
    # 003's beta = -10 deg: the axial component points to +z (the z = L end pivots down)
    assert g[100, 2] > 0


def test_engine_applies_rocking_gravity():
    omega, cycles, amp = 2.0, 1.0, 10.0
    f = rock_frequency_hz(omega, cycles)
    eng = make_engine([[0.0, 0.0, 1.0]], drum_radius=5.0, drum_length=2.0, gravity=(0.0, -G, 0.0),
                      rocking=(math.radians(amp), f), omega=omega, dt=1e-4)
    eng.advance(5000)  # free fall for 0.5 s, no contact
    t = np.linspace(0, eng.time, 20001)
    g = gravity_series(t, G, amp, omega, cycles)
    vz = np.trapezoid(g[:, 2], t)
    assert eng.state.velocity[0, 2] == pytest.approx(vz, rel=1e-4)
    assert eng.state.velocity[0, 2] < 0


def test_periodic_end_walls_wrap_and_collide_across_the_boundary():
    """end_walls = periodic: two spheres meeting across z = L collide there (restitution e) and
    positions are wrapped into [0, L) at rebuilds."""
    Lz, v, e = 0.01, 0.2, 0.9
    eng = make_engine([[0.0, 0.0, Lz - A - 2e-5], [0.0, 0.0, A + 2e-5]], [[0, 0, v], [0, 0, -v]], restitution=e,
                      end_mode=2, drum_length=Lz, drum_radius=0.02, dt_fraction=0.02)
    for _ in range(400):
        eng.advance(50)
        i0 = int(np.nonzero(eng.state.ids == 0)[0][0])  # sorting may reorder the two
        i1 = 1 - i0
        if eng.state.velocity[i0, 2] < 0 and not eng.active.any():
            break
    assert (eng.state.velocity[i1, 2] - eng.state.velocity[i0, 2]) / (2 * v) == pytest.approx(e, rel=0.01)
    eng.state.velocity[:] = [[0, 0, v], [0, 0, v]]
    eng.advance(int(0.2 / eng.config.dt_s))  # each moves 40 mm = 4 periods
    eng.rebuild()
    assert np.all((eng.state.position[:, 2] >= 0) & (eng.state.position[:, 2] < Lz))
