"""From material properties to the kernels' law codes and parameter vectors (Python side: validate,
mix, pack), read from the tables of :mod:`drumflow.case.contact_registry`.

Effective moduli (same material on both sides unless a wall modulus is given), Hertz and Mindlin as
in LIGGGHTS (Di Renzo & Di Maio 2004):
    1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,   1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j
A wall is treated as the particle material (E_w = E, nu_w = nu) unless given.

Every sub-model of every family fills the parameter-vector slots it reads (its ``pack``), so one
vector serves any combination of laws.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

import numpy as np

from drumflow.models.dem.contact.layout import N_PARAMS
from drumflow.case.contact_registry import (FAMILIES, NORMAL, ROLLING, TANGENTIAL, by_code, normal_law_names,
                                                  normal_submodel)


@dataclass(frozen=True)
class ContactInputs:
    """What a sub-model's ``pack`` may read: the mixed moduli and the material's contact values."""

    e_star: float  # effective Young's modulus [Pa]
    g_star: float  # effective shear modulus [Pa]
    restitution: float
    friction: float
    rolling_friction: float
    linear_stiffness_n_m: float
    tangential_stiffness_ratio: float


def effective_moduli(e1: float, nu1: float, e2: float, nu2: float) -> tuple[float, float]:
    """(E*, G*) of two bodies (Hertz; Mindlin as in LIGGGHTS)."""
    e_star = 1.0 / ((1 - nu1**2) / e1 + (1 - nu2**2) / e2)
    g_star = 1.0 / (2 * (2 - nu1) * (1 + nu1) / e1 + 2 * (2 - nu2) * (1 + nu2) / e2)
    return e_star, g_star


def normal_code(normal_law: str, latching: bool) -> int:
    """The law code of ``normal_law`` (with or without the latching spring)."""
    if normal_law not in normal_law_names():
        raise ValueError(f"normal_law {normal_law!r}: must be one of {', '.join(normal_law_names())}")
    return NORMAL[normal_submodel(normal_law, latching)].code


def normal_module(code: int):
    """The module of the normal law of code ``code`` (for its Python-side functions)."""
    return importlib.import_module(by_code(NORMAL, code).module)


def _code(family: dict, field: str, law: str) -> int:
    if law not in family:
        raise ValueError(f"{field} {law!r}: must be one of {', '.join(family)}")
    return family[law].code


def tangential_code(law: str) -> int:
    return _code(TANGENTIAL, "tangential_law", law)


def rolling_code(law: str) -> int:
    return _code(ROLLING, "rolling_law", law)


def pack_parameters(*, youngs_modulus_pa: float, poisson_ratio: float, restitution: float, friction: float,
                    rolling_friction: float, linear_stiffness_n_m: float = 0.0, tangential_stiffness_ratio: float = 0.7,
                    wall: bool = False, wall_youngs_modulus_pa: float | None = None,
                    wall_poisson_ratio: float | None = None) -> np.ndarray:
    """The parameter vector of one interaction kind (layout: :mod:`.layout`)."""
    if not 0.0 < restitution <= 1.0:
        raise ValueError(f"restitution {restitution!r}: must be in (0, 1]")
    e2 = youngs_modulus_pa
    nu2 = poisson_ratio
    if wall:
        e2 = wall_youngs_modulus_pa if wall_youngs_modulus_pa is not None else youngs_modulus_pa
        nu2 = wall_poisson_ratio if wall_poisson_ratio is not None else poisson_ratio
    e_star, g_star = effective_moduli(youngs_modulus_pa, poisson_ratio, e2, nu2)
    inputs = ContactInputs(e_star=e_star, g_star=g_star, restitution=restitution, friction=friction,
                           rolling_friction=rolling_friction, linear_stiffness_n_m=linear_stiffness_n_m,
                           tangential_stiffness_ratio=tangential_stiffness_ratio)
    p = np.zeros(N_PARAMS)
    filled: dict[int, str] = {}
    for family in FAMILIES.values():
        for row in family.values():
            for slot, value in importlib.import_module(row.module).pack(inputs).items():
                if slot in filled and p[slot] != value:
                    raise RuntimeError(f"parameter slot {slot}: {row.module} and {filled[slot]} disagree")
                p[slot] = value
                filled[slot] = row.module
    return p
