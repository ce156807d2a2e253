"""Filling the drum: particle sizes, count from the fill degree, non-overlapping placement in the
lower drum, settling, tagging.

* Count: N from the fill degree J (003's J, 000's kappa) as the number of spheres whose volume is
  J pi R^2 L phi (phi the packing fraction at rest), or given directly; a mass M gives
  N = M / (rho v_mean).
* Placement: sites of a simple cubic lattice of pitch 2 a_max (1 + gap) inside the cylinder
  (r <= R - a_max (1 + gap)) and between the end walls, taken from the lowest up (ties broken at
  random with the seed); each particle gets a random offset inside its site's free margin, so no two
  particles overlap and none touches a wall (or a lifter). If the drum has fewer sites than particles, it fails at
  once with a message (bounded work, never a hang).
* Settling: the drum at rest under gravity until the kinetic energy is below ratio * N m g d, or a
  time limit (then a warning is logged and the run goes on). The placement's lattice is looser than
  the settled bed (solid fraction 0.45 against about 0.6), so the top of the bed falls by about a
  quarter of its depth; to keep that fall gentle, every particle's speed is capped at sqrt(2 g d)
  (a fall through one diameter) after each chunk of 200 steps while settling, so no impact is much
  faster than that plus what gravity adds within a chunk (g 200 dt). The largest speed seen
  (sampled at the chunk ends, before the cap: the largest impact speed) and the settling time are
  reported.
* Tags (003 Fig. 3): side_by_side: 1 for x > 0 (the rising side), else 0; front_to_back: 1 for
  z > L/2; by_size: 1 for the large species (binary) or diameter above the median (normal).
"""

from __future__ import annotations

import math

import numpy as np

from drumflow.case.dem import SizeDistribution
from drumflow.models.dem.walls.lifters import inside_lifters


class FillError(ValueError):
    """The particles cannot be placed; the message says why and what to change."""


def particle_diameters(dist: SizeDistribution, d: float, rng: np.random.Generator, *, count: int | None = None,
                       total_volume: float | None = None) -> np.ndarray:
    """Diameters of the charge: ``count`` particles, or as many as fill ``total_volume`` [m^3].

    binary: small d, large d * size_ratio, the large species holding large_volume_fraction of the
    solid volume; normal: Gaussian diameters of mean d and std relative_std d, truncated at +-2 std."""
    vol = lambda dd: math.pi / 6.0 * dd**3  # noqa: E731
    if dist.kind == "monodisperse":
        n = count if count is not None else max(1, int(round(total_volume / vol(d))))
        return np.full(n, d)
    if dist.kind == "binary":
        dl = d * dist.size_ratio
        f = dist.large_volume_fraction
        # number fraction of large spheres from the volume fraction
        nf = (f / vol(dl)) / (f / vol(dl) + (1 - f) / vol(d))
        if count is None:
            mean_v = nf * vol(dl) + (1 - nf) * vol(d)
            count = max(1, int(round(total_volume / mean_v)))
        n_large = int(round(nf * count))
        out = np.concatenate([np.full(n_large, dl), np.full(count - n_large, d)])
        return out[rng.permutation(count)]
    # normal
    sd = dist.relative_std * d
    if count is None:
        mean_v = vol(d) * (1 + 3 * dist.relative_std**2)
        count = max(1, int(round(total_volume / mean_v)))
    x = rng.normal(d, sd, count)
    x = np.clip(x, d - 2 * sd, d + 2 * sd)
    return np.maximum(x, 0.05 * d)


def fill_volume(fill: float, radius: float, length: float, packing: float) -> float:
    """Solid volume of a bulk fill degree J: J pi R^2 L phi [m^3]."""
    return fill * math.pi * radius**2 * length * packing


