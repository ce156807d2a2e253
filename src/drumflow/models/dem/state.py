"""Particle arrays, structure of arrays: one contiguous float64 array per quantity, (n, 3) for
vectors (a row per particle, the layout the per-particle loops read), (n,) for scalars.

Rotation is integrated as angular velocity only (spheres need no orientation, as in 003). A zero
``inv_inertia`` locks a particle's rotation, a zero ``inv_mass`` its translation (used by tests).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np


@dataclass
class ParticleState:
    position: np.ndarray  # (n, 3) [m]
    velocity: np.ndarray  # (n, 3) [m/s]
    angular_velocity: np.ndarray  # (n, 3) [rad/s]
    radius: np.ndarray  # (n,) [m]
    mass: np.ndarray  # (n,) [kg]
    inv_mass: np.ndarray  # (n,) [1/kg]
    inv_inertia: np.ndarray  # (n,) [1/(kg m^2)], I = 2/5 m a^2
    tag: np.ndarray  # (n,) int32: species / colour
    ids: np.ndarray  # (n,) int64: identity, kept through spatial sorting

    @property
    def n(self) -> int:
        return self.position.shape[0]

    @classmethod
    def from_spheres(cls, position, radius, density, velocity=None, angular_velocity=None, tag=None) -> "ParticleState":
        position = np.ascontiguousarray(position, dtype=np.float64).reshape(-1, 3)
        n = position.shape[0]
        radius = np.ascontiguousarray(np.broadcast_to(np.asarray(radius, np.float64), (n,)))
        mass = density * 4.0 / 3.0 * math.pi * radius**3
        inertia = 0.4 * mass * radius**2
        zeros = np.zeros((n, 3))
        return cls(
            position=position.copy(),
            velocity=zeros.copy() if velocity is None else np.ascontiguousarray(velocity, np.float64).reshape(n, 3).copy(),
            angular_velocity=zeros.copy() if angular_velocity is None
            else np.ascontiguousarray(angular_velocity, np.float64).reshape(n, 3).copy(),
            radius=radius.copy(),
            mass=mass,
            inv_mass=1.0 / mass,
            inv_inertia=1.0 / inertia,
            tag=np.zeros(n, np.int32) if tag is None else np.asarray(tag, np.int32).copy(),
            ids=np.arange(n, dtype=np.int64),
        )

    def permute(self, order: np.ndarray) -> None:
        """Reorder every array in place by ``order`` (new i = old order[i])."""
        for f in fields(self):
            setattr(self, f.name, np.ascontiguousarray(getattr(self, f.name)[order]))

    def arrays(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def kinetic_energy(self) -> float:
        """Translational + rotational kinetic energy [J] (locked dofs excluded)."""
        m = np.where(self.inv_mass > 0, self.mass, 0.0)
        inertia = np.where(self.inv_inertia > 0, 1.0 / np.where(self.inv_inertia > 0, self.inv_inertia, 1.0), 0.0)
        return float(0.5 * np.sum(m * np.sum(self.velocity**2, axis=1))
                     + 0.5 * np.sum(inertia * np.sum(self.angular_velocity**2, axis=1)))
