"""The ``continuum`` model as a stepping model of :class:`drumflow.run.simulation.Simulation`.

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

import math
from dataclasses import fields as dc_fields

import numpy as np

from drumflow.case.continuum import ContinuumSettings
from drumflow.core.surface import column_crossings, mid_chord_line
from drumflow.models.continuum.setup import ContinuumRunError, Setup, build_solver
from drumflow.models.continuum.segregation import initial_species_fraction
from drumflow.models.continuum.solver import GUARDS

#: solid fraction below which a cell counts as empty for the guard's speed check
GUARD_PHI_MIN = 0.01
#: smallest time step the guard accepts [s]
GUARD_DT_MIN = 1e-12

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
    "solid_fraction_a": ("1", "solid volume fraction of the mixture's first species"),
    "solid_fraction_b": ("1", "solid volume fraction of the mixture's second species"),
    "u_ab": ("m s-1", "two-fluid mixture: velocity of the first species relative to the second, x component"),
    "v_ab": ("m s-1", "two-fluid mixture: velocity of the first species relative to the second, y component"),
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
    ``phi = threshold`` crossing of every column whose crossing has an active cell above it
    (:func:`~drumflow.core.surface.column_crossings`), over the inner 60 % of the chord
    (:func:`~drumflow.core.surface.mid_chord_line`); (nan, nan) when fewer than 3 columns qualify."""
    xs, ys = column_crossings(grid.xc, grid.yc, grid.h, phi, threshold, grid.active)
    slope, intercept = mid_chord_line(xs, ys)
    if not math.isfinite(slope):
        return math.nan, math.nan
    return math.degrees(math.atan(slope)), intercept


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
    if solver.species is not None:
        out["solid_fraction_a"] = st.phi_a
        out["solid_fraction_b"] = st.phi - st.phi_a
        out.update(solver.species.output_fields(st, g))
    res = {}
    for k, v in out.items():
        v = np.asarray(v, dtype=float)
        # beyond float32's range (e.g. the inertial number of a cell without pressure) -> NaN
        ok = act & np.isfinite(v) & (np.abs(v) < 3.0e38)
        res[k] = np.where(ok, v, np.nan).astype(np.float32)
    return res


# ---------------------------------------------------------------------- guard
def _stiffness_hint(s: ContinuumSettings) -> str:
    if s.numerics.solid_pressure_coupling == "implicit" and s.e_r_pa > 1e3:
        return (f"likely cause: e_r_pa = {s.e_r_pa:g} Pa is too stiff for the linearised implicit solid pressure "
                "(its convex eq 11 overshoots); use numerics.solid_pressure_coupling = 'explicit' with it, or a smaller "
                "e_r_pa (default 0.05), or a smaller numerics.courant")
    if s.pressure_model == "eq11_shear" and s.dilatancy_phi_c is not None and s.dilatancy_phi_c < 0.58:
        return (f"likely cause: dilatancy_phi_c = {s.dilatancy_phi_c:g} lies at or below the packing of a bed at "
                "rest, where the floored gap makes the shear-induced pressure explode (leave it at its default, "
                "phi_max_eq11), or the Courant number is too high")
    return ("likely cause: the solid pressure (e_r_pa, eq11 exponents) is too stiff for the time step, or the "
            "Courant number is too high; try a smaller e_r_pa or numerics.courant")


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
                "bounds; try a smaller numerics.courant or a finer mesh")
    return None


# ---------------------------------------------------------------------- checkpoint state
def checkpoint_arrays(state) -> dict[str, np.ndarray]:
    """Every array of the solver state (float64), its time and step count."""
    data = {f.name: getattr(state, f.name) for f in dc_fields(state) if isinstance(getattr(state, f.name), np.ndarray)}
    data["time"] = np.array(state.time)
    data["steps"] = np.array(state.steps)
    return data


