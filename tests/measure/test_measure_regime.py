"""Regime detected from the flow itself, on beds built to be in one regime: flat rolling surface,
S-shaped cascading surface (test_measure_flow), detached grains (cataracting), a ring on the wall
(centrifuging), a bed not turning with the drum (slipping), intermittent avalanches (slumping)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drumflow.core.frames import DrumGeometry, ParticleFrames, make_frame
from drumflow.measure.measure import analyse_particles
from drumflow.measure.synthetic import surface_offset_m, synthetic_bed

R, L, D = 0.075, 0.03, 0.002
GEOM = DrumGeometry(R, length_m=L, omega_rad_s=1.0)


def test_ring_on_the_wall_is_centrifuging():
    rng = np.random.default_rng(1)
    n = 12000
    r = rng.uniform(R - 3 * D, R - 0.5 * D, n)
    a = rng.uniform(0, 2 * math.pi, n)
    x, y = r * np.cos(a), r * np.sin(a)
    om = 12.0
    f = make_frame(0.0, None, np.column_stack([x, y, rng.uniform(-L / 2 + D / 2, L / 2 - D / 2, n)]),
                   np.column_stack([-om * y, om * x, np.zeros(n)]), D / 2)
    m = analyse_particles(ParticleFrames((f,)), DrumGeometry(R, length_m=L, omega_rad_s=om))
    assert m.metrics["regime"] == "centrifuging"
    assert m.metrics["regime_evidence"]["wall_ring_coverage"] > 0.9


def test_detached_grains_are_cataracting():
    base = synthetic_bed(R, L, 0.3, 35.0, D, 1.0, 0.01, 0.3, n_frames=2, seed=2)
    rng = np.random.default_rng(2)
    frames = []
    for f in base.frames:
        k = int(0.05 * f.n)  # 5 % of the grains in flight in the free board, well above the surface
        xf = rng.uniform(-0.02, 0.04, k)
        yf = rng.uniform(0.0, 0.04, k)
        pos = np.vstack([f.position, np.column_stack([xf, yf, rng.uniform(-0.01, 0.01, k)])])
        vel = np.vstack([f.velocity, np.column_stack([-0.5 * np.ones(k), -np.ones(k), np.zeros(k)])])
        frames.append(make_frame(f.time, None, pos, vel, D / 2))
    m = analyse_particles(ParticleFrames(tuple(frames)), GEOM)
    assert m.metrics["regime"] == "cataracting"
    assert m.metrics["regime_evidence"]["detached_fraction"] > 0.02
    plain = analyse_particles(base, GEOM)
    assert plain.metrics["regime"] == "rolling" and plain.metrics["regime_evidence"]["detached_fraction"] < 0.005
    # the grains in flight are zone II (non-free fall): about their 5 % of the mass (the coarse
    # graining spreads a few of them below 3 d, a few of the bed's fringe lie above), the rolling
    # bed alone has none
    assert m.metrics["zone_mass_fractions"]["free_fall"] == pytest.approx(0.05 / 1.05, abs=0.01)
    assert plain.metrics["zone_mass_fractions"]["free_fall"] < 0.005


def test_bed_not_turning_is_slipping():
    base = synthetic_bed(R, L, 0.3, 25.0, D, 1.0, 0.01, 0.3, n_frames=1, seed=3)
    f = base.frames[0]
    still = make_frame(0.0, f.id, f.position, np.zeros_like(f.velocity), f.radius)
    assert analyse_particles(ParticleFrames((still,)), GEOM).metrics["regime"] == "slipping"


def test_intermittent_avalanches_are_slumping():
    # 8 frames alternating: a bed at rest in the drum frame at 30 deg, an avalanche at 36 deg
    frames = []
    for k in range(8):
        avalanche = k % 2 == 1
        fr = synthetic_bed(R, L, 0.3, 36.0 if avalanche else 30.0, D, 0.05, 0.01, 0.3 if avalanche else 0.0001,
                           n_frames=1, seed=10 + k)
        f = fr.frames[0]
        frames.append(make_frame(0.5 * k, f.id, f.position, f.velocity, f.radius))
    m = analyse_particles(ParticleFrames(tuple(frames)), DrumGeometry(R, length_m=L, omega_rad_s=0.05))
    ev = m.metrics["regime_evidence"]
    assert m.metrics["regime"] == "slumping", ev
    assert ev["angle_frame_std_deg"] > 1.0 and ev["surface_velocity_cv"] > 0.5
    assert m.metrics["angle_of_repose_frame_std_deg"] > 2.5  # the 6 deg saw tooth: std ~ 3.2 deg


def test_zones_of_a_centrifuged_ring_are_quasi_solid():
    rng = np.random.default_rng(5)
    n = 12000
    r = rng.uniform(R - 3 * D, R - 0.5 * D, n)
    a = rng.uniform(0, 2 * math.pi, n)
    x, y = r * np.cos(a), r * np.sin(a)
    f = make_frame(0.0, None, np.column_stack([x, y, rng.uniform(-L / 2 + D / 2, L / 2 - D / 2, n)]),
                   np.column_stack([-12 * y, 12 * x, np.zeros(n)]), D / 2)
    m = analyse_particles(ParticleFrames((f,)), DrumGeometry(R, length_m=L, omega_rad_s=12.0))
    # the ring is one rigid body turning with the drum: all of it is zone I
    z = m.metrics["zone_mass_fractions"]
    assert z["quasi_solid"] > 0.97 and z["sliding_layer"] < 0.01


def test_inputs_of_the_analytic_pattern_are_measured():
    # plane at 40 deg, fill 0.35: A = upper chord end, alpha_l = its elevation; the layer base
    # (where the flow joins the solid body, 000's O3) lies at zeta_b = (gamma delta0 + omega c)/(gamma - omega)
    angle, fill, depth, us = 40.0, 0.35, 0.01, 0.3
    m = analyse_particles(synthetic_bed(R, L, fill, angle, D, 1.0, depth, us, n_frames=2, seed=21), GEOM).metrics
    a = math.radians(angle)
    c = surface_offset_m(R, fill)
    half = math.sqrt(R * R - c * c)
    xa = -c * -math.sin(a) + half * math.cos(a)
    ya = -c * math.cos(a) + half * math.sin(a)
    inputs = m["pattern_inputs"]
    assert inputs["lifting_angle_deg"] == pytest.approx(math.degrees(math.atan2(ya, xa)), abs=0.6)
    gamma = us / depth
    zeta_b = (gamma * depth + 1.0 * c) / (gamma - 1.0)
    assert len(inputs["sections"]) == 2
    for sc in inputs["sections"]:
        assert sc["thickness_m"] == pytest.approx(zeta_b, abs=D)
        assert sc["angle_deg"] == pytest.approx(angle, abs=3.0)
    # the analytic model builds its pattern from them (internal friction = the measured angle)
    assert "pattern_note" not in m
    assert sum(m["pattern_zone_mass_fractions"].values()) == pytest.approx(1.0, abs=1e-6)
