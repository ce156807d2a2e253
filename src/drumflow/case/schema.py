"""The case description: one schema for every model.

A case has six sections -- ``[drum]``, ``[material]``, ``[fluid]``, ``[operation]``, ``[model]``,
``[output]`` -- and, for a binary mixture, a seventh, ``[mixture]``, whose two species replace
``[material]`` (:class:`MixtureSection`); read from TOML, validated before any work and written back *resolved*: every default
filled in, the library material expanded field by field, so that the ``case.toml`` of a result folder
says exactly what ran and reads back to the same case.

SI units throughout; angles in degrees and speeds in rpm where a person types them (the field name
says so: ``speed_rpm``, ``lifting_angle_deg``); the properties this module adds (``omega_rad_s``,
``lifting_angle_rad``...) give the SI/radian values the models use.

Validation messages are one line each and name the field, the value and what is allowed; unknown keys
are errors (with the closest allowed key suggested); an unknown material or fluid name suggests the
closest library names.
"""

from __future__ import annotations

import copy
import difflib
import math
import tomllib
from pathlib import Path
from typing import Any, Literal

import tomli_w
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from drumflow.case import materials as lib
from drumflow.case.continuum import ContinuumSettings  # lazy packages: no numba import
from drumflow.case.dem import DemSettings
from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.core.numbers import critical_speed_rpm
from drumflow.core.registry import model_kinds

#: the densest packing of equal spheres, pi / (3 sqrt 2) (Kepler; Hales 2005)
DENSEST_PACKING = math.pi / (3.0 * math.sqrt(2.0))
#: largest particle diameter as a fraction of the drum diameter
MAX_PARTICLE_TO_DRUM_DIAMETER = 0.1
#: the models that step in time, and the fastest drum they run, as a multiple of the critical speed
#: sqrt(g / (R - d/2)) at which a grain on the wall centrifuges (Fr = omega^2 R / g = 1 for small
#: grains): at twice it (Fr = 4) gravity is a quarter of the wall's centripetal acceleration and the
#: whole charge rides on the wall up to fills of 15/16 (Juarez, Chen & Lueptow 2011: the charge's
#: critical speed grows as (1 - fill)^(-1/4)) -- there is no flow left to step, only a ring to turn.
#: The analytic model classifies any speed (``centrifuging`` is one of its regimes).
STEPPING_MODEL_KINDS = ("continuum", "dem")
MAX_SPEED_OVER_CRITICAL = 2.0


class CaseError(ValueError):
    """A case that cannot run: the message is one line naming field, value and what is allowed."""


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_default=True, allow_inf_nan=False)


#: the steepest kiln axis a case may give [deg]: Saeman's transport (the kiln model) is derived for
#: small inclinations, and kilns, dryers and coolers run at 1-5 deg
MAX_INCLINATION_DEG = 20.0


