"""How the rotating drum wall grips a single sphere, against the answers of rigid-body mechanics.

One sphere (radius a, mass m, I = 2/5 m a^2) in a drum turning at Omega about +z, gravity -g y,
Hertz-Mindlin with spring history, CDT rolling resistance (mu_r = 0: none). The angle theta of the
sphere is measured from the bottom of the drum towards +x, the side the wall carries it up; at the
bottom the wall moves at V = Omega R along +x.

* a. Ball on a moving belt: released at rest at the bottom, the sphere slides; friction mu F_n
  accelerates the centre at mu g and spins it up at 5/2 mu g / a, so the slip V - (u + a w) falls at
  7/2 mu g and the sphere sticks at t* = 2 V / (7 mu g) with u = 2 V / 7 and a w = 5 V / 7: it then
  rolls with its contact point moving with the wall.
* b. Rolling resistance: rolling in place on the wall (centre at rest, contact point moving with the
  wall) the sphere needs the friction force F_t = m g sin(theta) to balance gravity, and its torque
  F_t l (lever l = a - delta/2, the code's) to balance the CDT torque mu_r F_n,el R* (R* = a against a
  wall, F_n,el = m g cos(theta) at rest):  tan(theta) = mu_r a / l.
* c. A sphere that cannot roll with the wall -- its rotation locked, or a CDT torque above what the
  friction can balance (mu_r a > mu_w l) -- slides on the wall: kinetic friction mu_w F_n against
  gravity, tan(theta) = mu_w. With CDT the spin is held where the rolling torque changes sign: at the
  drum's Omega (drumflow takes the wall's spin out of the rolling angular velocity).
* d. Ball on a turntable (a rotating end wall as the floor, gravity towards it): rolling without
  slip, the centre's velocity turns at 2/7 Omega, so the sphere orbits at constant speed.

The Hertz overlap at rest is set from the start (delta of F_n = m g cos theta) so that the normal
direction is quiet. The engine's first force evaluation, before any step, has no spring yet and
applies the tangential dashpot alone (as LIGGGHTS's setup pass does); with e = 0.9 its half-kick is
below 0.3 % of the belt's t* and is inside the tolerances.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from drumflow.models.dem.contact.parameters import normal_code, pack_parameters, rolling_code, tangential_code
from drumflow.models.dem.contact.time_scales import rayleigh_time_step
from drumflow.models.dem.engine import Engine, EngineConfig
from drumflow.models.dem.state import ParticleState
from drumflow.models.dem.walls.end_walls import ROTATING

G = 9.81
RHO = 2500.0
NU = 0.3
E = 1e8  # stiff enough: the static overlap is 2e-4 a
A = 2e-3  # sphere radius [m]
MASS = RHO * 4.0 / 3.0 * math.pi * A**3
#: the empty spring of a new contact takes up its load within a few tangential periods (0.1 ms), a
#: micro-slip of F_t / k_t ~ 1e-8 m; the no-slip checks start after this
SPRING_LOADED_S = 0.01


def static_overlap(force):
    """Hertz overlap of a sphere pressed on a wall of its own material by ``force``."""
    e_star = 1.0 / (2 * (1 - NU**2) / E)
    return (force / (4.0 / 3.0 * e_star * math.sqrt(A))) ** (2.0 / 3.0)


def lever(delta):
    """The lever arm the engine uses for a wall contact, a - delta/2."""
    return A - 0.5 * delta


def sphere_in_drum(*, radius, omega, mu_w, mu_r=0.0, theta=0.0, spin=0.0, velocity=(0.0, 0.0, 0.0),
                   restitution=0.9, length=0.05, position=None, gravity=(0.0, -G, 0.0)):
    """An engine with one sphere on the drum wall at angle ``theta`` from the bottom (or at
    ``position``), spin ``spin`` about z; rotating end walls (far from the sphere unless placed on one)."""
    if position is None:
        rc = radius - A + static_overlap(MASS * G * math.cos(theta))
        position = (rc * math.sin(theta), -rc * math.cos(theta), 0.5 * length)
    st = ParticleState.from_spheres([position], A, RHO, velocity=[velocity], angular_velocity=[(0.0, 0.0, spin)])
    common = dict(youngs_modulus_pa=E, poisson_ratio=NU, restitution=restitution, friction=mu_w,
                  rolling_friction=mu_r)
    pp = pack_parameters(**common)
    pw = pack_parameters(**common, wall=True)
    dt = rayleigh_time_step(A, RHO, E, NU, 0.1)
    # CDT throughout (mu_r = 0 switches it off): one compiled combination of laws for every test here
    cfg = EngineConfig(normal_code("hertz", False), tangential_code("mindlin"), rolling_code("cdt"), ROTATING, pp,
                       pw, radius, length, omega, dt, 0.5 * A, gravity=gravity)
    return Engine(cfg, st)


def angle(eng):
    x, y = eng.state.position[0, :2]
    return math.atan2(x, -y)


def contact_slip(eng, radius, omega):
    """Tangential velocity of the sphere's contact point (at l from the centre along the outward
    radius: u + l w_z) relative to the wall there (Omega R) [m/s]; positive: faster than the wall."""
    st = eng.state
    x, y = st.position[0, :2]
    r = math.hypot(x, y)
    tx, ty = -y / r, x / r  # direction of the wall's motion
    u = st.velocity[0, 0] * tx + st.velocity[0, 1] * ty
    delta = r + A - radius
    return u + lever(delta) * st.angular_velocity[0, 2] - omega * radius


def run_sampled(eng, t_end, every):
    """Advance to t_end, calling the engine ``every`` steps; returns the samples of (t, x, v, w)."""
    out = []
    while eng.time < t_end:
        eng.advance(every)
        st = eng.state
        out.append((eng.time, st.position[0].copy(), st.velocity[0].copy(), st.angular_velocity[0].copy()))
    return out


# --------------------------------------------------------------------------- a. ball on a moving belt
def test_sphere_released_on_turning_wall_slides_then_rolls_at_two_sevenths_of_wall_speed():
    """R = 1 m, V = 0.1 m/s, mu = 0.5: u(t) = mu g t up to t* = 2V/(7 mu g) = 5.8 ms, then 2V/7 with
    a w = 5V/7. Checked: the speed history to 0.5 % of 2V/7 (2 % while the spring rings after t*), the
    slip-phase accelerations to 0.5 %, the stick time to 2 %, the rolling speed and spin to 0.5 %, the
    contact point moving with the wall after t*."""
    R, V, mu = 1.0, 0.1, 0.5
    eng = sphere_in_drum(radius=R, omega=V / R, mu_w=mu)
    t_star = 2 * V / (7 * mu * G)
    u_roll = 2 * V / 7
    samples = run_sampled(eng, 3 * t_star, 10)
    t = np.array([s[0] for s in samples])
    u = np.array([s[2][0] for s in samples])
    w = np.array([s[3][2] for s in samples])
    expected = np.minimum(mu * G * t, u_roll)
    error = np.abs(u - expected)
    # after t* the Mindlin spring lets go of the sliding load mu m g and rings: amplitude about
    # mu g / omega_t, omega_t = sqrt(7/2 k_t / m) = 1e4 rad/s, i.e. 1.6 % of 2V/7, decaying over ~t*
    ringing = (t > t_star) & (t < 2 * t_star)
    assert np.max(error[~ringing]) < 0.005 * u_roll
    assert np.max(error) < 0.02 * u_roll
    # sliding: the friction mu m g drives the centre (fit over the slip phase)
    slip = (t > 0.1 * t_star) & (t < 0.9 * t_star)
    accel = np.polyfit(t[slip], u[slip], 1)[0]
    assert accel == pytest.approx(mu * G, rel=0.005)
    # ... and spins the sphere up at 5/2 mu g / a (in drumflow's sign: +z at the bottom of a drum turning +z)
    spin_rate = np.polyfit(t[slip], w[slip], 1)[0]
    assert spin_rate == pytest.approx(2.5 * mu * G / lever(static_overlap(MASS * G)), rel=0.005)
    # sticks at t*: the slip V - (u + l w) reaches zero
    slip_speed = V - (u + lever(static_overlap(MASS * G)) * w)
    t_stick = t[np.argmax(slip_speed < 1e-3 * V)]
    assert t_stick == pytest.approx(t_star, rel=0.02)
    # then rolls with the wall: centre at 2V/7, a w = 5V/7 (the climb of 0.4 mm up a 1 m drum slows it by < 0.1 %)
    late = t > 2 * t_star
    assert np.mean(u[late]) == pytest.approx(u_roll, rel=0.005)
    assert np.mean(w[late]) * A == pytest.approx(5 * V / 7, rel=0.005)
    assert abs(contact_slip(eng, R, V / R)) < 1e-3 * V


# --------------------------------------------------------------------------- b. rolling resistance
def test_sphere_with_rolling_resistance_rolls_in_place_at_tan_theta_mu_r():
    """R = 5 cm, Omega = 2 rad/s, mu_r = 0.1, mu_w = 0.5: started at the analytic angle, rolling in place
    (centre at rest, contact point moving with the wall), the sphere stays there for one pendulum period
    2 pi sqrt(7 (R - a) / (5 g)) = 0.52 s: theta within 0.1 % of atan(mu_r a / l) (an engine whose
    equilibrium were elsewhere by d would swing by 2 d about it), the centre still, no slip."""
    R, omega, mu_r = 0.05, 2.0, 0.1
    delta = static_overlap(MASS * G / math.sqrt(1 + mu_r**2))
    theta = math.atan(mu_r * A / lever(delta))
    eng = sphere_in_drum(radius=R, omega=omega, mu_w=0.5, mu_r=mu_r, theta=theta,
                         spin=omega * R / lever(delta))
    period = 2 * math.pi * math.sqrt(7 * (R - A) / (5 * G))
    worst_angle = worst_slip = worst_speed = 0.0
    while eng.time < period:
        eng.advance(50)
        worst_angle = max(worst_angle, abs(angle(eng) - theta))
        worst_speed = max(worst_speed, float(np.linalg.norm(eng.state.velocity[0])))
        if eng.time > SPRING_LOADED_S:
            worst_slip = max(worst_slip, abs(contact_slip(eng, R, omega)))
    assert worst_angle < 0.001 * theta
    assert worst_slip < 1e-4 * omega * R
    assert worst_speed < 1e-3 * omega * R


def test_sphere_with_rolling_resistance_released_at_bottom_swings_about_tan_theta_mu_r():
    """The same drum, the sphere released at the bottom rolling in place: it rolls up and swings,
    without slipping, between the bottom and about twice the equilibrium angle; the midpoint of the
    swing is atan(mu_r a / l) to 1 %, its top 2 theta to 1.5 % (the centripetal part of F_n, which the
    CDT torque follows, shifts both up by about 0.5 % here)."""
    R, omega, mu_r = 0.05, 2.0, 0.1
    delta = static_overlap(MASS * G)
    theta = math.atan(mu_r * A / lever(delta))
    eng = sphere_in_drum(radius=R, omega=omega, mu_w=0.5, mu_r=mu_r, spin=omega * R / lever(delta))
    period = 2 * math.pi * math.sqrt(7 * (R - A) / (5 * G))
    angles = []
    worst_slip = 0.0
    while eng.time < 1.1 * period:
        eng.advance(20)
        angles.append(angle(eng))
        if eng.time > SPRING_LOADED_S:
            worst_slip = max(worst_slip, abs(contact_slip(eng, R, omega)))
    hi, lo = max(angles), min(angles)
    assert 0.5 * (hi + lo) == pytest.approx(theta, rel=0.01)
    assert hi == pytest.approx(2 * theta, rel=0.015)
    assert worst_slip < 1e-3 * omega * R


# --------------------------------------------------------------------------- c. slipping on the wall
@pytest.mark.parametrize("how", ["rotation_locked", "rolling_resistance_above_friction"])
def test_sphere_that_cannot_roll_slides_on_wall_at_tan_theta_mu_w(how):
    """R = 5 cm, Omega = 2 rad/s, mu_w = 0.2: placed at atan(mu_w), at rest, the sphere slides on the wall
    (slip about Omega R) and stays at that angle to 0.2 % for a pendulum period 2 pi sqrt((R - a) / g)
    = 0.44 s. With CDT, mu_r = 0.4 > mu_w l / a, the spin is held at the drum's Omega (where the
    relative angular velocity the CDT acts on changes sign) to 1 %."""
    R, omega, mu_w = 0.05, 2.0, 0.2
    theta = math.atan(mu_w)
    if how == "rotation_locked":
        eng = sphere_in_drum(radius=R, omega=omega, mu_w=mu_w, theta=theta)
        eng.state.inv_inertia[:] = 0.0
    else:
        eng = sphere_in_drum(radius=R, omega=omega, mu_w=mu_w, mu_r=0.4, theta=theta, spin=omega)
    period = 2 * math.pi * math.sqrt((R - A) / G)
    worst_angle = worst_speed = 0.0
    spins = []
    while eng.time < period:
        eng.advance(50)
        worst_angle = max(worst_angle, abs(angle(eng) - theta))
        worst_speed = max(worst_speed, float(np.linalg.norm(eng.state.velocity[0])))
        spins.append(eng.state.angular_velocity[0, 2])
    assert worst_angle < 0.002 * theta
    assert worst_speed < 1e-3 * omega * R
    assert contact_slip(eng, R, omega) < -0.9 * omega * R  # the wall slides under it
    if how == "rotation_locked":
        assert np.all(np.array(spins) == 0.0)
    else:
        assert np.mean(spins) == pytest.approx(omega, rel=0.01)


# --------------------------------------------------------------------------- d. the rotating end walls
@pytest.mark.parametrize("side", [0, 1])
def test_sphere_on_rotating_end_wall_orbits_at_two_sevenths_of_the_wall_rate(side):
    """An end wall as a turntable (z = 0 with gravity -g z; z = L, upside down, with +g z), Omega =
    10 rad/s, mu = 0.5, sphere released at rest at r0 = 4 cm: after the slip phase (about
    2 Omega r0 / (7 mu g) = 23 ms) it rolls without slip and its velocity turns at 2/7 Omega (to 0.5 %)
    at constant speed (to 0.5 %): v' = 2/7 Omega z x v whichever side the wall is on."""
    R, omega, r0, length = 0.1, 10.0, 0.04, 0.05
    below = 1.0 if side == 0 else -1.0  # the contact point is l below (+1) or above (-1) the centre
    z0 = A - static_overlap(MASS * G) if side == 0 else length - A + static_overlap(MASS * G)
    eng = sphere_in_drum(radius=R, omega=omega, mu_w=0.5, length=length, gravity=(0.0, 0.0, -below * G),
                         position=(r0, 0.0, z0))
    samples = run_sampled(eng, 0.4, 50)
    t = np.array([s[0] for s in samples])
    x = np.array([s[1] for s in samples])
    v = np.array([s[2] for s in samples])
    w = np.array([s[3] for s in samples])
    late = t > 0.1
    heading = np.unwrap(np.arctan2(v[late, 1], v[late, 0]))
    rate = np.polyfit(t[late], heading, 1)[0]
    assert rate == pytest.approx(2.0 / 7.0 * omega, rel=0.005)
    speed = np.hypot(v[late, 0], v[late, 1])
    assert np.ptp(speed) < 0.005 * np.mean(speed)
    # rolling without slip: the contact point (v + w x (-/+ l z)) moves with the turntable
    li = lever(static_overlap(MASS * G))
    cpx = v[late, 0] - below * li * w[late, 1]
    cpy = v[late, 1] + below * li * w[late, 0]
    wall_x, wall_y = -omega * x[late, 1], omega * x[late, 0]
    assert np.max(np.hypot(cpx - wall_x, cpy - wall_y)) < 1e-3 * np.mean(speed)
