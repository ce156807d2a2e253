"""Diagnosis: drumflow's DEM started from LIGGGHTS's own settled packing.

Reads the first frame of a LIGGGHTS dump taken right after its settling (the drum at rest, all
velocities zeroed), builds drumflow's engine from those positions with a case's settings, turns the
drum for ``--turn`` seconds and writes particle snapshots (drumflow's format, with a .pvd index) of
the last ``--window`` seconds, which ``drumflow measure`` and ``wall_layer.py`` read. The contact
laws and the packing are then the only differences left between the two codes' runs.

    python validation/dem_liggghts/same_start.py CASE.toml SETTLED.dump OUT [--turn 1.5 --window 0.5]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from drumflow.case import load_case
from drumflow.core.files import RunLog
from drumflow.measure.readers import read_source
from drumflow.models.dem.engine import Engine
from drumflow.models.dem.model import build_setup, settings_of, snapshot_arrays
from drumflow.models.dem.state import ParticleState
from drumflow.run.snapshots import write_particle_snapshot


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("case")
    p.add_argument("dump")
    p.add_argument("out")
    p.add_argument("--turn", type=float, default=1.5)
    p.add_argument("--window", type=float, default=0.5)
    p.add_argument("--frame", type=float, default=0.05)
    a = p.parse_args(argv)
    case = load_case(a.case)
    s = settings_of(case)
    setup = build_setup(case, s, RunLog())
    first = read_source(a.dump, timestep_s=setup.time_step_s).frames[0]
    pos = np.array(first.position, float)
    if case.drum.end_walls == "periodic":
        pos[:, 2] = np.mod(pos[:, 2], case.drum.length_m)
    state = ParticleState.from_spheres(pos, np.array(first.radius, float), case.material.particle_density_kg_m3)
    eng = Engine(setup.config, state)
    dt = setup.time_step_s
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    every = int(round(a.frame / dt))
    total = int(round(a.turn / dt))
    first_out = total - int(round(a.window / dt))
    entries: list = []
    index = 0
    while eng.step < total:
        target = min(total, (eng.step // every + 1) * every)
        eng.advance(target - eng.step)
        if eng.step >= first_out:
            write_particle_snapshot(out, index, snapshot_arrays(eng), entries)
            index += 1
        print(f"t = {eng.time:.3f} s, kinetic energy {eng.kinetic_energy():.3g} J", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
