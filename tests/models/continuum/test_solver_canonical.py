"""Canonical tests of the two-phase solver core (drumflow.models.continuum.solver), each with its analytic
answer: (a) a bed at rest stays at rest, (b) a settling column packs without overshoot,
(c) steady uniform mu(I) flow down a rough incline is Bagnold's, (d) a full drum turns as a solid body.
"""

import math

import numpy as np
import pytest

from drumflow.models.continuum import ContinuumSettings, build_closures
from drumflow.models.continuum.closures import mu_i
from drumflow.models.continuum.grid import drum_grid, strip_grid
from drumflow.models.continuum.solver import ContinuumSolver, SolverOptions
from drumflow.models.continuum.walls import WallMotion
from drumflow.case.materials import get_fluid, get_material

GLASS, AIR = get_material("glass"), get_fluid("air")
RHO = GLASS.particle_density_kg_m3
R = 0.075


def _solver(grid, settings=None, **kw):
    cl = build_closures(settings or ContinuumSettings(), GLASS, AIR)
    return ContinuumSolver(grid, cl, RHO, AIR.density_kg_m3, AIR.viscosity_pa_s, **kw)


# --- (a) ---------------------------------------------------------------------------------------


def test_bed_at_rest_in_a_still_drum_stays_at_rest():
    """Half-filled still drum, dry glass, default closures (mu(I), eq 11 + shear pressure, Gidaspow),
    bed in the discrete hydrostatic equilibrium. Answer: u_s = u_f = 0. Spurious speeds < 1e-6 m/s
    (they stay near 1e-11), solid volume conserved to 1e-12, phi unchanged."""
    g = drum_grid(R, 1 / 10)
    S = _solver(g)
    S.set_bed_at_rest(0.0)
    phi0 = S.state.phi.copy()
    m0 = S.state.solid_volume(g)
    for _ in range(300):
        S.step()
    assert S.state.time > 0.01
    assert S.max_solid_speed(phi_min=1e-3) < 1e-6
    assert S.max_fluid_speed() < 1e-6
    assert abs(S.state.solid_volume(g) / m0 - 1) < 1e-12
    assert np.abs(S.state.phi - phi0).max() < 1e-9


# --- (b) ---------------------------------------------------------------------------------------


def _eq11_inverse(p, settings):
    lo, hi = settings.phi_min_eq11, settings.phi_max_eq11
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        val = mu_i.solid_pressure_eq11(mid, settings.phi_min_eq11, settings.phi_max_eq11, settings.e_r_pa,
                                       settings.eq11_exponent_0, settings.eq11_exponent_1, 1e-6)
        lo, hi = (lo, mid) if val > p else (mid, hi)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("implicit", [False, True], ids=["explicit_p_s", "implicit_p_s"])
def test_settling_column_packs_without_overshoot(implicit):
    """A 4 cm closed column in air, phi = 0.3 in its lower half, falls and packs. eq 11 with
    E_r = 0.05 Pa (so that the bed packs near phi_max = 0.635 and the bound is tested hard), solid
    pressure explicit and implicit. Answers: phi never exceeds phi_max (nor goes below 0); solid
    volume conserved to 1e-12; the settled bed's bottom cell is at the packing that carries the
    overburden, eq11(phi_0) = (rho_s - rho_f) g (M - phi_0 h/2), M the solid volume per unit area;
    the settled bed hardly moves (phi changes by < 5e-4 over its last 0.05 s: slow compaction) and its cells below
    the surface cell move at < 5e-3 m/s (the two surface cells keep cell velocities of mm/s to cm/s
    that carry no flux: a known artefact, docs/models/continuum.md)."""
    st = ContinuumSettings(e_r_pa=0.05, pressure_model="eq11")
    g = strip_grid(1, 40, 0.001)
    S = _solver(g, st, options=SolverOptions(implicit_solid_pressure=implicit))
    S.state.phi = np.where(g.cy < 0.02, 0.3, 0.0)
    m0 = S.state.solid_volume(g)
    peak = 0.0
    phi_late = None
    while S.state.time < 0.3:
        S.step()
        if phi_late is None and S.state.time >= 0.25:
            phi_late = S.state.phi.copy()
        peak = max(peak, S.state.phi.max())
        assert S.state.phi.min() >= -1e-13
    assert peak <= S.phi_max + 1e-13
    assert abs(S.state.solid_volume(g) / m0 - 1) < 1e-12
    M = m0 / (g.nx * g.h)
    phi0 = S.state.phi[0, 0]
    expect = _eq11_inverse((RHO - AIR.density_kg_m3) * (-S.g[1]) * (M - 0.5 * phi0 * g.h), st)
    assert phi0 == pytest.approx(expect, abs=2e-3)
    assert np.abs(S.state.phi - phi_late).max() < 5e-4
    bed = S.state.phi > 0.5
    top = np.nonzero(bed[:, 0])[0].max()
    bed[top, 0] = False
    assert np.hypot(S.state.us, S.state.vs)[bed].max() < 5e-3  # at rest, up to slow creep


