"""``[model.continuum]`` of a case file: the physics a user sets, and its ``numerics`` table.

The keys are split in two. ``[model.continuum]`` holds what a user chooses about the physics and
the run: the closures (names from :mod:`drumflow.case.closure_registry`) and their parameters,
the mesh, the simulated time and output, the initial bed, and the run control (progress,
checkpoints, steady-state detection, guards). ``[model.continuum.numerics]``
(:class:`ContinuumNumerics`) holds how the equations are advanced and regularised -- the Courant
numbers, the time-step limit, the implicit or explicit coupling of the solid pressure, the
Picard iterations of the implicit pressure and their tolerance, the stress solve, the cut-cell
merge threshold and the regularisations of the viscosities -- choices that leave a converged steady state unchanged; most
users never set them. A numerics key written in ``[model.continuum]`` itself is refused with the
table it belongs to.

Numerics whose best value depends on the solid-stress closure are ``None`` by default and take
the closure's value from :data:`CLOSURE_DEFAULTS`, the one table of them
(:func:`drumflow.models.continuum.setup.numerical_setting` reads it when a run is set up).

The defaults that are calibrations (not measured properties: the end-wall friction, E_r, the
dilatancy law's b and phi_c, the shear-rate cap and the regularisations) come from
:mod:`drumflow.case.calibration`, the one declaration of them and of what they were fitted on.

Every field has a default, bounds and a description; unknown keys are errors (``extra="forbid"``).
A physics field left ``None`` takes the material's value when the closures are built
(:func:`drumflow.models.continuum.closures.registry.closure_inputs`): ``inertial_number_i0``,
``restitution_coefficient``, ``internal_friction_angle_deg``, ``wall_friction``,
``wall_restitution``. ``frictional = None`` resolves to ``"schaeffer"`` with
kinetic theory and ``"none"`` with mu(I), and is written back resolved. Angles are in degrees
here; they become radians only in :mod:`drumflow.models.continuum.closures.angles`.

The mesh must hold a flowing layer: ``cell_size_over_radius`` at most
:data:`COARSEST_CELL_SIZE_OVER_RADIUS` (1/8). The mu(I) flowing-layer estimate
(:func:`drumflow.models.analytic.scaling.flowing_depth_estimate_m`, thin-layer mass balance with
a uniform-I Bagnold profile) puts the thinnest layer of Chen et al. (2024)'s Table I drums (R = 75
mm, fill 0.25, 5 rpm, 2 mm beads, dry) at delta = 9.7-9.8 mm = 0.13 R: at l/R = 1/8 that layer
spans one cell above the solid-body bed (and the bed, 0.6 R deep at its centre, five); a coarser
mesh puts the whole layer inside one cell, where no velocity profile across it exists. A fixed
bound, not one per case: it holds at every speed and for every material of the library, and the
fast test meshes (1/8, 1/10) stay allowed; Chen et al. (2024)'s converged mesh is 1/37.5.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from drumflow.case.calibration import calibrated
from drumflow.case.closure_registry import closure_names
from drumflow.case.steady import steady_state_settings

#: coarsest mesh l/R that holds a flowing layer (see the module docstring)
COARSEST_CELL_SIZE_OVER_RADIUS = 1.0 / 8.0

#: numerical settings whose default depends on the solid-stress closure: key of
#: [model.continuum.numerics] -> {solid_stress: default}; a solid stress without a column takes
#: mu_i's. Each value was measured on the default drum and on Taghizadeh et al.'s (004) soybean
#: drum (docs/models/continuum.md, "Coupling and time step" and the grid's "Cell merging of the
#: slivers").
CLOSURE_DEFAULTS: dict[str, dict[str, float]] = {
    "max_time_step_s": {"kinetic_theory": 2.5e-3, "mu_i": 2e-3},        # dt_max [s]
    "acoustic_courant_implicit": {"kinetic_theory": 6.0, "mu_i": 8.0},  # c dt/h of the implicit solid pressure
    "cut_cell_merge_alpha": {"kinetic_theory": 0.01, "mu_i": 0.0},      # cut cells below this share a neighbour's phi
}

DragName = Literal[closure_names("drag")]
SolidStressName = Literal[closure_names("solid_stress")]
FrictionalName = Literal[closure_names("frictional")]
WallName = Literal[closure_names("wall")]
EndWallsName = Literal[closure_names("end_walls")]


class ContinuumNumerics(BaseModel):
    """How the continuum equations are advanced and regularised (``[model.continuum.numerics]``):
    time-step limits and Courant numbers, the solid-pressure coupling, Picard
    iterations, the stress solve, cut-cell merging, the regularisations of the viscosities. Keys
    left absent take their solid-stress closure's default (the one table ``CLOSURE_DEFAULTS`` of
    drumflow.case.continuum)."""

    model_config = ConfigDict(extra="forbid", validate_default=True)

    courant: float = Field(0.8, gt=0, le=1, description="maximum Courant number u dt/h (001: 0.8)")
    max_time_step_s: float | None = Field(
        None, gt=0, le=0.01,
        description="largest time step [s]; default 2.5e-3 with kinetic_theory, 2e-3 with mu_i (on 001's mesh "
        "their rolling steps are set by the pressure waves below that, 2.2e-3 and 1.6-1.7e-3 s; the coarse default "
        "case steps at mu_i's 2e-3, 0.15 deg below its angle at 1e-3); docs/models/continuum.md",
    )
    solid_pressure_coupling: Literal["implicit", "explicit"] = Field(
        "implicit",
        description="solid pressure in the phi update: linearised backward Euler (implicit; no acoustic time-step "
        "limit) or explicit (c dt/h < 0.5; the stable choice for a very stiff E_r such as the printed 5e7 Pa)",
    )
    acoustic_courant_implicit: float | None = Field(
        None, gt=0, le=8,
        description="largest c dt/h of the solid-pressure waves with the implicit coupling; "
        "default 6 with kinetic_theory (its rolling beds keep their angles within 0.07 deg of factor 4), 8 with mu_i "
        "(at 001's mesh the same angles as at 4, within 0.02 deg, with the relaxed shear rate of its "
        "shear-induced pressure); docs/models/continuum.md",
    )
    implicit_pressure_iterations: int = Field(
        5, ge=1, le=20,
        description="most solves of the implicit solid pressure a step: the linearised one, then Picard iterations on "
        "the secant stiffness of the last increment (a convex p_s: the tangent stiffness under-predicts a compression) "
        "until implicit_pressure_tolerance is met; a step that misses it is counted "
        "(guard_counts.pressure_unconverged_steps); docs/models/continuum.md",
    )
    implicit_pressure_tolerance: float = Field(
        0.01, gt=0, le=1,
        description="largest error of the linearised solid pressure a step accepts, abs(p_s(phi_new) - p_s(phi_old) - "
        "k dphi), in units of the pressure of one cell of packed solids, (rho_s - rho_f) phi_max g h; 0.01 moves the "
        "default drum's angle by < 0.001 deg against one solve; docs/models/continuum.md",
    )
    implicit_pressure_reject_residual: float = Field(
        0.0, ge=0, le=1e6,
        description="a step whose linearised solid pressure still errs by more than this after its solves (units of "
        "implicit_pressure_tolerance's: 1 is the pressure of one cell of packed solids) is undone and redone as two "
        "half steps, each checked, at most 6 halvings deep; counted as rejected_steps; 0 (default) = never; 1.0 "
        "lets a short drum's stiff end-wall start run (docs/models/continuum.md)",
    )
    stress_solve: Literal["segregated", "coupled"] = Field(
        "segregated",
        description="implicit solid stress: u and v on one SPD matrix (4/3 eta Laplacian) with the cross terms lagged "
        "(segregated; same steady state, about 10 ms less a step), or the coupled system (SuperLU); the "
        "Johnson-Jackson wall always uses the coupled one",
    )
    cut_cell_merge_alpha: float | None = Field(
        None, ge=0, lt=0.5,
        description="cut cells below this volume fraction share the solid fraction of their widest neighbour "
        "(cell merging of the phi advection; 0: none); default 0.01 with kinetic_theory (whose soft pressure "
        "lets its own unbalanced face fluxes pack a wall sliver), 0 with mu_i (eq 11 holds the slivers; merged, "
        "its 20 rpm bed at l/R 1/20 no longer settles); docs/models/continuum.md",
    )
    shear_rate_reg_per_s: float = Field(
        calibrated("model.continuum.numerics.shear_rate_reg_per_s"), ge=0, le=10,
        description="gamma_reg of eta = mu p / sqrt(gamma_dot^2 + gamma_reg^2) in the mu(I) and frictional "
        "viscosities [1/s] (validation/continuum_regularisation: the angle stops changing as it falls)",
    )
    shear_rate_cap_factor: float = Field(
        calibrated("model.continuum.numerics.shear_rate_cap_factor"), ge=0, le=1e4,
        description="the closures see min(gamma_dot, factor sqrt(g/d)) (700 1/s for 2 mm beads; 0: no cap); a guard "
        "against Green-Gauss gradients in sliver cut cells, counted per run in metrics.json guard_counts "
        "(docs/models/continuum.md, Numerical safeguards)",
    )
    end_wall_slip_reg_m_s: float = Field(
        calibrated("model.continuum.numerics.end_wall_slip_reg_m_s"), gt=0, le=0.1,
        description="u_reg of the end-wall friction's u'/sqrt(|u'|^2 + u_reg^2) [m/s] (docs/models/continuum-walls.md: "
        "the default case's angle moves by +0.002 deg from 1e-4 to 1e-5 and by -0.045 deg at 1e-3)",
    )
    viscosity_max_pa_s: float | None = Field(
        None, gt=0, description="cap eta_max on the mu(I) and frictional viscosities [Pa s]; default: none"
    )
    shear_pressure_relaxation_time_s: float | None = Field(
        None, ge=0, le=1,
        description="time [s] over which eq11_shear's shear-induced pressure follows the shear rate "
        "(d gamma_p/dt = (gamma_dot - gamma_p)/tau; the same steady state); default sqrt(d/g)/4 (3.6 ms for 2 mm "
        "beads); 0: the shear rate of the step, which oscillates step to step in the packed bed from "
        "acoustic_courant_implicit 5 on (docs/models/continuum-solid-stress.md)",
    )


#: the keys of [model.continuum.numerics]
NUMERICS_KEYS = tuple(ContinuumNumerics.model_fields)


class ContinuumSettings(steady_state_settings(window_s=1.0, angle_tol_deg=0.5, ke_tol=0.05, settle_s=1.0)):
    """Settings of the ``continuum`` model: the closures and their physical parameters, the mesh, the
    simulated time and output, the run control; the numerical settings are its table
    ``[model.continuum.numerics]``."""

    model_config = ConfigDict(extra="forbid", validate_default=True)

    # --- closure choices -------------------------------------------------------------------
    drag: DragName = Field(
        "gidaspow", description="interphase drag: Gidaspow (004 eq 9), its blended form, Schiller-Naumann, none"
    )
    solid_stress: SolidStressName = Field(
        "mu_i", description="solid stress: mu(I) (001 eqs 11-14) or kinetic theory (002 eqs 6-17, 004 eqs 8-18)"
    )
    frictional: FrictionalName | None = Field(
        None,
        description="frictional stress added to the solid stress (002 eqs 29-32); "
        "default: schaeffer with kinetic_theory, none with mu_i",
    )
    wall: WallName = Field(
        "no_slip", description="solid wall condition: no-slip rotating wall, or Johnson-Jackson partial slip (002 eq 33)"
    )
    granular_temperature: Literal["transport", "algebraic"] = Field(
        "transport", description="kinetic theory: transport equation (002 eq 14) or its algebraic (local-equilibrium) form"
    )

    # --- mu(I) --------------------------------------------------------------------------------
    inertial_number_i0: float | None = Field(
        None, gt=0, le=10, description="I0 of mu(I) (001 eq 14); default: the material's (0.279, Jop et al. 2006)"
    )
    pressure_model: Literal["eq11", "eq11_shear"] = Field(
        "eq11_shear",
        description="mu(I) solid pressure: 001 eq 11 alone, or eq 11 + the shear-induced pressure of a dilatancy law",
    )
    phi_min_eq11: float = Field(0.57, gt=0, lt=1, description="phi_min of 001 eq 11 [-]")
    phi_max_eq11: float = Field(0.635, gt=0, lt=1, description="phi_max of 001 eq 11 [-]")
    e_r_pa: float = Field(
        calibrated("model.continuum.e_r_pa"), gt=0,
        description="E_r of 001 eq 11 [Pa]: 0.05 Pa (a bed at rest packs at 0.60-0.61, 001 measured 0.618); the "
        "printed 0.05 GPa (5e7) keeps every bed at 0.5702 and needs numerics.solid_pressure_coupling = "
        "'explicit' (docs/models/continuum-solid-stress.md)",
    )
    eq11_exponent_0: float = Field(3.0, gt=0, description="eta_0 of 001 eq 11 [-]")
    eq11_exponent_1: float = Field(5.0, gt=0, description="eta_1 of 001 eq 11 [-]")
    dilatancy_b: float = Field(
        calibrated("model.continuum.dilatancy_b"), gt=0, le=10,
        description="b of the dilatancy law phi(I) = phi_c / (1 + b I) [-]; default: a chosen calibration "
        "(drumflow.case.calibration: the order of measured dilatancy, not fitted)",
    )
    dilatancy_phi_c: float | None = Field(
        None, gt=0, lt=1, description="phi_c of the dilatancy law [-]; default: phi_max_eq11 (a chosen calibration, "
        "drumflow.case.calibration)"
    )

    # --- binary mixtures (docs/models/continuum-segregation.md, continuum-two-fluid-mixture.md) --
    mixture_model: Literal["segregation_equation", "two_fluid"] | None = Field(
        None, description="how a [mixture]'s species move apart: the segregation equation (Gray & Thornton / Fan et "
        "al.) or the two-fluid kinetic theory of 002 eqs 21-28 (needs solid_stress = 'kinetic_theory'); default: "
        "two_fluid with kinetic_theory, segregation_equation with mu_i",
    )
    mixture_granular_temperature: Literal["per_species", "shared"] = Field(
        "per_species", description="two_fluid: each species' granular temperature (002 eq 21's Theta_si): "
        "per_species, the local balance of its own grains in the mixture's shear, Theta (d_i/d_mean)^2; or shared, "
        "the mixture's Theta for both",
    )
    solid_solid_friction_coefficient: float = Field(
        calibrated("model.continuum.solid_solid_friction_coefficient"), ge=0, le=10,
        description="C_fr of the solid-solid exchange of 002 eq 28 [-]; default 0 (chosen: collisions alone, "
        "drumflow.case.calibration); used with mixture_model = 'two_fluid'",
    )
    segregation_size_coefficient: float = Field(
        calibrated("model.continuum.segregation_size_coefficient"), ge=0, le=10,
        description="C_d of the size-segregation length S_d = C_d d_s ln(d_l/d_s) [-]; default: Schlick et al. "
        "2015's fit (a chosen calibration, drumflow.case.calibration); used with a [mixture]",
    )
    segregation_density_coefficient: float = Field(
        calibrated("model.continuum.segregation_density_coefficient"), ge=0, le=10,
        description="C_rho of the density-segregation length S_rho = C_rho d ln(rho_h/rho_l), d the mean diameter [-]; default: Xiao "
        "et al. 2016's fit (chosen); used with a [mixture]",
    )
    mixing_diffusion_coefficient: float = Field(
        calibrated("model.continuum.mixing_diffusion_coefficient"), ge=0, le=10,
        description="C_D of the shear-induced diffusivity D = C_D gamma_dot d_bar^2 [-]; default: Utter & Behringer "
        "2004's measurement (chosen); used with a [mixture]",
    )

    # --- kinetic theory ---------------------------------------------------------------------------
    packing_limit: float = Field(
        0.635, gt=0.3, lt=0.75, description="phi_max of the radial distribution g0 (004 eq 14) [-]"
    )
    restitution_coefficient: float | None = Field(
        None, gt=0, le=1, description="particle-particle restitution e [-]; default: the material's"
    )

    # --- frictional ---------------------------------------------------------------------------
    internal_friction_angle_deg: float | None = Field(
        None, ge=1, lt=90, description="friction angle of Schaeffer / Johnson-Jackson [deg]; default: the material's"
    )
    frictional_pressure_law: Literal["johnson_jackson", "schaeffer", "none"] = Field(
        "johnson_jackson", description="frictional pressure: 002 eq 31, OpenFOAM's Schaeffer 1e24 (phi - phi_min)^10, none"
    )
    phi_min_friction: float = Field(0.5, gt=0, lt=1, description="phi_min_fr of 002 eq 31 [-]")
    jj_fr_pa: float = Field(0.05, ge=0, description="Fr of 002 eq 31 [Pa] (OpenFOAM default 0.05)")
    jj_n: float = Field(2.0, gt=0, description="exponent n of 002 eq 31 [-]")
    jj_p: float = Field(5.0, gt=0, description="exponent p of 002 eq 31 [-]")
    schaeffer_viscosity_pressure: Literal["total", "frictional"] = Field(
        "total", description="pressure in Schaeffer's viscosity: total p_s (004 eq 19) or frictional only (OpenFOAM)"
    )
    jj_viscosity_form: Literal["plastic", "openfoam"] = Field(
        "plastic", description="002 eq 30: plastic |tau| = p_fr sin(phi), or OpenFOAM's eta = 0.5 s p_fr sin(phi)"
    )
    linear_epsilon_s: float | None = Field(
        None, gt=0, description="epsilon of 002 eq 32 [s]; required when frictional = linear"
    )

    # --- walls ----------------------------------------------------------------------------------
    end_walls: EndWallsName = Field(
        "coulomb",
        description="friction of the drum's flat end walls on the cross-section (Jop et al. 2005 side-wall "
        "term, docs/models/continuum-walls.md): coulomb, or none (an infinitely long drum)",
    )
    end_wall_friction: float | None = Field(
        None, ge=0, le=5,
        description="effective grain-end-wall friction coefficient mu_w K [-] (K = 1: the wall-normal stress is "
        "the granular pressure); default: the calibrated value for fluid.state (drumflow.case.calibration: "
        f"gas {calibrated('model.continuum.end_wall_friction', 'gas'):g}, fitted on 001 Table I dry glass at 5 and "
        f"10 rpm; liquid {calibrated('model.continuum.end_wall_friction', 'liquid'):g}, fitted on submerged glass "
        "at 5 rpm)",
    )
    specularity: float = Field(0.1, ge=0, le=1, description="specularity coefficient of 002 eq 33 [-]")
    wall_friction: float | None = Field(
        None, ge=0, le=5, description="particle-wall friction tan(delta) of 002 eq 33 [-]; default: the material's"
    )
    wall_restitution: float | None = Field(
        None, gt=0, le=1, description="particle-wall restitution e_w [-]; default: the particle-particle e"
    )

    # --- mesh, time, output ---------------------------------------------------------------------
    cell_size_over_radius: float = Field(
        1.0 / 37.5, gt=0, le=COARSEST_CELL_SIZE_OVER_RADIUS,
        description="mesh size l/R (001's converged mesh: 1/37.5); at most 1/8, the coarsest mesh that holds a "
        "flowing layer (the thinnest of 001's Table I, 0.13 R deep by the mu(I) estimate, spans one cell)",
    )
    duration_s: float = Field(20.0, gt=0, description="simulated time [s]")
    output_interval_s: float = Field(0.1, gt=0, description="interval between written fields [s]")
    initial_motion: Literal["rest", "rigid"] = Field(
        "rest", description="initial bed: at rest with the wall turning, or turning with the drum as a solid body"
    )

    # --- numerics -------------------------------------------------------------------------------
    numerics: ContinuumNumerics = Field(
        default_factory=ContinuumNumerics,
        description="numerical settings [model.continuum.numerics]: time step, Courant numbers, coupling, Picard "
        "iterations, stress solve, cut-cell merging, regularisations",
    )

    # --- run control (the run loop) ---------------------------------------------------------------
    progress: bool = Field(True, description="show a progress bar on stderr")
    checkpoint_interval_s: float = Field(1.0, gt=0, le=1e5, description="checkpoints every [s] of simulated time")
    resume: bool = Field(False, description="continue from the last checkpoint in the result folder")
    threads: int | None = Field(
        None, ge=1, le=1024, description="Numba threads; absent = all (the solver's kernels are serial so far)"
    )
    guard_speed_factor: float = Field(
        10.0, gt=1, le=1e4,
        description="guard: stop when a solid speed exceeds this times (omega R + sqrt(4 g R)) [-]",
    )
    guard_mass_drift: float = Field(
        1e-6, gt=0, le=1, description="guard: stop when the solid mass drifts by more than this (relative)"
    )

    @model_validator(mode="before")
    @classmethod
    def _numerics_in_their_table(cls, data):
        """A numerical key written in [model.continuum] itself: one line naming its table."""
        if isinstance(data, dict):
            for key in data:
                if key in NUMERICS_KEYS:
                    raise ValueError(
                        f"model.continuum.{key}: a numerical setting, set in [model.continuum.numerics] "
                        f"(model.continuum.numerics.{key})"
                    )
        return data

    @field_validator("cell_size_over_radius", mode="before")
    @classmethod
    def _holds_a_flowing_layer(cls, value):
        """Refuse a mesh too coarse to hold a flowing layer, with the coarsest useful one."""
        if isinstance(value, (int, float)) and not isinstance(value, bool) and value > COARSEST_CELL_SIZE_OVER_RADIUS:
            raise ValueError(
                f"model.continuum.cell_size_over_radius = {value!r}: too coarse to hold a flowing layer (the "
                "thinnest of 001's Table I drums, 0.13 R deep by the mu(I) estimate, would lie inside one cell); "
                f"the coarsest useful mesh is l/R = 1/8 ({COARSEST_CELL_SIZE_OVER_RADIUS:g}), "
                "001's converged one 1/37.5 (0.02667)"
            )
        return value

    @model_validator(mode="after")
    def _check(self) -> "ContinuumSettings":
        if self.frictional is None:
            self.frictional = "schaeffer" if self.solid_stress == "kinetic_theory" else "none"
        if self.mixture_model is None:
            self.mixture_model = "two_fluid" if self.solid_stress == "kinetic_theory" else "segregation_equation"
        if self.mixture_model == "two_fluid" and self.solid_stress != "kinetic_theory":
            raise ValueError(f"mixture_model = 'two_fluid' needs solid_stress = 'kinetic_theory' (its partial pressures, "
                             f"002 eq 21, take the granular temperature), got {self.solid_stress!r}")
        if self.frictional == "linear" and self.linear_epsilon_s is None:
            raise ValueError("frictional = 'linear' needs linear_epsilon_s [s] (002 eq 32 gives no value)")
        if not self.phi_min_eq11 < self.phi_max_eq11:
            raise ValueError(f"phi_min_eq11 ({self.phi_min_eq11}) must be below phi_max_eq11 ({self.phi_max_eq11})")
        if not self.phi_min_friction < self.packing_limit:
            raise ValueError(
                f"phi_min_friction ({self.phi_min_friction}) must be below packing_limit ({self.packing_limit})"
            )
        if self.output_interval_s > self.duration_s:
            raise ValueError(
                f"output_interval_s ({self.output_interval_s}) exceeds duration_s ({self.duration_s})"
            )
        return self

    def end_wall_friction_for(self, fluid_state: str) -> float:
        """The end walls' friction a run in a fluid of ``fluid_state`` uses: the given value, else
        the calibrated one for that state (:mod:`drumflow.case.calibration`)."""
        if self.end_wall_friction is not None:
            return self.end_wall_friction
        return calibrated("model.continuum.end_wall_friction", fluid_state)
