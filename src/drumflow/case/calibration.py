"""The calibrations of the continuum model: every default value of ``[model.continuum]`` that is
neither a measured property nor a value printed by a source, declared once, with what it was
chosen or fitted on and how to redo it. The case schema (:mod:`drumflow.case.continuum`) takes its
defaults from here; ``docs/models/continuum-calibration.md`` and ``validation/continuum_table1/``
report them.

Kinds:

* ``fitted``: fitted by ``drumflow calibrate`` on the rows named; every other row of the
  validation is a prediction and is reported apart.
* ``measured-property``: set so that the model reproduces a measured property that is not an
  angle of repose (no Table I row was used).
* ``chosen``: an interpretation or a literature order of magnitude, not fitted to the drum data;
  its sensitivity is reported.
* ``convergence``: a regularisation or a guard whose value is chosen inside the range where the
  result no longer changes (the check is named).

A key may hold one value per fluid state (``fluid.state``: gas or liquid): the end walls'
friction, whose grain-wall contacts a liquid lubricates, is fitted apart on a dry and on a
submerged row.

Sensitivities are d(theta_m)/d(parameter) in degrees per unit of the parameter on 001's dry glass
drum at 10 rpm, l/R = 1/37.5 (``validation/continuum_table1/README.md``, "Sensitivities").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True)
class Calibration:
    """One calibrated default: the case key, its value and unit, its kind, and its evidence."""

    key: str
    value: float
    unit: str
    kind: Literal["fitted", "measured-property", "chosen", "convergence"]
    basis: str
    #: the fluid state the value holds for (``fluid.state``); None: every case
    fluid_state: Literal["gas", "liquid"] | None = None
    #: the 001 Table I rows it was fitted on: (material, condition, rpm); empty unless fitted
    rows: tuple[tuple[str, str, float], ...] = ()

    @property
    def label(self) -> str:
        """The key, with the fluid state it holds for: ``model.continuum.end_wall_friction (liquid)``."""
        return self.key if self.fluid_state is None else f"{self.key} ({self.fluid_state})"


CALIBRATIONS: tuple[Calibration, ...] = (
    Calibration(
        "model.continuum.end_wall_friction", 0.354, "-", "fitted",
        "effective Coulomb coefficient mu_w K of the end walls in a gas-filled drum (lateral-pressure "
        "coefficient K = 1: the wall-normal stress is the isotropic granular pressure); fitted on 001 Table I "
        "dry glass at 5 and 10 rpm (theta_m, sigma = the table's scatter), l/R = 1/37.5, by `drumflow "
        "calibrate examples/calibrate_continuum_end_walls.toml`",
        fluid_state="gas", rows=(("glass", "dry", 5.0), ("glass", "dry", 10.0)),
    ),
    Calibration(
        "model.continuum.end_wall_friction", 0.264, "-", "fitted",
        "effective Coulomb coefficient mu_w K of the end walls in a liquid-filled drum (the grain-wall "
        "contacts lubricated; K = 1 as in a gas); fitted on 001 Table I submerged glass at 5 rpm (theta_m, "
        "sigma = the table's scatter), l/R = 1/37.5, by `drumflow calibrate "
        "examples/calibrate_continuum_end_walls_submerged.toml`",
        fluid_state="liquid", rows=(("glass", "submerged", 5.0),),
    ),
    Calibration(
        "model.continuum.e_r_pa", 0.05, "Pa", "measured-property",
        "E_r of 001 eq 11 set so that a bed at rest packs at 0.60-0.61, against 001's measured 0.618 "
        "(the printed 0.05 GPa keeps every bed at 0.5702); no angle was used",
    ),
    Calibration(
        "model.continuum.dilatancy_b", 0.31, "-", "chosen",
        "b of the dilatancy law phi(I) = phi_c/(1 + b I): the order of measured dilatancy of glass beads, "
        "not fitted to 001",
    ),
    Calibration(
        "model.continuum.dilatancy_phi_c", 0.635, "-", "chosen",
        "phi_c of the dilatancy law = phi_max of 001 eq 11 (random close packing, the packing of steady "
        "shear as I -> 0); phi_c = phi_min = 0.57 diverges",
    ),
    Calibration(
        "model.continuum.segregation_size_coefficient", 0.26, "-", "chosen",
        "C_d of the size-segregation length S_d = C_d d_s ln(d_l/d_s): Schlick et al. 2015 (J. Fluid Mech. 765, "
        "632), fitted there on DEM of bidisperse heap flows; not fitted to a drum",
    ),
    Calibration(
        "model.continuum.segregation_density_coefficient", 0.081, "-", "chosen",
        "C_rho of the density-segregation length S_rho = C_rho d ln(rho_h/rho_l): Xiao et al. 2016 (J. Fluid Mech. "
        "809, 248), fitted there on DEM of density-bidisperse heap flows; not fitted to a drum",
    ),
    Calibration(
        "model.continuum.solid_solid_friction_coefficient", 0.0, "-", "chosen",
        "C_fr of the solid-solid momentum exchange of 002 eq 28 (Syamlal's friction between the two species' "
        "grains): 0 keeps the collisional exchange alone, the lower bound; 002 gives no value; not fitted",
    ),
    Calibration(
        "model.continuum.mixing_diffusion_coefficient", 0.042, "-", "chosen",
        "C_D of the shear-induced diffusivity D = C_D gamma_dot d_bar^2: Utter & Behringer 2004 (Phys. Rev. E 69, "
        "031308), measured in a sheared Couette cell; the closure of Schlick et al. 2015",
    ),
    Calibration(
        "model.continuum.numerics.shear_rate_cap_factor", 10.0, "-", "convergence",
        "the closures see min(gamma_dot, factor sqrt(g/d)): a guard against Green-Gauss gradients in "
        "sliver cut cells, 7-25 times the flowing layer's shear rates; counted per run (guard_counts)",
    ),
    Calibration(
        "model.continuum.numerics.shear_rate_reg_per_s", 1e-3, "1/s", "convergence",
        "gamma_reg of the mu(I) viscosity: angle and depth converged to 0.02 deg and 0.01 mm from 0.1 1/s "
        "down (validation/continuum_regularisation)",
    ),
    Calibration(
        "model.continuum.numerics.end_wall_slip_reg_m_s", 1e-4, "m/s", "convergence",
        "u_reg of the end-wall friction: the default case's angle moves by +0.002 deg from 1e-4 to 1e-5 m/s",
    ),
)

#: 001 Table I rows the fitted calibrations were fitted on: (material, condition, rpm)
FITTED_ROWS: tuple[tuple[str, str, float], ...] = tuple(row for c in CALIBRATIONS for row in c.rows)

_BY_KEY = {(c.key, c.fluid_state): c for c in CALIBRATIONS}


def calibrated(key: str, fluid_state: str | None = None) -> float:
    """The calibrated default of the case key ``key`` (e.g. ``"model.continuum.e_r_pa"``); for a
    key calibrated per fluid state, the value for ``fluid_state`` (``"gas"`` or ``"liquid"``)."""
    found = _BY_KEY.get((key, None)) or _BY_KEY.get((key, fluid_state))
    if found is None:
        states = sorted(s for k, s in _BY_KEY if k == key and s is not None)
        raise KeyError(f"{key}: calibrated per fluid state ({', '.join(states)}); give fluid_state"
                       if states else f"{key}: not a calibrated key")
    return found.value


__all__ = ["CALIBRATIONS", "Calibration", "FITTED_ROWS", "calibrated"]
