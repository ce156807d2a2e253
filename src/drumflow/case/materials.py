"""The built-in library of granular materials and ambient fluids of the source papers.

Every value is SI. Each entry names the source it comes from; a value the sources do not give is
marked ``assumed`` in :attr:`Material.notes` with the reason for the value chosen, so a user can see
at a glance what is measured and what is an assumed value they should override from their own data.

Sources (the papers are listed in docs/models/README.md):

* 001 -- Chen et al. 2024, Phys. Fluids 36, 103324: 2 mm POM, glass and stainless-steel beads,
  densities from section II, ``mu_s``/``mu_d`` from Table III, initial packing fraction 0.618,
  water and air at 22 degC.
* 003 -- Moakher, Shinbrot & Muzzio 2000: 3.78 mm glass spheres, 2500 kg/m3, e = 0.85,
  mu_p = 0.4, mu_w = 1.0 (Table 2).
* 004 -- soybean, 6.2 mm, 1164 kg/m3, e = 0.95, packing limit 0.6 (Table 1).
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, fields, replace
from typing import Literal

#: Inertial number scale of mu(I) when a source does not give one (Jop, Forterre & Pouliquen 2006).
DEFAULT_I0 = 0.279


@dataclass(frozen=True)
class Material:
    """A granular material: its grains and the friction it shows in bulk.

    Attributes (SI):
        particle_diameter_m: mean grain diameter d.
        particle_density_kg_m3: grain (true) density rho_s.
        packing_fraction: bulk solid fraction of the bed at rest (001: 0.618); the fill degree and
            the particle count are related through it.
        mu_s, mu_d: the mu(I) friction limits of 001 eq 14 -- mu_s = tan(theta_stop) at I -> 0 and
            mu_d = tan(theta_start) at large I, so mu_d > mu_s (001 eq 14 is read
            with the larger limit at large I).
        inertial_number_i0: I0 of mu(I).
        internal_friction_angle_deg: the angle of internal friction phi used by the plastic
            (Mohr-Coulomb) models, such as the three-zone pattern of 000. ``None`` means "derive it":
            phi = atan((mu_s + mu_d) / 2), 001's theta_ave (Fig. 5 caption).
        restitution_coefficient: normal coefficient of restitution e, particle-particle.
        sliding_friction: Coulomb friction coefficient particle-particle (DEM).
        wall_friction: Coulomb friction coefficient particle-wall (DEM, slip criteria).
        rolling_friction: dimensionless rolling-resistance coefficient (torque / (normal force *
            reduced radius)).
        youngs_modulus_pa, poisson_ratio: elastic constants for the Hertz contact law.
        notes: where each value comes from.
    """

    name: str
    particle_diameter_m: float
    particle_density_kg_m3: float
    packing_fraction: float
    mu_s: float
    mu_d: float
    inertial_number_i0: float = DEFAULT_I0
    internal_friction_angle_deg: float | None = None
    restitution_coefficient: float = 0.9
    sliding_friction: float = 0.4
    wall_friction: float = 0.4
    rolling_friction: float = 0.0
    youngs_modulus_pa: float = 5.0e7
    poisson_ratio: float = 0.25
    notes: str = ""

    @property
    def internal_friction_angle_rad(self) -> float:
        """phi in radians: the given angle, or atan((mu_s + mu_d)/2) of 001 when none is given."""
        if self.internal_friction_angle_deg is not None:
            return math.radians(self.internal_friction_angle_deg)
        return math.atan(0.5 * (self.mu_s + self.mu_d))

    @property
    def bulk_density_kg_m3(self) -> float:
        """Bulk density of the bed at rest, rho_s * packing_fraction."""
        return self.particle_density_kg_m3 * self.packing_fraction


@dataclass(frozen=True)
class Fluid:
    """An ambient (interstitial) fluid: density, dynamic viscosity (SI) and state of matter. The
    state picks the calibrations that differ between a gas-filled and a liquid-filled drum (the
    end walls' friction, :mod:`drumflow.case.calibration`)."""

    name: str
    density_kg_m3: float
    viscosity_pa_s: float
    state: Literal["gas", "liquid"]
    notes: str = ""


_DEM_NOTE = (
    "restitution, sliding/wall/rolling friction and elastic constants are not given by 001 "
    "(a continuum study); assumed typical values -- override them for DEM work. "
    "Young's modulus is the softened value usual in DEM of drums (5e7 Pa), not the bulk value."
)

MATERIALS: dict[str, Material] = {
    "pom": Material(
        name="pom",
        particle_diameter_m=2.0e-3,
        particle_density_kg_m3=1382.0,
        packing_fraction=0.618,
        mu_s=0.39,
        mu_d=0.72,
        restitution_coefficient=0.8,
        notes="001: d, rho_s (sec. II), packing 0.618, mu_s/mu_d (Table III). " + _DEM_NOTE,
    ),
    "glass": Material(
        name="glass",
        particle_diameter_m=2.0e-3,
        particle_density_kg_m3=2363.0,
        packing_fraction=0.618,
        mu_s=0.38,
        mu_d=0.64,
        restitution_coefficient=0.9,
        notes="001: d, rho_s (sec. II), packing 0.618, mu_s/mu_d (Table III). " + _DEM_NOTE,
    ),
    "steel": Material(
        name="steel",
        particle_diameter_m=2.0e-3,
        particle_density_kg_m3=7803.0,
        packing_fraction=0.618,
        mu_s=0.33,
        mu_d=0.54,
        restitution_coefficient=0.9,
        notes="001: d, rho_s (sec. II), packing 0.618, mu_s/mu_d (Table III). " + _DEM_NOTE,
    ),
    "glass_3.78mm": Material(
        name="glass_3.78mm",
        particle_diameter_m=3.78e-3,
        particle_density_kg_m3=2500.0,
        packing_fraction=0.60,
        mu_s=0.38,
        mu_d=0.64,
        restitution_coefficient=0.85,
        sliding_friction=0.4,
        wall_friction=1.0,
        notes=(
            "003 Table 2: d, rho_p, e = 0.85, mu_p = 0.4, mu_w = 1.0 (0.4 also used). "
            "packing 0.60 assumed (random loose packing of monodisperse spheres); mu_s/mu_d "
            "assumed equal to 001's glass."
        ),
    ),
    "soybean": Material(
        name="soybean",
        particle_diameter_m=6.2e-3,
        particle_density_kg_m3=1164.0,
        packing_fraction=0.60,
        mu_s=0.38,
        mu_d=0.64,
        restitution_coefficient=0.95,
        notes=(
            "004 Table 1: d = 6.2 mm, rho_s = 1164, e_ss = 0.95 (best agreement), packing limit "
            "0.6 used as the bed's packing fraction. mu_s/mu_d are not given by 004; assumed equal "
            "to 001's glass."
        ),
    ),
}

FLUIDS: dict[str, Fluid] = {
    "air": Fluid(
        name="air",
        density_kg_m3=1.19,
        viscosity_pa_s=1.82e-5,
        state="gas",
        notes="dry air at 22 degC, 1 atm (the laboratory conditions of 001).",
    ),
    "water": Fluid(
        name="water",
        density_kg_m3=997.8,
        viscosity_pa_s=9.55e-4,
        state="liquid",
        notes="water at 22 degC (the submerged runs of 001).",
    ),
}


class UnknownNameError(KeyError):
    """A material or fluid name that is not in the library; the message suggests the closest."""

    def __str__(self) -> str:  # KeyError quotes its argument; show the plain message
        return str(self.args[0])


def _lookup(kind: str, library: dict, name: str):
    key = name.strip().lower()
    if key in library:
        return library[key]
    close = difflib.get_close_matches(key, library, n=3, cutoff=0.4)
    hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
    raise UnknownNameError(
        f"{kind}.name = {name!r}: unknown {kind}; known {kind}s are {', '.join(sorted(library))}{hint}"
    )


def get_material(name: str, **overrides) -> Material:
    """The library material ``name`` with the given fields replaced (``get_material('glass',
    particle_diameter_m=3e-3)``). Unknown names raise :class:`UnknownNameError` with suggestions."""
    return replace(_lookup("material", MATERIALS, name), **overrides)


def get_fluid(name: str, **overrides) -> Fluid:
    """The library fluid ``name`` with the given fields replaced."""
    return replace(_lookup("fluid", FLUIDS, name), **overrides)


def field_names(cls) -> list[str]:
    """The field names of :class:`Material` or :class:`Fluid`, in declaration order."""
    return [f.name for f in fields(cls)]


__all__ = [
    "DEFAULT_I0",
    "FLUIDS",
    "Fluid",
    "MATERIALS",
    "Material",
    "UnknownNameError",
    "field_names",
    "get_fluid",
    "get_material",
]
