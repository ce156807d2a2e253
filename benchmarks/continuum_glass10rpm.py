"""Continuum throughput benchmark: the seed-001 drum, dry glass, 10 rpm, fill 0.25, l/R = 1/37.5.

The built-in default case (R 75 mm, 2 mm glass beads of 2363 kg/m3 in air, 10 rpm, fill 0.25) on the
continuum model on 001's converged mesh l/R = 1/37.5 (77 x 77 cells, 4,553 active; h = 2 mm), with
the model's default closures: mu(I) (001 eqs 11-14, eq 11 + shear-induced pressure, Coulomb
end-wall friction, Gidaspow drag), then kinetic theory + Schaeffer friction, then mu(I) with a binary
mixture on the segregation equation (``--closures``: ``mu_i_segregation``, glass beads of 1.5 and
2.5 mm loaded mixed 50/50, whose mean material is the default's 2 mm glass: the same flow, plus
the species transport), then kinetic theory with the same mixture on the two-fluid model of 002
eqs 21-28 (``kinetic_theory_two_fluid``).

The bed starts at rest with the wall turning (``--start rest``), turning as a solid body
(``--start rolling``), or at rest and run untimed for ``--settle`` simulated seconds (default 1.5 s)
into its steady rolling (``--start steady``: the state the issue's target names); ``--warmup`` steps
absorb the JIT compilation and the first transient, then the same ``--steps`` steps are timed from
the same state with ``numba.set_num_threads(1)`` and with all threads. Wall seconds per simulated second = wall time / simulated time of the timed steps.
Prints the processor, the thread counts, the cells and the mean time step, and ends with one JSON
line per closure.

    /work/venv/bin/python benchmarks/continuum_glass10rpm.py [--steps 200] [--quick] [--closures mu_i kinetic_theory]
        [--start rest|rolling|steady] [--settle 1.5]
    /work/venv/bin/python benchmarks/continuum_glass10rpm.py --seconds 10 [--closures mu_i kinetic_theory]
    /work/venv/bin/python benchmarks/continuum_glass10rpm.py --start steady --profile --closures mu_i

``--seconds T``: the way a user runs the drum, from rest: the wall time of the first simulated
second and the wall seconds per simulated second from 1 s to T (the steady rolling), on one
thread and on all threads, each from rest (the kernels compiled beforehand). When
``twoPhaseEulerFoam`` is installed (Debian's ``openfoam``, v1912), OpenFOAM runs the same drum
first (benchmarks/openfoam_glass10rpm/, kinetic theory + Johnson-Jackson-Schaeffer, one core,
``--openfoam-seconds`` simulated seconds, default 2) and the ratios of its times over drumflow's
one-thread times are printed (``--no-openfoam`` leaves it out).

Reference: OpenFOAM v1912 twoPhaseEulerFoam (kinetic theory + Johnson-Jackson-Schaeffer, Gidaspow)
runs this drum at about 57 wall s per simulated s on 4,423 Cartesian cells of 2 mm, one core of the
same machine (benchmarks/openfoam_glass10rpm/).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time


def cpu_model() -> str:
    """The processor's model name (Linux /proc/cpuinfo), else what platform knows."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


#: the benchmark's mixture: 50/50 glass of 1.5 and 2.5 mm, mean diameter the default's 2 mm
MIXTURE = {"species": [{"name": "glass", "particle_diameter_m": 1.5e-3, "volume_fraction": 0.5},
                       {"name": "glass", "particle_diameter_m": 2.5e-3, "volume_fraction": 0.5}]}
#: the closure sets that run :data:`MIXTURE`, and the solid stress of each
MIXTURE_CLOSURES = {"mu_i_segregation": "mu_i", "kinetic_theory_two_fluid": "kinetic_theory"}


def make_case(cell_size_over_radius: float, closures: str = "mu_i"):
    """The default drum on the continuum model with the default closures of ``closures``
    (``mu_i_segregation``: mu(I) with :data:`MIXTURE` on the segregation equation;
    ``kinetic_theory_two_fluid``: kinetic theory with :data:`MIXTURE` on the two-fluid model)."""
    from drumflow.case import build_case

    solid_stress = MIXTURE_CLOSURES.get(closures, closures)
    cont = {"cell_size_over_radius": cell_size_over_radius, "solid_stress": solid_stress, "progress": False}
    data = {"model": {"kind": "continuum", "continuum": cont}, "output": {"figures": False}}
    if closures in MIXTURE_CLOSURES:
        data["mixture"] = MIXTURE
    return build_case(data)


def timed(solver, steps: int) -> tuple[float, float]:
    """(wall s, simulated s) of ``steps`` adaptive steps."""
    t0 = time.perf_counter()
    sim = 0.0
    for _ in range(steps):
        sim += solver.step()
    return time.perf_counter() - t0, sim


