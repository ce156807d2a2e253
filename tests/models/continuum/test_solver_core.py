"""Solver core plumbing (drumflow.models.continuum.solver): set-up helpers, run(), refusals."""

import math

import numpy as np
import pytest

from drumflow.models.continuum import ContinuumSettings, build_closures
from drumflow.models.continuum.grid import drum_grid, strip_grid
from drumflow.models.continuum.solver import ContinuumSolver, SolverOptions
from drumflow.models.continuum.walls import WallMotion
from drumflow.case.materials import get_fluid, get_material

GLASS, AIR = get_material("glass"), get_fluid("air")


def _solver(grid, **kw):
    cl = build_closures(ContinuumSettings(), GLASS, AIR)
    return ContinuumSolver(grid, cl, GLASS.particle_density_kg_m3, AIR.density_kg_m3, AIR.viscosity_pa_s, **kw)


def test_hydrostatic_column_balances_every_face_exactly():
    """(p_s,U - p_s,D)/h = -(phi_U + phi_D)/2 (rho_s - rho_f) |g| on every face of the bed, and the
    surface face (empty cell above) likewise; each phi is the closure's inverse at its p_s."""
    S = _solver(strip_grid(1, 12, 0.002))
    phis, ps = S.hydrostatic_column(8, 7)
    dr = (S.rho_s - S.rho_f) * (-S.g[1]) * S.grid.h
    assert ps[0] == pytest.approx(0.5 * phis[0] * dr, rel=1e-9)
    assert np.allclose(np.diff(ps), 0.5 * (phis[1:] + phis[:-1]) * dr, rtol=1e-9)
    p_back = S.pressure_of(phis, np.zeros_like(phis))
    assert np.allclose(p_back, ps, rtol=1e-6)
    assert np.all(np.diff(phis) > 0) and phis.max() < S.phi_max


def test_run_lands_on_the_duration_and_keeps_rest():
    S = _solver(strip_grid(1, 12, 0.002))
    S.set_bed_at_rest(0.012)
    S.run(2.5e-3)
    assert S.state.time == pytest.approx(2.5e-3, rel=1e-12)
    assert S.max_solid_speed() < 1e-9


def test_rigid_motion_and_wall_velocity():
    g = drum_grid(0.075, 1 / 8)
    om = 2.0
    S = _solver(g, walls=WallMotion(omega=om))
    S.set_rigid_motion()
    a = g.active
    assert np.allclose(S.state.us[a], -om * g.cy[a]) and np.allclose(S.state.vs[a], om * g.cx[a])
    # wall velocity tangential on the circle (no flux through the wall)
    m = g.wall_area > 0
    assert np.allclose(S.wvx[m] * g.wall_x[m] + S.wvy[m] * g.wall_y[m], 0.0, atol=1e-15)


def test_options_and_refusals():
    o = SolverOptions()
    assert o.courant == 0.8 and o.acoustic_courant < 1 / math.sqrt(2)
    # kinetic theory (granular temperature) and the Johnson-Jackson wall are supported
    kt = build_closures(ContinuumSettings(solid_stress="kinetic_theory", wall="johnson_jackson"), GLASS, AIR)
    S = ContinuumSolver(strip_grid(1, 4, 0.01), kt, 2500.0, 1.2, 1.8e-5)
    assert S.state.theta.shape == S.grid.shape and not S.state.theta.any()
    # an extra field other than the granular temperature is refused, naming it
    import dataclasses

    from drumflow.models.continuum.closures.base import SolidStressClosure, SolidStressSum

    class _Other(SolidStressClosure):
        extra_fields = ("porosity_memory",)

    odd = dataclasses.replace(kt, solid_stress=SolidStressSum((_Other(),)))
    with pytest.raises(ValueError, match="porosity_memory"):
        ContinuumSolver(strip_grid(1, 4, 0.01), odd, 2500.0, 1.2, 1.8e-5)


def test_slivers_do_not_set_the_acoustic_step():
    """A cut cell under ``acoustic_alpha_min`` (1 % of a cell) does not enter the acoustic limit
    c dt/h: compressing one bed sliver to phi = 0.625 (c ~ 10^2 m/s under eq 11) leaves the step of a
    still bed unchanged; with the threshold at 0 the sliver sets it (2 h / c). The default mesh,
    l/R = 1/37.5, has 8 cut cells under 1 % in the lower half of the drum."""
    g = drum_grid(0.075, 1 / 37.5)
    S = _solver(g)
    S.set_bed_at_rest(-0.02)
    S.refresh()
    dt0 = S.time_step()
    sliver = g.active & (g.alpha < S.opt.acoustic_alpha_min) & (S.state.phi > 0.5)
    assert sliver.any()
    k = tuple(np.argwhere(sliver)[0])
    phi = S.state.phi.copy()
    phi[k] = 0.625
    S.state.phi = phi
    S.refresh()
    c = S.wave_speed(S.state.phi, S.state.shear_rate)
    assert c[k] > 10 * np.delete(c.ravel(), np.ravel_multi_index(k, c.shape)).max()
    assert S.time_step() == pytest.approx(dt0, rel=1e-12)
    S.opt.acoustic_alpha_min = 0.0
    assert S.time_step() == pytest.approx(S.opt.acoustic_courant_implicit * g.h / c[k], rel=1e-6)


