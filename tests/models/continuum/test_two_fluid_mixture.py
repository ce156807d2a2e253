"""The two-fluid model of a binary mixture (002 eqs 21-28; drumflow.models.continuum.two_fluid_mixture
and closures.binary_kinetic_theory): the binary packing limit's limits and peak, the partial
pressures of identical species adding up to Lun's single-phase pressure, the relative velocity's
direction (mutual diffusion down a gradient; heavy grains sink; which size sinks under each
temperature reading), each species' volume conserved over a run, identical species never
segregating, and where the small grains go in a rolling drum under each temperature reading."""

import math

import numpy as np
import pytest

from drumflow.models.continuum.closures import binary_kinetic_theory as bkt
from drumflow.models.continuum.two_fluid_mixture import TwoFluidMixture, _face_relative_force, implicit_relative_velocity

from tests.models.continuum.test_segregation import _mixture_model, _radial_index, _run, _species_volumes

E = 0.9
GAP = 1e-4


def test_binary_packing_limit_gives_each_species_own_limit_and_peaks_at_x_w():
    """Eqs 24-27 (Fedors & Landel): phi_max = phi_S,max at X = 0 and phi_L,max at X = 1; at
    X_w = phi_L,max / q both branches give phi_L,max + k (1 - phi_L,max) phi_S,max (0.7028 for
    0.635 / 0.635 and d_S/d_L = 1/2, k = 1 - sqrt(1/2)); equal sizes keep 0.635 everywhere."""
    pl = ps = 0.635
    ratio = 0.5
    k = 1.0 - math.sqrt(ratio)
    q = pl + (1.0 - pl) * ps
    x_w = pl / q
    peak = pl + k * (1.0 - pl) * ps
    assert bkt.binary_packing_limit(0.0, pl, ps, ratio) == pytest.approx(ps, rel=1e-14)
    assert bkt.binary_packing_limit(1.0, pl, ps, ratio) == pytest.approx(pl, rel=1e-14)
    assert bkt.binary_packing_limit(x_w, pl, ps, ratio) == pytest.approx(peak, rel=1e-13)
    assert bkt.binary_packing_limit(x_w + 1e-9, pl, ps, ratio) == pytest.approx(peak, rel=1e-7)
    assert peak == pytest.approx(0.7028, abs=1e-4)
    xs = np.linspace(0.0, 1.0, 101)
    assert np.all(bkt.binary_packing_limit(xs, pl, ps, ratio) <= peak + 1e-12)
    assert np.allclose(bkt.binary_packing_limit(xs, pl, ps, 1.0), 0.635, rtol=0, atol=1e-14)


def test_identical_species_partial_pressures_add_up_to_lun_pressure_split_by_fraction():
    """Two identical species (2 mm, 2500 kg/m3) at phi_a = 0.2, phi_b = 0.4, Theta = 1e-3:
    p_a + p_b = phi rho Theta (1 + 2 (1 + e) phi g0) with g0 = 1/(1 - (phi/phi_max)^(1/3)) + phi/2
    (eq 22's extra term for one size), and p_a / p_b = 1/2; M = 3 (1+e) pi/2 (2d)^2 g0 phi rho
    / (2 pi 2 rho d^3)."""
    d, rho, th = 2e-3, 2500.0, 1e-3
    mix = TwoFluidMixture(d, d, rho, rho, E, 0.0, 0.635, 0.635, GAP)
    p_a, p_b, M = mix.cell_terms(np.array([0.2]), np.array([0.4]), np.array([th]))
    phi = 0.6
    g0 = 1.0 / (1.0 - (phi / 0.635) ** (1.0 / 3.0)) + 0.5 * phi
    assert float(p_a[0] + p_b[0]) == pytest.approx(phi * rho * th * (1.0 + 2.0 * (1.0 + E) * phi * g0), rel=1e-12)
    assert float(p_a[0] / p_b[0]) == pytest.approx(0.5, rel=1e-12)
    expected_m = 3.0 * (1.0 + E) * (0.5 * math.pi) * (2 * d) ** 2 * g0 * phi * rho / (2.0 * math.pi * 2.0 * rho * d ** 3)
    assert float(M[0]) == pytest.approx(expected_m, rel=1e-12)