def bench_closure(closures: str, lr: float, args) -> dict | None:
    """Time one closure set; None (with the reason printed) when the solver refuses it."""
    import numba
    import numpy as np

    from drumflow.models.continuum.model import ContinuumRunError, build_solver, initial_bed, settings_of
    from drumflow.models.continuum.segregation import initial_species_fraction

    case = make_case(lr, closures)
    s = settings_of(case)
    solid_stress = s.solid_stress
    try:
        setup = build_solver(case, s)
    except ContinuumRunError as exc:
        print(f"{solid_stress}: skipped ({exc})")
        return None
    solver, grid = setup.solver, setup.grid
    fill, _ = initial_bed(solver, case, "rigid" if args.start == "rolling" else "rest")
    if case.mixture is not None:
        solver.state.phi_a = initial_species_fraction(grid, solver.state.phi, 0.5, "mixed")
    if args.start == "steady":
        import numba as _numba
        _numba.set_num_threads(1)
        t0 = time.perf_counter()
        while solver.state.time < args.settle:
            solver.step()
        print(f"settled: {solver.state.time:.3g} s simulated from rest in {time.perf_counter() - t0:.3g} s wall "
              f"({solver.state.steps} steps)")
    if solid_stress == "mu_i":
        closure = f"mu_i/{s.pressure_model}/end_walls={s.end_walls}/drag={s.drag}"
    else:
        closure = f"kinetic_theory/{s.frictional}/theta={s.granular_temperature}/drag={s.drag}"
    closure += f"/stress_solve={s.numerics.stress_solve}/acoustic_courant={solver.opt.acoustic_courant_implicit:g}"
    if case.mixture is not None:
        closure += f"/mixture=glass_1.5+2.5mm_{s.mixture_model}"
    print(f"case: glass10rpm, closure {closure}, start {args.start}, mesh l/R = 1/{case.drum.radius_m / grid.h:.4g} "
          f"(h = {1e3 * grid.h:.3g} mm), {grid.nx} x {grid.ny} cells, {grid.n_active} active, fill {fill:.4f}")
    numba.set_num_threads(1)
    w, simw = timed(solver, args.warmup)
    print(f"warm-up: {args.warmup} steps, {w:.3g} s wall, {simw:.3g} s simulated")
    start_state = solver.state.copy()
    if args.profile:
        profile_steps(solver, args.steps)
        solver.state = start_state.copy()
    results = {}
    for threads in (1, numba.config.NUMBA_NUM_THREADS):
        solver.state = start_state.copy()
        numba.set_num_threads(threads)
        wall, sim = timed(solver, args.steps)
        ok = bool(np.isfinite(solver.state.us).all())
        results[threads] = wall / sim if sim > 0 and ok else float("nan")
        print(f"threads {threads}: {args.steps} steps in {wall:.3g} s, {sim:.4g} s simulated (mean dt "
              f"{sim / args.steps:.3g} s), {wall / args.steps * 1e3:.3g} ms/step, "
              f"{results[threads]:.4g} wall s per simulated s{'' if ok else '  [NaN: diverged]'}")
    return {"case": "glass10rpm", "closure": closure, "wall_s_per_sim_s_1": results[1],
            "wall_s_per_sim_s_all": results[numba.config.NUMBA_NUM_THREADS], "cells": int(grid.n_active),
            "threads_all": int(numba.config.NUMBA_NUM_THREADS), "steps": args.steps,
            "cell_size_over_radius": grid.h / case.drum.radius_m}


OPENFOAM_CASE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "openfoam_glass10rpm")


