"""The ``continuum`` model runner: ``run_continuum(case, log) -> ModelResult``.

Steps: settings (``case.model.continuum`` when the case has it, else :class:`ContinuumSettings`
defaults) -> grid ``drum_grid(R, l/R)``, closures ``build_closures(settings, material, fluid)``,
solver with the wall turning at the case's omega -> the bed at rest (or turning as a solid body,
``initial_motion``) with a flat surface at the height of the case's fill degree, or the last
checkpoint (``resume``) -> the time loop to ``duration_s`` with outputs every ``output_interval_s``,
steady-state detection, checkpoints, a guard and a progress bar -> fields, metrics and figures.

Files under the result folder (``case.output.directory``), all written atomically:
``snapshots/fields_NNNNNN.npz`` (float32 snapshots of every output, the working data from which
``fields.nc`` is assembled; kept so that a resumed run needs only the solver state) and
``checkpoints/checkpoint.npz`` (every array of the solver state in float64, its time and step count,
the monitor series and the steady-state record: a resumed run continues bit-identically).
``fields.nc``, ``metrics.json`` and the figures are written by :func:`drumflow.api.run` from the
returned :class:`~drumflow.core.result.ModelResult`.

Fill: the flat surface height ``y_s`` solves the circular-segment area
``R^2 (theta - sin theta cos theta) = fill pi R^2`` with ``cos theta = -y_s / R``;
:meth:`ContinuumSolver.set_bed_at_rest` fills whole rows (cells whose centre lies below ``y_s``), so
``y_s`` is moved to the row boundary whose filled area is closest to the target, and the realised
fill (filled cell area / pi R^2) is logged and recorded (``fill_realised``).

Steady state (per output): the free-surface angle (mid-chord straight-line fit of the
``phi = phi_bulk / 2`` crossing per column, :func:`surface_line`) and the kinetic energy of the
solids per unit depth; steady when, over the last ``steady_window_s``, the angle changes by less than
``steady_angle_tol_deg`` and the energy by less than ``steady_ke_tol`` of its mean.
``steady_from_s`` is the start of that first window. Averages (``*_mean`` in ``fields.nc``, and
the snapshots handed to :mod:`drumflow.measure`) cover ``t >= steady_from_s``, or the second half
of the run when it never became steady.

Guard (checked after every step; the run stops with :class:`ContinuumRunError` naming the likely
cause and the last good checkpoint is kept): a non-finite value in the state or the time step, a
time step below 1e-12 s, a solid speed (cells with ``phi > 0.01``) above
``guard_speed_factor * (omega R + sqrt(4 g R))`` -- ten times the wall speed plus the free-fall
speed over the drum diameter, a bound no granular flow in the drum reaches -- or a solid mass drift
above ``guard_mass_drift`` (relative; the advection is conservative to round-off).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, fields as dc_fields
from pathlib import Path
from typing import Any

import numpy as np

from drumflow.run.progress import simulated_time_progress
from drumflow.core.result import ModelResult, RunStopped
from drumflow.case.continuum import ContinuumSettings
from drumflow.models.continuum.setup import (CLOSURE_DEFAULTS, ContinuumRunError, Setup, build_solver,
                                           numerical_setting, shear_pressure_relaxation_time)

#: solid fraction below which a cell counts as empty for the guard's speed check
GUARD_PHI_MIN = 0.01
#: smallest time step the guard accepts [s]
GUARD_DT_MIN = 1e-12
#: format version of ``checkpoints/checkpoint.npz`` (recorded in its meta record)
CHECKPOINT_VERSION = 1

#: snapshot variables of ``fields.nc``: name -> (units, long name)
VARIABLES: dict[str, tuple[str, str]] = {
    "phi_s": ("1", "solid volume fraction"),
    "u_s": ("m s-1", "solid velocity, x component"),
    "v_s": ("m s-1", "solid velocity, y component"),
    "u_f": ("m s-1", "fluid velocity, x component"),
    "v_f": ("m s-1", "fluid velocity, y component"),
    "p_f": ("Pa", "shared fluid pressure (hydrostatic part included, arbitrary level)"),
    "p_f_excess": ("Pa", "fluid pressure minus hydrostatic, relative to the empty cells (pore pressure)"),
    "p_s": ("Pa", "solid pressure (per unit mixture area)"),
    "shear_rate": ("s-1", "solid shear rate sqrt(2 D':D')"),
    "inertial_number": ("1", "inertial number I = gamma_dot d / sqrt(p_s / rho_s)"),
    "mu": ("1", "mu(I) friction coefficient"),
    "granular_temperature": ("m2 s-2", "granular temperature Theta"),
}


def settings_of(case) -> ContinuumSettings:
    """``case.model.continuum`` when present, else the defaults."""
    s = getattr(case.model, "continuum", None)
    return s if isinstance(s, ContinuumSettings) else ContinuumSettings()


# ---------------------------------------------------------------------- set-up
def segment_surface_height(radius: float, fill: float) -> float:
    """Height ``y_s`` of a flat surface below which the disc of ``radius`` holds ``fill`` of its
    area: ``R^2 (theta - sin theta cos theta) = fill pi R^2``, ``cos theta = -y_s/R`` (bisection)."""
    lo, hi = 0.0, math.pi
    target = fill * math.pi
    for _ in range(200):
        th = 0.5 * (lo + hi)
        if th - math.sin(th) * math.cos(th) < target:
            lo = th
        else:
            hi = th
    return -radius * math.cos(0.5 * (lo + hi))


def snapped_surface_height(grid, fill: float) -> tuple[float, float, float]:
    """(analytic surface height, the row-boundary height whose filled area is closest to the fill,
    the realised fill at that height)."""
    R = grid.radius
    y_exact = segment_surface_height(R, fill)
    row_area = np.cumsum(grid.volume.sum(axis=1))  # area of the rows 0..j
    fills = row_area / (math.pi * R * R)
    j = int(np.argmin(np.abs(fills - fill)))
    y = float(grid.yc[j] + 0.5 * grid.h)
    return y_exact, y, float(fills[j])


def initial_bed(solver, case, motion: str = "rest") -> tuple[float, float]:
    """Fill the solver's drum to the case's fill (surface snapped to a cell face, bed in discrete
    hydrostatic equilibrium); ``motion`` "rest" (the wall then turns under a bed at rest) or
    "rigid" (the bed turns with the drum). Returns ``(realised fill, surface height [m])``."""
    _, y_s, fill_real = snapped_surface_height(solver.grid, case.operation.fill)
    solver.set_bed_at_rest(y_s)
    if motion == "rigid":
        phi0 = solver.state.phi.copy()
        solver.set_rigid_motion()
        solver.state.phi = phi0
        solver.refresh()
    return fill_real, y_s


# ---------------------------------------------------------------------- measurements per output
def surface_line(grid, phi: np.ndarray, threshold: float) -> tuple[float, float]:
    """(angle [deg], intercept b [m]) of the straight line ``y = tan(angle) x + b`` fitted to the
    ``phi = threshold`` crossing of every column whose crossing has an active cell above it, over
    the inner 60 % of the chord; (nan, nan) when fewer than 3 columns qualify."""
    xs, ys = [], []
    act = grid.active
    for i in range(grid.nx):
        col = phi[:, i]
        js = np.nonzero(act[:, i] & (col > threshold))[0]
        if js.size == 0:
            continue
        top = int(js.max())
        if top + 1 < grid.ny and act[top + 1, i]:
            f = (col[top] - threshold) / max(col[top] - col[top + 1], 1e-12)
            xs.append(grid.xc[i])
            ys.append(grid.yc[top] + f * grid.h)
    if len(xs) < 3:
        return math.nan, math.nan
    xs, ys = np.array(xs), np.array(ys)
    centre = 0.5 * (xs.max() + xs.min())
    half = 0.5 * (xs.max() - xs.min())
    mid = np.abs(xs - centre) <= 0.6 * half
    if mid.sum() < 3:
        return math.nan, math.nan
    a, b = np.polyfit(xs[mid], ys[mid], 1)
    return math.degrees(math.atan(a)), float(b)


def kinetic_energy(solver) -> float:
    """Kinetic energy of the solids per unit depth [J/m]."""
    st, g = solver.state, solver.grid
    return float(0.5 * solver.rho_s * np.sum(st.phi * (st.us**2 + st.vs**2) * g.volume))


def snapshot_arrays(solver) -> dict[str, np.ndarray]:
    """The output variables of the current state (float32, NaN outside the drum)."""
    st, g = solver.state, solver.grid
    act = g.active
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        diag = solver.stress.diagnostics(solver.solid_state(st.phi, st.shear_rate), st.p_s)
    hydro = solver.rho_f * (solver.g[0] * g.xc[None, :] + solver.g[1] * g.yc[:, None])
    excess = st.p - hydro
    empty = act & (st.phi < 1e-3)
    ref = float(np.mean(excess[empty])) if empty.any() else 0.0
    out = {"phi_s": st.phi, "u_s": st.us, "v_s": st.vs, "u_f": st.uf, "v_f": st.vf, "p_f": st.p,
           "p_f_excess": excess - ref, "p_s": st.p_s, "shear_rate": st.shear_rate}
    if "inertial_number" in diag:
        out["inertial_number"] = np.broadcast_to(diag["inertial_number"], g.shape)
    if "friction_coefficient" in diag:
        out["mu"] = np.broadcast_to(diag["friction_coefficient"], g.shape)
    if "granular_temperature" in diag:
        out["granular_temperature"] = np.broadcast_to(diag["granular_temperature"], g.shape)
    res = {}
    for k, v in out.items():
        v = np.asarray(v, dtype=float)
        # beyond float32's range (e.g. the inertial number of a cell without pressure) -> NaN
        ok = act & np.isfinite(v) & (np.abs(v) < 3.0e38)
        res[k] = np.where(ok, v, np.nan).astype(np.float32)
    return res


def _write_npz(path: Path, arrays: dict[str, np.ndarray], compressed: bool) -> None:
    from drumflow.core.files import atomic_path

    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            (np.savez_compressed if compressed else np.savez)(fh, **arrays)


def _meta_array(meta: dict) -> np.ndarray:
    return np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)


def write_snapshot(directory: Path, index: int, time_s: float, arrays: dict[str, np.ndarray]) -> Path:
    path = directory / f"fields_{index:06d}.npz"
    _write_npz(path, dict(arrays, time=np.array(time_s)), compressed=True)
    return path


def load_snapshots(directory: Path, count: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(times, name -> (T, ny, nx)) of the snapshots 0..count-1 of a result folder."""
    times, stacks = [], {}
    for k in range(count):
        with np.load(directory / f"fields_{k:06d}.npz") as z:
            times.append(float(z["time"]))
            for name in z.files:
                if name != "time":
                    stacks.setdefault(name, []).append(z[name])
    return np.array(times), {k: np.stack(v) for k, v in stacks.items()}