def test_relative_drag_coefficient_is_eq_28_per_unit_slip_on_the_relative_acceleration():
    """M |w| = K_ab (1/(phi_a rho_a) + 1/(phi_b rho_b)) with K_ab of eq 28 at the slip |w|
    (1.5 / 3 mm, 2500 / 7800 kg/m3, C_fr = 0.1, g0_ab = 12, |w| = 2 mm/s); K_ab is symmetric."""
    args = (0.2, 0.35, 2500.0, 7800.0, 1.5e-3, 3e-3, E, 0.1, 12.0)
    K = bkt.exchange_coefficient(*args, 2e-3)
    assert bkt.exchange_coefficient(0.35, 0.2, 7800.0, 2500.0, 3e-3, 1.5e-3, E, 0.1, 12.0, 2e-3) == pytest.approx(K, rel=1e-14)
    expected = 3 * (1 + E) * (math.pi / 2 + 0.1 * math.pi ** 2 / 8) * 0.2 * 2500.0 * 0.35 * 7800.0 * (4.5e-3) ** 2 * 12.0 \
        / (2 * math.pi * (2500.0 * 1.5e-3 ** 3 + 7800.0 * 3e-3 ** 3)) * 2e-3
    assert K == pytest.approx(expected, rel=1e-13)
    M = bkt.relative_drag_coefficient(*args)
    assert M * 2e-3 == pytest.approx(K * (1.0 / (0.2 * 2500.0) + 1.0 / (0.35 * 7800.0)), rel=1e-13)


def _vertical_face(mix, phi_a, phi_b, theta, g=-9.81, h=2e-3):
    """The equilibrium w_n [m/s] on the face from a lower cell (index 0) to an upper cell (index 1)."""
    p_a, p_b, M = mix.cell_terms(np.asarray(phi_a, float), np.asarray(phi_b, float), np.asarray(theta, float))
    force = _face_relative_force(p_a[0], p_a[1], p_b[0], p_b[1], phi_a[0], phi_a[1], phi_b[0], phi_b[1],
                                 mix.rho_a, mix.rho_b, g, h)
    return implicit_relative_velocity(0.0, force, 0.5 * (M[0] + M[1]), 1e12)


def test_implicit_relative_velocity_solves_its_step_and_tends_to_the_equilibrium():
    """dw/dt = F - M |w| w with the drag implicit: the result satisfies dt M |w| w + w = w_old + dt F
    to round-off; a long step gives the equilibrium F / sqrt(M |F|) (within 1e-5); a short one
    w_old + dt F (to first order); F = 0 from rest stays 0."""
    for w_old, F, M, dt in ((0.0, 2.0, 5e4, 1e-3), (3e-3, -1.0, 1e3, 1e-2), (-1e-3, 0.5, 10.0, 1e-4)):
        w = implicit_relative_velocity(w_old, F, M, dt)
        assert dt * M * abs(w) * w + w == pytest.approx(w_old + dt * F, rel=1e-12, abs=1e-18)
    assert implicit_relative_velocity(0.0, 2.0, 5e4, 1e6) == pytest.approx(math.sqrt(2.0 / 5e4), rel=1e-5)
    assert implicit_relative_velocity(0.0, -2.0, 5e4, 1e6) == pytest.approx(-math.sqrt(2.0 / 5e4), rel=1e-5)
    assert implicit_relative_velocity(1e-3, 1.0, 1.0, 1e-9) == pytest.approx(1e-3 + 1e-9, rel=1e-9)
    assert implicit_relative_velocity(0.0, 0.0, 5e4, 1e-3) == 0.0


