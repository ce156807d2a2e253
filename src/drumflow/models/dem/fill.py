"""Filling the drum: particle sizes, count from the fill degree, non-overlapping placement in the
lower drum, settling, tagging.

* Count: N from the fill degree J (003's J, 000's kappa) as the number of spheres whose volume is
  J pi R^2 L phi (phi the packing fraction at rest), or given directly; a mass M gives
  N = M / (rho v_mean).
* Placement: a random loose gas in the lower drum (random sequential addition, largest first):
  uniform candidates inside the cylinder (r <= R - a_max (1 + gap)), below the chord that holds the
  charge at a solid fraction of 0.25, between the end walls, kept when they keep a gap from every
  sphere kept before; so no two particles overlap and none touches a wall (or a lifter), and the
  packing that settles from it is random, with a wall layer as dense and interlocked as a poured
  bed's. (A lattice start leaves a sparse, weakly connected layer on the curved wall, whose spheres
  roll like ball bearings and let the whole bed slip on the wall: the 75 mm drum's 10 mm slice at
  10 rpm slipped at 0.45 of the drum's speed from a lattice start and was carried with the drum
  from a poured LIGGGHTS packing, with the same contact laws.) If the drum cannot take the
  particles it fails at once with a message (bounded work, never a hang).
* Settling: the drum at rest under gravity until the kinetic energy is below ratio * N m g d, or a
  time limit (then a warning is logged and the run goes on). The gas falls onto the bed; to keep
  that gentle, every particle's speed is capped at sqrt(2 g d) (a fall through one diameter) after
  each chunk of 200 steps while settling (fewer when 200 steps last longer than half the time of a
  fall through one diameter), so no impact is much faster than the cap plus what gravity adds
  within a chunk (at most half the cap). The largest speed seen (sampled at the chunk ends, before the
  cap: the largest impact speed) and the settling time are reported.
* Tags (003 Fig. 3): side_by_side: 1 for x > 0 (the rising side), else 0; front_to_back: 1 for
  z > L/2; by_size: 1 for the large species (binary) or diameter above the median (normal).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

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


#: solid fraction of the random loose gas the particles are placed in (random sequential addition
#: jams near 0.38; 0.25 leaves room for the rejection sampling to finish quickly)
PLACEMENT_SOLID_FRACTION = 0.25
#: rounds of candidates before the placement gives up
PLACEMENT_ROUNDS = 200
#: pours (gas placed, then settled) before a charge the drum cannot take is refused
MAX_POURS = 8


def _segment_height(area: float, radius: float) -> float:
    """Height y_top above which a disc of ``radius`` (centre at 0) leaves ``area`` below: the chord
    y = y_top cutting off a lower segment of that area (bisection; the whole disc when larger)."""
    if area >= math.pi * radius * radius:
        return radius
    lo, hi = -radius, radius
    for _ in range(60):
        y = 0.5 * (lo + hi)
        th = math.acos(-y / radius)  # half-angle of the segment below y, seen from the centre
        seg = radius * radius * (th - math.sin(th) * math.cos(th))
        lo, hi = (y, hi) if seg < area else (lo, y)
    return 0.5 * (lo + hi)


def place_in_lower_drum(diameters: np.ndarray, radius: float, length: float, rng: np.random.Generator,
                        periodic: bool = False, gap: float = 0.05,
                        lifters: tuple[int, float, float] | None = None) -> np.ndarray:
    """Non-overlapping centres for ``diameters``: a random loose gas in the lower drum (module doc;
    :func:`random_gas`). Raises :class:`FillError` when the drum cannot take them in one pour."""
    pos, placed = random_gas(diameters, radius, length, rng, periodic, gap, lifters)
    if not placed.all():
        raise FillError(
            f"cannot place {diameters.size} particles of diameter up to {float(np.max(diameters)):g} m: the drum "
            f"(R = {radius:g} m, L = {length:g} m) took {int(placed.sum())} as a loose random gas; lower the fill or "
            "the particle count, or use a larger drum")
    return pos


def random_gas(diameters: np.ndarray, radius: float, length: float, rng: np.random.Generator,
               periodic: bool = False, gap: float = 0.05, lifters: tuple[int, float, float] | None = None,
               obstacles: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(centres, placed): as many of ``diameters`` as a random loose gas takes, the others unplaced.

    Random sequential addition, largest spheres first, in rounds of uniformly drawn candidates:
    inside r <= R - a (1 + gap), y below the chord that holds the solid at
    ``PLACEMENT_SOLID_FRACTION`` (the whole drum when needed), z between the end walls (a margin
    a (1 + gap)) or anywhere in a periodic length; a candidate is kept when it keeps a gap of
    ``gap`` times the sum of radii from every kept sphere, every sphere of ``obstacles``
    (positions, radii: a bed already in the drum) and every other candidate of its round; a round
    that keeps less than 5 % of what it still needs raises the chord by a diameter.
    ``lifters`` = (count, height, thickness): candidates closer than a (1 + gap) to a plate (at
    its t = 0 angle) are dropped. Gives up after ``PLACEMENT_ROUNDS`` rounds."""
    n = diameters.size
    radii = 0.5 * np.asarray(diameters, float)
    a_max = float(radii.max())
    margin = a_max * (1.0 + gap)
    r_in = radius - margin
    z_lo, z_hi = (0.0, length) if periodic else (margin, length - margin)
    if r_in <= 0 or z_hi <= z_lo:
        raise FillError(f"particles of diameter {2 * a_max:g} m do not fit in a drum of radius {radius:g} m "
                        f"and length {length:g} m")
    solid = float(np.sum(4.0 / 3.0 * math.pi * radii**3))
    ob_pos, ob_radii = (np.zeros((0, 3)), np.zeros(0)) if obstacles is None else obstacles
    if ob_radii.size:
        solid += float(np.sum(4.0 / 3.0 * math.pi * ob_radii**3))
        a_max = max(a_max, float(ob_radii.max()))
    y_top = _segment_height(solid / (PLACEMENT_SOLID_FRACTION * (z_hi - z_lo)), r_in)
    order = np.argsort(-radii, kind="stable")  # largest first
    pos = np.zeros((n, 3))
    done = np.zeros(n, bool)
    box = length if periodic else None
    tree = cKDTree(_wrapped(ob_pos, box), boxsize=_boxsize(box)) if ob_radii.size else None
    tree_radii = ob_radii
    for _ in range(PLACEMENT_ROUNDS):
        want = order[~done[order]]
        if want.size == 0:
            break
        m = 4 * want.size + 64
        c = np.column_stack([rng.uniform(-r_in, r_in, m), rng.uniform(-r_in, y_top, m), rng.uniform(z_lo, z_hi, m)])
        ok = np.hypot(c[:, 0], c[:, 1]) <= r_in
        if lifters is not None and lifters[0] > 0:
            ok &= ~inside_lifters(c[:, 0], c[:, 1], lifters[0], radius, lifters[1], lifters[2], margin)
        c = c[ok][: want.size]
        slots = want[: c.shape[0]]  # candidate k is tried for particle slots[k], with its radius
        a_c = radii[slots]
        keep = np.ones(c.shape[0], bool)
        if tree is not None:
            d, j = tree.query(_wrapped(c, box), k=16, distance_upper_bound=(a_max + a_c.max()) * (1 + gap))
            near = np.isfinite(d)
            hit = near & (d < (a_c[:, None] + tree_radii[np.where(near, j, 0)]) * (1 + gap))
            keep &= ~hit.any(axis=1)
        own = cKDTree(_wrapped(c, box), boxsize=_boxsize(box))
        pairs = own.query_pairs(2.0 * a_max * (1 + gap), output_type="ndarray")
        if pairs.size:
            dist = np.linalg.norm(_separation(c[pairs[:, 0]], c[pairs[:, 1]], box), axis=1)
            clash = pairs[dist < (a_c[pairs[:, 0]] + a_c[pairs[:, 1]]) * (1 + gap)]
            keep[clash[:, 1]] = False  # the later of two clashing candidates goes
        pos[slots[keep]] = c[keep]
        done[slots[keep]] = True
        if keep.sum() < 0.05 * want.size:  # the gas is nearly jammed: room above it
            y_top = min(r_in, y_top + 2.0 * a_max)
        tree = cKDTree(_wrapped(np.vstack([ob_pos, pos[done]]), box), boxsize=_boxsize(box))
        tree_radii = np.concatenate([ob_radii, radii[done]])
    return pos, done


