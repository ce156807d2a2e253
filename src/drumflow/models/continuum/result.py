"""The result of a ``continuum`` run: metrics, the fields dataset (``fields.nc``), the time-mean
fields the measurement layer reads and the data of the figures, from the run's records and its
snapshots (read by the run layer).

Averages (``*_mean`` in ``fields.nc``, and the snapshots handed to the measurement) cover
``t >= steady_from_s``, or the second half of the run when it never became steady; the phase
velocities are phase-weighted (Favre) time means.
"""

from __future__ import annotations

import importlib.util
import math
from typing import Any

import numpy as np

from drumflow.core import numbers
from drumflow.core.result import FigureRequest, ModelResult
from drumflow.models.continuum.model import GUARD_PHI_MIN, VARIABLES, surface_line
from drumflow.models.continuum.solver import GUARDS

def _profile(x, y, u, v, phi, angle_deg, intercept, R, threshold, n=200):
    """Depth below the surface [m], velocity along the surface [m/s] and phi on the line through the
    drum centre normal to the surface; the rigid-rotation speed along the surface is ``omega (d - s)``
    with ``s`` the surface point's distance from the centre."""
    from scipy.interpolate import RegularGridInterpolator

    th = math.radians(angle_deg)
    t = np.array([math.cos(th), math.sin(th)])
    nrm = np.array([-math.sin(th), math.cos(th)])
    s0 = intercept * math.cos(th)  # the surface point P = s0 n
    depth = np.linspace(0.0, s0 + R, n)
    pts = (s0 - depth)[:, None] * nrm[None, :]
    pts_yx = pts[:, ::-1]

    def sample(f):
        return RegularGridInterpolator((y, x), np.nan_to_num(f), bounds_error=False, fill_value=0.0)(pts_yx)

    # solids-weighted interpolation: (phi u) / phi, so that dilute cells do not leak into the bed
    ph = sample(phi)
    ph_safe = np.where(ph > 0, ph, 1.0)
    ut = (sample(phi * u) * t[0] + sample(phi * v) * t[1]) / ph_safe
    ut[ph < threshold] = np.nan
    return depth, ut, ph, s0


def _snapshot_and_mean_variables(stacks: dict[str, np.ndarray], sel: np.ndarray, avg_from: float) -> dict:
    """Every snapshot variable and its time mean over the snapshots ``sel`` (the dataset's variables)."""
    data = {}
    phi_sel = np.nan_to_num(stacks["phi_s"][sel].astype(float))
    for name, arr in stacks.items():
        units, long = VARIABLES.get(name, ("1", name))
        data[name] = (("time", "y", "x"), arr, {"units": units, "long_name": long})
        part = arr[sel].astype(float)
        # phase velocities: phase-weighted (Favre) time means, so that the velocity of a cell
        # that is nearly empty of that phase for part of the window does not dominate it
        w = {"u_s": phi_sel, "v_s": phi_sel, "u_f": 1.0 - phi_sel, "v_f": 1.0 - phi_sel}.get(name)
        ok = np.isfinite(part)
        w = ok.astype(float) if w is None else np.where(ok, w, 0.0)
        wsum = w.sum(axis=0)
        mean = np.where(wsum > 0, (w * np.where(ok, part, 0.0)).sum(axis=0) / np.where(wsum > 0, wsum, 1.0), np.nan)
        how = "phase-weighted time mean" if name in ("u_s", "v_s", "u_f", "v_f") else "time mean"
        data[name + "_mean"] = (("y", "x"), mean.astype(np.float32),
                                {"units": units, "long_name": f"{long}, {how} over t >= {avg_from:.4g} s"})
    return data


def _measurable(stacks: dict[str, np.ndarray], sel: np.ndarray, times: np.ndarray, x: np.ndarray, y: np.ndarray):
    """What drumflow.measure measures: the averaged snapshots, under its variable names."""
    import xarray as xr

    meas_vars = {"phi_s": "phi_s", "velocity_x": "u_s", "velocity_y": "v_s",
                 "fluid_pressure_excess": "p_f_excess", "granular_temperature": "granular_temperature"}
    # cells below GUARD_PHI_MIN go without velocity: dilute cells' velocities are unreliable
    # (docs/models/continuum.md, "Known limitations") and would dominate surface-speed maxima
    dilute = stacks["phi_s"][sel] < GUARD_PHI_MIN
    mvars = {}
    for k, src in meas_vars.items():
        if src in stacks:
            a = stacks[src][sel].astype(float)
            if k.startswith("velocity"):
                a = np.where(dilute, np.nan, a)
            mvars[k] = (("time", "y", "x"), a)
    coords = {"time": times[sel], "x": x, "y": y}
    if "solid_fraction_a" in stacks:
        # a mixture's species over the whole run: segregation is measured from the start
        for k in ("solid_fraction_a", "solid_fraction_b"):
            mvars[k] = (("species_time", "y", "x"), stacks[k].astype(float))
        coords["species_time"] = times
    return xr.Dataset(mvars, coords=coords)


