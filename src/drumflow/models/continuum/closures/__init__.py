"""Physics closures of the ``continuum`` model: one module per closure family.

* :mod:`.drag` -- interphase momentum exchange (Gidaspow, 004 eq 9; Schiller-Naumann)
* :mod:`.mu_i` -- mu(I) rheology and the 001 eq 11 pressure (+ shear-induced pressure)
* :mod:`.kinetic_theory` -- KTGF (002 eqs 6-17, 004 eqs 8-18), algebraic granular temperature
* :mod:`.frictional` -- Schaeffer, Johnson-Jackson, linear (002 eqs 29-32)
* :mod:`.walls` -- no-slip and Johnson-Jackson partial slip (002 eq 33) with the Robin condition
* :mod:`.kinematics` -- strain-rate invariants; :mod:`.angles` -- degrees -> radians, once
* :mod:`.base` -- the interface (defaults do nothing; solid stresses add up)
* :mod:`.registry` -- :func:`.registry.build_closures`: the closures of a run, made from the registry
  (:data:`drumflow.case.closure_registry.CLOSURE_REGISTRY`: family -> name -> class and inputs;
  adding a closure is one file and one line there)
* :class:`drumflow.case.continuum.ContinuumSettings` -- the ``[model.continuum]`` schema

Every formula is a float64 Numba ufunc: NumPy-vectorised, and callable with scalars from
``@numba.njit`` cell loops (:mod:`._numba`).
"""

from __future__ import annotations

import importlib

_LAZY = {
    **{n: ".base" for n in ("DragClosure", "NoSlipWall", "NoSolidStress", "SolidState", "SolidStress",
                            "SolidStressClosure", "SolidStressSum", "WallClosure")},
    **{n: ".registry" for n in ("CLOSURE_REGISTRY", "ClosureSet", "build_closure", "build_closures", "closure_class",
                                "closure_families", "closure_inputs", "closure_names")},
    "ContinuumSettings": "drumflow.case.continuum",
}

__all__ = sorted(_LAZY)


def __getattr__(name):
    """Names are imported on first use (PEP 562): the settings schema loads without Numba."""
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
