"""DEM throughput benchmark: the seed-001 drum with 19,782 glass spheres (issue 3).

R 75 mm, L 30 mm, rotating end walls; 2 mm glass spheres (2363 kg/m3, E 5e6 Pa, Poisson 0.3,
e 0.9, friction 0.5 particle-particle / 0.6 particle-wall, CDT rolling friction 0.1); 10 rpm; time
step 2e-5 s; neighbour skin 1 mm. The charge is filled and settled once (drum at rest, then 0.2 s of
rotation) and cached in benchmarks/.cache/; the timing then runs >= 5,000 steps from that settled,
turning state with 1 thread and with all threads (numba.set_num_threads), after a short warm-up that
absorbs the JIT compilation. Prints the processor, the thread counts, particle-steps/s, peak RSS,
and ends with one JSON line.

    /work/venv/bin/python benchmarks/dem_glass20k.py [--steps 5000] [--rebuild-cache]

Reference (issue 3): LIGGGHTS 3.8.0 runs this case at about 4.0e6 particle-steps/s on one core of
the same machine; benchmarks/liggghts_glass20k/in.glass20k is the matching LIGGGHTS input.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np

import drumflow  # noqa: F401  (first: it picks Numba's threading layer before any launch)
import numba
from drumflow.case import build_case
from drumflow.case.dem import DemSettings
from drumflow.core.files import RunLog, atomic_path
from drumflow.models.dem.engine import Engine
from drumflow.models.dem.model import build_setup, filled_engine

HERE = Path(__file__).resolve().parent
CACHE = HERE / ".cache" / "glass20k_settled.npz"
N_PARTICLES = 19_782


def make_case():
    return build_case({
        "drum": {"radius_m": 0.075, "length_m": 0.030, "end_walls": "rotating"},
        "material": {"name": "glass", "particle_diameter_m": 0.002, "particle_density_kg_m3": 2363.0,
                     "youngs_modulus_pa": 5e6, "poisson_ratio": 0.3, "restitution_coefficient": 0.9,
                     "sliding_friction": 0.5, "wall_friction": 0.6, "rolling_friction": 0.1},
        "operation": {"speed_rpm": 10.0},
        "output": {"directory": str(HERE / ".cache" / "glass20k_result"), "figures": False},
    })


def make_settings():
    return DemSettings(normal_law="hertz", tangential_law="mindlin", rolling_law="cdt", time_step_s=2e-5,
                       neighbour_skin_m=1e-3, particle_count=N_PARTICLES, settle_max_time_s=1.0,
                       settle_kinetic_energy_ratio=1e-4, progress=False)


def settled_engine(rebuild: bool):
    case, s = make_case(), make_settings()
    setup = build_setup(case, s)
    if CACHE.exists() and not rebuild:
        with np.load(CACHE) as z:
            data = {k: z[k] for k in z.files}
        eng = Engine.from_checkpoint(setup.config, data)
        # a fresh list in this engine's particle order (a cache written by an older engine may hold
        # another sort order); a rebuild changes nothing physical
        eng.rebuild(carry=True)
        return eng, "cache"
    log = RunLog()
    t0 = time.perf_counter()
    eng, setup, info = filled_engine(case, s, log)
    eng.advance(int(round(0.2 / setup.time_step_s)))  # the bed starts turning
    print(log.text().rstrip())
    print(f"filled and settled in {time.perf_counter() - t0:.1f} s wall", flush=True)
    CACHE.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(CACHE) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **eng.checkpoint_arrays())
    return eng, "settled now"


def engine_bytes(eng) -> int:
    arrays = [eng.force, eng.torque, eng.wall_history, eng.history, eng.row_start, eng.partner, eng.active,
              eng.x_ref, eng.disp2, eng.overlap_ratio, eng.wall_torque, eng.slab_start]
    arrays += list(eng.state.arrays().values())
    return int(sum(a.nbytes for a in arrays))


def timed(threads: int, steps: int, rebuild: bool) -> dict:
    numba.set_num_threads(threads)
    eng, source = settled_engine(rebuild)
    eng.config.threads = threads
    eng.advance(100)  # warm-up: JIT compilation / cache load
    r0 = eng.rebuilds
    t0 = time.perf_counter()
    eng.advance(steps)
    wall = time.perf_counter() - t0
    rate = steps * eng.state.n / wall
    contacts = int(eng.active.sum())
    return {"threads": threads, "steps": steps, "wall_s": wall, "rate": rate, "rebuilds": eng.rebuilds - r0,
            "pairs": int(eng.partner.size), "contacts": contacts, "n": eng.state.n, "state": source,
            "engine_mb": engine_bytes(eng) / 1e6, "ke": eng.kinetic_energy(), "torque": eng.drum_torque_now()}


def trajectory_digest(steps: int, rebuild: bool) -> dict:
    """SHA-256 of position, velocity and angular velocity (id order) after ``steps`` steps on one
    thread from the cached settled state."""
    numba.set_num_threads(1)
    eng, source = settled_engine(rebuild)
    eng.config.threads = 1
    eng.advance(steps)
    st = eng.state
    order = np.argsort(st.ids, kind="stable")
    digest = hashlib.sha256()
    for a in (st.position, st.velocity, st.angular_velocity):
        digest.update(np.ascontiguousarray(a[order]).tobytes())
    return {"case": "glass20k", "steps": steps, "threads": 1, "state": source, "sha256": digest.hexdigest(),
            "kinetic_energy_j": eng.kinetic_energy()}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=5000)
    p.add_argument("--rebuild-cache", action="store_true")
    p.add_argument("--trajectory", type=int, default=0, metavar="STEPS",
                   help="instead of timing: advance STEPS steps on 1 thread from the settled state and print "
                        "the SHA-256 of the particle arrays (a refactor must leave it unchanged)")
    a = p.parse_args(argv)
    if a.trajectory:
        print(json.dumps(trajectory_digest(a.trajectory, a.rebuild_cache)))
        return 0
    cpu = platform.processor() or platform.machine()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    n_all = numba.config.NUMBA_NUM_THREADS
    print(f"processor: {cpu}; os.cpu_count() = {os.cpu_count()}; numba threads available: {n_all}; "
          f"threading layer: {numba.config.THREADING_LAYER} (priority {' '.join(numba.config.THREADING_LAYER_PRIORITY)})")
    print(f"load average before: {os.getloadavg()}")
    results = []
    first = True
    for threads in sorted({1, n_all}):
        r = timed(threads, a.steps, a.rebuild_cache and first)
        first = False
        results.append(r)
        print(f"threads {threads}: {r['steps']} steps x {r['n']} particles in {r['wall_s']:.2f} s = "
              f"{r['rate']:.3g} particle-steps/s; {r['rebuilds']} rebuilds; {r['pairs']} list pairs, "
              f"{r['contacts']} contacts; engine arrays {r['engine_mb']:.1f} MB "
              f"({1e6 * r['engine_mb'] / r['n']:.0f} B/particle); KE {r['ke']:.3g} J; drum torque "
              f"{r['torque']:.3g} N m; initial state from {r['state']}", flush=True)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"peak RSS {peak_mb:.0f} MB (whole process: Python, Numba/LLVM and the engine)")
    print(f"load average after: {os.getloadavg()}; threading layer used: {numba.threading_layer()}")
    out = {"case": "glass20k", "particle_steps_per_s_1": results[0]["rate"],
           "particle_steps_per_s_all": results[-1]["rate"], "peak_rss_mb": peak_mb}
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
