"""The result of a ``dem`` run: metrics, the time series (``fields.nc``: drum torque and kinetic
energy), the frames the measurement layer reads (the second half of the run; the first is
spin-up) and the figures asked for, from the engine and the run's snapshots (read by the run layer).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from drumflow.core import numbers
from drumflow.core.frames import ParticleFrames
from drumflow.core.result import FigureRequest, ModelResult

#: the measured metrics a DEM run reports
MEASURED_KEYS = ("regime", "froude_modified", "angle_of_repose_deg", "flowing_depth_m", "surface_velocity_max_m_s",
                 "zone_mass_fractions", "mixing")


def snapshot_kinetic_energy(frames: ParticleFrames, density: float) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], kinetic energy [J]) of the charge at each snapshot (translation + rotation of
    spheres of the given density)."""
    t, ke = [], []
    for f in frames.frames:
        a = f.radius
        m = density * 4.0 / 3.0 * math.pi * a**3
        e = 0.5 * np.sum(m * np.sum(f.velocity ** 2, axis=1))
        e += 0.5 * np.sum(0.4 * m * a * a * np.sum(f.omega ** 2, axis=1))
        t.append(float(f.time))
        ke.append(float(e))
    return np.array(t), np.array(ke)


def dem_result(case, model, frames: ParticleFrames, log) -> ModelResult:
    """The :class:`ModelResult` of a finished run of ``model`` (a :class:`DemModel`); ``frames`` its
    snapshots."""
    import xarray as xr

    eng, setup, s, info = model.engine, model.setup, model.settings, model.records
    omega = case.operation.omega_rad_s
    metrics: dict[str, Any] = {"simulated_time_s": float(eng.time)}
    metrics["froude"] = float(numbers.froude_number(omega, case.drum.radius_m, case.operation.gravity_m_s2))
    metrics["psi_omega"] = float(numbers.psi_omega(omega, case.drum.radius_m, case.operation.gravity_m_s2))
    keep = tuple(f for f in frames.frames if f.time >= 0.5 * eng.time)
    measurable = ParticleFrames(keep, source_kind="drumflow") if len(keep) >= 2 else None
    tl = np.array(eng.torque_log, float).reshape(-1, 2)
    ke_t, ke = snapshot_kinetic_energy(frames, case.material.particle_density_kg_m3)
    fields = xr.Dataset(
        {"drum_torque": ("time", tl[:, 1], {"units": "N m", "long_name":
                                             "torque about +z exerted by the charge on the drum (chunk mean)"}),
         "kinetic_energy": ("snapshot_time", ke, {"units": "J", "long_name":
                                                  "kinetic energy of the charge (translation + rotation)"})},
        coords={"time": ("time", tl[:, 0], {"units": "s"}),
                "snapshot_time": ("snapshot_time", ke_t, {"units": "s"})},
        attrs={"model": "dem", "time_step_s": setup.time_step_s,
               "time_step_fraction_of_reference": setup.time_step_s / setup.reference_time_s,
               "reference_time": setup.reference_name, "particles": int(eng.state.n),
               "settled": int(bool(info.get("settled", True)))})
    figures: dict[str, FigureRequest] = {}
    lift = s.lifters
    lifters = (lift.count, lift.height_m, lift.thickness_m) if lift.count else None
    if frames.frames:
        rpm = omega * 30.0 / math.pi
        figures["dem_end_view"] = FigureRequest("dem_end_view", dict(
            frame=frames.frames[-1], radius_m=case.drum.radius_m, omega_rad_s=omega, speed_rpm=rpm,
            lifters=lifters))
    figures["dem_time_series"] = FigureRequest("dem_time_series", dict(
        time=tl[:, 0], torque=tl[:, 1], ke_time=ke_t, ke=ke, omega=omega))
    captions = {"dem_time_series": ("Torque the charge exerts on the drum (chunk means; negative = resisting, "
                                    "power draw = -torque omega) and the kinetic energy of the charge at the "
                                    "snapshots.")}
    return ModelResult(metrics=metrics, fields=fields, figures=figures, captions=captions, measurable=measurable,
                       measured_keys=MEASURED_KEYS)
