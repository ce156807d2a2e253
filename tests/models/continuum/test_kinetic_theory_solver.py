"""Kinetic theory and the Johnson-Jackson wall in the continuum solver
(drumflow.models.continuum.solver, drumflow.models.continuum.granular_temperature), each test with its answer:
(a) homogeneous cooling follows Haff's law, (b) uniform simple shear relaxes to the algebraic
temperature, (c) Theta >= 0 and 0 in empty cells, (d) a bed at rest stays at rest, (e) a frictionless
Johnson-Jackson wall leaves a full drum still and a rough one turns it, (f) the model runs end to end
and writes the granular temperature.
"""

import math

import numpy as np
import pytest

from drumflow.models.continuum import ContinuumSettings, build_closures
from drumflow.models.continuum.closures import kinetic_theory as kt
from drumflow.models.continuum.granular_temperature import advance_granular_temperature
from drumflow.models.continuum.grid import drum_grid, strip_grid
from drumflow.models.continuum.solver import ContinuumSolver
from drumflow.models.continuum.walls import WallMotion
from drumflow.case.materials import get_fluid, get_material

GLASS, AIR = get_material("glass"), get_fluid("air")
RHO = GLASS.particle_density_kg_m3
D = GLASS.particle_diameter_m
R = 0.075


def _solver(grid, settings, **kw):
    cl = build_closures(settings, GLASS, AIR)
    return ContinuumSolver(grid, cl, RHO, AIR.density_kg_m3, AIR.viscosity_pa_s, **kw)


def _kt_closure(settings):
    cl = build_closures(settings, GLASS, AIR)
    return next(t for t in cl.solid_stress.terms if t.name == "kinetic_theory")


# --- (a) Haff's law ----------------------------------------------------------------------------


def test_homogeneous_cooling_follows_haffs_law():
    """Uniform granular gas at rest (phi = 0.3, e = 0.9, no gravity, no drag, no frictional stress) in
    a closed box. Answer: (3/2) rho_s phi dTheta/dt = -gamma = -G1 Theta^(3/2) with the closure's
    dissipation (002 eq 16 / 004 eq 13) G1 = 12 (1 - e^2) phi^2 rho_s g0 / (d sqrt(pi)), integrated:
    Theta = Theta0 / (1 + t/t0)^2, t0 = 3 rho_s phi / (G1 sqrt(Theta0)). Within 1 % over 3 t0 with
    dt = t0/400; the gas stays at rest and uniform."""
    st = ContinuumSettings(solid_stress="kinetic_theory", frictional="none", drag="none",
                           restitution_coefficient=0.9)
    S = _solver(strip_grid(3, 3, 0.01), st, gravity=(0.0, 0.0))
    phi, th0, e = 0.3, 1e-2, 0.9
    S.state.phi = np.full(S.grid.shape, phi)
    S.state.theta = np.full(S.grid.shape, th0)
    S.refresh()
    g0 = 1.0 / (1.0 - (phi / 0.635) ** (1.0 / 3.0))
    g1 = 12.0 * (1 - e * e) * phi**2 * RHO * g0 / (D * math.sqrt(math.pi))
    assert float(kt.dissipation(phi, 1.0, 0.0, RHO, D, e, 0.635, 1e-6)) == pytest.approx(g1, rel=1e-12)
    t0 = 3.0 * RHO * phi / (g1 * math.sqrt(th0))
    dt = t0 / 400
    errs = []
    for k in range(1, 1201):
        S.step(dt)
        if k % 100 == 0:
            haff = th0 / (1.0 + S.state.time / t0) ** 2
            errs.append(abs(S.state.theta.mean() / haff - 1))
    assert S.state.time == pytest.approx(3 * t0, rel=1e-9)
    assert max(errs) < 0.01, errs
    assert np.ptp(S.state.theta) < 1e-12 * th0
    assert S.max_solid_speed() < 1e-12


# --- (b) uniform simple shear --------------------------------------------------------------------


def _uniform_shear(phi, k_fs, dt, steps, gam=20.0, h=0.01):
    """(Theta after ``steps`` of ``dt`` from 0, the closure's algebraic_temperature, the closure,
    the grid) for a fixed uniform shear rate ``gam`` (D':D' = gam^2/2, no dilation, no flux, no
    gradients: no conduction) at solid fraction ``phi`` on 2 x 2 cells of ``h`` (1 cm)."""
    clo = _kt_closure(ContinuumSettings(solid_stress="kinetic_theory"))
    g = strip_grid(2, 2, h)
    phis = np.full(g.shape, phi)
    zero = np.zeros(g.shape)
    theta = np.zeros(g.shape)
    for _ in range(steps):
        theta = advance_granular_temperature(theta, phis, dt, zero, zero, 0.0, 0.5 * gam * gam, k_fs, clo, g)
    eq = float(kt.algebraic_temperature(phi, 0.5 * gam * gam, 0.0, k_fs, clo.rho_s, clo.d, clo.restitution,
                                        clo.phi_max, clo.gap_min))
    return theta, eq, clo, g


