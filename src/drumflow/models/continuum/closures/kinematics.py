"""Strain-rate invariants of a 2D (plane) velocity field, shared by every stress closure.

With ``D = (grad u + grad u^T)/2`` of the plane flow ``(u(x, y), v(x, y), 0)`` and its deviator
``D' = D - tr(D)/3 I`` (the 3D deviator, consistent with the ``-2/3 div u`` of 001 eq 6 and 002 eq 8):

* shear rate ``gamma_dot = sqrt(2 D':D')`` [1/s] -- equals ``du/dy`` in simple shear ``u = G y``;
* ``I_2D = D':D' / 2 = gamma_dot**2 / 4`` [1/s^2], the second invariant of the deviatoric strain rate
  of Schaeffer's model (002 eq 29; MFIX's definition).

Interpretation of 001 eq 13: it writes ``gamma_dot = (du_x/dy + du_y/dx)/2``, which is the
off-diagonal component ``D_xy`` -- not frame-invariant and half of the shear rate in simple shear
(``D_xy = G/2``). Read literally it would halve the inertial number I and the viscous stress. We use
the invariant ``sqrt(2 D':D')``, which reduces to ``du/dy`` in simple shear (the shear rate of Jop et
al. 2006 and of the mu(I) calibration).
"""

from __future__ import annotations

import math

from drumflow.models.continuum.closures._numba import ufunc


@ufunc(4)
def shear_rate(dudx, dudy, dvdx, dvdy):
    """``gamma_dot = sqrt(2 D':D')`` [1/s] of a plane flow from its four velocity gradients [1/s]."""
    tr3 = (dudx + dvdy) / 3.0
    dxx = dudx - tr3
    dyy = dvdy - tr3
    dzz = -tr3
    dxy = 0.5 * (dudy + dvdx)
    return math.sqrt(2.0 * (dxx * dxx + dyy * dyy + dzz * dzz + 2.0 * dxy * dxy))


@ufunc(4)
def second_invariant_deviator(dudx, dudy, dvdx, dvdy):
    """``I_2D = D':D'/2`` [1/s^2] (Schaeffer, 002 eq 29); ``sqrt(I_2D) = gamma_dot / 2``."""
    g = shear_rate(dudx, dudy, dvdx, dvdy)
    return 0.25 * g * g


@ufunc(4)
def strain_rate_squared(dudx, dudy, dvdx, dvdy):
    """``D':D'`` [1/s^2], which enters the granular-temperature production ``2 eta D':D'``."""
    g = shear_rate(dudx, dudy, dvdx, dvdy)
    return 0.5 * g * g
