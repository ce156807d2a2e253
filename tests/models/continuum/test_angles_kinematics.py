"""Degrees -> radians in one place, and the strain-rate invariants (hand values in comments)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from drumflow.models.continuum.closures import angles, kinematics


def test_deg_to_rad_scalar_and_array():
    # 180 deg = pi, 90 deg = pi/2, 28.5 deg = 0.497419 rad (28.5 * 3.14159265 / 180)
    assert angles.deg_to_rad(180.0) == pytest.approx(math.pi, rel=1e-15)
    out = angles.deg_to_rad(np.array([90.0, 28.5]))
    assert out == pytest.approx([math.pi / 2, 0.4974188368], rel=1e-9)


def test_friction_angle_refuses_values_that_are_not_degrees():
    with pytest.raises(ValueError, match="degrees"):
        angles.friction_angle_rad(0.4974)  # a value already in radians
    with pytest.raises(ValueError):
        angles.friction_angle_rad(95.0)
    # sin(28.5 deg) = 0.4771588, tan(20.8 deg) = 0.3798644
    assert angles.sin_friction_angle(28.5) == pytest.approx(0.4771587603, rel=1e-9)
    assert angles.tan_friction_angle(20.8) == pytest.approx(0.3798644, rel=1e-6)


def test_shear_rate_simple_shear_rotation_compression():
    # simple shear u = G y, G = 4: gamma_dot = G = 4, I_2D = G^2/4 = 4, D':D' = G^2/2 = 8
    assert kinematics.shear_rate(0.0, 4.0, 0.0, 0.0) == pytest.approx(4.0)
    assert kinematics.second_invariant_deviator(0.0, 4.0, 0.0, 0.0) == pytest.approx(4.0)
    assert kinematics.strain_rate_squared(0.0, 4.0, 0.0, 0.0) == pytest.approx(8.0)
    # rigid rotation (du/dy = 1, dv/dx = -1): no strain
    assert kinematics.shear_rate(0.0, 1.0, -1.0, 0.0) == pytest.approx(0.0, abs=1e-15)
    # uniaxial compression du/dx = -a, a = 3: D' = diag(-2, 1, 1), 2 D':D' = 12 -> sqrt(12)
    assert kinematics.shear_rate(-3.0, 0.0, 0.0, 0.0) == pytest.approx(math.sqrt(12.0))


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-10, 10), min_size=4, max_size=4),
    st.floats(0, 2 * math.pi),
)
def test_shear_rate_is_frame_invariant(grad, angle):
    L = np.array([[grad[0], grad[1]], [grad[2], grad[3]]])  # L_ij = du_i/dx_j
    c, s = math.cos(angle), math.sin(angle)
    R = np.array([[c, -s], [s, c]])
    Lr = R @ L @ R.T
    a = kinematics.shear_rate(L[0, 0], L[0, 1], L[1, 0], L[1, 1])
    b = kinematics.shear_rate(Lr[0, 0], Lr[0, 1], Lr[1, 0], Lr[1, 1])
    assert b == pytest.approx(a, rel=1e-9, abs=1e-9)