class Drum(_Section):
    """The drum: a cylinder turning about its axis (z), horizontal or inclined; closed (a batch
    charge) or open (a rotary kiln fed at the upper end, z = L, and discharging over the lower
    end, z = 0)."""

    radius_m: float = Field(0.075, gt=0, description="inner radius R of the drum [m]")
    length_m: float = Field(0.030, gt=0, description="axial length of the drum [m]")
    end_walls: Literal["rotating", "static", "periodic"] = Field(
        "rotating",
        description="end walls turning with the drum, held still, or a periodic axial direction",
    )
    inclination_deg: float = Field(
        0.0, ge=0, lt=MAX_INCLINATION_DEG,
        description=f"inclination of the axis to the horizontal [deg], in [0, {MAX_INCLINATION_DEG:g}); the "
        "lower end is z = 0",
    )
    open: bool = Field(
        False, description="an open drum (kiln): fed at z = L at operation.feed_rate_kg_s (or "
        "feed_volume_flow_m3_s) and discharging over the end z = 0; false: a closed drum holding operation.fill",
    )
    discharge_dam_height_m: float | None = Field(
        None, gt=0, description="height of the discharge dam (an annular ring at z = 0) above the wall [m], "
        "below drum.radius_m; open drums only; absent: an open end",
    )

    @model_validator(mode="after")
    def _kiln_geometry(self) -> "Drum":
        dam = self.discharge_dam_height_m
        if dam is not None:
            if not self.open:
                raise ValueError(f"drum.discharge_dam_height_m = {dam!r}: a dam is the discharge of an open drum; "
                                 "set drum.open = true, or leave the dam out for a closed drum")
            if dam >= self.radius_m:
                raise ValueError(f"drum.discharge_dam_height_m = {dam!r}: must be below drum.radius_m = "
                                 f"{self.radius_m!r} (a dam at the axis would hold the drum half full)")
        if self.open and self.inclination_deg <= 0.0:
            raise ValueError(f"drum.inclination_deg = {self.inclination_deg!r}: an open drum (drum.open = true) "
                             f"conveys its feed down its slope; allowed: (0, {MAX_INCLINATION_DEG:g}) deg")
        return self

    @property
    def inclination_rad(self) -> float:
        return math.radians(self.inclination_deg)


def _material_fields() -> list[str]:
    return [name for name in lib.field_names(lib.Material) if name not in ("name", "notes")]


def _with_library_values(data: Any, section: str, default_name: str, lookup, keys) -> dict[str, Any]:
    """Section data with every key of ``keys`` it does not set taken from the library entry it
    names (``lookup(name)``), and the name normalised."""
    data = dict(data or {})
    name = data.get("name", default_name)
    if not isinstance(name, str):
        raise ValueError(f"{section}.name = {name!r}: must be a library {section} name (text)")
    base = lookup(name)
    data["name"] = base.name
    for key in keys:
        if key not in data:
            data[key] = getattr(base, key)
    return data


class MaterialSection(_Section):
    """The granular material: a library name and any field overridden. Absent fields take the
    library value of ``name`` (see :mod:`drumflow.case.materials`)."""

    name: str = Field("glass", description=f"library material: {', '.join(lib.MATERIALS)}")
    particle_diameter_m: float = Field(gt=0, description="grain diameter d [m]")
    particle_density_kg_m3: float = Field(gt=0, description="grain density rho_s [kg/m3]")
    packing_fraction: float = Field(
        gt=0,
        le=DENSEST_PACKING,
        description=f"bulk solid fraction at rest, at most the densest packing {DENSEST_PACKING:.4f}",
    )
    mu_s: float = Field(gt=0, description="mu(I) static limit, tan(theta_stop) (001 eq 14)")
    mu_d: float = Field(gt=0, description="mu(I) dynamic limit, tan(theta_start) > mu_s (001 eq 14)")
    inertial_number_i0: float = Field(gt=0, description="I0 of mu(I) (Jop et al. 2006: 0.279)")
    internal_friction_angle_deg: float = Field(
        gt=0,
        lt=90,
        description="angle of internal friction phi [deg]; default atan((mu_s+mu_d)/2) (001 theta_ave)",
    )
    restitution_coefficient: float = Field(gt=0, le=1, description="normal restitution e, in (0, 1]")
    sliding_friction: float = Field(ge=0, description="particle-particle Coulomb friction")
    wall_friction: float = Field(ge=0, description="particle-wall Coulomb friction")
    rolling_friction: float = Field(ge=0, description="rolling-resistance coefficient")
    youngs_modulus_pa: float = Field(gt=0, description="Young's modulus for Hertz contacts [Pa]")
    poisson_ratio: float = Field(gt=-1, lt=0.5, description="Poisson's ratio, in (-1, 0.5)")

    @model_validator(mode="before")
    @classmethod
    def _fill_from_library(cls, data: Any) -> Any:
        data = _with_library_values(data, "material", "glass", lib.get_material, _material_fields())
        if data.get("internal_friction_angle_deg") is None:
            try:
                mean_mu = 0.5 * (float(data["mu_s"]) + float(data["mu_d"]))
                data["internal_friction_angle_deg"] = math.degrees(math.atan(mean_mu))
            except (TypeError, ValueError):
                pass  # mu_s / mu_d themselves are reported
        return data

    @model_validator(mode="after")
    def _mu_order(self) -> "MaterialSection":
        if not self.mu_d > self.mu_s:
            raise ValueError(
                f"material.mu_d = {self.mu_d!r}: must be greater than mu_s = {self.mu_s!r} "
                "(mu_d = tan theta_start > mu_s = tan theta_stop, 001 eq 14)"
            )
        return self

    def to_material(self) -> lib.Material:
        """The :class:`drumflow.case.materials.Material` this section describes."""
        return lib.Material(**self.model_dump())

    @property
    def internal_friction_angle_rad(self) -> float:
        return math.radians(self.internal_friction_angle_deg)

    @property
    def bulk_density_kg_m3(self) -> float:
        return self.particle_density_kg_m3 * self.packing_fraction