def test_mutual_diffusion_moves_a_species_down_its_own_gradient():
    """Identical species, the same phi and Theta in both cells, more of a in the upper cell: w_a
    points down (from more a to less); uniform shares give w = 0 (to round-off)."""
    mix = TwoFluidMixture(2e-3, 2e-3, 2500.0, 2500.0, E, 0.0, 0.635, 0.635, GAP)
    w = _vertical_face(mix, [0.25, 0.35], [0.35, 0.25], [1e-3, 1e-3])
    assert w < 0.0
    assert abs(_vertical_face(mix, [0.2, 0.3], [0.2, 0.3], [1e-3, 2e-3])) < 1e-6


def test_heavy_grains_sink_through_a_bed_at_rest():
    """Steel (7800) over glass (2500), 2 mm, Theta = 0 (a bed at rest under the algebraic
    temperature): the last term of the relative momentum, (1/rho_a - 1/rho_b)(-rho_m g), moves the
    heavy species down, at sqrt(F/M): eq 28 is the only resistance to relative motion."""
    mix = TwoFluidMixture(2e-3, 2e-3, 7800.0, 2500.0, E, 0.0, 0.635, 0.635, GAP)
    w = _vertical_face(mix, [0.3, 0.3], [0.3, 0.3], [0.0, 0.0])
    rho_m = 0.5 * (7800.0 + 2500.0)
    F = (1.0 / 7800.0 - 1.0 / 2500.0) * rho_m * 9.81
    _, _, M = mix.cell_terms(np.array([0.3]), np.array([0.3]), np.array([0.0]))
    assert w == pytest.approx(-math.sqrt(abs(F) / float(M[0])), rel=1e-5)
    light = TwoFluidMixture(2e-3, 2e-3, 2500.0, 7800.0, E, 0.0, 0.635, 0.635, GAP)
    assert _vertical_face(light, [0.3, 0.3], [0.3, 0.3], [0.0, 0.0]) == pytest.approx(-w, rel=1e-9)


@pytest.mark.parametrize("ratios, small_sinks", [((1.0, 1.0), False), ((0.5625, 2.25), True)])
def test_which_size_sinks_follows_the_partial_pressure_per_unit_mass(ratios, small_sinks):
    """1.5 / 3 mm glass mixed 50/50 in a column whose solid fraction rises with depth (0.55 above,
    0.58 below), Theta the same in both cells: the species whose partial pressure per unit mass,
    Theta_i [1 + 2 (1 + e) sum_k (d_ik/d_i)^3 phi_k g0_ik], grows faster with depth is pushed up.
    With one shared Theta that is the small grain (its cross term has (d_ik/d_i)^3 = 3.375, the
    large one's 0.42): the small grains rise. With each species' temperature Theta (d_i/d_mean)^2
    (d_mean 2 mm) the large grain's is the larger: the small grains sink."""
    mix = TwoFluidMixture(1.5e-3, 3e-3, 2500.0, 2500.0, E, 0.0, 0.635, 0.635, GAP, *ratios)
    w = _vertical_face(mix, [0.29, 0.275], [0.29, 0.275], [1e-3, 1e-3])
    assert (w < 0.0) == small_sinks and w != 0.0


def test_two_fluid_species_volumes_are_conserved_to_round_off():
    """A layered 1.5 / 3 mm load on the kinetic-theory mixture turning for 1 s (l/R = 1/10): each
    species' volume changes by less than 1e-12 of itself."""
    model = _mixture_model(initial_state="layered", solid_stress="kinetic_theory")
    assert model.settings.mixture_model == "two_fluid"
    a0, b0 = _species_volumes(model)
    _run(model, 1.0)
    a1, b1 = _species_volumes(model)
    assert abs(a1 / a0 - 1.0) < 1e-12
    assert abs(b1 / b0 - 1.0) < 1e-12