@pytest.mark.parametrize("k_fs", [0.0, 500.0], ids=["no_drag", "drag"])
def test_uniform_shear_relaxes_to_the_algebraic_temperature(k_fs):
    """A fixed uniform shear rate gamma_dot = 20 1/s (D':D' = gamma_dot^2/2, no dilation, no flux,
    no gradients: no conduction) at phi = 0.55, started from Theta = 0. Answer: the steady state of
    002 eq 14 is the local balance production = dissipation + drag exchange, the closure's
    algebraic_temperature; the transport reaches it within 1 %."""
    theta, eq, _, _ = _uniform_shear(0.55, k_fs, 2e-4, 1500)
    assert eq > 0
    assert theta.mean() == pytest.approx(eq, rel=0.01)
    assert np.ptp(theta) < 1e-12 * eq


def test_uniform_shear_of_a_dilute_cell_relaxes_to_the_free_path_capped_temperature_on_any_mesh():
    """The same uniform shear (20 1/s, no drag) at phi = 0.02: the mean free path
    d/(6 sqrt(2) phi g0) = 8.6 mm is 4.3 grain diameters (2 mm glass), so the production carries
    f_K = d^2/(d^2 + lambda^2) = 0.051. Answer: the steady state is f_K times the closure's
    algebraic_temperature (production f_K 2 H1 s D':D' = dissipation G1 s^3), the algebraic mode's
    capped value, the same on cells of 1 cm and of 4 mm (the factor reads the grain, not the cell)."""
    coarse, eq, clo, _ = _uniform_shear(0.02, 0.0, 1e-2, 6000)
    fine, _, _, _ = _uniform_shear(0.02, 0.0, 1e-2, 6000, h=0.004)
    lam = float(kt.mean_free_path(0.02, clo.d, clo.phi_max, clo.gap_min))
    f_k = clo.d ** 2 / (clo.d ** 2 + lam ** 2)
    assert 0.045 < f_k < 0.06
    assert float(kt.free_path_factor(0.02, clo.d, clo.phi_max, clo.gap_min)) == pytest.approx(f_k, rel=1e-12)
    assert coarse.mean() == pytest.approx(f_k * eq, rel=1e-3)
    assert fine.mean() == pytest.approx(coarse.mean(), rel=1e-9)


def test_algebraic_mode_sets_theta_from_the_closure():
    """granular_temperature = "algebraic": after refresh Theta is the closure's algebraic_temperature
    at the state's shear rate (0 for a bed at rest), times the free-path factor d^2/(d^2 + lambda^2)
    (lambda = 3.6e-5 m at phi = 0.5 against d = 2 mm: 1 - 3.3e-4)."""
    st = ContinuumSettings(solid_stress="kinetic_theory", granular_temperature="algebraic", drag="none")
    g = strip_grid(1, 6, 0.002)
    S = _solver(g, st, gravity=(0.0, 0.0))
    S.state.phi = np.full(g.shape, 0.5)
    S.state.us = np.tile((g.yc * 10.0)[:, None], (1, 1))  # u = 10 y: gamma_dot = 10 inside
    S.refresh()
    inner = slice(1, -1)
    clo = _kt_closure(st)
    gam = S.state.shear_rate[inner, 0]
    eq = kt.algebraic_temperature(0.5, 0.5 * gam * gam, 0.0, 0.0, clo.rho_s, clo.d, clo.restitution,
                                  clo.phi_max, clo.gap_min)
    lam = kt.mean_free_path(0.5, clo.d, clo.phi_max, clo.gap_min)
    factor = clo.d**2 / (clo.d**2 + lam**2)
    assert 1 - 4e-4 < factor < 1 - 3e-4
    np.testing.assert_allclose(S.state.theta[inner, 0], eq * factor, rtol=1e-10)
    assert np.all(S.state.theta[inner, 0] > 0)


