"""Tests of the three-zone flow pattern of seed 000 (drumflow.models.analytic.pattern).

Each test names the analytic answer it compares with.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.models.analytic import pattern as P
from drumflow.models.analytic.pattern import (
    LayerSection,
    band_widths,
    cubic_largest_real_root,
    estimate_inputs,
    layer_mean_velocity,
    layer_velocity,
    polygon_area,
    section_profile,
    sliding_line_local,
    solve_beta,
    solve_w,
    surface_pressure,
    three_zone_pattern,
)

G = STANDARD_GRAVITY_M_S2  # the default g of three_zone_pattern
PHI = math.radians(33.0)
GAMMA = 1500.0 * G
R = 0.2
SEED_CASES = [(0.1, 0.25, 0.0024), (0.4, 0.3, 0.01), (0.75, 0.35, 0.026), (0.9, 0.4, 0.022), (1.05, 0.45, 0.0024)]


def omega_of(psi, radius=R):
    return psi * math.sqrt(G / radius)


@pytest.fixture(scope="module")
def seed_patterns():
    return [
        three_zone_pattern(R, k, GAMMA, PHI, omega_of(psi), particle_diameter_m=dr * 2 * R)
        for psi, k, dr in SEED_CASES
    ]


# ---------------------------------------------------------------------------------------------
# eq 13
# ---------------------------------------------------------------------------------------------
def test_beta_half_fill_is_right_angle():
    # 2 beta - sin 2 beta = pi at beta = pi/2 exactly
    assert solve_beta(0.5) == pytest.approx(math.pi / 2, abs=1e-13)


@pytest.mark.parametrize("kappa", [1e-6, 1e-4])
def test_beta_small_fill_limit(kappa):
    # 2b - sin 2b ~ 4 b^3/3 as b -> 0, so beta -> (3 pi kappa / 2)^(1/3) -> 0
    assert solve_beta(kappa) == pytest.approx((1.5 * math.pi * kappa) ** (1 / 3), rel=1e-3)


@pytest.mark.parametrize("kappa", [1 - 1e-6, 1 - 1e-4])
def test_beta_full_limit(kappa):
    # by symmetry pi - beta -> (3 pi (1 - kappa)/2)^(1/3), beta -> pi
    assert math.pi - solve_beta(kappa) == pytest.approx((1.5 * math.pi * (1 - kappa)) ** (1 / 3), rel=1e-3)


@given(st.floats(0.001, 0.999))
@settings(max_examples=60, deadline=None)
def test_beta_segment_area_identity(kappa):
    # segment area R^2 (2 beta - sin 2 beta)/2 == kappa pi R^2; complementary segments: beta(k) + beta(1-k) = pi
    b = solve_beta(kappa)
    assert 0.5 * (2 * b - math.sin(2 * b)) == pytest.approx(kappa * math.pi, rel=1e-12, abs=1e-15)
    assert b + solve_beta(1 - kappa) == pytest.approx(math.pi, abs=1e-12)


def test_beta_rejects_bad_fill():
    for bad in (0.0, 1.0, -0.2, float("nan")):
        with pytest.raises(ValueError, match="fill"):
            solve_beta(bad)


# ---------------------------------------------------------------------------------------------
# eqs 8-12
# ---------------------------------------------------------------------------------------------
def test_eq11_eq12_at_rest():
    # at rest A sits at elevation beta - pi/2: the free surface before sliding is horizontal
    b = solve_beta(0.3)
    assert P.free_surface_tilt(b - math.pi / 2, b) == pytest.approx(0.0, abs=1e-15)
    assert P.pressure_tilt(0.4, b) == pytest.approx(0.2 - b)


def test_eq10_is_centrifugal_pressure_at_s():
    # p = rho omega^2 (R^2 - r_S^2)/2 with r_S = R cos(beta)/cos(delta), rho = gamma/g
    b = solve_beta(0.35)
    al = math.radians(40)
    om = 3.0
    delta = al / 2 - b
    r_s = R * math.cos(b) / math.cos(delta)
    p = surface_pressure(GAMMA, om, R, b, al, G)
    assert p == pytest.approx(GAMMA / G * om**2 * (R**2 - r_s**2) / 2, rel=1e-12)
    assert p > 0


def test_eq9_uses_sin_alpha1_and_widths_positive():
    # b = p sin(phi) sin(alpha1 - delta)/(gamma sin(alpha1) sin(alpha1 - phi)); alpha1 - delta = pi/2 + alpha_l/2
    bt = solve_beta(0.3)
    al = math.radians(30)
    a1 = P.free_surface_tilt(al, bt)
    de = P.pressure_tilt(al, bt)
    p = surface_pressure(GAMMA, 2.0, R, bt, al, G)
    a, b = band_widths(p, GAMMA, a1, de, PHI)
    assert a == pytest.approx(-p * math.sin(de) / (GAMMA * math.sin(a1)), rel=1e-14)
    assert b == pytest.approx(p * math.sin(PHI) * math.cos(al / 2) / (GAMMA * math.sin(a1) * math.sin(a1 - PHI)), rel=1e-12)
    wrong = p * math.sin(PHI) * math.sin(a1 - de) / (GAMMA * math.sin(al) * math.sin(a1 - PHI))
    assert abs(b - wrong) > 1e-3 * b  # not sin(alpha_l)
    assert a > 0 and b > 0


# ---------------------------------------------------------------------------------------------
# eqs 6-7
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("alpha1_deg", [36.0, 45.0, 60.0, 80.0])
@pytest.mark.parametrize("sign", ["upper", "lower"])
def test_eq7_is_integral_of_its_slope(alpha1_deg, sign):
    # eq 7 closed form == int dx1/dOmega, dx1/dOmega = 2 b sin a1 sin(a1-phi)(s cos phi + sin(2W+a1))/den^2,
    # and x1 = y1 = 0 at Omega = 0
    s = 1 if sign == "upper" else -1
    a1 = math.radians(alpha1_deg)
    width = 0.05
    om = np.linspace(0.0, P.sliding_line_end(sign, PHI), 4001)
    x1, y1 = sliding_line_local(sign, a1, PHI, width, om)
    assert x1[0] == pytest.approx(0.0, abs=1e-15) and y1[0] == 0.0
    A = math.sin(a1)
    den = A - s * math.sin(PHI) * np.sin(2 * om + a1)
    dx = 2 * width * A * math.sin(a1 - PHI) * (s * math.cos(PHI) + np.sin(2 * om + a1)) / den**2
    xs = np.concatenate([[0.0], np.cumsum(0.5 * (dx[1:] + dx[:-1]) * np.diff(om))])
    assert np.max(np.abs(x1 - xs)) <= 1e-6 * np.max(np.abs(x1))


def test_family_depth_ranges():
    # upper sign: y1 reaches exactly b at Omega = pi/4 - phi/2; lower: b sin(a1-phi)/sin(a1+phi)
    a1 = math.radians(50)
    b = 0.07
    _, yu = sliding_line_local("upper", a1, PHI, b, np.array([math.pi / 4 - PHI / 2]))
    _, yl = sliding_line_local("lower", a1, PHI, b, np.array([math.pi / 4 + PHI / 2]))
    assert yu[0] == pytest.approx(b, rel=1e-13)
    assert yl[0] == pytest.approx(b * math.sin(a1 - PHI) / math.sin(a1 + PHI), rel=1e-13)


def test_sliding_line_needs_alpha1_above_phi():
    with pytest.raises(ValueError, match="alpha1"):
        sliding_line_local("upper", PHI - 0.01, PHI, 0.1, np.array([0.1]))
    # lifting angle so low that alpha1 = alpha_l - beta + pi/2 <= phi
    b = solve_beta(0.3)
    al = PHI + b - math.pi / 2 - 0.02
    with pytest.raises(ValueError, match="internal_friction_angle_rad"):
        three_zone_pattern(R, 0.3, GAMMA, PHI, 2.0, lifting_angle_rad=al, angle_of_repose_rad=PHI - 0.05,
                           flowing_depth_m=0.02)


def test_sliding_lines_start_at_a_stay_inside_and_differ(seed_patterns):
    # both families and AB start at A, every point has r <= R, and the two families are different curves
    for p in seed_patterns:
        a = p.point_a_xy
        assert np.hypot(*a) == pytest.approx(R, rel=1e-14)
        for key in ("upper", "lower"):
            fam = p.sliding_families[key]
            assert np.allclose(fam[0], a, atol=1e-14)
            assert np.all(np.hypot(fam[:, 0], fam[:, 1]) <= R * (1 + 1e-12))
            assert np.allclose(p.sliding_families_local[key][0], 0.0, atol=1e-15)
        ab = p.sliding_line_xy
        assert np.allclose(ab[0], a, atol=1e-14)
        assert np.all(np.hypot(ab[:, 0], ab[:, 1]) <= R * (1 + 1e-12))
        up, lo = p.sliding_families_local["upper"], p.sliding_families_local["lower"]
        assert not np.allclose(up[-1], lo[-1])
        assert up[:, 1].max() == pytest.approx(p.b_m, rel=1e-9)


def test_composed_line_passes_h_at_depth_a():
    # step 9: the surface-band section ends at H with y1 = a; step 11: the submerged section ends at y1 = a + b
    p = three_zone_pattern(R, 0.35, GAMMA, PHI, omega_of(0.6), lifting_angle_rad=math.radians(38),
                           angle_of_repose_rad=math.radians(40), flowing_depth_m=0.03)
    assert p.surface_band_reached
    loc = p.sliding_line_local
    n_h = np.argmin(np.abs(loc[:, 1] - p.a_m))
    assert loc[n_h, 1] == pytest.approx(p.a_m, rel=1e-9)
    assert loc[-1, 1] == pytest.approx(p.a_m + p.b_m, rel=1e-9)
    h_xy = p.sliding_frame["origin"] + loc[n_h, 0] * p.sliding_frame["e1"] + loc[n_h, 1] * p.sliding_frame["e2"]
    assert np.allclose(h_xy, p.points_xy["H"], atol=1e-12)
    literal = three_zone_pattern(R, 0.35, GAMMA, PHI, omega_of(0.6), lifting_angle_rad=math.radians(38),
                                 angle_of_repose_rad=math.radians(40), flowing_depth_m=0.03,
                                 submerged_band_sign="lower")
    assert literal.sliding_line_local[-1, 1] == pytest.approx(
        p.a_m + p.b_m * math.sin(p.alpha1_rad - PHI) / math.sin(p.alpha1_rad + PHI), rel=1e-9)


# ---------------------------------------------------------------------------------------------
# eqs 14-22
# ---------------------------------------------------------------------------------------------
def test_cardano_trigonometric_branch_matches_numpy_roots():
    # (W-1)(W-2)(W-3) = W^3 - 6 W^2 + 11 W - 6: f < 0, largest root 3
    w, _L, f = cubic_largest_real_root(-6.0, 11.0, -6.0)
    assert f < 0 and w == pytest.approx(3.0, rel=1e-13)
    # one real root: W^3 + W + 1 = 0
    w1, _L, f1 = cubic_largest_real_root(0.0, 1.0, 1.0)
    assert f1 > 0 and w1 == pytest.approx(max(r.real for r in np.roots([1, 0, 1, 1]) if abs(r.imag) < 1e-9))


def _profile_checks(r03, h, a3, phi, omega, radius):
    sec = LayerSection(r03, h, a3)
    sp = section_profile(sec, radius, omega, phi)
    v03 = omega * r03
    vmean = omega * (radius**2 - r03**2) / (2 * h)  # eq 20
    # base moves up with the quasi-solid body: V(0) = -V03 (eq 21)
    assert sp.base_velocity_m_s == pytest.approx(-v03, rel=1e-9, abs=1e-15)
    assert sp.velocity_m_s[0] == pytest.approx(-v03, rel=1e-9, abs=1e-15)
    # analytic mean of (14) == V_x3a
    assert sp.profile_mean_m_s == pytest.approx(vmean, rel=1e-9)
    # quadrature of (14), split at the zero crossing y* = V03^2/(k W)
    f = lambda y: float(layer_velocity(y, sp.w_m_s2, sp.k, v03))
    ys = sp.zero_velocity_height_m
    assert 0 <= ys < h
    q1 = quad(f, 0, ys, epsabs=0, epsrel=1e-13, limit=200)[0] if ys > 0 else 0.0
    q2 = quad(f, ys, h, epsabs=0, epsrel=1e-13, limit=200)[0]
    assert (q1 + q2) / h == pytest.approx(vmean, rel=1e-9)
    # quasi-solid flux int_{R03}^{R} omega r dr == layer flux V_x3a h
    assert sp.quasi_solid_flux_m2_s == pytest.approx(omega * (radius**2 - r03**2) / 2, rel=1e-12)
    assert sp.quasi_solid_flux_m2_s == pytest.approx(sp.layer_flux_m2_s, rel=1e-9)
    assert sp.quasi_solid_velocity_m_s[0] == pytest.approx(v03) and sp.quasi_solid_velocity_m_s[-1] == pytest.approx(omega * radius)
    # W is a root of the eq 15-19 cubic (numpy.roots) and satisfies the un-squared mean condition
    c = sp.cubic
    roots = np.roots([1.0, c["q"], c["m"], -2 * v03**6 / c["d"] ** 3])
    real = roots[np.abs(roots.imag) <= 1e-7 * np.abs(roots)].real
    assert np.min(np.abs(real - sp.w_m_s2)) <= 1e-7 * abs(sp.w_m_s2)
    z = c["d"] * sp.w_m_s2
    assert z > v03**2
    assert (z - v03**2) ** 1.5 == pytest.approx(1.5 * vmean * z + v03**3, rel=1e-10)
    return sp


def test_profile_reference_case():
    _profile_checks(0.12, 0.03, math.radians(35), PHI, 2.5, R)


@given(
    r03_frac=st.floats(0.05, 0.98),
    h_frac=st.floats(0.01, 0.5),
    a3=st.floats(math.radians(15), math.radians(60)),
    phi=st.floats(math.radians(20), math.radians(45)),
    psi=st.floats(0.05, 1.2),
)
@settings(max_examples=120, deadline=None)
def test_profile_invariants(r03_frac, h_frac, a3, phi, psi):
    _profile_checks(r03_frac * R, h_frac * R, a3, phi, omega_of(psi), R)


def test_profile_without_base_speed():
    # V03 = 0: the cubic has a double root at 0, f = 0, W = 9 V_x3a^2/(4 d) and the mean is (2/3) sqrt(Z)
    w, c = solve_w(0.0, 0.7, 0.05)
    assert c["f"] == pytest.approx(0.0, abs=1e-6 * abs(c["L"]) ** 2)
    assert w == pytest.approx(2.25 * 0.7**2 / 0.05, rel=1e-12)
    assert layer_mean_velocity(w, 1.0, 0.0, 0.05) == pytest.approx(0.7, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# zones
# ---------------------------------------------------------------------------------------------
def _zone_checks(p):
    target = p.fill * math.pi * p.radius_m**2
    assert p.bed_area_m2 == pytest.approx(target, rel=1e-9)
    total = sum(p.zone_areas_m2.values())
    assert total == pytest.approx(p.bed_area_m2, rel=1e-9)
    assert sum(p.zone_mass_fractions.values()) == pytest.approx(1.0, rel=1e-12)
    for key, poly in p.zone_polygons.items():
        area = p.zone_areas_m2[key]
        assert area >= 0
        if len(poly):
            assert np.allclose(poly[0], poly[-1])  # closed
            # shoelace of the 0.5 deg wall polygon vs the exact area (circular wall)
            assert polygon_area(poly) == pytest.approx(area, rel=1e-3, abs=1e-6 * target)
            assert np.all(np.hypot(poly[:, 0], poly[:, 1]) <= p.radius_m * (1 + 1e-9))
    assert polygon_area(p.bed_polygon_xy) == pytest.approx(p.bed_area_m2, rel=1e-4)
    # the sliding layer lies in the band between CD and the deepest section below it
    th = p.surface_angle_rad
    n_in = np.array([math.sin(th), -math.cos(th)])
    c = float(n_in @ p.points_xy["D"])
    depth = p.zone_polygons["sliding_layer"] @ n_in - c
    h_max = max(sp.section.thickness_m for sp in p.sections)
    assert depth.min() >= -1e-9 * p.radius_m and depth.max() <= h_max * (1 + 1e-9) + 1e-9 * p.radius_m


def test_seed_patterns_tile_the_bed(seed_patterns):
    for p in seed_patterns:
        _zone_checks(p)
        assert set(p.estimated_inputs) == {"angle_of_repose_rad", "lifting_angle_rad", "flowing_depth_m", "sections"}
        assert p.zone_areas_m2["sliding_layer"] > 0 and p.zone_areas_m2["quasi_solid"] > 0


@given(
    kappa=st.floats(0.1, 0.5),
    psi=st.floats(0.05, 1.1),
    theta_deg=st.floats(34.0, 46.0),
    lift=st.floats(0.0, 0.5),
    depth_frac=st.floats(0.02, 0.2),
)
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
# A at the top end of CD on the wall (no stream) with a thick layer: the layer base grazed the wall
# next to C and left the wall polygon there, and zone III took the whole bed
@example(kappa=0.40625, psi=0.125, theta_deg=34.0, lift=0.0, depth_frac=0.1875)
def test_pattern_invariants(kappa, psi, theta_deg, lift, depth_frac):
    # zones tile the bed (kappa pi R^2) for any valid combination; A is where all sliding lines start
    theta = math.radians(theta_deg)
    b = solve_beta(kappa)
    e_theta = theta + b - math.pi / 2
    alpha_l = e_theta + lift * (math.pi / 2 - e_theta)
    assume(0.02 < alpha_l < math.pi / 2 and alpha_l - b + math.pi / 2 > PHI + 0.01)
    try:
        p = three_zone_pattern(R, kappa, GAMMA, PHI, omega_of(psi), lifting_angle_rad=alpha_l,
                               angle_of_repose_rad=theta, flowing_depth_m=depth_frac * R * math.sin(b))
    except ValueError as exc:
        # domain limits: a layer too deep for the bed left by a large shoulder, or A so low on the
        # wall that even a vertical drop from it meets the wall before the free surface
        assume("too large" not in str(exc) and "too low on the wall" not in str(exc))
        raise
    _zone_checks(p)
    assert np.allclose(p.sliding_line_xy[0], p.point_a_xy)
    assert np.all(np.hypot(*p.sliding_line_xy.T) <= R * (1 + 1e-12))
    assert set(p.estimated_inputs) == {"sections"}
    for sp in p.sections:
        assert sp.profile_mean_m_s == pytest.approx(sp.mean_velocity_m_s, rel=1e-9)


def test_layer_near_the_wall_does_not_wrap_round_the_bed():
    # regression: 001's 75 mm glass drum at 10 rpm (A next to the end of CD, thick layer h/L = 0.19):
    # the layer base must end at D, not leave through the wall at A and take the whole bed
    p = three_zone_pattern(0.075, 0.25, 0.618 * 2363 * G, math.radians(27.02), 10 * 2 * math.pi / 60,
                           angle_of_repose_rad=math.radians(33.87), flowing_depth_m=0.01293)
    _zone_checks(p)
    assert 0.1 < p.zone_mass_fractions["sliding_layer"] < 0.6
    assert p.zone_mass_fractions["quasi_solid"] > 0.4


def test_user_sections_round_trip():
    # estimated sections given back as measured ones give the same section profiles (eq 14-22 need only R03, h, alpha3)
    om = omega_of(0.5)
    est = estimate_inputs(R, 0.3, PHI, om, math.radians(40), 0.03)
    assert est.estimated and len(est.sections) == 3
    p1 = three_zone_pattern(R, 0.3, GAMMA, PHI, om, angle_of_repose_rad=math.radians(40), flowing_depth_m=0.03)
    p2 = three_zone_pattern(R, 0.3, GAMMA, PHI, om, lifting_angle_rad=est.lifting_angle_rad, sections=est.sections)
    assert p1.alpha_l_rad == pytest.approx(est.lifting_angle_rad)
    assert p2.estimated_inputs == ()
    assert p2.surface_angle_source == "sections"
    for s1, s2 in zip(p1.sections, p2.sections):
        assert np.allclose(s1.base_point_xy, s2.base_point_xy, atol=1e-12)
        assert s1.w_m_s2 == pytest.approx(s2.w_m_s2, rel=1e-12)
    _zone_checks(p2)
    # tuples are accepted too
    p3 = three_zone_pattern(R, 0.3, GAMMA, PHI, om, lifting_angle_rad=est.lifting_angle_rad,
                            sections=[(s.radius_m, s.thickness_m, s.angle_rad, s.side) for s in est.sections])
    assert p3.zone_areas_m2 == pytest.approx(p2.zone_areas_m2)


def test_estimated_flags_and_json(seed_patterns):
    d = seed_patterns[2].to_dict()
    text = json.dumps(d)
    assert "lifting_angle_deg" in d and "zone_mass_fractions" in d and "sections" in d
    assert d["estimated_inputs"] == list(seed_patterns[2].estimated_inputs)
    assert set(d["zone_mass_fractions"]) == {"quasi_solid", "free_fall", "sliding_layer"}
    assert "NaN" not in text
    assert seed_patterns[2].is_estimated


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(radius_m=-1.0), "radius_m"),
        (dict(fill=1.2), "fill"),
        (dict(omega_rad_s=0.0), "omega_rad_s"),
        (dict(specific_weight_n_m3=0.0), "specific_weight_n_m3"),
        (dict(internal_friction_angle_rad=2.0), "internal_friction_angle_rad"),
        (dict(lifting_angle_rad=-0.1), "lifting_angle_rad"),
        (dict(sections=[LayerSection(0.3, 0.02, 0.6)]), "radius_m"),
        (dict(sections=[LayerSection(0.1, -0.02, 0.6)]), "thickness_m"),
        (dict(sections=[LayerSection(0.1, 0.02, 2.0)]), "angle_rad"),
        (dict(submerged_band_sign="middle"), "submerged_band_sign"),
    ],
)
def test_validation_messages_name_the_parameter(kwargs, name):
    base = dict(radius_m=R, fill=0.3, specific_weight_n_m3=GAMMA, internal_friction_angle_rad=PHI,
                omega_rad_s=2.0, lifting_angle_rad=math.radians(30), angle_of_repose_rad=math.radians(40),
                flowing_depth_m=0.02)
    base.update(kwargs)
    with pytest.raises(ValueError, match=name):
        three_zone_pattern(**base)


def test_missing_surface_information_is_an_error():
    with pytest.raises(ValueError, match="particle_diameter_m"):
        three_zone_pattern(R, 0.3, GAMMA, PHI, 2.0)


def test_figure_written_atomically(tmp_path, seed_patterns):
    from drumflow.report.pattern_figure import draw_pattern

    out = draw_pattern(seed_patterns[3], tmp_path / "sub" / "pattern.png", title="test")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(f.name for f in out.parent.iterdir()) == ["pattern.png"]
