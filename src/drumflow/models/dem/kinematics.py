"""Kinematic mass balance of a rolling bed, measured on particle snapshots.

The centre line is the normal to the free surface through the drum axis: it meets the surface line
at its chord midpoint M (the foot of the perpendicular from the axis) and runs down to the wall.
With the axis a signed distance ``c`` above the surface (``ChordFit.centre_distance_m``), a point
at depth zeta below M lies at r = c + zeta from the axis; the wall is at zeta_w = R - c and the
half-chord is L = sqrt(R^2 - c^2).

Per unit axial length, the solid-volume flux density through the line at depth zeta is estimated
from the particle centres in a band of width w about the line (|xi| < w/2, xi along the surface):

    q(zeta) = sum_{i in band, bin} V_i u_t,i / (w dzeta L_z)        [m/s]

(u_t the velocity along the downhill direction of the surface, V_i the sphere volume, L_z the axial
length), averaged over the snapshots. Its sign changes once, at the zero-velocity interface zeta_0
(r_0 = c + zeta_0). The down-flux Q_down = int max(q, 0) dzeta (the flowing layer) and the up-flux
Q_up = int max(-q, 0) dzeta (the passive bed) are solid volumes per unit time and length [m^2/s].

Analytic answers (the DEM model's reference page, kinematics): steady state -> Q_down = Q_up;
solid-body rotation of the passive bed at packing phi_b -> Q_up = phi_b omega (R^2 - r_0^2) / 2
= phi_b omega L^2 / 2 (1 - (2 c delta_0 + delta_0^2) / L^2), delta_0 = zeta_0 the layer depth at
the centre; omega L^2 / 2 is the thin-layer limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CentreLineFlux:
    depth_m: np.ndarray  # bin centres zeta [m] below the surface line
    flux_density_m_s: np.ndarray  # q(zeta), solid volume [m^3 / (m^2 s)], + = downhill
    solid_fraction: np.ndarray  # phi(zeta) in the band
    flux_down_m2_s: float
    flux_up_m2_s: float
    interface_depth_m: float  # zeta_0 (nan when q has no sign change)
    centre_distance_m: float  # c
    half_chord_m: float  # L
    phi_bulk: float  # solid fraction of the passive bed in the band
    omega_rad_s: float
    radius_m: float
    omega_bed_rad_s: float = float("nan")  # the passive bed's angular velocity, fitted on the line

    @property
    def interface_radius_m(self) -> float:
        return self.centre_distance_m + self.interface_depth_m

    @property
    def thin_layer_m2_s(self) -> float:
        """phi_b omega L^2 / 2: the thin-layer answer."""
        return 0.5 * self.phi_bulk * abs(self.omega_rad_s) * self.half_chord_m**2

    @property
    def solid_body_m2_s(self) -> float:
        """phi_b omega (R^2 - r_0^2) / 2: the passive bed's flux below the measured interface."""
        return 0.5 * self.phi_bulk * abs(self.omega_rad_s) * (self.radius_m**2 - self.interface_radius_m**2)

    @property
    def column_solid_body_m2_s(self) -> float:
        """int_{zeta_0}^{zeta_w} phi(zeta) omega_b r dzeta: solid-body rotation at the bed's own
        angular velocity with the measured solid-fraction profile of the passive column (its wall
        layer included)."""
        z = self.depth_m
        m = z > self.interface_depth_m
        dz = z[1] - z[0] if z.size > 1 else 0.0
        r = self.centre_distance_m + z[m]
        return float(np.sum(self.solid_fraction[m] * abs(self.omega_bed_rad_s) * r) * dz)

    def summary(self) -> dict:
        return {"flux_down_m2_s": self.flux_down_m2_s, "flux_up_m2_s": self.flux_up_m2_s,
                "down_over_up": self.flux_down_m2_s / self.flux_up_m2_s,
                "phi_bulk": self.phi_bulk, "half_chord_m": self.half_chord_m,
                "centre_distance_m": self.centre_distance_m, "interface_depth_m": self.interface_depth_m,
                "up_over_solid_body": self.flux_up_m2_s / self.solid_body_m2_s,
                "down_over_thin_layer": self.flux_down_m2_s / self.thin_layer_m2_s,
                "up_over_thin_layer": self.flux_up_m2_s / self.thin_layer_m2_s,
                "solid_body_over_thin_layer": self.solid_body_m2_s / self.thin_layer_m2_s,
                "omega_bed_over_omega": self.omega_bed_rad_s / abs(self.omega_rad_s),
                "up_over_column_solid_body": self.flux_up_m2_s / self.column_solid_body_m2_s}