def test_algebraic_theta_is_capped_at_the_free_path_in_dilute_cells():
    """A dilute sheared gas, phi = 1e-3, u = 10 y (gamma_dot = 10 1/s), h = 2 mm. The local balance
    gives Theta = H1 gamma_dot^2 / G1 ~ (gamma_dot d / phi)^2 (24 m^2/s^2 here); the mean free path
    d / (6 sqrt(2) phi g0) = 0.21 m is 100 grains. Answer: Theta = the balance times
    d^2 / (d^2 + lambda^2), about 1e-4 of it."""
    st = ContinuumSettings(solid_stress="kinetic_theory", granular_temperature="algebraic", drag="none")
    g = strip_grid(1, 6, 0.002)
    S = _solver(g, st, gravity=(0.0, 0.0))
    S.state.phi = np.full(g.shape, 1e-3)
    S.state.us = (g.yc * 10.0)[:, None].copy()
    S.refresh()
    clo = _kt_closure(st)
    inner = slice(1, -1)
    gam = S.state.shear_rate[inner, 0]
    eq = kt.algebraic_temperature(1e-3, 0.5 * gam * gam, 0.0, 0.0, clo.rho_s, clo.d, clo.restitution,
                                  clo.phi_max, clo.gap_min)
    lam = kt.mean_free_path(1e-3, clo.d, clo.phi_max, clo.gap_min)
    assert 0.2 < lam < 0.22 and np.all(eq > 20.0)
    np.testing.assert_allclose(S.state.theta[inner, 0], eq * clo.d**2 / (clo.d**2 + lam**2), rtol=1e-10)
    assert S.state.theta[inner, 0].max() < 2e-4 * eq.min()


def _vertical_face_flow(S, rate):
    """Solid y-face velocities v = rate * y (div u = rate in every cell between two open faces),
    cell velocities zero (no shear)."""
    g = S.grid
    yf = np.arange(g.ny) * g.h
    S.state.usy = np.where(g.ay > 0, rate * yf[:, None], 0.0)


def test_algebraic_theta_leaves_out_the_compression_work():
    """No shear, uniform dilation or compression of the solid face velocities (div u = +-20 1/s) at
    phi = 0.55. The closure's balance G1 s^2 + (P1 - G0) div u s - L1 div u^2 = 0 heats a compressed
    cell (the work -p_s div u > 0) and cools a dilated one. Answer: under dilation Theta is the
    closure's value at div u = 20 (times the free-path factor); under compression the solver leaves
    the compression work out (it reads div u = 0): Theta = 0 with no shear, where the closure's
    balance at div u = -20 gives 0.014 m^2/s^2 (830 Pa of pressure: explicit, with no heat capacity,
    it fed back and diverged a drum started from rest)."""
    st = ContinuumSettings(solid_stress="kinetic_theory", granular_temperature="algebraic", drag="none")
    clo = _kt_closure(st)
    args = (clo.rho_s, clo.d, clo.restitution, clo.phi_max, clo.gap_min)
    g = strip_grid(1, 6, 0.002)
    inner = slice(1, -1)
    lam = kt.mean_free_path(0.55, clo.d, clo.phi_max, clo.gap_min)
    factor = clo.d**2 / (clo.d**2 + lam**2)
    for rate in (20.0, -20.0):
        S = _solver(g, st, gravity=(0.0, 0.0))
        S.state.phi = np.full(g.shape, 0.55)
        _vertical_face_flow(S, rate)
        np.testing.assert_allclose(S._solid_divergence()[inner, 0], rate, rtol=1e-12)
        S.refresh()
        closure_value = kt.algebraic_temperature(0.55, 0.0, rate, 0.0, *args)
        assert closure_value > 0
        if rate > 0:
            np.testing.assert_allclose(S.state.theta[inner, 0], closure_value * factor, rtol=1e-10)
        else:
            assert closure_value > 1e-2
            assert not S.state.theta[inner, 0].any()


def test_algebraic_time_step_keeps_the_rate_pressure_limit():
    """Dense uniform shear (phi = 0.55, u = 10 y, no drag): with the algebraic Theta = H1 gamma_dot^2/G1
    the kinetic pressure p_kt = P1 Theta grows as gamma_dot^2, an explicit bulk viscosity
    zeta = dp/dgamma_dot = 2 p_kt / gamma_dot. Answer: the solver's one-sided 1 % difference gives
    (1.01^2 - 1)/0.01 p_kt/gamma_dot = 2.01 p_kt/gamma_dot, and time_step is at most
    rho_s phi h^2 / (4 zeta) (always in the algebraic mode)."""
    st = ContinuumSettings(solid_stress="kinetic_theory", granular_temperature="algebraic", drag="none")
    g = strip_grid(1, 6, 0.002)
    S = _solver(g, st, gravity=(0.0, 0.0))
    S.state.phi = np.full(g.shape, 0.55)
    S.state.us = (g.yc * 10.0)[:, None].copy()
    S.refresh()
    inner = slice(1, -1)
    gam = S.state.shear_rate[inner, 0]
    p_kt = S.state.p_s[inner, 0] - S.pressure_of(S.state.phi, S.state.shear_rate, theta=0.0)[inner, 0]
    assert np.all(p_kt > 0)
    zeta = S._algebraic_rate_stiffness()[inner, 0]
    np.testing.assert_allclose(zeta, 2.01 * p_kt / gam, rtol=1e-6)
    limit = RHO * 0.55 * g.h**2 / (4.0 * zeta.max())
    assert S.time_step() <= limit * (1 + 1e-12)