def test_two_fluid_mixture_of_identical_species_never_segregates():
    """Two identical 2 mm species mixed 50/50 on the kinetic-theory mixture, 1 s: the share stays
    0.5 in every cell holding a bed to 1e-9 and the radial index at 0 (the relative force of
    uniform shares is round-off)."""
    model = _mixture_model(d_a=2e-3, d_b=2e-3, solid_stress="kinetic_theory")
    _run(model, 1.0)
    s = model.solver.state
    bed = model.grid.active & (s.phi > 1e-6)
    assert np.max(np.abs(s.phi_a[bed] / s.phi[bed] - 0.5)) < 1e-9
    assert abs(_radial_index(model)) < 1e-9


@pytest.mark.parametrize("temperature, measured", [("per_species", 0.0166), ("shared", -0.0424)])
def test_the_temperature_reading_decides_whether_small_grains_gather_in_the_core(temperature, measured):
    """1.5 / 3 mm glass loaded mixed, 3 s at 10 rpm on the kinetic-theory mixture (l/R = 1/15):
    with each species' own temperature the small grains sink through the flowing layer into the
    core (radial index 0.0166 measured), with one shared temperature they rise out of it (-0.0424);
    asserted: the sign and half the size; and the mixture listed the other way round gives the
    opposite index to 1e-9 (the model is symmetric under a <-> b)."""
    small_first = _mixture_model(mesh=1.0 / 15.0, solid_stress="kinetic_theory",
                                 mixture_granular_temperature=temperature)
    _run(small_first, 3.0)
    large_first = _mixture_model(d_a=3e-3, d_b=1.5e-3, mesh=1.0 / 15.0, solid_stress="kinetic_theory",
                                 mixture_granular_temperature=temperature)
    _run(large_first, 3.0)
    index = _radial_index(small_first)
    assert np.sign(index) == np.sign(measured) and abs(index) > 0.5 * abs(measured)
    assert _radial_index(large_first) == pytest.approx(-index, abs=1e-9)


def _steps(model, n: int):
    for _ in range(n):
        model.solver.refresh()
        model.solver.step(refreshed=True)


def test_a_two_fluid_run_resumed_from_its_checkpoint_arrays_goes_on_bit_for_bit():
    """120 steps of a layered load in one go, and 60 steps + the checkpoint's arrays
    (:func:`drumflow.models.continuum.model.checkpoint_arrays`, the relative velocity on the faces
    included) restored into a fresh model + 60 steps: every state array equal bit for bit."""
    from drumflow.models.continuum.model import checkpoint_arrays, restore_state

    whole = _mixture_model(initial_state="layered", solid_stress="kinetic_theory")
    _steps(whole, 120)
    first = _mixture_model(initial_state="layered", solid_stress="kinetic_theory")
    _steps(first, 60)
    arrays = {k: np.array(v, copy=True) for k, v in checkpoint_arrays(first.solver.state).items()}
    assert np.any(arrays["w_ax"] != 0.0) and np.any(arrays["w_ay"] != 0.0)
    resumed = _mixture_model(initial_state="layered", solid_stress="kinetic_theory")
    restore_state(resumed.solver, arrays, "test")
    _steps(resumed, 60)
    a, b = checkpoint_arrays(whole.solver.state), checkpoint_arrays(resumed.solver.state)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_the_relative_velocity_is_an_output_field_of_the_two_fluid_form_only():
    """``fields.nc``'s variables (``snapshot_arrays``): the two-fluid form adds ``u_ab``, ``v_ab``,
    the faces' relative velocity at the cell centres (nonzero in the bed after 60 steps of a
    layered load, NaN outside the drum); the segregation equation adds none."""
    from drumflow.models.continuum.model import snapshot_arrays

    two_fluid = _mixture_model(initial_state="layered", solid_stress="kinetic_theory")
    _steps(two_fluid, 60)
    out = snapshot_arrays(two_fluid.solver)
    bed = two_fluid.grid.active & (two_fluid.solver.state.phi > 0.3)
    assert np.all(np.isfinite(out["u_ab"][bed])) and np.any(out["v_ab"][bed] != 0.0)
    assert np.all(np.isnan(out["u_ab"][~two_fluid.grid.active]))
    equation = _mixture_model(initial_state="layered")
    assert "u_ab" not in snapshot_arrays(equation.solver)
