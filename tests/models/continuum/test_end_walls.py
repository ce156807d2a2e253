"""End-wall friction of the 2D cross-section (drumflow.models.continuum.closures.end_walls): hand values of
eqs (1)-(2), and the settings -> closure wiring (the material's wall friction by default)."""

import math

import numpy as np
import pytest

from drumflow.case.calibration import calibrated
from drumflow.models.continuum import ContinuumSettings, build_closures
from drumflow.models.continuum.closures.end_walls import CoulombEndWalls, NoEndWalls
from drumflow.case.materials import get_fluid, get_material

GLASS, AIR, WATER = get_material("glass"), get_fluid("air"), get_fluid("water")


def test_coefficient_and_force_match_hand_values():
    """mu_w = 0.4, L = 0.03 m, p_s = 150 Pa, u' = (0.3, -0.4) m/s (|u'| = 0.5), u_reg = 1e-4:
    K_w = 2 * 0.4 * 150 / (0.03 * sqrt(0.25 + 1e-8)) = 7999.99984 kg/(m^3 s); the force is
    -K_w u', of magnitude 2 mu_w p_s / L = 4000 N/m^3 (to 2e-8) against the relative motion."""
    ew = CoulombEndWalls(friction=0.4, length=0.03, velocity_reg=1e-4)
    k = ew.coefficient(150.0, 0.5)
    assert k == pytest.approx(2 * 0.4 * 150 / (0.03 * math.sqrt(0.25 + 1e-8)), rel=1e-14)
    fx, fy = ew.force(150.0, 0.3, -0.4)
    assert math.hypot(fx, fy) == pytest.approx(4000.0, rel=1e-7)
    assert fx < 0 < fy
    # no pressure, no friction; a negative pressure is treated as none
    assert ew.coefficient(np.array([0.0, -5.0]), 0.1).tolist() == [0.0, 0.0]


def test_regularised_force_vanishes_with_the_relative_velocity():
    """|f| = (2 mu_w p / L) |u'| / sqrt(|u'|^2 + u_reg^2): linear below u_reg, Coulomb above."""
    ew = CoulombEndWalls(friction=0.5, length=0.02, velocity_reg=1e-3)
    full = 2 * 0.5 * 100.0 / 0.02
    for u in (1e-6, 1e-3, 1e-1):
        fx, _ = ew.force(100.0, u, 0.0)
        assert -fx == pytest.approx(full * u / math.sqrt(u * u + 1e-6), rel=1e-12)


def test_settings_build_the_end_walls_from_the_calibration_and_the_drum_length():
    """The default friction is the declared calibration for the fluid's state (fitted on Table I:
    a dry row for a gas, a submerged row for a liquid), not the material's particle-wall friction of
    the DEM; a given value holds in any fluid; the length is the drum's."""
    cs = build_closures(ContinuumSettings(), GLASS, AIR, drum_length_m=0.03)
    assert isinstance(cs.end_walls, CoulombEndWalls)
    assert (cs.end_walls.friction, cs.end_walls.length) == (calibrated("model.continuum.end_wall_friction", "gas"),
                                                           0.03)
    cs = build_closures(ContinuumSettings(), GLASS, WATER, drum_length_m=0.03)
    assert cs.end_walls.friction == calibrated("model.continuum.end_wall_friction", "liquid")
    assert cs.end_walls.friction != calibrated("model.continuum.end_wall_friction", "gas")
    for fluid in (AIR, WATER):
        cs = build_closures(ContinuumSettings(end_wall_friction=0.25), GLASS, fluid, drum_length_m=0.05)
        assert (cs.end_walls.friction, cs.end_walls.length) == (0.25, 0.05)
    assert isinstance(build_closures(ContinuumSettings(end_walls="none"), GLASS, AIR, drum_length_m=0.03).end_walls,
                      NoEndWalls)
    # without a length (a bare cross-section) there is nothing to rub on
    assert isinstance(build_closures(ContinuumSettings(), GLASS, AIR).end_walls, NoEndWalls)


