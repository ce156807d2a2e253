"""The closure registry, the do-nothing defaults, sums, ContinuumSettings, and Numba use."""

import math

import numba
import numpy as np
import pytest
from pydantic import ValidationError

import dataclasses
import subprocess
import sys
import typing

from drumflow.case.closure_registry import CLOSURE_REGISTRY, closure_row, parameter_inputs
from drumflow.case.continuum import CLOSURE_DEFAULTS, ContinuumNumerics
from drumflow.models.continuum import ContinuumSettings, build_closures
from drumflow.models.continuum.closures import closure_class, closure_inputs, closure_names, drag, mu_i
from drumflow.models.continuum.closures.registry import build_closure
from drumflow.models.continuum.closures.base import (
    DragClosure,
    NoSlipWall,
    SolidState,
    SolidStressClosure,
    SolidStressSum,
)
from drumflow.case.materials import get_fluid, get_material

GLASS, AIR = get_material("glass"), get_fluid("air")


def test_defaults_of_the_settings():
    s = ContinuumSettings()
    assert (s.drag, s.solid_stress, s.frictional, s.wall) == ("gidaspow", "mu_i", "none", "no_slip")
    assert s.pressure_model == "eq11_shear"
    assert s.numerics.courant == 0.8 and s.numerics.max_time_step_s is None
    assert s.cell_size_over_radius == pytest.approx(1 / 37.5)
    assert (s.phi_min_eq11, s.phi_max_eq11, s.e_r_pa) == (0.57, 0.635, 0.05)
    assert (s.jj_fr_pa, s.jj_n, s.jj_p, s.phi_min_friction) == (0.05, 2.0, 5.0, 0.5)
    assert ContinuumSettings(solid_stress="kinetic_theory").frictional == "schaeffer"
    # the resolved settings round-trip (the resolved case is written into every result)
    assert ContinuumSettings(**s.model_dump()) == s


@pytest.mark.parametrize(
    "bad",
    [
        {"drga": "gidaspow"},  # unknown key
        {"drag": "ergun"},
        {"numerics": {"courant": 1.5}},
        {"numerics": {"shear_rate_reg_per_s": -1.0}},
        {"courant": 0.5},  # a numerical key outside its table
        {"cell_size_over_radius": 0.5},  # too coarse to hold a flowing layer
        {"solid_stress": "none"},  # not a registered solid stress
        {"frictional": "linear"},  # needs linear_epsilon_s
        {"internal_friction_angle_deg": 0.5},
        {"phi_min_eq11": 0.64},
        {"output_interval_s": 30.0},
    ],
)
def test_bad_settings_are_errors(bad):
    with pytest.raises(ValidationError):
        ContinuumSettings(**bad)


def test_build_closures_takes_material_values():
    cs = build_closures(ContinuumSettings(), GLASS, AIR)
    (main,) = cs.solid_stress.parts
    assert isinstance(main, mu_i.MuIStress)
    assert (main.mu_s, main.mu_d, main.i0) == (GLASS.mu_s, GLASS.mu_d, GLASS.inertial_number_i0)
    assert main.phi_c == 0.635  # dilatancy_phi_c defaults to phi_max_eq11
    assert cs.drag.name == "gidaspow" and cs.drag.diameter_m == GLASS.particle_diameter_m
    assert cs.extra_fields == ()
    kt = build_closures(
        ContinuumSettings(solid_stress="kinetic_theory", wall="johnson_jackson", restitution_coefficient=0.95),
        GLASS,
        AIR,
    )
    assert kt.solid_stress.names == ("kinetic_theory", "schaeffer")
    assert kt.extra_fields == ("granular_temperature",)
    assert kt.solid_stress.parts[0].restitution == 0.95
    assert kt.wall.wall_friction == GLASS.wall_friction and kt.wall.wall_restitution == 0.95
    # friction angle from the material: atan((0.38 + 0.64)/2) = 27.02 deg -> sin = 0.45426
    assert kt.solid_stress.parts[1].sin_phi == pytest.approx(math.sin(math.atan(0.51)), rel=1e-12)


@pytest.mark.parametrize("family", list(CLOSURE_REGISTRY))
def test_every_registered_closure_builds_and_runs(family):
    for name in closure_names(family):
        cls = closure_class(family, name)
        assert getattr(cls, "name", name) == name  # the class declares the name it is registered under
        overrides = {
            "drag": {"drag": name},
            "solid_stress": {"solid_stress": name},
            "frictional": {"frictional": name, "linear_epsilon_s": 0.01},
            "wall": {"wall": name},
            "end_walls": {"end_walls": name},
        }[family]
        if family == "frictional":
            overrides["solid_stress"] = "kinetic_theory"
        cs = build_closures(ContinuumSettings(**overrides), GLASS, AIR, drum_length_m=0.03)
        assert cs.end_walls.name == (name if family == "end_walls" else "coulomb")
        assert np.all(cs.end_walls.coefficient(np.array([0.0, 50.0]), np.array([0.1, 0.0])) >= 0)
        state = SolidState(
            phi=np.array([0.3, 0.55, 0.6]), shear_rate=np.array([5.0, 1.0, 0.0]),
            granular_temperature=np.array([1e-3, 1e-4, 0.0]),
        )
        stress = cs.solid_stress.evaluate(state)
        assert np.all(np.isfinite(stress.pressure)) and np.all(stress.pressure >= 0)
        assert np.all(stress.viscosity >= 0)
        k = cs.drag.coefficient(state.phi, 0.01)
        assert np.all(k >= 0)
        assert np.all(np.isfinite(cs.wall.shear_stress(0.01, 0.6, 1e-4, 10.0, 100.0)))