def write_checkpoint(path: Path, solver, meta: dict, state=None) -> None:
    """Every array of the solver state (float64), its time and step count, and ``meta``
    (the run's monitor series and records), atomically. ``state`` defaults to ``solver.state``."""
    st = solver.state if state is None else state
    data = {f.name: getattr(st, f.name) for f in dc_fields(st) if isinstance(getattr(st, f.name), np.ndarray)}
    data["time"] = np.array(st.time)
    data["steps"] = np.array(st.steps)
    data["meta"] = _meta_array(dict(meta, version=CHECKPOINT_VERSION))
    _write_npz(path, data, compressed=False)


def read_checkpoint(path: Path, solver) -> dict:
    """Restore the solver state from ``path``; returns the meta record."""
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(bytes(arrays.pop("meta")).decode())
    st = solver.state
    for f in dc_fields(st):
        if f.name in ("time", "steps"):
            continue
        if f.name == "theta" and "theta" not in arrays:
            # a checkpoint written before the granular temperature was a field: Theta = 0
            st.theta = np.zeros(st.phi.shape)
            continue
        if f.name == "shear_rate_pressure" and f.name not in arrays:
            # written before the relaxed shear rate: the pressure's shear rate is the shear rate
            st.shear_rate_pressure = arrays["shear_rate"].copy()
            continue
        a = arrays[f.name]
        if a.shape != st.phi.shape:
            raise ContinuumRunError(f"checkpoint {path}: mesh {a.shape} differs from this case's {st.phi.shape} "
                                    "(cell_size_over_radius or drum radius changed); remove it or resume the same case")
        setattr(st, f.name, a.copy())
    st.time = float(arrays["time"])
    st.steps = int(arrays["steps"])
    solver.refresh()
    return meta