# --- (c) ---------------------------------------------------------------------------------------


def _bagnold_setup(ny, start, H=0.02, theta_deg=25.0):
    """Periodic strip of depth H, rough (no-slip) base, free-slip lid, gravity tilted by theta.
    mu(I) = tan(theta) gives I; eq11_shear's dilatancy law gives the uniform phi = phi_c/(1 + b I);
    Bagnold: u(z) = (2/3)(I/d) sqrt(phi g cos theta) (H^1.5 - (H - z)^1.5). phi_c = 0.57 (eq 11's
    phi_min, below which eq 11 vanishes): the layer's pressure is then the shear-induced one alone."""
    th = math.radians(theta_deg)
    st = ContinuumSettings(dilatancy_phi_c=0.57)
    mu = math.tan(th)
    i0 = 0.279
    inertial = i0 * (mu - GLASS.mu_s) / (GLASS.mu_d - mu)
    phi_b = st.dilatancy_phi_c / (1 + st.dilatancy_b * inertial)
    d = GLASS.particle_diameter_m
    g = strip_grid(1, ny, H / ny, top="free_slip")
    S = _solver(g, st, gravity=(9.81 * math.sin(th), -9.81 * math.cos(th)))
    z = g.cy[:, 0]
    u_b = (2 / 3) * (inertial / d) * math.sqrt(phi_b * 9.81 * math.cos(th)) * (H**1.5 - (H - z) ** 1.5)
    S.state.phi[:] = phi_b
    S.state.us[:, 0] = start * u_b
    S.state.uf[:] = S.state.us
    S.state.usx[:, 0] = start * u_b
    S.state.ufx[:] = S.state.usx
    return S, u_b, phi_b


def test_bagnold_profile_is_steady():
    """Started on the analytic profile, the flow stays on it: within 3 % above the base cell and
    7 % in the base cell (the no-slip wall flux is first order: 10 cells over the depth), at
    uniform phi (the surface cell within 0.01)."""
    S, u_b, phi_b = _bagnold_setup(10, 1.0)
    while S.state.time < 0.05:
        S.step()
    ratio = S.state.us[:, 0] / u_b
    assert np.all(np.abs(ratio[1:] - 1) < 0.03), ratio
    assert abs(ratio[0] - 1) < 0.07, ratio
    # uniform phi below the surface cell (where p_s -> 0 and the shear pressure is under-resolved)
    assert np.allclose(S.state.phi[:-1], phi_b, atol=2e-3)
    assert abs(S.state.phi[-1, 0] - phi_b) < 1e-2


def test_incline_flow_converges_to_bagnold():
    """Started at 0.8 of the analytic profile, after 0.4 s the profile is Bagnold's within 7 % in
    every cell (the cell at the base, first order at the wall, is the worst) and within 3 % at the
    surface."""
    S, u_b, _ = _bagnold_setup(10, 0.8)
    while S.state.time < 0.4:
        S.step()
    ratio = S.state.us[:, 0] / u_b
    assert np.all(np.abs(ratio - 1) < 0.07), ratio
    assert abs(ratio[-1] - 1) < 0.03


# --- (d) ---------------------------------------------------------------------------------------


def _full_drum(gravity):
    st = ContinuumSettings(e_r_pa=0.05, pressure_model="eq11")
    g = drum_grid(R, 1 / 10)
    om = 10 * 2 * math.pi / 60
    S = _solver(g, st, gravity=(0.0, -gravity), walls=WallMotion(omega=om))
    if gravity > 0:
        S.set_bed_at_rest(1.0)
    else:
        S.state.phi = np.where(g.active, 0.6, 0.0)
        S.refresh()
    return S, g, om