def test_unknown_names_are_errors():
    with pytest.raises(KeyError, match="available"):
        closure_class("drag", "ergun")
    with pytest.raises(KeyError, match="available"):
        closure_names("turbulence")


def test_the_schema_allows_exactly_the_registered_names():
    """The names are spelled once, in the registry: the schema's Literal types come from it."""
    for family in CLOSURE_REGISTRY:
        annotation = ContinuumSettings.model_fields[family].annotation
        literal = next(a for a in (annotation, *typing.get_args(annotation)) if typing.get_origin(a) is typing.Literal)
        assert typing.get_args(literal) == closure_names(family)


def test_every_row_names_fields_of_its_class_and_known_inputs():
    """Each registry row maps fields of its class to inputs that :func:`closure_inputs` provides
    (``solid_stress_phi_max`` is added by the builder once the solid stress is made)."""
    inputs = set(closure_inputs(ContinuumSettings(), GLASS, AIR, drum_length_m=0.03)) | {"solid_stress_phi_max"}
    for family, rows in CLOSURE_REGISTRY.items():
        for name in rows:
            cls = closure_class(family, name)
            fields = {f.name for f in dataclasses.fields(cls)}
            for parameter, source in parameter_inputs(closure_row(family, name)[1]).items():
                assert parameter in fields, (family, name, parameter)
                assert source in inputs, (family, name, source)
    assert parameter_inputs("a=x b") == {"a": "x", "b": "b"}


def test_a_new_closure_is_one_class_and_one_registry_line(monkeypatch):
    """The docstring's recipe: a class and a row are all the builder needs."""
    monkeypatch.setitem(CLOSURE_REGISTRY["drag"], "test_drag", ("drumflow.models.continuum.closures.drag:GidaspowDrag",
                                                                "diameter_m=particle_diameter_m fluid_density_kg_m3 "
                                                                "fluid_viscosity_pa_s"))
    made = build_closure("drag", "test_drag", closure_inputs(ContinuumSettings(), GLASS, AIR))
    assert isinstance(made, drag.GidaspowDrag) and made.diameter_m == GLASS.particle_diameter_m


def test_the_settings_load_without_numba_or_the_closures():
    code = ("import sys, drumflow.case.continuum, drumflow.case.closure_registry; "
            "assert 'numba' not in sys.modules and 'drumflow.models' not in sys.modules, sorted(sys.modules)")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_closure_defaults_cover_the_solid_stresses_and_are_numerics():
    for name, by_closure in CLOSURE_DEFAULTS.items():
        assert name in ContinuumNumerics.model_fields and ContinuumNumerics.model_fields[name].default is None
        assert set(by_closure) == set(closure_names("solid_stress")), name


def test_defaults_do_nothing_and_sums_flatten():
    state = SolidState(phi=np.array([0.5, 0.6]), shear_rate=np.array([1.0, 2.0]))
    nothing = SolidStressClosure().evaluate(state)
    assert np.all(nothing.pressure == 0) and np.all(nothing.viscosity == 0) and np.all(nothing.bulk_viscosity == 0)
    assert SolidStressClosure().extra_fields == ()
    assert np.all(DragClosure(0.002, 1.2, 1.8e-5).coefficient(state.phi, 1.0) == 0)
    assert np.all(NoSlipWall().heat_flux(0.1, state.phi, 0.0, 1.0) == 0)
    m = mu_i.MuIStress(rho_s=2363.0, d=0.002, mu_s=0.38, mu_d=0.64)
    total = (SolidStressClosure() + m) + SolidStressClosure()
    assert isinstance(total, SolidStressSum) and total.parts == (m,)
    s_total, s_m = total.evaluate(state), m.evaluate(state)
    assert np.array_equal(s_total.pressure, s_m.pressure) and np.array_equal(s_total.viscosity, s_m.viscosity)


def test_formulas_are_callable_from_numba_kernels():
    @numba.njit
    def cell_loop(phi, slip, gamma):
        k = np.empty(phi.size)
        eta = np.empty(phi.size)
        for i in range(phi.size):
            k[i] = drag.gidaspow(phi[i], slip[i], 0.002, 1.2, 1.8e-5)
            p = mu_i.solid_pressure_eq11(phi[i], 0.57, 0.635, 5e7, 3.0, 5.0, 1e-6) + mu_i.shear_induced_pressure(
                phi[i], gamma[i], 0.002, 2363.0, 0.57, 0.31, 1e-3
            )
            eta[i] = mu_i.effective_viscosity(gamma[i], p, 0.002, 2363.0, 0.38, 0.64, 0.279, 1e-3, math.inf)
        return k, eta

    phi = np.array([0.1, 0.4, 0.5, 0.58])
    slip = np.array([0.01, 0.02, 0.0, 0.1])
    gamma = np.array([1.0, 5.0, 20.0, 0.0])
    k, eta = cell_loop(phi, slip, gamma)
    assert k == pytest.approx(drag.gidaspow(phi, slip, 0.002, 1.2, 1.8e-5), rel=1e-14)
    closure = mu_i.MuIStress(rho_s=2363.0, d=0.002, mu_s=0.38, mu_d=0.64)
    assert eta == pytest.approx(closure.evaluate(SolidState(phi=phi, shear_rate=gamma)).viscosity, rel=1e-14)


def test_every_setting_is_described():
    for model in (ContinuumSettings, ContinuumNumerics):
        for name, info in model.model_fields.items():
            assert info.description, name
    # the numerics live in their table only: no key is spelled in both
    assert not set(ContinuumSettings.model_fields) & set(ContinuumNumerics.model_fields)
