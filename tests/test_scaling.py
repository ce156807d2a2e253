"""Scalings of 001: theta_ave, the Table I data and fit, the segment geometry, the flowing-layer estimate."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats
from scipy.integrate import cumulative_trapezoid, trapezoid

from drumflow.models.analytic.scaling import (
    CHEN2024_TABLE_I,
    angle_of_repose_estimate_rad,
    fit_angle_scaling,
    flowing_depth_estimate_m,
    flowing_layer_estimate,
    half_chord_m,
    inertial_number_from_angle,
    segment_half_angle_rad,
    table_i_entry,
    table_i_fit,
    theta_ave_rad,
)
from drumflow.case.materials import get_fluid, get_material
from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.core.numbers import froude_modified, rpm_to_rad_s

GLASS = get_material("glass")
AIR = get_fluid("air")
WATER = get_fluid("water")


def test_theta_ave_of_001_glass():
    # Fig. 5 caption: atan((0.38 + 0.64)/2) = atan(0.51) = 27.0216 deg
    assert theta_ave_rad(0.38, 0.64) == pytest.approx(math.atan(0.51), rel=1e-15)
    assert math.degrees(theta_ave_rad(0.38, 0.64)) == pytest.approx(27.0216, abs=1e-4)
    with pytest.raises(ValueError, match="mu_d"):
        theta_ave_rad(0.6, 0.4)


def test_table_i_holds_001s_data():
    assert len(CHEN2024_TABLE_I) == 18
    by_key = {(r.material, r.condition, r.rotation_speed_rpm): r for r in CHEN2024_TABLE_I}
    assert by_key[("pom", "submerged", 20.0)].angle_of_repose_deg == 49.9
    assert by_key[("steel", "dry", 5.0)].angle_of_repose_deg == 28.6
    assert by_key[("glass", "submerged", 10.0)].angle_of_repose_deg == 36.0
    pom_water = by_key[("pom", "submerged", 20.0)]
    assert (pom_water.particle_density_kg_m3, pom_water.fluid_density_kg_m3) == (1382.0, 997.8)
    assert (pom_water.mu_s, pom_water.mu_d) == (0.39, 0.72)  # Table III
    # the hand value of test_numbers, 0.347320 at g = 9.81, at the default g = 9.80665: * sqrt(9.81/9.80665)
    assert pom_water.froude_modified == pytest.approx(0.347379, rel=1e-5)
    assert by_key[("glass", "dry", 10.0)].fluid == "air"


def test_fit_recovers_known_coefficients_exactly():
    x = np.array([0.05, 0.1, 0.2, 0.35, 0.6])
    theta_ave = np.array([0.5, 0.45, 0.48, 0.52, 0.47])
    theta_m = theta_ave * (0.93 + 1.75 * x)
    fit = fit_angle_scaling(x, theta_m, theta_ave)
    assert fit.intercept == pytest.approx(0.93, abs=1e-13)
    assert fit.slope == pytest.approx(1.75, abs=1e-12)
    assert fit.r_squared == pytest.approx(1.0, abs=1e-13)
    assert max(abs(r) for r in fit.residuals) < 1e-13
    assert fit.slope_stderr < 1e-12 and fit.n_points == 5


def test_fit_statistics_match_scipy():
    rng = np.random.default_rng(7)
    x = rng.uniform(0.05, 0.6, 30)
    y = 1.05 + 2.0 * x + rng.normal(0, 0.03, 30)
    fit = fit_angle_scaling(x, y * 0.5, 0.5)  # theta_ave scalar broadcast
    ref = stats.linregress(x, y)
    assert fit.slope == pytest.approx(ref.slope, rel=1e-12)
    assert fit.intercept == pytest.approx(ref.intercept, rel=1e-12)
    assert fit.slope_stderr == pytest.approx(ref.stderr, rel=1e-10)
    assert fit.intercept_stderr == pytest.approx(ref.intercept_stderr, rel=1e-10)
    assert fit.r_squared == pytest.approx(ref.rvalue**2, rel=1e-12)


def test_fit_rejects_bad_input():
    with pytest.raises(ValueError, match="froude_modified_values"):
        fit_angle_scaling([0.1, 0.2], [0.5, 0.6], 0.5)
    with pytest.raises(ValueError, match="froude_modified_values"):
        fit_angle_scaling([0.1, 0.1, 0.1], [0.5, 0.6, 0.7], 0.5)


def test_table_i_fit_is_the_documented_collapse():
    # 001 Fig. 5(a): theta_m/theta_ave rises linearly with Fr*. Refitted on the 18 Table I angles:
    # a = 1.0653 +- 0.0199, b = 2.0526 +- 0.1306, R^2 = 0.9391 (docs/models/analytic.md).
    fit = table_i_fit()
    assert fit.n_points == 18
    assert fit.slope > 0 and fit.slope > 5 * fit.slope_stderr
    assert 0.0 < fit.r_squared <= 1.0
    assert (fit.intercept, fit.slope, fit.r_squared) == pytest.approx((1.0653, 2.0526, 0.9391), abs=5e-4)
    assert len(fit.residuals) == 18 and fit.to_dict()["n_points"] == 18


def test_angle_estimate_uses_the_fit():
    omega = rpm_to_rad_s(10.0)
    fr_star = froude_modified(omega, 0.075, 2363.0, 997.8)
    expected = math.atan(0.51) * (1.2 + 0.5 * fr_star)
    value = angle_of_repose_estimate_rad(omega, 0.075, 2363.0, 997.8, 0.38, 0.64, coefficients=(1.2, 0.5))
    assert value == pytest.approx(expected, rel=1e-14)
    fit = table_i_fit()
    default = angle_of_repose_estimate_rad(omega, 0.075, 2363.0, 997.8, 0.38, 0.64)
    assert default == pytest.approx(math.atan(0.51) * (fit.intercept + fit.slope * fr_star), rel=1e-14)
    # 001 glass submerged at 10 rpm measured 36.0 deg; the collapse line gives it within 1 deg
    assert math.degrees(default) == pytest.approx(36.0, abs=1.0)


def test_segment_half_angle_known_points():
    assert segment_half_angle_rad(0.5) == pytest.approx(math.pi / 2, abs=1e-14)
    assert segment_half_angle_rad(0.0) == 0.0
    assert segment_half_angle_rad(1.0) == pytest.approx(math.pi, abs=1e-14)
    assert half_chord_m(0.075, 0.5) == pytest.approx(0.075, rel=1e-14)
    with pytest.raises(ValueError, match="fill"):
        segment_half_angle_rad(1.5)


@settings(max_examples=200)
@given(st.floats(min_value=1e-6, max_value=1 - 1e-6))
def test_segment_area_equation_and_symmetry(fill):
    eps = segment_half_angle_rad(fill)
    assert 2 * eps - math.sin(2 * eps) == pytest.approx(2 * math.pi * fill, rel=1e-12, abs=1e-14)
    assert segment_half_angle_rad(1 - fill) == pytest.approx(math.pi - eps, abs=1e-12)
    assert np.asarray(segment_half_angle_rad(np.array([fill])))[0] == pytest.approx(eps, rel=1e-14)  # array path


def _estimate(rpm, fluid=AIR, angle=None, fill=0.252):
    return flowing_layer_estimate(
        rpm_to_rad_s(rpm), 0.075, fill, GLASS.particle_diameter_m, GLASS.particle_density_kg_m3,
        fluid.density_kg_m3, GLASS.mu_s, GLASS.mu_d, GLASS.packing_fraction, dynamic_angle_rad=angle,
    )


@pytest.mark.parametrize("fluid, angle", [(AIR, None), (WATER, None), (AIR, math.radians(30.0))])
def test_bagnold_layer_carries_the_rolling_flux(fluid, angle):
    # Rebuild the profile from the mu(I) definitions by quadrature: p = phi rho_s g' cos(theta) (delta - z),
    # du/dz = I sqrt(p/rho_s)/d, u(0) = 0; its flux must equal omega L^2 / 2 (the solid-body mass balance).
    est = _estimate(10.0, fluid, angle)
    rho_s = GLASS.particle_density_kg_m3
    g_reduced = STANDARD_GRAVITY_M_S2 * (rho_s - fluid.density_kg_m3) / rho_s
    z = np.linspace(0.0, est.depth_m, 20001)
    pressure = GLASS.packing_fraction * rho_s * g_reduced * math.cos(est.angle_rad) * (est.depth_m - z)
    shear_rate = est.inertial_number * np.sqrt(pressure / rho_s) / GLASS.particle_diameter_m
    velocity = cumulative_trapezoid(shear_rate, z, initial=0.0)
    flux = trapezoid(velocity, z)
    omega = rpm_to_rad_s(10.0)
    assert flux == pytest.approx(omega * half_chord_m(0.075, 0.252) ** 2 / 2, rel=1e-5)
    assert velocity[-1] == pytest.approx(est.surface_velocity_m_s, rel=1e-5)
    # and the layer is in mu(I) equilibrium at its angle: mu(I) = tan(theta)
    mu = GLASS.mu_s + (GLASS.mu_d - GLASS.mu_s) / (0.279 / est.inertial_number + 1)
    assert mu == pytest.approx(math.tan(est.angle_rad), rel=1e-12)


def test_flowing_depth_increases_with_speed():
    depths = [flowing_depth_estimate_m(
        rpm_to_rad_s(n), 0.075, 0.252, 2e-3, 2363.0, 1.19, 0.38, 0.64, 0.618) for n in (2, 5, 10, 20, 40)]
    assert np.all(np.diff(depths) > 0)
    # at a fixed angle delta ~ omega^(2/5): doubling the speed multiplies it by 2^0.4
    assert depths[3] / depths[2] == pytest.approx(2**0.4, rel=1e-12)
    # at theta_ave, I = I0 exactly
    assert _estimate(10.0).inertial_number == pytest.approx(0.279, rel=1e-12)


def test_submerged_layer_is_deeper_than_dry():
    # buoyancy lowers the granular pressure, hence the shear rate at a given I: a thicker layer carries the flux
    assert _estimate(10.0, WATER).depth_m > _estimate(10.0, AIR).depth_m


def test_flowing_depth_rejects_an_angle_outside_the_mu_i_range():
    with pytest.raises(ValueError, match="dynamic_angle_rad"):
        _estimate(10.0, angle=math.radians(33.7))  # 001 glass dry at 10 rpm: tan 33.7 = 0.667 > mu_d
    with pytest.raises(ValueError, match="angle"):
        inertial_number_from_angle(math.radians(20.0), 0.38, 0.64)
    assert inertial_number_from_angle(math.atan(0.51), 0.38, 0.64) == pytest.approx(0.279)


def test_a_table_i_row_is_found_by_material_condition_and_speed_with_its_printed_scatter():
    # 001 Table I: dry glass at 10 rpm, 33.7 deg +- 3.8 %; steel in water at 20 rpm, 35.6 deg +- 4.5 %
    glass = table_i_entry("glass", "dry", 10)
    assert (glass.angle_of_repose_deg, glass.scatter_pct, glass.fluid) == (33.7, 3.8, "air")
    assert glass.scatter_deg == pytest.approx(33.7 * 0.038, rel=1e-12)
    steel = table_i_entry("steel", "submerged", 20.0)
    assert (steel.angle_of_repose_deg, steel.scatter_pct, steel.fluid) == (35.6, 4.5, "water")
    with pytest.raises(KeyError, match="no row"):
        table_i_entry("glass", "dry", 15.0)