# ---------------------------------------------------------------------- guard
def _stiffness_hint(s: ContinuumSettings) -> str:
    if s.solid_pressure_coupling == "implicit" and s.e_r_pa > 1e3:
        return (f"likely cause: e_r_pa = {s.e_r_pa:g} Pa is too stiff for the linearised implicit solid pressure "
                "(its convex eq 11 overshoots); use solid_pressure_coupling = 'explicit' with it, or a smaller "
                "e_r_pa (default 0.05), or a smaller courant")
    if s.pressure_model == "eq11_shear" and s.dilatancy_phi_c is not None and s.dilatancy_phi_c < 0.58:
        return (f"likely cause: dilatancy_phi_c = {s.dilatancy_phi_c:g} lies at or below the packing of a bed at "
                "rest, where the floored gap makes the shear-induced pressure explode (leave it at its default, "
                "phi_max_eq11), or the Courant number is too high")
    return ("likely cause: the solid pressure (e_r_pa, eq11 exponents) is too stiff for the time step, or the "
            "Courant number is too high; try a smaller e_r_pa or courant")


def guard(setup: Setup, dt: float, mass0: float) -> str | None:
    """None if the state after a step is sound, else the reason to stop with its likely cause."""
    solver, s = setup.solver, setup.settings
    st = solver.state
    t = st.time
    if not math.isfinite(dt) or dt < GUARD_DT_MIN:
        return f"the time step collapsed to {dt:.3g} s at t = {t:.6g} s; " + _stiffness_hint(s)
    for name in ("phi", "us", "vs", "uf", "vf", "p"):
        if not np.all(np.isfinite(getattr(st, name))):
            return f"NaN or infinity in {name} at t = {t:.6g} s (step {st.steps}); " + _stiffness_hint(s)
    speed = solver.max_solid_speed(GUARD_PHI_MIN)
    if speed > setup.speed_limit:
        return (f"solid speed {speed:.3g} m/s above the bound {setup.speed_limit:.3g} m/s "
                f"({s.guard_speed_factor:g} x (omega R + sqrt(4 g R))) at t = {t:.6g} s; " + _stiffness_hint(s))
    drift = abs(st.solid_volume(solver.grid) / mass0 - 1.0)
    if drift > s.guard_mass_drift:
        return (f"solid mass drifted by {drift:.3g} (relative; limit {s.guard_mass_drift:g}) at t = {t:.6g} s; likely "
                "cause: the bounded advection clipped fluxes (phi at 0 or phi_max in cut cells) or a state out of "
                "bounds; try a smaller courant or a finer mesh")
    return None


