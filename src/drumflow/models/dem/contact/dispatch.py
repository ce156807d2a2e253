"""Law-code dispatch for the kernels: each function here runs the kernel of the sub-model whose law
code it is given, looked up in :mod:`drumflow.case.contact_registry` when the calling kernel is compiled.

The law code must be a Numba literal (the step functions pass it through ``numba.literally``): the
lookup happens at typing time and no law test is left in the compiled loop. The overloads are
inlined at the Numba IR level (``inline="always"``): left to LLVM, the calls cost the glass20k
benchmark about 10 % of its one-thread rate (2.45-2.72e6 against 2.56-3.10e6 particle-steps/s
before the laws became modules; 3.02-3.07e6 inlined, same trajectory bit for bit). Numba's pedantic
IR check then warns, while the step function compiles, that an inlined variable "is not in scope"
(``NumbaIRAssumptionWarning``, an internal self-check, not a fault of the code); that one category is
silenced for the DEM's own modules only. Adding a law needs no line here: a new row in
:mod:`drumflow.case.contact_registry` and its module are enough.
"""

from __future__ import annotations

import importlib
import warnings

from numba import types
from numba.core.errors import NumbaIRAssumptionWarning, TypingError
from numba.extending import overload

from drumflow.case.contact_registry import DAMPING, NORMAL, ROLLING, TANGENTIAL, by_code

warnings.filterwarnings("ignore", category=NumbaIRAssumptionWarning, module=r".*drumflow[/\\.]models[/\\.]dem")


def _kernel(family: dict, code, attr: str):
    """The function ``attr`` of the sub-model of ``family`` whose law code is the literal ``code``."""
    if not isinstance(code, types.IntegerLiteral):
        raise TypingError(f"a law code must be a compile-time literal (numba.literally), got {code}")
    return getattr(importlib.import_module(by_code(family, code.literal_value).module), attr)


def _damping_kernel(nlaw, attr: str):
    """The function ``attr`` of the damping form named by the normal law of code ``nlaw``."""
    if not isinstance(nlaw, types.IntegerLiteral):
        raise TypingError(f"a law code must be a compile-time literal (numba.literally), got {nlaw}")
    return getattr(importlib.import_module(DAMPING[by_code(NORMAL, nlaw.literal_value).damping].module), attr)


def normal_force(nlaw, delta, r_eff, P, hist, k):
    """(fn_el, kn, sn) of normal law ``nlaw`` (protocol: :mod:`.normal`); compiled code only."""
    raise NotImplementedError("a Numba dispatch stub: call it from compiled code")


def damping_normal_force(nlaw, fn_el, sn, m_eff, vn, P):
    """(fn, sqrt(S_n m*)) of the damping of normal law ``nlaw`` (protocol: :mod:`.damping`)."""
    raise NotImplementedError("a Numba dispatch stub: call it from compiled code")


def damping_tangential_coefficient(nlaw, kt, m_eff, sq_sn_m, P):
    """gamma_t of the damping of normal law ``nlaw`` (protocol: :mod:`.damping`)."""
    raise NotImplementedError("a Numba dispatch stub: call it from compiled code")


def tangential_force(tlaw, nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn,
                     hist, k, P, dt):
    """(fx, fy, fz, cx, cy, cz) of tangential law ``tlaw`` (protocol: :mod:`.tangential`)."""
    raise NotImplementedError("a Numba dispatch stub: call it from compiled code")


def rolling_torque(rlaw, wx, wy, wz, nx, ny, nz, fn_el, r_eff, P):
    """(rx, ry, rz) of rolling law ``rlaw`` (protocol: :mod:`.rolling`)."""
    raise NotImplementedError("a Numba dispatch stub: call it from compiled code")


@overload(normal_force, prefer_literal=True, inline="always")
def _normal_force(nlaw, delta, r_eff, P, hist, k):
    kernel = _kernel(NORMAL, nlaw, "force")

    def impl(nlaw, delta, r_eff, P, hist, k):
        return kernel(delta, r_eff, P, hist, k)

    return impl


@overload(damping_normal_force, prefer_literal=True, inline="always")
def _damping_normal_force(nlaw, fn_el, sn, m_eff, vn, P):
    kernel = _damping_kernel(nlaw, "normal_force")

    def impl(nlaw, fn_el, sn, m_eff, vn, P):
        return kernel(fn_el, sn, m_eff, vn, P)

    return impl


@overload(damping_tangential_coefficient, prefer_literal=True, inline="always")
def _damping_tangential_coefficient(nlaw, kt, m_eff, sq_sn_m, P):
    kernel = _damping_kernel(nlaw, "tangential_coefficient")

    def impl(nlaw, kt, m_eff, sq_sn_m, P):
        return kernel(kt, m_eff, sq_sn_m, P)

    return impl


@overload(tangential_force, prefer_literal=True, inline="always")
def _tangential_force(tlaw, nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn,
                      hist, k, P, dt):
    kernel = _kernel(TANGENTIAL, tlaw, "force")

    def impl(tlaw, nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn,
             hist, k, P, dt):
        return kernel(nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn,
                      hist, k, P, dt)

    return impl


@overload(rolling_torque, prefer_literal=True, inline="always")
def _rolling_torque(rlaw, wx, wy, wz, nx, ny, nz, fn_el, r_eff, P):
    kernel = _kernel(ROLLING, rlaw, "torque")

    def impl(rlaw, wx, wy, wz, nx, ny, nz, fn_el, r_eff, P):
        return kernel(wx, wy, wz, nx, ny, nz, fn_el, r_eff, P)

    return impl