def centre_line_flux(snapshots, chord, radius_m: float, omega_rad_s: float, length_m: float,
                     band_m: float | None = None, bin_m: float | None = None) -> CentreLineFlux:
    """The flux profile through the centre line (module docstring).

    ``snapshots``: iterable of (position (n, 3), velocity (n, 3), radius (n,)) arrays in the drum frame
    (axis z through the origin); ``chord``: the surface line (:class:`drumflow.measure.surface.ChordFit`,
    e.g. the time-averaged mid-chord fit of the same snapshots); ``band_m``: band width w (default 4
    mean diameters); ``bin_m``: depth bin (default one mean diameter / 2)."""
    e = chord.direction
    down = chord.downhill
    n_in = chord.inward_normal
    c = chord.centre_distance_m
    # the foot of the perpendicular from the axis: the axis lies a distance c above the line
    M = c * n_in
    R = radius_m
    zeta_w = R - c
    snaps = list(snapshots)
    d_mean = 2.0 * float(np.mean(np.concatenate([np.asarray(s[2]) for s in snaps])))
    w = band_m if band_m is not None else 4.0 * d_mean
    dz = bin_m if bin_m is not None else 0.5 * d_mean
    edges = np.arange(-2.0 * d_mean, zeta_w + dz, dz)
    nb = edges.size - 1
    q = np.zeros(nb)
    vol = np.zeros(nb)
    for pos, vel, rad in snaps:
        p = np.asarray(pos)[:, :2] - M
        xi = p @ e
        zeta = p @ n_in
        sel = np.abs(xi) < 0.5 * w
        V = 4.0 / 3.0 * math.pi * np.asarray(rad)[sel] ** 3
        ut = np.asarray(vel)[sel, :2] @ down
        q += np.histogram(zeta[sel], edges, weights=V * ut)[0]
        vol += np.histogram(zeta[sel], edges, weights=V)[0]
    norm = len(snaps) * w * dz * length_m
    q /= norm
    phi = vol / norm
    mid = 0.5 * (edges[1:] + edges[:-1])
    q_down = float(np.sum(np.clip(q, 0, None)) * dz)
    q_up = float(np.sum(np.clip(-q, 0, None)) * dz)
    zeta0 = float("nan")
    k0 = int(np.argmax(q)) if q.size else 0
    for k in range(k0, nb - 1):
        if q[k] > 0 >= q[k + 1]:
            zeta0 = float(mid[k] + (mid[k + 1] - mid[k]) * q[k] / (q[k] - q[k + 1]))
            break
    # the passive bed's packing: from the interface + 2 d to a diameter off the wall
    lo = (zeta0 if math.isfinite(zeta0) else 0.5 * zeta_w) + 2.0 * d_mean
    core = (mid > lo) & (mid < zeta_w - d_mean)
    phi_b = float(np.mean(phi[core])) if core.any() else float("nan")
    # the passive bed's own angular velocity (it may slip at the wall): q = -phi omega_b r there
    r = c + mid[core]
    omega_bed = float(-np.sum(q[core] * r) / np.sum(phi[core] * r * r)) if core.any() else float("nan")
    return CentreLineFlux(mid, q, phi, q_down, q_up, zeta0, c, math.sqrt(max(R * R - c * c, 0.0)), phi_b,
                          float(omega_rad_s), R, omega_bed)

