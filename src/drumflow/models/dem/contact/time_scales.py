"""Time scales of a contact, which set the time step (Python side).

* Rayleigh time (Li et al. 2005): t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), the time a Rayleigh
  wave takes to cross a particle; the Hertz step is a fraction of it.
* Hertz contact duration of an elastic impact at relative speed v (Hertz impact theory; Johnson 1985,
  Contact Mechanics, ch. 11):
  t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
* Linear spring-dashpot contact duration: t_c = pi / sqrt(k/m* (1 - zeta^2)).
"""

from __future__ import annotations

import math


def hertz_contact_time(m_eff: float, r_eff: float, e_star: float, v: float) -> float:
    """Elastic Hertz contact duration t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) [s]."""
    return 2.868 * (m_eff**2 / (r_eff * e_star**2 * v)) ** 0.2


def rayleigh_time(radius: float, density: float, shear_modulus: float, poisson: float) -> float:
    """Rayleigh time t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) [s] (Li et al. 2005)."""
    return math.pi * radius * math.sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766)


def linear_contact_time(k: float, m_eff: float, zeta: float) -> float:
    """Contact duration of the linear spring-dashpot, pi / sqrt(k/m* (1 - zeta^2)) [s]."""
    return math.pi / math.sqrt(k / m_eff * (1.0 - zeta * zeta))


def rayleigh_time_step(radius: float, density: float, youngs_modulus: float, poisson: float, fraction: float) -> float:
    """fraction * Rayleigh time, G = E / (2 (1 + nu))."""
    return fraction * rayleigh_time(radius, density, youngs_modulus / (2 * (1 + poisson)), poisson)