#: the fields of a species that enter the mixture's mean material, volume-weighted
_MEAN_FIELDS = ("particle_diameter_m", "particle_density_kg_m3", "packing_fraction", "mu_s", "mu_d",
                "inertial_number_i0", "restitution_coefficient", "sliding_friction", "wall_friction",
                "rolling_friction", "youngs_modulus_pa", "poisson_ratio")


class SpeciesSection(MaterialSection):
    """One species of a binary mixture (``[[mixture.species]]``): a library material with any field
    overridden, as ``[material]``, and its share of the solids' volume."""

    volume_fraction: float = Field(gt=0, lt=1, description="share of the solids' volume, in (0, 1)")


class MixtureSection(_Section):
    """A binary mixture (``[mixture]``): two species and how they are loaded. With it the case has
    no ``[material]``: the models that see one material (the analytic model, the continuum
    model's mixture momentum) take the mixture's mean material, every property the volume-weighted
    mean of the species'; the continuum model transports the first species' share of the solids (the
    segregation equation or the two-fluid kinetic theory, ``model.continuum.mixture_model``); the DEM gives each particle its
    species' diameter and density and tags it by species (0 the first)."""

    species: list[SpeciesSection] = Field(description="the two species [[mixture.species]]")
    initial_state: Literal["mixed", "layered", "side_by_side"] = Field(
        "mixed", description="mixed (uniform), layered (the first species at the bottom) or side_by_side (the first "
        "species at x < 0)"
    )

    @model_validator(mode="before")
    @classmethod
    def _species_names(cls, data: Any) -> Any:
        """An unknown species name is named by its place, ``mixture.species[i].name``."""
        species = data.get("species") if isinstance(data, dict) else None
        for i, sp in enumerate(species if isinstance(species, list) else []):
            name = sp.get("name", "glass") if isinstance(sp, dict) else None
            if isinstance(name, str):
                try:
                    lib.get_material(name)
                except lib.UnknownNameError as exc:
                    raise lib.UnknownNameError(str(exc).replace("material.name", f"mixture.species[{i}].name", 1)) from None
        return data

    @model_validator(mode="after")
    def _two_species(self) -> "MixtureSection":
        if len(self.species) != 2:
            raise ValueError(f"mixture.species: {len(self.species)} species given; a mixture has exactly 2")
        total = sum(s.volume_fraction for s in self.species)
        if abs(total - 1.0) > 1e-9:
            shown = " + ".join(f"{s.volume_fraction!r}" for s in self.species)
            raise ValueError(f"mixture.species[*].volume_fraction = {shown} = {total!r}: must add up to 1")
        return self

    def mean_material(self) -> MaterialSection:
        """The mixture's mean material: each property of :data:`_MEAN_FIELDS` the volume-fraction-
        weighted mean of the species' (the mean diameter sum x_i d_i is the d-bar of the segregation
        equation's diffusion), the internal friction angle atan of the mean (mu_s + mu_d)/2."""
        x = [s.volume_fraction for s in self.species]
        mean = {k: sum(xi * getattr(s, k) for xi, s in zip(x, self.species)) for k in _MEAN_FIELDS}
        mean["internal_friction_angle_deg"] = math.degrees(math.atan(0.5 * (mean["mu_s"] + mean["mu_d"])))
        return MaterialSection.model_construct(name="mixture", **mean)


