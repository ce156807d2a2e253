"""Kinetic theory of a binary mixture of grains: seed 002 Table 1 eqs 21-28.

Species ``i`` and ``j`` (``a`` and ``b`` of a case's ``[mixture]``), each with its solid fraction
``phi_i``, diameter ``d_i`` and density ``rho_i``; ``phi = phi_i + phi_j``; one granular temperature
``Theta`` for both (the mixture's, :mod:`.kinetic_theory`); ``e`` the restitution of every pair.
All functions are float64 Numba ufuncs (:mod:`._numba`). 002 prints these equations garbled (indices
repeated, the sum of eq 22 over ``phi_i/phi_j``); they are read as the multi-solid forms they come
from (the interpretations below).

Packing limit of the mixture, eqs 24-27 (Fedors & Landel's binary packing; ``L`` the larger grain,
``S`` the smaller, ``X = phi_L / phi`` the larger grain's share, eq 26, ``phi_L,max`` and
``phi_S,max`` each species' own packing limit)::

    k       = 1 - sqrt(d_S / d_L)
    q       = phi_L,max + (1 - phi_L,max) phi_S,max
    X_w     = phi_L,max / q                                                          (eq 27)
    phi_max = [(phi_L,max - phi_S,max) + k (1 - phi_L,max) phi_S,max] q X / phi_L,max + phi_S,max
                                                                          X <= X_w   (eq 24)
    phi_max = k q (1 - X) + phi_L,max                                     X >  X_w   (eq 25)

(interpretation: 002's eq 27 prints ``(phi_i + phi_j)`` for the numerator ``phi_L,max``; with
``phi_L,max`` the two branches meet at ``X_w``, at ``phi_L,max + k (1 - phi_L,max) phi_S,max``,
the densest packing, and give each species' own limit at ``X = 0`` and ``X = 1``.)

Radial distribution at contact, eqs 22-23::

    g0_ii = 1 / (1 - (phi/phi_max)^(1/3)) + 1/2 d_i (phi_i/d_i + phi_j/d_j)               (eq 22)
    g0_ij = (d_i g0_jj + d_j g0_ii) / (d_i + d_j)                                      (eq 23)

(interpretation: 002's sum ``sum_i phi_si / phi_sj`` is read as ``sum_k phi_k / d_k``, the form
that makes ``d_i sum_k phi_k / d_k`` dimensionless; ``phi`` is capped at ``phi_max - gap_min`` as
in the single-phase :func:`.kinetic_theory.radial_distribution`.)

Partial solid pressure of species ``i`` (kinetic + collisional), eq 21::

    p_i = phi_i rho_i Theta [1 + 2 (1 + e) sum_k (d_ik / d_i)^3 phi_k g0_ik],   d_ik = (d_i + d_k)/2

(interpretation: the sum runs over both species, ``k = i`` included, so that two identical
species give Lun's single-phase ``phi rho Theta (1 + 2 (1 + e) phi g0)`` of 002 eq 6 split in
proportion to their fractions; 002 prints only the cross term.)

Solid-solid momentum exchange, eq 28 (Syamlal's form; ``C_fr`` the coefficient of friction
between the two species' grains)::

    K_ij = 3 (1 + e) (pi/2 + C_fr pi^2/8) phi_i rho_i phi_j rho_j (d_i + d_j)^2 g0_ij
           / (2 pi (rho_i d_i^3 + rho_j d_j^3)) |u_i - u_j|

:func:`relative_drag_coefficient` gives ``K_ij (1/(phi_i rho_i) + 1/(phi_j rho_j)) / |u_i - u_j|``
[1/m], the drag per unit relative speed on the relative acceleration, which stays finite when one
species vanishes.
"""

from __future__ import annotations

import math

from drumflow.models.continuum.closures._numba import ufunc


