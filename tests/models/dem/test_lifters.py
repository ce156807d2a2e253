"""Lifters (flights): plates on the wall turning with the drum (:mod:`drumflow.models.dem.walls.lifters`).

Each test states its analytic answer."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from dem_helpers import A, make_engine

from drumflow.case.dem import DemSettings, Lifters
from drumflow.models.dem.walls.lifters import inside_lifters, lifter_contact

G = 9.81
DATA = Path(__file__).parent / "data"


def test_closest_point_geometry():
    """Plate at angle 0: box R - h <= x <= R + h, |y| <= t/2. A sphere above its top face touches
    it at (x, t/2) with normal +y; one beyond its tip corner touches the corner along the diagonal;
    a centre inside the box takes the nearest face."""
    R, h, ht, a = 0.05, 0.01, 0.001, 0.002
    d, nx, ny, px, py = lifter_contact(0.045, ht + 0.0015, a, R, h, ht, 1.0, 0.0)
    assert (d, nx, ny, px, py) == pytest.approx((0.0005, 0.0, 1.0, 0.045, ht))
    q = 0.001 / math.sqrt(2)
    d, nx, ny, px, py = lifter_contact(R - h - q, ht + q, a, R, h, ht, 1.0, 0.0)
    assert (d, nx, ny, px, py) == pytest.approx((a - 0.001, -math.sqrt(0.5), math.sqrt(0.5), R - h, ht))
    d, nx, ny, px, py = lifter_contact(0.045, 0.0004, a, R, h, ht, 1.0, 0.0)  # inside, nearest face +y
    assert (d, nx, ny, py) == pytest.approx((a + 0.0006, 0.0, 1.0, ht))
    # rotated by 90 degrees: the same contact turned
    d, nx, ny, px, py = lifter_contact(-(ht + 0.0015), 0.045, a, R, h, ht, 0.0, 1.0)
    assert (d, nx, ny, px, py) == pytest.approx((0.0005, -1.0, 0.0, -ht, 0.045))
    assert lifter_contact(0.0, -0.045, a, R, h, ht, 1.0, 0.0)[0] <= 0.0


def test_frictionless_sphere_is_pushed_and_carried_up_by_a_lifter():
    """Zero wall friction, slow drum: the wall alone cannot move the sphere (it stays at the bottom,
    x = 0); a lifter sweeps round, meets it, and carries it in the corner between wall and plate:
    sphere centre at radius R - a, angle theta_l + atan((t/2 + a)/(R - a)), velocity omega x r,
    and (quasi-static) the torque on the drum is -m g x (resisting)."""
    R, omega, h, t = 0.02, 1.0, 0.005, 0.001
    start = [[0.0, -(R - A), 0.005]]
    kw = dict(friction=0.0, wall_friction=0.0, restitution=0.5, drum_radius=R, drum_length=0.01, omega=omega,
              gravity=(0.0, -G, 0.0), end_mode=1)
    # three plates at 0, 120, 240 degrees: the one at 240 deg (-120 deg) is 30 deg behind the bottom
    plain = make_engine(start, **kw)
    lifted = make_engine(start, lifters=(3, h, t), **kw)
    steps = int(round(math.radians(90.0) / omega / plain.config.dt_s))  # the plate turns to -30 deg
    plain.advance(steps)
    lifted.advance(steps)
    assert abs(plain.state.position[0, 0]) < 1e-4  # no friction: the wall slides under it
    theta_l = math.radians(240.0) + omega * lifted.time - 2 * math.pi
    assert math.degrees(theta_l) == pytest.approx(-30.0, abs=0.01)
    x, y = lifted.state.position[0, :2]
    assert math.hypot(x, y) == pytest.approx(R - A, rel=1e-3)
    expect = theta_l + math.atan((0.5 * t + A) / (R - A))
    assert math.atan2(y, x) == pytest.approx(expect, abs=2e-3)
    v = lifted.state.velocity[0]
    np.testing.assert_allclose(v[:2], omega * np.array([-y, x]), atol=0.02 * omega * R)
    m = float(lifted.state.mass[0])
    assert lifted.drum_torque_now() == pytest.approx(-m * G * x, rel=0.02)


def test_bounce_on_a_static_lifter_has_the_wall_restitution():
    """A sphere dropped (no gravity, drum at rest) onto the top face of the horizontal plate at
    angle 0 leaves it with e times its impact speed (the particle-wall law of the cylinder)."""
    R, h, t, v0, e = 0.03, 0.008, 0.002, 0.1, 0.7
    x0 = R - 0.5 * h
    eng = make_engine([[x0, 0.5 * t + A + 2e-4, 0.005]], [[0.0, -v0, 0.0]], restitution=e, friction=0.5,
                      drum_radius=R, drum_length=0.01, lifters=(1, h, t), dt_fraction=0.05)
    steps = int(round(2.5 * 2e-4 / v0 / eng.config.dt_s))
    eng.advance(steps)
    assert eng.state.velocity[0, 1] > 0  # bounced
    for _ in range(200):
        eng.advance(10)
        if eng.state.position[0, 1] > 0.5 * t + A + 1e-5:
            break
    assert eng.state.velocity[0, 1] / v0 == pytest.approx(e, rel=0.01)
    assert eng.state.velocity[0, 0] == pytest.approx(0.0, abs=1e-9)


def test_count_zero_is_bit_identical_to_the_engine_before_lifters():
    """With count = 0 the lifters are compiled out: a 40-sphere run in a rotating drum reproduces,
    bit for bit, its saved trajectory (data/count0_reference.npz; the set-up below is the one that
    wrote it; rewrite it only when the contact laws are meant to change, as the CDT's twisting
    part was removed)."""
    ref = np.load(DATA / "count0_reference.npz")
    rng = np.random.default_rng(3)
    R = 0.012
    g = np.arange(-4, 5) * 2.2 * A
    X, Y = np.meshgrid(g, g)
    m = X**2 + Y**2 < (R - 2 * A) ** 2
    pos = np.stack([X[m], Y[m], np.full(m.sum(), 0.004)], 1)[:40]
    pos[:, 2] += rng.uniform(-1, 1, len(pos)) * 0.5 * A
    np.testing.assert_array_equal(pos, ref["init"])
    eng = make_engine(pos, rng.normal(0, 0.02, pos.shape), drum_radius=R, drum_length=0.008, omega=3.0,
                      gravity=(0.0, -9.81, 0.0), end_mode=0, rolling=0.05, friction=0.4, wall_friction=0.5,
                      dt_fraction=0.2)
    assert eng.config.lifters_code == 0 and eng.lifter_history.shape[0] == 0
    eng.advance(3000)
    o = np.argsort(eng.state.ids)
    for k in ("position", "velocity", "angular_velocity"):
        np.testing.assert_array_equal(getattr(eng.state, k)[o], ref[k], err_msg=k)
    np.testing.assert_array_equal(np.array(eng.torque_log), ref["torque_log"])


def test_validation_messages():
    with pytest.raises(ValueError, match=r"lifters.count = 25: allowed range 0 to 24"):
        DemSettings(lifters={"count": 25})
    with pytest.raises(ValueError, match=r"lifters.count = -1: allowed range 0 to 24"):
        Lifters(count=-1)
    with pytest.raises(ValueError, match=r"lifters.thickness_m = 0.01 m: must be below height_m = 0.01 m"):
        Lifters(count=4, height_m=0.01, thickness_m=0.01)
    with pytest.raises(ValueError, match=r"lifters.height_m = 0.03 m: must be below drum.radius_m / 2 = 0.025 m "
                                         r"\(allowed range 0 < height_m < 0.025 m\)"):
        Lifters(count=4, height_m=0.03, thickness_m=0.002).check_drum(0.05)
    with pytest.raises(ValueError, match=r"lifters.thickness_m = 0.009 m: 24 plates"):
        Lifters(count=24, height_m=0.02, thickness_m=0.009).check_drum(0.05)
    Lifters(count=24, height_m=0.02, thickness_m=0.002).check_drum(0.05)
    Lifters(count=0, height_m=1.0, thickness_m=0.5).check_drum(0.05)  # no plates: nothing to fit


def test_filling_keeps_clear_of_the_lifters():
    """No placed particle touches a plate (distance from centre to box > a)."""
    from drumflow.models.dem.fill import place_in_lower_drum

    R, L, d, n_l, h, t = 0.03, 0.01, 0.002, 8, 0.006, 0.002
    rng = np.random.default_rng(1)
    pos = place_in_lower_drum(np.full(300, d), R, L, rng, lifters=(n_l, h, t))
    assert not inside_lifters(pos[:, 0], pos[:, 1], n_l, R, h, t, 0.5 * d).any()
    free = place_in_lower_drum(np.full(300, d), R, L, np.random.default_rng(1))
    assert inside_lifters(free[:, 0], free[:, 1], n_l, R, h, t, 0.5 * d).any()  # the check can fail