class FluidSection(_Section):
    """The ambient fluid filling the drum's pores: air for dry runs, water for submerged ones."""

    name: str = Field("air", description=f"library fluid: {', '.join(lib.FLUIDS)}")
    density_kg_m3: float = Field(gt=0, description="fluid density rho_f [kg/m3]")
    viscosity_pa_s: float = Field(gt=0, description="dynamic viscosity [Pa s]")
    state: Literal["gas", "liquid"] = Field(
        description="gas or liquid; picks the calibrations that differ between them (the continuum end walls' "
        "friction); default: the library fluid's"
    )

    @model_validator(mode="before")
    @classmethod
    def _fill_from_library(cls, data: Any) -> Any:
        return _with_library_values(data, "fluid", "air", lib.get_fluid, ("density_kg_m3", "viscosity_pa_s", "state"))


class Operation(_Section):
    """How the drum is run."""

    speed_rpm: float = Field(10.0, gt=0, description="rotation speed [rpm], counter-clockwise seen from +z")
    fill: float = Field(0.25, gt=0, lt=1, description="bulk fill degree at rest (000 kappa, 003 J), in (0, 1)")
    gravity_m_s2: float = Field(STANDARD_GRAVITY_M_S2, gt=0, description="gravitational acceleration [m/s2]")
    feed_rate_kg_s: float | None = Field(
        None, gt=0, description="solids' mass feed of an open drum [kg/s]; with drum.open = true, in place of fill"
    )
    feed_volume_flow_m3_s: float | None = Field(
        None, gt=0, description="solids' feed of an open drum as a bulk volume flow [m3/s] (mass feed over the "
        "bulk density); in place of feed_rate_kg_s",
    )

    @property
    def omega_rad_s(self) -> float:
        """Angular speed omega [rad/s]."""
        return self.speed_rpm * 2.0 * math.pi / 60.0


class LayerSectionInput(_Section):
    """A normal cross-section of the sliding layer (000 step 19): base radius R03, thickness h and
    inclination alpha3 of its supporting surface."""

    radius_m: float = Field(gt=0, description="radial coordinate R03 of the section's base O3 [m]")
    thickness_m: float = Field(gt=0, description="layer thickness h at the section [m]")
    angle_deg: float = Field(gt=0, lt=90, description="inclination alpha3 of the layer's support [deg]")

    @property
    def angle_rad(self) -> float:
        return math.radians(self.angle_deg)


class AnalyticSettings(_Section):
    """Inputs of the three-zone pattern (000) that the paper measured on photographs. Absent ones are
    estimated from the 001 scalings and marked as estimated in the result."""

    lifting_angle_deg: float | None = Field(
        None, gt=-90, lt=90, description="lifting angle alpha_l: elevation of point A [deg]; absent = estimated"
    )
    sections: list[LayerSectionInput] | None = Field(
        None, description="sliding-layer sections [[model.analytic.sections]]; absent = estimated"
    )
    estimated_sections: int = Field(3, ge=1, le=20, description="number of sections when estimated")
    dynamic_angle_of_repose_deg: float | None = Field(
        None, gt=0, lt=90, description="dynamic angle of repose beta of the kiln transport [deg] (measured, or "
        "another model's answer); absent = the 001 scaling's angle",
    )
    discharge_end_depth_m: float | None = Field(
        None, gt=0, description="bed depth at the discharge end [m], e.g. measured: at an open end, or over a dam "
        "(its height plus the overflow head); absent = one grain diameter at an open end, the dam's height behind a dam",
    )
    axial_dispersion_m2_s: float | None = Field(
        None, gt=0, description="axial dispersion coefficient D_ax of an open drum's residence-time distribution "
        "[m2/s] (measured, or a DEM run's); absent = no distribution",
    )


