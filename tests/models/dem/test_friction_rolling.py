"""A sphere on an incline and a rolling sphere with CDT rolling resistance (analytic answers).

The incline is the static end wall z = 0 with gravity tilted by theta about y:
g = g (sin theta, 0, -cos theta). Cases tested:
* rotation locked (inv_inertia = 0): the sphere sticks for tan theta < mu and slides with
  a = g (sin theta - mu cos theta) above;
* free sphere: it rolls without slip, a = 5/7 g sin theta, for tan theta < 7/2 mu, and slides with
  a = g (sin theta - mu cos theta) above.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from dem_helpers import A, E_SOFT, NU, make_engine

G = 9.81
MU = 0.3


def sphere_on_incline(theta_deg, locked, rolling=0.0, mu=MU):
    th = math.radians(theta_deg)
    gravity = (G * math.sin(th), 0.0, -G * math.cos(th))
    # start at the static overlap so the normal direction is quiet
    m = 2500.0 * 4 / 3 * math.pi * A**3
    e_star = 1.0 / (2 * (1 - NU**2) / E_SOFT)
    delta = (m * G * math.cos(th) / (4 / 3 * e_star * math.sqrt(A))) ** (2 / 3)
    eng = make_engine([[0.0, 0.0, A - delta]], restitution=0.5, friction=mu, rolling=rolling, gravity=gravity,
                      drum_radius=0.5, drum_length=0.5)
    if locked:
        eng.state.inv_inertia[:] = 0.0
    return eng


def measured_acceleration(eng, t1=0.01, t2=0.04):
    dt = eng.config.dt_s
    eng.advance(int(round(t1 / dt)))
    v1, ta = eng.state.velocity[0, 0], eng.time
    eng.advance(int(round((t2 - t1) / dt)))
    return (eng.state.velocity[0, 0] - v1) / (eng.time - ta)


def test_locked_sphere_sticks_below_friction_angle():
    eng = sphere_on_incline(12.0, locked=True)  # tan 12 deg = 0.21 < 0.3
    eng.advance(int(0.05 / eng.config.dt_s))
    assert abs(eng.state.position[0, 0]) < 1e-3 * A  # only the tangential spring's elastic creep
    assert abs(eng.state.velocity[0, 0]) < 1e-4


def test_locked_sphere_slides_above_friction_angle():
    th = 30.0
    eng = sphere_on_incline(th, locked=True)
    a = measured_acceleration(eng)
    expected = G * (math.sin(math.radians(th)) - MU * math.cos(math.radians(th)))
    assert a == pytest.approx(expected, rel=0.01)


def test_free_sphere_rolls_without_slip_below_seven_halves_mu():
    th = 30.0  # tan 30 = 0.58 < 3.5 * 0.3 = 1.05
    eng = sphere_on_incline(th, locked=False)
    a = measured_acceleration(eng)
    assert a == pytest.approx(5.0 / 7.0 * G * math.sin(math.radians(th)), rel=0.01)
    # no slip: v = omega_y * a
    assert eng.state.velocity[0, 0] == pytest.approx(eng.state.angular_velocity[0, 1] * A, rel=0.01)


def test_free_sphere_slides_above_seven_halves_mu():
    th = 60.0  # tan 60 = 1.73 > 1.05
    eng = sphere_on_incline(th, locked=False)
    a = measured_acceleration(eng)
    expected = G * (math.sin(math.radians(th)) - MU * math.cos(math.radians(th)))
    assert a == pytest.approx(expected, rel=0.01)


def test_cdt_rolling_resistance_stops_sphere_where_theory_says():
    """Rolling without slip against the CDT torque mu_r m g R: a = -5/7 mu_r g, so the sphere stops
    after s = 7 v0^2 / (10 mu_r g) at t = 7 v0 / (5 mu_r g)."""
    v0, mu_r = 0.1, 0.1
    eng = sphere_on_incline(0.0, locked=False, rolling=mu_r, mu=0.5)
    eng.state.velocity[0] = (v0, 0.0, 0.0)
    eng.state.angular_velocity[0] = (0.0, v0 / A, 0.0)
    s_theory = 7 * v0**2 / (10 * mu_r * G)
    t_theory = 7 * v0 / (5 * mu_r * G)
    dt = eng.config.dt_s
    t_stop = None
    while eng.time < 1.5 * t_theory:
        eng.advance(20)
        if t_stop is None and eng.state.velocity[0, 0] < 1e-3 * v0:
            t_stop, s_stop = eng.time, eng.state.position[0, 0]
    assert t_stop is not None
    assert t_stop == pytest.approx(t_theory, rel=0.02)
    assert s_stop == pytest.approx(s_theory, rel=0.02)
    # and it stays stopped (CDT chatter stays tiny)
    assert abs(eng.state.position[0, 0] - s_stop) < 0.01 * s_theory
    assert dt > 0


def test_cdt_resists_rolling_not_twisting():
    """A sphere spinning about the normal of the plane it rests on (a pure twist, no sliding: the
    contact point does not move) feels no CDT torque, as LIGGGHTS's cdt with torsionTorque off: its
    spin is unchanged. Tilting the spin axis by 45 deg brings in a rolling part, which CDT brakes."""
    twist = sphere_on_incline(0.0, locked=False, rolling=0.1, mu=0.5)
    twist.state.angular_velocity[0] = (0.0, 0.0, 10.0)
    twist.advance(2000)
    assert twist.state.angular_velocity[0, 2] == pytest.approx(10.0, rel=1e-9)
    tilted = sphere_on_incline(0.0, locked=False, rolling=0.1, mu=0.5)
    tilted.state.angular_velocity[0] = (0.0, 10.0 / math.sqrt(2), 10.0 / math.sqrt(2))
    tilted.advance(2000)
    assert np.linalg.norm(tilted.state.angular_velocity[0]) < 9.5
