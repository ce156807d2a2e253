"""Regime classification: each band boundary from both sides, the overlaps, slipping, centrifuging.

Unless a test says otherwise it uses d/D = 0.01, the reference ratio at which the slumping/rolling
overlap is Mellmann's unshifted 1e-4..1e-3, and a rough wall (mu_W = 1), so that the Froude bands
alone decide. The expected bands are Mellmann (2001) Table 1 as attributed to it (unverified):
slumping < 1e-3, rolling 1e-4..1e-2, cascading 1e-3..1e-1, cataracting 0.1..Fr_c.
"""

import json
import math
import timeit

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from drumflow.models.analytic.regimes import (
    REGIMES,
    centrifuging_froude,
    classify_regime,
    classify_regime_grid,
    critical_wall_friction,
    regime_boundaries,
    regime_names,
    slipping_froude_limit,
)
from drumflow.models.analytic.scaling import segment_half_angle_rad
from drumflow.core.numbers import froude_number, rpm_to_rad_s

ROUGH = 1.0
REF_RATIO = 0.01
ANGLE = math.atan(0.64)  # 001 glass theta_start


def label(froude, fill=0.3, wall_friction=ROUGH, ratio=REF_RATIO, **kw):
    return classify_regime(froude, fill, wall_friction, ratio, **kw)


def test_regime_registry_order():
    assert REGIMES == ("slipping", "slumping", "rolling", "cascading", "cataracting", "centrifuging")


@pytest.mark.parametrize(
    "froude, regime, transition, candidates",
    [
        # below every overlap: only slumping admits it
        (1e-6, "slumping", False, ("slumping",)),
        (5e-5, "slumping", False, ("slumping",)),
        # slumping/rolling overlap 1e-4..1e-3, label boundary sqrt(1e-7) = 3.162e-4
        (1.5e-4, "slumping", True, ("slumping", "rolling")),
        (3.0e-4, "slumping", True, ("slumping", "rolling")),
        (3.4e-4, "rolling", True, ("slumping", "rolling")),
        (8e-4, "rolling", True, ("slumping", "rolling")),
        # rolling/cascading overlap 1e-3..1e-2, boundary sqrt(1e-5) = 3.162e-3
        (1.5e-3, "rolling", True, ("rolling", "cascading")),
        (3.0e-3, "rolling", True, ("rolling", "cascading")),
        (3.4e-3, "cascading", True, ("rolling", "cascading")),
        (9e-3, "cascading", True, ("rolling", "cascading")),
        # outside the overlaps
        (0.02, "cascading", False, ("cascading",)),
        # cascading/cataracting: the bands touch at Fr = 0.1, no overlap
        (0.099, "cascading", False, ("cascading",)),
        (0.101, "cataracting", False, ("cataracting",)),
        (0.9, "cataracting", False, ("cataracting",)),
    ],
)
def test_each_band_boundary_from_both_sides(froude, regime, transition, candidates):
    result = label(froude)
    assert result.regime == regime
    assert result.transition is transition
    assert result.candidates == candidates
    assert result.code == REGIMES.index(regime)


def test_centrifuging_at_and_above_the_fill_dependent_critical_froude():
    # Juarez et al. 2011 normalised to the single grain: Fr_c = (1 - fill)^(-1/2) / (1 - d/D).
    fill = 0.3
    fr_c = 1.0 / (math.sqrt(0.7) * 0.99)
    assert centrifuging_froude(fill, REF_RATIO) == pytest.approx(fr_c, rel=1e-14)
    assert label(fr_c, fill).regime == "centrifuging"
    assert label(fr_c, fill).transition is False
    assert label(2 * fr_c, fill).regime == "centrifuging"
    just_below = label(fr_c * (1 - 1e-9), fill)
    # above the single-grain limit R/(R - d/2) = 1/0.99 an outer ring may centrifuge: transition
    assert just_below.regime == "cataracting" and just_below.transition
    assert just_below.candidates == ("cataracting", "centrifuging")
    assert label(0.999 / 0.99, fill).transition is False
    assert label(1.0, fill).critical_froude == pytest.approx(fr_c)