class ModelSection(_Section):
    """Which model runs the case, and its settings. The settings table of the chosen simulation
    model (``[model.dem]``, ``[model.continuum]``) is filled in with its defaults when the case names that model."""

    kind: str = Field("analytic", description="model: " + ", ".join(model_kinds()))
    analytic: AnalyticSettings = Field(default_factory=AnalyticSettings)
    dem: DemSettings | None = Field(None, description="DEM settings [model.dem]; defaults when kind = 'dem'")
    continuum: ContinuumSettings | None = Field(
        None, description="continuum settings [model.continuum]; defaults when kind = 'continuum'"
    )

    @model_validator(mode="after")
    def _settings_of_the_chosen_model(self) -> "ModelSection":
        if self.kind == "dem" and self.dem is None:
            self.dem = DemSettings()
        if self.kind == "continuum" and self.continuum is None:
            self.continuum = ContinuumSettings()
        return self

    @field_validator("kind")
    @classmethod
    def _known_kind(cls, value: str) -> str:
        if value not in model_kinds():
            close = difflib.get_close_matches(value, model_kinds(), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise ValueError(f"must be one of {', '.join(model_kinds())}{hint}")
        return value


class Output(_Section):
    """Where and what a run writes."""

    directory: str = Field("drumflow-results", description="result folder (the --out option overrides it)")
    figures: bool = Field(True, description="write PNG figures")
    dpi: int = Field(150, ge=50, le=600, description="figure resolution [dots per inch]")


class Case(_Section):
    """A drum, a material, a fluid, an operation, a model and an output: one run."""

    drum: Drum = Field(default_factory=Drum)
    material: MaterialSection = Field(default_factory=MaterialSection)
    fluid: FluidSection = Field(default_factory=FluidSection)
    operation: Operation = Field(default_factory=Operation)
    model: ModelSection = Field(default_factory=ModelSection)
    output: Output = Field(default_factory=Output)
    mixture: MixtureSection | None = Field(None, description="a binary mixture [mixture]; replaces [material]")

    @model_validator(mode="after")
    def _consistent(self) -> "Case":
        self._material_of_the_mixture()
        self._feed_of_an_open_drum()
        d = self.material.particle_diameter_m
        drum_diameter = 2.0 * self.drum.radius_m
        if d > MAX_PARTICLE_TO_DRUM_DIAMETER * drum_diameter:
            raise ValueError(
                f"material.particle_diameter_m = {d!r}: must be at most "
                f"{MAX_PARTICLE_TO_DRUM_DIAMETER:g} of the drum diameter "
                f"({MAX_PARTICLE_TO_DRUM_DIAMETER * drum_diameter:g} m for drum.radius_m = {self.drum.radius_m!r})"
            )
        if self.fluid.density_kg_m3 >= self.material.particle_density_kg_m3:
            raise ValueError(
                f"fluid.density_kg_m3 = {self.fluid.density_kg_m3!r}: must be below the particle density "
                f"material.particle_density_kg_m3 = {self.material.particle_density_kg_m3!r} "
                "(grains lighter than the fluid float; no bed forms)"
            )
        for i, section in enumerate(self.model.analytic.sections or []):
            if section.radius_m >= self.drum.radius_m:
                raise ValueError(
                    f"model.analytic.sections[{i}].radius_m = {section.radius_m!r}: must be below "
                    f"drum.radius_m = {self.drum.radius_m!r}"
                )
        self._speed_a_stepping_model_can_run()
        self._fill_the_fluid_state_calibrations()
        return self

    def _material_of_the_mixture(self) -> None:
        """With ``[mixture]``, ``material`` is the mixture's mean material (:meth:`MixtureSection.
        mean_material`); a case may not give both. Every model takes a mixture: the analytic model
        on the mean material (it says so in its result), the continuum model with the segregation
        equation or the two-fluid kinetic theory of 002 eqs 21-28 (``model.continuum.mixture_model``), the DEM
        with each particle its species' size and density (contact properties the mean material's),
        poured mixed or layered."""
        if self.mixture is None:
            return
        if "material" in self.model_fields_set:
            raise ValueError("material: given beside [mixture]; a mixture's material is its two species "
                             "(mixture.species), give one of the two")
        dem = self.model.dem
        if self.model.kind == "dem":
            if dem.size_distribution.kind != "monodisperse":
                raise ValueError(f"model.dem.size_distribution.kind = {dem.size_distribution.kind!r}: a [mixture] gives "
                                 "each species its own diameter; allowed with it: 'monodisperse'")
            if self.mixture.initial_state == "side_by_side":
                raise ValueError("mixture.initial_state = 'side_by_side': the DEM pours a mixture 'mixed' or "
                                 "'layered' (the first species first)")
        for i, species in enumerate(self.mixture.species):
            if self.fluid.density_kg_m3 >= species.particle_density_kg_m3:
                raise ValueError(f"mixture.species[{i}].particle_density_kg_m3 = {species.particle_density_kg_m3!r}: "
                                 f"must be above fluid.density_kg_m3 = {self.fluid.density_kg_m3!r} (grains "
                                 "lighter than the fluid float)")
        self.material = self.mixture.mean_material()

    def _feed_of_an_open_drum(self) -> None:
        """An open drum is fed (one of the two feed fields) and holds what its flow gives, so it takes
        no ``fill``; a closed drum holds its ``fill`` and takes no feed. The continuum model is a
        cross-section and runs closed horizontal drums; the DEM runs closed drums, inclined or not,
        and open ones, fed and discharging (:mod:`drumflow.models.dem.kiln`)."""
        op, drum = self.operation, self.drum
        feeds = [name for name in ("feed_rate_kg_s", "feed_volume_flow_m3_s") if getattr(op, name) is not None]
        if len(feeds) == 2:
            raise ValueError(f"operation.feed_volume_flow_m3_s = {op.feed_volume_flow_m3_s!r}: given beside "
                             f"operation.feed_rate_kg_s = {op.feed_rate_kg_s!r}; give one of the two")
        if not drum.open:
            if feeds:
                raise ValueError(f"operation.{feeds[0]} = {getattr(op, feeds[0])!r}: a closed drum (drum.open = "
                                 "false) holds a fixed charge (operation.fill); set drum.open = true to feed a kiln")
        else:
            if not feeds:
                raise ValueError("drum.open = true: an open drum needs its feed, operation.feed_rate_kg_s [kg/s] "
                                 "or operation.feed_volume_flow_m3_s [m3/s]")
            if "fill" in op.model_fields_set:
                raise ValueError(f"operation.fill = {op.fill!r}: an open drum (drum.open = true) holds what its "
                                 f"feed and slope give; give operation.{feeds[0]} alone")
        end_depth = self.model.analytic.discharge_end_depth_m
        if end_depth is not None:
            if not drum.open:
                raise ValueError(f"model.analytic.discharge_end_depth_m = {end_depth!r}: the depth at an open "
                                 "drum's discharge end; needs drum.open = true")
            dam = drum.discharge_dam_height_m
            if dam is not None and end_depth < dam:
                raise ValueError(f"model.analytic.discharge_end_depth_m = {end_depth!r}: the depth over the dam "
                                 f"must be at least drum.discharge_dam_height_m = {dam!r}")
            if end_depth >= drum.radius_m:
                raise ValueError(f"model.analytic.discharge_end_depth_m = {end_depth!r}: must be below "
                                 f"drum.radius_m = {drum.radius_m!r}")
        kind = self.model.kind
        if kind == "continuum" and (drum.open or drum.inclination_deg > 0.0):
            field = "drum.open = true" if drum.open else f"drum.inclination_deg = {drum.inclination_deg!r}"
            raise ValueError(f"{field}: the continuum model is a cross-section of a horizontal closed drum; "
                             "an inclined or open drum runs with the analytic model (kiln transport) or the DEM")
        if kind == "dem" and drum.open and drum.end_walls == "periodic":
            raise ValueError("drum.end_walls = 'periodic': an open drum has ends (its feed at z = L, its discharge "
                             "at z = 0); allowed with drum.open = true: 'rotating', 'static'")
        if kind == "dem" and drum.open and self.mixture is not None:
            raise ValueError("drum.open = true: the DEM feeds one material; a [mixture] runs in a closed drum")

    @property
    def feed_volume_flow_m3_s(self) -> float | None:
        """The open drum's bulk volume flow Phi_V [m3/s] (the mass feed over the bulk density), or None."""
        op = self.operation
        if op.feed_volume_flow_m3_s is not None:
            return op.feed_volume_flow_m3_s
        if op.feed_rate_kg_s is not None:
            return op.feed_rate_kg_s / self.material.bulk_density_kg_m3
        return None

    def _fill_the_fluid_state_calibrations(self) -> None:
        """The continuum end walls' friction, when not given, is the calibrated value for the
        fluid's state (:mod:`drumflow.case.calibration`), written into the resolved case so that
        its case.toml records the value the run used."""
        continuum = self.model.continuum
        if continuum is not None:
            continuum.end_wall_friction = continuum.end_wall_friction_for(self.fluid.state)

    def _speed_a_stepping_model_can_run(self) -> None:
        """Refuse, before any step, a speed far past centrifuging for the models that step in time
        (:data:`MAX_SPEED_OVER_CRITICAL`)."""
        if self.model.kind not in STEPPING_MODEL_KINDS:
            return
        op, radius_m = self.operation, self.drum.radius_m
        max_rpm = MAX_SPEED_OVER_CRITICAL * critical_speed_rpm(radius_m, op.gravity_m_s2,
                                                               self.material.particle_diameter_m)
        if op.speed_rpm > max_rpm:
            froude = op.omega_rad_s**2 * radius_m / op.gravity_m_s2
            raise ValueError(
                f"operation.speed_rpm = {op.speed_rpm!r}: far past centrifuging (Fr = omega^2 R / g = "
                f"{froude:.3g}); the {self.model.kind} model runs up to {MAX_SPEED_OVER_CRITICAL:g} times "
                f"the critical speed sqrt(g / (R - d/2)), {max_rpm:.4g} rpm for drum.radius_m = {radius_m!r}: "
                "beyond it the charge rides on the wall and there is no flow to step (the analytic "
                "model classifies it: drumflow regime)"
            )

    # ------------------------------------------------------------------ conversions
    def to_dict(self) -> dict[str, Any]:
        """The resolved case as plain data (absent optional inputs left out; with a mixture, its
        species in place of the derived mean material), ready for TOML."""
        exclude: dict[str, Any] = {}
        if self.mixture:
            exclude["material"] = True
        if self.drum.open:
            exclude["operation"] = {"fill"}
        return self.model_dump(mode="json", exclude_none=True, exclude=exclude or None)

    def to_toml(self) -> str:
        """The resolved case as TOML text; :func:`load_case_text` of it gives this case back."""
        header = "# drumflow case, resolved: every default filled in (SI units; angles in deg, speed in rpm)\n"
        return header + tomli_w.dumps(self.to_dict())


# ---------------------------------------------------------------------- loading and errors
def _suggest_key(loc: tuple, bad_key: str) -> str:
    target: Any = Case
    for part in loc:
        if isinstance(part, int):
            continue
        annotation = target.model_fields[part].annotation if hasattr(target, "model_fields") else None
        target = _section_type(annotation)
        if target is None:
            return ""
    if not hasattr(target, "model_fields"):
        return ""
    allowed = list(target.model_fields)
    close = difflib.get_close_matches(bad_key, allowed, n=1)
    hint = f"did you mean {close[0]!r}? " if close else ""
    return f"{hint}allowed keys: {', '.join(allowed)}"


def _section_type(annotation: Any) -> Any:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()):
        found = _section_type(arg)
        if found is not None:
            return found
    return None


