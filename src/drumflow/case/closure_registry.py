"""The continuum model's closures by family: name -> the class that implements it and the case
inputs its parameters take. One table, read by the ``[model.continuum]`` schema (its allowed
names, :mod:`drumflow.case.continuum`) and by the closure builder
(:func:`drumflow.models.continuum.closures.registry.build_closures`, which imports each class
with :mod:`importlib` when a run is set up). This module imports nothing, so that reading a case
file loads neither the closures nor Numba.

The shape is LAMMPS GRANULAR's (``gran_sub_mod_*``): each closure family (drag, solid stress,
frictional stress, drum wall, end walls) is a family of sub-models; each sub-model is one class in
its own module that declares its ``name`` and its parameters (the fields of a frozen dataclass, in
SI, the equations in the module's docstring); one row here registers it.

A row is ``name: ("module:Class", "parameter=input parameter=input ...")``: the class, and for
each of its dataclass fields that the case sets, the input it takes (a bare ``parameter`` takes
the input of the same name). The inputs (:func:`~drumflow.models.continuum.closures.registry.closure_inputs`)
are the keys of ``[model.continuum]`` and of its ``numerics`` table with every absent value
resolved (``inertial_number_i0``, ``restitution_coefficient``, ``internal_friction_angle_deg``,
``wall_friction``, ``wall_restitution`` from the material;
``dilatancy_phi_c`` from ``phi_max_eq11``; ``viscosity_max_pa_s`` infinite), plus
``particle_density_kg_m3``, ``particle_diameter_m``, ``mu_s``, ``mu_d`` (the material),
``fluid_density_kg_m3``, ``fluid_viscosity_pa_s`` (the fluid), ``drum_length_m``,
``end_walls_turning`` (the drum's ``end_walls`` is ``rotating``) and ``solid_stress_phi_max`` (the ``phi_max`` of the solid stress in use). A field not named in the
row keeps its dataclass default.

Adding a closure is one file and one line. For example, Di Felice's drag (Di Felice 1994, Int. J.
Multiphase Flow 20, 153: the Wen-Yu form with the fixed exponent 2.65 replaced by
chi(Re) = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)): the file
``models/continuum/closures/di_felice.py`` holds the formula as a Numba ufunc
(:mod:`drumflow.models.continuum.closures._numba`) ``di_felice(phi_s, slip, d, rho_f, mu_f)`` and
the class ::

    @dataclass(frozen=True)
    class DiFeliceDrag(DragClosure):
        '''K = 3/4 C_D phi_s phi_f rho_f |u_f - u_s| / d * phi_f^(-chi(Re)) (Di Felice 1994).'''

        name: ClassVar[str] = "di_felice"

        @property
        def kernel(self):
            return di_felice

and the line under ``"drag"`` below::

    "di_felice": ("drumflow.models.continuum.closures.di_felice:DiFeliceDrag", _DRAG),

after which ``drag = "di_felice"`` is a valid case key (the schema's allowed names come from this
table) and the builder makes it. A closure with a parameter of its own adds that field to its
class, the key to ``[model.continuum]`` (:class:`drumflow.case.continuum.ContinuumSettings`,
which describes and bounds it) and ``field=key`` to its row.
"""

from __future__ import annotations

_CLOSURES = "drumflow.models.continuum.closures"

#: the inputs of every drag closure (:class:`.closures.base.DragClosure`'s fields)
_DRAG = "diameter_m=particle_diameter_m fluid_density_kg_m3 fluid_viscosity_pa_s"
#: the inputs shared by the frictional stresses (Rong et al. 2022 eqs 29-32)
_FRICTIONAL = ("friction_angle_deg=internal_friction_angle_deg pressure_law=frictional_pressure_law fr=jj_fr_pa "
               "n=jj_n p_exp=jj_p phi_min_fr=phi_min_friction phi_max=packing_limit "
               "shear_rate_reg=shear_rate_reg_per_s eta_max=viscosity_max_pa_s")