def test_critical_speed_grows_with_fill_as_juarez():
    # omega_c ~ (1 - fill)^(-1/4): Fr_c ~ (1 - fill)^(-1/2). Fill 0.75 doubles Fr_c against fill -> 0,
    # so omega_c grows by 0.25^(-1/4) = sqrt(2).
    fills = np.array([1e-9, 0.2, 0.5, 0.75, 0.9])
    fr_c = centrifuging_froude(fills, 0.0)
    assert np.all(np.diff(fr_c) > 0)
    assert fr_c[3] / fr_c[0] == pytest.approx(2.0, rel=1e-8)
    assert math.sqrt(fr_c[3] / fr_c[0]) == pytest.approx(0.25 ** (-0.25), rel=1e-8)
    # the same Froude number centrifuges a lightly filled drum and not a half-full one
    assert label(1.3, 0.2).regime == "centrifuging"  # Fr_c = 1.129
    assert label(1.3, 0.5).regime == "cataracting"  # Fr_c = 1.429


def test_naumenko_pattern_five_is_not_centrifuging():
    # 000 Fig. 8: psi_omega = 1.05, kappa = 0.45, d/2R = 0.0024 shows a flowing pattern, not a ring.
    # Fr = 1.1025 < Fr_c = 1/sqrt(0.55)/(1 - 0.0024) = 1.3517.
    result = classify_regime(1.05**2, 0.45, ROUGH, 0.0024)
    assert result.regime == "cataracting"
    assert result.critical_froude == pytest.approx(1.3517, rel=1e-4)


def test_chen2024_dry_flow_patterns():
    # 001 Fig. 3(a), dry, 75 mm drum, 2 mm beads, fill 0.252, rough wall: rolling at 5 rpm,
    # cascading at 10 and 20 rpm. Fr = 0.0021, 0.0084, 0.0335.
    ratio = 2e-3 / 0.15
    regimes = [classify_regime(froude_number(rpm_to_rad_s(n), 0.075), 0.252, ROUGH, ratio).regime for n in (5, 10, 20)]
    assert regimes == ["rolling", "cascading", "cascading"]


def test_henein_shift_moves_the_slumping_rolling_overlap_with_particle_size():
    # Fr (D/d)^(1/2) similarity: at d/D = 0.04 (4x the reference) the overlap doubles to 2e-4..2e-3,
    # boundary 6.3e-4; Fr = 5e-4 is rolling at the reference ratio and slumping for the coarse grains.
    assert label(5e-4, ratio=REF_RATIO).regime == "rolling"
    assert label(5e-4, ratio=0.04).regime == "slumping"
    assert label(5e-4, ratio=0.04, henein_reference_ratio=None).regime == "rolling"
    assert label(1.5e-4, ratio=0.04).transition is False  # below the shifted overlap


def test_slipping_with_low_wall_friction():
    # A half-full bed lifted to 35 deg needs mu_W >= ~0.15 to be carried; a polished wall (0.05) slips.
    result = classify_regime(1e-3, 0.5, 0.05, REF_RATIO, bed_friction_angle_rad=math.radians(35))
    assert result.regime == "slipping" and not result.transition
    assert any("torque" in reason for reason in result.reasons)
    assert classify_regime(1e-3, 0.5, 0.5, REF_RATIO, bed_friction_angle_rad=math.radians(35)).regime == "rolling"
    # inside the two load estimates 0.1393..0.1759 (half fill, 35 deg, Fr -> 0): transition, labelled
    # by their geometric mean 0.1566
    low = classify_regime(1e-6, 0.5, 0.150, REF_RATIO, bed_friction_angle_rad=math.radians(35))
    high = classify_regime(1e-6, 0.5, 0.160, REF_RATIO, bed_friction_angle_rad=math.radians(35))
    assert (low.regime, low.transition) == ("slipping", True)
    assert (high.regime, high.transition) == ("slumping", True)
    assert "slipping" in high.candidates


def test_critical_wall_friction_limits():
    theta = math.radians(35)
    # a thin bed is a block on the wall: mu_c = tan(theta) at rest, sin(theta)/(cos(theta) + Fr) turning
    for froude in (0.0, 0.3):
        low, mid, high = critical_wall_friction(1e-7, theta, froude)
        expected = math.sin(theta) / (math.cos(theta) + froude)
        assert low == pytest.approx(expected, rel=1e-4) and high == pytest.approx(expected, rel=1e-4)
    # half fill, eps = pi/2: c k = 1/3 (hydrostatic) and 8/(3 pi^2) (uniform)
    s, c = math.sin(theta), math.cos(theta)
    low, mid, high = critical_wall_friction(0.5, theta)
    ck_u = 8 / (3 * math.pi**2)
    assert high == pytest.approx((s * c / 3) / (1 - s * s / 3), rel=1e-12)
    assert low == pytest.approx(ck_u * s * c / (1 - ck_u * s * s), rel=1e-12)
    assert mid == pytest.approx(math.sqrt(low * high), rel=1e-12)
    # fuller beds are easier to carry: the critical friction falls with fill
    mids = critical_wall_friction(np.linspace(0.05, 0.9, 18), theta)[1]
    assert np.all(np.diff(mids) < 0)


