"""The ``continuum`` model: a 2D Euler-Euler two-fluid model of the drum cross-section.

:mod:`.closures` (physics closures and the ``[model.continuum]`` schema), the solver core
(:mod:`.grid`, :mod:`.operators`, :mod:`.solver`) and the runner (:mod:`.model`). Names are
imported on first use (PEP 562), so reading a case file does not import Numba.
"""

from __future__ import annotations

import importlib

_LAZY = {"ContinuumSettings": "drumflow.case.continuum", "build_closures": ".closures.registry",
         "run_continuum": ".model"}

__all__ = sorted(_LAZY)


def __getattr__(name):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
