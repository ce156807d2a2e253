"""The ``dem`` model runner: ``run_dem(case, log) -> ModelResult``.

Steps: settings (``case.model.dem`` when the schema has it, else :class:`DemSettings` defaults) ->
contact parameters and time step -> fill, settle, tag (or resume from the last checkpoint) -> the
time loop with snapshots, checkpoints, a guard and a progress bar -> metrics from the snapshots.

Files, under the result folder (``case.output.directory``):
``particles/snapshot_NNNNNN.npz`` (compressed; position, velocity, angular_velocity, radius, tag,
ids, time; rows in id order), ``particles/particles_NNNNNN.vtp`` + ``particles/particles.pvd`` (via
:mod:`drumflow.run.vtk`), ``checkpoints/checkpoint.npz`` (everything needed to continue
bit-identically), all written atomically.

Wall material (the one mixing rule): the walls are made of the particle material -- same E and nu,
restitution = material.restitution_coefficient, rolling friction = material.rolling_friction --
except where ``wall_restitution`` / ``wall_rolling_friction`` are given; the wall's sliding friction is
always ``material.wall_friction``.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from drumflow.run.progress import simulated_time_progress
from drumflow.core.result import ModelResult, RunStopped
from drumflow.models.dem.contact.damping import linear_contact_time, linear_damping_ratio, rayleigh_time
from drumflow.models.dem.contact.parameters import normal_code, pack_parameters, rolling_code, tangential_code
from drumflow.models.dem.engine import Engine, EngineConfig, EngineDiverged
from drumflow.models.dem.fill import FillError, fill_volume, particle_diameters, place_in_lower_drum, settle, tag_particles
from drumflow.case.dem import DemSettings
from drumflow.models.dem.state import ParticleState
from drumflow.models.dem.walls import END_WALL_MODES
from drumflow.models.dem.walls.motion import rock_frequency_hz

#: a user time step above this fraction of the Rayleigh / contact time is warned about
SAFE_TIME_STEP_FRACTION = 0.3
#: the guard's overlap limit, as a fraction of the smaller radius
MAX_OVERLAP_RATIO = 0.05


class DemRunError(RunStopped):
    """The run was stopped by the guard; the message names the likely cause."""


def settings_of(case) -> DemSettings:
    """``case.model.dem`` when present, else the defaults."""
    s = getattr(case.model, "dem", None)
    return s if isinstance(s, DemSettings) else DemSettings()


@dataclass
class Setup:
    config: EngineConfig
    time_step_s: float
    reference_time_s: float  # Rayleigh time (hertz) or contact time (linear)
    reference_name: str
    linear_stiffness_n_m: float


def build_setup(case, s: DemSettings, log=None, omega: float | None = None) -> Setup:
    """Contact parameters, time step and the engine configuration of a case."""
    mat = case.material
    d = mat.particle_diameter_m
    rho = mat.particle_density_kg_m3
    g = case.operation.gravity_m_s2
    m_ref = rho * math.pi / 6.0 * d**3
    k1 = s.normal_force_coefficient_k1 * m_ref * g / d  # 003 Table 2: K1 in units of m g / d
    common = dict(youngs_modulus_pa=mat.youngs_modulus_pa, poisson_ratio=mat.poisson_ratio,
                  linear_stiffness_n_m=k1, tangential_stiffness_ratio=s.tangential_normal_stiffness_ratio)
    pp = pack_parameters(restitution=mat.restitution_coefficient, friction=mat.sliding_friction,
                         rolling_friction=mat.rolling_friction, **common)
    e_w = s.wall_restitution if s.wall_restitution is not None else mat.restitution_coefficient
    mur_w = s.wall_rolling_friction if s.wall_rolling_friction is not None else mat.rolling_friction
    pw = pack_parameters(restitution=e_w, friction=mat.wall_friction, rolling_friction=mur_w, wall=True, **common)
    d_min = d * (1.0 - 2 * s.size_distribution.relative_std if s.size_distribution.kind == "normal" else 1.0)
    if s.normal_law == "hertz":
        t_ref = rayleigh_time(0.5 * d_min, rho, mat.youngs_modulus_pa / (2 * (1 + mat.poisson_ratio)), mat.poisson_ratio)
        name = "Rayleigh time"
    else:
        m_min = rho * math.pi / 6.0 * d_min**3
        t_ref = linear_contact_time(k1, 0.5 * m_min, linear_damping_ratio(mat.restitution_coefficient))
        name = "linear contact time"
    dt = s.time_step_fraction * t_ref
    if s.time_step_s is not None:
        dt = s.time_step_s
        if dt > SAFE_TIME_STEP_FRACTION * t_ref and log is not None:
            log.info(f"WARNING: model.dem.time_step_s = {dt:g} s is {dt / t_ref:.2f} of the {name} "
                     f"({t_ref:.3g} s), above the safe {SAFE_TIME_STEP_FRACTION}")
    omega = case.operation.omega_rad_s if omega is None else omega
    s.lifters.check_drum(case.drum.radius_m)
    skin = s.neighbour_skin_m if s.neighbour_skin_m is not None else 0.5 * d
    cfg = EngineConfig(
        normal_code=normal_code(s.normal_law, s.latching_spring), tangential_code=tangential_code(s.tangential_law),
        rolling_code=rolling_code(s.rolling_law), end_mode=END_WALL_MODES[case.drum.end_walls], params_pp=pp,
        params_pw=pw, drum_radius_m=case.drum.radius_m, drum_length_m=case.drum.length_m, omega_rad_s=omega,
        dt_s=dt, skin_m=skin, gravity=(0.0, -g, 0.0), rocking_amplitude_rad=math.radians(s.rocking_amplitude_deg),
        rocking_frequency_hz=rock_frequency_hz(omega, s.rocking_cycles_per_revolution),
        sort_particles=s.sort_particles, threads=s.threads, lifter_count=s.lifters.count,
        lifter_height_m=s.lifters.height_m, lifter_thickness_m=s.lifters.thickness_m)
    return Setup(cfg, dt, t_ref, name, k1)


def initial_state(case, s: DemSettings) -> ParticleState:
    """Sizes and non-overlapping positions in the lower drum (see :mod:`.fill`)."""
    rng = np.random.default_rng(s.random_seed)
    mat = case.material
    if s.particle_count is not None:
        diam = particle_diameters(s.size_distribution, mat.particle_diameter_m, rng, count=s.particle_count)
    elif s.fill_mass_kg is not None:
        diam = particle_diameters(s.size_distribution, mat.particle_diameter_m, rng,
                                  total_volume=s.fill_mass_kg / mat.particle_density_kg_m3)
    else:
        vol = fill_volume(case.operation.fill, case.drum.radius_m, case.drum.length_m, mat.packing_fraction)
        diam = particle_diameters(s.size_distribution, mat.particle_diameter_m, rng, total_volume=vol)
    lift = s.lifters
    pos = place_in_lower_drum(diam, case.drum.radius_m, case.drum.length_m, rng,
                              periodic=case.drum.end_walls == "periodic",
                              lifters=(lift.count, lift.height_m, lift.thickness_m) if lift.count else None)
    vel = rng.normal(0.0, 0.01 * math.sqrt(case.operation.gravity_m_s2 * mat.particle_diameter_m), pos.shape)
    return ParticleState.from_spheres(pos, 0.5 * diam, mat.particle_density_kg_m3, velocity=vel)


def filled_engine(case, s: DemSettings, log) -> tuple[Engine, Setup, dict]:
    """Fill, settle with the drum at rest, tag, and set the drum turning."""
    setup = build_setup(case, s, log)
    state = initial_state(case, s)
    log.info(f"dem: {state.n} particles, time step {setup.time_step_s:.3g} s = "
             f"{setup.time_step_s / setup.reference_time_s:.3f} of the {setup.reference_name} "
             f"({setup.reference_time_s:.3g} s)")
    rest = build_setup(case, s, omega=0.0).config
    rest.rocking_amplitude_rad = 0.0
    eng = Engine(rest, state)
    try:
        settled, t_settle = settle(eng, s.settle_kinetic_energy_ratio, s.settle_max_time_s,
                                   case.material.particle_diameter_m, case.operation.gravity_m_s2)
    except EngineDiverged as exc:
        reason = f"{exc} while settling the charge: " + _hint(setup)
        log.info(f"dem: STOPPED: {reason}")
        raise DemRunError(reason + " (stopped before the first checkpoint)") from None
    if not settled:
        log.info(f"WARNING: dem: not settled after {t_settle:.3g} s (kinetic energy "
                 f"{eng.kinetic_energy():.3g} J); continuing")
    else:
        log.info(f"dem: settled in {t_settle:.3g} s of simulated time")
    st = eng.state
    st.tag[:] = tag_particles(st.position, 2 * st.radius, s.tagging, case.drum.length_m)
    st.velocity[:] = 0.0
    st.angular_velocity[:] = 0.0
    # the drum starts turning at t = 0: a new engine, same particles and contact lists
    eng.config = setup.config
    eng.geom = setup.config.geometry_vector()
    eng.time = 0.0
    eng.step = 0
    eng.torque_log = []
    eng._forces(dt_hist=0.0)
    return eng, setup, {"settled": settled, "settle_time_s": t_settle}


# ---------------------------------------------------------------------- output
def _snapshot_arrays(eng: Engine) -> dict[str, np.ndarray]:
    st = eng.state
    order = np.argsort(st.ids, kind="stable")
    return dict(time=np.array(eng.time), ids=st.ids[order], position=st.position[order],
                velocity=st.velocity[order], angular_velocity=st.angular_velocity[order],
                radius=st.radius[order], tag=st.tag[order])


def write_snapshot(directory: Path, index: int, eng: Engine, vtk_entries: list | None) -> Path:
    from drumflow.core.files import atomic_path

    arrays = _snapshot_arrays(eng)
    path = directory / f"snapshot_{index:06d}.npz"
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)
    if vtk_entries is not None:
        from drumflow.core.frames import make_frame
        from drumflow.io import vtk

        frame = make_frame(float(arrays["time"]), arrays["ids"] + 1, arrays["position"], arrays["velocity"],
                           arrays["radius"], arrays["tag"].astype(np.int64) + 1, arrays["angular_velocity"])
        name = f"particles_{index:06d}.vtp"
        vtk.write_vtp(directory / name, frame)
        vtk_entries[:] = [e for e in vtk_entries if e[1] != name] + [(frame.time, name)]
        vtk.write_pvd(directory / "particles.pvd", sorted(vtk_entries))
    return path


def write_checkpoint(path: Path, eng: Engine, extra: dict) -> None:
    from drumflow.core.files import atomic_path

    data = eng.checkpoint_arrays()
    data["meta"] = np.frombuffer(json.dumps(extra).encode(), dtype=np.uint8)
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **data)


def read_checkpoint(path: Path, config: EngineConfig) -> tuple[Engine, dict]:
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(bytes(arrays.pop("meta")).decode())
    return Engine.from_checkpoint(config, arrays), meta


def load_snapshots(directory: Path):
    """The snapshots of a result folder as :class:`drumflow.core.frames.ParticleFrames`."""
    from drumflow.core.frames import ParticleFrames, make_frame

    frames = []
    for p in sorted(Path(directory).glob("snapshot_*.npz")):
        with np.load(p) as z:
            frames.append(make_frame(float(z["time"]), z["ids"] + 1, z["position"], z["velocity"], z["radius"],
                                     z["tag"].astype(np.int64) + 1, z["angular_velocity"]))
    return ParticleFrames(tuple(frames), source_kind="drumflow")


# ---------------------------------------------------------------------- guard
def _hint(setup: Setup) -> str:
    return (f"the time step ({setup.time_step_s:.3g} s = {setup.time_step_s / setup.reference_time_s:.2f} of the "
            f"{setup.reference_name}) is too large for the contact stiffness, or the stiffness (E / K1) too low")


def guard(eng: Engine, setup: Setup, case, ke_bound: float) -> str | None:
    """None if the state is sound, else the reason to stop with its likely cause."""
    st = eng.state
    hint = _hint(setup)
    if not (np.all(np.isfinite(st.position)) and np.all(np.isfinite(st.velocity))):
        return f"NaN in the particle state at t = {eng.time:.6g} s: {hint}"
    ratio = eng.max_overlap_ratio()
    if ratio > MAX_OVERLAP_RATIO:
        return (f"overlap reached {100 * ratio:.1f} % of a radius (limit {100 * MAX_OVERLAP_RATIO:.0f} %) at "
                f"t = {eng.time:.6g} s: {hint}")
    ke = eng.kinetic_energy()
    if ke > ke_bound:
        return (f"runaway kinetic energy {ke:.3g} J (bound {ke_bound:.3g} J) at t = {eng.time:.6g} s: {hint}")
    return None


# ---------------------------------------------------------------------- runner
def run_dem(case, log, settings: DemSettings | None = None) -> ModelResult:
    """Run the DEM model on a case (module docstring)."""
    s = settings if settings is not None else settings_of(case)
    if s.threads is not None:
        import numba

        numba.set_num_threads(min(s.threads, numba.config.NUMBA_NUM_THREADS))
    out = Path(case.output.directory)
    pdir = out / "particles"
    pdir.mkdir(parents=True, exist_ok=True)
    ckpt = out / "checkpoints" / "checkpoint.npz"
    setup = build_setup(case, s, log)
    info: dict[str, Any] = {}
    if s.resume and ckpt.exists():
        eng, info = read_checkpoint(ckpt, setup.config)
        log.info(f"dem: resumed from {ckpt} at t = {eng.time:.6g} s (step {eng.step})")
    else:
        if s.resume:
            log.info(f"dem: no checkpoint at {ckpt}; starting afresh")
        try:
            eng, setup, info = filled_engine(case, s, log)
        except FillError as exc:
            raise DemRunError(str(exc)) from None
    try:
        from drumflow.io import vtk as _vtk  # noqa: F401

        vtk_entries: list | None = [(float(t), n) for t, n in info.get("vtk_entries", [])]
    except ImportError:
        vtk_entries = None
        log.info("dem: drumflow.run.vtk not available: no .vtp / .pvd written")

    dt = setup.time_step_s
    # whole steps to reach duration_s (from a checkpoint: from its time, with this run's time step)
    total_steps = eng.step + max(0, int(round((s.duration_s - eng.time) / dt)))
    snap_every = max(1, int(round(s.snapshot_interval_s / dt)))
    ckpt_every = max(1, int(round(s.checkpoint_interval_s / dt)))
    m_total = float(eng.state.mass.sum())
    R = case.drum.radius_m
    omega = case.operation.omega_rad_s
    g = case.operation.gravity_m_s2
    ke_bound = 50.0 * m_total * (2.0 * g * 2.0 * R + (omega * R) ** 2)
    n = eng.state.n
    log.info(f"dem: {total_steps} steps of {dt:.3g} s to t = {total_steps * dt:.4g} s; snapshots every "
             f"{snap_every} steps, checkpoints every {ckpt_every} steps")

    def save_checkpoint():
        info["vtk_entries"] = vtk_entries or []
        write_checkpoint(ckpt, eng, info)

    if eng.step == 0:
        write_snapshot(pdir, 0, eng, vtk_entries)
        save_checkpoint()
    progress = simulated_time_progress(s.progress, "dem")
    wall0 = time.perf_counter()
    step0 = eng.step
    try:
        with progress as bar:
            task = bar.add_task("dem", total=s.duration_s, completed=eng.time, rate="")
            while eng.step < total_steps:
                nxt = min(total_steps, (eng.step // snap_every + 1) * snap_every,
                          (eng.step // ckpt_every + 1) * ckpt_every, eng.step + 2000)
                try:
                    eng.advance(nxt - eng.step)
                    reason = guard(eng, setup, case, ke_bound)
                except EngineDiverged as exc:
                    reason = f"{exc}: " + _hint(setup)
                if reason is not None:
                    log.info(f"dem: STOPPED: {reason}; the last good checkpoint {ckpt} is kept")
                    raise DemRunError(reason + f" (the last good checkpoint {ckpt} is kept)")
                if eng.step % snap_every == 0 or eng.step == total_steps:
                    write_snapshot(pdir, -(-eng.step // snap_every), eng, vtk_entries)
                if eng.step % ckpt_every == 0 or eng.step == total_steps:
                    save_checkpoint()
                elapsed = time.perf_counter() - wall0
                rate = (eng.step - step0) * n / elapsed if elapsed > 0 else 0.0
                bar.update(task, completed=eng.time, rate=f"{rate:.3g} particle-steps/s")
    except KeyboardInterrupt:
        if eng._mid_step == 0 and guard(eng, setup, case, ke_bound) is None:
            save_checkpoint()
            log.info(f"dem: interrupted at t = {eng.time:.6g} s; checkpoint written to {ckpt}")
        raise
    wall = time.perf_counter() - wall0
    rate = (eng.step - step0) * n / wall if wall > 0 else 0.0
    log.info(f"dem: {eng.step - step0} steps x {n} particles in {wall:.3g} s = {rate:.3g} particle-steps/s; "
             f"{eng.rebuilds} neighbour rebuilds")
    return _result(case, s, eng, setup, pdir, log, info)


def _result(case, s: DemSettings, eng: Engine, setup: Setup, pdir: Path, log, info: dict) -> ModelResult:
    import xarray as xr

    from drumflow.core import numbers

    metrics: dict[str, Any] = {"simulated_time_s": float(eng.time)}
    omega = case.operation.omega_rad_s
    metrics["froude"] = float(numbers.froude_number(omega, case.drum.radius_m, case.operation.gravity_m_s2))
    metrics["psi_omega"] = float(numbers.psi_omega(omega, case.drum.radius_m, case.operation.gravity_m_s2))
    meas = None
    try:
        from drumflow.core.frames import DrumGeometry
        from drumflow.measure.measure import analyse_particles

        frames = load_snapshots(pdir)
        # measure the second half of the run (the first is spin-up)
        keep = tuple(f for f in frames.frames if f.time >= 0.5 * eng.time)
        if len(keep) >= 2:
            from drumflow.core.frames import ParticleFrames

            meas = analyse_particles(ParticleFrames(keep, source_kind="drumflow"), DrumGeometry.from_case(case),
                                     case=case)
            for key in ("regime", "froude_modified", "angle_of_repose_deg", "flowing_depth_m",
                        "surface_velocity_max_m_s", "zone_mass_fractions", "mixing"):
                if key in meas.metrics:
                    metrics[key] = meas.metrics[key]
    except Exception as exc:  # the measurement is optional for the model; say why it is absent
        log.info(f"dem: measurement of the snapshots failed ({type(exc).__name__}: {exc}); "
                 "metrics from drumflow.measure left out")
    tl = np.array(eng.torque_log, float).reshape(-1, 2)
    from drumflow.report.dem_figures import draw_end_view, draw_time_series, snapshot_kinetic_energy

    snaps = sorted(pdir.glob("snapshot_*.npz"))
    ke_t, ke = snapshot_kinetic_energy(snaps, case.material.particle_density_kg_m3)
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
    figures: dict = {}
    captions: dict[str, str] = {}
    surf = getattr(meas, "surface", None)
    chord = surf.chord if surf is not None else None
    angle = float(surf.angle_fit_deg) if surf is not None else None
    lift = s.lifters
    lifters = (lift.count, lift.height_m, lift.thickness_m) if lift.count else None
    if snaps:
        last = snaps[-1]
        rpm = case.operation.omega_rad_s * 30.0 / math.pi
        figures["dem_end_view"] = lambda path, dpi: draw_end_view(
            path, dpi, last, case.drum.radius_m, omega, rpm, chord=chord, angle_deg=angle, lifters=lifters)
        captions["dem_end_view"] = (
            "End view of the last snapshot: particle centres projected on the drum cross-section, coloured by "
            "speed; dashed: the measured mid-chord free surface (second half of the run)"
            + (f", dynamic angle {angle:.1f} deg." if angle is not None else "."))
    figures["dem_time_series"] = lambda path, dpi: draw_time_series(path, dpi, tl[:, 0], tl[:, 1], ke_t, ke, omega)
    captions["dem_time_series"] = ("Torque the charge exerts on the drum (chunk means; negative = resisting, power "
                                   "draw = -torque omega) and the kinetic energy of the charge at the snapshots.")
    return ModelResult(metrics=metrics, fields=fields, figures=figures, captions=captions)