@pytest.mark.parametrize("fill, froude", [(0.15, 0.0), (0.4, 0.0), (0.4, 0.2), (0.7, 0.05)])
def test_critical_wall_friction_satisfies_its_balances(fill, froude):
    # Independent check by quadrature: with the hydrostatic wall load n(phi) ~ cos(phi - theta) - cos(eps)
    # on the arc theta - eps..theta + eps, fix its amplitude from the torque balance
    # mu R^2 int n = W r_s sin(theta), then the vertical force balance
    # R int n (cos phi + mu sin phi) = W (1 + Fr (r_s/R) cos theta) must hold (R = 1, rho g = 1).
    theta = math.radians(33.0)
    eps = segment_half_angle_rad(fill)
    mu = critical_wall_friction(fill, theta, froude)[2]
    weight = eps - math.sin(eps) * math.cos(eps)
    r_s = 2 * math.sin(eps) ** 3 / (3 * weight)
    shape = lambda phi: math.cos(phi - theta) - math.cos(eps)  # noqa: E731
    total = quad(shape, theta - eps, theta + eps)[0]
    amplitude = weight * r_s * math.sin(theta) / (mu * total)
    vertical = amplitude * quad(lambda p: shape(p) * (math.cos(p) + mu * math.sin(p)), theta - eps, theta + eps)[0]
    assert vertical == pytest.approx(weight * (1 + froude * r_s * math.cos(theta)), rel=1e-9)


def test_slipping_froude_limit_agrees_with_the_classifier():
    for fill, mu in [(0.1, 0.3), (0.25, 0.2), (0.3, 0.25)]:
        limit = slipping_froude_limit(fill, mu, ANGLE)
        assert 0 < limit < centrifuging_froude(fill, REF_RATIO)
        assert classify_regime(limit * (1 - 1e-7), fill, mu, REF_RATIO, ANGLE).regime == "slipping"
        assert classify_regime(limit * (1 + 1e-7), fill, mu, REF_RATIO, ANGLE).regime != "slipping"
    assert slipping_froude_limit(0.5, 0.9, ANGLE) == 0.0  # never slips
    assert slipping_froude_limit(0.5, 0.0, ANGLE) == math.inf  # frictionless wall


def test_boundaries_for_the_map():
    fills = np.linspace(0.05, 0.95, 7)
    bounds = regime_boundaries(fills, 0.3, REF_RATIO, ANGLE)
    np.testing.assert_allclose(bounds["slumping|rolling"], math.sqrt(1e-7))
    np.testing.assert_allclose(bounds["rolling|cascading"], math.sqrt(1e-5))
    np.testing.assert_allclose(bounds["centrifuging"], centrifuging_froude(fills, REF_RATIO))
    assert bounds["slipping"].shape == fills.shape


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"fill": 1.2}, "fill"),
        ({"fill": 0.0}, "fill"),
        ({"froude": -1.0}, "froude"),
        ({"wall_friction": -0.1}, "wall_friction"),
        ({"particle_to_drum_diameter_ratio": 0.0}, "particle_to_drum_diameter_ratio"),
        ({"bed_friction_angle_rad": 2.0}, "bed_friction_angle_rad"),
    ],
)
def test_invalid_input_names_the_argument(kwargs, name):
    args = {"froude": 1e-3, "fill": 0.3, "wall_friction": 0.5, "particle_to_drum_diameter_ratio": 0.01}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        classify_regime(**args)
    grid_args = {
        "froude_array": args["froude"], "fill_array": args["fill"], "wall_friction": args["wall_friction"],
        "particle_to_drum_diameter_ratio": args["particle_to_drum_diameter_ratio"],
    }
    if "bed_friction_angle_rad" in args:
        grid_args["bed_friction_angle_rad"] = args["bed_friction_angle_rad"]
    with pytest.raises(ValueError):
        classify_regime_grid(**grid_args)


def test_result_to_dict_is_json():
    data = json.loads(json.dumps(label(2e-3).to_dict()))
    assert data["regime"] == "rolling" and data["candidates"] == ["rolling", "cascading"]
    assert data["transition"] is True and len(data["reasons"]) >= 2