def _format_error(err: dict) -> str:
    loc = tuple(err.get("loc", ()))
    path = ".".join(f"[{p}]" if isinstance(p, int) else str(p) for p in loc).replace(".[", "[")
    msg = err.get("msg", "")
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if err.get("type") == "extra_forbidden":
        parent, key = loc[:-1], str(loc[-1])
        return f"{path}: unknown key; {_suggest_key(parent, key)}".rstrip("; ")
    if err.get("type") == "missing":
        return f"{path}: required field missing"
    # messages raised by our own validators already name field and value
    if msg.startswith(("material", "fluid.", "drum.", "operation.", "model.", "output.", "mixture.", "unknown ")):
        return msg
    value = err.get("input")
    shown = repr(value) if not isinstance(value, dict) else "{...}"
    return f"{path} = {shown}: {msg[0].lower() + msg[1:] if msg else 'invalid'}"


def case_error_from(exc: ValidationError) -> CaseError:
    """One :class:`CaseError` with every problem of a pydantic ``ValidationError`` on one line."""
    messages = [_format_error(e) for e in exc.errors(include_url=False)]
    return CaseError("; ".join(dict.fromkeys(messages)))


def build_case(data: dict[str, Any] | None = None) -> Case:
    """Validate plain data (as read from TOML) into a resolved :class:`Case`, or raise
    :class:`CaseError` with a one-line message."""
    try:
        return Case.model_validate(data or {})
    except ValidationError as exc:
        raise case_error_from(exc) from None
    except lib.UnknownNameError as exc:  # raised inside a 'before' validator
        raise CaseError(str(exc)) from None