def test_solids_in_the_wall_cells_do_not_move_into_the_wall():
    """A dilute suspension (phi = 0.003, no solid pressure or stress) in a still drum falls under
    gravity; the wall faces carry no flux, and the solids' cell velocity of every cut cell at the
    wall has no component into the wall, ``u_s.n <= 0`` with ``n`` the drum's radial direction
    through the wall point (perfectly inelastic normal impact; the wall has no normal velocity),
    while the solids away from the wall fall at g t to within the drag."""
    g = drum_grid(0.075, 1 / 10)
    S = _solver(g)
    S.state.phi = np.where(g.active, 0.003, 0.0)
    S.refresh()
    for _ in range(40):
        S.step()
    s, wall = S.state, g.active & (g.wall_area > 0)
    r = np.hypot(g.wall_x, g.wall_y)
    into = np.where(wall, (s.us * g.wall_x + s.vs * g.wall_y) / np.where(wall, r, 1.0), 0.0)
    assert into[wall].max() <= 1e-12
    inner = g.active & ~wall & (s.phi > 1e-3)
    assert -s.vs[inner].mean() > 0.5 * 9.81 * s.time


def test_picard_iterations_of_the_implicit_pressure_converge_and_conserve_mass():
    """The implicit solid pressure solved again on the secant stiffness of its last increment (the
    second solve; each later one on the mean of that secant and the last stiffness) converges: in a
    loose bed falling onto the floor at 5 cm/s, taken at c dt/h = 5, the iterates approach the 30th
    (measured: by 4.0e-3, 6.6e-4, 3.9e-4, 2.3e-4, 1.3e-4, 7.5e-5 in phi after 1-6 solves; the
    linearisation residual falls from 1.28 to 7e-9), and every iterate conserves the solid volume
    of the explicit update to round-off. Solved to a tolerance, it stops at the first solve that
    meets it."""
    S = _solver(strip_grid(1, 12, 0.002))
    S.set_bed_at_rest(0.016)
    bed = S.state.phi > 0
    S.state.phi = np.where(bed, S.state.phi - 0.004, 0.0)   # looser than the bed's weight holds
    S.state.vs = np.where(bed, -0.05, 0.0)                   # and falling onto the floor
    S.state.usy = np.where(bed & (S.grid.ay > 0), -0.05, 0.0)
    S.refresh()
    dt = 5.0 * S.grid.h / float(S.wave_speed(S.state.phi, S.state.shear_rate)[bed].max())
    seen = {}
    original = S._implicit_pressure_correction

    def capture(*args):
        seen["args"], seen["state"] = args, S.state.copy()
        return original(*args)

    S._implicit_pressure_correction = capture
    S.step(dt)
    V = S.grid.volume
    phi_adv = seen["args"][1]
    result = {}
    for k in (1, 6, 30):
        S.state = seen["state"].copy()
        S.opt.implicit_pressure_iterations = k
        S.opt.implicit_pressure_tolerance = 0.0   # every one of the k solves
        result[k] = original(*seen["args"])
        assert float((V * result[k]).sum()) == pytest.approx(float((V * phi_adv).sum()), rel=1e-12)
    assert S.last_pressure_residual < 1e-6
    d1 = np.abs(result[1] - result[30]).max()
    d6 = np.abs(result[6] - result[30]).max()
    assert d1 > 1e-3 and d6 < 0.05 * d1, (d1, d6)
    # to a tolerance: as many solves as it takes, and the linearisation error it stops at is below it
    S.state = seen["state"].copy()
    S.opt.implicit_pressure_iterations, S.opt.implicit_pressure_tolerance = 20, 1e-4
    original(*seen["args"])
    assert 1 < S.last_pressure_solves < 20 and S.last_pressure_residual <= 1e-4
    S.state = seen["state"].copy()
    S.opt.implicit_pressure_tolerance = 1e30
    once = original(*seen["args"])
    assert S.last_pressure_solves == 1 and np.array_equal(once, result[1])


def test_the_pressure_reads_the_shear_rate_relaxed_over_its_time():
    """``pressure_rate_relaxation_time = tau``: mu(I)'s shear-induced pressure (eq11_shear) reads
    ``gamma_p``, relaxed towards the shear rate by backward Euler, ``gamma_p <- (gamma_p + w
    gamma_dot)/(1 + w)`` with ``w = dt/tau``: after k steps of a constant shear rate
    ``gamma_p = gamma_dot (1 - (1 + w)^-k)`` (analytic), and ``p_s = p(phi, gamma_p)``; the viscosity
    keeps the shear rate itself. tau = 0: the pressure reads the shear rate of the step."""
    tau, dt = 4e-3, 1e-3
    S = _solver(strip_grid(1, 12, 0.002), options=SolverOptions(pressure_rate_relaxation_time=tau))
    S.set_bed_at_rest(0.016)
    bed = S.state.phi > 0
    gamma = np.where(bed, 20.0, 0.0)
    S.state.shear_rate = gamma
    w = dt / tau
    for _ in range(3):
        S._relax_pressure_shear_rate(dt)
    expected = gamma * (1.0 - (1.0 + w) ** -3)
    assert np.allclose(S.state.shear_rate_pressure, expected, rtol=1e-13, atol=0)
    # refresh: the pressure at the relaxed shear rate, the viscosity at the shear rate of the velocities
    S.refresh()
    g_p = S.state.shear_rate_pressure
    assert np.allclose(S.state.p_s[bed], S.pressure_of(S.state.phi, g_p)[bed], rtol=1e-13)
    assert not np.allclose(S.state.p_s[bed], S.pressure_of(S.state.phi, np.full_like(g_p, 20.0))[bed])
    plain = _solver(strip_grid(1, 12, 0.002))
    plain.state.shear_rate = gamma
    plain._relax_pressure_shear_rate(dt)
    assert np.all(plain.state.shear_rate_pressure == 0.0)  # off: nothing relaxed, nothing read
