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
from typing import Any

#: model kind -> (implementation, result function or None, one-line description). The analytic
#: model's implementation is a function ``run(case, log) -> ModelResult``; a stepping model's is a
#: class of the :class:`drumflow.run.simulation.SteppingModel` protocol, run by the one loop of
#: :mod:`drumflow.run.driver`, whose result function assembles its result from the snapshots.
MODELS: dict[str, tuple[str, str | None, str]] = {
    "analytic": (
        "drumflow.models.analytic.model:run_analytic", None,
        "instant: dimensionless groups, regime (Mellmann 2001), 001 scalings, three-zone pattern (000)",
    ),
    "continuum": (
        "drumflow.models.continuum.model:ContinuumModel", "drumflow.models.continuum.result:continuum_result",
        "2D Euler-Euler two-fluid cross-section (001, 002, 004): mu(I) closures, fields and surface angle",
    ),
    "dem": (
        "drumflow.models.dem.model:DemModel", "drumflow.models.dem.result:dem_result",
        "3D spheres in a rotating, optionally rocking drum (003): Hertz-Mindlin or linear contacts",
    ),
}


def model_kinds() -> tuple[str, ...]:
    """The model kinds a case may name, in the order of the table."""
    return tuple(MODELS)


def _resolve(target: str) -> Any:
    module_name, name = target.split(":")
    return getattr(importlib.import_module(module_name), name)


def load_model(kind: str) -> tuple[Any, Any]:
    """(implementation, result function or None) of model ``kind``, imported on first use."""
    try:
        target, result, _ = MODELS[kind]
    except KeyError:
        raise KeyError(f"unknown model kind {kind!r}; available: {', '.join(MODELS)}") from None
    return _resolve(target), (None if result is None else _resolve(result))
