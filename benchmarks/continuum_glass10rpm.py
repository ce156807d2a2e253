"""Continuum throughput benchmark: the seed-001 drum, dry glass, 10 rpm, fill 0.25, l/R = 1/37.5.

The built-in default case (R 75 mm, 2 mm glass beads of 2363 kg/m3 in air, 10 rpm, fill 0.25) on the
continuum model with mu(I) closures on 001's converged mesh l/R = 1/37.5 (77 x 77 cells, 4,553
active). The default closures currently blow up in a turning drum (docs/models.md, "Known
limitations"), so the benchmark uses the stable variant ``dilatancy_phi_c = 0.60`` (``--pressure
eq11_shear``, the default) or 001 eq 11 alone with E_r = 0.05 Pa (``--pressure eq11``). Kinetic
theory is tried too and skipped, with the solver's reason, while the solver refuses it.

The bed starts at rest with the wall turning (``--start rest``) or turning as a solid body
(``--start rolling``); ``--warmup`` steps absorb the JIT compilation and the first transient, then
the same ``--steps`` steps are timed from the same state with ``numba.set_num_threads(1)`` and with
all threads. Wall seconds per simulated second = wall time / simulated time of the timed steps.
Prints the processor, the thread counts and the cells, and ends with one JSON line.

    /work/venv/bin/python benchmarks/continuum_glass10rpm.py [--steps 200] [--quick]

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


def make_case(cell_size_over_radius: float, pressure: str, solid_stress: str = "mu_i"):
    from drumflow.case import build_case

    cont = {"cell_size_over_radius": cell_size_over_radius, "solid_stress": solid_stress, "progress": False}
    if solid_stress == "mu_i":
        if pressure == "eq11":
            cont.update(pressure_model="eq11", e_r_pa=0.05)
        else:
            cont.update(pressure_model="eq11_shear", dilatancy_phi_c=0.60)
    return build_case({"model": {"kind": "continuum", "continuum": cont}, "output": {"figures": False}})


def timed(solver, steps: int) -> tuple[float, float]:
    """(wall s, simulated s) of ``steps`` adaptive steps."""
    t0 = time.perf_counter()
    sim = 0.0
    for _ in range(steps):
        sim += solver.step()
    return time.perf_counter() - t0, sim


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=200, help="timed steps per thread count (default 200)")
    p.add_argument("--warmup", type=int, default=20, help="untimed steps first (default 20)")
    p.add_argument("--quick", action="store_true", help="l/R = 1/10, 20 steps, 5 warm-up steps (a smoke test)")
    p.add_argument("--pressure", choices=("eq11_shear", "eq11"), default="eq11_shear",
                   help="mu(I) pressure: eq11_shear with dilatancy_phi_c = 0.60 (default) or eq11 with E_r = 0.05 Pa")
    p.add_argument("--start", choices=("rest", "rolling"), default="rest",
                   help="bed at rest with the wall turning, or turning with the drum as a solid body")
    args = p.parse_args(argv)
    lr = 1.0 / 37.5
    if args.quick:
        lr, args.steps, args.warmup = 0.1, min(args.steps, 20), min(args.warmup, 5)

    import numba
    import numpy as np

    from drumflow.continuum.model import ContinuumRunError, build_solver, settings_of, snapped_surface_height

    print(f"processor: {cpu_model()}; {os.cpu_count()} CPUs; numba threads available: "
          f"{numba.config.NUMBA_NUM_THREADS}; python {platform.python_version()}")

    # kinetic theory: tried, skipped with the solver's reason while it refuses
    kt_case = make_case(lr, args.pressure, solid_stress="kinetic_theory")
    try:
        build_solver(kt_case, settings_of(kt_case))
        print("kinetic_theory: the solver accepts it now -- extend this benchmark to time it")
    except ContinuumRunError as exc:
        print(f"kinetic_theory: skipped ({exc})")

    case = make_case(lr, args.pressure)
    s = settings_of(case)
    setup = build_solver(case, s)
    solver, grid = setup.solver, setup.grid
    _, y_s, fill = snapped_surface_height(grid, case.operation.fill)
    solver.set_bed_at_rest(y_s)
    if args.start == "rolling":
        phi0 = solver.state.phi.copy()
        solver.set_rigid_motion()
        solver.state.phi = phi0
        solver.refresh()
    closure = f"mu_i/{s.pressure_model}" + ("/phi_c=0.60" if s.pressure_model == "eq11_shear" else "/E_r=0.05Pa")
    print(f"case: glass10rpm, closure {closure}, start {args.start}, mesh l/R = 1/{case.drum.radius_m / grid.h:.4g} "
          f"(h = {1e3 * grid.h:.3g} mm), {grid.nx} x {grid.ny} cells, {grid.n_active} active, fill {fill:.4f}")
    numba.set_num_threads(1)
    w, simw = timed(solver, args.warmup)
    print(f"warm-up: {args.warmup} steps, {w:.3g} s wall, {simw:.3g} s simulated")
    start_state = solver.state.copy()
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
    line = {"case": "glass10rpm", "closure": closure, "wall_s_per_sim_s_1": results[1],
            "wall_s_per_sim_s_all": results[numba.config.NUMBA_NUM_THREADS], "cells": int(grid.n_active),
            "threads_all": int(numba.config.NUMBA_NUM_THREADS), "steps": args.steps,
            "cell_size_over_radius": grid.h / case.drum.radius_m}
    print(json.dumps(line))
    return 0


if __name__ == "__main__":
    sys.exit(main())