def read_toml(path: str | Path, what: str = "case file") -> dict[str, Any]:
    """The data of a TOML file, or :class:`CaseError` naming the file when it is missing or is not
    valid TOML (``what`` names the kind of file in the message)."""
    path = Path(path)
    if not path.is_file():
        raise CaseError(f"{what} {str(path)!r} not found")
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{path}: not valid TOML: {exc}") from None


def load_case_text(text: str, source: str = "<text>") -> Case:
    """Parse TOML text into a resolved :class:`Case`."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{source}: not valid TOML: {exc}") from None
    return build_case(data)


#: The built-in default case (``drumflow run`` without a case file): the 75 mm glass-bead drum of
#: 001 at 10 rpm, fill 0.25, dry, on the continuum model on 001's mesh l/R = 1/37.5 (the model's
#: default; one of the three Table I rows the end-wall friction is fitted on), stopped half a second
#: after the surface angle and kinetic energy become steady. A case FILE without ``[model]`` runs
#: the analytic model (the schema's default kind).
DEFAULT_CASE: dict = {
    "model": {
        "kind": "continuum",
        "continuum": {"duration_s": 4.0, "stop_at_steady": True, "steady_settle_s": 0.5},
    },
}


def load_case(path: str | Path | None = None) -> Case:
    """Read and validate a case file; with no path, the built-in default case
    (:data:`DEFAULT_CASE`)."""
    if path is None:
        return default_case()
    return build_case(read_toml(path))


def default_case() -> Case:
    """The built-in default case (:data:`DEFAULT_CASE`)."""
    return build_case(copy.deepcopy(DEFAULT_CASE))
