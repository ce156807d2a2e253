"""Benchmark of ``measure``: 100 snapshots of about 20,000 particles (a synthetic rolling bed with a
flowing layer, two species for the mixing indices), measured end to end by
:func:`drumflow.measure.measure.analyse_particles` (coarse graining, surfaces of every frame,
layer, zones, regime, Lacey and nearest-neighbour indices of every frame, axial profiles).
Target: under 10 s on 2 cores. Prints the time and the machine.

    /work/venv/bin/python benchmarks/bench_measure.py [--frames 100] [--threads 2] [--vtk]

``--vtk`` also times writing and reading the 100 snapshots as a .pvd/.vtp series.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--vtk", action="store_true")
    args = ap.parse_args()
    os.environ["NUMBA_NUM_THREADS"] = str(args.threads)
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, str(args.threads))
    import numba
    import numpy as np

    numba.set_num_threads(min(args.threads, numba.config.NUMBA_NUM_THREADS))
    from drumflow.core.frames import DrumGeometry
    from drumflow.measure.measure import analyse_particles
    from drumflow.measure.synthetic import synthetic_bed

    t0 = time.perf_counter()
    frames = synthetic_bed(radius_m=0.075, length_m=0.03, fill=0.263, angle_deg=33.0, n_frames=args.frames,
                           types="random", temperature_m2_s2=1e-4, seed=1)
    t_gen = time.perf_counter() - t0
    n = frames.frames[0].n
    geom = DrumGeometry(0.075, length_m=0.03, omega_rad_s=1.0)
    analyse_particles(synthetic_bed(n_frames=2, types="random"), geom)  # warm imports
    t0 = time.perf_counter()
    meas = analyse_particles(frames, geom)
    t_measure = time.perf_counter() - t0
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next(line.split(":", 1)[1].strip() for line in fh if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    print(f"machine: {cpu}; {os.cpu_count()} logical CPUs; Python {platform.python_version()}; "
          f"numpy {np.__version__}; numba threads {numba.get_num_threads()}")
    print(f"synthetic data: {args.frames} snapshots x {n} particles (generated in {t_gen:.2f} s)")
    print(f"measure: {t_measure:.2f} s for {args.frames} snapshots ({1e3 * t_measure / args.frames:.1f} ms/snapshot, "
          f"{args.frames * n / t_measure / 1e6:.2f} M particle-snapshots/s); target < 10 s: "
          f"{'met' if t_measure < 10 else 'NOT met'}")
    m = meas.metrics
    print(f"  angle {m['angle_of_repose_deg']:.2f} deg (set 33), depth {m['flowing_depth_m'] * 1e3:.2f} mm (set 10), "
          f"Lacey {m['mixing']['lacey_final']:.3f}, regime {m['regime']}")
    if args.vtk:
        from drumflow.measure.readers import read_source
        from drumflow.run.vtk import write_particle_series

        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            pvd = write_particle_series(tmp, frames)
            t_w = time.perf_counter() - t0
            t0 = time.perf_counter()
            read_source(pvd)
            t_r = time.perf_counter() - t0
        print(f"vtk: write {t_w:.2f} s, read {t_r:.2f} s ({args.frames} .vtp files)")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