# ---------------------------------------------------------------------- steady state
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


# ---------------------------------------------------------------------- runner
def run_continuum(case, log, settings: ContinuumSettings | None = None) -> ModelResult:
    """Run the continuum model on a case (module docstring)."""
    s = settings if settings is not None else settings_of(case)
    if s.threads is not None:
        import numba

        numba.set_num_threads(min(s.threads, numba.config.NUMBA_NUM_THREADS))
    out = Path(case.output.directory)
    sdir = out / "snapshots"
    sdir.mkdir(parents=True, exist_ok=True)
    ckpt = out / "checkpoints" / "checkpoint.npz"
    setup = build_solver(case, s)
    solver, grid = setup.solver, setup.grid
    R = case.drum.radius_m
    log.info(f"continuum: mesh l/R = {grid.h / R:.4g} (1/{R / grid.h:.4g}; h = {1e3 * grid.h:.3g} mm), "
             f"{grid.nx} x {grid.ny} cells, {grid.n_active} active"
             + ("" if abs(s.cell_size_over_radius * 37.5 - 1) < 1e-9 else
                "  [NOT 001's converged mesh l/R = 1/37.5]"))
    log.info(f"continuum: closures drag {s.drag}, solid stress {s.solid_stress} ({s.pressure_model}), "
             f"frictional {s.frictional}, wall {s.wall}; wall at omega = {setup.omega:.4g} rad/s")

    meta: dict[str, Any]
    if s.resume and ckpt.exists():
        meta = read_checkpoint(ckpt, solver)
        log.info(f"continuum: resumed from {ckpt} at t = {solver.state.time:.6g} s (step {solver.state.steps})")
    else:
        if s.resume:
            log.info(f"continuum: no checkpoint at {ckpt}; starting afresh")
        y_exact, y_s, fill_real = snapped_surface_height(grid, case.operation.fill)
        initial_bed(solver, case, s.initial_motion)
        filled = grid.active & (solver.state.phi > 0)
        phi_bulk = float(np.sum(solver.state.phi[filled] * grid.volume[filled]) / np.sum(grid.volume[filled]))
        log.info(f"continuum: bed at rest ({s.initial_motion}), surface at y = {1e3 * y_s:.3g} mm (exact segment "
                 f"{1e3 * y_exact:.3g} mm), fill {case.operation.fill:g} -> realised {fill_real:.4f}; mean solid "
                 f"fraction {phi_bulk:.4f} (case packing {case.material.packing_fraction:g})")
        meta = {"mass0": solver.state.solid_volume(grid), "phi_bulk": phi_bulk, "fill_realised": fill_real,
                "surface_height_m": y_s, "n_out": 0, "times": [], "angles": [], "energies": [],
                "steady_from_s": None, "steady_detected_s": None, "wall_s": 0.0, "dt_sum": 0.0, "run_steps": 0}
    mass0 = float(meta["mass0"])
    out_dt = s.output_interval_s
    threshold = 0.5 * float(meta["phi_bulk"])

    def t_stop() -> float:
        if s.stop_at_steady and meta["steady_detected_s"] is not None:
            return min(s.duration_s, meta["steady_detected_s"] + s.steady_settle_s)
        return s.duration_s

    def output_time(k: int) -> float:
        return min(k * out_dt, s.duration_s)

    def do_output() -> None:
        # everything is computed first and meta updated last, so an interrupt leaves it consistent
        st = solver.state
        solver.refresh()
        arrays = snapshot_arrays(solver)
        k = meta["n_out"]
        write_snapshot(sdir, k, st.time, arrays)
        ang, _ = surface_line(grid, st.phi, threshold)
        times = meta["times"] + [float(st.time)]
        angles = meta["angles"] + [ang]
        energies = meta["energies"] + [kinetic_energy(solver)]
        start = meta["steady_from_s"]
        if start is None:
            start = steady_window_start(times, angles, energies, s.steady_window_s, s.steady_angle_tol_deg,
                                        s.steady_ke_tol)
            if start is not None:
                meta["steady_detected_s"] = float(st.time)
                log.info(f"continuum: steady from t = {start:.4g} s (detected at {st.time:.4g} s; surface angle "
                         f"{ang:.2f} deg)")
        meta.update(times=times, angles=angles, energies=energies, n_out=k + 1, steady_from_s=start)

    def save_checkpoint(state=None) -> None:
        write_checkpoint(ckpt, solver, meta, state)

    eps = 1e-9 * out_dt
    if meta["n_out"] == 0:
        do_output()
        save_checkpoint()
    ck_dt = s.checkpoint_interval_s
    next_ck = (math.floor(solver.state.time / ck_dt + 1e-9) + 1) * ck_dt

    def finished() -> bool:
        return solver.state.time >= t_stop() - eps and meta["times"][-1] >= solver.state.time - eps

    wall0 = time.perf_counter()
    step0 = solver.state.steps
    wall_before = float(meta["wall_s"])
    prev = None
    in_step = False
    try:
        with simulated_time_progress(s.progress, "continuum") as bar:
            task = bar.add_task("continuum", total=s.duration_s, completed=solver.state.time, rate="")
            last_update = 0.0
            while not finished():
                target = output_time(meta["n_out"])
                if solver.state.time >= target - eps:  # an output due (also right after a resume)
                    do_output()
                    continue
                solver.refresh()
                dt = solver.time_step()
                left = target - solver.state.time
                if dt >= left * (1 - 1e-12):
                    dt = left
                prev = solver.state.copy()
                in_step = True
                used = solver.step(dt, refreshed=True) if math.isfinite(dt) and dt >= GUARD_DT_MIN else dt
                in_step = False
                reason = guard(setup, used, mass0)
                if reason is not None:
                    log.info(f"continuum: STOPPED: {reason}; the last good checkpoint {ckpt} is kept")
                    raise ContinuumRunError(reason + f" (the last good checkpoint {ckpt} is kept)")
                meta["dt_sum"] += used
                meta["run_steps"] += 1
                if solver.state.time >= target - eps:
                    do_output()
                if solver.state.time >= next_ck - eps and not finished():
                    meta["wall_s"] = wall_before + time.perf_counter() - wall0
                    save_checkpoint()
                    next_ck = (math.floor(solver.state.time / ck_dt + 1e-9) + 1) * ck_dt
                now = time.perf_counter()
                if now - last_update > 0.25 or finished():
                    last_update = now
                    el = now - wall0
                    rate = (solver.state.steps - step0) / el if el > 0 else 0.0
                    bar.update(task, completed=min(solver.state.time, s.duration_s), rate=f"{rate:.3g} steps/s")
    except KeyboardInterrupt:
        meta["wall_s"] = wall_before + time.perf_counter() - wall0
        if in_step and prev is not None:
            save_checkpoint(prev)  # interrupted inside a step: the state before it is consistent
        else:
            save_checkpoint()
        log.info(f"continuum: interrupted at t = {solver.state.time:.6g} s; checkpoint written to {ckpt}")
        raise
    wall = time.perf_counter() - wall0
    meta["wall_s"] = wall_before + wall
    save_checkpoint()
    n_steps = solver.state.steps - step0
    log.info(f"continuum: {n_steps} steps in {wall:.3g} s ({n_steps / wall if wall > 0 else 0:.3g} steps/s) to "
             f"t = {solver.state.time:.6g} s")
    return _result(case, setup, meta, sdir, log)