def restore_state(solver, arrays: dict[str, np.ndarray], source: str) -> None:
    """Set the solver state from checkpoint ``arrays`` (read from ``source``)."""
    st = solver.state
    for f in dc_fields(st):
        if f.name in ("time", "steps"):
            continue
        if f.name == "theta" and "theta" not in arrays:
            # a checkpoint written before the granular temperature was a field: Theta = 0
            st.theta = np.zeros(st.phi.shape)
            continue
        if f.name in ("phi_a", "w_ax", "w_ay") and f.name not in arrays:
            # written before mixtures (or before the two-fluid mixture): no species, no relative velocity
            setattr(st, f.name, np.zeros(st.phi.shape))
            continue
        if f.name == "shear_rate_pressure" and f.name not in arrays:
            # written before the relaxed shear rate: the pressure's shear rate is the shear rate
            st.shear_rate_pressure = arrays["shear_rate"].copy()
            continue
        a = arrays[f.name]
        if a.shape != st.phi.shape:
            raise ContinuumRunError(f"checkpoint {source}: mesh {a.shape} differs from this case's {st.phi.shape} "
                                    "(cell_size_over_radius or drum radius changed); remove it or resume the same case")
        setattr(st, f.name, a.copy())
    st.time = float(arrays["time"])
    st.steps = int(arrays["steps"])
    solver.refresh()


