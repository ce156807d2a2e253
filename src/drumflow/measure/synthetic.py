"""Synthetic drum beds whose answers are known, for tests and examples.

:func:`synthetic_bed` fills a drum (radius R, length L, axis z through the origin) with particle
centres placed uniformly at random (a Poisson bed of mean solid fraction ``packing``) below a
surface line at angle ``angle_deg`` rising towards +x (positive omega), optionally bent into an S
(normal displacement A sin(pi s / L_half), steeper in the middle). The surface line lies at the
distance that gives the fill degree ``fill`` (segment area = fill pi R^2). Velocities:

* below the flowing layer: solid-body rotation v = omega z x r;
* in the layer: along the downhill tangent t, u_t(zeta) = gamma (delta_0 - zeta), zeta the depth
  below the surface line, gamma = U_s / delta_0; it meets the solid-body value (which on the normal
  through the centre is -omega (c + zeta), c the axis' distance above the line) at the depth zeta_b
  where the two agree; below zeta_b the bed turns rigidly. So the lab-frame velocity along the
  surface is continuous and changes sign exactly at ``zero_velocity_depth_m`` = delta_0.
* ``temperature_m2_s2``: Gaussian velocity fluctuations of variance theta per component added in the
  layer (the granular temperature of 004 eq 20 equals this variance).
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from drumflow.models.analytic.scaling import segment_half_angle_rad
from drumflow.core.frames import ParticleFrames, make_frame


def surface_offset_m(radius_m: float, fill: float) -> float:
    """Distance c of the axis above the chord of a circular segment of area fill * pi R^2."""
    eps = float(segment_half_angle_rad(fill))
    return radius_m * math.cos(eps)


def synthetic_bed(
    radius_m: float = 0.075,
    length_m: float = 0.03,
    fill: float = 0.3,
    angle_deg: float = 32.0,
    particle_diameter_m: float = 0.002,
    omega_rad_s: float = 1.0,
    zero_velocity_depth_m: float = 0.01,
    surface_velocity_m_s: float = 0.3,
    s_amplitude_m: float = 0.0,
    packing: float = 0.6,
    n_frames: int = 4,
    temperature_m2_s2: float = 0.0,
    types: Optional[str] = None,
    seed: int = 1,
    dt_s: float = 0.05,
) -> ParticleFrames:
    """Frames of a synthetic bed (module docstring). ``types``: None (all type 1), ``"random"``
    (types 1/2 with probability 1/2) or ``"halves"`` (type 1 for z < 0, 2 for z >= 0)."""
    rng = np.random.default_rng(seed)
    R, d = radius_m, particle_diameter_m
    a = math.radians(angle_deg)
    e = np.array([math.cos(a), math.sin(a)])  # along the surface, towards +x and up
    n_up = np.array([-math.sin(a), math.cos(a)])
    c = surface_offset_m(R, fill)
    half_chord = math.sqrt(R * R - c * c)
    v_p = math.pi * d**3 / 6.0
    n_target = int(round(packing * fill * math.pi * R * R * length_m / v_p))
    t = -e  # downhill
    gamma = surface_velocity_m_s / zero_velocity_depth_m
    frames = []
    for k in range(n_frames):
        pts = []
        need = n_target
        while need > 0:
            m = int(need * 3.5) + 100
            x = rng.uniform(-R, R, m)
            y = rng.uniform(-R, R, m)
            ok = x * x + y * y < (R - 0.5 * d) ** 2
            x, y = x[ok], y[ok]
            s = x * e[0] + y * e[1]
            h = x * n_up[0] + y * n_up[1] + c  # height above the surface line
            bend = s_amplitude_m * np.sin(np.pi * np.clip(s / half_chord, -1, 1))
            below = h < bend
            pts.append(np.stack([x[below], y[below]], 1))
            need -= int(below.sum())
        xy = np.concatenate(pts)
        # the region below the (bent) surface holds exactly the fill segment only when A = 0;
        # keep every point drawn so the solid fraction stays `packing` everywhere
        n = len(xy)
        z = rng.uniform(-0.5 * length_m + 0.5 * d, 0.5 * length_m - 0.5 * d, n)
        x, y = xy[:, 0], xy[:, 1]
        zeta = -(x * n_up[0] + y * n_up[1] + c)  # depth below the straight line
        v = np.zeros((n, 3))
        v[:, 0] = -omega_rad_s * y
        v[:, 1] = omega_rad_s * x
        # meeting depth on each normal: gamma (delta0 - zb) = omega * (zb + c) * (-1) ... along t
        # solid-body tangential velocity there: omega * r.(t x z) = -omega (c + zeta) (uphill)
        zb = (gamma * zero_velocity_depth_m + omega_rad_s * c) / (gamma - omega_rad_s)
        layer = zeta < zb
        ut = gamma * (zero_velocity_depth_m - zeta[layer])
        v[layer, 0] = ut * t[0]
        v[layer, 1] = ut * t[1]
        if temperature_m2_s2 > 0:
            v[layer] += rng.normal(0.0, math.sqrt(temperature_m2_s2), (int(layer.sum()), 3))
        if types is None:
            ty = np.ones(n, np.int64)
        elif types == "random":
            ty = rng.integers(1, 3, n)
        elif types == "halves":
            ty = np.where(z < 0, 1, 2)
        else:
            raise ValueError(f"synthetic types {types!r}: allowed None, 'random', 'halves'")
        pos = np.stack([x, y, z], 1)
        frames.append(make_frame(k * dt_s, np.arange(1, n + 1), pos, v, 0.5 * d, ty))
    return ParticleFrames(tuple(frames), source_kind="synthetic")


def layer_flux_m2_s(zero_velocity_depth_m: float, surface_velocity_m_s: float) -> float:
    """The downhill flux of the synthetic layer per unit length, in bulk volume: U_s delta_0 / 2."""
    return 0.5 * surface_velocity_m_s * zero_velocity_depth_m
