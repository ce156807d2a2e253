"""Dimensionless groups of granular flow in a rotating drum.

Every function is small and pure: it takes floats or numpy arrays (they broadcast) in SI units and
returns a float or an array. Nonphysical input (a negative radius, a fluid denser than the grains
where the group needs the opposite, ...) raises :class:`ValueError` naming the argument.

Sources:

* 000 -- Naumenko (2017), "Modeling a flow pattern of the granular fill in the cross section of a
  rotating chamber", Eastern-European Journal of Enterprise Technologies: the relative rotation
  velocity psi_omega = omega / sqrt(g/R) (sec. 5).
* 001 -- Chen et al. (2024), "Effects of particle density and fluid properties on monodispersed
  granular flows in a rotating drum", Phys. Fluids 36, 103324: the modified Froude number Fr*
  (eq 15), the Stokes number St (caption of Fig. 5), the drum Reynolds number Re (text below eq 16)
  and the pore pressure number K (eq 16).

The default g of every function is the standard acceleration of gravity,
:data:`drumflow.core.constants.STANDARD_GRAVITY_M_S2` (9.80665 m/s2); a case passes its own.

Two definitions of "Froude number" are in use and drumflow keeps them apart:

* drumflow's :func:`froude_number` is Fr = omega^2 R / g (Mellmann 2001, Powder Technol. 118, 251;
  the ratio of the centrifugal to the gravitational acceleration at the wall). The regime bands are
  written in it.
* 001 (sec. I) writes Fr = sqrt(omega^2 R / g) -- the square root of drumflow's Fr, which is 000's
  psi_omega. 001's Fr* (eq 15) is built on that square-root form, so for a dry system
  Fr* -> sqrt(Fr) = psi_omega, and Fr*^2 is the buoyancy-corrected counterpart of drumflow's Fr.
"""

from __future__ import annotations

import math

import numpy as np

from drumflow.core.constants import STANDARD_GRAVITY_M_S2

_RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)


# ----------------------------------------------------------------------------------- validation
def _positive(name: str, value) -> None:
    """Raise ValueError unless every element of ``value`` is finite and > 0."""
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")


def _non_negative(name: str, value) -> None:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
        raise ValueError(f"{name} must be finite and >= 0, got {value!r}")


def _finite(name: str, value) -> None:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")


def _particles_denser(particle_density, fluid_density) -> None:
    """The groups with a density difference need rho_s > rho_f >= 0 (grains that settle)."""
    _positive("particle_density", particle_density)
    _non_negative("fluid_density", fluid_density)
    if np.any(np.asarray(fluid_density, dtype=float) >= np.asarray(particle_density, dtype=float)):
        raise ValueError(
            f"fluid_density ({fluid_density!r}) must be below particle_density "
            f"({particle_density!r}): the group needs grains that sink in the fluid"
        )


# ------------------------------------------------------------------------------- unit helpers
def _as_number(value):
    """A float for a scalar, a float array for anything array-like."""
    return float(value) if np.ndim(value) == 0 else np.asarray(value, dtype=float)


def rpm_to_rad_s(rpm):
    """Rotation speed in revolutions per minute -> rad/s (omega = 2 pi n / 60)."""
    _finite("rpm", rpm)
    return _as_number(rpm) / _RPM_PER_RAD_S


def rad_s_to_rpm(omega_rad_s):
    """Rotation speed in rad/s -> revolutions per minute (n = 60 omega / (2 pi))."""
    _finite("omega_rad_s", omega_rad_s)
    return _as_number(omega_rad_s) * _RPM_PER_RAD_S


# ------------------------------------------------------------------------------------- groups
def froude_number(omega_rad_s, radius_m, g=STANDARD_GRAVITY_M_S2):
    """Froude number Fr = omega^2 R / g (dimensionless).

    omega_rad_s: drum rotation speed (rad/s; its sign, the direction of rotation, does not matter);
    radius_m: inner drum radius R (m); g: gravitational acceleration (m/s2).

    Fr is the ratio of the centrifugal acceleration at the wall to gravity; Fr = 1 at the classical
    critical speed of a point particle on the wall. This is drumflow's definition, the one the
    regime bands of Mellmann (2001) are written in. 001 (sec. I) calls sqrt(omega^2 R/g) "Fr";
    that is :func:`psi_omega` here.
    """
    _finite("omega_rad_s", omega_rad_s)
    _positive("radius_m", radius_m)
    _positive("g", g)
    return omega_rad_s * omega_rad_s * radius_m / g