def test_algebraic_mode_turns_the_drum_from_rest():
    """The glass drum of 001 at 10 rpm, l/R = 1/15, kinetic theory with the algebraic Theta +
    Schaeffer, bed at rest as the wall starts turning (it diverged within 3 ms before the free-path
    cap and the compression rule). Answer: 0.3 s of steps stay finite, Theta below 0.5 m^2/s^2, solids
    slower than 1 m/s (the wall moves at 0.079 m/s), mass conserved to 1e-12."""
    from drumflow.case import build_case
    from drumflow.models.continuum.model import build_solver, initial_bed, settings_of

    case = build_case({"model": {"kind": "continuum", "continuum": {
        "cell_size_over_radius": 1 / 15, "solid_stress": "kinetic_theory", "granular_temperature": "algebraic"}}})
    S = build_solver(case, settings_of(case)).solver
    initial_bed(S, case, "rest")
    mass0 = float((S.state.phi * S.grid.volume).sum())
    S.run(0.3)
    st = S.state
    assert st.time == pytest.approx(0.3)
    assert np.all(np.isfinite(st.theta)) and st.theta.min() >= 0.0
    assert 0.0 < st.theta.max() < 0.5
    assert S.max_solid_speed() < 1.0
    assert float((st.phi * S.grid.volume).sum()) == pytest.approx(mass0, rel=1e-12)


# --- (c) positivity, empty cells -------------------------------------------------------------------


def test_theta_stays_non_negative_and_zero_in_empty_cells():
    """Random solid fractions (a third of the cells empty, phi < phi_cfl), random Theta, face fluxes,
    divergence of both signs, shear and drag on a drum grid with a Johnson-Jackson wall. Answer: the
    update matrix is an M-matrix with a non-negative right-hand side, so Theta >= 0 everywhere (no
    clipping needed beyond round-off), exactly 0 in empty cells, finite."""
    st = ContinuumSettings(solid_stress="kinetic_theory", wall="johnson_jackson", specularity=0.5)
    cl = build_closures(st, GLASS, AIR)
    clo = next(t for t in cl.solid_stress.terms if t.name == "kinetic_theory")
    g = drum_grid(R, 1 / 10)
    rng = np.random.default_rng(3)
    phi = np.where(rng.random(g.shape) < 0.33, 1e-5, rng.uniform(0.0, 0.62, g.shape)) * g.active
    theta = rng.uniform(0.0, 0.05, g.shape) * g.active
    Qx = rng.normal(0.0, 1e-4, g.shape) * (g.ax > 0)
    Qy = rng.normal(0.0, 1e-4, g.shape) * (g.ay > 0)
    div = rng.normal(0.0, 20.0, g.shape)
    strain = rng.uniform(0.0, 200.0, g.shape)
    k_fs = rng.uniform(0.0, 1e3, g.shape)
    slip = rng.normal(0.0, 0.1, g.shape)
    for dt in (1e-5, 1e-3, 1e-1):
        out = advance_granular_temperature(theta, phi, dt, Qx, Qy, div, strain, k_fs, clo, g, wall=cl.wall,
                                           wall_slip=slip)
        assert np.all(np.isfinite(out)) and out.min() >= 0.0
        assert not out[(phi < 1e-4) | ~g.active].any()
        assert out[g.active & (phi > 0.05)].max() > 0


# --- (d) a bed at rest ---------------------------------------------------------------------------


