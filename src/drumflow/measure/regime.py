"""The flow regime detected from the flow itself (not from Fr), on the names of
:data:`drumflow.models.analytic.regimes.REGIMES`.

Decision, first match wins:

1. centrifuging -- a ring on the wall: more than 90 % of the azimuthal sectors (36 of 10 deg) of the
   wall band R - 3 d < r < R hold material (mean solid fraction over the band > 0.3 phi_b) and the bed
   moves with the drum there (no surface could be fitted, or the ring covers the top of the drum);
2. slipping -- the bed does not turn with the drum: the measured solid-body rotation of the bed near
   the wall is below 20 % of the given drum speed;
3. cataracting -- detached grains: more than 2 % of the particles (time average) lie more than 3 d
   above the fitted free surface inside the drum;
4. slumping -- intermittent avalanches (needs a time series of at least 6 frames): the per-frame
   angle has a frame-to-frame spread above 1 deg while the layer velocity varies (coefficient of
   variation of the per-frame maximum surface velocity above 0.5);
5. cascading -- an S-shaped surface (S-index above the threshold of :mod:`.surface`);
6. rolling -- a flat surface with continuous flow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drumflow.measure.surface import DETACHED_HEIGHT_DIAMETERS, S_SHAPE_THRESHOLD_DEG


@dataclass(frozen=True)
class RegimeResult:
    regime: str
    evidence: dict


def _ring_coverage(meas) -> float:
    f = meas.fields
    R = f.grid.radius_m
    d = f.particle_diameter_m
    c = f.grid.centers
    X, Y = np.meshgrid(c, c, indexing="ij")
    r = np.hypot(X, Y)
    band = (r > R - 3 * d) & (r < R)
    sector = ((np.arctan2(Y, X) + math.pi) / (2 * math.pi) * 36).astype(int) % 36
    phi = f.solid_fraction
    full = 0
    for k in range(36):
        sel = band & (sector == k)
        if sel.any() and phi[sel].mean() > 0.3 * meas.phi_bulk:
            full += 1
    return full / 36.0


def _detached_fraction(meas) -> float:
    if meas.surface is None or meas.frames is None:
        return 0.0
    ch = meas.surface.chord
    above = DETACHED_HEIGHT_DIAMETERS * meas.fields.particle_diameter_m
    return float(np.mean([np.mean(ch.height_above(f.position[:, 0], f.position[:, 1]) > above)
                          for f in meas.frames.frames]))


def frame_surface_velocity(meas) -> np.ndarray:
    """The largest downhill speed of the flowing layer in each frame [m/s] (cells above a quarter
    of the bulk solid fraction)."""
    f = meas.fields
    if meas.surface is None or f.frame_velocity.shape[0] < 2:
        return np.zeros(0)
    t = meas.surface.chord.downhill
    phi_f = f.frame_solid_fraction
    vmax = []
    for k in range(phi_f.shape[0]):
        ut = np.nan_to_num(f.frame_velocity[k, 0] * t[0] + f.frame_velocity[k, 1] * t[1])
        ut[phi_f[k] < 0.25 * meas.phi_bulk] = 0.0
        vmax.append(float(ut.max()))
    return np.array(vmax)


def _cv(v: np.ndarray) -> float:
    return float(np.std(v) / np.mean(v)) if v.size and np.mean(v) > 0 else 0.0


def detect_regime(meas) -> RegimeResult:
    """Regime of a :class:`~drumflow.measure.measure.Measurement` (module docstring)."""
    ev: dict = {}
    coverage = _ring_coverage(meas)
    ev["wall_ring_coverage"] = coverage
    if coverage > 0.9:
        return RegimeResult("centrifuging", ev)
    omega = meas.omega_rad_s
    om_meas = meas.metrics.get("omega_measured_rad_s", omega)
    ev["bed_rotation_ratio"] = om_meas / omega if omega else 1.0
    if omega and meas.omega_source == "given" and abs(om_meas) < 0.2 * abs(omega):
        return RegimeResult("slipping", ev)
    detached = _detached_fraction(meas)
    if meas.frames is not None:
        ev["detached_fraction"] = detached
    if detached > 0.02:
        return RegimeResult("cataracting", ev)
    if meas.surface is not None and meas.fields.frame_solid_fraction.shape[0] >= 6:
        cv = _cv(frame_surface_velocity(meas))
        ev["surface_velocity_cv"] = cv
        ev["angle_frame_std_deg"] = meas.surface.angle_std_deg
        if meas.surface.angle_std_deg > 1.0 and cv > 0.5:
            return RegimeResult("slumping", ev)
    if meas.surface is not None:
        ev["s_index_deg"] = meas.surface.s_index_deg
        ev["s_threshold_deg"] = S_SHAPE_THRESHOLD_DEG
        if meas.surface.s_shaped:
            return RegimeResult("cascading", ev)
    return RegimeResult("rolling", ev)