def psi_omega(omega_rad_s, radius_m, g=STANDARD_GRAVITY_M_S2):
    """Relative rotation velocity psi_omega = |omega| / sqrt(g / R) (dimensionless; 000 sec. 5).

    psi_omega^2 = Fr (:func:`froude_number`); psi_omega is also 001's Fr = sqrt(omega^2 R / g).
    The magnitude of omega is used: psi_omega measures speed, not direction.
    """
    _finite("omega_rad_s", omega_rad_s)
    _positive("radius_m", radius_m)
    _positive("g", g)
    return np.abs(omega_rad_s) / np.sqrt(g / radius_m)


def froude_modified(omega_rad_s, radius_m, particle_density, fluid_density, g=STANDARD_GRAVITY_M_S2):
    """Modified Froude number Fr* = sqrt(rho_s omega^2 R / (g (rho_s - rho_f))) (001 eq 15).

    particle_density rho_s and fluid_density rho_f in kg/m3; needs rho_s > rho_f >= 0.
    Fr* is the square-root Froude number of 001 with gravity reduced by buoyancy; for rho_f = 0 it
    equals sqrt(Fr) = psi_omega. 001 finds theta_m / theta_ave linear in Fr* for rolling and
    cascading flows, dry and submerged (Fig. 5a).
    """
    _finite("omega_rad_s", omega_rad_s)
    _positive("radius_m", radius_m)
    _positive("g", g)
    _particles_denser(particle_density, fluid_density)
    return np.sqrt(
        particle_density * omega_rad_s * omega_rad_s * radius_m / (g * (particle_density - fluid_density))
    )


def stokes_number(
    particle_diameter_m, particle_density, fluid_density, fluid_viscosity_pa_s, g=STANDARD_GRAVITY_M_S2
):
    """Stokes number St = d^1.5 sqrt(Delta rho g rho_s) / (18 eta_f) (001, caption of Fig. 5).

    particle_diameter_m d (m), densities in kg/m3 (Delta rho = rho_s - rho_f > 0), fluid dynamic
    viscosity eta_f (Pa s). St compares grain inertia with viscous drag (Courrech du Pont et al.
    2003, cited by 001): St >> 1 free-fall / inertial, St << 1 viscous.
    """
    _positive("particle_diameter_m", particle_diameter_m)
    _positive("fluid_viscosity_pa_s", fluid_viscosity_pa_s)
    _positive("g", g)
    _particles_denser(particle_density, fluid_density)
    delta_rho = particle_density - fluid_density
    return particle_diameter_m**1.5 * np.sqrt(delta_rho * g * particle_density) / (
        18.0 * fluid_viscosity_pa_s
    )


def reynolds_number(omega_rad_s, radius_m, particle_diameter_m, fluid_density, fluid_viscosity_pa_s):
    """Drum Reynolds number Re = rho_f |omega| R d / mu_f (001, the text below eq 16).

    The wall speed omega R stands in for the slip velocity |U_f - U_s| of the particle Reynolds
    number, as 001 does, to describe the whole drum. Needs rho_f >= 0 and mu_f > 0.
    """
    _finite("omega_rad_s", omega_rad_s)
    _positive("radius_m", radius_m)
    _positive("particle_diameter_m", particle_diameter_m)
    _non_negative("fluid_density", fluid_density)
    _positive("fluid_viscosity_pa_s", fluid_viscosity_pa_s)
    return fluid_density * np.abs(omega_rad_s) * radius_m * particle_diameter_m / fluid_viscosity_pa_s


def pore_pressure_number(
    pore_pressure_pa,
    omega_rad_s,
    radius_m,
    particle_diameter_m,
    particle_density,
    fluid_density,
    fluid_viscosity_pa_s,
    g=STANDARD_GRAVITY_M_S2,
):
    """Pore pressure number K = p_f / (Re^(1/2) sqrt(rho_f (rho_s - rho_f)) g d) (001 eq 16).

    pore_pressure_pa: the (excess) pore fluid pressure p_f (Pa); Re from :func:`reynolds_number`.
    The denominator is 001's "effective inertial force" scale times the square root of Re; it needs
    rho_f > 0, rho_s > rho_f and omega != 0 (Re > 0). 001 Fig. 8 finds K roughly proportional to the
    Kozeny-Carman factor phi_s^2 / (1 - phi_s)^3.
    """
    _finite("pore_pressure_pa", pore_pressure_pa)
    _positive("fluid_density", fluid_density)
    _particles_denser(particle_density, fluid_density)
    reynolds = reynolds_number(omega_rad_s, radius_m, particle_diameter_m, fluid_density, fluid_viscosity_pa_s)
    if np.any(np.asarray(reynolds) <= 0.0):
        raise ValueError(f"omega_rad_s must be non-zero for K (Re = 0), got {omega_rad_s!r}")
    _positive("g", g)
    scale = np.sqrt(reynolds) * np.sqrt(fluid_density * (particle_density - fluid_density)) * g * particle_diameter_m
    return pore_pressure_pa / scale