points = st.tuples(
    st.floats(min_value=-7.0, max_value=1.5),  # log10 Fr
    st.floats(min_value=0.001, max_value=0.999),  # fill
    st.floats(min_value=0.0, max_value=1.2),  # wall friction
    st.floats(min_value=1e-4, max_value=0.2),  # d/D
    st.floats(min_value=0.2, max_value=1.2),  # bed angle, rad
)


@settings(max_examples=150, deadline=None)
@given(points, st.floats(min_value=-7.0, max_value=1.5))
def test_regime_index_never_decreases_with_froude(point, other_log_froude):
    log_fr, fill, mu, ratio, angle = point
    lo, hi = sorted((log_fr, other_log_froude))
    first = classify_regime(10**lo, fill, mu, ratio, angle)
    second = classify_regime(10**hi, fill, mu, ratio, angle)
    assert first.code <= second.code


@settings(max_examples=60, deadline=None)
@given(st.lists(points, min_size=1, max_size=40))
def test_grid_equals_scalar(batch):
    log_fr, fill, mu, ratio, angle = (np.array(column) for column in zip(*batch))
    codes, transition = classify_regime_grid(10**log_fr, fill, mu, ratio, angle, return_transition=True)
    for i, (lf, f, m, r, a) in enumerate(batch):
        scalar = classify_regime(10**lf, f, m, r, a)
        assert codes[i] == scalar.code
        assert transition[i] == scalar.transition
    np.testing.assert_array_equal(regime_names(codes), [classify_regime(10**lf, f, m, r, a).regime for lf, f, m, r, a in batch])


def test_grid_equals_scalar_on_a_dense_mesh():
    # Covers every band, both overlaps, the slipping windows (wall frictions near mu_W,c at these fills)
    # and the ring window below Fr_c, for two particle sizes.
    froude = np.logspace(-6, 0.5, 70)
    fills = np.linspace(0.02, 0.95, 24)
    for mu in (0.05, 0.16, 0.29, 0.6):
        for ratio in (0.004, 0.05):
            codes, transition = classify_regime_grid(froude[:, None], fills[None, :], mu, ratio, ANGLE, return_transition=True)
            for i, fr in enumerate(froude):
                for j, fill in enumerate(fills):
                    scalar = classify_regime(fr, fill, mu, ratio, ANGLE)
                    assert (codes[i, j], transition[i, j]) == (scalar.code, scalar.transition), (fr, fill, mu, ratio)


def test_friction_window_flags_a_transition_without_band_overlap():
    # fill 0.5, 35 deg, Fr = 0.05 (no band overlap): mu_W = 0.165 lies between the mid (~0.154) and high
    # (~0.173) estimates of mu_W,c at that Fr -> cascading, but slipping is a candidate.
    result = classify_regime(0.05, 0.5, 0.165, REF_RATIO, bed_friction_angle_rad=math.radians(35))
    low, mid, high = critical_wall_friction(0.5, math.radians(35), 0.05)
    assert mid < 0.165 < high
    assert (result.regime, result.transition, result.candidates) == ("cascading", True, ("slipping", "cascading"))


def test_grid_broadcasts_a_mesh():
    fr = np.logspace(-6, 1, 50)[:, None]
    fill = np.linspace(0.01, 0.99, 40)[None, :]
    codes = classify_regime_grid(fr, fill, 0.3, 0.01)
    assert codes.shape == (50, 40) and codes.dtype == np.int8
    assert np.all(np.diff(codes.astype(int), axis=0) >= 0)  # monotone in Fr down every column


def test_speed():
    per_call = min(timeit.repeat(lambda: classify_regime(2e-3, 0.3, 0.5, 0.01), number=200, repeat=3)) / 200
    assert per_call < 5e-3
    rng = np.random.default_rng(1)
    fr = 10 ** rng.uniform(-6, 1, 10_000)
    fill = rng.uniform(0.01, 0.99, 10_000)
    grid_time = min(timeit.repeat(lambda: classify_regime_grid(fr, fill, 0.3, 0.01, return_transition=True), number=3, repeat=3)) / 3
    assert grid_time < 0.25


def test_regime_map_writes_a_png_atomically(tmp_path):
    from drumflow.report.regime_map import draw_regime_map

    target = tmp_path / "regime_map.png"
    written = draw_regime_map(target, 0.25, 2 / 150, ANGLE, case_point=(0.252, 0.0084), title="001 glass")
    assert written == target
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["regime_map.png"]  # no temporary left behind