# ---------------------------------------------------------------------- result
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


def _result(case, setup: Setup, meta: dict, sdir: Path, log) -> ModelResult:
    import xarray as xr

    from drumflow.core import numbers

    s, solver, grid = setup.settings, setup.solver, setup.grid
    R = case.drum.radius_m
    omega = setup.omega
    g = setup.gravity
    st = solver.state
    times, stacks = load_snapshots(sdir, int(meta["n_out"]))
    steady_from = meta["steady_from_s"]
    avg_from = steady_from if steady_from is not None else 0.5 * float(times[-1])
    sel = times >= avg_from - 1e-9 * s.output_interval_s
    if sel.sum() == 0:
        sel[-1] = True
    x, y = grid.xc, grid.yc
    coords = {"time": ("time", times, {"units": "s", "long_name": "simulated time"}),
              "x": ("x", x, {"units": "m", "long_name": "cell centre x (drum axis at the origin)"}),
              "y": ("y", y, {"units": "m", "long_name": "cell centre y (gravity along -y)"})}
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
    ds = xr.Dataset(data, coords=coords,
                    attrs={"model": "continuum", "cell_size_m": grid.h, "cell_size_over_radius": grid.h / R,
                           "cells_active": int(grid.n_active), "average_from_s": float(avg_from),
                           "steady_state_reached": int(steady_from is not None),
                           "closures": f"drag={s.drag}, solid_stress={s.solid_stress}, "
                                       f"pressure_model={s.pressure_model}, frictional={s.frictional}, wall={s.wall}"})
    import importlib.util

    if importlib.util.find_spec("netCDF4") is not None:
        for name in ds.data_vars:
            ds[name].encoding.update({"zlib": True, "complevel": 4})

    # what drumflow.measure measures: the averaged snapshots, under its variable names
    meas_vars = {"phi_s": "phi_s", "velocity_x": "u_s", "velocity_y": "v_s",
                 "fluid_pressure_excess": "p_f_excess", "granular_temperature": "granular_temperature"}
    # cells below GUARD_PHI_MIN go without velocity: dilute cells' velocities are unreliable
    # (docs/models.md, solver "Known limitations") and would dominate surface-speed maxima
    dilute = stacks["phi_s"][sel] < GUARD_PHI_MIN
    mvars = {}
    for k, src in meas_vars.items():
        if src in stacks:
            a = stacks[src][sel].astype(float)
            if k.startswith("velocity"):
                a = np.where(dilute, np.nan, a)
            mvars[k] = (("time", "y", "x"), a)
    measurable = xr.Dataset(mvars, coords={"time": times[sel], "x": x, "y": y})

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
        "wall_time_per_simulated_s": float(meta["wall_s"]) / sim if sim > 0 else 0.0,
        "solid_mass_drift_relative": float(drift),
        "fill_realised": float(meta["fill_realised"]),
        "solid_fraction_bulk_initial": float(meta["phi_bulk"]),
        "steady_state_reached": steady_from is not None,
        "averaged_from_s": float(avg_from),
        "stopped_at_steady": bool(s.stop_at_steady and meta["steady_detected_s"] is not None
                                  and sim < s.duration_s - 1e-9),
    }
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
        figures["solid_fraction"] = lambda p, dpi: _field_figure(p, dpi, np.where(grid.active, phi_m, np.nan),
                                                                 "solid fraction phi_s [-]", "viridis", **fig_args)
        figures["speed"] = lambda p, dpi: _field_figure(p, dpi, speed, "solid speed |u_s| [m/s]", "magma", **fig_args)
        figures["velocity_profile"] = lambda p, dpi: _profile_figure(p, dpi, prof, omega, ang)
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