@ufunc(4)
def binary_packing_limit(share_large, phi_max_large, phi_max_small, diameter_ratio):
    """Eqs 24-27: the packing limit [-] of a binary mixture whose larger grain holds
    ``share_large`` of the solids, ``diameter_ratio = d_S / d_L`` in (0, 1]."""
    x = min(max(share_large, 0.0), 1.0)
    k = 1.0 - math.sqrt(diameter_ratio)
    q = phi_max_large + (1.0 - phi_max_large) * phi_max_small
    if x <= phi_max_large / q:
        return ((phi_max_large - phi_max_small) + k * (1.0 - phi_max_large) * phi_max_small) * q * x / phi_max_large \
            + phi_max_small
    return k * q * (1.0 - x) + phi_max_large


@ufunc(6)
def binary_self_distribution(phi_i, phi_j, d_i, d_j, phi_max, gap_min):
    """Eq 22: ``g0_ii`` [-] of species ``i`` in the mixture (``phi_max`` the mixture's,
    :func:`binary_packing_limit`)."""
    phi = max(phi_i, 0.0) + max(phi_j, 0.0)
    x = min(phi, phi_max - gap_min)
    return 1.0 / (1.0 - (x / phi_max) ** (1.0 / 3.0)) + 0.5 * d_i * (max(phi_i, 0.0) / d_i + max(phi_j, 0.0) / d_j)


@ufunc(4)
def binary_cross_distribution(g0_ii, g0_jj, d_i, d_j):
    """Eq 23: ``g0_ij = (d_i g0_jj + d_j g0_ii) / (d_i + d_j)`` [-]."""
    return (d_i * g0_jj + d_j * g0_ii) / (d_i + d_j)


@ufunc(9)
def partial_pressure(phi_i, phi_j, theta, rho_i, d_i, d_j, e, g0_ii, g0_ij):
    """Eq 21: ``p_i`` [Pa], species ``i``'s kinetic and collisional solid pressure (module
    docstring; ``g0_ii``, ``g0_ij`` from eqs 22-23)."""
    pi_ = max(phi_i, 0.0)
    pj = max(phi_j, 0.0)
    r = 0.5 * (d_i + d_j) / d_i
    return pi_ * rho_i * max(theta, 0.0) * (1.0 + 2.0 * (1.0 + e) * (pi_ * g0_ii + r * r * r * pj * g0_ij))


@ufunc(9)
def relative_drag_coefficient(phi_i, phi_j, rho_i, rho_j, d_i, d_j, e, friction, g0_ij):
    """Eq 28 on the relative acceleration: ``K_ij (1/(phi_i rho_i) + 1/(phi_j rho_j)) / |u_i - u_j|``
    [1/m] = ``3 (1 + e)(pi/2 + C_fr pi^2/8)(d_i + d_j)^2 g0_ij (phi_i rho_i + phi_j rho_j)
    / (2 pi (rho_i d_i^3 + rho_j d_j^3))``."""
    mass = max(phi_i, 0.0) * rho_i + max(phi_j, 0.0) * rho_j
    s = d_i + d_j
    return 3.0 * (1.0 + e) * (0.5 * math.pi + friction * math.pi * math.pi / 8.0) * s * s * g0_ij * mass \
        / (2.0 * math.pi * (rho_i * d_i ** 3 + rho_j * d_j ** 3))


@ufunc(10)
def exchange_coefficient(phi_i, phi_j, rho_i, rho_j, d_i, d_j, e, friction, g0_ij, slip):
    """Eq 28: ``K_ij`` [kg/(m^3 s)] at the relative speed ``slip = |u_i - u_j|`` [m/s]."""
    s = d_i + d_j
    return 3.0 * (1.0 + e) * (0.5 * math.pi + friction * math.pi * math.pi / 8.0) * max(phi_i, 0.0) * rho_i \
        * max(phi_j, 0.0) * rho_j * s * s * g0_ij / (2.0 * math.pi * (rho_i * d_i ** 3 + rho_j * d_j ** 3)) * slip
