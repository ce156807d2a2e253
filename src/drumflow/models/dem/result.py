"""The result of a ``dem`` run: metrics, the time series (``fields.nc``: drum torque and kinetic
energy at every snapshot, from the run's records), the frames the measurement layer reads and the
figures asked for, from the engine and the snapshots of the averaged part (read back by the run
layer, thinned to a bounded memory).

The averaged part: from ``steady_from_s`` when the steady-state test (:mod:`drumflow.run.steady`,
monitors of :mod:`.monitors`) found one (``steady_state_reached = true``), else the second half of
the run (``steady_state_reached = false``). The frames handed to the measurement and the means of
the drum torque, the power draw and the kinetic energy cover that part; each mean carries its
standard error from the effective number of independent samples of its series
(:mod:`drumflow.core.statistics`). The run's stability record (largest and mean overlap, the
filling's largest impact speed and the settling time, :mod:`.stability`) is reported beside them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from drumflow.core import numbers
from drumflow.core.statistics import mean_and_stderr
from drumflow.core.frames import ParticleFrames
from drumflow.core.result import FigureRequest, ModelResult

#: the measured metrics a DEM run reports
MEASURED_KEYS = ("regime", "froude_modified", "angle_of_repose_deg", "angle_of_repose_stderr_deg",
                 "angle_of_repose_frame_std_deg", "angle_of_repose_n_eff", "omega_measured_rad_s", "flowing_depth_m",
                 "surface_velocity_max_m_s", "slumping_lower_angle_deg", "slumping_upper_angle_deg",
                 "slumping_period_s", "zone_mass_fractions", "mixing")


def dem_result(case, model, frames: ParticleFrames, log) -> ModelResult:
    """The :class:`ModelResult` of a finished run of ``model`` (a :class:`DemModel`); ``frames`` its
    snapshots."""
    import xarray as xr

    eng, setup, s, info = model.engine, model.setup, model.settings, model.records
    omega = case.operation.omega_rad_s
    metrics: dict[str, Any] = {"simulated_time_s": float(eng.time)}
    metrics["froude"] = float(numbers.froude_number(omega, case.drum.radius_m, case.operation.gravity_m_s2))
    metrics["psi_omega"] = float(numbers.psi_omega(omega, case.drum.radius_m, case.operation.gravity_m_s2))
    steady_from = info.get("steady_from_s")
    start = model.averaged_from_s()
    metrics["steady_state_reached"] = steady_from is not None
    metrics["averaged_from_s"] = start
    if steady_from is not None:
        metrics["steady_from_s"] = float(steady_from)
    keep = tuple(f for f in frames.frames if f.time >= start - 1e-12)
    measurable = ParticleFrames(keep, source_kind="drumflow") if len(keep) >= 2 else None
    tl = np.array(eng.torque_log, float).reshape(-1, 2)
    ke_t, ke = np.array(info["times"], float), np.array(info["energies"], float)  # at every snapshot
    torque, torque_err, _ = mean_and_stderr(tl[tl[:, 0] >= start, 1])
    energy, energy_err, _ = mean_and_stderr(ke[ke_t >= start - 1e-12])
    metrics.update(drum_torque_n_m=torque, drum_torque_stderr_n_m=torque_err,
                   power_draw_w=-torque * omega, power_draw_stderr_w=abs(torque_err * omega),
                   kinetic_energy_j=energy, kinetic_energy_stderr_j=energy_err)
    metrics.update(overlap_largest_ratio=float(info.get("overlap_largest_ratio", 0.0)),
                   overlap_mean_ratio=float(info.get("overlap_mean_ratio", 0.0)),
                   overlap_warning=bool(info.get("overlap_warning", False)),
                   settle_time_s=float(info.get("settle_time_s", 0.0)))
    if "fill_largest_impact_speed_m_s" in info:
        metrics["fill_largest_impact_speed_m_s"] = float(info["fill_largest_impact_speed_m_s"])
    if "fill_pours" in info:
        metrics["fill_pours"] = int(info["fill_pours"])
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
        time=tl[:, 0], torque=tl[:, 1], ke_time=ke_t, ke=ke, omega=omega, averaged_from_s=start,
        steady=steady_from is not None))
    captions = {"dem_time_series": ("Torque the charge exerts on the drum (chunk means; negative = resisting, "
                                    "power draw = -torque omega) and the kinetic energy of the charge at the "
                                    "snapshots; the shaded part is the one averaged (from steady state, or the second half of a run "
                                    "that never became steady).")}
    return ModelResult(metrics=metrics, fields=fields, figures=figures, captions=captions, measurable=measurable,
                       measured_keys=MEASURED_KEYS)