# ---------------------------------------------------------------------- the stepping model
class ContinuumModel:
    """The continuum model of a case: its solver state and how to advance it (the protocol of
    :class:`drumflow.run.simulation.SteppingModel`). ``records`` is the run's record (series of the
    outputs, counters), shared with the loop and saved with every checkpoint."""

    label = "continuum"
    snapshot_kind = "fields"
    stop_error = ContinuumRunError

    def __init__(self, case, settings: ContinuumSettings | None = None, log=None):
        self.case = case
        self.settings = s = settings if settings is not None else settings_of(case)
        self.setup = build_solver(case, s)
        self.solver, self.grid = self.setup.solver, self.setup.grid
        self.records: dict = {}
        self.stop_time_s = s.duration_s
        self._last_dt = math.nan
        if log is not None:
            self._log_setup(log)

    def _log_setup(self, log) -> None:
        s, grid, R = self.settings, self.grid, self.case.drum.radius_m
        log.info(f"continuum: mesh l/R = {grid.h / R:.4g} (1/{R / grid.h:.4g}; h = {1e3 * grid.h:.3g} mm), "
                 f"{grid.nx} x {grid.ny} cells, {grid.n_active} active"
                 + ("" if abs(s.cell_size_over_radius * 37.5 - 1) < 1e-9 else
                    "  [NOT 001's converged mesh l/R = 1/37.5]"))
        log.info(f"continuum: closures drag {s.drag}, solid stress {s.solid_stress} ({s.pressure_model}), "
                 f"frictional {s.frictional}, wall {s.wall}; wall at omega = {self.setup.omega:.4g} rad/s")

    # -------------------------------------------------------------- start
    def start_fresh(self, log) -> dict:
        """The bed at rest (or turning rigidly) at the case's fill; returns the initial records."""
        s, solver, grid, case = self.settings, self.solver, self.grid, self.case
        y_exact, y_s, fill_real = snapped_surface_height(grid, case.operation.fill)
        initial_bed(solver, case, s.initial_motion)
        if getattr(case, "mixture", None) is not None:
            first = case.mixture.species[0]
            solver.state.phi_a = initial_species_fraction(grid, solver.state.phi, first.volume_fraction,
                                                          case.mixture.initial_state)
            log.info(f"continuum: mixture {first.name} {1e3 * first.particle_diameter_m:.3g} mm / "
                     f"{case.mixture.species[1].name} {1e3 * case.mixture.species[1].particle_diameter_m:.3g} mm, "
                     f"{case.mixture.initial_state}; {solver.species.closure.describe()}")
        filled = grid.active & (solver.state.phi > 0)
        phi_bulk = float(np.sum(solver.state.phi[filled] * grid.volume[filled]) / np.sum(grid.volume[filled]))
        log.info(f"continuum: bed at rest ({s.initial_motion}), surface at y = {1e3 * y_s:.3g} mm (exact segment "
                 f"{1e3 * y_exact:.3g} mm), fill {case.operation.fill:g} -> realised {fill_real:.4f}; mean solid "
                 f"fraction {phi_bulk:.4f} (case packing {case.material.packing_fraction:g})")
        self.records = {"mass0": solver.state.solid_volume(grid), "phi_bulk": phi_bulk, "fill_realised": fill_real,
                        "surface_height_m": y_s, "n_out": 0, "times": [], "angles": [], "energies": [],
                        "steady_from_s": None, "steady_detected_s": None, "wall_s": 0.0, "dt_sum": 0.0,
                        "run_steps": 0, "guards": dict.fromkeys(GUARDS, 0), "guards_at_outputs": []}
        return self.records

    def resume(self, arrays: dict, records: dict, source: str) -> dict:
        restore_state(self.solver, arrays, source)
        self.records = records
        return records

    # -------------------------------------------------------------- the protocol
    @property
    def time(self) -> float:
        return self.solver.state.time

    @property
    def steps(self) -> int:
        return self.solver.state.steps

    def schedules(self) -> dict:
        """The outputs' and checkpoints' intervals: simulated time; outputs land on their instants."""
        s = self.settings
        return {"snapshots": ("time", s.output_interval_s, "n_out"), "checkpoints": ("time", s.checkpoint_interval_s),
                "stop_time_s": s.duration_s}

    def advance(self, until_time_s: float, until_step: int) -> None:
        """One step, shortened to land on ``until_time_s`` when it would pass it."""
        solver = self.solver
        # the guards count what the steps do: counts of diagnostic refreshes since the last step
        # (a snapshot's, a resume's) are dropped, so that a resumed run counts what the whole one does
        solver.take_guard_counts()
        solver.refresh()
        dt = solver.time_step()
        left = until_time_s - solver.state.time
        if dt >= left * (1 - 1e-12):
            dt = left
        used = solver.step(dt, refreshed=True) if math.isfinite(dt) and dt >= GUARD_DT_MIN else dt
        self._last_dt = used
        self.records["dt_sum"] += used
        self.records["run_steps"] += 1
        self.records["pressure_solves"] = self.records.get("pressure_solves", 0) + solver.last_pressure_solves
        totals = self.records.setdefault("guards", dict.fromkeys(GUARDS, 0))
        for name, count in solver.take_guard_counts().items():
            totals[name] = totals.get(name, 0) + count

    def check(self) -> str | None:
        return guard(self.setup, self._last_dt, float(self.records["mass0"]))

    def stop_time(self) -> float:
        s, records = self.settings, self.records
        if s.stop_at_steady and records["steady_detected_s"] is not None:
            return min(s.duration_s, records["steady_detected_s"] + s.steady_settle_s)
        return s.duration_s

    def done(self) -> bool:
        eps = 1e-9 * self.settings.output_interval_s
        t = self.solver.state.time
        times = self.records["times"]
        return bool(times) and t >= self.stop_time() - eps and times[-1] >= t - eps

    def checkpoint_arrays(self) -> dict[str, np.ndarray]:
        return checkpoint_arrays(self.solver.state)

    def snapshot(self) -> tuple[float, dict[str, np.ndarray]]:
        """(time, the output variables now); the guards' counts so far are recorded with the time."""
        self.solver.refresh()
        t = float(self.solver.state.time)
        self.records.setdefault("guards_at_outputs", []).append(
            [t, dict(self.records.get("guards", dict.fromkeys(GUARDS, 0)))])
        return t, snapshot_arrays(self.solver)

    def monitors(self) -> dict[str, float]:
        """What the steady-state test watches: the mid-chord surface angle [deg] and the solids' kinetic
        energy per unit depth [J/m] (``records`` series ``angles`` and ``energies``)."""
        ang, _ = surface_line(self.grid, self.solver.state.phi, 0.5 * float(self.records["phi_bulk"]))
        return {"angles": ang, "energies": kinetic_energy(self.solver)}

    def rate_text(self, steps: int, wall_s: float) -> str:
        return f"{steps / wall_s if wall_s > 0 else 0.0:.3g} steps/s"

    def finish_log(self, log, steps: int, wall_s: float) -> None:
        log.info(f"continuum: {steps} steps in {wall_s:.3g} s ({self.rate_text(steps, wall_s)}) to "
                 f"t = {self.time:.6g} s")