@pytest.mark.parametrize("kw", [dict(length=0.0), dict(friction=-0.1), dict(velocity_reg=0.0)])
def test_invalid_end_walls_are_refused(kw):
    args = dict(friction=0.4, length=0.03, velocity_reg=1e-4) | kw
    with pytest.raises(ValueError):
        CoulombEndWalls(**args)


def test_the_end_walls_follow_the_drum_and_the_regularising_speed_is_a_setting():
    """drum.end_walls rotating -> walls turning with the drum; static -> walls at rest; periodic ->
    no end walls, whatever model.continuum.end_walls says."""
    turning = build_closures(ContinuumSettings(), GLASS, AIR, drum_length_m=0.03, drum_end_walls="rotating")
    assert turning.end_walls.turning is True and turning.end_walls.velocity_reg == 1e-4
    still = build_closures(ContinuumSettings(numerics={"end_wall_slip_reg_m_s": 1e-5}), GLASS, AIR,
                           drum_length_m=0.03, drum_end_walls="static")
    assert still.end_walls.turning is False and still.end_walls.velocity_reg == 1e-5
    periodic = build_closures(ContinuumSettings(), GLASS, AIR, drum_length_m=0.03, drum_end_walls="periodic")
    assert isinstance(periodic.end_walls, NoEndWalls)
    rigid = (np.array([0.1, -0.2]), np.array([0.3, 0.0]))
    assert [v.tolist() for v in turning.end_walls.wall_velocity(*rigid)] == [[0.1, -0.2], [0.3, 0.0]]
    assert [v.tolist() for v in still.end_walls.wall_velocity(*rigid)] == [[0.0, 0.0], [0.0, 0.0]]


def _model(end_walls_of_drum: str, end_walls_closure: str = "coulomb", **cont):
    from drumflow.case import build_case
    from drumflow.models.continuum.model import ContinuumModel

    case = build_case({
        "drum": {"end_walls": end_walls_of_drum},
        "model": {"kind": "continuum", "continuum": {"cell_size_over_radius": 0.125, "pressure_model": "eq11",
                                                     "e_r_pa": 0.05, "end_walls": end_walls_closure,
                                                     "initial_motion": "rigid", "progress": False, **cont}},
        "output": {"figures": False}})
    model = ContinuumModel(case)
    model.start_fresh(_Quiet())
    return model


class _Quiet:
    def info(self, *_args, **_kw):
        pass


def _angular_momentum(model) -> float:
    """The solids' angular momentum about the axis per unit length [kg m/s]."""
    s, g = model.solver.state, model.grid
    act = g.active
    return float(np.sum((g.cx * s.vs - g.cy * s.us)[act] * s.phi[act] * g.volume[act]) * model.solver.rho_s)


def _steps(model, n: int):
    for _ in range(n):
        model.advance(math.inf, 0)
    return model


def test_a_periodic_drum_has_no_end_wall_friction_and_static_end_walls_brake_the_bed():
    """A periodic drum with the Coulomb end-wall closure steps exactly as a drum without end-wall
    friction; a bed turning rigidly with the drum is untouched by end walls that turn with it and
    braked by end walls at rest. Over 20 steps from rigid rotation (about 0.04 s) the static walls
    take angular momentum at about 2 mu_w / L times the pressure-weighted moment of the bed's speed:
    at least 5 % of it here, where turning walls leave it within 1 %."""
    periodic = _steps(_model("periodic"), 20)
    none = _steps(_model("rotating", "none"), 20)
    np.testing.assert_array_equal(periodic.solver.state.us, none.solver.state.us)
    np.testing.assert_array_equal(periodic.solver.state.phi, none.solver.state.phi)
    turning, still = _model("rotating"), _model("static")
    h0 = _angular_momentum(turning)
    assert _angular_momentum(still) == pytest.approx(h0, rel=1e-12)  # the same start
    h_turning = _angular_momentum(_steps(turning, 20))
    h_still = _angular_momentum(_steps(still, 20))
    assert abs(h_turning / h0 - 1) < 0.01
    assert h_still < 0.95 * h_turning
