"""How the closure formulas are compiled.

Every formula of :mod:`drumflow.models.continuum.closures` is a Numba ufunc built by :func:`ufunc`
(``numba.vectorize(cache=True)``, compiled lazily for the argument types of its first call, so
importing the package compiles nothing). One object serves both callers:

* from NumPy it broadcasts over arrays and accepts scalars (``K = gidaspow(phi_s, slip, ...)``);
* from a ``@numba.njit`` cell loop of the solver it is called with scalars and is inlined as a
  plain scalar function, so the solver needs no second copy of any formula.

Compiled code is cached next to the module (``__pycache__``); a cached ufunc costs about 0.1 s on
its first call in a process. Pass floats: an integer argument compiles (once) a separate integer
loop.
"""

from __future__ import annotations

import numba


def ufunc(nargs: int):
    """Decorator: a scalar formula of ``nargs`` float arguments as a lazily compiled Numba ufunc."""

    def decorate(fn):
        if fn.__code__.co_argcount != nargs:
            raise TypeError(f"{fn.__name__} takes {fn.__code__.co_argcount} arguments, declared {nargs}")
        return numba.vectorize(cache=True)(fn)

    return decorate
