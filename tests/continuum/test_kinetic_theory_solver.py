"""Kinetic theory and the Johnson-Jackson wall in the continuum solver
(drumflow.continuum.solver, drumflow.continuum.granular_temperature), each test with its answer:
(a) homogeneous cooling follows Haff's law, (b) uniform simple shear relaxes to the algebraic
temperature, (c) Theta >= 0 and 0 in empty cells, (d) a bed at rest stays at rest, (e) a frictionless
Johnson-Jackson wall leaves a full drum still and a rough one turns it, (f) the model runs end to end
and writes the granular temperature.
"""

import math

import numpy as np
import pytest

from drumflow.continuum import ContinuumSettings, build_closures
from drumflow.continuum.closures import kinetic_theory as kt
from drumflow.continuum.granular_temperature import advance_granular_temperature
from drumflow.continuum.grid import drum_grid, strip_grid
from drumflow.continuum.solver import ContinuumSolver
from drumflow.continuum.walls import WallMotion
from drumflow.materials import get_fluid, get_material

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


@pytest.mark.parametrize("k_fs", [0.0, 500.0], ids=["no_drag", "drag"])
def test_uniform_shear_relaxes_to_the_algebraic_temperature(k_fs):
    """A fixed uniform shear rate gamma_dot = 20 1/s (D':D' = gamma_dot^2/2, no dilation, no flux,
    no gradients: no conduction) at phi = 0.55, started from Theta = 0. Answer: the steady state of
    002 eq 14 is the local balance production = dissipation + drag exchange, the closure's
    algebraic_temperature; the transport reaches it within 1 %."""
    st = ContinuumSettings(solid_stress="kinetic_theory")
    clo = _kt_closure(st)
    g = strip_grid(2, 2, 0.01)
    phi = np.full(g.shape, 0.55)
    zero = np.zeros(g.shape)
    gam = 20.0
    theta = np.zeros(g.shape)
    for _ in range(1500):
        theta = advance_granular_temperature(theta, phi, 2e-4, zero, zero, 0.0, 0.5 * gam * gam, k_fs, clo, g)
    eq = float(kt.algebraic_temperature(0.55, 0.5 * gam * gam, 0.0, k_fs, clo.rho_s, clo.d, clo.restitution,
                                        clo.phi_max, clo.gap_min))
    assert eq > 0
    assert theta.mean() == pytest.approx(eq, rel=0.01)
    assert np.ptp(theta) < 1e-12 * eq


def test_algebraic_mode_sets_theta_from_the_closure():
    """granular_temperature = "algebraic": after refresh Theta is the closure's algebraic_temperature
    at the state's shear rate (0 for a bed at rest)."""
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
    np.testing.assert_allclose(S.state.theta[inner, 0], eq, rtol=1e-10)
    assert np.all(S.state.theta[inner, 0] > 0)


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
    turn as a solid body, within 2 % of omega x r everywhere."""
    S, g, om = _full_drum_jj(specularity=1.0, wall_friction=1.0)
    while S.state.time < 0.3:
        S.step()
    a = g.active
    err = np.hypot(S.state.us - S.urx, S.state.vs - S.ury)[a].max() / (om * R)
    assert err < 0.02, err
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
