"""Stability of a DEM run: the stable time-step limit of the case's contact law (a larger step is
refused before any step), the guard that stops a run that has become unstable, and the overlap
statistics that every run reports.

Stable time-step limit ``dt_max``
---------------------------------
* Hertz (``normal_law = "hertz"``): one Rayleigh time of the smallest particle,
  t_R = pi a sqrt(rho / G) / (0.1631 nu + 0.8766) (Li et al. 2005). Hertz's tangent stiffness
  2 E* sqrt(R* delta) grows with the overlap without bound, so no single step is stable for every
  impact; the Rayleigh time is the bound the field uses: at dt = t_R an impact at 1 m/s of two 2 mm
  glass spheres of E = 5 MPa spans about two steps (contact duration 2.6e-4 s,
  :func:`~.contact.time_scales.hertz_contact_time`), where velocity Verlet on the contact's
  oscillation (stable below dt = 2/omega = 2 t_c / pi) is at its limit. Steps above 0.3 t_R are
  warned about, as before.
* Linear laws (``normal_law = "linear"``): velocity Verlet is stable on a damped linear oscillator of
  natural frequency omega_0 and damping ratio zeta below dt = 2 (sqrt(1 + zeta^2) - zeta) / omega_0.
  The stiffest mode of a contact between the two smallest spheres (m* = m_min / 2) sets omega_0:
  the normal spring at its stiffest branch (k1, or k1 / e^2 on the latching spring's unloading
  branch, with zeta = 0 there) and, with ``tangential_law = "linear_history"``, the tangential
  spring k_t = (K0/K1) k1 acting on the contact point's relative motion, whose effective mass
  (translation and rotation of two solid spheres) is (2/7) m*: omega_t = sqrt(3.5 k_t / m*).

The guard (after each chunk of steps)
-------------------------------------
It stops a run, with the likely cause, on signs of instability and never on softness alone:
non-finite positions or velocities; an overlap beyond ``PASS_THROUGH_OVERLAP_RATIO`` (half the
radius: the contact is passing through, which no stable soft contact does); a kinetic energy above
``RUNAWAY_ENERGY_FACTOR`` times what gravity and the wall could give the charge (a fall through the
drum's diameter twice plus the wall's speed), which only an energy source inside the integration can
produce.

Overlap statistics
------------------
Each particle keeps its largest overlap / radius over the chunk (:mod:`.forces`). After a chunk the
run records the largest over all particles (``overlap_largest_ratio``, with its time) and the mean
over the particles in contact; ``overlap_mean_ratio`` is the time average of that mean over the
run's chunks. Above ``OVERLAP_WARNING_RATIO`` of a radius a one-line warning is logged once and
metrics.json says ``overlap_warning = true``: Hertz theory is a small-strain theory (at 10 % of a
radius the contact circle is already 45 % of it) and a bed compressed that much is denser than the
material; the run goes on.
"""

from __future__ import annotations

import math

import numpy as np

#: overlap / radius at which a contact is taken as passing through: the guard stops the run
PASS_THROUGH_OVERLAP_RATIO = 0.5
#: overlap / radius above which the run is warned about (once) and flagged in metrics.json
OVERLAP_WARNING_RATIO = 0.10
#: the guard's kinetic-energy bound, as a multiple of the energy gravity and the wall could give
RUNAWAY_ENERGY_FACTOR = 50.0
#: a user time step above this fraction of the Rayleigh / contact time is warned about
SAFE_TIME_STEP_FRACTION = 0.3
#: effective mass of the tangential (contact-point) motion of two solid spheres, in units of m*
TANGENTIAL_MASS_FRACTION = 2.0 / 7.0


def verlet_limit(omega0: float, zeta: float) -> float:
    """Largest stable step of velocity Verlet on a linear oscillator of natural frequency omega0
    [rad/s] and damping ratio zeta: 2 (sqrt(1 + zeta^2) - zeta) / omega0 [s]."""
    return 2.0 * (math.sqrt(1.0 + zeta * zeta) - zeta) / omega0