def _field_figure(path, dpi, field, label, cmap, *, x, y, phi, upar, R, threshold, angle, avg_from):
    from drumflow.report.figures import new_figure, save_figure

    fig = new_figure(6.0, 5.2)
    ax = fig.add_subplot(1, 1, 1)
    mesh = ax.pcolormesh(1e3 * x, 1e3 * y, field, cmap=cmap, shading="nearest")
    fig.colorbar(mesh, ax=ax, label=label)
    X, Y = np.meshgrid(1e3 * x, 1e3 * y)
    ph = np.ma.masked_invalid(phi)
    if ph.max() > threshold > ph.min():
        ax.contour(X, Y, ph, levels=[threshold], colors="white", linewidths=1.5)
    up = np.nan_to_num(upar, nan=np.nan)
    if np.isfinite(up).any() and np.nanmax(up) > 0 > np.nanmin(up):
        ax.contour(X, Y, np.ma.masked_invalid(up), levels=[0.0], colors="red", linewidths=1.2, linestyles="--")
    t = np.linspace(0, 2 * math.pi, 361)
    ax.plot(1e3 * R * np.cos(t), 1e3 * R * np.sin(t), color="0.3", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"continuum, mean over t >= {avg_from:.3g} s; surface angle {angle:.1f} deg")
    save_figure(fig, path, dpi)


def _profile_figure(path, dpi, prof, omega, angle):
    from drumflow.report.figures import new_figure, save_figure

    depth, ut, ph, s0 = prof
    fig = new_figure(5.5, 4.5)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(ut, 1e3 * depth, "o-", ms=2, label="solids (time mean)")
    rigid = omega * (depth - s0)
    ax.plot(rigid, 1e3 * depth, "--", color="0.4", label="rigid rotation")
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("velocity along the surface [m/s]")
    ax.set_ylabel("depth below the free surface [mm]")
    ax.set_title(f"profile normal to the surface ({angle:.1f} deg) through the centre")
    ax.legend()
    save_figure(fig, path, dpi)
