"""Closure families -> {name: implementation}: one row per closure, read by the settings schema,
the solver, the docs and the tests.

``build_closures(settings, material, fluid)`` turns validated :class:`.settings.ContinuumSettings`
plus the case's material and fluid into a :class:`ClosureSet`: the drag closure, the solid-stress
closure (a :class:`.base.SolidStressSum` of the chosen solid stress and frictional stress) and the
wall closure, with every parameter in SI and every angle converted once (:mod:`.angles`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from drumflow.models.continuum.closures.base import DragClosure, SolidStressClosure, SolidStressSum, WallClosure
from drumflow.models.continuum.closures.drag import GidaspowBlendedDrag, GidaspowDrag, NoDrag, SchillerNaumannDrag
from drumflow.models.continuum.closures.end_walls import CoulombEndWalls, NoEndWalls
from drumflow.models.continuum.closures.frictional import JohnsonJacksonStress, LinearStress, SchaefferStress
from drumflow.models.continuum.closures.kinetic_theory import KineticTheoryStress
from drumflow.models.continuum.closures.mu_i import MuIStress
from drumflow.models.continuum.closures.walls import JohnsonJacksonWall, NoSlipWall

#: family -> name -> (implementation, one-line description)
CLOSURES: dict[str, dict[str, tuple[type, str]]] = {
    "drag": {
        "gidaspow": (GidaspowDrag, "Ergun at phi_f <= 0.8, Wen-Yu above, Schiller-Naumann C_D (004 eq 9)"),
        "gidaspow_blended": (GidaspowBlendedDrag, "Gidaspow with arctangent blending across phi_f = 0.8"),
        "schiller_naumann": (SchillerNaumannDrag, "isolated sphere, Schiller-Naumann C_D, no crowding"),
        "none": (NoDrag, "no momentum exchange"),
    },
    "solid_stress": {
        "mu_i": (MuIStress, "mu(I) rheology with the 001 eq 11 pressure (+ shear-induced pressure)"),
        "kinetic_theory": (KineticTheoryStress, "KTGF: Lun pressure, Gidaspow viscosities, granular temperature"),
        "none": (SolidStressClosure, "no solid stress"),
    },
    "frictional": {
        "schaeffer": (SchaefferStress, "Schaeffer (002 eq 29): |tau|/p = sin(phi)"),
        "johnson_jackson": (JohnsonJacksonStress, "Johnson-Jackson (002 eqs 30-31): |tau| = p_fr sin(phi)"),
        "linear": (LinearStress, "linear in pressure (002 eq 32): eta = epsilon p_s"),
        "none": (SolidStressClosure, "no frictional stress"),
    },
    "wall": {
        "no_slip": (NoSlipWall, "no-slip wall rotating with the drum"),
        "johnson_jackson": (JohnsonJacksonWall, "Johnson-Jackson partial slip + Robin condition on Theta (002 eq 33)"),
    },
    "end_walls": {
        "coulomb": (CoulombEndWalls, "Coulomb friction of the two flat end walls, depth-averaged (Jop et al. 2005)"),
        "none": (NoEndWalls, "no end-wall friction (an infinitely long drum)"),
    },
}


def closure_families() -> tuple[str, ...]:
    return tuple(CLOSURES)


def closure_names(family: str) -> tuple[str, ...]:
    """The names a case may give for ``family`` (``drag``, ``solid_stress``, ``frictional``, ``wall``)."""
    try:
        return tuple(CLOSURES[family])
    except KeyError:
        raise KeyError(f"unknown closure family {family!r}; available: {', '.join(CLOSURES)}") from None


def closure_class(family: str, name: str) -> type:
    """The implementation of closure ``name`` of ``family``."""
    names = closure_names(family)
    if name not in CLOSURES[family]:
        raise KeyError(f"unknown {family} closure {name!r}; available: {', '.join(names)}")
    return CLOSURES[family][name][0]


@dataclass(frozen=True)
class ClosureSet:
    """The closures of one run."""

    drag: DragClosure
    solid_stress: SolidStressSum
    wall: WallClosure
    end_walls: object = NoEndWalls()

    @property
    def extra_fields(self) -> tuple[str, ...]:
        return self.solid_stress.extra_fields


def _friction_angle_deg(settings, material) -> float:
    if settings.internal_friction_angle_deg is not None:
        return settings.internal_friction_angle_deg
    if getattr(material, "internal_friction_angle_deg", None) is not None:
        return material.internal_friction_angle_deg
    # 001's theta_ave = atan((mu_s + mu_d)/2), in degrees (converted back to radians in .angles)
    return math.degrees(math.atan(0.5 * (material.mu_s + material.mu_d)))


def build_closures(settings, material, fluid, drum_length_m: float | None = None) -> ClosureSet:
    """The :class:`ClosureSet` of validated ``settings`` (:class:`.settings.ContinuumSettings`) for
    a :class:`drumflow.case.materials.Material` and :class:`drumflow.case.materials.Fluid`; the end-wall
    friction needs the drum's axial length ``drum_length_m`` (without it: no end-wall friction)."""
    rho_s = material.particle_density_kg_m3
    d = material.particle_diameter_m
    e = settings.restitution_coefficient
    if e is None:
        e = material.restitution_coefficient
    eta_max = settings.viscosity_max_pa_s if settings.viscosity_max_pa_s is not None else math.inf

    drag = closure_class("drag", settings.drag)(d, fluid.density_kg_m3, fluid.viscosity_pa_s)

    if settings.solid_stress == "mu_i":
        i0 = settings.inertial_number_i0
        if i0 is None:
            i0 = getattr(material, "inertial_number_i0", 0.279)
        phi_c = settings.dilatancy_phi_c if settings.dilatancy_phi_c is not None else settings.phi_max_eq11
        main: SolidStressClosure = MuIStress(
            rho_s=rho_s, d=d, mu_s=material.mu_s, mu_d=material.mu_d, i0=i0,
            pressure_model=settings.pressure_model, phi_min=settings.phi_min_eq11,
            phi_max=settings.phi_max_eq11, e_r=settings.e_r_pa, eta0=settings.eq11_exponent_0,
            eta1=settings.eq11_exponent_1, phi_c=phi_c, b=settings.dilatancy_b,
            shear_rate_reg=settings.shear_rate_reg_per_s, eta_max=eta_max,
        )
    else:
        main = KineticTheoryStress(
            rho_s=rho_s, d=d, restitution=e, phi_max=settings.packing_limit,
            temperature=settings.granular_temperature,
        )

    frictional_name = settings.frictional or "none"
    if frictional_name == "none":
        friction: SolidStressClosure = SolidStressClosure()
    else:
        common = dict(
            friction_angle_deg=_friction_angle_deg(settings, material),
            pressure_law=settings.frictional_pressure_law, fr=settings.jj_fr_pa, n=settings.jj_n,
            p_exp=settings.jj_p, phi_min_fr=settings.phi_min_friction, phi_max=settings.packing_limit,
            shear_rate_reg=settings.shear_rate_reg_per_s, eta_max=eta_max,
        )
        if frictional_name == "schaeffer":
            friction = SchaefferStress(viscosity_pressure=settings.schaeffer_viscosity_pressure, **common)
        elif frictional_name == "johnson_jackson":
            friction = JohnsonJacksonStress(viscosity_form=settings.jj_viscosity_form, **common)
        else:
            friction = LinearStress(epsilon_s=settings.linear_epsilon_s, **common)

    if settings.wall == "johnson_jackson":
        wall_friction = settings.wall_friction if settings.wall_friction is not None else material.wall_friction
        e_w = settings.wall_restitution if settings.wall_restitution is not None else e
        phi_max = settings.packing_limit if settings.solid_stress == "kinetic_theory" else settings.phi_max_eq11
        wall: WallClosure = JohnsonJacksonWall(
            rho_s=rho_s, phi_max=phi_max, specularity=settings.specularity,
            wall_friction=wall_friction, wall_restitution=e_w,
        )
    else:
        wall = NoSlipWall()

    end_walls = NoEndWalls()
    if getattr(settings, "end_walls", "none") == "coulomb" and drum_length_m is not None:
        mu_w = settings.end_wall_friction if settings.end_wall_friction is not None else material.wall_friction
        end_walls = CoulombEndWalls(friction=mu_w, length=float(drum_length_m))

    return ClosureSet(drag=drag, solid_stress=SolidStressSum((main, friction)), wall=wall, end_walls=end_walls)