def _boxsize(period: float | None):
    return None if period is None else [1e9, 1e9, period]


def _wrapped(c: np.ndarray, period: float | None) -> np.ndarray:
    """Points for a KD-tree: shifted to positive x, y (a periodic tree needs them) and z wrapped."""
    if period is None:
        return c
    w = c + np.array([5e8, 5e8, 0.0])
    w[:, 2] = np.mod(w[:, 2], period)
    return w


def _separation(p: np.ndarray, q: np.ndarray, period: float | None) -> np.ndarray:
    d = p - q
    if period is not None:
        d[:, 2] -= period * np.round(d[:, 2] / period)
    return d


def tag_particles(position: np.ndarray, diameters: np.ndarray, how: str, length: float) -> np.ndarray:
    """Tags 0/1 by 003 Fig. 3's loadings or by size (module doc)."""
    if how == "side_by_side":
        return (position[:, 0] > 0.0).astype(np.int32)
    if how == "front_to_back":
        return (position[:, 2] > 0.5 * length).astype(np.int32)
    if how == "by_size":
        return (diameters > np.median(diameters) + 1e-15 * diameters.max()).astype(np.int32)
    return np.zeros(position.shape[0], np.int32)


#: the most steps between two speed caps while settling
SETTLE_CHUNK_STEPS = 200


def settle_chunk_steps(d: float, g: float, dt: float) -> int:
    """Steps between the speed caps: ``SETTLE_CHUNK_STEPS``, fewer where that would last longer
    than half the time of a fall through one diameter, sqrt(2 d / g) / 2, within which gravity adds
    at most half the cap sqrt(2 g d)."""
    return max(1, min(SETTLE_CHUNK_STEPS, int(0.5 * math.sqrt(2.0 * d / g) / dt)))


def settle(engine, ratio: float, max_time_s: float, d: float, g: float, chunk: int = SETTLE_CHUNK_STEPS) -> tuple[bool, float, float]:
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
