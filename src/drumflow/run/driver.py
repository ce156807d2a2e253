"""One run of a case on its model: the stepping models (continuum, DEM) through the one
:class:`~drumflow.run.simulation.Simulation` loop, the analytic model directly.

For a stepping model (a class in :data:`drumflow.core.registry.MODELS`): build it, start it fresh -- or, with ``resume``,
from the folder's checkpoint, or stop with one line when there is none -- give the loop its
callbacks (snapshots, the steady-state test, checkpoints) from the model's schedules, run, then read
the snapshots back and hand them to the model's result function. Every file this writes goes under
the result folder, atomically; a model writes none.
"""

from __future__ import annotations

from pathlib import Path

from drumflow.core.registry import load_model
from drumflow.core.result import ModelResult
from drumflow.run.checkpoint import CHECKPOINT_NAME, checkpoint_to_resume, read_checkpoint
from drumflow.run.simulation import Callback, IterationInterval, Simulation, TimeInterval
from drumflow.run.snapshots import (FIELD_SNAPSHOTS, PARTICLE_SNAPSHOTS, RESULT_FRAMES_BYTES, RESULT_FRAMES_MAX,
                                    load_field_snapshots,
                                    load_particle_snapshots, write_field_snapshot,
                                    write_particle_snapshot)
from drumflow.run.steady import SteadyState


def _set_threads(threads: int | None) -> None:
    if threads is not None:
        import numba

        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))


def run_model(case, log, settings=None, kind: str | None = None) -> ModelResult:
    """Run ``case`` on its model, or on model ``kind`` with ``settings`` instead of the case's own."""
    kind = kind or case.model.kind
    model_class, result_function = load_model(kind)
    if result_function is None:  # a model without time steps
        return model_class(case, log)
    out = Path(case.output.directory)
    chosen = settings if settings is not None else getattr(case.model, kind, None)
    resume_from = checkpoint_to_resume(out) if getattr(chosen, "resume", False) else None  # before any work
    model = model_class(case, settings, log)
    _set_threads(model.settings.threads)
    if resume_from is not None:
        arrays, records = read_checkpoint(resume_from)
        model.resume(arrays, records, str(resume_from))
        log.info(f"{kind}: resumed from {resume_from} at t = {model.time:.6g} s (step {model.steps})")
    else:
        model.start_fresh(log)
    sim = Simulation(model, callbacks(model, out, log), out / CHECKPOINT_NAME, log, progress=model.settings.progress)
    if resume_from is None:
        sim.start_fresh()
    sim.run()
    model.finish_log(log, sim.steps_run, sim.wall_s)
    return result_function(case, model, read_snapshots(model, out), log)


def read_snapshots(model, out: Path):
    """The run's snapshots, read back for its result: (times, name -> (T, ny, nx)) of the field
    snapshots, or the particle snapshots' frames of the averaged part, thinned to a bounded memory
    (:func:`~drumflow.run.snapshots.load_particle_snapshots`; every snapshot stays on disk)."""
    if model.snapshot_kind == "fields":
        return load_field_snapshots(out / FIELD_SNAPSHOTS, int(model.records["n_out"]))
    return load_particle_snapshots(out / PARTICLE_SNAPSHOTS, since_s=model.averaged_from_s(),
                                   max_frames=RESULT_FRAMES_MAX, max_bytes=RESULT_FRAMES_BYTES)


def callbacks(model, out: Path, log) -> list[Callback]:
    """The snapshot writer (with the steady-state test) and the checkpointer, on the model's
    schedules."""
    plan = model.schedules()
    if plan["snapshots"][0] == "time":
        _, interval, count_key = plan["snapshots"]
        sdir = out / FIELD_SNAPSHOTS
        sdir.mkdir(parents=True, exist_ok=True)
        steady = SteadyState.of(model.settings, log, model.label)

        def write_fields(sim) -> None:
            # everything is computed first and the records updated last, so they stay consistent
            t, arrays = model.snapshot()
            k = sim.records[count_key]
            write_field_snapshot(sdir, k, t, arrays)
            steady.record(sim.records, t, model.monitors())
            sim.records[count_key] = k + 1

        outputs = Callback("snapshots", TimeInterval(interval, aligned=True, count_key=count_key,
                                                     stop_time_s=plan["stop_time_s"]), write_fields)
        checkpoints = Callback("checkpoint", TimeInterval(plan["checkpoints"][1]), lambda sim: sim.save_checkpoint(),
                               when_finished=False)
        return [outputs, checkpoints]
    pdir = out / PARTICLE_SNAPSHOTS
    pdir.mkdir(parents=True, exist_ok=True)
    last = plan["last_step"]
    steady = SteadyState.of(model.settings, log, model.label)

    def write_particles(sim) -> None:
        entries = [(float(t), n) for t, n in sim.records.get("vtk_entries", [])]
        write_particle_snapshot(pdir, model.snapshot_index(), model.snapshot(), entries)
        sim.records["vtk_entries"] = entries
        steady.record(sim.records, model.time, model.monitors())

    return [Callback("snapshots", IterationInterval(plan["snapshots"][1], last), write_particles),
            Callback("checkpoint", IterationInterval(plan["checkpoints"][1], last), lambda sim: sim.save_checkpoint(),
                     when_finished=False)]