def guard_counts(records: dict, averaged_from_s: float) -> dict:
    """``guard_counts`` (the whole run) and ``guard_counts_averaged`` (from ``averaged_from_s``,
    the first output at or after it, to the end) of the guards that alter the state
    (:data:`.solver.GUARDS`)."""
    totals = {name: int(records.get("guards", {}).get(name, 0)) for name in GUARDS}
    outputs = records.get("guards_at_outputs", [])
    start = next((counts for t, counts in outputs if t >= averaged_from_s - 1e-12), None)
    window = {name: totals[name] - int(start.get(name, 0)) if start is not None else 0 for name in GUARDS}
    return {"guard_counts": totals, "guard_counts_averaged": window}


def continuum_result(case, model, snapshots: tuple[np.ndarray, dict[str, np.ndarray]], log) -> ModelResult:
    """The :class:`ModelResult` of a finished run of ``model`` (a :class:`ContinuumModel`);
    ``snapshots`` its (times, name -> (T, ny, nx))."""
    import xarray as xr

    setup, meta = model.setup, model.records
    times, stacks = snapshots
    s, solver, grid = setup.settings, setup.solver, setup.grid
    R = case.drum.radius_m
    omega = setup.omega
    g = setup.gravity
    st = solver.state
    steady_from = meta["steady_from_s"]
    avg_from = steady_from if steady_from is not None else 0.5 * float(times[-1])
    sel = times >= avg_from - 1e-9 * s.output_interval_s
    if sel.sum() == 0:
        sel[-1] = True
    x, y = grid.xc, grid.yc
    coords = {"time": ("time", times, {"units": "s", "long_name": "simulated time"}),
              "x": ("x", x, {"units": "m", "long_name": "cell centre x (drum axis at the origin)"}),
              "y": ("y", y, {"units": "m", "long_name": "cell centre y (gravity along -y)"})}
    data = _snapshot_and_mean_variables(stacks, sel, avg_from)
    ds = xr.Dataset(data, coords=coords,
                    attrs={"model": "continuum", "cell_size_m": grid.h, "cell_size_over_radius": grid.h / R,
                           "cells_active": int(grid.n_active), "average_from_s": float(avg_from),
                           "steady_state_reached": int(steady_from is not None),
                           "closures": f"drag={s.drag}, solid_stress={s.solid_stress}, "
                                       f"pressure_model={s.pressure_model}, frictional={s.frictional}, wall={s.wall}"})
    if importlib.util.find_spec("netCDF4") is not None:
        for name in ds.data_vars:
            ds[name].encoding.update({"zlib": True, "complevel": 4})

    measurable = _measurable(stacks, sel, times, x, y)

    angles = np.array(meta["angles"], float)
    energies = np.array(meta["energies"], float)
    run_steps = max(int(meta["run_steps"]), 1)
    sim = float(st.time)
    drift = st.solid_volume(grid) / float(meta["mass0"]) - 1.0
    metrics: dict[str, Any] = {
        "simulated_time_s": sim,
        "froude": float(numbers.froude_number(omega, R, g)),
        "psi_omega": float(numbers.psi_omega(omega, R, g)),
        "steps": int(st.steps),
        "cells": int(grid.n_active),
        "cell_size_over_radius": float(grid.h / R),
        "cell_size_m": float(grid.h),
        "time_step_mean_s": float(meta["dt_sum"]) / run_steps,
        "solid_pressure_solves_per_step": float(meta.get("pressure_solves", 0)) / run_steps,
        "wall_time_per_simulated_s": float(meta["wall_s"]) / sim if sim > 0 else 0.0,
        "solid_mass_drift_relative": float(drift),
        "fill_realised": float(meta["fill_realised"]),
        "solid_fraction_bulk_initial": float(meta["phi_bulk"]),
        "steady_state_reached": steady_from is not None,
        "averaged_from_s": float(avg_from),
        "stopped_at_steady": bool(s.stop_at_steady and meta["steady_detected_s"] is not None
                                  and sim < s.duration_s - 1e-9),
    }
    metrics.update(guard_counts(meta, avg_from))
    end_wall_friction = getattr(solver.closures.end_walls, "friction", None)
    if end_wall_friction is not None:  # the value the run used: given, or calibrated for fluid.state
        metrics["end_wall_friction"] = float(end_wall_friction)
    if steady_from is not None:
        metrics["steady_from_s"] = float(steady_from)
        metrics["steady_detected_at_s"] = float(meta["steady_detected_s"])
    a_sel = angles[sel]
    a_sel = a_sel[np.isfinite(a_sel)]
    if a_sel.size:
        metrics["surface_angle_midchord_deg"] = float(a_sel.mean())
    metrics["kinetic_energy_solids_j_per_m"] = float(energies[sel].mean())

    # figures from the mean fields
    phi_m = ds["phi_s_mean"].values.astype(float)
    us_m = ds["u_s_mean"].values.astype(float)
    vs_m = ds["v_s_mean"].values.astype(float)
    threshold = 0.5 * float(meta["phi_bulk"])
    ang, b = surface_line(grid, np.nan_to_num(phi_m), threshold)
    figures, captions = {}, {}
    if math.isfinite(ang):
        th = math.radians(ang)
        upar = us_m * math.cos(th) + vs_m * math.sin(th)
        upar = np.where(np.nan_to_num(phi_m) >= threshold, upar, np.nan)
        speed = np.where(np.nan_to_num(phi_m) >= 0.05 * threshold, np.hypot(us_m, vs_m), np.nan)
        prof = _profile(x, y, us_m, vs_m, phi_m, ang, b, R, threshold)
        fig_args = dict(x=x, y=y, phi=phi_m, upar=upar, R=R, threshold=threshold, angle=ang, avg_from=avg_from)
        figures["solid_fraction"] = FigureRequest("continuum_field", dict(
            field=np.where(grid.active, phi_m, np.nan), label="solid fraction phi_s [-]", cmap="viridis", **fig_args))
        figures["speed"] = FigureRequest("continuum_field", dict(field=speed, label="solid speed |u_s| [m/s]",
                                                                 cmap="magma", **fig_args))
        figures["velocity_profile"] = FigureRequest("continuum_profile", dict(prof=prof, omega=omega, angle=ang))
        if "solid_fraction_a_mean" in ds:  # a mixture: the first species' share of the solids (core and shell)
            pa_m = ds["solid_fraction_a_mean"].values.astype(float)
            with np.errstate(invalid="ignore", divide="ignore"):
                share = np.where(np.nan_to_num(phi_m) >= threshold, pa_m / phi_m, np.nan)
            figures["species_share"] = FigureRequest("continuum_field", dict(
                field=share, label=f"share of {case.mixture.species[0].name} "
                f"{1e3 * case.mixture.species[0].particle_diameter_m:.3g} mm in the solids [-]", cmap="coolwarm",
                **fig_args))
            captions["species_share"] = ("Time-mean share of the mixture's first species in the solids: a core "
                                         "(share above the mean) and a shell.")
        captions["solid_fraction"] = (f"Time-mean solid fraction (t >= {avg_from:.3g} s) with the free surface "
                                      f"(phi = {threshold:.3g}, white) and the active/passive interface (zero velocity "
                                      "along the surface, red dashed).")
        captions["speed"] = "Time-mean solid speed with the free surface and the active/passive interface."
        captions["velocity_profile"] = ("Velocity along the surface on the line through the drum centre normal to the "
                                        "surface, against depth below the surface; dashed: rigid rotation.")
    else:
        log.info("continuum: no free surface found in the mean fields; figures left out")
    log.info(f"continuum: t = {sim:.4g} s, {st.steps} steps, mean dt {metrics['time_step_mean_s']:.3g} s, "
             f"{metrics['wall_time_per_simulated_s']:.3g} wall s per simulated s, mass drift {drift:.2e}, "
             f"steady: {'from %.4g s' % steady_from if steady_from is not None else 'no'}")
    return ModelResult(metrics=metrics, fields=ds, figures=figures, captions=captions, measurable=measurable)