def critical_speed_rad_s(radius_m, g=STANDARD_GRAVITY_M_S2, particle_diameter_m=0.0):
    """Classical critical (centrifuging) speed omega_c = sqrt(g / (R - d/2)) (rad/s).

    The speed at which a single grain carried on the wall stays on it at the top of the drum:
    the centrifugal acceleration of its centre, omega^2 (R - d/2), equals g. The grain's centre runs
    on the circle of radius R - d/2, hence the particle-size correction; d = 0 gives the textbook
    sqrt(g/R), at which :func:`froude_number` is exactly 1. This ignores the fill of the drum;
    the fill-dependent transition of a whole charge (Juarez, Chen & Lueptow 2011) is in
    :func:`drumflow.models.analytic.regimes.centrifuging_froude`.
    """
    _positive("radius_m", radius_m)
    _positive("g", g)
    _non_negative("particle_diameter_m", particle_diameter_m)
    if np.any(np.asarray(particle_diameter_m, dtype=float) >= 2.0 * np.asarray(radius_m, dtype=float)):
        raise ValueError(
            f"particle_diameter_m ({particle_diameter_m!r}) must be smaller than the drum diameter "
            f"2 R ({radius_m!r} m radius)"
        )
    return np.sqrt(g / (radius_m - 0.5 * particle_diameter_m))


def critical_speed_rpm(radius_m, g=STANDARD_GRAVITY_M_S2, particle_diameter_m=0.0):
    """:func:`critical_speed_rad_s` in revolutions per minute."""
    return critical_speed_rad_s(radius_m, g, particle_diameter_m) * _RPM_PER_RAD_S


def dimensionless_groups(
    radius_m,
    omega_rad_s,
    particle_diameter_m,
    particle_density_kg_m3,
    fluid_density_kg_m3,
    fluid_viscosity_pa_s,
    g=STANDARD_GRAVITY_M_S2,
) -> dict:
    """All groups of one case, as floats, keyed by name.

    Keys: ``froude`` (omega^2 R/g), ``froude_modified`` (001 eq 15), ``psi_omega`` (000),
    ``stokes`` (001 Fig. 5), ``reynolds`` (001 eq 16 text), ``critical_speed_rad_s`` (classical,
    particle centre on the wall), ``critical_rpm`` and ``speed_fraction_of_critical``
    (|omega| / omega_c).
    """
    critical = critical_speed_rad_s(radius_m, g, particle_diameter_m)
    return {
        "froude": float(froude_number(omega_rad_s, radius_m, g)),
        "froude_modified": float(
            froude_modified(omega_rad_s, radius_m, particle_density_kg_m3, fluid_density_kg_m3, g)
        ),
        "psi_omega": float(psi_omega(omega_rad_s, radius_m, g)),
        "stokes": float(
            stokes_number(particle_diameter_m, particle_density_kg_m3, fluid_density_kg_m3, fluid_viscosity_pa_s, g)
        ),
        "reynolds": float(
            reynolds_number(omega_rad_s, radius_m, particle_diameter_m, fluid_density_kg_m3, fluid_viscosity_pa_s)
        ),
        "critical_speed_rad_s": float(critical),
        "critical_rpm": float(critical * _RPM_PER_RAD_S),
        "speed_fraction_of_critical": float(abs(omega_rad_s) / critical),
    }


__all__ = [
    "STANDARD_GRAVITY_M_S2",
    "critical_speed_rad_s",
    "critical_speed_rpm",
    "dimensionless_groups",
    "froude_modified",
    "froude_number",
    "pore_pressure_number",
    "psi_omega",
    "rad_s_to_rpm",
    "reynolds_number",
    "rpm_to_rad_s",
    "stokes_number",
]
