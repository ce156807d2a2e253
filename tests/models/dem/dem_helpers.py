"""Helpers for the DEM tests: small engines with few particles."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drumflow.models.dem.contact.parameters import normal_code, pack_parameters
from drumflow.models.dem.contact.time_scales import rayleigh_time_step
from drumflow.models.dem.engine import Engine, EngineConfig
from drumflow.models.dem.state import ParticleState

E_SOFT = 5e6
NU = 0.3
RHO = 2500.0
A = 1e-3  # particle radius [m]


def make_engine(position, velocity=None, *, normal="hertz", latching=False, restitution=0.9, friction=0.5,
                wall_friction=None, rolling=0.0, end_mode=1, drum_radius=0.05, drum_length=0.02, omega=0.0,
                gravity=(0.0, 0.0, 0.0), dt=None, dt_fraction=0.1, skin=5e-4, radius=A, k1=None,
                angular_velocity=None, sort=True, tangential=0, rolling_code=0, rocking=(0.0, 0.0),
                lifters=(0, 0.0, 0.0)):
    st = ParticleState.from_spheres(position, radius, RHO, velocity=velocity, angular_velocity=angular_velocity)
    m = float(st.mass[0])
    if k1 is None:
        k1 = 2000.0 * m * 9.81 / (2 * float(np.max(st.radius)))
    pp = pack_parameters(youngs_modulus_pa=E_SOFT, poisson_ratio=NU, restitution=restitution, friction=friction,
                         rolling_friction=rolling, linear_stiffness_n_m=k1)
    pw = pack_parameters(youngs_modulus_pa=E_SOFT, poisson_ratio=NU, restitution=restitution,
                         friction=friction if wall_friction is None else wall_friction, rolling_friction=rolling,
                         linear_stiffness_n_m=k1, wall=True)
    if dt is None:
        if normal == "hertz":
            dt = rayleigh_time_step(float(np.min(st.radius)), RHO, E_SOFT, NU, dt_fraction)
        else:
            dt = dt_fraction * math.pi * math.sqrt(0.5 * m / k1)
    cfg = EngineConfig(normal_code(normal, latching), tangential, rolling_code, end_mode, pp, pw, drum_radius,
                       drum_length, omega, dt, skin, gravity=gravity, rocking_amplitude_rad=rocking[0],
                       rocking_frequency_hz=rocking[1], sort_particles=sort, lifter_count=lifters[0],
                       lifter_height_m=lifters[1], lifter_thickness_m=lifters[2])
    return Engine(cfg, st)


@pytest.fixture
def engine_factory():
    return make_engine