def openfoam_rate(seconds: float) -> dict | None:
    """OpenFOAM's twoPhaseEulerFoam on benchmarks/openfoam_glass10rpm/ (kinetic theory +
    Johnson-Jackson-Schaeffer, one core) for ``seconds`` simulated seconds in a temporary copy of
    the case: the wall (clock) time of its first simulated second and its wall seconds per
    simulated second after it, from its log; None where ``twoPhaseEulerFoam`` is not installed."""
    import re
    import shutil
    import subprocess
    import tempfile

    if shutil.which("twoPhaseEulerFoam") is None:
        return None
    env = dict(os.environ)
    if os.path.isdir("/usr/share/openfoam/etc"):   # Debian's package (the case's README)
        env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
        env.setdefault("FOAM_ETC", "/usr/share/openfoam/etc")
    with tempfile.TemporaryDirectory(prefix="glass10rpm_openfoam_") as tmp:
        case = os.path.join(tmp, "case")
        shutil.copytree(OPENFOAM_CASE, case, ignore=shutil.ignore_patterns("log.*", "0", "[1-9]*", "processor*"))
        control = os.path.join(case, "system", "controlDict")
        with open(control, encoding="utf-8") as fh:
            text = fh.read()
        text = re.sub(r"^endTime\s+[^;]+;", f"endTime         {seconds:g};", text, flags=re.M)
        text = re.sub(r"^writeInterval\s+[^;]+;", f"writeInterval   {seconds:g};", text, flags=re.M)
        with open(control, "w", encoding="utf-8") as fh:
            fh.write(text)
        load = os.getloadavg()
        subprocess.run(["sh", os.path.join(case, "Allrun")], cwd=case, check=True, env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        with open(os.path.join(case, "log.twoPhaseEulerFoam"), encoding="utf-8") as fh:
            log = fh.read()
    # each step: "Time = t" ... "ExecutionTime = x s  ClockTime = y s"
    marks = re.findall(r"^Time = ([0-9.eE+-]+)\s.*?ClockTime = ([0-9.]+) s", log, flags=re.M | re.S)
    times = [(float(t), float(c)) for t, c in marks]
    steps = len(times)
    first = next((c for t, c in times if t >= 1.0 - 1e-9), float("nan"))
    end_t, end_c = times[-1]
    return {"code": "OpenFOAM twoPhaseEulerFoam", "steps": steps, "simulated_s": end_t,
            "wall_s_first_second": first,
            "wall_s_per_sim_s_after": (end_c - first) / (end_t - 1.0) if end_t > 1.0 else float("nan"),
            "load_average_before": load}


def profile_steps(solver, steps: int) -> None:
    """Where a step's time goes: ``steps`` steps under cProfile, self time by kind (the QDLDL
    factorisations and solves, the Numba kernels, the package's Python lines, NumPy's functions)
    and the ten largest entries."""
    import cProfile
    import pstats

    from numba.core.registry import CPUDispatcher

    kernels = set()
    for module in list(sys.modules.values()):
        if getattr(module, "__name__", "").startswith("drumflow"):
            for value in vars(module).values():
                if isinstance(value, CPUDispatcher):
                    code = value.py_func.__code__
                    kernels.add((code.co_filename, code.co_firstlineno, value.py_func.__name__))
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(steps):
        solver.step()
    prof.disable()
    stats = pstats.Stats(prof).stats
    kinds = {"sparse factorisations and solves (QDLDL)": 0.0, "Numba kernels": 0.0,
             "the package's Python lines (their NumPy array expressions included)": 0.0,
             "NumPy functions (roll, concatenate, ...)": 0.0, "other": 0.0}
    rows = []
    for key, (_, _, self_s, _, _) in stats.items():
        file, _, name = key
        if "qdldl" in name:
            kind = "sparse factorisations and solves (QDLDL)"
        elif key in kernels or "dufunc" in file:
            kind = "Numba kernels"
        elif "drumflow" in file:
            kind = "the package's Python lines (their NumPy array expressions included)"
        elif "numpy" in file or "numpy" in name:
            kind = "NumPy functions (roll, concatenate, ...)"
        else:
            kind = "other"
        kinds[kind] += self_s
        rows.append((self_s, f"{file.rsplit('/', 1)[-1]}:{name}"))
    total = sum(kinds.values())
    print(f"profile over {steps} steps (cProfile, one thread): {1e3 * total / steps:.3g} ms a step")
    for kind, t in kinds.items():
        print(f"  {kind}: {1e3 * t / steps:.3g} ms ({100 * t / total:.0f} %)")
    for t, name in sorted(rows, reverse=True)[:10]:
        print(f"    {1e3 * t / steps:7.3f} ms  {name}")


def bench_seconds(closures: str, lr: float, until_s: float) -> dict | None:
    """The way a user runs the drum: from rest, wall seconds over the first simulated second and
    wall seconds per simulated second over 1 s to ``until_s``, on one thread and on all threads
    (each from rest, the JIT compiled beforehand on a few steps)."""
    import numba

    from drumflow.models.continuum.model import ContinuumRunError, build_solver, initial_bed, settings_of
    from drumflow.models.continuum.segregation import initial_species_fraction

    case = make_case(lr, closures)
    s = settings_of(case)
    out = {"case": "glass10rpm", "closures": closures, "start": "rest", "until_s": until_s}
    for threads in (1, numba.config.NUMBA_NUM_THREADS):
        try:
            setup = build_solver(case, s)
        except ContinuumRunError as exc:
            print(f"{closures}: skipped ({exc})")
            return None
        solver = setup.solver
        initial_bed(solver, case, "rest")
        if case.mixture is not None:
            solver.state.phi_a = initial_species_fraction(setup.grid, solver.state.phi, 0.5, "mixed")
        numba.set_num_threads(threads)
        if threads == 1:   # compile (or load) the kernels on a copy of the start
            start = solver.state.copy()
            for _ in range(3):
                solver.step()
            solver.state = start
        marks = {}
        t0 = time.perf_counter()
        for mark in (1.0, until_s):
            while solver.state.time < mark - 1e-12:
                solver.step()
            marks[mark] = (time.perf_counter() - t0, solver.state.steps)
        first, (total, steps) = marks[1.0][0], marks[until_s]
        rate = (total - first) / (until_s - 1.0)
        print(f"{closures}, threads {threads}, from rest: first simulated second {first:.3g} s wall "
              f"({marks[1.0][1]} steps); 1-{until_s:g} s: {rate:.3g} wall s per simulated s "
              f"({steps - marks[1.0][1]} steps, {1e3 * (total - first) / max(steps - marks[1.0][1], 1):.3g} ms/step)")
        out[f"wall_s_first_second_{threads}"] = first
        out[f"wall_s_per_sim_s_after_{threads}"] = rate
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=200, help="timed steps per thread count (default 200)")
    p.add_argument("--warmup", type=int, default=200,
                   help="untimed steps first (default 200: the first hundred-odd steps after JIT compilation run "
                        "about 40 %% slower than later ones)")
    p.add_argument("--quick", action="store_true", help="l/R = 1/10, 20 steps, 5 warm-up steps (a smoke test)")
    p.add_argument("--closures", nargs="+",
                   choices=("mu_i", "kinetic_theory", "mu_i_segregation", "kinetic_theory_two_fluid"),
                   default=["mu_i", "kinetic_theory", "mu_i_segregation", "kinetic_theory_two_fluid"])
    p.add_argument("--start", choices=("rest", "rolling", "steady"), default="rest",
                   help="bed at rest with the wall turning, turning with the drum as a solid body, or at rest "
                        "and run --settle simulated seconds into its steady rolling first")
    p.add_argument("--settle", type=float, default=1.5,
                   help="with --start steady: untimed simulated seconds from rest (default 1.5)")
    p.add_argument("--seconds", type=float, default=0.0, metavar="T",
                   help="instead of --steps: from rest, wall time of the first simulated second and per "
                        "simulated second over 1 s to T (the way a user runs it), 1 thread and all threads")
    p.add_argument("--no-openfoam", action="store_true", help="with --seconds: leave out the OpenFOAM run (the peer)")
    p.add_argument("--openfoam-seconds", type=float, default=2.0,
                   help="with --seconds: OpenFOAM's simulated seconds (default 2: its first and its second)")
    p.add_argument("--profile", action="store_true",
                   help="also profile the timed steps (cProfile, one thread): where a step's time goes")
    args = p.parse_args(argv)
    lr = 1.0 / 37.5
    if args.quick:
        lr, args.steps, args.warmup = 0.1, min(args.steps, 20), min(args.warmup, 5)
        args.settle = min(args.settle, 0.05)

    import drumflow  # noqa: F401  (first: it picks Numba's threading layer before any launch)
    import numba

    print(f"processor: {cpu_model()}; {os.cpu_count()} CPUs; numba threads available: "
          f"{numba.config.NUMBA_NUM_THREADS}; python {platform.python_version()}")
    if args.seconds > 1.0:
        peer = None if args.no_openfoam or args.quick else openfoam_rate(args.openfoam_seconds)
        if peer is None:
            print("OpenFOAM: not run (twoPhaseEulerFoam not installed, or --no-openfoam / --quick)")
        else:
            print(f"OpenFOAM twoPhaseEulerFoam (one core, run first): {peer['steps']} steps over "
                  f"{peer['simulated_s']:g} s, first simulated second {peer['wall_s_first_second']:.4g} s wall, "
                  f"then {peer['wall_s_per_sim_s_after']:.4g} wall s per simulated s")
        lines = [bench_seconds(c, lr, args.seconds) for c in args.closures]
        if peer is not None:
            for line in lines:
                if line is None:
                    continue
                line["openfoam"] = peer
                line["ratio_first_second_1"] = peer["wall_s_first_second"] / line["wall_s_first_second_1"]
                line["ratio_after_1"] = peer["wall_s_per_sim_s_after"] / line["wall_s_per_sim_s_after_1"]
                print(f"{line['closures']}: one core, OpenFOAM's time over drumflow's: first simulated second "
                      f"{line['ratio_first_second_1']:.3g}x, after it {line['ratio_after_1']:.3g}x")
    else:
        lines = [bench_closure(c, lr, args) for c in args.closures]
    for line in lines:
        if line is not None:
            print(json.dumps(line))
    return 0


if __name__ == "__main__":
    sys.exit(main())