def linear_time_step_limit(k1: float, m_eff: float, zeta: float, latching: bool, restitution: float,
                           tangential_ratio: float | None) -> float:
    """The stable limit [s] of the linear laws (module docstring): the stiffer of the normal spring
    (k1 with damping ratio zeta, or the latching spring's unloading branch k1 / e^2 undamped) and,
    when ``tangential_ratio`` is given, the tangential spring K0/K1 k1 on the mass (2/7) m*."""
    limits = [verlet_limit(math.sqrt(k1 / m_eff), 0.0 if latching else zeta)]
    if latching:
        limits.append(verlet_limit(math.sqrt(k1 / (restitution * restitution) / m_eff), 0.0))
    if tangential_ratio is not None:
        limits.append(verlet_limit(math.sqrt(tangential_ratio * k1 / (TANGENTIAL_MASS_FRACTION * m_eff)), 0.0))
    return min(limits)


def runaway_energy_per_kg(gravity_m_s2: float, radius_m: float, omega_rad_s: float) -> float:
    """The guard's kinetic-energy bound per kg of charge [J/kg]: RUNAWAY_ENERGY_FACTOR times a fall
    through the drum's diameter twice, 2 g (2 R), plus the wall's speed squared, (omega R)^2."""
    return RUNAWAY_ENERGY_FACTOR * (2.0 * gravity_m_s2 * 2.0 * radius_m + (omega_rad_s * radius_m) ** 2)


def instability(time_s: float, position: np.ndarray, velocity: np.ndarray, largest_overlap_ratio: float,
                kinetic_energy_j: float, energy_bound_j: float, hint: str) -> str | None:
    """None if the state shows no sign of instability, else the reason to stop with ``hint``, the
    likely cause (module docstring)."""
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(velocity))):
        return f"NaN in the particle state at t = {time_s:.6g} s: {hint}"
    if largest_overlap_ratio > PASS_THROUGH_OVERLAP_RATIO:
        return (f"an overlap of {100 * largest_overlap_ratio:.0f} % of a radius at t = {time_s:.6g} s: contacts "
                f"are passing through (limit {100 * PASS_THROUGH_OVERLAP_RATIO:.0f} %): {hint}")
    if kinetic_energy_j > energy_bound_j:
        return (f"runaway kinetic energy {kinetic_energy_j:.3g} J (no source gives more than "
                f"{energy_bound_j:.3g} J) at t = {time_s:.6g} s: {hint}")
    return None


def record_overlaps(records: dict, time_s: float, overlap_ratio: np.ndarray, log=None) -> None:
    """Add one chunk's per-particle largest overlaps / radius to the run's overlap statistics in
    ``records`` (module docstring); warn once above OVERLAP_WARNING_RATIO."""
    touching = overlap_ratio[overlap_ratio > 0.0]
    largest = float(touching.max()) if touching.size else 0.0
    mean = float(touching.mean()) if touching.size else 0.0
    chunks = int(records.get("overlap_chunks", 0))
    records["overlap_mean_ratio"] = (float(records.get("overlap_mean_ratio", 0.0)) * chunks + mean) / (chunks + 1)
    records["overlap_chunks"] = chunks + 1
    if largest > float(records.get("overlap_largest_ratio", 0.0)):
        records["overlap_largest_ratio"] = largest
        records["overlap_largest_time_s"] = float(time_s)
    if largest > OVERLAP_WARNING_RATIO and not records.get("overlap_warning", False):
        records["overlap_warning"] = True
        if log is not None:
            log.info(f"WARNING: dem: an overlap of {100 * largest:.1f} % of a radius at t = {time_s:.4g} s (above "
                     f"{100 * OVERLAP_WARNING_RATIO:.0f} %: the contacts are soft for this load; the run goes on)")
