"""Synthetic beds that know the answer (drumflow.measure.synthetic): a Poisson bed below a plane at
angle theta, solid-body rotation below the layer and a linear downhill profile u_t = gamma
(delta_0 - zeta) above it, so that the lab-frame velocity along the surface changes sign exactly at
depth delta_0. The measurement must give theta within 0.3 deg, delta_0 within one particle diameter,
the zero-velocity line at distance delta_0 below the surface line, and the other fields' analytic
values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drumflow.core.frames import DrumGeometry, ParticleFrames, make_frame
from drumflow.measure.measure import analyse_particles
from drumflow.measure.synthetic import layer_flux_m2_s, surface_offset_m, synthetic_bed

R, L, D = 0.075, 0.03, 0.002


def _measure(frames, omega=1.0, **kw):
    return analyse_particles(frames, DrumGeometry(R, length_m=L, omega_rad_s=omega), **kw)


@pytest.mark.parametrize("angle,fill,depth,seed", [(25.0, 0.3, 0.008, 1), (32.0, 0.35, 0.01, 2), (40.0, 0.25, 0.012, 3)])
def test_plane_bed_angle_depth_and_zero_line(angle, fill, depth, seed):
    frames = synthetic_bed(R, L, fill, angle, D, 1.0, depth, 0.3, n_frames=3, seed=seed)
    m = _measure(frames)
    mt = m.metrics
    # analytic: the plane's angle, both definitions
    assert abs(mt["angle_of_repose_fit_deg"] - angle) < 0.3
    assert abs(mt["angle_of_repose_max_local_deg"] - angle) < 1.5
    assert mt["angle_of_repose_max_local_deg"] >= mt["angle_of_repose_fit_deg"] - 0.3
    # the zero-velocity depth delta_0 on every station and its maximum (001 definition)
    assert abs(mt["flowing_depth_m"] - depth) < D
    assert abs(mt["flowing_depth_centre_m"] - depth) < D
    # zero-velocity line: at distance delta_0 below the plane (signed distance from the plane)
    a = math.radians(angle)
    c = surface_offset_m(R, fill)
    zeta = -(m.layer.zero_line_x * -math.sin(a) + m.layer.zero_line_y * math.cos(a) + c)
    assert len(zeta) > 20
    assert np.all(np.abs(zeta - depth) < D)
    # the surface rises towards +x for positive omega, no S
    assert mt["surface_rises_towards"] == "+x"
    assert not mt["surface_s_shaped"]
    assert mt["regime"] == "rolling"
    # the plane is where it was put: half-chord sqrt(R^2 - c^2)
    assert abs(mt["surface_half_chord_m"] - math.sqrt(R * R - c * c)) < D
    assert abs(mt["fill_measured"] - fill) < 0.02


def test_kinematic_flux_and_surface_velocity():
    # downhill flux through the centre normal = U_s delta_0 / 2 (bulk volume per unit length)
    us, depth = 0.3, 0.01
    m = _measure(synthetic_bed(R, L, 0.3, 32.0, D, 1.0, depth, us, n_frames=3, seed=5))
    kb = m.metrics["kinematic_balance"]
    assert kb["flux_down_m2_s"] == pytest.approx(layer_flux_m2_s(depth, us), rel=0.05)
    c = surface_offset_m(R, 0.3)
    assert kb["omega_L2_over_2_m2_s"] == pytest.approx(0.5 * (R * R - c * c), rel=0.05)
    # surface velocity: U_s at the surface, less the kernel's one-sided average (<= gamma w / sqrt(2 pi) ~ 0.025)
    assert 0.25 < m.metrics["surface_velocity_max_m_s"] <= us + 0.01


def test_s_shaped_surface_is_cascading_and_flat_is_not():
    flat = _measure(synthetic_bed(R, L, 0.3, 32.0, D, 1.0, 0.01, 0.3, n_frames=2, seed=7))
    s = _measure(synthetic_bed(R, L, 0.3, 32.0, D, 1.0, 0.01, 0.3, s_amplitude_m=0.004, n_frames=2, seed=7))
    assert abs(flat.metrics["surface_s_index_deg"]) < 2.0
    assert s.metrics["surface_s_index_deg"] > 10.0
    assert s.metrics["surface_s_shaped"] and s.metrics["regime"] == "cascading"
    assert flat.metrics["regime"] == "rolling"


def test_negative_omega_mirrors_the_bed():
    # mirror x -> -x of the bed with omega -> -omega: same angle and depth, surface rises towards -x
    fr = synthetic_bed(R, L, 0.3, 30.0, D, 1.0, 0.01, 0.3, n_frames=2, seed=9)
    mirrored = ParticleFrames(tuple(
        make_frame(f.time, f.id, f.position * [-1, 1, 1], f.velocity * [-1, 1, 1], f.radius, f.type) for f in fr.frames))
    a, b = _measure(fr, 1.0), _measure(mirrored, -1.0)
    assert b.metrics["surface_rises_towards"] == "-x"
    assert b.metrics["angle_of_repose_deg"] == pytest.approx(a.metrics["angle_of_repose_deg"], abs=0.05)
    assert b.metrics["flowing_depth_m"] == pytest.approx(a.metrics["flowing_depth_m"], abs=D / 4)


def test_granular_temperature_and_shear_rate_in_the_layer():
    # fluctuations of variance theta0 per component in the layer -> theta = theta0 (004 eq 20);
    # shear rate of u_t = gamma (delta0 - zeta) -> gamma; solid-body rotation -> 0
    theta0, us, depth = 1e-3, 0.3, 0.01
    m = _measure(synthetic_bed(R, L, 0.3, 32.0, D, 1.0, depth, us, n_frames=4, seed=11, temperature_m2_s2=theta0))
    cl = m.layer.centre
    mid = (cl.depth > cl.surface_depth + 1.5 * D) & (cl.depth < cl.surface_depth + depth - 1.5 * D)
    assert np.median(cl.theta[mid]) == pytest.approx(theta0, rel=0.25)
    deep = cl.depth > cl.surface_depth + depth + 5 * D
    assert np.median(cl.theta[deep]) < 0.05 * theta0
    f = m.fields
    from scipy import ndimage
    ix, iy = f.grid.to_index(cl.x, cl.y)
    g = ndimage.map_coordinates(np.nan_to_num(f.shear_rate), [ix, iy], order=1)
    assert np.median(g[mid]) == pytest.approx(us / depth, rel=0.2)
    deeper = cl.depth > cl.surface_depth + depth + 8 * D
    deeper &= cl.phi > 0.9 * m.phi_bulk
    assert np.median(g[deeper]) < 0.1 * us / depth


def test_zone_fractions_of_a_rolling_bed():
    # sliding layer = the material above the zero-velocity line: its area share of the segment
    # is about 2 L delta_0 / (fill pi R^2) for a thin layer
    depth, fill = 0.01, 0.3
    m = _measure(synthetic_bed(R, L, fill, 32.0, D, 1.0, depth, 0.3, n_frames=2, seed=13))
    z = m.metrics["zone_mass_fractions"]
    assert sum(z.values()) == pytest.approx(1.0)
    c = surface_offset_m(R, fill)
    # area between the chord and a parallel line delta_0 below it, inside the circle
    y = np.linspace(-R, R, 4001)
    chord_len = 2 * np.sqrt(np.clip(R * R - y * y, 0, None))
    sel = (y <= -c) & (y > -c - depth)
    share = np.trapezoid(chord_len * sel, y) / (fill * math.pi * R * R)
    assert z["sliding_layer"] == pytest.approx(share, abs=0.06)
    assert z["quasi_solid"] > 0.55
    # a rolling bed has no detached material: no non-free fall (zone II)
    assert z["free_fall"] < 0.005
