"""The filled bed is carried by the drum wall: its wall layer does not roll like ball bearings.

A sparse, weakly connected layer of spheres on the curved wall can roll between the wall and the bed
and let the whole bed slip back on it, however rough the wall (a lattice start did that: the 75 mm
drum's 10 mm slice turned at 0.45 of the drum's speed, where LIGGGHTS's poured bed and drumflow
started from LIGGGHTS's packing were carried with the drum). Rigid-body rotation is the answer
below the flowing layer: u = Omega r, and a sphere turning with the bed spins at Omega.
"""

from __future__ import annotations

import math

import numpy as np

from drumflow.case import build_case
from drumflow.case.dem import DemSettings
from drumflow.core.files import RunLog
from drumflow.run.driver import run_model
from drumflow.run.snapshots import load_particle_snapshots

R, L, D = 0.075, 0.006, 0.002
RPM = 10.0


def test_the_wall_layer_of_a_filled_bed_turns_with_the_drum(tmp_path):
    """A 6 mm periodic slice of the 75 mm drum (fill 0.25, about 3,800 glass spheres of 2 mm, E 5 MPa,
    wall friction 0.6, CDT 0.1) at 10 rpm, 0.4 s and 0.6 s after the drum starts: the spheres
    touching the wall in the lower half move at 0.9 Omega r or more and spin at most at 3 Omega
    (medians; a rolling layer spins at tens of Omega), and the layer above moves with them."""
    case = build_case({
        "drum": {"radius_m": R, "length_m": L, "end_walls": "periodic"},
        "material": {"name": "glass", "particle_diameter_m": D, "particle_density_kg_m3": 2363.0,
                     "youngs_modulus_pa": 5e6, "poisson_ratio": 0.3, "restitution_coefficient": 0.9,
                     "sliding_friction": 0.5, "wall_friction": 0.6, "rolling_friction": 0.1},
        "operation": {"speed_rpm": RPM, "fill": 0.25},
        "output": {"directory": str(tmp_path), "figures": False},
    })
    settings = DemSettings(duration_s=0.6, time_step_s=2e-5, snapshot_interval_s=0.2, checkpoint_interval_s=0.6,
                           settle_max_time_s=0.6, settle_kinetic_energy_ratio=1e-3, tagging="none",
                           progress=False, threads=1)
    run_model(case, RunLog(), settings, kind="dem")
    omega = RPM * math.pi / 30.0
    for f in load_particle_snapshots(tmp_path / "particles").frames[-2:]:
        p, v, w = f.position, f.velocity, f.omega
        r = np.hypot(p[:, 0], p[:, 1])
        carried = (p[:, 0] * v[:, 1] - p[:, 1] * v[:, 0]) / (omega * r * r)
        touching = (r > R - 0.6 * D) & (p[:, 1] < 0)
        above = (r > R - 1.6 * D) & (r <= R - 0.6 * D) & (p[:, 1] < 0)
        assert np.median(carried[touching]) > 0.9
        assert np.median(w[touching, 2]) / omega < 3.0
        assert np.median(carried[above]) > 0.9
