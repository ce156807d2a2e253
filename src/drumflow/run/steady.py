"""Steady-state detection, one implementation for every model.

At each output the model reports its monitors (the continuum: the mid-chord surface angle [deg],
series ``angles``, and the solids' kinetic energy [J/m], series ``energies``). The run is steady
when, over the last ``steady_window_s``, every monitor stays within its tolerance: an absolute
spread (the angle: ``steady_angle_tol_deg``) or a spread relative to its mean (the energy:
``steady_ke_tol``), after a trailing mean over ``steady_smoothing_s`` where a model's monitors are
noisy (the DEM's; none for the continuum). ``steady_from_s`` is the start of the first such window, ``steady_detected_s``
the output at which it was found; with ``stop_at_steady`` the run ends ``steady_settle_s`` later.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def trailing_mean(times: np.ndarray, values: np.ndarray, span: float) -> np.ndarray:
    """Each value replaced by the mean of the values in (t - span, t]; ``span`` <= 0: unchanged."""
    if span <= 0:
        return values
    out = np.empty_like(values)
    for i, t in enumerate(times):
        out[i] = values[(times > t - span * (1 + 1e-9)) & (times <= t)].mean()
    return out


def steady_window_start(times, angles, energies, window: float, angle_tol: float, ke_tol: float,
                        smoothing: float = 0.0) -> float | None:
    """Start of the last ``window`` [s] if, over it, the angle changed by at most ``angle_tol`` [deg]
    and the energy by at most ``ke_tol`` of its mean; else None. ``smoothing`` > 0 [s]: both series
    are first replaced by their trailing means over that span (noisy monitors)."""
    t = np.asarray(times, float)
    if t.size < 2 or t[-1] - t[0] < window * (1 - 1e-9):
        return None
    a_all = np.asarray(angles, float)
    k_all = np.asarray(energies, float)
    if smoothing > 0:
        if t[-1] - t[0] < (window + smoothing) * (1 - 1e-9):
            return None
        recent = t >= t[-1] - (window + smoothing) * (1 + 1e-9)
        t, a_all, k_all = t[recent], trailing_mean(t[recent], a_all[recent], smoothing), \
            trailing_mean(t[recent], k_all[recent], smoothing)
    sel = t >= t[-1] - window * (1 + 1e-9)
    a = a_all[sel]
    k = k_all[sel]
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
    smoothing_s: float = 0.0

    @classmethod
    def of(cls, settings, log, label: str) -> "SteadyState":
        return cls(settings.steady_window_s, settings.steady_angle_tol_deg, settings.steady_ke_tol, log, label,
                   settings.steady_smoothing_s)

    def record(self, records: dict, time_s: float, monitors: dict[str, float]) -> None:
        """Append the monitors at ``time_s`` to ``records`` and test for steady state."""
        times = records["times"] + [float(time_s)]
        angles = records["angles"] + [monitors["angles"]]
        energies = records["energies"] + [monitors["energies"]]
        start = records["steady_from_s"]
        if start is None:
            start = steady_window_start(times, angles, energies, self.window_s, self.angle_tol_deg, self.ke_tol,
                                        self.smoothing_s)
            if start is not None:
                records["steady_detected_s"] = float(time_s)
                self.log.info(f"{self.label}: steady from t = {start:.4g} s (detected at {time_s:.4g} s; surface "
                              f"angle {monitors['angles']:.2f} deg)")
        records.update(times=times, angles=angles, energies=energies, steady_from_s=start)
