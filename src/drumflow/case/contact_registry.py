"""The DEM model's contact laws by family: name -> the module that implements it. One table per
family, read by the ``[model.dem]`` schema (its allowed names, :mod:`drumflow.case.dem`), by the
parameter builder (:mod:`drumflow.models.dem.contact.parameters`: the law codes and the parameter
vector) and by the kernels (:mod:`drumflow.models.dem.contact.dispatch`: which module a law code
runs). This module imports nothing, so that reading a case file loads neither the laws nor Numba;
each module is imported with :mod:`importlib` when a kernel is compiled or a parameter vector packed.

The shape is LAMMPS GRANULAR's (``gran_sub_mod_*``): each contact aspect is a family of sub-models,
one module each under ``drumflow/models/dem/contact/<family>/``, with its equations (source paper and
equation number) in its docstring, the parameter-vector slots it reads (``PARAMETERS``), their values
(``pack(inputs)``) and its Numba kernel (the family's protocol is in the family package's docstring):

* ``normal``: the elastic normal force; a row also names the damping form that turns the
  restitution coefficient into its dissipation, and the history columns it keeps per contact;
* ``damping``: the normal (and Mindlin tangential) dissipation, chosen by the normal law's row;
* ``tangential``: the tangential spring (history) and its Coulomb limit;
* ``rolling``: the rolling resistance.

``code`` is the integer the step function is specialised on (a Numba literal: one machine-code
version per combination of codes, no law test left in the hot loop); codes are unique within a
family and never reused, so a cached kernel keeps its meaning.

Adding a law is one file and one line. For example, a viscous rolling resistance tau = -k_r w (Ai
et al. 2011, Powder Technol. 206, 269, model B) with k_r in a new parameter slot:

1. the file ``models/dem/contact/rolling/viscous.py``::

       from numba import njit
       from drumflow.models.dem.contact.layout import P_K_ROLL

       PARAMETERS = {P_K_ROLL: "viscous rolling coefficient k_r [N m s]"}

       def pack(inputs):
           return {P_K_ROLL: inputs.rolling_friction}

       @njit(cache=True, fastmath=False, error_model="numpy", inline="always")
       def torque(wx, wy, wz, nx, ny, nz, fn_el, r_eff, P):
           k = P[P_K_ROLL]
           return -k * wx, -k * wy, -k * wz

2. the line under ``ROLLING`` below::

       "viscous": SubModel(f"{_PKG}.rolling.viscous", "viscous rolling torque -k_r w", code=2),

after which ``rolling_law = "viscous"`` is a valid case key (the schema's allowed names come from
this table), the case-file reference lists it and the kernels compile it. (A new slot such as
``P_K_ROLL`` is one more index in :mod:`drumflow.models.dem.contact.layout`.)
"""

from __future__ import annotations

from dataclasses import dataclass

_PKG = "drumflow.models.dem.contact"


@dataclass(frozen=True)
class SubModel:
    """One sub-model of a family: its implementing module, a one-line summary, and the law code the
    kernels are specialised on (-1: not dispatched on its own, e.g. a damping form, which the normal
    law's row selects)."""

    module: str
    summary: str
    code: int = -1


@dataclass(frozen=True)
class NormalSubModel(SubModel):
    """A normal law: selected by ``[model.dem] normal_law = setting`` and ``latching_spring``; it names
    its restitution damping (a key of :data:`DAMPING`) and the history columns it keeps per contact
    beyond the tangential spring's three."""

    setting: str = ""
    latching_spring: bool = False
    damping: str = ""
    extra_history: int = 0


#: normal laws (the elastic force), :mod:`.normal`
NORMAL: dict[str, NormalSubModel] = {
    "hertz": NormalSubModel(f"{_PKG}.normal.hertz", "Hertz, F_n = 4/3 E* sqrt(R*) delta^(3/2)", code=0,
                            setting="hertz", damping="hertz_restitution"),
    "linear": NormalSubModel(f"{_PKG}.normal.linear", "linear spring, k = K1 m g / d (seed 003)", code=1,
                             setting="linear", damping="linear_dashpot"),
    "linear_latching": NormalSubModel(f"{_PKG}.normal.latching", "Walton & Braun latching spring, k2 = k1 / e^2",
                                      code=2, setting="linear", latching_spring=True, damping="hysteresis",
                                      extra_history=1),
}

#: damping forms (from the restitution coefficient), :mod:`.damping`; chosen by the normal law's row
DAMPING: dict[str, SubModel] = {
    "hertz_restitution": SubModel(f"{_PKG}.damping.hertz_restitution",
                                  "gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*), beta(e) (Tsuji et al. 1992)"),
    "linear_dashpot": SubModel(f"{_PKG}.damping.linear_dashpot", "gamma_n = 2 zeta sqrt(k m*), zeta(e)"),
    "hysteresis": SubModel(f"{_PKG}.damping.hysteresis", "no dashpot: the latching spring's hysteresis"),
}

#: where the dissipation comes from (``[model.dem] damping``): the restitution coefficient, in the form
#: each normal law's row names
DAMPING_SETTINGS: dict[str, str] = {
    "restitution": "damping from the restitution coefficient, in the form of the normal law",
}

#: tangential laws, :mod:`.tangential`
TANGENTIAL: dict[str, SubModel] = {
    "mindlin": SubModel(f"{_PKG}.tangential.mindlin", "Mindlin no-slip, k_t = 8 G* sqrt(R* delta)", code=0),
    "linear_history": SubModel(f"{_PKG}.tangential.linear_history", "k_t = (K0/K1) k_n (seed 003)", code=1),
    "none": SubModel(f"{_PKG}.tangential.none", "no tangential force (frictionless)", code=2),
}

#: rolling laws, :mod:`.rolling`
ROLLING: dict[str, SubModel] = {
    "cdt": SubModel(f"{_PKG}.rolling.cdt", "constant directional torque mu_r R* F_n", code=0),
    "none": SubModel(f"{_PKG}.rolling.none", "no rolling resistance", code=1),
}

#: every family, by name
FAMILIES: dict[str, dict[str, SubModel]] = {
    "normal": NORMAL, "damping": DAMPING, "tangential": TANGENTIAL, "rolling": ROLLING,
}


def normal_law_names() -> tuple[str, ...]:
    """The values of ``[model.dem] normal_law``, in the order of :data:`NORMAL`."""
    return tuple(dict.fromkeys(row.setting for row in NORMAL.values()))


def normal_submodel(setting: str, latching_spring: bool) -> str:
    """The :data:`NORMAL` key selected by ``normal_law = setting`` and ``latching_spring``."""
    by_choice = {(row.setting, row.latching_spring): name for name, row in NORMAL.items()}
    try:
        return by_choice[(setting, latching_spring)]
    except KeyError:
        raise ValueError(f"normal_law {setting!r} with latching_spring = {latching_spring}: must be one of "
                         + ", ".join(f"{s!r} (latching_spring = {latch})" for s, latch in by_choice)) from None


def by_code(family: dict[str, SubModel], code: int) -> SubModel:
    """The row of ``family`` whose law code is ``code``."""
    for row in family.values():
        if row.code == code:
            return row
    raise KeyError(f"no sub-model with law code {code}")


__all__ = ["DAMPING", "DAMPING_SETTINGS", "FAMILIES", "NORMAL", "NormalSubModel", "ROLLING", "SubModel",
           "TANGENTIAL", "by_code", "normal_law_names", "normal_submodel"]