def place_in_lower_drum(diameters: np.ndarray, radius: float, length: float, rng: np.random.Generator,
                        periodic: bool = False, gap: float = 0.05,
                        lifters: tuple[int, float, float] | None = None) -> np.ndarray:
    """Non-overlapping centres for ``diameters`` from the bottom of the drum up (see module doc).

    ``lifters`` = (count, height, thickness): sites closer than half a pitch to a plate (at its t = 0
    angle) are left out, so no particle starts inside or touching a lifter."""
    n = diameters.size
    a_max = 0.5 * float(diameters.max())
    pitch = 2.0 * a_max * (1.0 + gap)
    r_max = radius - 0.5 * pitch
    if r_max <= 0:
        raise FillError(f"particles of diameter {2 * a_max:g} m do not fit in a drum of radius {radius:g} m")
    if periodic:
        nz = max(1, int(length / pitch))
        zs = (np.arange(nz) + 0.5) * (length / nz)
    else:
        nz = int((length - pitch) / pitch) + 1 if length >= pitch else 0
        zs = 0.5 * pitch + np.arange(nz) * pitch if nz else np.zeros(0)
        zs += 0.5 * (length - (nz - 1) * pitch - pitch) if nz else 0.0
    m = int(r_max / pitch)
    g = np.arange(-m, m + 1) * pitch
    gx, gy = np.meshgrid(g, g, indexing="ij")
    inside = gx**2 + gy**2 <= r_max**2
    if lifters is not None and lifters[0] > 0:
        inside &= ~inside_lifters(gx, gy, lifters[0], radius, lifters[1], lifters[2], 0.5 * pitch)
    sx, sy = gx[inside], gy[inside]
    sites_per_layer = sx.size
    total = sites_per_layer * zs.size
    if total < n:
        raise FillError(
            f"cannot place {n} particles of diameter up to {2 * a_max:g} m: the drum (R = {radius:g} m, "
            f"L = {length:g} m) holds at most {total} on the placement lattice; lower the fill or the "
            "particle count, or use a larger drum")
    X = np.repeat(sx, zs.size)
    Y = np.repeat(sy, zs.size)
    Z = np.tile(zs, sites_per_layer)
    key = Y + 1e-6 * pitch * rng.random(total)  # lowest first, random ties
    chosen = np.argsort(key, kind="stable")[:n]
    pos = np.stack([X[chosen], Y[chosen], Z[chosen]], axis=1)
    # random offset inside each site's margin (keeps every pair apart)
    margin = np.maximum(0.5 * pitch - 0.5 * diameters, 0.0)[:, None] * 0.9
    pos += rng.uniform(-1.0, 1.0, (n, 3)) * margin / math.sqrt(3.0)
    return pos


def tag_particles(position: np.ndarray, diameters: np.ndarray, how: str, length: float) -> np.ndarray:
    """Tags 0/1 by 003 Fig. 3's loadings or by size (module doc)."""
    if how == "side_by_side":
        return (position[:, 0] > 0.0).astype(np.int32)
    if how == "front_to_back":
        return (position[:, 2] > 0.5 * length).astype(np.int32)
    if how == "by_size":
        return (diameters > np.median(diameters) + 1e-15 * diameters.max()).astype(np.int32)
    return np.zeros(position.shape[0], np.int32)


def settle(engine, ratio: float, max_time_s: float, d: float, g: float, chunk: int = 200) -> tuple[bool, float, float]:
    """Run until the kinetic energy is below ratio * N m_mean g d (True) or max_time_s passed (False),
    with the particles' speeds capped at sqrt(2 g d) after every ``chunk`` steps (module doc).
    Returns (settled, time taken, the largest particle speed seen [m/s], sampled every ``chunk``
    steps before the cap: the filling's largest impact speed)."""
    st = engine.state
    bound = ratio * float(st.mass.sum()) * g * d
    cap = math.sqrt(2.0 * g * d)
    t0 = engine.time
    fastest = 0.0
    while engine.time - t0 < max_time_s:
        engine.advance(chunk)
        st = engine.state
        if not np.all(np.isfinite(st.velocity)):
            raise FillError("settling diverged (NaN velocities): the time step is too large for the stiffness")
        speed = np.sqrt(np.sum(st.velocity**2, axis=1))
        fastest = max(fastest, float(speed.max()))
        fast = speed > cap
        if fast.any():
            st.velocity[fast] *= (cap / speed[fast])[:, None]
        if engine.kinetic_energy() < bound and engine.time - t0 > 0.05:
            return True, engine.time - t0, fastest
    return False, engine.time - t0, fastest
