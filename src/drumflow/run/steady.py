"""Steady-state detection, one implementation for every model.

At each output the model reports its monitors (the continuum: the mid-chord surface angle [deg],
series ``angles``, and the solids' kinetic energy [J/m], series ``energies``). The run is steady
when, over the last ``steady_window_s``, every monitor stays within its tolerance: an absolute
spread (the angle: ``steady_angle_tol_deg``) or a spread relative to its mean (the energy:
``steady_ke_tol``). ``steady_from_s`` is the start of the first such window, ``steady_detected_s``
the output at which it was found; with ``stop_at_steady`` the run ends ``steady_settle_s`` later.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def steady_window_start(times, angles, energies, window: float, angle_tol: float, ke_tol: float) -> float | None:
    """Start of the last ``window`` [s] if, over it, the angle changed by at most ``angle_tol`` [deg]
    and the energy by at most ``ke_tol`` of its mean; else None."""
    t = np.asarray(times, float)
    if t.size < 2 or t[-1] - t[0] < window * (1 - 1e-9):
        return None
    sel = t >= t[-1] - window * (1 + 1e-9)
    a = np.asarray(angles, float)[sel]
    k = np.asarray(energies, float)[sel]
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(k))):
        return None
    kmean = float(k.mean())
    if kmean <= 0:
        return None
    if a.max() - a.min() <= angle_tol and (k.max() - k.min()) <= ke_tol * kmean:
        return float(t[-1] - window)
    return None


@dataclass
class SteadyState:
    """Records the monitors at each output and tests the window (module docstring)."""

    window_s: float
    angle_tol_deg: float
    ke_tol: float
    log: object
    label: str

    @classmethod
    def of(cls, settings, log, label: str) -> "SteadyState":
        return cls(settings.steady_window_s, settings.steady_angle_tol_deg, settings.steady_ke_tol, log, label)

    def record(self, records: dict, time_s: float, monitors: dict[str, float]) -> None:
        """Append the monitors at ``time_s`` to ``records`` and test for steady state."""
        times = records["times"] + [float(time_s)]
        angles = records["angles"] + [monitors["angles"]]
        energies = records["energies"] + [monitors["energies"]]
        start = records["steady_from_s"]
        if start is None:
            start = steady_window_start(times, angles, energies, self.window_s, self.angle_tol_deg, self.ke_tol)
            if start is not None:
                records["steady_detected_s"] = float(time_s)
                self.log.info(f"{self.label}: steady from t = {start:.4g} s (detected at {time_s:.4g} s; surface "
                              f"angle {monitors['angles']:.2f} deg)")
        records.update(times=times, angles=angles, energies=energies, steady_from_s=start)
