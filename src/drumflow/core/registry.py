"""One table of the model families and their implementations.

The case schema (which ``[model] kind`` values are allowed), the command line, the docs and the
tests all read this table, so a new model is one line here and nowhere else. Entries name their
implementation as ``"module:function"`` and are imported only when used, so that ``drumflow regime``
does not pay for importing a solver it does not run.

A model runner has the signature ``run(case: Case, log: RunLog) -> ModelResult`` (see
:mod:`drumflow.results`).
"""

from __future__ import annotations

import importlib
from typing import Callable

#: model kind -> (implementation, one-line description)
MODELS: dict[str, tuple[str, str]] = {
    "analytic": (
        "drumflow.models.analytic.model:run_analytic",
        "instant: dimensionless groups, regime (Mellmann 2001), 001 scalings, three-zone pattern (000)",
    ),
    "continuum": (
        "drumflow.models.continuum.model:run_continuum",
        "2D Euler-Euler two-fluid cross-section (001, 002, 004): mu(I) closures, fields and surface angle",
    ),
    "dem": (
        "drumflow.models.dem.model:run_dem",
        "3D spheres in a rotating, optionally rocking drum (003): Hertz-Mindlin or linear contacts",
    ),
}


def model_kinds() -> tuple[str, ...]:
    """The model kinds a case may name, in the order of the table."""
    return tuple(MODELS)


def load_model(kind: str) -> Callable:
    """The runner of model ``kind``, imported on first use."""
    try:
        target, _ = MODELS[kind]
    except KeyError:
        raise KeyError(f"unknown model kind {kind!r}; available: {', '.join(MODELS)}") from None
    module_name, function_name = target.split(":")
    return getattr(importlib.import_module(module_name), function_name)