def test_bed_at_rest_with_kinetic_theory_stays_at_rest():
    """Half-filled still drum, kinetic theory (transport) + Schaeffer, bed set up by set_bed_at_rest:
    Theta = 0, so only the frictional pressure holds it (p_s = p_fr). Answer: u = 0, Theta = 0;
    spurious speeds < 1e-6 m/s over 300 steps, Theta < 1e-20 m^2/s^2, phi unchanged."""
    st = ContinuumSettings(solid_stress="kinetic_theory")
    g = drum_grid(R, 1 / 10)
    S = _solver(g, st)
    S.set_bed_at_rest(0.0)
    assert not S.state.theta.any()
    fr = next(t for t in S.stress.terms if t.name != "kinetic_theory")
    np.testing.assert_allclose(S.state.p_s, np.where(g.active, fr.frictional_pressure(S.state.phi), 0.0),
                               rtol=1e-12, atol=0.0)
    phi0 = S.state.phi.copy()
    for _ in range(300):
        S.step()
    assert S.state.time > 0.01
    assert S.max_solid_speed(phi_min=1e-3) < 1e-6
    assert S.max_fluid_speed() < 1e-6
    assert S.state.theta.max() < 1e-20
    assert np.abs(S.state.phi - phi0).max() < 1e-9


# --- (e) Johnson-Jackson wall ----------------------------------------------------------------------


def _full_drum_jj(**wall):
    st = ContinuumSettings(solid_stress="kinetic_theory", wall="johnson_jackson", drag="none", **wall)
    g = drum_grid(R, 1 / 10)
    om = 10 * 2 * math.pi / 60
    S = _solver(g, st, gravity=(0.0, 0.0), walls=WallMotion(omega=om))
    S.state.phi = np.where(g.active, 0.6, 0.0)
    S.refresh()
    return S, g, om


def test_smooth_frictionless_wall_leaves_the_bed_still():
    """Full drum (phi = 0.6, no gravity, no drag), JJ wall with specularity 0 and tan(delta) = 0
    turning at 10 rpm. Answer: tau_w = 0 (002 eq 33), nothing acts on the solids: they stay at rest
    while the no-slip fluid spins up. Bound: 1e-4 omega R after 0.3 s (the solver's residual drag
    rho_s phi_res / tau_res = 0.25 kg/(m^3 s) towards the spinning fluid gives ~5e-6 omega R)."""
    S, g, om = _full_drum_jj(specularity=0.0, wall_friction=0.0)
    while S.state.time < 0.3:
        S.step()
    assert S.max_solid_speed() < 1e-4 * om * R
    assert S.max_fluid_speed() > 0.1 * om * R


def test_rough_wall_turns_the_bed_with_it():
    """Same drum, JJ wall with tan(delta) = 1 and specularity 1. Answer: the Coulomb wall stress
    N_f tan(delta) (N_f = p_s ~ 1e4 Pa) spins the bed up to the wall's rotation: after 0.3 s the solids
    turn as a solid body, within 2.5 % of omega x r everywhere (measured: 0.8 % at the median cell,
    2.0 % in the slowest, a cut cell of alpha 0.03 at the wall)."""
    S, g, om = _full_drum_jj(specularity=1.0, wall_friction=1.0)
    while S.state.time < 0.3:
        S.step()
    a = g.active
    err = np.hypot(S.state.us - S.urx, S.state.vs - S.ury)[a].max() / (om * R)
    assert err < 0.025, err
    assert np.all(S.state.theta >= 0)


# --- (f) the model end to end ------------------------------------------------------------------------


def test_model_runs_kinetic_theory_and_writes_the_granular_temperature(tmp_path):
    """Tiny drum (l/R = 0.1), 001 glass at 10 rpm, kinetic theory (transport) + Schaeffer for 0.3 s
    through drumflow.api.run. Answer: the run finishes, fields.nc holds granular_temperature (units
    m2 s-2, finite and >= 0 inside the drum, some > 0 in the flowing bed) and the checkpoint carries
    theta."""
    import xarray as xr

    from drumflow import api
    from drumflow.case import build_case

    case = build_case({"model": {"kind": "continuum", "continuum": {
        "cell_size_over_radius": 0.1, "solid_stress": "kinetic_theory", "duration_s": 0.3,
        "output_interval_s": 0.1, "checkpoint_interval_s": 0.1, "progress": False}},
        "output": {"directory": str(tmp_path / "kt"), "dpi": 60}})
    out = api.run(case)
    assert out.metrics["simulated_time_s"] == pytest.approx(0.3)
    with xr.open_dataset(out.directory / "fields.nc") as ds:
        th = ds["granular_temperature"].values
        assert ds["granular_temperature"].attrs["units"] == "m2 s-2"
        assert ds["granular_temperature"].dims == ("time", "y", "x")
        inside = np.isfinite(ds["phi_s"].values)
        assert np.all(np.isfinite(th[inside])) and th[inside].min() >= 0.0
        assert th[-1][inside[-1]].max() > 0.0
    with np.load(out.directory / "checkpoints" / "checkpoint.npz") as z:
        assert "theta" in z.files and z["theta"].min() >= 0.0