def test_full_drum_spins_up_to_solid_body_rotation():
    """Fill 1, no gravity, started at rest; the no-slip wall turns at 10 rpm. Answer: u = omega x r.
    After 0.3 s the solids are within 1 % of omega R everywhere (the fluid within 2 %), mass
    conserved to 1e-12."""
    S, g, om = _full_drum(0.0)
    m0 = S.state.solid_volume(g)
    while S.state.time < 0.3:
        S.step()
    a = g.active
    err_s = np.hypot(S.state.us - S.urx, S.state.vs - S.ury)[a].max() / (om * R)
    err_f = np.hypot(S.state.uf - S.urx, S.state.vf - S.ury)[a].max() / (om * R)
    assert err_s < 0.01 and err_f < 0.02
    assert abs(S.state.solid_volume(g) / m0 - 1) < 1e-12
    assert S.state.phi.max() <= S.phi_max + 1e-13


def test_full_drum_with_gravity_turns_as_a_solid_body():
    """Fill 1 with gravity, bed in hydrostatic equilibrium, wall at 10 rpm from rest: after 0.5 s the
    solids are within 1 % of omega x r, the fluid within 4 %."""
    S, g, om = _full_drum(9.81)
    while S.state.time < 0.5:
        S.step()
    a = g.active
    err_s = np.hypot(S.state.us - S.urx, S.state.vs - S.ury)[a].max() / (om * R)
    err_f = np.hypot(S.state.uf - S.urx, S.state.vf - S.ury)[a].max() / (om * R)
    assert err_s < 0.01 and err_f < 0.04


# --- first rotating-drum run (not a validation) ------------------------------------------------


def _surface_angle_deg(S):
    """Mid-chord straight-line fit of the phi = 0.3 crossing per column (inner 60 % of the chord)."""
    g, phi = S.grid, S.state.phi
    xs, ys = [], []
    for i in range(g.nx):
        col, act = phi[:, i], g.active[:, i]
        js = np.nonzero(act & (col > 0.3))[0]
        if js.size == 0 or act.sum() < 3:
            continue
        top = js.max()
        if top + 1 < g.ny and act[top + 1]:
            f = (col[top] - 0.3) / max(col[top] - col[top + 1], 1e-12)
            xs.append(g.xc[i])
            ys.append(g.yc[top] + f * g.h)
    xs, ys = np.array(xs), np.array(ys)
    mid = np.abs(xs) < 0.6 * np.abs(xs).max()
    return math.degrees(math.atan(np.polyfit(xs[mid], ys[mid], 1)[0]))


def test_first_drum_run_rolls_and_conserves_mass():
    """001 drum (R = 75 mm), dry glass, 10 rpm, 25 % fill, l/R = 1/10, the model's default mu(I)
    closures (eq11_shear, dilatancy_phi_c = phi_max, E_r = 0.05 Pa; no drum length: no end-wall
    friction, the 2D model alone). From rest,
    after 0.6 s: the surface has risen towards +x (SPEC convention) beyond 10 deg (20.2 deg
    measured), the solids move at less than 5 m/s, mass conserved to 1e-10, 0 <= phi <= phi_max.
    (The angle at steady state is validated in validation/continuum_table1.) An earlier version
    of this test used dilatancy_phi_c = 0.60, a setting under which dilute cells reach 100-300 m/s
    and the surface at 0.6 s depends on round-off.)"""
    st = ContinuumSettings()
    g = drum_grid(R, 1 / 10)
    om = 10 * 2 * math.pi / 60
    S = _solver(g, st, walls=WallMotion(omega=om))
    lo, hi = -R, R
    for _ in range(60):
        m = 0.5 * (lo + hi)
        th = math.acos(max(-1.0, min(1.0, -m / R)))
        area = R * R * (th - math.sin(th) * math.cos(th))
        lo, hi = (m, hi) if area < 0.25 * math.pi * R * R else (lo, m)
    S.set_bed_at_rest(0.5 * (lo + hi))
    m0 = S.state.solid_volume(g)
    while S.state.time < 0.6:
        S.step()
    assert abs(S.state.solid_volume(g) / m0 - 1) < 1e-10
    assert S.state.phi.min() >= -1e-13 and S.state.phi.max() <= S.phi_max + 1e-13
    assert _surface_angle_deg(S) > 10.0
    assert S.max_solid_speed() < 5.0