#: family -> name -> ("module:Class", "parameter=input ..."); the first name of a family is not
#: necessarily its default (the schema states the defaults)
CLOSURE_REGISTRY: dict[str, dict[str, tuple[str, str]]] = {
    "drag": {
        "gidaspow": (f"{_CLOSURES}.drag:GidaspowDrag", _DRAG),
        "gidaspow_blended": (f"{_CLOSURES}.drag:GidaspowBlendedDrag", _DRAG),
        "schiller_naumann": (f"{_CLOSURES}.drag:SchillerNaumannDrag", _DRAG),
        "none": (f"{_CLOSURES}.drag:NoDrag", _DRAG),
    },
    "solid_stress": {
        "mu_i": (f"{_CLOSURES}.mu_i:MuIStress",
                 "rho_s=particle_density_kg_m3 d=particle_diameter_m mu_s mu_d i0=inertial_number_i0 pressure_model "
                 "phi_min=phi_min_eq11 phi_max=phi_max_eq11 e_r=e_r_pa eta0=eq11_exponent_0 eta1=eq11_exponent_1 "
                 "phi_c=dilatancy_phi_c b=dilatancy_b shear_rate_reg=shear_rate_reg_per_s eta_max=viscosity_max_pa_s"),
        "kinetic_theory": (f"{_CLOSURES}.kinetic_theory:KineticTheoryStress",
                           "rho_s=particle_density_kg_m3 d=particle_diameter_m restitution=restitution_coefficient "
                           "phi_max=packing_limit temperature=granular_temperature"),
    },
    "frictional": {
        "schaeffer": (f"{_CLOSURES}.frictional:SchaefferStress",
                      f"{_FRICTIONAL} viscosity_pressure=schaeffer_viscosity_pressure"),
        "johnson_jackson": (f"{_CLOSURES}.frictional:JohnsonJacksonStress",
                            f"{_FRICTIONAL} viscosity_form=jj_viscosity_form"),
        "linear": (f"{_CLOSURES}.frictional:LinearStress", f"{_FRICTIONAL} epsilon_s=linear_epsilon_s"),
        "none": (f"{_CLOSURES}.base:SolidStressClosure", ""),
    },
    "wall": {
        "no_slip": (f"{_CLOSURES}.base:NoSlipWall", ""),
        "johnson_jackson": (f"{_CLOSURES}.walls:JohnsonJacksonWall",
                            "rho_s=particle_density_kg_m3 phi_max=solid_stress_phi_max specularity wall_friction "
                            "wall_restitution"),
    },
    "end_walls": {
        "coulomb": (f"{_CLOSURES}.end_walls:CoulombEndWalls", "friction=end_wall_friction length=drum_length_m "
                    "turning=end_walls_turning velocity_reg=end_wall_slip_reg_m_s"),
        "none": (f"{_CLOSURES}.end_walls:NoEndWalls", ""),
    },
}


def closure_families() -> tuple[str, ...]:
    """The closure families: ``drag``, ``solid_stress``, ``frictional``, ``wall``, ``end_walls``."""
    return tuple(CLOSURE_REGISTRY)


def closure_names(family: str) -> tuple[str, ...]:
    """The names a case may give for ``family``; KeyError naming the families for another."""
    try:
        return tuple(CLOSURE_REGISTRY[family])
    except KeyError:
        raise KeyError(f"unknown closure family {family!r}; available: {', '.join(CLOSURE_REGISTRY)}") from None


def closure_row(family: str, name: str) -> tuple[str, str]:
    """The registry row of closure ``name`` of ``family``; KeyError naming the available ones."""
    names = closure_names(family)
    if name not in names:
        raise KeyError(f"unknown {family} closure {name!r}; available: {', '.join(names)}")
    return CLOSURE_REGISTRY[family][name]


def parameter_inputs(spec: str) -> dict[str, str]:
    """``"a=x b"`` -> ``{"a": "x", "b": "b"}``: each parameter of a row and the input it takes."""
    pairs = (item.partition("=") for item in spec.split())
    return {parameter: source or parameter for parameter, _, source in pairs}
